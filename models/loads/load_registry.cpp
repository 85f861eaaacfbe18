#include "models/loads/load_registry.h"

#include <map>
#include <mutex>
#include <stdexcept>

namespace shotdyn {
namespace {

// The one piece of shared mutable state in the library: written by RegisterLoad (normally
// before any model is built), read when a model is built; guarded so threads may do both.
std::mutex& RegistryMutex() {
  static std::mutex m;
  return m;
}
std::map<std::string, LoadFactory>& Registry() {
  static std::map<std::string, LoadFactory> r;
  return r;
}

std::string Where(const UserLoadContext& c, const std::string& name) {
  return "user_load[" + std::to_string(c.index) + "] (type '" + c.spec.type + "'): parameters." + name;
}

}  // namespace

double UserLoadContext::Number(const std::string& name) const {
  const auto it = spec.numbers.find(name);
  if (it == spec.numbers.end()) throw std::invalid_argument(Where(*this, name) + ": required number missing");
  return it->second;
}
double UserLoadContext::NumberOr(const std::string& name, double fallback) const {
  const auto it = spec.numbers.find(name);
  return it == spec.numbers.end() ? fallback : it->second;
}
std::string UserLoadContext::String(const std::string& name) const {
  const auto it = spec.strings.find(name);
  if (it == spec.strings.end()) throw std::invalid_argument(Where(*this, name) + ": required string missing");
  return it->second;
}
std::string UserLoadContext::StringOr(const std::string& name, const std::string& fallback) const {
  const auto it = spec.strings.find(name);
  return it == spec.strings.end() ? fallback : it->second;
}

void RegisterLoad(const std::string& name, LoadFactory factory) {
  if (name.empty() || !factory) throw std::invalid_argument("RegisterLoad: empty name or factory");
  std::lock_guard lock(RegistryMutex());
  if (!Registry().emplace(name, std::move(factory)).second)
    throw std::invalid_argument("RegisterLoad: a load is already registered as '" + name + "'");
}

std::vector<std::string> RegisteredLoads() {
  std::lock_guard lock(RegistryMutex());
  std::vector<std::string> names;
  for (const auto& [name, f] : Registry()) names.push_back(name);
  return names;
}

std::vector<std::unique_ptr<Load>> BuildUserLoads(const CaseSpec& spec, const ShotMesh& model) {
  std::vector<std::unique_ptr<Load>> loads;
  for (size_t i = 0; i < spec.user_loads.size(); ++i) {
    const UserLoadSpec& u = spec.user_loads[i];
    LoadFactory factory;
    {
      std::lock_guard lock(RegistryMutex());
      const auto it = Registry().find(u.type);
      if (it != Registry().end()) factory = it->second;
    }
    if (!factory) {
      std::string list;
      for (const auto& n : RegisteredLoads()) list.append(list.empty() ? "'" : ", '").append(n).append("'");
      throw std::invalid_argument("key 'user_load[" + std::to_string(i) + "].type': no load is registered as '" + u.type +
                                  "' (registered: " + (list.empty() ? std::string("none") : list) +
                                  "; a program registers its own with RegisterLoad)");
    }
    for (auto& load : factory(UserLoadContext{model, u, static_cast<int>(i)})) {
      if (!load) throw std::invalid_argument("user_load[" + std::to_string(i) + "]: the factory returned a null load");
      loads.push_back(std::move(load));
    }
  }
  return loads;
}

}  // namespace shotdyn
