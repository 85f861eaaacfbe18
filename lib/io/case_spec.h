#pragma once
// CaseSpec: the plain, validated description of a case, as read from a TOML
// file (or built in C++). SI units throughout. Every value here has already been
// range-checked by the reader; nothing downstream re-parses text or re-validates
// input (broken invariants after this point are programming errors).
//
// The key of each field in the case file is given in its comment; docs/case-reference.md
// is the complete reference (every key, unit, default and allowed range).

#include <optional>
#include <string>
#include <vector>

#include "lib/solve/solver.h"

namespace shotdyn {

struct MaterialSpec {
  double youngs_modulus_pa = 0.0;  ///< `E` [Pa], > 0
  double shear_modulus_pa = 0.0;   ///< `G` [Pa], > 0; from `nu` as E / (2 (1 + ν)) when `nu` is given instead
  double density_kg_m3 = 0.0;      ///< `rho` [kg/m³], > 0
};

/// One axial segment of a part: a hollow or solid circular tube.
struct SectionSpec {
  double length_m = 0.0;          ///< `length` [m], > 0
  double outer_diameter_m = 0.0;  ///< `outer_diameter` [m], > 0
  double inner_diameter_m = 0.0;  ///< `inner_diameter` [m], 0 ≤ d_i < d_o; default 0
};

/// Stress-free initial bow of the part's reference axis (belongs to the body).
struct BowSpec {
  enum class Shape { kNone, kHalfSine, kTable };
  Shape shape = Shape::kNone;  ///< `shape` = "none" | "half-sine" | "table"
  double amplitude_y_m = 0.0;  ///< `amplitude_y` [m]: mid-span offset in y for "half-sine"
  double amplitude_z_m = 0.0;  ///< `amplitude_z` [m]
  /// "table": offsets at axial stations (`x`, `y`, `z` arrays of equal length ≥ 2,
  /// `x` strictly increasing, covering [0, part length]); linear interpolation.
  std::vector<double> table_x_m, table_y_m, table_z_m;
};

struct DampingSpec {
  double nodal_linear_per_s = 0.0;   ///< `nodal_linear` [1/s]: c_i = value · m_i on each node's velocity (eq. 2)
  double nodal_angular_per_s = 0.0;  ///< `nodal_angular` [1/s]: c = value · I on each node's angular velocity
  double stiffness_proportional_s = 0.0;  ///< `stiffness_proportional` [s]: β in C = β K on element deformation rates
};

struct PartSpec {
  std::string name;               ///< `name`, unique
  int elements = 0;               ///< `elements`, 1 ≤ N ≤ 100000
  double base_x_m = 0.0;          ///< `base_x` [m]: axial position of the part's rear end (node 0) in G
  MaterialSpec material;          ///< `[part.material]`
  std::vector<SectionSpec> sections;  ///< `[[part.section]]`, rear to front, ≥ 1
  BowSpec bow;                    ///< `[part.bow]`, optional
  DampingSpec damping;            ///< `[part.damping]`, optional
};

/// Total length of a part [m]: the sum of its section lengths. Nodes 0..N are
/// spaced uniformly over it.
[[nodiscard]] inline double PartLength(const PartSpec& part) {
  double length_m = 0.0;
  for (const SectionSpec& section : part.sections) length_m += section.length_m;
  return length_m;
}

/// Reference to one node of one part: by index or by nearest axial station.
struct NodeRef {
  std::string part;               ///< `part` (may be omitted when there is one part)
  std::optional<int> node;        ///< `node`: index 0..N (0 = rear end)
  std::optional<double> x_m;      ///< `x` [m]: axial station from the part's rear end, nearest node
};

struct PinSpec {
  enum class Mode { kPoint, kAxis };      ///< `mode` = "point" (x, y, z held) | "axis" (y, z held on the bore axis)
  enum class Method { kConstraint, kPenalty };  ///< `method` = "constraint" (multipliers) | "penalty" (stiff spring)
  NodeRef at;                     ///< `part`, `node` | `x`
  Mode mode = Mode::kPoint;
  Method method = Method::kConstraint;
  double stiffness_n_m = 0.0;     ///< `stiffness` [N/m], penalty only; 0 = choose from the part's bending stiffness
  double damping_n_s_m = 0.0;     ///< `damping` [N s/m], penalty only, ≥ 0
};

/// Holds one node's spin rate about the bore axis x_G: Ω(t) = rate + accel · t,
/// or a table Ω(t) (linear interpolation, held constant past its ends).
struct SpinDriveSpec {
  NodeRef at;
  double spin_rate_rad_s = 0.0;        ///< `spin_rate` [rad/s]
  double spin_accel_rad_s2 = 0.0;      ///< `spin_acceleration` [rad/s²], default 0
  std::vector<double> table_t_s, table_rate_rad_s;  ///< `table_t`, `table_spin_rate`; replaces the above when given
};

struct InitialSpec {
  double spin_rate_rad_s = 0.0;   ///< `spin_rate` [rad/s] of the whole body about x_G; node velocities Ω e_x × r (paper §3)
  double velocity_x_m_s = 0.0;    ///< `velocity` = [vx, vy, vz] [m/s] added to every node
  double velocity_y_m_s = 0.0;
  double velocity_z_m_s = 0.0;
  /// `angular_velocity` = [wx, wy, wz] [rad/s] (global axes) added to the spin, rigid-body consistent:
  /// node velocities get ω × (r − r_cg).
  double angular_velocity_x_rad_s = 0.0;
  double angular_velocity_y_rad_s = 0.0;
  double angular_velocity_z_rad_s = 0.0;
};

/// A constant force (global axes) on one node, e.g. an end load on a column.
struct NodalForceSpec {
  NodeRef at;
  double fx_n = 0.0, fy_n = 0.0, fz_n = 0.0;  ///< `force` = [fx, fy, fz] [N]
};

struct OutputSpec {
  double interval_s = 0.0;                 ///< `interval` [s], > 0; default t_end / 1000
  /// `nodes` = array of node indices of the first part and/or inline tables { part, node | x }
  /// (equivalently [[output.nodes]] tables); default rear, mid, front of each part.
  std::vector<NodeRef> history_nodes;
  std::vector<double> snapshot_times_s;    ///< `snapshot_times` [s], each in [0, t_end]; stored sorted, duplicates removed
};

struct RunSpec {
  double t_end_s = 0.0;                    ///< `t_end` [s], > 0
  std::string solver = "ida-klu";          ///< `solver`, one of SolverNames()
  std::string spin_reference_part;         ///< `spin_reference` part (default: first part)
  std::optional<int> spin_reference_node;  ///< node index of the spin reference (default: a drive's node, else 0)
};

struct CaseSpec {
  std::string source;        ///< file it was read from, or "<built-in default>"
  std::string title;         ///< `title`
  std::string description;   ///< `description`
  RunSpec run;               ///< `[run]`
  SolverOptions solver;      ///< `[solver]`: rtol, atol_position, atol_velocity, atol_orientation,
                             ///< atol_angular_velocity, max_order, max_steps, initial_step, max_step
  std::vector<PartSpec> parts;          ///< `[[part]]`, ≥ 1
  std::vector<PinSpec> pins;            ///< `[[pin]]`
  std::vector<SpinDriveSpec> drives;    ///< `[[spin_drive]]`
  std::vector<NodalForceSpec> forces;   ///< `[[nodal_force]]`
  InitialSpec initial;                  ///< `[initial]`
  OutputSpec output;                    ///< `[output]`
};

}  // namespace shotdyn
