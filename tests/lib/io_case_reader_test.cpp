// Case reader: a complete case parses to the values written in it, omitted keys
// get their documented defaults, and errors name file, key and line.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "lib/io/case_reader.h"
#include "lib/io/input_error.h"

namespace shotdyn {
namespace {

const std::vector<std::string> kSolvers = {"ida-klu", "ida-dense"};
const std::string kGoodCases = std::string(SHOTDYN_TEST_DATA_DIR) + "/cases/good";
const std::string kFullCase = kGoodCases + "/full.toml";

// One part, only required keys.
constexpr const char* kMinimal = R"(
[run]
t_end = 0.02

[[part]]
name = "rod"
elements = 9

[part.material]
E = 2e11
nu = 0.25
rho = 7800

[[part.section]]
length = 0.5
outer_diameter = 0.02
)";

CaseSpec ReadMinimalWith(const std::string& extra) {
  return ReadCaseString(std::string(kMinimal) + extra, "minimal.toml", kSolvers);
}

// Runs `read` and returns the InputError it must throw.
template <class Read>
InputError ErrorOf(Read read) {
  try {
    read();
  } catch (const InputError& error) {
    return error;
  }
  ADD_FAILURE() << "no InputError thrown";
  return InputError("", "", 0, "");
}

// An interface cannot join a rigid part (its links interpolate along the outer part's beam
// elements): refused at the interface's key, unless the whole shot is fused rigid, which
// ignores interfaces.
TEST(CaseReader, InterfaceRefusesARigidPartUnlessTheShotIsRigid) {
  const InputError error =
      ErrorOf([] { (void)ReadCaseFile(kFullCase, kSolvers, {ParseOverride("part.sabot.model=\"rigid\"")}); });
  EXPECT_EQ(error.key(), "interface[0].outer");
  EXPECT_NE(std::string(error.what()).find("an interface cannot join a rigid part"), std::string::npos) << error.what();
  const CaseSpec fused = ReadCaseFile(kFullCase, kSolvers,
                                      {ParseOverride("part.sabot.model=\"rigid\""), ParseOverride("run.shot_model=\"rigid\"")});
  EXPECT_EQ(fused.parts[1].model, PartSpec::Model::kRigid);
  EXPECT_EQ(fused.interfaces.size(), 1U);
}

TEST(CaseReader, FullCaseHasTheValuesWrittenInIt) {
  const CaseSpec spec = ReadCaseFile(kFullCase, kSolvers);
  EXPECT_EQ(spec.source, kFullCase);
  EXPECT_EQ(spec.title, "Full example");
  EXPECT_EQ(spec.description, "Every key of the case format");

  EXPECT_EQ(spec.run.t_end_s, 0.01);
  EXPECT_EQ(spec.run.solver, "ida-dense");
  EXPECT_EQ(spec.run.spin_reference_part, "body");
  EXPECT_EQ(spec.run.spin_reference_node, 0);

  EXPECT_EQ(spec.solver.rtol, 1e-5);
  EXPECT_EQ(spec.solver.atol_position_m, 1e-10);
  EXPECT_EQ(spec.solver.atol_velocity_m_s, 1e-7);
  EXPECT_EQ(spec.solver.atol_orientation, 1e-8);
  EXPECT_EQ(spec.solver.atol_angular_velocity_rad_s, 1e-4);
  EXPECT_EQ(spec.solver.max_order, 4);
  EXPECT_EQ(spec.solver.max_steps, 200000);
  EXPECT_EQ(spec.solver.max_wall_time_s, 3600.0);  // from run.wall_clock_limit
  EXPECT_EQ(spec.solver.initial_step_s, 1e-8);
  EXPECT_EQ(spec.solver.max_step_s, 1e-5);
  EXPECT_EQ(spec.solver.rho_infinity, 0.7);
  EXPECT_EQ(spec.solver.fixed_step_s, 2e-6);
  EXPECT_EQ(spec.solver.atol_multiplier, 1e-3);
  EXPECT_EQ(spec.solver.newton_tolerance, 0.01);
  EXPECT_EQ(spec.solver.jacobian_max_turn_rad, 0.05);
  EXPECT_EQ(spec.solver.newton_min_iterations, 2);

  ASSERT_EQ(spec.parts.size(), 2U);
  const PartSpec& body = spec.parts[0];
  EXPECT_EQ(body.name, "body");
  EXPECT_EQ(body.elements, 40);
  EXPECT_EQ(body.base_x_m, 0.0);
  EXPECT_EQ(body.material.youngs_modulus_pa, 2.1e11);
  EXPECT_EQ(body.material.shear_modulus_pa, 2.1e11 / (2.0 * 1.3));  // G = E / (2 (1 + ν)), same operations
  EXPECT_EQ(body.material.density_kg_m3, 7850.0);
  ASSERT_EQ(body.sections.size(), 2U);
  EXPECT_EQ(body.sections[0].length_m, 0.2);
  EXPECT_EQ(body.sections[0].outer_diameter_m, 0.03);
  EXPECT_EQ(body.sections[0].inner_diameter_m, 0.01);
  EXPECT_EQ(body.sections[1].length_m, 0.3);
  EXPECT_EQ(body.sections[1].inner_diameter_m, 0.0);
  EXPECT_EQ(PartLength(body), 0.2 + 0.3);
  EXPECT_EQ(body.bow.shape, BowSpec::Shape::kTable);
  EXPECT_EQ(body.bow.table_x_m, (std::vector<double>{0.0, 0.25, 0.5}));
  EXPECT_EQ(body.bow.table_y_m, (std::vector<double>{0.0, 1e-4, 0.0}));
  EXPECT_EQ(body.bow.table_z_m, (std::vector<double>{0.0, 0.0, 0.0}));  // omitted column = zeros
  EXPECT_EQ(body.damping.nodal_linear_per_s, 1.5);
  EXPECT_EQ(body.damping.nodal_angular_per_s, 2.0);
  EXPECT_EQ(body.damping.stiffness_proportional_s, 1e-6);

  const PartSpec& sabot = spec.parts[1];
  EXPECT_EQ(sabot.name, "sabot");
  EXPECT_EQ(sabot.base_x_m, 0.3);
  EXPECT_EQ(body.model, PartSpec::Model::kFlexible);
  EXPECT_EQ(sabot.model, PartSpec::Model::kFlexible);
  EXPECT_EQ(sabot.material.shear_modulus_pa, 2.6e10);  // G given directly
  EXPECT_EQ(sabot.bow.shape, BowSpec::Shape::kHalfSine);
  EXPECT_EQ(sabot.bow.amplitude_y_m, 2e-5);
  EXPECT_EQ(sabot.bow.amplitude_z_m, -1e-5);
  EXPECT_EQ(sabot.damping.nodal_linear_per_s, 0.0);

  ASSERT_EQ(spec.pins.size(), 2U);
  EXPECT_EQ(spec.pins[0].at.part, "body");
  EXPECT_EQ(spec.pins[0].at.node, 0);
  EXPECT_FALSE(spec.pins[0].at.x_m.has_value());
  EXPECT_EQ(spec.pins[0].mode, PinSpec::Mode::kPoint);
  EXPECT_EQ(spec.pins[0].method, PinSpec::Method::kConstraint);
  EXPECT_EQ(spec.pins[1].at.x_m, 0.26);
  EXPECT_FALSE(spec.pins[1].at.node.has_value());  // a station: the model meshes a node there
  EXPECT_EQ(spec.pins[1].mode, PinSpec::Mode::kAxis);
  EXPECT_EQ(spec.pins[1].method, PinSpec::Method::kPenalty);
  EXPECT_EQ(spec.pins[1].stiffness_n_m, 1e8);
  EXPECT_EQ(spec.pins[1].damping_n_s_m, 50.0);

  ASSERT_EQ(spec.drives.size(), 2U);
  EXPECT_EQ(spec.drives[0].at.node, 0);
  EXPECT_EQ(spec.drives[0].spin_rate_rad_s, 100.0);
  EXPECT_EQ(spec.drives[0].spin_accel_rad_s2, 5e4);
  EXPECT_TRUE(spec.drives[0].table_t_s.empty());
  EXPECT_EQ(spec.drives[1].at.part, "sabot");
  EXPECT_EQ(spec.drives[1].at.x_m, 0.1);  // the sabot's front end, a node of the mesh
  EXPECT_FALSE(spec.drives[1].at.node.has_value());
  EXPECT_EQ(spec.drives[1].table_t_s, (std::vector<double>{0.0, 0.005, 0.01}));
  EXPECT_EQ(spec.drives[1].table_rate_rad_s, (std::vector<double>{0.0, 200.0, 250.0}));

  ASSERT_EQ(spec.forces.size(), 1U);
  EXPECT_EQ(spec.forces[0].at.node, 40);
  EXPECT_EQ(spec.forces[0].fx_n, -1000.0);
  EXPECT_EQ(spec.forces[0].fy_n, 0.0);
  EXPECT_EQ(spec.forces[0].fz_n, 5.5);
  EXPECT_EQ(spec.forces[0].mx_n_m, 0.0);
  EXPECT_EQ(spec.forces[0].my_n_m, 2.5);
  EXPECT_EQ(spec.forces[0].mz_n_m, -1.0);

  EXPECT_EQ(spec.initial.spin_rate_rad_s, 10.0);
  EXPECT_EQ(spec.initial.velocity_x_m_s, 1.0);
  EXPECT_EQ(spec.initial.velocity_y_m_s, 0.0);
  EXPECT_EQ(spec.initial.angular_velocity_y_rad_s, 0.5);
  EXPECT_EQ(spec.initial.angular_velocity_z_rad_s, -0.25);

  EXPECT_EQ(spec.output.interval_s, 1e-4);
  EXPECT_EQ(spec.output.snapshot_times_s, (std::vector<double>{0.0, 0.005, 0.01}));  // sorted, duplicate dropped
  EXPECT_TRUE(spec.output.paraview);
  EXPECT_EQ(spec.sensitivity.params, (std::vector<std::string>{"part.body.material.E", "band.front.stiffness"}));
  EXPECT_FALSE(spec.sensitivity.error_test);
  ASSERT_EQ(spec.output.history_nodes.size(), 4U);
  EXPECT_EQ(spec.output.history_nodes[0].part, "body");  // integer items: the first part
  EXPECT_EQ(spec.output.history_nodes[1].node, 20);
  EXPECT_EQ(spec.output.history_nodes[2].part, "sabot");
  EXPECT_EQ(spec.output.history_nodes[2].node, 10);
  EXPECT_EQ(spec.output.history_nodes[3].x_m, 0.5);
  EXPECT_FALSE(spec.output.history_nodes[3].node.has_value());  // the model's nearest node

  EXPECT_TRUE(spec.run.stop_at_shot_exit);
  EXPECT_EQ(spec.run.after_exit_s, 1e-3);

  const BoreSpec& bore = spec.bore;
  EXPECT_TRUE(bore.present);
  EXPECT_EQ(bore.radius_m, 0.0201);
  EXPECT_EQ(bore.origin_x_m, -0.1);
  EXPECT_EQ(bore.muzzle_x_m, 4.5);
  EXPECT_EQ(bore.profile_file, kGoodCases + "/bore_profile.csv");  // resolved against the case file's folder
  EXPECT_EQ(bore.profile_x_m, (std::vector<double>{-0.1, 2.0, 4.5}));
  EXPECT_EQ(bore.profile_y_m, (std::vector<double>{0.0, -1e-4, -3e-4}));
  EXPECT_EQ(bore.profile_z_m, (std::vector<double>{0.0, 2e-5, 0.0}));
  EXPECT_EQ(bore.motion_file, kGoodCases + "/bore_motion.csv");
  EXPECT_EQ(bore.motion_t_s, (std::vector<double>{0.0, 0.005, 0.01}));
  EXPECT_EQ(bore.motion_y_m, (std::vector<double>{0.0, 1e-5, 3e-5}));
  EXPECT_EQ(bore.motion_z_m, (std::vector<double>{0.0, 0.0, -1e-5}));
  EXPECT_EQ(bore.motion_pitch_rad, (std::vector<double>{0.0, 2e-4, 5e-4}));
  EXPECT_EQ(bore.motion_yaw_rad, (std::vector<double>{0.0, -1e-4, -2e-4}));
  EXPECT_EQ(bore.motion_pivot_x_m, 1.2);

  EXPECT_EQ(spec.rifling.type, RiflingSpec::Type::kEngraved);
  EXPECT_EQ(spec.rifling.twist_calibres, 25.0);
  EXPECT_EQ(spec.rifling.twist_start_calibres, 50.0);
  EXPECT_EQ(spec.rifling.band, "driving");
  EXPECT_EQ(spec.rifling.coupling_time_s, 2e-6);

  const PressureSpec& pressure = spec.pressure;
  EXPECT_EQ(pressure.curve, PressureSpec::Curve::kBuiltIn);
  EXPECT_EQ(pressure.part, "body");
  EXPECT_EQ(pressure.area_m2, 1.2e-3);
  EXPECT_EQ(pressure.peak_pa, 4e8);
  EXPECT_EQ(pressure.time_to_peak_s, 2e-3);
  EXPECT_EQ(pressure.shot_start_pa, 3e7);
  EXPECT_EQ(pressure.exponent, 3.0);
  EXPECT_TRUE(pressure.table_file.empty());

  ASSERT_EQ(spec.distributed_forces.size(), 1U);
  EXPECT_EQ(spec.distributed_forces[0].part, "sabot");
  EXPECT_EQ(spec.distributed_forces[0].force_per_length_n_m, 1e5);
  EXPECT_EQ(spec.distributed_forces[0].table_t_s, (std::vector<double>{0.0, 1e-3, 5e-3}));
  EXPECT_EQ(spec.distributed_forces[0].table_scale, (std::vector<double>{0.0, 1.0, 0.5}));

  ASSERT_EQ(spec.bands.size(), 2U);
  const BandSpec& driving = spec.bands[0];
  EXPECT_EQ(driving.name, "driving");
  EXPECT_EQ(driving.part, "body");
  EXPECT_EQ(driving.station_m, 0.05);
  EXPECT_EQ(driving.width_m, 0.01);
  EXPECT_EQ(driving.clearance_m, -5e-5);
  EXPECT_EQ(driving.band_radius_m, 0.0201 - -5e-5);  // r_bore − c, same operations
  EXPECT_EQ(driving.stiffness, 2e9);
  EXPECT_EQ(driving.exponent, 1.5);
  EXPECT_EQ(driving.damping_n_s_m, 300.0);
  EXPECT_EQ(driving.tilt_stiffness_n_m_rad, 4e4);
  EXPECT_EQ(driving.friction, 0.1);
  EXPECT_EQ(driving.friction_circumferential, 0.2);
  EXPECT_EQ(driving.seat_force_n, 1e4);
  EXPECT_EQ(driving.tilt_y_rad, 1e-3);
  EXPECT_EQ(driving.tilt_z_rad, 0.0);
  EXPECT_EQ(driving.offset_y_m, 0.0);
  EXPECT_EQ(driving.offset_z_m, 2e-5);
  EXPECT_EQ(driving.smoothing_m, 2e-6);
  EXPECT_EQ(driving.slip_velocity_m_s, 0.05);
  const BandSpec& front = spec.bands[1];
  EXPECT_EQ(front.part, "sabot");
  EXPECT_EQ(front.band_radius_m, 0.0199);
  EXPECT_EQ(front.clearance_m, 0.0201 - 0.0199);  // from `radius`

  ASSERT_EQ(spec.interfaces.size(), 1U);
  const InterfaceSpec& coupling = spec.interfaces[0];
  EXPECT_EQ(coupling.outer, "sabot");
  EXPECT_EQ(coupling.inner, "body");
  EXPECT_EQ(coupling.from_x_m, 0.31);
  EXPECT_EQ(coupling.to_x_m, 0.39);
  EXPECT_EQ(coupling.radial_stiffness, 1e10);
  EXPECT_EQ(coupling.exponent, 1.0);
  EXPECT_EQ(coupling.axial_stiffness, 5e9);
  EXPECT_EQ(coupling.torsional_stiffness, 1e5);
  EXPECT_EQ(coupling.damping_time_s, 1e-6);

  EXPECT_EQ(spec.gravity.gx, 0.0);
  EXPECT_EQ(spec.gravity.gy, -9.81);
  EXPECT_EQ(spec.gravity.gz, 0.0);
}

TEST(CaseReader, PressureTableAgainstTravelWithDefaultPartAndArea) {
  const CaseSpec spec = ReadCaseFile(kGoodCases + "/pressure_table.toml", kSolvers);
  const PressureSpec& pressure = spec.pressure;
  EXPECT_EQ(pressure.curve, PressureSpec::Curve::kTable);
  EXPECT_EQ(pressure.against, PressureSpec::Against::kTravel);
  EXPECT_EQ(pressure.part, "shot");
  EXPECT_EQ(pressure.area_m2, std::numbers::pi * 0.02 * 0.02);  // π r_bore²
  EXPECT_EQ(pressure.table_file, kGoodCases + "/pressure_travel.csv");
  EXPECT_EQ(pressure.table_x, (std::vector<double>{0.0, 0.5, 2.0, 4.6}));
  EXPECT_EQ(pressure.table_p_pa, (std::vector<double>{5e7, 4e8, 2e8, 5e7}));
  EXPECT_EQ(pressure.peak_pa, 0.0);
  EXPECT_EQ(spec.rifling.type, RiflingSpec::Type::kSmooth);
  EXPECT_EQ(spec.bore.origin_x_m, 0.0);
  EXPECT_TRUE(spec.bore.profile_file.empty());
  EXPECT_TRUE(spec.bore.motion_file.empty());
}

TEST(CaseReader, OmittedKeysGetTheirDefaults) {
  const CaseSpec spec = ReadMinimalWith("");
  const SolverOptions defaults;
  EXPECT_EQ(spec.source, "minimal.toml");
  EXPECT_EQ(spec.title, "");
  EXPECT_EQ(spec.run.solver, "ida-klu");
  EXPECT_EQ(spec.run.spin_reference_part, "rod");
  EXPECT_FALSE(spec.run.spin_reference_node.has_value());  // the model's default (a drive's node, else 0)
  EXPECT_EQ(spec.solver.rtol, defaults.rtol);
  EXPECT_EQ(spec.solver.atol_position_m, defaults.atol_position_m);
  EXPECT_EQ(spec.solver.max_order, defaults.max_order);
  EXPECT_EQ(spec.solver.max_wall_time_s, 0.0);  // no wall-clock limit unless asked
  EXPECT_EQ(spec.solver.max_steps, defaults.max_steps);
  EXPECT_EQ(spec.solver.max_step_s, defaults.max_step_s);
  const PartSpec& rod = spec.parts.at(0);
  EXPECT_EQ(rod.base_x_m, 0.0);
  EXPECT_EQ(rod.material.shear_modulus_pa, 2e11 / 2.5);
  EXPECT_EQ(rod.sections.at(0).inner_diameter_m, 0.0);
  EXPECT_EQ(rod.bow.shape, BowSpec::Shape::kNone);
  EXPECT_TRUE(spec.pins.empty());
  EXPECT_TRUE(spec.drives.empty());
  EXPECT_EQ(spec.initial.spin_rate_rad_s, 0.0);
  EXPECT_EQ(spec.output.interval_s, 0.02 / 1000.0);
  EXPECT_TRUE(spec.output.snapshot_times_s.empty());
  EXPECT_FALSE(spec.output.paraview);  // off unless asked for
  ASSERT_EQ(spec.output.history_nodes.size(), 3U);  // rear, middle, front
  EXPECT_EQ(spec.output.history_nodes[0].node, 0);
  EXPECT_EQ(spec.output.history_nodes[1].node, 4);
  EXPECT_EQ(spec.output.history_nodes[2].node, 9);

  EXPECT_EQ(rod.model, PartSpec::Model::kFlexible);
  EXPECT_FALSE(spec.bore.present);
  EXPECT_EQ(spec.rifling.type, RiflingSpec::Type::kSmooth);
  EXPECT_EQ(spec.pressure.curve, PressureSpec::Curve::kNone);
  EXPECT_TRUE(spec.bands.empty());
  EXPECT_TRUE(spec.interfaces.empty());
  EXPECT_TRUE(spec.distributed_forces.empty());
  EXPECT_EQ(spec.gravity.gy, 0.0);
  EXPECT_TRUE(spec.run.stop_at_shot_exit);  // kept without a bore; it only acts with one
  EXPECT_EQ(spec.run.after_exit_s, 0.0);
}

// A second part, a sabot over the rod's middle: x_G in [0.2, 0.3].
constexpr const char* kSabot = R"(
[[part]]
name = "sabot"
elements = 4
base_x = 0.2
[part.material]
E = 7e10
nu = 0.33
rho = 2700
[[part.section]]
length = 0.1
outer_diameter = 0.04
inner_diameter = 0.02
)";

