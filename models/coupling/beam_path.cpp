#include "models/coupling/beam_path.h"

#include <stdexcept>
#include <string>

#include "models/shot/contribution.h"

namespace shotdyn {

BeamPath::BeamPath(std::vector<std::array<int, 2>> elements, std::vector<std::array<double, 2>> reference_x_m)
    : elements_(std::move(elements)), reference_x_m_(std::move(reference_x_m)) {
  if (elements_.empty()) throw std::invalid_argument("BeamPath: no elements; expected at least one");
  if (reference_x_m_.size() != elements_.size())
    throw std::invalid_argument("BeamPath: " + std::to_string(reference_x_m_.size()) + " reference ranges for " +
                                std::to_string(elements_.size()) + " elements; expected one per element");
  for (size_t e = 0; e < elements_.size(); ++e) {
    const auto& [a, b] = elements_[e];
    const auto& [xa, xb] = reference_x_m_[e];
    const std::string which = "BeamPath element " + std::to_string(e);
    if (a < 0 || b < 0 || a == b)
      throw std::invalid_argument(which + ": nodes (" + std::to_string(a) + ", " + std::to_string(b) +
                                  "); expected two distinct non-negative node indices");
    if (!(xb > xa)) throw std::invalid_argument(which + ": reference x does not increase from node a to node b");
    if (e > 0 && (elements_[e - 1][1] != a || reference_x_m_[e - 1][1] != xa))
      throw std::invalid_argument(which + ": does not start where element " + std::to_string(e - 1) + " ends");
  }
}

double BeamPath::CurrentX_m(std::span<const double> y, int e, int end) const {
  const int node = elements_[static_cast<size_t>(e)][static_cast<size_t>(end)];
  return y[static_cast<size_t>(StateRow(node, node_offset::kPosition, 0))];
}

int BeamPath::FindElement(std::span<const double> y, double x_G, int first, int last) const {
  if (last < 0) last = ElementCount() - 1;
  // The first element in [first, last] whose b node is beyond x_G (x_G < x_b), else last.
  int lo = first, hi = last;
  while (lo < hi) {
    const int mid = lo + (hi - lo) / 2;
    if (x_G < CurrentX_m(y, mid, 1))
      hi = mid;
    else
      lo = mid + 1;
  }
  return lo;
}

std::array<int, 2> BeamPath::ElementsMeeting(double x_lo_m, double x_hi_m) const {
  const int n = ElementCount();
  int first = 0, last = n - 1;
  while (first < n - 1 && reference_x_m_[static_cast<size_t>(first)][1] < x_lo_m) ++first;
  while (last > first && reference_x_m_[static_cast<size_t>(last)][0] > x_hi_m) --last;
  return {first, last};
}

std::array<int, 2> BeamPath::CheckedRange(std::array<int, 2> elements, const std::string& owner) const {
  const int first = elements[0];
  const int last = elements[1] < 0 ? ElementCount() - 1 : elements[1];
  if (first < 0 || last < first || last >= ElementCount())
    throw std::invalid_argument(owner + ": barrel elements [" + std::to_string(elements[0]) + ", " +
                                std::to_string(elements[1]) + "]; expected a range inside the barrel's " +
                                std::to_string(ElementCount()) + " elements");
  return {first, last};
}

}  // namespace shotdyn
