#pragma once
// Test tool: a DAE unknown found by its name (DaeSystem::ComponentName, e.g. "rod.node[25].py").

#include <gtest/gtest.h>

#include <cstddef>
#include <string>

#include "lib/dae/dae_system.h"

namespace shotdyn::testing {

/// Index of the unknown `system` calls `name`; a test failure (and 0) when there is none.
inline size_t ComponentIndex(const DaeSystem& system, const std::string& name) {
  for (int i = 0; i < system.Size(); ++i)
    if (system.ComponentName(i) == name) return static_cast<size_t>(i);
  ADD_FAILURE() << "no component " << name;
  return 0;
}

}  // namespace shotdyn::testing