constexpr const char* kBore = "[bore]\nradius = 0.02\nmuzzle_x = 3\n";

TEST(CaseReader, BandDefaults) {
  const CaseSpec spec = ReadMinimalWith(std::string(kSabot) + kBore +
                                        "[[band]]\nname = \"b\"\nx = 0.1\nwidth = 0.01\nclearance = 1e-4\n"
                                        "stiffness = 1e9\nfriction = 0.3\n");
  ASSERT_EQ(spec.bands.size(), 1U);
  const BandSpec& band = spec.bands[0];
  EXPECT_EQ(band.part, "rod");  // the first part, even with several
  EXPECT_EQ(band.clearance_m, 1e-4);
  EXPECT_EQ(band.band_radius_m, 0.02 - 1e-4);
  EXPECT_EQ(band.exponent, 1.0);
  EXPECT_EQ(band.damping_n_s_m, 0.0);
  EXPECT_EQ(band.tilt_stiffness_n_m_rad, 0.0);
  EXPECT_EQ(band.friction_circumferential, 0.3);  // = friction
  EXPECT_EQ(band.seat_force_n, 0.0);
  EXPECT_EQ(band.tilt_y_rad, 0.0);
  EXPECT_EQ(band.offset_z_m, 0.0);
  EXPECT_EQ(band.smoothing_m, 1e-7);
  EXPECT_EQ(band.slip_velocity_m_s, 0.1);
  EXPECT_EQ(spec.bore.origin_x_m, 0.0);
}

