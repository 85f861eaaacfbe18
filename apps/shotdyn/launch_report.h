#pragma once
// The launch parameters at shot exit as the program reports them: a JSON block for
// summary.json and the lines printed at the end of a run.

#include <nlohmann/json.hpp>

#include "models/output/recorder.h"

namespace shotdyn {

[[nodiscard]] nlohmann::json LaunchJson(const ShotModel& model, const RunResults& results);
void PrintLaunch(const ShotModel& model, const RunResults& results);

}  // namespace shotdyn
