#!/usr/bin/python3
"""Renders a run's ParaView output (paraview/run.pvd) to one PNG with VTK, the way the
ParaView pipeline in docs/workflows.md shows it: per frame, the shot as tubes of its real
section radius (Tube filter, radius by absolute scalar section_radius_m) after a Warp By
Vector of displacement_G_m that magnifies the departure from the bore axis, coloured by
that departure, inside the bore drawn translucent at its radius. One row per frame.

Usage:
    xvfb-run -a /usr/bin/python3 tools/render_paraview.py RUN_DIR [-o PNG] [--magnify M] [--frames 1,2,3]

Needs python3-vtk9 (and, without a display, xvfb for xvfb-run: Debian's VTK renders
through X). The .vtu files are read with vtkXMLUnstructuredGridReader; the .pvd is a
plain XML index, read here with ElementTree.
"""
import argparse
import os
import sys
import xml.etree.ElementTree as ET

import vtk


def frames(pvd):
    """[(time, {part: file})] in time order."""
    by_time = {}
    for e in ET.parse(pvd).getroot().findall("./Collection/DataSet"):
        by_time.setdefault(float(e.get("timestep")), {})[int(e.get("part", "0"))] = e.get("file")
    return sorted(by_time.items())


def read(path):
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    return r.GetOutput()


