// The loads and couplings on the shot: [pressure], [[distributed_force]], [[interface]],
// [[user_load]], [gravity], [[pin]], [[spin_drive]], [[nodal_force]].
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include "lib/io/case/case_sections.h"
#include "lib/io/number_text.h"

namespace shotdyn::case_reading {
namespace {

PressureSpec ReadPressureTable(const Table& t, const std::vector<PartSpec>& parts, const BoreSpec& bore,
                          const fs::path& case_dir) {
  PressureSpec pressure;
  pressure.curve = t.Choice<PressureSpec::Curve>(
      "curve", {{"built-in", PressureSpec::Curve::kBuiltIn}, {"table", PressureSpec::Curve::kTable}}, std::nullopt);
  pressure.part = PartOrFirst(t, "part", parts).name;
  if (bore.present) {
    pressure.area_m2 = t.NumberOr("area", case_checks::DefaultPressureArea_m2(bore), "a positive number [m^2]", kPositive);
  } else {
    pressure.area_m2 = t.Number("area", std::string(case_checks::kPressureAreaExpectation), kPositive);
  }
  const char* const kBuiltInOnly = "unless curve = \"built-in\"";
  const char* const kTableOnly = "unless curve = \"table\"";
  if (pressure.curve == PressureSpec::Curve::kBuiltIn) {
    for (auto key : {"table", "against"}) t.Reject(key, kTableOnly);
    pressure.peak_pa = t.Number("peak", "a positive number [Pa]", kPositive);
    pressure.time_to_peak_s = t.Number("time_to_peak", "a positive number [s]", kPositive);
    const double peak_pa = pressure.peak_pa;
    pressure.shot_start_pa = t.NumberOr("shot_start", 0.0,
                                        "a number in " + Range(0.0, peak_pa, '[', ']') + " [Pa] (0 up to peak)",
                                        [&](double v) { return v >= 0.0 && v <= peak_pa; });
    pressure.exponent = t.NumberOr("exponent", pressure.exponent, "a number >= 1", [](double v) { return v >= 1.0; });
    return pressure;
  }
  for (auto key : {"peak", "time_to_peak", "shot_start", "exponent"}) t.Reject(key, kBuiltInOnly);
  pressure.against = t.Choice<PressureSpec::Against>(
      "against", {{"time", PressureSpec::Against::kTime}, {"travel", PressureSpec::Against::kTravel}},
      PressureSpec::Against::kTime);
  const std::string first = pressure.against == PressureSpec::Against::kTime ? "t" : "travel";
  auto path = OptionalCsvPath(t, "table", case_dir);
  if (!path) t.FailMissing("table", "a CSV file with columns " + first + ", p");
  pressure.table_file = std::move(*path);
  const CsvTable csv = ReadCsvAt(t, "table", pressure.table_file, {first, "p"});
  RequireIncreasingColumn(t, "table", csv, first);
  const std::vector<double>& p = csv.Column("p");
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p[i] < 0.0) FailCsvCell(t, "table", csv, i, "p", "expected a non-negative pressure [Pa], got " + FormatDouble(p[i]));
  }
  pressure.table_x = csv.Column(first);
  pressure.table_p_pa = p;
  return pressure;
}

DistributedForceSpec ReadDistributedForce(const Table& t, const std::vector<PartSpec>& parts) {
  DistributedForceSpec force;
  force.part = PartOrFirst(t, "part", parts).name;
  force.force_per_length_n_m = t.Number("force_per_length", "a finite number [N/m]", kAnyFinite);
  if (t.Has("table_t") || t.Has("table_scale")) {
    force.table_t_s = t.Numbers("table_t", "times [s]", kAnyFinite);
    force.table_scale = t.Numbers("table_scale", "scale factors", kAnyFinite);
    if (force.table_t_s.empty()) t.Fail("table_t", "expected at least 1 point, got an empty array");
    if (force.table_scale.size() != force.table_t_s.size()) {
      t.Fail("table_scale", "expected " + std::to_string(force.table_t_s.size()) +
                                " scale factors (one per time in 'table_t'), got " +
                                std::to_string(force.table_scale.size()));
    }
    RequireStrictlyIncreasing(t, "table_t", force.table_t_s, "times");
  }
  return force;
}

