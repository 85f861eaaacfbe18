#pragma once
// BeamPath: the elements of one beam structure (a barrel, a flexible part) in order along
// x_G, as a load acting at a moving axial station sees them (docs/theory.md, "Moving-station
// coupling"). Given the state it names the element whose current nodal x range holds a
// station; the kernel in models/coupling/moving_station.h then places the station on that
// element's deformed centreline and shares a force there onto its two nodes.
//
// The path is immutable; the nodes' x is read from the state on every call, so a recoiling,
// sliding or stretching structure is followed wherever it is.

#include <array>
#include <span>
#include <string>
#include <vector>

namespace shotdyn {

class BeamPath {
 public:
  BeamPath() = default;
  /// `elements`: global node indices (a, b) of each element, in order along +x_G, each
  /// element's b being the next one's a (checked); `reference_x_m`: the x of each element's
  /// nodes in the stress-free, unrecoiled structure (a material station along it, e.g. for a
  /// twist law fixed in the barrel), increasing. Throws std::invalid_argument otherwise.
  BeamPath(std::vector<std::array<int, 2>> elements, std::vector<std::array<double, 2>> reference_x_m);

  [[nodiscard]] int ElementCount() const { return static_cast<int>(elements_.size()); }
  [[nodiscard]] const std::array<int, 2>& Nodes(int e) const { return elements_[static_cast<size_t>(e)]; }
  [[nodiscard]] const std::array<double, 2>& ReferenceX_m(int e) const { return reference_x_m_[static_cast<size_t>(e)]; }

  /// Current x_G of node a (end 0) or b (end 1) of element e, from the state y.
  [[nodiscard]] double CurrentX_m(std::span<const double> y, int e, int end) const;

  /// The element in [first, last] (last < 0: the path's last) whose current nodal range
  /// [x_a, x_b) holds x_G: a station exactly on a shared node belongs to the element after
  /// it; stations before the range go to `first`, after it to `last` (the kernel clamps ξ
  /// there). Binary search, O(log E); assumes the current nodal x increase along the path.
  [[nodiscard]] int FindElement(std::span<const double> y, double x_G, int first = 0, int last = -1) const;

  /// The elements whose reference range meets [x_lo, x_hi] (e.g. a band's travel plus a
  /// margin for recoil and stretch), as [first, last]; the nearest end element when none does.
  [[nodiscard]] std::array<int, 2> ElementsMeeting(double x_lo_m, double x_hi_m) const;

  /// `elements` as [first, last] with a negative last meaning the path's last element; throws
  /// std::invalid_argument, naming `owner`, unless the range lies inside the path.
  [[nodiscard]] std::array<int, 2> CheckedRange(std::array<int, 2> elements, const std::string& owner) const;

 private:
  std::vector<std::array<int, 2>> elements_;
  std::vector<std::array<double, 2>> reference_x_m_;
};

}  // namespace shotdyn
