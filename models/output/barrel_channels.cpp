#include "models/output/barrel_channels.h"

#include <array>

#include "models/barrel/sliding_bearing.h"
#include "models/coupling/band_barrel_contact.h"

namespace shotdyn {

std::vector<std::string> BarrelChannelNames(const ShotModel& model) {
  std::vector<std::string> names;
  if (model.Barrel() == nullptr) return names;
  for (size_t b = 0; b < model.Bearings().size(); ++b) {
    const std::string prefix = "bearing[" + std::to_string(b) + "].";
    names.push_back(prefix + "force_y_N");
    names.push_back(prefix + "force_z_N");
  }
  if (model.BreechPressureLoad() != nullptr) names.push_back("breech_pressure_force_N");
  static const char* kBand[BandBarrelContact::kChannels] = {"normal_force_N", "penetration_m", "friction_torque_N_m",
                                                            "friction_force_N", "friction_power_W"};
  for (const BandBarrelContact* band : model.BarrelBands())
    for (const char* c : kBand) names.push_back("band." + band->Params().name + "." + c);
  return names;
}

void AppendBarrelChannelValues(const ShotModel& model, double t, std::span<const double> y, std::vector<double>& out) {
  if (model.Barrel() == nullptr) return;
  for (const SlidingBearing* bearing : model.Bearings()) {
    const Vec3<double> f_G = bearing->Force_G(t, y);
    out.push_back(f_G(1));
    out.push_back(f_G(2));
  }
  if (const Load* breech = model.BreechPressureLoad()) {
    std::array<NodeKinematics<double>, kMaxLoadNodes> x;
    std::array<NodeWrench<double>, kMaxLoadNodes> w;
    const size_t k = breech->Nodes().size();
    model.GatherLoadState(*breech, y, std::span(x.data(), k));
    breech->Evaluate(t, std::span<const NodeKinematics<double>>(x.data(), k), std::span(w.data(), k));
    out.push_back(w[0].f_G(0));  // node 0 of the load is the breech (models/barrel/barrel_loads.h)
  }
  for (const BandBarrelContact* band : model.BarrelBands()) {
    const size_t first = out.size();
    out.resize(first + BandBarrelContact::kChannels);
    band->Channels(t, y, std::span(out.data() + first, BandBarrelContact::kChannels));
  }
}

}  // namespace shotdyn
