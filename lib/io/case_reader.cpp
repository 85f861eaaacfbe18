#include "lib/io/case_reader.h"

#include <toml++/toml.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "lib/io/case/case_sections.h"
#include "lib/io/case/case_table.h"
#include "lib/io/toml_overrides.h"

namespace shotdyn {
namespace {

namespace fs = std::filesystem;

// The sections in file order (lib/io/case/*.cpp, one per section). The order is the order
// in which errors are found: each section may use what the ones before it produced.
CaseSpec ReadCase(const toml::table& document, const std::string& file, const fs::path& case_dir,
                  const std::vector<std::string>& solver_names) {
  using namespace case_reading;
  const Table root(file, document, "",
                   {"title", "description", "run", "solver", "part", "pin", "spin_drive", "nodal_force", "initial",
                    "output", "bore", "barrel", "pressure", "distributed_force", "band", "interface", "gravity",
                    "user_load", "sensitivity"},
                   0);
  CaseSpec spec;
  spec.source = file;
  spec.title = root.OptionalString("title", "a string").value_or("");
  spec.description = root.OptionalString("description", "a string").value_or("");

  const Table run = RunTable(root);
  spec.run = ReadRun(run, solver_names);
  spec.solver = ReadSolverOptions(root, run);
  spec.parts = ReadParts(root);
  spec.bore = ReadBore(root, case_dir);
  spec.barrel = ReadBarrel(root, spec.bore, case_dir);
  spec.bands = ReadBands(root, spec.parts, spec.bore);
  CheckBarrelAgainstBands(root, spec.barrel, spec.bore, spec.bands);
  spec.rifling = ReadRifling(root, spec.bands);
  spec.pressure = ReadPressure(root, spec.parts, spec.bore, case_dir);
  spec.distributed_forces = ReadDistributedForces(root, spec.parts);
  spec.interfaces = ReadInterfaces(root, spec.parts, spec.run.shot_model);
  spec.user_loads = ReadUserLoads(root);
  spec.gravity = ReadGravity(root);
  spec.pins = ReadPins(root, spec.parts);
  spec.drives = ReadSpinDrives(root, spec.parts);
  spec.forces = ReadNodalForces(root, spec.parts);
  ReadSpinReference(run, spec.parts, spec.run);
  spec.initial = ReadInitial(root);
  spec.output = ReadOutput(root, spec.parts, spec.run.t_end_s);
  spec.sensitivity = ReadSensitivity(root);
  return spec;
}

CaseSpec ReadCaseText(std::string_view toml_text, const std::string& source_name, const fs::path& case_dir,
                      const std::vector<std::string>& solver_names, const std::vector<CaseOverride>& overrides) {
  toml::table document;
  try {
    document = toml::parse(toml_text, std::string_view(source_name));
  } catch (const toml::parse_error& error) {
    throw InputError(source_name, "", case_reading::LineOf(error.source()),
                     "invalid TOML: " + std::string(error.description()));
  }
  if (overrides.empty()) return ReadCase(document, source_name, case_dir, solver_names);
  const auto applied = detail::ApplyOverrides(document, source_name, overrides);
  try {
    return ReadCase(document, source_name, case_dir, solver_names);
  } catch (const InputError& error) {
    detail::RethrowNamingOverride(error, applied);
  }
}

}  // namespace

CaseSpec ReadCaseString(std::string_view toml_text, const std::string& source_name,
                        const std::vector<std::string>& solver_names, const std::vector<CaseOverride>& overrides,
                        const std::string& case_dir) {
  return ReadCaseText(toml_text, source_name, fs::path(case_dir), solver_names, overrides);
}

CaseSpec ReadCaseFile(const std::string& path, const std::vector<std::string>& solver_names,
                      const std::vector<CaseOverride>& overrides) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "", 0, "cannot read the case file: it is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", 0, "cannot open the case file: " + std::string(std::strerror(errno)));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path, "", 0, "cannot read the case file: " + std::string(std::strerror(errno)));
  return ReadCaseText(text.str(), path, fs::path(path).parent_path(), solver_names, overrides);
}

}  // namespace shotdyn
