#include "models/output/contact_onsets.h"

namespace shotdyn {

ContactOnsetCounter::ContactOnsetCounter(std::span<const std::string> channel_names) {
  const std::string prefix = "band.", suffix = ".penetration_m";
  for (size_t i = 0; i < channel_names.size(); ++i) {
    const std::string& n = channel_names[i];
    if (n.size() > prefix.size() + suffix.size() && n.compare(0, prefix.size(), prefix) == 0 &&
        n.compare(n.size() - suffix.size(), suffix.size(), suffix) == 0) {
      channel_.push_back(i);
      onsets_.push_back({n.substr(prefix.size(), n.size() - prefix.size() - suffix.size()), {}});
    }
  }
  last_.assign(channel_.size(), 0.0);
}

void ContactOnsetCounter::Observe(double t, std::span<const double> channels, bool in_bore) {
  for (size_t b = 0; b < channel_.size(); ++b) {
    const double penetration = channels[channel_[b]];
    // A band already in contact at the first output (a seated interference fit) is no onset.
    if (!first_ && in_bore && last_[b] <= 0.0 && penetration > 0.0) onsets_[b].times_s.push_back(t);
    last_[b] = penetration;
  }
  first_ = false;
}

}  // namespace shotdyn
