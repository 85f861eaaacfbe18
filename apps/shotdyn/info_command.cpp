#include "apps/shotdyn/info_command.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <numbers>

#include <nlohmann/json.hpp>

#include "apps/shotdyn/default_case.h"
#include "apps/shotdyn/run_command.h"
#include "lib/io/case_reader.h"
#include "models/analysis/modal.h"
#include "models/shot/shot_model.h"
#include "solvers/solver_factory.h"

namespace shotdyn {
namespace {

using nlohmann::json;

// Mass properties of a set of lumped nodes about their CG, in G (reference configuration):
// I_xx = Σ I_xx,node (polar); I_t = Σ (I_yy,node + m (x − x_cg)²) about the CG (transverse,
// the node offsets from the axis are small).
struct MassProperties {
  double mass_kg = 0, cg_x_m = 0, polar_kg_m2 = 0, transverse_kg_m2 = 0;
};

MassProperties Properties(const std::vector<const MeshNode*>& nodes) {
  MassProperties m;
  for (const MeshNode* n : nodes) {
    m.mass_kg += n->mass_kg;
    m.cg_x_m += n->mass_kg * n->p0_GN_G(0);
  }
  if (m.mass_kg > 0) m.cg_x_m /= m.mass_kg;
  for (const MeshNode* n : nodes) {
    const double dx = n->p0_GN_G(0) - m.cg_x_m;
    m.polar_kg_m2 += n->inertia_L_kg_m2(0);
    m.transverse_kg_m2 += n->inertia_L_kg_m2(1) + n->mass_kg * dx * dx;
  }
  return m;
}

json MassJson(const MassProperties& m) {
  return {{"mass_kg", m.mass_kg}, {"cg_x_m", m.cg_x_m}, {"polar_inertia_kg_m2", m.polar_kg_m2},
          {"transverse_inertia_cg_kg_m2", m.transverse_kg_m2}};
}

}  // namespace

int InfoCommand(const InfoCommandOptions& options) {
  CaseSpec spec;
  try {
    const auto names = SolverNames();
    std::vector<CaseOverride> overrides;
    for (const auto& o : options.overrides) overrides.push_back(ParseOverride(o));
    spec = options.case_path ? ReadCaseFile(*options.case_path, names, overrides)
                             : ReadCaseString(DefaultCaseToml(), "<built-in default>", names, overrides);
  } catch (const InputError& e) {
    std::cerr << "shotdyn: error: " << e.what() << "\n";
    return kExitBadInput;
  }
  try {
    const ShotModel model(spec);
    json doc;
    doc["source"] = spec.source;
    doc["title"] = spec.title;
    std::vector<const MeshNode*> all;
    json parts = json::array();
    for (size_t p = 0; p < model.Parts().size(); ++p) {
      const PartMesh& part = model.Parts()[p];
      std::vector<const MeshNode*> nodes;
      for (const MeshNode& n : part.nodes) nodes.push_back(&n);
      all.insert(all.end(), nodes.begin(), nodes.end());
      json j = MassJson(Properties(nodes));
      j["name"] = part.name;
      j["model"] = part.rigid ? "rigid" : "flexible";
      j["nodes"] = part.NodeCount();
      j["elements"] = part.ElementCount();
      j["length_m"] = part.length_m;
      j["first_node"] = model.GlobalNode(static_cast<int>(p), 0);
      if (p < spec.parts.size()) {
        j["base_x_m"] = spec.parts[p].base_x_m;
        j["E_pa"] = spec.parts[p].material.youngs_modulus_pa;
        j["rho_kg_m3"] = spec.parts[p].material.density_kg_m3;
      }
      parts.push_back(j);
    }
    doc["parts"] = parts;
    doc["shot"] = MassJson(Properties(all));
    doc["shot"]["nodes"] = model.NodeCount();
    json bands = json::array();
    for (const BandSpec& b : spec.bands) {
      double base_x = 0;
      for (const PartSpec& p : spec.parts)
        if (p.name == b.part) base_x = p.base_x_m;
      bands.push_back({{"name", b.name},
                       {"part", b.part},
                       {"station_m", b.station_m},
                       {"x_m", base_x + b.station_m},
                       {"width_m", b.width_m},
                       {"clearance_m", b.clearance_m},
                       {"stiffness", b.stiffness},
                       {"friction", b.friction}});
    }
    doc["bands"] = bands;
    if (spec.bore.present) {
      const char* rifling[] = {"smooth", "engraved", "slipping"};
      doc["bore"] = {{"radius_m", spec.bore.radius_m},
                     {"origin_x_m", spec.bore.origin_x_m},
                     {"muzzle_x_m", spec.bore.muzzle_x_m},
                     {"length_m", spec.bore.muzzle_x_m - spec.bore.origin_x_m},
                     {"rifling", rifling[static_cast<int>(spec.rifling.type)]},
                     {"profile", spec.bore.profile_file},
                     {"motion", spec.bore.motion_file}};
    }
    const auto nnz = model.JacobianPattern().NonZeros();
    const double n = model.Size();
    // Jacobian CSC values + row indices (8 + 8 bytes each) and column pointers; IDA keeps
    // about 20 state-length vectors (history to order 5, weights, Newton work), the model's
    // own y/y' copies are negligible. KLU's LU factors add the fill-in, not counted here.
    const double jac_bytes = 16.0 * static_cast<double>(nnz) + 8.0 * (n + 1);
    const double vec_bytes = 20.0 * 8.0 * n;
    doc["dae"] = {{"size", model.Size()},
                  {"multipliers", model.MultiplierCount()},
                  {"jacobian_nonzeros", nnz},
                  {"jacobian_density", static_cast<double>(nnz) / (n * n)},
                  {"memory_jacobian_bytes", jac_bytes},
                  {"memory_integrator_vectors_bytes", vec_bytes},
                  {"loads", model.LoadCount()}};

    // Free–free modes of the shot alone.
    json modal;
    const CaseSpec free_spec = FreeFreeShot(spec);
    const ShotModel free_model(free_spec);
    modal["dae_size"] = free_model.Size();
    if (std::all_of(free_model.Parts().begin(), free_model.Parts().end(), [](const PartMesh& p) { return p.rigid; })) {
      modal["note"] = "every part is rigid: no elastic modes";
    } else if (free_model.Size() > kMaxDenseModalSize) {
      modal["note"] = "skipped: DAE size " + std::to_string(free_model.Size()) + " above " +
                      std::to_string(kMaxDenseModalSize) + " for the dense eigen-analysis (use fewer elements via --set)";
    } else {
      std::vector<double> y(static_cast<size_t>(free_model.Size())), yp(y.size());
      free_model.InitialState(0.0, y, yp);
      const auto t0 = std::chrono::steady_clock::now();
      // Rigid-body modes sit at 0 Hz (to rounding, ~1e-3 Hz); 1 Hz is far below any elastic mode of a shot.
      const std::vector<double> f = DistinctFrequencies(NaturalFrequenciesHz(free_model, y, yp, 1.0), 1e-6);
      modal["wall_time_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::vector<double> first(f.begin(), f.begin() + std::min<long>(options.modes, static_cast<long>(f.size())));
      modal["frequencies_hz"] = first;
      if (!f.empty()) {
        modal["critical_whirl_rev_s"] = f.front();
        modal["critical_whirl_rad_s"] = 2 * std::numbers::pi * f.front();
      }
    }
    doc["free_free"] = modal;

    if (options.json) {
      std::cout << doc.dump(2) << "\n";
      return kExitOk;
    }
    std::printf("%s\n  %s\n", spec.title.empty() ? spec.source.c_str() : spec.title.c_str(), spec.source.c_str());
    std::printf("parts:\n");
    for (const json& p : doc["parts"])
      std::printf("  %-12s %-8s %3d nodes %3d elements  length %.4g m  mass %.4g kg  CG x %.4g m  I_xx %.4g  I_t(CG) %.4g kg m^2\n",
                  p["name"].get<std::string>().c_str(), p["model"].get<std::string>().c_str(), p["nodes"].get<int>(),
                  p["elements"].get<int>(), p["length_m"].get<double>(), p["mass_kg"].get<double>(),
                  p["cg_x_m"].get<double>(), p["polar_inertia_kg_m2"].get<double>(),
                  p["transverse_inertia_cg_kg_m2"].get<double>());
    const json& s = doc["shot"];
    std::printf("  %-12s %-8s %3d nodes               mass %.4g kg  CG x %.4g m  I_xx %.4g  I_t(CG) %.4g kg m^2\n", "shot",
                "", s["nodes"].get<int>(), s["mass_kg"].get<double>(), s["cg_x_m"].get<double>(),
                s["polar_inertia_kg_m2"].get<double>(), s["transverse_inertia_cg_kg_m2"].get<double>());
    if (doc.contains("bore")) {
      const json& b = doc["bore"];
      std::printf("bore: radius %.4g m (calibre %.4g mm), x %.4g to %.4g m (%.4g m), rifling %s%s\n", b["radius_m"].get<double>(),
                  2e3 * b["radius_m"].get<double>(), b["origin_x_m"].get<double>(), b["muzzle_x_m"].get<double>(),
                  b["length_m"].get<double>(), b["rifling"].get<std::string>().c_str(),
                  b["profile"].get<std::string>().empty() ? ", straight" : ", profile from file");
    }
    if (!bands.empty()) std::printf("bands:\n");
    for (const json& b : bands)
      std::printf("  %-10s on %-10s at %.4g m (x = %.4g m), width %.3g m, clearance %+.3g mm, stiffness %.3g\n",
                  b["name"].get<std::string>().c_str(), b["part"].get<std::string>().c_str(), b["station_m"].get<double>(),
                  b["x_m"].get<double>(), b["width_m"].get<double>(), 1e3 * b["clearance_m"].get<double>(),
                  b["stiffness"].get<double>());
    std::printf("DAE: %d unknowns (%d multipliers), %zu loads; Jacobian %lld non-zeros (density %.3g %%), "
                "%.3g MB; integrator vectors ~%.3g MB (KLU fill-in not counted)\n",
                model.Size(), model.MultiplierCount(), model.LoadCount(), static_cast<long long>(nnz),
                100 * doc["dae"]["jacobian_density"].get<double>(), jac_bytes / 1e6, vec_bytes / 1e6);
    std::printf("free-free shot (no bore, bands, loads or damping):\n");
    if (modal.contains("note")) {
      std::printf("  %s\n", modal["note"].get<std::string>().c_str());
    } else {
      std::printf("  natural frequencies [Hz]:");
      for (double f : modal["frequencies_hz"]) std::printf(" %.5g", f);
      std::printf("\n");
      if (modal.contains("critical_whirl_rev_s"))
        std::printf("  critical whirl speed estimate (first bending frequency): %.5g rev/s = %.5g rad/s\n",
                    modal["critical_whirl_rev_s"].get<double>(), modal["critical_whirl_rad_s"].get<double>());
    }
    return kExitOk;
  } catch (const std::invalid_argument& e) {
    std::cerr << "shotdyn: error: " << spec.source << ": " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "shotdyn: error: " << e.what() << "\n";
    return kExitInternalError;
  }
}

}  // namespace shotdyn
