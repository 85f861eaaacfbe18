#pragma once
// User-defined loads selected from the case file (the paper's whirl test used SIMBAD's
// "User Defined Routines"). A program that links shotdyn registers a factory under a
// name before it builds a model; a `[[user_load]]` table with `type = "NAME"` then makes
// the model call the factory, which returns the Load objects (models/loads/load.h) to
// add. A Load subclass may leave Jacobian() to the default central finite differences,
// or give an exact one. Example, end to end: examples/user_load/.
//
//   shotdyn::RegisterLoad("tip_spring", [](const shotdyn::UserLoadContext& c) {
//     std::vector<std::unique_ptr<shotdyn::Load>> loads;
//     loads.push_back(std::make_unique<TipSpring>(c.model.ResolveNode(...), c.Number("stiffness")));
//     return loads;
//   });

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "lib/io/case_spec.h"
#include "models/loads/load.h"

namespace shotdyn {

class ShotMesh;

/// What a factory gets: the shot's complete mesh (models/shot/shot_mesh.h: parts, nodes,
/// ResolveNode, Attach, PointAt, the bore; the model's loads and state layout come after)
/// and the case's `[[user_load]]` entry.
struct UserLoadContext {
  const ShotMesh& model;  ///< named `model` as before the builder split; the mesh the model is built on
  const UserLoadSpec& spec;
  int index;  ///< position among the case's [[user_load]] tables

  /// `parameters.NAME`, required: throws std::invalid_argument naming user_load[i].parameters.NAME.
  [[nodiscard]] double Number(const std::string& name) const;
  [[nodiscard]] double NumberOr(const std::string& name, double fallback) const;
  [[nodiscard]] std::string String(const std::string& name) const;
  [[nodiscard]] std::string StringOr(const std::string& name, const std::string& fallback) const;
};

using LoadFactory = std::function<std::vector<std::unique_ptr<Load>>(const UserLoadContext&)>;

/// Registers `factory` under `name` (thread-safe). Throws std::invalid_argument for an
/// empty name or one already registered.
void RegisterLoad(const std::string& name, LoadFactory factory);

/// The registered names, sorted.
[[nodiscard]] std::vector<std::string> RegisteredLoads();

/// Builds the loads of every `[[user_load]]` of `spec` (called by BuildLoads). Throws
/// std::invalid_argument for a type that is not registered, listing those that are.
[[nodiscard]] std::vector<std::unique_ptr<Load>> BuildUserLoads(const CaseSpec& spec, const ShotMesh& model);

}  // namespace shotdyn
