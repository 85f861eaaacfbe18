#pragma once
// The launch parameters at shot exit as printed at the end of a run (summary.json's
// `launch` block is written by models/output/run_summary.h).

#include "models/output/recorder.h"

namespace shotdyn {

void PrintLaunch(const ShotModel& model, const RunResults& results);

}  // namespace shotdyn
