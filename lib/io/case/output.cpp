// [output]: output interval, snapshot times, history nodes, ParaView.
#include <algorithm>
#include <string>
#include <utility>

#include "lib/io/case/case_sections.h"
#include "lib/io/number_text.h"

namespace shotdyn::case_reading {
namespace {

OutputSpec ReadOutputTable(const Table& t, const std::vector<PartSpec>& parts, double t_end_s) {
  OutputSpec output;
  output.interval_s = t.NumberOr("interval", t_end_s / 1000.0,
                                 "a number in " + Range(0.0, t_end_s, '(', ']') + " [s] (0 < interval <= t_end)",
                                 [&](double v) { return v > 0.0 && v <= t_end_s; });
  if (output.interval_s < t_end_s / kMaxOutputs)
    t.Fail("interval", "expected at most " + FormatDouble(kMaxOutputs) + " outputs, i.e. an interval >= t_end / " +
                           FormatDouble(kMaxOutputs) + " = " + FormatDouble(t_end_s / kMaxOutputs) + " s, got " +
                           FormatDouble(output.interval_s));
  if (auto times = t.OptionalNumbers("snapshot_times", "times in " + Range(0.0, t_end_s, '[', ']') + " s (0 to t_end)",
                                     [&](double v) { return v >= 0.0 && v <= t_end_s; })) {
    std::sort(times->begin(), times->end());
    times->erase(std::unique(times->begin(), times->end()), times->end());
    output.snapshot_times_s = std::move(*times);
  }
  output.paraview = t.OptionalBool("paraview").value_or(false);
  output.energy_audit = t.OptionalBool("energy_audit").value_or(false);
  if (output.paraview && output.snapshot_times_s.empty())
    t.Fail("paraview", "ParaView frames are written at the snapshot times: expected output.snapshot_times to list "
                       "at least one time when paraview = true");

  const toml::node* nodes = t.Find("nodes");
  if (nodes == nullptr) {
    for (const PartSpec& part : parts) {
      std::vector<int> indices = {0, part.elements / 2, part.elements};
      indices.erase(std::unique(indices.begin(), indices.end()), indices.end());
      for (int index : indices) output.history_nodes.push_back(NodeRef{part.name, index, std::nullopt});
    }
    return output;
  }
  const std::string item_expectation = "a node index of part " + Quoted(parts.front().name, '"') +
                                       " or an inline table { part = \"...\", node = N } or { part = \"...\", x = X }";
  const toml::array* array = nodes->as_array();
  if (array == nullptr) t.Fail("nodes", "expected an array, each item " + item_expectation + "; got " + Describe(*nodes));
  for (std::size_t i = 0; i < array->size(); ++i) {
    const toml::node& item = *array->get(i);
    const std::string key = t.KeyPath("nodes") + "[" + std::to_string(i) + "]";
    if (item.is_integer()) {
      const PartSpec& first = parts.front();
      const int index = static_cast<int>(IntegerAt(t.file(), item, key, 0, first.elements,
                                                   "a node index in 0.." + std::to_string(first.elements) +
                                                       " of part " + Quoted(first.name, '"') +
                                                       " (integer items refer to the first part)"));
      output.history_nodes.push_back(NodeRef{first.name, index, std::nullopt});
    } else if (const toml::table* table = item.as_table()) {
      output.history_nodes.push_back(ReadNodeRef(Table(t.file(), *table, key, kNodeRefKeys, LineOf(*table)), parts));
    } else {
      Fail(t.file(), key, LineOf(item), "expected " + item_expectation + ", got " + Describe(item));
    }
  }
  return output;
}

}  // namespace

OutputSpec ReadOutput(const Table& root, const std::vector<PartSpec>& parts, double t_end_s) {
  return ReadOutputTable(root.TableOrEmpty("output", {"interval", "snapshot_times", "nodes", "paraview", "energy_audit"}), parts,
                           t_end_s);
}

}  // namespace shotdyn::case_reading