TEST(CaseReader, BandRadiusGivesTheClearanceAndNegativeClearanceIsAnInterference) {
  const CaseSpec spec = ReadMinimalWith(std::string(kBore) +
                                        "[[band]]\nname = \"a\"\nx = 0\nwidth = 0.01\nradius = 0.0201\nstiffness = 1\n"
                                        "[[band]]\nname = \"b\"\nx = 0.5\nwidth = 0.01\nclearance = -1e-4\nstiffness = 1\n");
  EXPECT_EQ(spec.bands.at(0).band_radius_m, 0.0201);
  EXPECT_EQ(spec.bands.at(0).clearance_m, 0.02 - 0.0201);
  EXPECT_LT(spec.bands.at(0).clearance_m, 0.0);
  EXPECT_EQ(spec.bands.at(1).band_radius_m, 0.02 + 1e-4);
}

TEST(CaseReader, RiflingBandDefaultsToTheOnlyBandAndCouplingTimeToItsDefault) {
  const CaseSpec spec = ReadMinimalWith(std::string(kBore) +
                                        "[bore.rifling]\ntype = \"engraved\"\ntwist = 20\n"
                                        "[[band]]\nname = \"drive\"\nx = 0.1\nwidth = 0.01\nclearance = 0\nstiffness = 1\n");
  EXPECT_EQ(spec.rifling.band, "drive");
  EXPECT_EQ(spec.rifling.twist_start_calibres, 0.0);  // constant twist
  EXPECT_EQ(spec.rifling.coupling_time_s, 1e-6);
}

