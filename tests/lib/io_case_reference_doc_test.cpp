// docs/case-reference.md documents every key: each dotted key path used by the
// full example case (tests/data/cases/good/full.toml, which uses every key the
// reader accepts) appears in the reference in backticks, e.g. `part.material.E`.

#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <toml++/toml.h>

namespace {

/// Value keys as `a.b.c`; tables as `[a.b]` or `[[a.b]]`, the way the reference heads them.
void CollectKeys(const toml::table& t, const std::string& prefix, std::set<std::string>& keys) {
  for (const auto& [k, node] : t) {
    const std::string path = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const auto* sub = node.as_table()) {
      if (!sub->is_inline()) keys.insert("[" + path + "]");
      else keys.insert("`" + path + "`");
      CollectKeys(*sub, path, keys);
    } else if (const auto* arr = node.as_array(); arr && arr->is_array_of_tables() && path != "output.nodes") {
      keys.insert("[[" + path + "]]");
      for (const auto& item : *arr) CollectKeys(*item.as_table(), path, keys);
    } else {
      keys.insert("`" + path + "`");
    }
  }
}

TEST(CaseReferenceDoc, EveryKeyOfTheFullExampleIsDocumented) {
  const auto full = toml::parse_file(std::string(SHOTDYN_TEST_DATA_DIR) + "/cases/good/full.toml");
  std::set<std::string> keys;
  CollectKeys(full, "", keys);
  ASSERT_GT(keys.size(), 40u) << keys.size();  // the full example exercises the whole schema
  std::ifstream in(std::string(SHOTDYN_SOURCE_DIR) + "/docs/case-reference.md");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  for (const auto& k : keys)
    EXPECT_NE(doc.find(k), std::string::npos) << k << " is not in docs/case-reference.md";
}

}  // namespace
