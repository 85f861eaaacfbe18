#include "lib/io/case_overrides.h"

#include <algorithm>
#include <cctype>
#include <sstream>

#include "lib/io/toml_overrides.h"

namespace shotdyn {
namespace {

std::string Trim(std::string_view s) {
  size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return std::string(s.substr(b, e - b));
}

bool AllDigits(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
}

// "part[0].material.E" → {"part", "0", "material", "E"}: brackets are segments of their own.
std::vector<std::string> Segments(const std::string& key, const std::string& source, const CaseOverride& o) {
  std::vector<std::string> out;
  std::string cur;
  auto fail = [&](const std::string& why) {
    throw InputError(source, "", 0, "override '" + o.Text() + "': " + why);
  };
  for (size_t i = 0; i < key.size(); ++i) {
    const char c = key[i];
    if (c == '.') {
      if (cur.empty() && (out.empty() || key[i - 1] != ']')) fail("empty segment in the key");
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else if (c == '[') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
      const size_t close = key.find(']', i);
      if (close == std::string::npos) fail("unclosed '[' in the key");
      const std::string inside = Trim(std::string_view(key).substr(i + 1, close - i - 1));
      if (inside.empty()) fail("empty '[]' in the key");
      out.push_back(inside);
      i = close;
      if (i + 1 < key.size() && key[i + 1] != '.' && key[i + 1] != '[') fail("expected '.' or '[' after ']'");
    } else {
      cur.push_back(c);
    }
  }
  if (!cur.empty()) out.push_back(cur);
  if (out.empty()) fail("empty key");
  return out;
}

std::string Names(const toml::array& array) {
  std::string list;
  for (const auto& element : array)
    if (const auto* t = element.as_table())
      if (const auto* n = t->get_as<std::string>("name")) list.append(list.empty() ? "'" : ", '").append(n->get()).append("'");
  return list.empty() ? "none have a name" : "names: " + list;
}

struct Located {
  toml::node* node = nullptr;      // the node at the key (nullptr when absent)
  toml::table* parent_table = nullptr;
  toml::array* parent_array = nullptr;
  std::string last;                 // last segment (key in parent_table)
  size_t index = 0;                 // index in parent_array
  std::string canonical;
};

// Follows `o.key` through `root`. With `create`, missing tables on the way are added.
Located Locate(toml::table& root, const CaseOverride& o, const std::string& source, bool create) {
  const std::vector<std::string> segs = Segments(o.key, source, o);
  auto fail = [&](const std::string& why) {
    throw InputError(source, "", 0, "override '" + o.Text() + "': " + why);
  };
  Located at;
  toml::node* cur = &root;
  for (size_t s = 0; s < segs.size(); ++s) {
    const std::string& seg = segs[s];
    const bool last = s + 1 == segs.size();
    if (auto* table = cur->as_table()) {
      toml::node* child = table->get(seg);
      const std::string path = at.canonical.empty() ? seg : at.canonical + "." + seg;
      if (child == nullptr && !last) {
        if (!create) fail("no key '" + path + "' in the case");
        table->insert_or_assign(seg, toml::table{});
        child = table->get(seg);
      }
      at.parent_table = table;
      at.parent_array = nullptr;
      at.last = seg;
      at.canonical = path;
      cur = child;
      if (child == nullptr) break;  // last segment, absent
    } else if (auto* array = cur->as_array()) {
      size_t index = 0;
      if (AllDigits(seg)) {
        index = std::stoul(seg);
        if (index >= array->size())
          fail("index " + seg + " out of range: '" + at.canonical + "' has " + std::to_string(array->size()) +
               " entr" + (array->size() == 1 ? "y" : "ies"));
      } else {
        auto it = std::find_if(array->begin(), array->end(), [&](const toml::node& n) {
          const auto* t = n.as_table();
          const auto* name = t ? t->get_as<std::string>("name") : nullptr;
          return name && name->get() == seg;
        });
        if (it == array->end()) fail("no entry of '" + at.canonical + "' is named '" + seg + "' (" + Names(*array) + ")");
        index = static_cast<size_t>(it - array->begin());
      }
      at.parent_table = nullptr;
      at.parent_array = array;
      at.index = index;
      at.canonical.append("[").append(std::to_string(index)).append("]");
      cur = array->get(index);
    } else {
      fail("'" + at.canonical + "' is a value, not a table or array, so '" + seg + "' cannot be inside it");
    }
  }
  at.node = cur;
  return at;
}

toml::table ParseDocument(std::string_view text, const std::string& source) {
  try {
    return toml::parse(text, std::string_view(source));
  } catch (const toml::parse_error& error) {
    throw InputError(source, "", static_cast<int>(error.source().begin.line),
                     "invalid TOML: " + std::string(error.description()));
  }
}

}  // namespace

CaseOverride ParseOverride(std::string_view text) {
  const size_t eq = text.find('=');
  const std::string quoted = std::string(1, '\'').append(text).append("'");
  if (eq == std::string_view::npos)
    throw InputError("override", "", 0, quoted + ": expected key=value, e.g. part[0].material.E=400e9");
  CaseOverride o{Trim(text.substr(0, eq)), Trim(text.substr(eq + 1))};
  if (o.key.empty()) throw InputError("override", "", 0, quoted + ": empty key before '='");
  if (o.value.empty()) throw InputError("override", "", 0, quoted + ": empty value after '='");
  return o;
}

namespace detail {

std::vector<AppliedOverride> ApplyOverrides(toml::table& document, const std::string& source_name,
                                            const std::vector<CaseOverride>& overrides) {
  std::vector<AppliedOverride> applied;
  for (const CaseOverride& o : overrides) {
    toml::table parsed;
    try {
      parsed = toml::parse("v = " + o.value);
    } catch (const toml::parse_error&) {
      parsed = toml::table{};
      parsed.insert("v", o.value);  // not TOML: a bare string such as ida-dense
    }
    if (parsed.size() != 1 || !parsed.contains("v")) {
      parsed = toml::table{};
      parsed.insert("v", o.value);
    }
    toml::node& value = *parsed.get("v");
    const Located at = Locate(document, o, source_name, /*create=*/true);
    if (at.parent_table != nullptr) {
      at.parent_table->insert_or_assign(at.last, std::move(value));
    } else if (at.parent_array != nullptr) {
      at.parent_array->replace(at.parent_array->cbegin() + static_cast<std::ptrdiff_t>(at.index), std::move(value));
    }
    applied.push_back({o, at.canonical});
  }
  return applied;
}

void RethrowNamingOverride(const InputError& error, const std::vector<AppliedOverride>& applied) {
  const std::string& key = error.key();
  auto related = [&](const std::string& a, const std::string& b) {  // a is b or a prefix path of b
    return a == b || (b.size() > a.size() && b.compare(0, a.size(), a) == 0 && (b[a.size()] == '.' || b[a.size()] == '['));
  };
  if (!key.empty())
    for (auto it = applied.rbegin(); it != applied.rend(); ++it)
      if (related(it->canonical_key, key) || related(key, it->canonical_key))
        // A value set by an override was parsed from "v = VALUE", so its line says nothing.
        throw InputError(error.file(), key, it->canonical_key == key ? 0 : error.line(),
                         error.expectation() + " (set by override '" + it->override.Text() + "')");
  throw error;
}

}  // namespace detail

std::string ApplyOverridesToText(std::string_view toml_text, const std::string& source_name,
                                 const std::vector<CaseOverride>& overrides) {
  toml::table document = ParseDocument(toml_text, source_name);
  detail::ApplyOverrides(document, source_name, overrides);
  std::ostringstream out;
  out << "# " << source_name << " with overrides:";
  for (const CaseOverride& o : overrides) out << " " << o.Text();
  out << "\n" << document << "\n";
  return out.str();
}

double NumberAtKey(std::string_view toml_text, const std::string& source_name, const std::string& key) {
  toml::table document = ParseDocument(toml_text, source_name);
  const CaseOverride o{key, "?"};
  const Located at = Locate(document, o, source_name, /*create=*/false);
  if (at.node == nullptr) throw InputError(source_name, at.canonical, 0, "no such key in the case, so it has no base value to scale");
  if (auto v = at.node->value<double>()) return *v;
  throw InputError(source_name, at.canonical, 0, "expected a number to scale by a factor");
}

bool IsIntegerAtKey(std::string_view toml_text, const std::string& source_name, const std::string& key) {
  toml::table document = ParseDocument(toml_text, source_name);
  const Located at = Locate(document, CaseOverride{key, "?"}, source_name, /*create=*/false);
  return at.node != nullptr && at.node->is_integer();
}

}  // namespace shotdyn
