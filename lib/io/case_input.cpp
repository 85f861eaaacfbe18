#include "lib/io/case_input.h"

#include <fstream>
#include <sstream>

#include "lib/io/case_reader.h"

namespace shotdyn {

CaseInput ReadCaseInputFile(const std::string& path, const std::vector<std::string>& solver_names,
                            const std::vector<CaseOverride>& overrides) {
  CaseInput input;
  input.spec = ReadCaseFile(path, solver_names, overrides);
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  input.text = ss.str();
  if (!overrides.empty()) input.text = ApplyOverridesToText(input.text, input.spec.source, overrides);
  return input;
}

CaseInput ReadCaseInputString(std::string_view toml_text, const std::string& source_name,
                              const std::vector<std::string>& solver_names, const std::vector<CaseOverride>& overrides,
                              const std::string& case_dir) {
  CaseInput input;
  input.spec = ReadCaseString(toml_text, source_name, solver_names, overrides, case_dir);
  input.text = overrides.empty() ? std::string(toml_text) : ApplyOverridesToText(toml_text, input.spec.source, overrides);
  return input;
}

}  // namespace shotdyn
