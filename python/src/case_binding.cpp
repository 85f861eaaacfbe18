#include "python/src/case_binding.h"

#include <pybind11/stl.h>

#include "apps/shotdyn/default_case.h"
#include "models/output/case_run.h"
#include "python/src/interruptible_run.h"
#include "python/src/model_binding.h"
#include "solvers/solver_factory.h"

namespace py = pybind11;

namespace shotdyn::python {

std::shared_ptr<CaseData> LoadCase(std::optional<std::string> path, std::string text, std::string source,
                                         std::vector<CaseOverride> overrides) {
  auto data = std::make_shared<CaseData>();
  data->path = std::move(path);
  data->text = std::move(text);
  data->source = std::move(source);
  data->overrides = std::move(overrides);
  const auto names = SolverNames();
  data->input = data->path ? ReadCaseInputFile(*data->path, names, data->overrides)
                           : ReadCaseInputString(data->text, data->source, names, data->overrides);
  return data;
}

std::vector<CaseOverride> ToOverrides(const std::vector<std::pair<std::string, std::string>>& pairs) {
  std::vector<CaseOverride> overrides;
  for (const auto& [key, value] : pairs) overrides.push_back({key, value});
  return overrides;
}

void RegisterCase(py::module_& m) {
  py::class_<CaseData, std::shared_ptr<CaseData>>(m, "Case",
                                                  "A validated case (use shotdyn.Case, which wraps this one).")
      .def_property_readonly("path", [](const CaseData& c) { return c.path; })
      .def_property_readonly("source", [](const CaseData& c) { return c.input.spec.source; })
      .def_property_readonly("title", [](const CaseData& c) { return c.input.spec.title; })
      .def_property_readonly("text", [](const CaseData& c) { return c.input.text; },
                             "The case's TOML as run (overrides applied): what a run writes as case.toml.")
      .def_property_readonly("overrides",
                             [](const CaseData& c) {
                               std::vector<std::string> texts;
                               for (const CaseOverride& o : c.overrides) texts.push_back(o.Text());
                               return texts;
                             })
      .def_property_readonly("solver", [](const CaseData& c) { return c.input.spec.run.solver; })
      .def_property_readonly("t_end", [](const CaseData& c) { return c.input.spec.run.t_end_s; })
      .def_property_readonly("solver_options",
                             [](const CaseData& c) {
                               const SolverOptions& o = c.input.spec.solver;
                               py::dict d;
                               d["rtol"] = o.rtol;
                               d["atol_position_m"] = o.atol_position_m;
                               d["atol_velocity_m_s"] = o.atol_velocity_m_s;
                               d["atol_orientation"] = o.atol_orientation;
                               d["atol_angular_velocity_rad_s"] = o.atol_angular_velocity_rad_s;
                               d["max_order"] = o.max_order;
                               d["linear_solver"] = ToString(o.newton_linear_solver);
                               d["max_steps"] = o.max_steps;
                               d["initial_step_s"] = o.initial_step_s;
                               d["max_step_s"] = o.max_step_s;
                               d["rho_infinity"] = o.rho_infinity;
                               d["fixed_step_s"] = o.fixed_step_s;
                               d["max_wall_time_s"] = o.max_wall_time_s;
                               d["atol_multiplier"] = o.atol_multiplier;
                               d["newton_tolerance"] = o.newton_tolerance;
                               d["jacobian_max_turn_rad"] = o.jacobian_max_turn_rad;
                               d["newton_min_iterations"] = o.newton_min_iterations;
                               return d;
                             },
                             "The [solver] options as read (units in the names).")
      .def_property_readonly("output_times", [](const CaseData& c) { return CaseOutputTimes(c.input.spec); },
                             "The times a run records (output.interval, snapshot times) [s].")
      .def(
          "with_overrides",
          [](const CaseData& c, const std::vector<std::pair<std::string, std::string>>& pairs) {
            std::vector<CaseOverride> all = c.overrides;
            for (const CaseOverride& o : ToOverrides(pairs)) all.push_back(o);
            return LoadCase(c.path, c.text, c.source, std::move(all));
          },
          py::arg("overrides"), "The case re-read with these (key, TOML value) overrides after its own.")
      .def(
          "model", [](const std::shared_ptr<CaseData>& c) { return MakeModel(c); },
          "The assembled DAE model of this case (shotdyn.Model).")
      .def(
          "run", [](const std::shared_ptr<CaseData>& c, const std::string& output_dir) { return RunInterruptibly(*c, output_dir); },
          py::arg("output_dir"),
          "Runs the case into output_dir (as `shotdyn run -o`), releasing the GIL; Ctrl-C stops it and "
          "keeps the outputs so far. Returns the text of summary.json.");

  m.def(
      "load_file",
      [](const std::string& path, const std::vector<std::pair<std::string, std::string>>& overrides) {
        return LoadCase(path, "", path, ToOverrides(overrides));
      },
      py::arg("path"), py::arg("overrides") = std::vector<std::pair<std::string, std::string>>{});
  m.def(
      "load_string",
      [](const std::string& text, const std::string& source,
         const std::vector<std::pair<std::string, std::string>>& overrides) {
        return LoadCase(std::nullopt, text, source, ToOverrides(overrides));
      },
      py::arg("text"), py::arg("source"), py::arg("overrides") = std::vector<std::pair<std::string, std::string>>{});
  m.def("default_case_text", [] { return std::string(DefaultCaseToml()); },
        "The TOML of the built-in default case (cases/apfsds_120mm.toml, compiled in).");
  m.def("solver_names", &SolverNames);
}

}  // namespace shotdyn::python
