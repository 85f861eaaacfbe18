#pragma once
// Case.run: RunCase (models/output/case_run.h) on a worker thread with the GIL released,
// while the calling thread polls Python's signal handlers (PyErr_CheckSignals) every
// 50 ms; a KeyboardInterrupt (Ctrl-C) sets the solver's interrupt flag
// (SolverOptions::interrupt), so the run stops at its next step and writes the outputs so
// far, marked incomplete ("status": "interrupted").

#include <string>

#include "python/src/case_binding.h"

namespace shotdyn::python {

/// Returns the text of summary.json. Throws shotdyn.InputError (as BadInput) when the
/// model cannot be built or the solver refuses it; std::runtime_error when an output
/// cannot be written.
[[nodiscard]] std::string RunInterruptibly(const CaseData& c, const std::string& output_dir);

}  // namespace shotdyn::python