TEST(CaseReader, RiflingBandIsRequiredWithSeveralBands) {
  const InputError error = ErrorOf([] {
    (void)ReadMinimalWith(std::string(kBore) +
                          "[bore.rifling]\ntype = \"slipping\"\ntwist = 20\n"
                          "[[band]]\nname = \"a\"\nx = 0.1\nwidth = 0.01\nclearance = 0\nstiffness = 1\n"
                          "[[band]]\nname = \"b\"\nx = 0.4\nwidth = 0.01\nclearance = 0\nstiffness = 1\n");
  });
  EXPECT_EQ(error.key(), "bore.rifling.band");
  EXPECT_EQ(error.expectation(),
            "missing required key; expected the name of the band that engages the rifling, one of \"a\", \"b\" "
            "(required when the case has several bands)");
}

TEST(CaseReader, InterfaceDefaultsToTheOverlapOfItsParts) {
  const CaseSpec spec =
      ReadMinimalWith(std::string(kSabot) + "[[interface]]\nouter = \"sabot\"\ninner = \"rod\"\nradial_stiffness = 1e9\n");
  ASSERT_EQ(spec.interfaces.size(), 1U);
  const InterfaceSpec& coupling = spec.interfaces[0];
  EXPECT_EQ(coupling.from_x_m, 0.2);
  EXPECT_EQ(coupling.to_x_m, 0.2 + 0.1);  // the sabot's front end, base_x + length
  EXPECT_EQ(coupling.exponent, 1.0);
  EXPECT_EQ(coupling.axial_stiffness, 0.0);
  EXPECT_EQ(coupling.torsional_stiffness, 0.0);
  EXPECT_EQ(coupling.damping_time_s, 0.0);
}

