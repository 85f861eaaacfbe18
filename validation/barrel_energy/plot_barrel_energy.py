#!/usr/bin/env python3
"""Plot of the barrel energy validation: the energy terms of the tank gun to shot exit and
the balance residual at the two tolerances.

Usage: plot_barrel_energy.py DIR   (DIR holds energy_rtol_*.csv written by check_barrel_energy)
Writes barrel_energy.png into DIR.
"""
import glob
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from plotting import finish_axes, plt, read_csv as read, save_figure  # noqa: E402


def main(d):
    files = sorted(glob.glob(os.path.join(d, "energy_rtol_*.csv")))
    if not files:
        sys.exit("no energy_rtol_*.csv in " + d)
    fig, (ax, ax2) = plt.subplots(2, 1, figsize=(7, 7.5), sharex=True)
    c = read(files[0])
    t = [1e3 * v for v in c["t"]]
    ke0, se0 = c["kinetic_energy_j"][0], c["strain_energy_j"][0]
    ax.plot(t, [v - ke0 for v in c["kinetic_energy_j"]], "k", lw=1.6, label="KE - KE0 (shot + barrel)")
    if "barrel_kinetic_energy_j" in c:
        ax.plot(t, c["barrel_kinetic_energy_j"], "k--", lw=1, label="barrel KE")
    ax.plot(t, [v - se0 for v in c["strain_energy_j"]], "k:", lw=1, label="SE - SE0")
    for k in c:
        if k.startswith("work_") and not k.startswith("work_friction"):
            w = c[k]
            if max(abs(v) for v in w) > 1e-4 * max(abs(v) for v in c["kinetic_energy_j"]):
                ax.plot(t, w, lw=0.9, label=k[5:-2])
    ax.set_yscale("symlog", linthresh=1e2)
    finish_axes(ax, "energy [J]", "Tank gun: energy balance with the barrel", fontsize=6, ncol=2)
    for f in files:
        c = read(f)
        t = [1e3 * v for v in c["t"]]
        ke0, se0 = c["kinetic_energy_j"][0], c["strain_energy_j"][0]
        largest = [max([abs(c["kinetic_energy_j"][i] - ke0), abs(c["strain_energy_j"][i] - se0)] +
                       [abs(c[k][i]) for k in c if k.startswith("work_") and not k.startswith("work_friction")])
                   for i in range(len(t))]
        scale = largest[-1]
        label = os.path.basename(f)[len("energy_"):-4].replace("_", " ")
        ax2.semilogy(t, [max(abs(r) / scale, 1e-16) for r in c["residual_j"]], label=label)
    ax2.axhline(1e-4, color="r", lw=0.8, ls="--", label="1e-4 bound")
    finish_axes(ax2, "|KE + SE - KE0 - SE0 - sum W| / largest term at exit", xlabel="t [ms]")
    save_figure(fig, d, "barrel_energy.png", dpi=130)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else ".")
