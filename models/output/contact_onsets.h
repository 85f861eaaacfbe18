#pragma once
// Band-contact onsets in bore: every time a band's radial offset beyond its clearance turns
// from ≤ 0 to > 0, sampled at the run's outputs. A launch value that jumps between
// neighbouring parameter values usually has a different onset list on each side (a front
// band striking the bore once more late in bore): the onsets tell a rough dependence from a
// smooth one (docs/firing.md §9). A contact shorter than the output interval can be missed.

#include <span>
#include <string>
#include <vector>

namespace shotdyn {

struct BandOnsets {
  std::string band;             ///< the band's name
  std::vector<double> times_s;  ///< the first output time of each contact, in bore
};

class ContactOnsetCounter {
 public:
  /// `channel_names` are the launch channels (LaunchParameters); the bands are found by
  /// their "band.<name>.penetration_m" channels.
  explicit ContactOnsetCounter(std::span<const std::string> channel_names);
  /// One output: the channel values at time t; onsets count only while `in_bore`.
  void Observe(double t, std::span<const double> channels, bool in_bore);
  [[nodiscard]] const std::vector<BandOnsets>& Onsets() const { return onsets_; }

 private:
  std::vector<size_t> channel_;    ///< per band, its penetration channel
  std::vector<double> last_;       ///< per band, the penetration at the previous output
  std::vector<BandOnsets> onsets_;
  bool first_ = true;
};

}  // namespace shotdyn