TEST(CaseReader, InterfaceFromXMustLieWithinBothParts) {
  const InputError error = ErrorOf([] {
    (void)ReadMinimalWith(std::string(kSabot) +
                          "[[interface]]\nouter = \"sabot\"\ninner = \"rod\"\nfrom_x = 0.1\nradial_stiffness = 1e9\n");
  });
  EXPECT_EQ(error.key(), "interface[0].from_x");
  EXPECT_EQ(error.expectation(),
            "expected a number in [0.2, 0.3) m in G, within both parts (their overlap [0.2, 0.3] m), got 0.1");
}

TEST(CaseReader, PressureBuiltInDefaultsAndAreaFromTheBore) {
  const CaseSpec spec = ReadMinimalWith(std::string(kSabot) + kBore +
                                        "[pressure]\ncurve = \"built-in\"\npeak = 5e8\ntime_to_peak = 3e-3\n");
  EXPECT_EQ(spec.pressure.part, "rod");
  EXPECT_EQ(spec.pressure.area_m2, std::numbers::pi * 0.02 * 0.02);
  EXPECT_EQ(spec.pressure.shot_start_pa, 0.0);
  EXPECT_EQ(spec.pressure.exponent, 2.0);
  EXPECT_EQ(spec.pressure.against, PressureSpec::Against::kTime);
}

