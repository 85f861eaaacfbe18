#include "models/shot/assembler.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <stdexcept>
#include <string>

namespace shotdyn {

void Footprint::AddNodeRows(int node, int block, int count) {
  for (int k = 0; k < count; ++k) AddRow(StateRow(node, block, k));
}

void Footprint::AddBlock(std::span<const Index> rows, std::span<const Index> cols) {
  for (Index r : rows)
    for (Index c : cols) AddEntry(r, c);
}

std::vector<CscPattern::Index> NodeRows(int node, int block, int count) {
  std::vector<CscPattern::Index> rows;
  for (int k = 0; k < count; ++k) rows.push_back(StateRow(node, block, k));
  return rows;
}

void Contribution::AddJacobian(const EvalPoint& at, double cj, std::span<const CscPattern::Index> scatter,
                               std::span<double> values) const {
  std::array<double, kMaxLocalEntries> local;
  const size_t n = scatter.size();
  Jacobian(at, cj, std::span(local.data(), n));
  for (size_t k = 0; k < n; ++k) values[static_cast<size_t>(scatter[k])] += local[k];
}

void Contribution::AddResidual(const EvalPoint& at, std::span<const CscPattern::Index> rows, std::span<double> r) const {
  std::array<double, kMaxLocalRows> local;
  const size_t n = rows.size();
  Residual(at, std::span(local.data(), n));
  for (size_t k = 0; k < n; ++k) r[static_cast<size_t>(rows[k])] += local[k];
}

Assembler::Assembler(int size, std::vector<std::unique_ptr<Contribution>> contributions)
    : size_(size), contributions_(std::move(contributions)) {
  std::vector<Footprint> footprints;
  PatternBuilder pb(size_);
  footprint_begin_.push_back(0);
  for (const auto& owned : contributions_) {
    const Contribution& c = *owned;
    const SegmentedContribution* seg = c.AsSegmented();
    segmented_.push_back(seg);
    const int count = seg ? seg->SegmentCount() : 1;
    if (seg && count < 1)
      throw std::invalid_argument(c.Name() + " declares " + std::to_string(count) + " segments; at least 1");
    for (int s = 0; s < count; ++s) {
      Footprint& f = footprints.emplace_back();
      if (seg)
        seg->DeclareSegment(s, f);
      else
        c.Declare(f);
      const std::string what = seg ? c.Name() + " segment " + std::to_string(s) : c.Name();
      auto inside = [&](Index k) { return k >= 0 && k < size_; };
      if (f.Rows().size() > static_cast<size_t>(kMaxLocalRows) || f.Entries().size() > static_cast<size_t>(kMaxLocalEntries))
        throw std::invalid_argument(what + " declares " + std::to_string(f.Rows().size()) + " rows and " +
                                    std::to_string(f.Entries().size()) + " Jacobian entries; at most " +
                                    std::to_string(kMaxLocalRows) + " and " + std::to_string(kMaxLocalEntries));
      if (!std::all_of(f.Rows().begin(), f.Rows().end(), inside) ||
          !std::all_of(f.Entries().begin(), f.Entries().end(), [&](const auto& e) { return inside(e.first) && inside(e.second); }))
        throw std::invalid_argument(what + " declares a row or column outside the model's " + std::to_string(size_) +
                                    " unknowns");
      for (const auto& [row, col] : f.Entries()) pb.Add(row, col);
    }
    footprint_begin_.push_back(footprints.size());
  }
  pattern_ = pb.Build();
  row_begin_.push_back(0);
  entry_begin_.push_back(0);
  for (const Footprint& f : footprints) {
    rows_.insert(rows_.end(), f.Rows().begin(), f.Rows().end());
    for (const auto& [row, col] : f.Entries()) scatter_.push_back(pattern_.At(row, col));
    row_begin_.push_back(rows_.size());
    entry_begin_.push_back(scatter_.size());
  }
  std::vector<char> touched(static_cast<size_t>(size_), 0);
  for (size_t k = 0; k < footprints.size(); ++k) {
    const auto& rows = footprints[k].Rows();
    const auto owner = std::upper_bound(footprint_begin_.begin(), footprint_begin_.end(), k) - footprint_begin_.begin() - 1;
    bool in_place = !rows.empty() && segmented_[static_cast<size_t>(owner)] == nullptr;
    for (size_t j = 0; j < rows.size(); ++j)
      in_place = in_place && rows[j] == rows[0] + static_cast<Index>(j) && !touched[static_cast<size_t>(rows[j])];
    for (Index row : rows) touched[static_cast<size_t>(row)] = 1;
    residual_in_place_.push_back(in_place);
  }
  for (size_t i = 0; i < contributions_.size(); ++i) {
    const size_t fp = footprint_begin_[i];
    residual_slots_.push_back({contributions_[i].get(), segmented_[i], row_begin_[fp], row_begin_[fp + 1] - row_begin_[fp],
                               residual_in_place_[fp] != 0});
  }
}

size_t Assembler::ActiveFootprint(size_t i, int segment) const {
  assert(segment >= 0 && static_cast<size_t>(segment) < footprint_begin_[i + 1] - footprint_begin_[i]);
  return footprint_begin_[i] + static_cast<size_t>(segment);
}

EvalStatus Assembler::Residual(double t, std::span<const double> y, std::span<const double> yp,
                               std::span<double> r) const {
  // −0 is the identity of IEEE addition (−0 + x = x for every x, signed zeros included), so
  // the first contribution to a row lands in it exactly as if it were assigned.
  std::fill(r.begin(), r.end(), -0.0);
  const EvalPoint at{t, y, yp};
  std::array<double, kMaxLocalRows> local;
  const std::span<const Index> rows(rows_);
  for (size_t i = 0; i < residual_slots_.size(); ++i) {
    const ResidualSlot& slot = residual_slots_[i];
    if (slot.segmented != nullptr) {
      const int s = slot.segmented->ActiveSegment(at);
      if (s < 0) continue;  // a segmented contribution acting nowhere now
      const size_t fp = ActiveFootprint(i, s);
      const size_t begin = row_begin_[fp], n = row_begin_[fp + 1] - begin;
      slot.segmented->SegmentResidual(s, at, std::span(local.data(), n));
      for (size_t k = 0; k < n; ++k) r[static_cast<size_t>(rows_[begin + k])] += local[k];
    } else if (slot.in_place) {  // the first term of each of its rows: −0 + x = x
      slot.contribution->Residual(at, r.subspan(static_cast<size_t>(rows[slot.row_begin]), slot.row_count));
    } else {
      slot.contribution->AddResidual(at, rows.subspan(slot.row_begin, slot.row_count), r);
    }
  }
  for (double v : r)
    if (!std::isfinite(v)) return EvalStatus::kRecoverable;
  return EvalStatus::kOk;
}

EvalStatus Assembler::Jacobian(double t, std::span<const double> y, std::span<const double> yp, double cj,
                               std::span<double> values) const {
  std::fill(values.begin(), values.end(), 0.0);
  const EvalPoint at{t, y, yp};
  std::array<double, kMaxLocalEntries> local;
  for (size_t i = 0; i < contributions_.size(); ++i) {
    const SegmentedContribution* seg = segmented_[i];
    const int s = seg ? seg->ActiveSegment(at) : 0;
    if (s < 0) continue;  // a segmented contribution acting nowhere now
    const size_t fp = ActiveFootprint(i, s);
    const size_t begin = entry_begin_[fp], n = entry_begin_[fp + 1] - begin;
    if (n == 0) continue;
    if (seg == nullptr) {
      contributions_[i]->AddJacobian(at, cj, std::span<const Index>(scatter_).subspan(begin, n), values);
      continue;
    }
    seg->SegmentJacobian(s, at, cj, std::span(local.data(), n));
    for (size_t k = 0; k < n; ++k) values[static_cast<size_t>(scatter_[begin + k])] += local[k];
  }
  for (double v : values)
    if (!std::isfinite(v)) return EvalStatus::kRecoverable;
  return EvalStatus::kOk;
}

}  // namespace shotdyn
