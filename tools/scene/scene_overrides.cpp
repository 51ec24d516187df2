// The `--set KEY=VALUE` overrides: each VALUE parsed as a one-key TOML fragment (else as a
// string) whose nodes carry the source "--set KEY", and put at KEY's dotted path in the parsed
// scene document before it is validated.
#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "interphase/core/error.hpp"
#include "schema_detail.hpp"
#include "toml_schema.hpp"

namespace interphase::cli::scene_detail {
namespace {

using namespace schema;

/// A one-key document `v = <rhs>` whose nodes carry the source "--set KEY".
std::optional<toml::table> fragment(const std::string& rhs, const std::string& source) {
  try {
    toml::table t = toml::parse("v = " + rhs, std::string_view(source));
    if (t.size() == 1 && t.contains("v")) return t;
  } catch (const toml::parse_error&) {
  }
  return std::nullopt;
}

[[noreturn]] void override_fail(const std::string& what, const std::string& reason) {
  throw InputError("--set " + what + ": " + reason);
}

}  // namespace

void apply_override(toml::table& root, const std::string& text) {
  const std::size_t eq = text.find('=');
  const std::string key(trim(std::string_view(text).substr(0, eq)));
  const std::string what = key.empty() || eq == std::string::npos ? text : key;
  if (eq == std::string::npos) override_fail(what, "expected KEY=VALUE, e.g. --set time.safety=0.1");
  if (key.empty()) override_fail(what, "empty key; expected KEY=VALUE, e.g. --set time.safety=0.1");

  std::vector<std::string> parts(1);
  for (const char ch : key) {
    if (ch == '.' || ch == '[') {
      parts.emplace_back();
    } else if (ch != ']') {
      parts.back() += ch;
    }
  }
  if (std::any_of(parts.begin(), parts.end(), [](const std::string& p) { return p.empty(); })) {
    override_fail(what, "empty component in the key path");
  }

  const std::string source = std::string(override_source_prefix) + key;
  const std::string value = text.substr(eq + 1);
  auto doc = fragment(value, source);
  if (!doc) doc = fragment(toml_basic_string(value), source);
  if (!doc) override_fail(what, "the value " + quote(value) + " is neither a TOML value nor a valid string");
  toml::node& v = *doc->get("v");

  toml::node* cur = &root;
  std::string walked;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string& part = parts[i];
    const bool last = i + 1 == parts.size();
    if (auto* t = cur->as_table()) {
      if (last) {
        t->insert_or_assign(part, std::move(v));
        return;
      }
      if (t->get(part) == nullptr) t->insert_or_assign(part, std::move(*fragment("{}", source)->get("v")));
      cur = t->get(part);
    } else if (auto* a = cur->as_array()) {
      std::size_t index = 0;
      const auto [p, ec] = std::from_chars(part.data(), part.data() + part.size(), index);
      if (ec != std::errc() || p != part.data() + part.size()) {
        override_fail(what, walked + " is an array; expected an index after it (0 to " + std::to_string(a->size()) +
                                " - 1), got " + quote(part));
      }
      if (index >= a->size()) {
        override_fail(
            what, "index " + part + " is out of range: " + walked + " has " + std::to_string(a->size()) + " entries");
      }
      if (last) {
        a->replace(a->cbegin() + static_cast<std::ptrdiff_t>(index), std::move(v));
        return;
      }
      cur = a->get(index);
    } else {
      const std::string type = type_name(cur->type());
      override_fail(what, walked + " is " + (type.find_first_of("aeiou") == 0 ? "an " : "a ") + type +
                              ", not a table, so it has no key " + quote(part));
    }
    walked += (walked.empty() ? "" : ".") + part;
  }
}

}  // namespace interphase::cli::scene_detail
