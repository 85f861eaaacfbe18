// A shot built in C++ code, run with two solvers.
//
// Description: the 30 mm rifled round of cases/rifled_30mm.toml — one steel piece, an
// engraved copper driving band, a bourrelet with 0.1 mm clearance, progressive twist
// (50 calibres per turn at the origin, 28 at the muzzle), the built-in pressure curve —
// is described by filling a shotdyn::CaseSpec field by field, with no TOML anywhere.
// The model is run with two integrators (IDA + KLU, BDF in DAE form, and CVODE + KLU, BDF
// in ODE form) until the shot's base passes the muzzle, and their launch parameters at
// exit are printed side by side. Three checks follow:
//   - physics known without the code: an engraved band makes the shot spin at
//     ω = 2π v_x / L, L = 28 calibres × 0.030 m at the muzzle;
//   - the two solvers agree within what their tolerance (rtol 1e-5) allows;
//   - the hand-built spec is the case file: cases/rifled_30mm.toml (at 12 elements, rtol 1e-5) read with
//     ReadCaseFile gives the same exit velocity and spin with the same solver, and the
//     same values in the fields only `shotdyn run`'s recorder reads.
//
// Sample run:
//   build/examples/shot_in_code_example cases
// (the argument is the cases folder; without it the source tree's cases/ compiled in
// as SHOTDYN_CASES_DIR is used).
// Expected: the base passes the muzzle at t ≈ 3.52 ms at ≈ 970 m/s spinning at ≈ 7250 rad/s
// (≈ 1150 rev/s); the solvers within 1e-7 of each other on velocity and exit time and
// within 1e-4 on spin (less on pitch, yaw and their rates, small quantities held by absolute
// tolerances); spin 2.4e-4 to 3.2e-4 below 2π v_x / L (bound 1e-3); the file and the code
// bit-identical; steps and wall time of each solver (well under a second each); PASS,
// exit 0 (1 on FAIL, 2 on an error).
//
// Steps: 1. build the CaseSpec from named pieces (MakeRun, MakeSolverOptions,
// MakeProjectile, MakeBore, MakeRifling, MakePressure, MakeBands, MakeOutput), filling
// every value the case reader would have filled as a default; 2. build the ShotModel;
// 3. solve with each solver, computing the launch parameters at each output and
// interpolating them to the muzzle crossing, then stop; 4. print the comparison;
// 5. check the twist law, the solvers' agreement and the case file.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <numbers>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "lib/solve/simulate.h"
#include "lib/io/case_reader.h"
#include "lib/io/case_spec.h"
#include "models/output/launch_parameters.h"
#include "models/shot/shot_model.h"
#include "solvers/solver_factory.h"

#ifndef SHOTDYN_CASES_DIR
#define SHOTDYN_CASES_DIR "cases"
#endif