InterfaceSpec ReadInterface(const Table& t, const std::vector<PartSpec>& parts, RunSpec::ShotModel shot_model) {
  InterfaceSpec coupling;
  const PartSpec& outer = RequiredPart(t, "outer", parts);
  const PartSpec& inner = RequiredPart(t, "inner", parts);
  coupling.outer = outer.name;
  coupling.inner = inner.name;
  if (const case_checks::Failure f = case_checks::InterfaceParts(coupling, parts, shot_model)) t.Fail(f.key, f.expectation);
  const double outer_end_m = outer.base_x_m + PartLength(outer);
  const double inner_end_m = inner.base_x_m + PartLength(inner);
  const double from_m = std::max(outer.base_x_m, inner.base_x_m);
  const double to_m = std::min(outer_end_m, inner_end_m);
  if (!(to_m > from_m)) {
    t.Fail("inner", "parts " + Quoted(outer.name, '"') + " (x_G in " + StationRange(outer.base_x_m, outer_end_m, '[', ']') +
                        " m) and " + Quoted(inner.name, '"') + " (x_G in " + StationRange(inner.base_x_m, inner_end_m, '[', ']') +
                        " m) do not overlap: an interface joins two parts over their common length");
  }
  const double slack = kStationTolerance * std::max({std::abs(from_m), std::abs(to_m), to_m - from_m});
  const std::string within = " m in G, within both parts (their overlap " + StationRange(from_m, to_m, '[', ']') + " m)";
  coupling.from_x_m = t.NumberOr("from_x", from_m, "a number in " + StationRange(from_m, to_m, '[', ')') + within,
                                  [&](double v) { return v >= from_m - slack && v < to_m; });
  const double start_m = coupling.from_x_m;
  coupling.to_x_m = t.NumberOr("to_x", to_m,
                                "a number in " + StationRange(start_m, to_m, '(', ']') + within + ", greater than from_x",
                                [&](double v) { return v > start_m && v <= to_m + slack; });
  coupling.radial_stiffness =
      t.Number("radial_stiffness", "a positive number [N/m per m] (k' in F = k' l |Δ|^n)", kPositive);
  coupling.exponent = t.NumberOr("exponent", coupling.exponent, "a number >= 1", [](double v) { return v >= 1.0; });
  coupling.axial_stiffness = t.NumberOr("axial_stiffness", 0.0, "a non-negative number [N/m per m]", kNonNegative);
  coupling.torsional_stiffness =
      t.NumberOr("torsional_stiffness", 0.0, "a non-negative number [N m/rad per m]", kNonNegative);
  coupling.damping_time_s = t.NumberOr("damping_time", 0.0, "a non-negative number [s]", kNonNegative);
  return coupling;
}

UserLoadSpec ReadUserLoad(const Table& t) {
  const std::string& file = t.file();
  UserLoadSpec u;
  u.type = t.OptionalString("type", "the name a user load was registered under (RegisterLoad)").value_or("");
  if (u.type.empty()) t.FailMissing("type", "the name a user load was registered under (RegisterLoad)");
  if (const toml::node* params = t.Find("parameters")) {
    const toml::table* table = params->as_table();
    if (table == nullptr) t.Fail("parameters", "expected a table of named values, got " + Describe(*params));
    for (auto&& [k, v] : *table) {
      const std::string name(k.str());
      const std::string key = t.KeyPath("parameters") + "." + name;
      if (v.is_number()) {
        u.numbers[name] = NumberAt(file, v, key, "a finite number", kAnyFinite);
      } else if (const auto* text = v.as_string()) {
        u.strings[name] = text->get();
      } else if (const auto* array = v.as_array()) {
        std::vector<double> values;
        for (size_t i = 0; i < array->size(); ++i)
          values.push_back(NumberAt(file, *array->get(i), key + "[" + std::to_string(i) + "]", "a finite number", kAnyFinite));
        u.arrays[name] = std::move(values);
      } else {
        Fail(file, key, LineOf(v), "expected a number, a string or an array of numbers, got " + Describe(v));
      }
    }
  }
  return u;
}

PinSpec ReadPin(const Table& t, const std::vector<PartSpec>& parts) {
  PinSpec pin;
  pin.at = ReadNodeRef(t, parts);
  pin.mode = t.Choice<PinSpec::Mode>("mode", {{"point", PinSpec::Mode::kPoint}, {"axis", PinSpec::Mode::kAxis}},
                                     PinSpec::Mode::kPoint);
  pin.method = t.Choice<PinSpec::Method>(
      "method", {{"constraint", PinSpec::Method::kConstraint}, {"penalty", PinSpec::Method::kPenalty}},
      PinSpec::Method::kConstraint);
  if (pin.method == PinSpec::Method::kConstraint) {
    for (auto key : {"stiffness", "damping"}) {
      t.Reject(key, "with method = \"constraint\" (the default); it applies only to method = \"penalty\"");
    }
  } else {
    pin.stiffness_n_m = t.NumberOr(
        "stiffness", 0.0, "a non-negative number [N/m] (0 = chosen from the part's bending stiffness)", kNonNegative);
    pin.damping_n_s_m = t.NumberOr("damping", 0.0, "a non-negative number [N s/m]", kNonNegative);
  }
  return pin;
}

