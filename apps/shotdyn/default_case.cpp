#include "apps/shotdyn/default_case.h"

namespace shotdyn {

std::string_view DefaultCaseToml() {
  return R"toml(
title = "Whirling of a bowed, pin-pinned steel rod driven at its first critical speed"
description = """
The paper's first validation (section 3, Figs 1-3): a thin steel rod, 1.0 m long and
10 mm in diameter, pinned at both ends on the bore axis, with a stress-free half-sine
bow of 1 mm at mid-span, driven at a constant 20.3 Hz -- its analytic first whirling
speed (pi / (2 L^2)) sqrt(EI / rho A). Initial conditions as in the paper: the whole rod
spins and each node moves at spin x offset. At the critical speed the mid-span orbit
grows steadily (about delta0 * Omega * t / 2 for an undamped bowed shaft).
"""

[run]
t_end = 1.0
solver = "ida-klu"

[solver]
rtol = 1e-6

[[part]]
name = "rod"
elements = 50
[part.material]
E = 210e9
nu = 0.3
rho = 7850
[[part.section]]
length = 1.0
outer_diameter = 0.010
[part.bow]
shape = "half-sine"
amplitude_y = 1.0e-3

[[pin]]
part = "rod"
node = 0
mode = "point"
[[pin]]
part = "rod"
x = 1.0
mode = "axis"

[[spin_drive]]
part = "rod"
node = 0
spin_rate = 127.549   # rad/s = 20.3 Hz

[initial]
spin_rate = 127.549

[output]
interval = 1.0e-3
nodes = [0, 25, 50]
snapshot_times = [0.5, 1.0]
)toml";
}

}  // namespace shotdyn