namespace {

// The round's few defining numbers.
constexpr double kCalibre_m = 0.030;
constexpr double kBoreRadius_m = 0.5 * kCalibre_m;
constexpr double kMuzzleX_m = 2.20;              // travel of the base to the muzzle plane
constexpr double kMuzzleTwist_calibres = 28.0;   // calibres per turn at the muzzle
constexpr double kStartTwist_calibres = 50.0;    // at the bore origin
constexpr double kEndTime_s = 6.0e-3;            // upper limit; the run stops at shot exit
const char* const kPartName = "projectile";
const char* const kDrivingBand = "driving";

// ---------------------------------------------------------------------------
// 1. The case, piece by piece. A CaseSpec built in code bypasses lib/io/case_reader.cpp,
// so every default the reader fills in is set here explicitly (marked "reader default").

shotdyn::RunSpec MakeRun() {
  shotdyn::RunSpec run;
  run.t_end_s = kEndTime_s;
  run.solver = "ida-klu";  // recorded only; the example picks its solvers itself
  // Reader default: spin reference = first part; the model takes the node of its first
  // spin drive, else 0 (spin_reference_node / spin_reference_x_m left unset).
  run.spin_reference_part = kPartName;
  run.stop_at_shot_exit = true;  // reader default with a bore
  run.after_exit_s = 0.0;        // reader default
  run.shot_model = shotdyn::RunSpec::ShotModel::kFlexible;
  return run;
}

shotdyn::SolverOptions MakeSolverOptions() {
  shotdyn::SolverOptions o;  // the struct's defaults are the reader's defaults for the rest
  o.rtol = 1.0e-5;                         // [-]
  o.atol_position_m = 1.0e-9;              // [m]
  o.atol_velocity_m_s = 1.0e-5;            // [m/s]
  o.atol_angular_velocity_rad_s = 1.0e-2;  // [rad/s]
  o.max_wall_time_s = 0.0;                 // reader default of `run.wall_clock_limit`: none
  return o;
}

/// A steel tube of three sections, rear to front, on 12 beam elements (120 mm, ~0.42 kg).
shotdyn::PartSpec MakeProjectile() {
  shotdyn::PartSpec p;
  p.name = kPartName;
  p.model = shotdyn::PartSpec::Model::kFlexible;
  p.elements = 12;
  p.base_x_m = 0.0;  // [m] base at the bore origin (reader default)
  const double e_pa = 205.0e9, nu = 0.29;
  p.material.youngs_modulus_pa = e_pa;                    // [Pa]
  p.material.shear_modulus_pa = e_pa / (2.0 * (1.0 + nu));  // [Pa], the reader's G from ν
  p.material.density_kg_m3 = 7850.0;                      // [kg/m³]
  // {length, outer diameter, inner diameter} [m]
  p.sections.push_back({0.030, 0.029, 0.012});  // boat-tail and band seat
  p.sections.push_back({0.045, 0.030, 0.016});  // body (explosive cavity as the bore)
  p.sections.push_back({0.045, 0.020, 0.0});    // ogive, as an equivalent cylinder
  p.damping.stiffness_proportional_s = 1.0e-7;  // [s] β in C = β K
  return p;
}

shotdyn::BoreSpec MakeBore() {
  shotdyn::BoreSpec bore;
  bore.present = true;
  bore.radius_m = kBoreRadius_m;  // [m] land radius
  bore.origin_x_m = 0.0;          // [m] reader default
  bore.muzzle_x_m = kMuzzleX_m;   // [m]
  bore.motion_pivot_x_m = 0.0;    // [m] reader default origin_x (unused: fixed, straight bore)
  return bore;
}

shotdyn::RiflingSpec MakeRifling() {
  shotdyn::RiflingSpec r;
  r.type = shotdyn::RiflingSpec::Type::kEngraved;
  r.twist_calibres = kMuzzleTwist_calibres;
  r.twist_start_calibres = kStartTwist_calibres;
  r.band = kDrivingBand;
  r.coupling_time_s = 1e-6;  // [s] τ, reader default
  return r;
}

/// Built-in curve: 40 MPa at shot start, 360 MPa peak at 0.9 ms, on the bore's area.
shotdyn::PressureSpec MakePressure(const shotdyn::BoreSpec& bore) {
  shotdyn::PressureSpec p;
  p.curve = shotdyn::PressureSpec::Curve::kBuiltIn;
  p.part = kPartName;                                               // reader default: first part
  p.area_m2 = std::numbers::pi * bore.radius_m * bore.radius_m;     // [m²] reader default π r_bore²
  p.peak_pa = 360.0e6;                                              // [Pa]
  p.time_to_peak_s = 0.9e-3;                                        // [s]
  p.shot_start_pa = 40.0e6;                                         // [Pa]
  p.exponent = 2.0;                                                 // reader default
  return p;
}

/// One band; `clearance_m` [m] < 0 is an interference fit. The reader's defaults: part =
/// the first part, band radius = r_bore − clearance, µ_c = µ, the exponent, seat force,
/// smoothing and slip velocity as in BandSpec.
shotdyn::BandSpec MakeBand(const shotdyn::BoreSpec& bore, const char* name, double station_m, double width_m,
                           double clearance_m, double stiffness_n_m, double damping_n_s_m) {
  shotdyn::BandSpec b;
  b.name = name;
  b.part = kPartName;
  b.station_m = station_m;  // [m] from the part's rear end
  b.width_m = width_m;      // [m]
  b.clearance_m = clearance_m;
  b.band_radius_m = bore.radius_m - clearance_m;  // [m]
  b.stiffness = stiffness_n_m;                    // [N/m] (exponent 1)
  b.exponent = 1.0;
  b.damping_n_s_m = damping_n_s_m;                // [N s/m]
  b.friction = 0.05;                              // [-] axial
  b.friction_circumferential = b.friction;        // [-]
  b.seat_force_n = 0.0;                           // [N]
  b.offset_y_m = 2.0e-5;                          // [m] band centre 20 µm off the principal axis
  b.offset_z_m = 0.0;
  b.smoothing_m = 1e-7;                           // [m]
  b.slip_velocity_m_s = 0.1;                      // [m/s]
  return b;
}

std::vector<shotdyn::BandSpec> MakeBands(const shotdyn::BoreSpec& bore) {
  // Engraved copper driving band at the rear: 0.1 mm interference, tilted 1 mrad about z_L.
  shotdyn::BandSpec driving = MakeBand(bore, kDrivingBand, 0.015, 0.010, -1.0e-4, 5.0e8, 2.0e3);
  driving.tilt_stiffness_n_m_rad = 2.0e3;  // [N m/rad]
  driving.tilt_y_rad = 0.0;
  driving.tilt_z_rad = 1.0e-3;  // [rad]
  // Bourrelet ahead: 0.1 mm radial clearance.
  shotdyn::BandSpec bourrelet = MakeBand(bore, "bourrelet", 0.070, 0.008, 1.0e-4, 1.0e8, 1.0e3);
  return {driving, bourrelet};
}

/// Reader defaults otherwise: history nodes rear, middle and front of each part. The
/// interval is the case file's 5 µs (the reader's default would be t_end / 1000).
shotdyn::OutputSpec MakeOutput(const shotdyn::PartSpec& part) {
  shotdyn::OutputSpec out;
  out.interval_s = 5.0e-6;  // [s]
  for (int node : {0, part.elements / 2, part.elements}) out.history_nodes.push_back({part.name, node, std::nullopt});
  return out;
}

shotdyn::CaseSpec MakeRifled30mmCase() {
  shotdyn::CaseSpec spec;
  spec.source = "<built in C++: shot_in_code_example>";
  spec.title = "30 mm rifled round, progressive twist, engraved driving band";
  spec.run = MakeRun();
  spec.solver = MakeSolverOptions();
  spec.parts.push_back(MakeProjectile());
  spec.bore = MakeBore();
  spec.rifling = MakeRifling();
  spec.pressure = MakePressure(spec.bore);
  spec.bands = MakeBands(spec.bore);
  spec.gravity = {0.0, -9.81, 0.0};  // [m/s²]
  spec.initial = shotdyn::InitialSpec{};  // at rest, no spin, seated in the bore (reader defaults)
  spec.output = MakeOutput(spec.parts.front());
  return spec;
}

// ---------------------------------------------------------------------------
// 3. A run to shot exit.

struct ExitRun {
  std::string solver;
  shotdyn::SolverSummary summary;
  bool exited = false;
  shotdyn::LaunchState at_exit;
};

/// The output grid of `shotdyn run` (apps/shotdyn/run_command.cpp): every interval to t_end.
std::vector<double> OutputTimes(const shotdyn::CaseSpec& spec) {
  const double dt = spec.output.interval_s;
  const long n = std::max(1L, static_cast<long>(std::ceil(spec.run.t_end_s / dt - 1e-9)));
  std::vector<double> times;
  for (long i = 1; i <= n; ++i) times.push_back(std::min(spec.run.t_end_s, static_cast<double>(i) * dt));
  return times;
}

/// Integrates `spec` with `solver_name` until the base passes the muzzle; the launch
/// state there is interpolated between the two outputs that bracket the crossing, as
/// models/output/recorder.cpp does.
ExitRun RunToShotExit(const shotdyn::CaseSpec& spec, const std::string& solver_name) {
  const shotdyn::ShotModel model(spec);  // 2.
  const shotdyn::LaunchParameters launch(model);
  const std::vector<double> times = OutputTimes(spec);
  const double muzzle_x_m = spec.bore.muzzle_x_m;

  ExitRun run;
  run.solver = solver_name;
  bool have_previous = false;
  shotdyn::LaunchState previous;
  auto solver = shotdyn::CreateSolver(solver_name, spec.solver);
  if (const std::string why = solver->Refusal(model); !why.empty())
    throw std::runtime_error("solver " + solver_name + " cannot take this case: " + why);
  run.summary = shotdyn::Simulate(model, *solver, times,
                              [&](double t, std::span<const double> y, std::span<const double> yp) {
                                const shotdyn::LaunchState now = launch.Compute(t, y, yp);
                                if (have_previous && now.base_x_m >= muzzle_x_m) {
                                  const double f = std::clamp((muzzle_x_m - previous.base_x_m) /
                                                                  (now.base_x_m - previous.base_x_m),
                                                              0.0, 1.0);
                                  run.at_exit = launch.Interpolate(previous, now, f);
                                  run.exited = true;
                                  return false;  // stop: nothing after exit is needed
                                }
                                previous = now;
                                have_previous = true;
                                return true;
                              });
  return run;
}

bool RanToExit(const ExitRun& r) {
  return r.exited && (r.summary.Succeeded() || r.summary.reason == shotdyn::TerminationReason::kStoppedByObserver);
}

/// |a − b| relative to the larger magnitude (0 when both are 0).
double RelativeDifference(double a, double b) {
  const double scale = std::max(std::abs(a), std::abs(b));
  return scale > 0.0 ? std::abs(a - b) / scale : 0.0;
}

// ---------------------------------------------------------------------------
// 4. The comparison table.

struct Row {
  const char* name;
  const char* unit;
  double scale;  // SI value × scale = the printed value
  double shotdyn::LaunchState::*field;
};

const Row kRows[] = {
    {"exit time", "ms", 1e3, &shotdyn::LaunchState::t_s},
    {"velocity", "m/s", 1.0, &shotdyn::LaunchState::axial_velocity_m_s},
    {"spin", "rad/s", 1.0, &shotdyn::LaunchState::spin_rate_rad_s},
    {"pitch", "mrad", 1e3, &shotdyn::LaunchState::pitch_rad},
    {"yaw", "mrad", 1e3, &shotdyn::LaunchState::yaw_rad},
    {"pitch rate", "rad/s", 1.0, &shotdyn::LaunchState::pitch_rate_rad_s},
    {"yaw rate", "rad/s", 1.0, &shotdyn::LaunchState::yaw_rate_rad_s},
    {"bounce velocity y", "m/s", 1.0, &shotdyn::LaunchState::bounce_velocity_y_m_s},
    {"bounce velocity z", "m/s", 1.0, &shotdyn::LaunchState::bounce_velocity_z_m_s},
};

void PrintComparison(const ExitRun& a, const ExitRun& b) {
  std::printf("\nlaunch parameters at shot exit (base at the muzzle, x = %.3f m)\n", kMuzzleX_m);
  std::printf("%-18s %-6s %16s %16s %12s\n", "", "", a.solver.c_str(), b.solver.c_str(), "rel. diff.");
  for (const Row& row : kRows) {
    const double va = a.at_exit.*row.field, vb = b.at_exit.*row.field;
    std::printf("%-18s %-6s %16.9g %16.9g %12.3g\n", row.name, row.unit, row.scale * va, row.scale * vb,
                RelativeDifference(va, vb));
  }
  std::printf("%-18s %-6s %16ld %16ld\n", "steps", "", a.summary.steps, b.summary.steps);
  std::printf("%-18s %-6s %16.3f %16.3f\n", "wall time", "s", a.summary.wall_time_s, b.summary.wall_time_s);
}

// ---------------------------------------------------------------------------
// 5. Checks, each printed as PASS or FAIL.

class Report {
 public:
  void Check(bool ok, const std::string& what, double value, double limit) {
    failures_ += ok ? 0 : 1;
    std::printf("%s  %s: %.3g (limit %.3g)\n", ok ? "PASS" : "FAIL", what.c_str(), value, limit);
  }
  [[nodiscard]] bool Passed() const { return failures_ == 0; }

