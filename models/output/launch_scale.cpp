#include "models/output/launch_scale.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace shotdyn {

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
  if (name == "axial_acceleration_m_s2") {
    const double t = value("t_s");
    return {t > 0 ? value("axial_velocity_m_s") / t : 0.0, "axial velocity / time at exit (mean in-bore acceleration)"};
  }
  return {value(name), "|" + name + "|"};
}

}  // namespace shotdyn
