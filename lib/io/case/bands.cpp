// [[band]]: the driving and bourrelet bands bearing on the bore.
#include <cmath>
#include <string>

#include "lib/io/case/case_sections.h"
#include "lib/io/number_text.h"

namespace shotdyn::case_reading {
namespace {

BandSpec ReadBand(const Table& t, const std::vector<PartSpec>& parts, const BoreSpec& bore) {
  BandSpec band;
  const auto name = t.OptionalString("name", "a non-empty string (the band's name)");
  if (!name) t.FailMissing("name", "a non-empty string (the band's name)");
  if (name->empty()) t.Fail("name", "expected a non-empty string (the band's name), got an empty string");
  band.name = *name;
  const PartSpec& part = PartOrFirst(t, "part", parts);
  band.part = part.name;
  const double length_m = PartLength(part);
  const double slack = kStationTolerance * length_m;
  band.station_m = t.Number("x", "a station in " + Range(0.0, length_m, '[', ']') + " m along part " + Quoted(part.name, '"'),
                            [&](double v) { return v >= -slack && v <= length_m + slack; });
  band.width_m = t.Number("width", "a positive number [m]", kPositive);

  const double r = bore.radius_m;
  const bool has_clearance = t.Has("clearance");
  const bool has_radius = t.Has("radius");
  if (has_clearance && has_radius) t.Fail("radius", "give either 'clearance' or 'radius', not both");
  if (has_clearance) {
    band.clearance_m = t.Number("clearance",
                                "a number in " + Range(-r, r, '(', ')') + " [m] (|clearance| below the bore radius " +
                                    FormatDouble(r) + " m; < 0 is an interference fit)",
                                [&](double v) { return std::abs(v) < r; });
    band.band_radius_m = r - band.clearance_m;
  } else if (has_radius) {
    band.band_radius_m = t.Number("radius",
                                  "a number in " + Range(0.0, 2.0 * r, '(', ')') +
                                      " [m] (the band radius; clearance = bore radius " + FormatDouble(r) +
                                      " m - radius, |clearance| below the bore radius)",
                                  [&](double v) { return v > 0.0 && v < 2.0 * r; });
    band.clearance_m = r - band.band_radius_m;
  } else {
    t.FailMissing("clearance", "either 'clearance' (radial clearance [m], in " + Range(-r, r, '(', ')') +
                                   ") or 'radius' (band radius [m], in " + Range(0.0, 2.0 * r, '(', ')') + ")");
  }
  band.stiffness = t.Number("stiffness", "a positive number [N/m^n] (k in F = k (e - c)^n)", kPositive);
  band.exponent = t.NumberOr("exponent", band.exponent, "a number >= 1", [](double v) { return v >= 1.0; });
  band.damping_n_s_m = t.NumberOr("damping", 0.0, "a non-negative number [N s/m]", kNonNegative);
  band.tilt_stiffness_n_m_rad = t.NumberOr("tilt_stiffness", 0.0, "a non-negative number [N m/rad]", kNonNegative);
  band.friction = t.NumberOr("friction", 0.0, "a non-negative number (friction coefficient)", kNonNegative);
  band.friction_circumferential = t.NumberOr("friction_circumferential", band.friction,
                                             "a non-negative number (friction coefficient)", kNonNegative);
  band.seat_force_n = t.NumberOr("seat_force", 0.0, "a non-negative number [N]", kNonNegative);
  if (const auto tilt = t.OptionalNumbers("tilt", "[about y_L, about z_L] in rad", kAnyFinite, 2)) {
    band.tilt_y_rad = (*tilt)[0];
    band.tilt_z_rad = (*tilt)[1];
  }
  if (const auto offset = t.OptionalNumbers("offset", "[y, z] in m", kAnyFinite, 2)) {
    band.offset_y_m = (*offset)[0];
    band.offset_z_m = (*offset)[1];
  }
  band.smoothing_m = t.NumberOr("smoothing", band.smoothing_m, "a positive number [m]", kPositive);
  band.slip_velocity_m_s = t.NumberOr("slip_velocity", band.slip_velocity_m_s, "a positive number [m/s]", kPositive);
  return band;
}

void RequireUniqueBandNames(const std::vector<Table>& tables, const std::vector<BandSpec>& bands) {
  for (std::size_t i = 0; i < bands.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (bands[i].name == bands[j].name) {
        tables[i].Fail("name", "duplicate band name " + Quoted(bands[i].name, '"') + " (also the name of band[" +
                                   std::to_string(j) + "]); band names must be unique");
      }
    }
  }
}

}  // namespace

std::vector<BandSpec> ReadBands(const Table& root, const std::vector<PartSpec>& parts, const BoreSpec& bore) {
  std::vector<BandSpec> bands;
  const std::vector<Table> band_tables =
      root.Tables("band", {"name", "part", "x", "width", "clearance", "radius", "stiffness", "exponent", "damping",
                           "tilt_stiffness", "friction", "friction_circumferential", "seat_force", "tilt", "offset",
                           "smoothing", "slip_velocity"});
  if (std::string e = case_checks::BandsWithoutBore(band_tables.size(), bore); !e.empty())
    Fail(root.file(), band_tables.front().path(), band_tables.front().line(), std::move(e));
  for (const Table& t : band_tables) bands.push_back(ReadBand(t, parts, bore));
  RequireUniqueBandNames(band_tables, bands);
  return bands;
}

}  // namespace shotdyn::case_reading