 private:
  int failures_ = 0;
};

/// ω = 2π v_x / L at the muzzle's twist L = 28 calibres × 0.030 m = 0.84 m.
///
/// Tolerance. The spin lags the grooves for two reasons, both making ω smaller than 2π v_x / L:
///  - the coupling's lag s = −τ d(k v)/dt, relative τ (a / v + v k′ / k): with the progressive
///    twist k′ / k = (1 − 28/50) / 2.2 m = 0.2 /m at the muzzle, v ≈ 970 m/s and a ≈ 2.7e4 m/s²,
///    1e-6 s × (194 + 28) /s ≈ 2.2e-4 (the twist's growth, not the acceleration, dominates);
///  - the band, 15 mm ahead of the base, leaves the muzzle first and the grooves let go of the
///    spin while the gas still pushes the shot: v_x grows by Δv ≤ p A Δx / (m v) with p ≤ 16.6 MPa
///    (the built-in curve 15 µs before exit), A = π (0.015 m)², Δx = 0.015 m, m = 0.419 kg from
///    the sections' volumes × ρ: Δv / v ≤ 4.5e-4.
/// So −6.7e-4 ≲ ω / (2π v_x / L) − 1 ≤ 0, plus the integration error (≲ 1e-4, below); 1e-3
/// holds that and still fails a twist one calibre off (3.6 %) or the origin's 50 calibres (44 %).
/// Measured: −2.40e-4 with ida-klu, −3.18e-4 with cvode-klu (−2.40e-4 at rtol 1e-9).
void CheckTwistLaw(Report& report, const ExitRun& r) {
  const double twist_length_m = kMuzzleTwist_calibres * kCalibre_m;
  const double engraved_rad_s = 2.0 * std::numbers::pi * r.at_exit.axial_velocity_m_s / twist_length_m;
  const double deviation = r.at_exit.spin_rate_rad_s / engraved_rad_s - 1.0;
  std::printf("%-9s spin %.7g rad/s, 2 pi v_x / L = %.7g rad/s, spin / (2 pi v_x / L) - 1 = %.3g\n", r.solver.c_str(),
              r.at_exit.spin_rate_rad_s, engraved_rad_s, deviation);
  report.Check(std::abs(deviation) <= 1e-3, r.solver + ": |spin / (2 pi v_x / L) - 1|", std::abs(deviation), 1e-3);
}

/// The two solvers agree. Both are BDF (order ≤ 2) with the same error test, rtol = 1e-5.
///  - Velocity and exit time follow the pressure-driven, non-stiff translation, whose global
///    error stays below rtol: bound rtol = 1e-5. Measured differences 4.8e-9 and 8.2e-8 (both
///    solvers are 1.6e-6 from a run at rtol 1e-9 on velocity: the error they share).
///  - The exit spin is set while the coupling lets go over the last ~15 mm, where the problem
///    turns from stiff (τ = 1 µs) to free and each step's error in ω_x, allowed up to
///    rtol |ω| + atol ≈ 0.08 rad/s, is no longer damped by the coupling; a few of these add up.
///    Measured: 7.85e-5 (0.57 rad/s: ida-klu is 5e-7 from the rtol 1e-9 run, cvode-klu
///    7.9e-5); the difference falls with rtol (2.2e-6 at 1e-7, 6e-8 at 1e-9), so it is
///    integration error, not a difference between the solvers' models. Bound 30 rtol = 3e-4.
///  - Pitch, yaw, their rates and the bounce velocity are small quantities (0.2 rad/s against
///    node angular velocities of 7e3 rad/s) whose error is set by the absolute tolerances and
///    accumulates over ~4000 steps; measured 0.03–1 % apart, printed and not checked.
void CheckAgreement(Report& report, const ExitRun& a, const ExitRun& b) {
  const struct {
    const char* name;
    double shotdyn::LaunchState::*field;
    double bound;
  } checks[] = {{"velocity", &shotdyn::LaunchState::axial_velocity_m_s, 1e-5},
                {"exit time", &shotdyn::LaunchState::t_s, 1e-5},
                {"spin", &shotdyn::LaunchState::spin_rate_rad_s, 3e-4}};
  for (const auto& c : checks) {
    const double d = RelativeDifference(a.at_exit.*c.field, b.at_exit.*c.field);
    report.Check(d <= c.bound, a.solver + " vs " + b.solver + ": relative difference in " + c.name, d, c.bound);
  }
}

/// The case file read by ReadCaseFile against the spec built here, with the same solver. When
/// every field matches, the model, its residual and the solver's steps are the same operations
/// on the same numbers, so the results are bit-identical; 1e-9 is far below the effect of any
/// field that differs: the error-controlled step sequence amplifies a change, and a bourrelet
/// damping 1e-9 relative off was measured to move the exit velocity by 3e-7 and the spin by
/// 2e-5. The fields only `shotdyn run`'s recorder reads (history nodes, snapshot times, spin
/// reference, stop at exit) cannot show in the results, so they are compared directly.
void CheckAgainstFile(Report& report, const ExitRun& from_file, const ExitRun& from_code) {
  const double dv = RelativeDifference(from_file.at_exit.axial_velocity_m_s, from_code.at_exit.axial_velocity_m_s);
  const double dw = RelativeDifference(from_file.at_exit.spin_rate_rad_s, from_code.at_exit.spin_rate_rad_s);
  std::printf("case file (%s): exit velocity %.17g m/s, spin %.17g rad/s\n", from_file.solver.c_str(),
              from_file.at_exit.axial_velocity_m_s, from_file.at_exit.spin_rate_rad_s);
  std::printf("C++ code  (%s): exit velocity %.17g m/s, spin %.17g rad/s\n", from_code.solver.c_str(),
              from_code.at_exit.axial_velocity_m_s, from_code.at_exit.spin_rate_rad_s);
  report.Check(dv <= 1e-9, "file vs code: relative difference in exit velocity", dv, 1e-9);
  report.Check(dw <= 1e-9, "file vs code: relative difference in exit spin", dw, 1e-9);
}

void CheckRecorderFields(Report& report, const shotdyn::CaseSpec& file, const shotdyn::CaseSpec& code) {
  auto same_nodes = [](const std::vector<shotdyn::NodeRef>& a, const std::vector<shotdyn::NodeRef>& b) {
    return std::equal(a.begin(), a.end(), b.begin(), b.end(), [](const shotdyn::NodeRef& x, const shotdyn::NodeRef& y) {
      return x.part == y.part && x.node == y.node && x.x_m == y.x_m;
    });
  };
  const int differing = (!same_nodes(file.output.history_nodes, code.output.history_nodes)) +
                        (file.output.snapshot_times_s != code.output.snapshot_times_s) +
                        (file.run.spin_reference_part != code.run.spin_reference_part) +
                        (file.run.spin_reference_node != code.run.spin_reference_node) +
                        (file.run.spin_reference_x_m != code.run.spin_reference_x_m) +
                        (file.run.stop_at_shot_exit != code.run.stop_at_shot_exit) +
                        (file.run.after_exit_s != code.run.after_exit_s);
  report.Check(differing == 0, "file vs code: recorder-only fields that differ", differing, 0);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 2) {
    std::fprintf(stderr, "usage: %s [CASES_DIR]\n", argv[0]);
    return 2;
  }
  const std::string cases_dir = argc == 2 ? argv[1] : SHOTDYN_CASES_DIR;
  try {
    const shotdyn::CaseSpec spec = MakeRifled30mmCase();  // 1.
    std::printf("%s (built in C++)\n", spec.title.c_str());

    std::vector<ExitRun> runs;  // 2., 3.
    for (const char* solver_name : {"ida-klu", "cvode-klu"}) {
      runs.push_back(RunToShotExit(spec, solver_name));
      const ExitRun& r = runs.back();
      if (!RanToExit(r)) {
        std::printf("FAIL  %s did not reach shot exit: %s\n", solver_name, r.summary.message.c_str());
        return 1;
      }
    }
    const ExitRun& ida = runs[0];
    const ExitRun& cvode = runs[1];
    PrintComparison(ida, cvode);  // 4.
    std::printf("\n");

    Report report;  // 5.
    CheckTwistLaw(report, ida);
    CheckTwistLaw(report, cvode);
    CheckAgreement(report, ida, cvode);

    const std::string path = cases_dir + "/rifled_30mm.toml";
    // The file ships the converged 96 elements at rtol 1e-8 (docs/firing.md §9); this example
    // builds the round at 12 elements, rtol 1e-5, so it reads the file at those two settings.
    const shotdyn::CaseSpec file_spec =
        shotdyn::ReadCaseFile(path, shotdyn::SolverNames(), {{"part.projectile.elements", "12"}, {"solver.rtol", "1e-5"}});
    const ExitRun from_file = RunToShotExit(file_spec, ida.solver);
    if (!RanToExit(from_file)) {
      std::printf("FAIL  %s did not reach shot exit: %s\n", path.c_str(), from_file.summary.message.c_str());
      return 1;
    }
    CheckAgainstFile(report, from_file, ida);
    CheckRecorderFields(report, file_spec, spec);

    std::printf("%s\n", report.Passed() ? "PASS" : "FAIL");
    return report.Passed() ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "shot_in_code_example: error: %s\n", e.what());
    return 2;
  }
}
