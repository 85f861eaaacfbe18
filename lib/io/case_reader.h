#pragma once
// Reading a case file (TOML) into a validated CaseSpec.
//
// The reader is the only place where case input is checked: every key is known
// (an unknown key is an error with a did-you-mean suggestion), every value has
// the right type and a physical range, node references point at existing nodes,
// and defaults are filled in. Anything wrong throws InputError naming the file,
// the dotted key, the line (when toml++ reports one) and what was expected. The
// keys, units, defaults and ranges are those given in lib/io/case_spec.h.
//
// Defaults filled here: G = E / (2 (1 + ν)) when `nu` is given; `output.interval`
// = t_end / 1000; `output.nodes` = rear, middle and front node of every part;
// a NodeRef without `part` refers to the only part; `run.solver` = "ida-klu";
// `run.spin_reference` = first part, the node of the first spin drive on it
// (else node 0); [solver] options = the SolverOptions defaults. A NodeRef given
// by `x` is resolved to the nearest node (round(x / length · elements)) and keeps
// both `x_m` and `node`. `part.model` = flexible; `run.stop_at_shot_exit` = true
// (kept without a bore), `run.after_exit` = 0; `bore.origin_x` = 0,
// `bore.motion.pivot_x` = origin_x, rifling smooth, `rifling.band` = the only band,
// `coupling_time` = 1e-6 s; pressure, band and distributed-force `part` = the first
// part, `pressure.area` = π r_bore² (required without a bore); a band's clearance
// and radius each from the other (radius = r_bore − c), `friction_circumferential`
// = `friction`; an interface's `from_x` / `to_x` = the overlap of its two parts'
// extents [base_x, base_x + length].
//
// CSV tables (`bore.profile`, `bore.motion.table`, `pressure.table`) are read here
// with ReadCsvTable (lib/io/csv_table.h); a relative path is resolved against the
// case file's folder (the current directory for ReadCaseString) and the resolved
// path is stored. A CSV error becomes an InputError at the case key, its message
// carrying the CSV's own file, line and column.

#include <string>
#include <string_view>
#include <vector>

#include "lib/io/case_overrides.h"
#include "lib/io/case_spec.h"
#include "lib/io/input_error.h"

namespace shotdyn {

/// Reads and validates the case file at `path`. `solver_names` are the accepted
/// values of `run.solver` (normally SolverNames()). CaseSpec::source = `path`.
/// `overrides` (lib/io/case_overrides.h) are applied to the parsed document before
/// it is validated; an error at an overridden key names the override.
/// Throws InputError for any bad input, including a file that cannot be read.
[[nodiscard]] CaseSpec ReadCaseFile(const std::string& path, const std::vector<std::string>& solver_names,
                                    const std::vector<CaseOverride>& overrides = {});

/// As ReadCaseFile, for TOML text already in memory; `source_name` is used in
/// messages and stored in CaseSpec::source. Relative CSV paths are resolved against
/// `case_dir` (the text's own folder when it was read from a file; "" = the current
/// directory).
[[nodiscard]] CaseSpec ReadCaseString(std::string_view toml_text, const std::string& source_name,
                                      const std::vector<std::string>& solver_names,
                                      const std::vector<CaseOverride>& overrides = {},
                                      const std::string& case_dir = "");

}  // namespace shotdyn
