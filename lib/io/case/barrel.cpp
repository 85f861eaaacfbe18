// [barrel]: the flexible, recoiling barrel (section table, material, straightness profile,
// breech, cradle bearings, recoil system, damping); its inner diameter sets the bore radius.
#include <cmath>
#include <string>
#include <utility>

#include "lib/io/case/case_sections.h"
#include "lib/io/number_text.h"

namespace shotdyn::case_reading {
namespace {

const std::vector<std::string_view> kBarrelKeys = {"sections", "material", "elements", "rear_x",  "profile", "breech",
                                                   "bearing",  "recoil",   "damping",  "droop", "breech_pressure"};

/// The section table: x from the rear end (first 0, non-decreasing; a repeated x is a step),
/// 0 ≤ inner < outer on every row.
void ReadSections(const Table& t, const fs::path& case_dir, BarrelSpec& barrel) {
  auto path = OptionalCsvPath(t, "sections", case_dir);
  if (!path) t.FailMissing("sections", "a CSV file with columns x, outer_diameter, inner_diameter [m]");
  barrel.sections_file = std::move(*path);
  const CsvTable csv = ReadCsvAt(t, "sections", barrel.sections_file, {"x", "outer_diameter", "inner_diameter"});
  const auto& x = csv.Column("x");
  const auto& d_o = csv.Column("outer_diameter");
  const auto& d_i = csv.Column("inner_diameter");
  if (x.front() != 0.0) FailCsvCell(t, "sections", csv, 0, "x", "expected 0 (the barrel's rear end), got " + FormatDouble(x.front()));
  for (size_t i = 0; i < csv.RowCount(); ++i) {
    if (i > 0 && !(x[i] >= x[i - 1]))
      FailCsvCell(t, "sections", csv, i, "x",
                  "expected non-decreasing stations (a repeated x is a step), got " + FormatDouble(x[i]) + " after " +
                      FormatDouble(x[i - 1]));
    if (i > 1 && x[i] == x[i - 1] && x[i - 1] == x[i - 2])
      FailCsvCell(t, "sections", csv, i, "x", "a station may be given at most twice (a step), got it three times");
    if (!(d_o[i] > 0.0)) FailCsvCell(t, "sections", csv, i, "outer_diameter", "expected a positive number [m], got " + FormatDouble(d_o[i]));
    if (!(d_i[i] >= 0.0 && d_i[i] < d_o[i]))
      FailCsvCell(t, "sections", csv, i, "inner_diameter",
                  "expected a number in " + Range(0.0, d_o[i], '[', ')') + " [m] (below outer_diameter), got " +
                      FormatDouble(d_i[i]));
  }
  if (!(x.back() > 0.0)) FailCsvCell(t, "sections", csv, csv.RowCount() - 1, "x", "expected a barrel of positive length");
  barrel.section_x_m = x;
  barrel.section_outer_m = d_o;
  barrel.section_inner_m = d_i;
}

/// Linear interpolation of a section column at station s (the rear value of a step at s).
double SectionAt(const std::vector<double>& x, const std::vector<double>& v, double s, size_t* row) {
  size_t i = 0;
  while (i + 2 < x.size() && s > x[i + 1]) ++i;
  if (row != nullptr) *row = s - x[i] < x[i + 1] - s ? i : i + 1;
  const double span = x[i + 1] - x[i];
  return span > 0.0 ? v[i] + (v[i + 1] - v[i]) * (s - x[i]) / span : v[i + 1];
}

/// The bore radius: the inner radius, which must be the same over [origin_x, muzzle_x].
void SetBoreRadius(const Table& t, const fs::path& case_dir, const BarrelSpec& barrel, BoreSpec& bore) {
  const double front = barrel.rear_x_m + barrel.Length_m();
  const double slack = kStationTolerance * std::max(1.0, std::abs(front));
  if (!bore.present) t.Fail("sections", "a [barrel] needs a [bore] table (origin_x, muzzle_x: the shot's travel)");
  if (barrel.rear_x_m > bore.origin_x_m + slack)
    t.Fail("rear_x", "expected the barrel's rear end at or behind the bore's origin_x = " + Station(bore.origin_x_m) +
                         " m, got " + Station(barrel.rear_x_m) + " m");
  if (front < bore.muzzle_x_m - slack) {
    // Report at the section table's last row: the barrel is shorter than the travel.
    const CsvTable csv = ReadCsvAt(t, "sections", barrel.sections_file, {"x", "outer_diameter", "inner_diameter"});
    FailCsvCell(t, "sections", csv, csv.RowCount() - 1, "x",
                "the barrel ends at x_G = " + Station(front) + " m, short of the muzzle (bore.muzzle_x = " +
                    Station(bore.muzzle_x_m) + " m): a barrel shorter than the shot's travel");
  }
  (void)case_dir;
  const auto& x = barrel.section_x_m;
  const auto& d = barrel.section_inner_m;
  const double s0 = bore.origin_x_m - barrel.rear_x_m, s1 = bore.muzzle_x_m - barrel.rear_x_m;
  // The bore's diameter: the table's value at the muzzle (behind a step there).
  const double d0 = SectionAt(x, d, s1, nullptr);
  for (size_t i = 0; i < x.size(); ++i) {
    const bool inside = x[i] > s0 + slack && x[i] < s1 - slack;
    if (inside && std::abs(d[i] - d0) > 1e-9 * d0) {
      const CsvTable csv = ReadCsvAt(t, "sections", barrel.sections_file, {"x", "outer_diameter", "inner_diameter"});
      FailCsvCell(t, "sections", csv, i, "inner_diameter",
                  "expected the bore's inner diameter " + FormatDouble(d0) + " m (its value at bore.muzzle_x) all the way "
                  "from bore.origin_x, got " + FormatDouble(d[i]) + " m");
    }
  }
  bore.radius_m = 0.5 * d0;
  if (!(bore.radius_m > 0.0)) t.Fail("sections", "expected a positive inner diameter at bore.muzzle_x (the bore), got 0");
}

void ReadProfile(const Table& t, const fs::path& case_dir, BarrelSpec& barrel) {
  auto path = OptionalCsvPath(t, "profile", case_dir);
  if (!path) return;
  barrel.profile_file = std::move(*path);
  const CsvTable csv = ReadCsvAt(t, "profile", barrel.profile_file, {"x", "y", "z"});
  RequireIncreasingColumn(t, "profile", csv, "x");
  barrel.profile_x_m = csv.Column("x");
  barrel.profile_y_m = csv.Column("y");
  barrel.profile_z_m = csv.Column("z");
}

BreechSpec ReadBreech(const Table& t) {
  BreechSpec b;
  b.mass_kg = t.NumberOr("mass", 0.0, "a non-negative number [kg]", kNonNegative);
  if (const auto i = t.OptionalNumbers("inertia", "[Ixx, Iyy, Izz] in kg m^2, each >= 0", kNonNegative, 3)) {
    b.inertia_x_kg_m2 = (*i)[0];
    b.inertia_y_kg_m2 = (*i)[1];
    b.inertia_z_kg_m2 = (*i)[2];
  }
  if (const auto c = t.OptionalNumbers("cg_offset", "[x, y, z] in m from the barrel's rear end", kAnyFinite, 3)) {
    b.cg_x_m = (*c)[0];
    b.cg_y_m = (*c)[1];
    b.cg_z_m = (*c)[2];
  }
  return b;
}

BarrelBearingSpec ReadBearing(const Table& t, const BarrelSpec& barrel) {
  BarrelBearingSpec b;
  const double lo = barrel.rear_x_m, hi = barrel.rear_x_m + barrel.Length_m();
  b.x_m = t.Number("x", "a station x_G in " + StationRange(lo, hi, '[', ']') + " m (on the barrel: rear_x to its front end)",
                   [&](double v) { return v >= lo && v <= hi; });
  b.stiffness = t.Number("stiffness", "a positive number [N/m^n] (k in F = k (e - c)^n)", kPositive);
  b.exponent = t.NumberOr("exponent", b.exponent, "a number >= 1", [](double v) { return v >= 1.0; });
  b.clearance_m = t.NumberOr("clearance", 0.0, "a non-negative number [m] (radial clearance)", kNonNegative);
  b.damping_n_s_m = t.NumberOr("damping", 0.0, "a non-negative number [N s/m]", kNonNegative);
  b.smoothing_m = t.NumberOr("smoothing", b.smoothing_m, "a positive number [m]", kPositive);
  return b;
}

RecoilSpec ReadRecoil(const Table& t, const fs::path& case_dir) {
  RecoilSpec r;
  if (auto path = OptionalCsvPath(t, "table", case_dir)) {
    t.Reject("stiffness", "with a recoil 'table' (the table gives the force against stroke)");
    t.Reject("preload", "with a recoil 'table' (the table gives the force against stroke)");
    r.table_file = std::move(*path);
    const CsvTable csv = ReadCsvAt(t, "table", r.table_file, {"stroke", "force"});
    RequireIncreasingColumn(t, "table", csv, "stroke");
    r.table_stroke_m = csv.Column("stroke");
    r.table_force_n = csv.Column("force");
  }
  r.stiffness_n_m = t.NumberOr("stiffness", 0.0, "a non-negative number [N/m]", kNonNegative);
  r.preload_n = t.NumberOr("preload", 0.0, "a non-negative number [N]", kNonNegative);
  r.damping_n_s_m = t.NumberOr("damping", 0.0, "a non-negative number [N s/m]", kNonNegative);
  r.max_stroke_m = t.NumberOr("max_stroke", r.max_stroke_m, "a positive number [m]", kPositive);
  r.roll_stiffness_n_m_rad = t.NumberOr("roll_stiffness", 0.0, "a positive number [N m/rad] (0 = default)", kNonNegative);
  return r;
}

}  // namespace

BarrelSpec ReadBarrel(const Table& root, BoreSpec& bore, const fs::path& case_dir) {
  const auto t = root.OptionalTable("barrel", kBarrelKeys);
  if (!t) return BarrelSpec{};
  BarrelSpec barrel;
  barrel.present = true;
  ReadSections(*t, case_dir, barrel);
  barrel.material = ReadMaterial(t->TableOrEmpty("material", {"E", "nu", "G", "rho"}));
  barrel.elements = static_cast<int>(t->Integer("elements", 1, kMaxElements,
                                                "an integer in 1.." + std::to_string(kMaxElements) + " (number of elements)"));
  barrel.rear_x_m = t->NumberOr("rear_x", bore.present ? bore.origin_x_m : 0.0, "a finite number [m]", kAnyFinite);
  SetBoreRadius(*t, case_dir, barrel, bore);
  ReadProfile(*t, case_dir, barrel);
  barrel.breech = ReadBreech(t->TableOrEmpty("breech", {"mass", "inertia", "cg_offset"}));
  for (const Table& b : t->Tables("bearing", {"x", "stiffness", "exponent", "clearance", "damping", "smoothing"}))
    barrel.bearings.push_back(ReadBearing(b, barrel));
  barrel.recoil = ReadRecoil(t->TableOrEmpty("recoil", {"stiffness", "damping", "preload", "table", "roll_stiffness", "max_stroke"}), case_dir);
  if (const auto damping = t->OptionalTable("damping", {"nodal_linear", "nodal_angular", "stiffness_proportional"})) {
    barrel.damping.nodal_linear_per_s = damping->NumberOr("nodal_linear", 0.0, "a non-negative number [1/s]", kNonNegative);
    barrel.damping.nodal_angular_per_s = damping->NumberOr("nodal_angular", 0.0, "a non-negative number [1/s]", kNonNegative);
    barrel.damping.stiffness_proportional_s =
        damping->NumberOr("stiffness_proportional", 0.0, "a non-negative number [s]", kNonNegative);
  }
  barrel.droop = t->OptionalBool("droop").value_or(true);
  barrel.breech_pressure = t->OptionalBool("breech_pressure").value_or(true);
  return barrel;
}

void CheckBarrelAgainstBands(const Table& root, const BarrelSpec& barrel, const BoreSpec& bore,
                             const std::vector<BandSpec>& bands) {
  if (!barrel.present) return;
  // 1 %: the interference fits of real driving bands and obturators are a few tenths of a
  // millimetre on tens of millimetres of radius (< 1 %); a band wider than that does not fit
  // the barrel: its bore is too small for the shot.
  constexpr double kMaxInterference = 0.01;
  for (const BandSpec& band : bands) {
    if (band.band_radius_m <= bore.radius_m * (1.0 + kMaxInterference)) continue;
    const Table t = *root.OptionalTable("barrel", kBarrelKeys);
    size_t row = 0;
    (void)SectionAt(barrel.section_x_m, barrel.section_inner_m, bore.muzzle_x_m - barrel.rear_x_m, &row);
    const CsvTable csv = ReadCsvAt(t, "sections", barrel.sections_file, {"x", "outer_diameter", "inner_diameter"});
    FailCsvCell(t, "sections", csv, row, "inner_diameter",
                "the bore radius " + FormatDouble(bore.radius_m) + " m is smaller than band " + Quoted(band.name, '"') +
                    " (radius " + FormatDouble(band.band_radius_m) +
                    " m, more than a 1 % interference): the barrel's bore is too small for the shot");
  }
}

}  // namespace shotdyn::case_reading