TEST(CaseReader, PressureWithoutABoreNeedsItsArea) {
  const CaseSpec spec = ReadMinimalWith("[pressure]\ncurve = \"built-in\"\npart = \"rod\"\narea = 1e-3\n"
                                        "peak = 5e8\ntime_to_peak = 3e-3\n");
  EXPECT_EQ(spec.pressure.area_m2, 1e-3);
}

TEST(CaseReader, DistributedForceDefaultsToTheFirstPartWithoutScaling) {
  const CaseSpec spec = ReadMinimalWith(std::string(kSabot) + "[[distributed_force]]\nforce_per_length = -2e4\n");
  ASSERT_EQ(spec.distributed_forces.size(), 1U);
  EXPECT_EQ(spec.distributed_forces[0].part, "rod");
  EXPECT_EQ(spec.distributed_forces[0].force_per_length_n_m, -2e4);
  EXPECT_TRUE(spec.distributed_forces[0].table_t_s.empty());
}

TEST(CaseReader, StopAtShotExitCanBeTurnedOffAndThenTakesNoAfterExit) {
  const std::string text = std::string(kMinimal);
  const CaseSpec spec =
      ReadCaseString("[run]\nt_end = 1\nstop_at_shot_exit = false\n" + text.substr(text.find("[[part]]")), "off.toml", kSolvers);
  EXPECT_FALSE(spec.run.stop_at_shot_exit);
  const InputError error = ErrorOf([&] {
    (void)ReadCaseString("[run]\nt_end = 1\nstop_at_shot_exit = false\nafter_exit = 1e-3\n" +
                             text.substr(text.find("[[part]]")),
                         "off.toml", kSolvers);
  });
  EXPECT_EQ(error.key(), "run.after_exit");
  EXPECT_EQ(error.line(), 4);
  EXPECT_EQ(error.expectation(), "not used with stop_at_shot_exit = false");
}

