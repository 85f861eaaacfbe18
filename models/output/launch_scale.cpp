#include "models/output/launch_scale.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace shotdyn {
namespace {

struct MuzzlePair {
  const char* first;
  const char* second;
  const char* basis;
};
constexpr MuzzlePair kMuzzlePairs[] = {
    {"barrel.muzzle_y_m", "barrel.muzzle_z_m", "max(|muzzle y|, |muzzle z|)"},
    {"barrel.muzzle_velocity_y_m_s", "barrel.muzzle_velocity_z_m_s", "max(|muzzle velocity y|, |muzzle velocity z|)"},
    {"barrel.muzzle_pitch_rad", "barrel.muzzle_yaw_rad", "max(|muzzle pitch|, |muzzle yaw|)"},
    {"barrel.muzzle_pitch_rate_rad_s", "barrel.muzzle_yaw_rate_rad_s", "max(|muzzle pitch rate|, |muzzle yaw rate|)"},
};

}  // namespace

LaunchScale LaunchParameterScale(const std::string& name, const std::map<std::string, double>& values) {
  auto value = [&](const std::string& n) {
    const auto it = values.find(n);
    return it == values.end() || !std::isfinite(it->second) ? 0.0 : std::abs(it->second);
  };
  auto larger = [&](const std::vector<std::string>& names, const std::string& basis) {
    double s = 0;
    for (const auto& n : names) s = std::max(s, value(n));
    return LaunchScale{s, basis};
  };
  auto is_bend = [](const std::string& n) { return n.rfind("bend", 0) == 0 || n == "max_bend_in_bore_m"; };
  if (name == "pitch_rad" || name == "yaw_rad") return larger({"pitch_rad", "yaw_rad"}, "max(|pitch|, |yaw|)");
  if (name == "pitch_rate_rad_s" || name == "yaw_rate_rad_s")
    return larger({"pitch_rate_rad_s", "yaw_rate_rad_s"}, "max(|pitch rate|, |yaw rate|)");
  if (name == "bounce_y_m" || name == "bounce_z_m")
    return larger({"bounce_y_m", "bounce_z_m"}, "max(|bounce y|, |bounce z|)");
  if (name == "bounce_velocity_y_m_s" || name == "bounce_velocity_z_m_s")
    return larger({"bounce_velocity_y_m_s", "bounce_velocity_z_m_s"}, "max(|bounce velocity y|, |bounce velocity z|)");
  if (name == "spin_rate_rad_s")
    return larger({"spin_rate_rad_s", "pitch_rate_rad_s", "yaw_rate_rad_s"}, "max(|spin rate|, |pitch rate|, |yaw rate|)");
  if (is_bend(name)) {
    std::vector<std::string> bends;
    for (const auto& [n, v] : values)
      if (is_bend(n)) bends.push_back(n);
    return larger(bends, "the largest bend (at exit, by part, in bore)");
  }
  // The muzzle's motion at exit (`barrel.` entries), by pairs as the shot's: its y and z are
  // the same kind of motion, one of them often near zero (a gun that droops in y only).
  for (const auto& [first, second, basis] : kMuzzlePairs)
    if (name == first || name == second) return larger({first, second}, basis);
  if (name == "axial_acceleration_m_s2") {
    const double t = value("t_s");
    return {t > 0 ? value("axial_velocity_m_s") / t : 0.0, "axial velocity / time at exit (mean in-bore acceleration)"};
  }
  return {value(name), "|" + name + "|"};
}

}  // namespace shotdyn