SpinDriveSpec ReadSpinDrive(const Table& t, const std::vector<PartSpec>& parts) {
  SpinDriveSpec drive;
  drive.at = ReadNodeRef(t, parts);
  if (t.Has("table_t") || t.Has("table_spin_rate")) {
    for (auto key : {"spin_rate", "spin_acceleration"}) t.Reject(key, "together with table_t / table_spin_rate");
    drive.table_t_s = t.Numbers("table_t", "times [s]", kAnyFinite);
    drive.table_rate_rad_s = t.Numbers("table_spin_rate", "spin rates [rad/s]", kAnyFinite);
    if (drive.table_t_s.empty()) t.Fail("table_t", "expected at least 1 point, got an empty array");
    if (drive.table_rate_rad_s.size() != drive.table_t_s.size()) {
      t.Fail("table_spin_rate", "expected " + std::to_string(drive.table_t_s.size()) +
                                    " spin rates (one per time in 'table_t'), got " +
                                    std::to_string(drive.table_rate_rad_s.size()));
    }
    RequireStrictlyIncreasing(t, "table_t", drive.table_t_s, "times");
  } else {
    drive.spin_rate_rad_s = t.Number("spin_rate", "a finite number [rad/s] (or table_t and table_spin_rate)", kAnyFinite);
    drive.spin_accel_rad_s2 = t.NumberOr("spin_acceleration", 0.0, "a finite number [rad/s^2]", kAnyFinite);
  }
  return drive;
}

NodalForceSpec ReadNodalForce(const Table& t, const std::vector<PartSpec>& parts) {
  NodalForceSpec force;
  force.at = ReadNodeRef(t, parts);
  const std::vector<double> f = t.Numbers("force", "[fx, fy, fz] in N", kAnyFinite, 3);
  force.fx_n = f[0];
  force.fy_n = f[1];
  force.fz_n = f[2];
  if (const auto m = t.OptionalNumbers("moment", "[mx, my, mz] in N m (space-fixed, in G)", kAnyFinite, 3)) {
    force.mx_n_m = (*m)[0];
    force.my_n_m = (*m)[1];
    force.mz_n_m = (*m)[2];
  }
  return force;
}

}  // namespace

PressureSpec ReadPressure(const Table& root, const std::vector<PartSpec>& parts, const BoreSpec& bore,
                          const fs::path& case_dir) {
  const auto pressure = root.OptionalTable(
          "pressure", {"curve", "part", "area", "peak", "time_to_peak", "shot_start", "exponent", "table", "against"});
  if (!pressure) return PressureSpec{};
  return ReadPressureTable(*pressure, parts, bore, case_dir);
}

std::vector<DistributedForceSpec> ReadDistributedForces(const Table& root, const std::vector<PartSpec>& parts) {
  std::vector<DistributedForceSpec> forces;
  for (const Table& t : root.Tables("distributed_force", {"part", "force_per_length", "table_t", "table_scale"})) {
    forces.push_back(ReadDistributedForce(t, parts));
  }
  return forces;
}

std::vector<InterfaceSpec> ReadInterfaces(const Table& root, const std::vector<PartSpec>& parts,
                                          RunSpec::ShotModel shot_model) {
  std::vector<InterfaceSpec> interfaces;
  for (const Table& t : root.Tables("interface", {"outer", "inner", "from_x", "to_x", "radial_stiffness", "exponent",
                                                  "axial_stiffness", "torsional_stiffness", "damping_time"})) {
    interfaces.push_back(ReadInterface(t, parts, shot_model));
  }
  return interfaces;
}

std::vector<UserLoadSpec> ReadUserLoads(const Table& root) {
  std::vector<UserLoadSpec> loads;
  for (const Table& t : root.Tables("user_load", {"type", "parameters"})) loads.push_back(ReadUserLoad(t));
  return loads;
}

GravitySpec ReadGravity(const Table& root) {
  GravitySpec gravity_spec;
  const auto gravity = root.OptionalTable("gravity", {"acceleration"});
  if (!gravity) return gravity_spec;
  const std::vector<double> g = gravity->Numbers("acceleration", "[gx, gy, gz] in m/s^2", kAnyFinite, 3);
  gravity_spec.gx = g[0];
  gravity_spec.gy = g[1];
  gravity_spec.gz = g[2];
  return gravity_spec;
}

std::vector<PinSpec> ReadPins(const Table& root, const std::vector<PartSpec>& parts) {
  std::vector<PinSpec> pins;
  for (const Table& t : root.Tables("pin", NodeRefKeysPlus({"mode", "method", "stiffness", "damping"}))) {
    pins.push_back(ReadPin(t, parts));
  }
  return pins;
}

std::vector<SpinDriveSpec> ReadSpinDrives(const Table& root, const std::vector<PartSpec>& parts) {
  std::vector<SpinDriveSpec> drives;
  for (const Table& t :
       root.Tables("spin_drive", NodeRefKeysPlus({"spin_rate", "spin_acceleration", "table_t", "table_spin_rate"}))) {
    drives.push_back(ReadSpinDrive(t, parts));
  }
  return drives;
}

std::vector<NodalForceSpec> ReadNodalForces(const Table& root, const std::vector<PartSpec>& parts) {
  std::vector<NodalForceSpec> forces;
  for (const Table& t : root.Tables("nodal_force", NodeRefKeysPlus({"force", "moment"}))) {
    forces.push_back(ReadNodalForce(t, parts));
  }
  return forces;
}

}  // namespace shotdyn::case_reading
