#include "apps/shotdyn/sensitivity_command.h"

#include <filesystem>

#include "apps/shotdyn/interrupt.h"
#include "apps/shotdyn/run_command.h"

namespace shotdyn {

std::string SensitivityParamsOverride(const std::vector<std::string>& keys) {
  std::string value = "sensitivity.params=[";
  for (size_t i = 0; i < keys.size(); ++i) {
    value += i == 0 ? "\"" : ", \"";
    for (const char c : keys[i]) {
      if (c == '"' || c == '\\') value += '\\';
      value += c;
    }
    value += "\"";
  }
  return value + "]";
}

int SensitivityCommand(const SensitivityCommandOptions& options) {
  RunCommandOptions run;
  run.case_path = options.case_path;
  run.output_dir = options.output_dir.empty()
                       ? (std::filesystem::path("out") /
                          (std::filesystem::path(options.case_path).stem().string() + "_sensitivity"))
                             .string()
                       : options.output_dir;
  run.overrides = options.overrides;
  if (!options.params.empty()) run.overrides.push_back(SensitivityParamsOverride(options.params));
  if (options.error_control)
    run.overrides.push_back(std::string("sensitivity.error_test=") + (*options.error_control ? "true" : "false"));
  run.sensitivity_jacobian = options.jacobian_action;
  run.sensitivity_tolerance_factor = options.tolerance_factor;
  run.sensitivity_corrector = options.corrector;
  run.require_sensitivity = true;
  run.quiet = options.quiet;
  run.interrupt = &InterruptFlag();
  run.interrupt_signal = &InterruptSignal;
  return RunCommand(run);
}

}  // namespace shotdyn
