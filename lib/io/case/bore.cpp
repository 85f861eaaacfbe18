// [bore]: radius, muzzle, profile and motion tables; [bore.rifling].
#include <algorithm>
#include <string>
#include <utility>

#include "lib/io/case/case_sections.h"
#include "lib/io/number_text.h"

namespace shotdyn::case_reading {
namespace {

BoreSpec ReadBoreTable(const Table& t, const fs::path& case_dir, bool barrel) {
  BoreSpec bore;
  bore.present = true;
  // With a [barrel], its inner diameter sets the radius (ReadBarrel).
  if (barrel) t.Reject("radius", "with a [barrel]: the barrel's inner diameter sets the bore radius");
  else bore.radius_m = t.Number("radius", "a positive number [m] (half the calibre)", kPositive);
  bore.origin_x_m = t.NumberOr("origin_x", 0.0, "a finite number [m]", kAnyFinite);
  const double origin_x_m = bore.origin_x_m;
  bore.muzzle_x_m = t.Number("muzzle_x", "a number [m] greater than origin_x = " + FormatDouble(origin_x_m),
                             [&](double v) { return v > origin_x_m; });
  if (auto path = OptionalCsvPath(t, "profile", case_dir)) {
    bore.profile_file = std::move(*path);
    const CsvTable csv = ReadCsvAt(t, "profile", bore.profile_file, {"x", "y", "z"});
    RequireIncreasingColumn(t, "profile", csv, "x");
    bore.profile_x_m = csv.Column("x");
    bore.profile_y_m = csv.Column("y");
    bore.profile_z_m = csv.Column("z");
  }
  if (const auto motion = t.OptionalTable("motion", {"table", "pivot_x"})) {
    auto path = OptionalCsvPath(*motion, "table", case_dir);
    if (!path) motion->FailMissing("table", "a CSV file with columns t, y, z, pitch, yaw");
    bore.motion_file = std::move(*path);
    const CsvTable csv = ReadCsvAt(*motion, "table", bore.motion_file, {"t", "y", "z", "pitch", "yaw"});
    RequireIncreasingColumn(*motion, "table", csv, "t");
    bore.motion_t_s = csv.Column("t");
    bore.motion_y_m = csv.Column("y");
    bore.motion_z_m = csv.Column("z");
    bore.motion_pitch_rad = csv.Column("pitch");
    bore.motion_yaw_rad = csv.Column("yaw");
    bore.motion_pivot_x_m = motion->NumberOr("pivot_x", bore.origin_x_m, "a finite number [m]", kAnyFinite);
  }
  return bore;
}

RiflingSpec ReadRiflingTable(const Table& t, const std::vector<BandSpec>& bands) {
  RiflingSpec rifling;
  rifling.type = t.Choice<RiflingSpec::Type>("type",
                                             {{"smooth", RiflingSpec::Type::kSmooth},
                                              {"engraved", RiflingSpec::Type::kEngraved},
                                              {"slipping", RiflingSpec::Type::kSlipping}},
                                             RiflingSpec::Type::kSmooth);
  if (rifling.type == RiflingSpec::Type::kSmooth) {
    for (auto key : {"twist", "twist_start", "band", "coupling_time"}) {
      t.Reject(key, "with type = \"smooth\" (the default); it applies only to a rifled bore");
    }
    return rifling;
  }
  rifling.twist_calibres = t.Number("twist", "a positive number [calibres per turn]", kPositive);
  rifling.twist_start_calibres = t.NumberOr(
      "twist_start", 0.0, "a non-negative number [calibres per turn] (0 = constant twist)", kNonNegative);
  std::vector<std::string_view> names;
  for (const BandSpec& band : bands) names.emplace_back(band.name);
  if (bands.empty()) {
    t.Fail(t.Has("band") ? "band" : "type",
           "a rifled bore needs a [[band]] to engage the rifling; the case has no [[band]] tables");
  }
  if (const auto name = t.OptionalString("band", "the name of a band")) {
    if (std::string e = case_checks::RiflingBand(*name, bands); !e.empty()) t.Fail("band", std::move(e));
    rifling.band = *name;
  } else if (bands.size() == 1) {
    rifling.band = bands.front().name;
  } else {
    t.FailMissing("band", "the name of the band that engages the rifling, one of " + JoinQuoted(names, '"') +
                              " (required when the case has several bands)");
  }
  if (rifling.type == RiflingSpec::Type::kEngraved) {
    rifling.coupling_time_s = t.NumberOr("coupling_time", rifling.coupling_time_s, "a positive number [s]", kPositive);
  } else {
    t.Reject("coupling_time", "unless type = \"engraved\"");
  }
  return rifling;
}

}  // namespace

BoreSpec ReadBore(const Table& root, const fs::path& case_dir) {
  const auto bore = root.OptionalTable("bore", {"radius", "origin_x", "muzzle_x", "profile", "motion", "rifling"});
  if (!bore) return BoreSpec{};
  return ReadBoreTable(*bore, case_dir, root.Has("barrel"));
}

RiflingSpec ReadRifling(const Table& root, const std::vector<BandSpec>& bands) {
  const auto bore = root.OptionalTable("bore", {"radius", "origin_x", "muzzle_x", "profile", "motion", "rifling"});
  if (!bore) return RiflingSpec{};
  const auto rifling = bore->OptionalTable("rifling", {"type", "twist", "twist_start", "band", "coupling_time"});
  if (!rifling) return RiflingSpec{};
  return ReadRiflingTable(*rifling, bands);
}

}  // namespace shotdyn::case_reading