def tube(grid, sides):
    geometry = vtk.vtkGeometryFilter()  # the Tube filter takes polydata
    geometry.SetInputData(grid)
    geometry.Update()
    poly = geometry.GetOutput()
    poly.GetPointData().SetActiveScalars("section_radius_m")
    t = vtk.vtkTubeFilter()
    t.SetInputData(poly)
    t.SetVaryRadiusToVaryRadiusByAbsoluteScalar()
    t.SetNumberOfSides(sides)
    t.CappingOn()
    t.Update()
    return t.GetOutput()


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("run")
    ap.add_argument("-o", "--output", default=None)
    ap.add_argument("--magnify", type=float, default=200.0,
                    help="displacement from the bore axis drawn M times its size (warp factor M - 1)")
    ap.add_argument("--frames", default=None, help="comma-separated frame indices (default: all after t = 0)")
    ap.add_argument("--width", type=int, default=900)
    a = ap.parse_args()
    pv = os.path.join(a.run, "paraview")
    series = frames(os.path.join(pv, "run.pvd"))
    chosen = [int(k) for k in a.frames.split(",")] if a.frames else [k for k, (t, _) in enumerate(series) if t > 0]
    if not chosen:
        sys.exit("render_paraview.py: no frames to draw")
    out = a.output or os.path.join(a.run, "paraview", "frames.png")

    # One colour scale for every row: the largest magnified departure of any frame.
    shots = [read(os.path.join(pv, series[k][1][0])) for k in chosen]
    top = max(s.GetPointData().GetArray("displacement_G_m").GetRange(-1)[1] for s in shots) * 1e3
    lut = vtk.vtkLookupTable()
    lut.SetHueRange(0.667, 0.0)
    lut.SetRange(0.0, top)
    lut.Build()

    row_h = 150
    window = vtk.vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetSize(a.width, row_h * len(chosen) + 60)
    bar_renderer = vtk.vtkRenderer()
    bar_renderer.SetViewport(0, 0, 1, 60 / (row_h * len(chosen) + 60))
    bar_renderer.SetBackground(1, 1, 1)
    window.AddRenderer(bar_renderer)
    for row, (k, shot) in enumerate(zip(chosen, shots)):
        t, files = series[k]
        y0 = (60 + row_h * (len(chosen) - 1 - row)) / (row_h * len(chosen) + 60)
        ren = vtk.vtkRenderer()
        ren.SetViewport(0, y0, 1, y0 + row_h / (row_h * len(chosen) + 60))
        ren.SetBackground(1, 1, 1)
        window.AddRenderer(ren)

        d = shot.GetPointData().GetArray("displacement_G_m")
        mm = vtk.vtkDoubleArray()  # |displacement| in mm, for the colours
        mm.SetName("offset_mm")
        for i in range(shot.GetNumberOfPoints()):
            mm.InsertNextValue(1e3 * vtk.vtkMath.Norm(d.GetTuple3(i)))
        shot.GetPointData().AddArray(mm)
        shot.GetPointData().SetActiveVectors("displacement_G_m")
        warp = vtk.vtkWarpVector()
        warp.SetInputData(shot)
        warp.SetScaleFactor(a.magnify - 1.0)  # the points already carry the displacement once
        warp.Update()
        shot_tubes = tube(warp.GetOutput(), 24)
        shot_tubes.GetPointData().SetActiveScalars("offset_mm")
        m = vtk.vtkPolyDataMapper()
        m.SetInputData(shot_tubes)
        m.SetLookupTable(lut)
        m.SetScalarRange(0.0, top)
        m.SetScalarModeToUsePointData()
        actor = vtk.vtkActor()
        actor.SetMapper(m)
        ren.AddActor(actor)

        x_lo, x_hi = shot.GetBounds()[0], shot.GetBounds()[1]
        if 1 in files:
            bore = read(os.path.join(pv, files[1]))
            bm = vtk.vtkPolyDataMapper()
            bm.SetInputData(tube(bore, 48))
            bm.ScalarVisibilityOff()
            ba = vtk.vtkActor()
            ba.SetMapper(bm)
            ba.GetProperty().SetColor(0.55, 0.55, 0.6)
            ba.GetProperty().SetOpacity(0.18)
            ren.AddActor(ba)
            r_bore = bore.GetPointData().GetArray("section_radius_m").GetValue(0)
        else:
            r_bore = shot.GetPointData().GetArray("section_radius_m").GetRange()[1]

        # Side view (looking along −z_G, y_G up), framed on the shot with a margin.
        cx = 0.5 * (x_lo + x_hi)
        half_w = 0.62 * (x_hi - x_lo)
        cam = ren.GetActiveCamera()
        cam.ParallelProjectionOn()
        cam.SetFocalPoint(cx, 0, 0)
        cam.SetPosition(cx, 0, 10)
        cam.SetViewUp(0, 1, 0)
        aspect = a.width / row_h
        cam.SetParallelScale(max(half_w / aspect, 1.25 * r_bore))
        ren.ResetCameraClippingRange()
        label = vtk.vtkTextActor()
        label.SetInput(f"t = {1e3 * t:.3g} ms   x = {x_lo:.2f} .. {x_hi:.2f} m")
        label.GetTextProperty().SetColor(0, 0, 0)
        label.GetTextProperty().SetFontSize(12)
        label.SetPosition(6, row_h - 16)
        ren.AddViewProp(label)

    bar = vtk.vtkScalarBarActor()
    bar.SetLookupTable(lut)
    bar.SetOrientationToHorizontal()
    bar.SetTitle(f"departure from the bore axis [mm], drawn x{a.magnify:g}")
    bar.SetNumberOfLabels(5)
    bar.GetTitleTextProperty().SetColor(0, 0, 0)
    bar.GetLabelTextProperty().SetColor(0, 0, 0)
    bar.GetTitleTextProperty().SetFontSize(12)
    bar.GetLabelTextProperty().SetFontSize(11)
    bar.SetPosition(0.2, 0.05)
    bar.SetWidth(0.6)
    bar.SetHeight(0.9)
    bar_renderer.AddViewProp(bar)

    window.Render()
    grab = vtk.vtkWindowToImageFilter()
    grab.SetInput(window)
    grab.Update()
    png = vtk.vtkPNGWriter()
    png.SetFileName(out)
    png.SetInputConnection(grab.GetOutputPort())
    png.Write()
    print(out)


if __name__ == "__main__":
    main()