/// Writes `text` to `name` in this process's temporary folder and returns its path.
std::string WriteTemp(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("shotdyn-reader-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  std::ofstream(path) << text;
  return path.string();
}

TEST(CaseReader, CsvErrorNamesTheCaseFileKeyAndLineThenTheCsvFileLineAndColumn) {
  const std::string csv = WriteTemp("p_nan.csv", "t, p\n0, 1e7\n1e-3, nan\n");
  const InputError error = ErrorOf([&] {
    (void)ReadMinimalWith(std::string(kBore) + "[pressure]\ncurve = \"table\"\ntable = \"" + csv + "\"\n");
  });
  EXPECT_EQ(error.key(), "pressure.table");
  EXPECT_EQ(error.line(), 22);
  EXPECT_EQ(std::string(error.what()),
            "minimal.toml:22: key 'pressure.table': " + csv +
                ":3: column 'p': expected a finite number, got 'nan' (NaN and infinity are not allowed)");
}

TEST(CaseReader, CsvColumnsMayComeInAnyOrderAndExtraColumnsAreIgnored) {
  const std::string csv = WriteTemp("profile.csv", "# measured\nz, note, x, y\n0, 1, 0, 0\n1e-5, 2, 1.5, -2e-5\n");
  const CaseSpec spec = ReadMinimalWith(std::string(kBore) + "profile = \"" + csv + "\"\n");
  EXPECT_EQ(spec.bore.profile_x_m, (std::vector<double>{0.0, 1.5}));
  EXPECT_EQ(spec.bore.profile_y_m, (std::vector<double>{0.0, -2e-5}));
  EXPECT_EQ(spec.bore.profile_z_m, (std::vector<double>{0.0, 1e-5}));
}

TEST(CaseReader, CsvPathInACaseStringIsRelativeToTheCurrentDirectory) {
  const InputError error = ErrorOf([] { (void)ReadMinimalWith(std::string(kBore) + "profile = \"no/such.csv\"\n"); });
  EXPECT_EQ(error.key(), "bore.profile");
  EXPECT_EQ(error.expectation().rfind("no/such.csv: cannot open the CSV file", 0), 0U) << error.expectation();
}

TEST(CaseReader, NodeReferenceWithoutPartUsesTheOnlyPart) {
  const CaseSpec spec = ReadMinimalWith("[[pin]]\nnode = 3\nmethod = \"penalty\"\n");
  EXPECT_EQ(spec.pins.at(0).at.part, "rod");
  EXPECT_EQ(spec.pins.at(0).at.node, 3);
  EXPECT_EQ(spec.pins.at(0).stiffness_n_m, 0.0);  // 0 = chosen by the model
}

TEST(CaseReader, IntegersAreAcceptedWhereFloatsAreExpected) {
  const CaseSpec spec = ReadCaseString(
      "[run]\nt_end = 1\n[[part]]\nname = \"a\"\nelements = 2\n"
      "[part.material]\nE = 200000000000\nG = 80000000000\nrho = 7800\n"
      "[[part.section]]\nlength = 2\nouter_diameter = 1\n",
      "ints.toml", kSolvers);
  EXPECT_EQ(spec.run.t_end_s, 1.0);
  EXPECT_EQ(spec.parts.at(0).material.youngs_modulus_pa, 2e11);
  EXPECT_EQ(spec.parts.at(0).sections.at(0).length_m, 2.0);
}

TEST(CaseReader, StationAtTheFrontEndSurvivesRoundingOfTheSummedLength) {
  // 0.7 + 0.1 = 0.7999999999999999 in binary; x = 0.8 is the front end, not beyond it.
  const CaseSpec spec = ReadCaseString(
      "[run]\nt_end = 1\n[[part]]\nname = \"a\"\nelements = 8\n"
      "[part.material]\nE = 2e11\nnu = 0.3\nrho = 7800\n"
      "[[part.section]]\nlength = 0.7\nouter_diameter = 0.02\n"
      "[[part.section]]\nlength = 0.1\nouter_diameter = 0.02\n"
      "[part.bow]\nshape = \"table\"\nx = [0, 0.8]\ny = [0, 0]\n"
      "[[nodal_force]]\nx = 0.8\nforce = [1, 0, 0]\n",
      "sum.toml", kSolvers);
  EXPECT_EQ(spec.forces.at(0).at.x_m, 0.8);  // accepted; the model resolves it to the front node
}

TEST(CaseReader, UnknownKeySuggestsTheClosestKnownKey) {
  const InputError error = ErrorOf([] {
    (void)ReadCaseString("[run]\nt_end = 1\n\n[[part]]\nname = \"a\"\nelemnts = 10\n", "typo.toml", kSolvers);
  });
  EXPECT_EQ(error.file(), "typo.toml");
  EXPECT_EQ(error.key(), "part[0].elemnts");
  EXPECT_EQ(error.line(), 6);
  EXPECT_EQ(error.expectation(), "unknown key; did you mean 'elements'?");
  EXPECT_STREQ(error.what(), "typo.toml:6: key 'part[0].elemnts': unknown key; did you mean 'elements'?");
}

TEST(CaseReader, TransposedLettersCountAsOneEdit) {
  const InputError error = ErrorOf([] { (void)ReadMinimalWith("[[part.section]]\nlenght = 0.1\nouter_diameter = 0.02\n"); });
  EXPECT_EQ(error.key(), "part[0].section[1].lenght");
  EXPECT_EQ(error.expectation(), "unknown key; did you mean 'length'?");
}

TEST(CaseReader, UnknownKeyFarFromAnyKnownKeyListsTheKnownKeys) {
  const InputError error = ErrorOf([] { (void)ReadMinimalWith("[initial]\ntemperature = 300\n"); });
  EXPECT_EQ(error.key(), "initial.temperature");
  EXPECT_EQ(error.expectation(), "unknown key; expected one of 'spin_rate', 'velocity', 'angular_velocity', 'seated'");
}

TEST(CaseReader, UnknownPartNameSuggestsTheClosestPart) {
  const InputError error = ErrorOf([] { (void)ReadMinimalWith("[[pin]]\npart = \"rood\"\nnode = 0\n"); });
  EXPECT_EQ(error.key(), "pin[0].part");
  EXPECT_EQ(error.expectation(), "no part named \"rood\"; did you mean \"rod\"? (parts: \"rod\")");
}

TEST(CaseReader, MissingFileIsAnInputErrorWithoutLine) {
  const InputError error = ErrorOf([] { (void)ReadCaseFile("/nonexistent/dir/case.toml", kSolvers); });
  EXPECT_EQ(error.file(), "/nonexistent/dir/case.toml");
  EXPECT_EQ(error.line(), 0);
  EXPECT_EQ(std::string(error.what()).rfind("/nonexistent/dir/case.toml: cannot open the case file", 0), 0U)
      << error.what();
}

TEST(CaseReader, DirectoryIsNotACaseFile) {
  const InputError error = ErrorOf([] { (void)ReadCaseFile(SHOTDYN_TEST_DATA_DIR, kSolvers); });
  EXPECT_NE(error.expectation().find("it is a directory"), std::string::npos);
}

TEST(CaseReader, SyntaxErrorReportsTheParserLine) {
  const InputError error = ErrorOf([] { (void)ReadCaseString("title = \"x\"\n\n[run\nt_end = 1\n", "syntax.toml", kSolvers); });
  EXPECT_EQ(error.line(), 3);
  EXPECT_EQ(error.key(), "");
  EXPECT_EQ(std::string(error.what()).rfind("syntax.toml:3: invalid TOML: ", 0), 0U) << error.what();
}

TEST(CaseReader, DefaultSolverMustBeAmongTheAcceptedOnes) {
  const InputError error = ErrorOf([] { (void)ReadCaseString(kMinimal, "minimal.toml", {"other"}); });
  EXPECT_EQ(error.key(), "run.solver");
  EXPECT_EQ(error.expectation(),
            "missing required key; expected one of \"other\" (the default \"ida-klu\" is not available)");
}

TEST(InputErrorFormat, OmitsLineWhenUnknownAndKeyWhenAbsent) {
  EXPECT_STREQ(InputError("case.toml", "part[0].material.E", 12, "expected a positive number [Pa], got -2e+11").what(),
               "case.toml:12: key 'part[0].material.E': expected a positive number [Pa], got -2e+11");
  EXPECT_STREQ(InputError("case.toml", "part", 0, "missing").what(), "case.toml: key 'part': missing");
  EXPECT_STREQ(InputError("case.toml", "", 3, "invalid TOML").what(), "case.toml:3: invalid TOML");
}

}  // namespace
}  // namespace shotdyn
