// See sweep_file.hpp.
#include "sweep_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <optional>
#include <set>
#include <string_view>

#include "interphase/core/error.hpp"
#include "scene_loader.hpp"
#include "toml_schema.hpp"

namespace interphase::cli {
namespace {

namespace fs = std::filesystem;
using namespace schema;

constexpr std::array<std::string_view, 1> sweep_top_keys{"sweep"};
constexpr std::array<std::string_view, 8> sweep_keys{"name",       "title", "base", "threads",
                                                     "replicates", "set",   "vary", "slurm"};
constexpr std::array<std::string_view, 4> slurm_keys{"partition", "time", "account", "directives"};
constexpr std::array<std::string_view, 4> range_keys{"from", "to", "step", "count"};
constexpr std::size_t max_cases = 100000;

/// One value of a varied key: the TOML literal passed to --set and its label in case names.
struct Value {
  std::string literal, label;
};

/// A leaf of [sweep.set] or [sweep.vary] (nested tables flattened into a dotted key).
struct Leaf {
  std::string key;  ///< dotted scene key
  const toml::node* node;
};

/// The TOML literal of a value (a scalar or an array of them), keeping its type: an integer
/// stays an integer.
std::string literal_of(const Ctx& c, const toml::node& n, std::string_view path) {
  if (const auto* a = n.as_array()) {
    std::string out = "[";
    for (std::size_t i = 0; i < a->size(); ++i) out += (i ? ", " : "") + literal_of(c, (*a)[i], index_path(path, i));
    return out + "]";
  }
  if (const auto* s = n.as_string()) return toml_basic_string(s->get());
  if (const auto* i = n.as_integer()) return std::to_string(i->get());
  if (const auto* b = n.as_boolean()) return b->get() ? "true" : "false";
  if (const auto* f = n.as_floating_point()) {
    if (!std::isfinite(f->get())) c.fail(&n, path, "must be finite, got " + fmt(f->get()));
    std::string v = fmt(f->get());
    if (v.find_first_of(".e") == std::string::npos) v += ".0";
    return v;
  }
  c.fail(&n, path, "expected a number, string, boolean or an array of them, got " + describe(n));
}

/// A directory-safe label: the file stem of a path, other characters than [A-Za-z0-9._+-] as
/// _, the elements of an array joined by -.
std::string label_of(const toml::node& n) {
  std::string s;
  if (const auto* a = n.as_array()) {
    for (std::size_t i = 0; i < a->size(); ++i) s += (i ? "-" : "") + label_of((*a)[i]);
    return s.empty() ? "_" : s;
  }
  if (const auto* str = n.as_string()) {
    s = str->get();
    if (s.find('/') != std::string::npos || fs::path(s).has_extension()) s = fs::path(s).stem().string();
  } else if (const auto* f = n.as_floating_point()) {
    s = fmt(f->get());
  } else if (const auto* i = n.as_integer()) {
    s = std::to_string(i->get());
  } else if (const auto* b = n.as_boolean()) {
    s = b->get() ? "true" : "false";
  }
  for (char& ch : s)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '_' || ch == '+' || ch == '-')) ch = '_';
  return s.empty() ? "_" : s;
}

/// Leaves of a table, nested tables flattened, in the order of the file. With `ranges`, a
/// table holding `from` is a leaf (a range), not a level.
void flatten(const toml::table& t, const std::string& prefix, bool ranges, std::vector<Leaf>& out) {
  for (auto&& [k, v] : t) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    const auto* sub = v.as_table();
    if (sub != nullptr && !(ranges && sub->contains("from")))
      flatten(*sub, key, ranges, out);
    else
      out.push_back({key, &v});
  }
}

void sort_by_line(std::vector<Leaf>& leaves) {
  std::stable_sort(leaves.begin(), leaves.end(), [](const Leaf& a, const Leaf& b) {
    const auto& x = a.node->source().begin;
    const auto& y = b.node->source().begin;
    return x.line != y.line ? x.line < y.line : x.column < y.column;
  });
}

/// A number rounded to 12 significant digits, so that 0.1 + 2 * 0.1 is written 0.3.
double tidy(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.12g", v);
  return std::strtod(buf, nullptr);
}

/// The values of one varied key: an array of scalars, or a range table.
std::vector<Value> values_of(const Ctx& c, const Leaf& leaf, const std::string& path) {
  std::vector<Value> out;
  if (const auto* a = leaf.node->as_array()) {
    if (a->empty()) c.fail(leaf.node, path, "an empty list gives no cases");
    for (std::size_t i = 0; i < a->size(); ++i)
      out.push_back({literal_of(c, (*a)[i], index_path(path, i)), label_of((*a)[i])});
    return out;
  }
  const auto* t = leaf.node->as_table();
  if (t == nullptr)
    c.fail(leaf.node, path,
           "expected a list of values or a range {from, to, step} or {from, to, count}, got " + describe(*leaf.node) +
               " (a value for every case belongs in [sweep.set])");
  const Table range(c, *t, path, range_keys);
  const double from = range.req("from", range.num(any_number));
  const double to = range.req("to", range.num(any_number));
  if (to < from) range.fail("to", "must be >= from (" + fmt(from) + "), got " + fmt(to));
  const auto step = range.opt("step", range.num(positive));
  const auto count = range.opt("count", range.integer({1, static_cast<std::int64_t>(max_cases)}));
  if (step.has_value() == count.has_value())
    range.fail(step ? "count" : "step", "give either step or count, not both or neither");
  const bool integers =
      t->get("from")->is_integer() && t->get("to")->is_integer() && (!step || t->get("step")->is_integer());
  std::vector<double> xs;
  if (step) {
    const double n = std::floor((to - from) / *step * (1.0 + 1e-12) + 1e-9);
    if (n + 1.0 > static_cast<double>(max_cases))
      range.fail("step", "gives more than " + std::to_string(max_cases) + " values");
    for (std::int64_t k = 0; k <= static_cast<std::int64_t>(n); ++k)
      xs.push_back(from + static_cast<double>(k) * *step);
  } else {
    for (std::int64_t k = 0; k < *count; ++k)
      xs.push_back(*count == 1 ? from : from + (to - from) * static_cast<double>(k) / static_cast<double>(*count - 1));
  }
  for (const double x : xs) {
    toml::value<double> f(tidy(x));
    toml::value<std::int64_t> i(static_cast<std::int64_t>(std::llround(x)));
    const toml::node& n = integers ? static_cast<const toml::node&>(i) : static_cast<const toml::node&>(f);
    out.push_back({literal_of(c, n, path), label_of(n)});
  }
  return out;
}

/// The last component of each key, or the whole key where two last components are the same.
std::vector<std::string> short_names(const std::vector<std::string>& keys) {
  std::vector<std::string> names;
  std::map<std::string, int> uses;
  for (const auto& k : keys) {
    names.push_back(k.substr(k.rfind('.') + 1));
    ++uses[names.back()];
  }
  for (std::size_t i = 0; i < keys.size(); ++i)
    if (uses[names[i]] > 1) names[i] = keys[i];
  return names;
}

std::string override_of(const std::string& key, const std::string& literal) { return key + "=" + literal; }

constexpr int max_replicates = 100000;

/// Why the sweep cannot take several replicates, if it cannot: it gives the sample seed itself.
std::optional<std::string> replicates_conflict(const Sweep& sweep) {
  const std::string key(sample_seed_key);
  if (std::find(sweep.varied.begin(), sweep.varied.end(), key) != sweep.varied.end())
    return "the sweep varies " + key +
           " itself, so its seeds are its replicates (ensemble.csv groups them); "
           "leave replicates at 1";
  for (const auto& k : sweep.cases)
    for (const auto& o : k.overrides)
      if (o.starts_with(key + "="))
        return "[sweep.set] gives " + key +
               ", which would make every replicate the same grain sample; "
               "remove it (replicates take the seeds 1 to N)";
  return std::nullopt;
}

}  // namespace

void set_replicates(Sweep& sweep, int replicates, const std::string& where) {
  if (replicates < 1 || replicates > max_replicates)
    throw InputError(where + ": must be in [1, " + std::to_string(max_replicates) + "], got " +
                     std::to_string(replicates));
  if (replicates > 1)
    if (const auto why = replicates_conflict(sweep)) throw InputError(where + ": " + *why);
  if (static_cast<std::size_t>(replicates) * sweep.cases.size() > max_cases)
    throw InputError(where + ": " + std::to_string(replicates) + " replicates of " +
                     std::to_string(sweep.cases.size()) + " cases would be more than " + std::to_string(max_cases) +
                     " runs");
  sweep.replicates = replicates;
}

std::vector<SweepRun> sweep_runs(const Sweep& sweep) {
  const std::string seed_key(sample_seed_key);
  const auto seed_at = std::find(sweep.varied.begin(), sweep.varied.end(), seed_key);
  std::map<std::string, int> members;  // runs so far in each ensemble
  std::vector<SweepRun> runs;
  for (std::size_t i = 0; i < sweep.cases.size(); ++i) {
    const SweepCase& k = sweep.cases[i];
    std::string ensemble = k.name;
    if (seed_at != sweep.varied.end()) {
      // The case's name without its seed component: the other keys' values (a name has one
      // comma-free component per varied key, label_of).
      ensemble.clear();
      std::size_t start = 0;
      for (const auto& key : sweep.varied) {
        const std::size_t end = std::min(k.name.find(',', start), k.name.size());
        if (key != seed_key) ensemble += (ensemble.empty() ? "" : ",") + k.name.substr(start, end - start);
        start = end + 1;
      }
      if (ensemble.empty()) ensemble = "base";
    }
    for (int r = 1; r <= sweep.replicates; ++r) {
      SweepRun run;
      run.case_index = i;
      run.ensemble = ensemble;
      run.replicate = ++members[ensemble];
      run.overrides = k.overrides;
      if (sweep.replicates > 1) {
        run.seed = r;
        run.name = k.name == "base" ? "seed=" + std::to_string(r) : k.name + ",seed=" + std::to_string(r);
        run.overrides.push_back(override_of(seed_key, std::to_string(r)));
      } else {
        run.seed = k.sample_seed;
        run.name = k.name;
      }
      runs.push_back(std::move(run));
    }
  }
  return runs;
}

Sweep load_sweep(const fs::path& file) {
  const Ctx c{file, file.string()};
  const toml::table root = parse_file(c, "sweep file");
  const Table top(c, root, "", sweep_top_keys);
  const toml::node* sweep_node = top.get("sweep");
  if (sweep_node == nullptr || !sweep_node->is_table())
    c.fail(sweep_node, "sweep",
           sweep_node == nullptr ? "missing table [sweep]" : "expected a table, got " + describe(*sweep_node));
  const Table s = top.table("sweep", sweep_keys);

  Sweep sweep;
  sweep.file = fs::absolute(file);
  sweep.name = s.opt("name", s.str()).value_or(file.stem().string());
  sweep.title = s.opt("title", s.str()).value_or(sweep.name);
  const std::string base = s.req("base", s.str());
  sweep.base = (sweep.file.parent_path() / base).lexically_normal();
  sweep.threads = static_cast<int>(s.opt("threads", s.integer({1, 4096})).value_or(1));
  const int replicates = static_cast<int>(s.opt("replicates", s.integer({1, max_replicates})).value_or(1));

  const Table slurm = s.table("slurm", slurm_keys);
  sweep.slurm.partition = slurm.opt("partition", slurm.str()).value_or("");
  sweep.slurm.time = slurm.opt("time", slurm.str()).value_or("");
  sweep.slurm.account = slurm.opt("account", slurm.str()).value_or("");
  if (const toml::node* d = slurm.get("directives")) {
    const auto& a = to_array(c, *d, slurm.path("directives"), "an array of strings");
    for (std::size_t i = 0; i < a.size(); ++i)
      sweep.slurm.directives.push_back(to_string(c, a[i], index_path(slurm.path("directives"), i)));
  }

  std::vector<std::string> fixed;
  if (const toml::node* set = s.get("set")) {
    if (!set->is_table())
      c.fail(set, s.path("set"), "expected a table of scene keys and values, got " + describe(*set));
    std::vector<Leaf> leaves;
    flatten(*set->as_table(), "", false, leaves);
    sort_by_line(leaves);
    for (const auto& l : leaves) {
      fixed.push_back(override_of(l.key, literal_of(c, *l.node, s.path("set") + "." + l.key)));
    }
  }

  std::vector<Leaf> varied;
  std::vector<std::vector<Value>> values;
  if (const toml::node* vary = s.get("vary")) {
    if (!vary->is_table())
      c.fail(vary, s.path("vary"), "expected a table of scene keys and their values, got " + describe(*vary));
    flatten(*vary->as_table(), "", true, varied);
    sort_by_line(varied);
    std::size_t product = 1;
    for (const auto& l : varied) {
      const std::string path = s.path("vary") + "." + l.key;
      for (const auto& f : fixed)
        if (f.starts_with(l.key + "=")) c.fail(l.node, path, "is also given in [sweep.set]; give it in one place");
      values.push_back(values_of(c, l, path));
      sweep.varied.push_back(l.key);
      product *= values.back().size();
      if (product > max_cases)
        c.fail(l.node, path, "the sweep would have more than " + std::to_string(max_cases) + " cases");
    }
  }

  // The product, first key outermost.
  const auto names = short_names(sweep.varied);
  std::vector<std::size_t> at(values.size(), 0);
  std::set<std::string> seen;
  for (bool more = true; more;) {
    SweepCase k;
    k.overrides = fixed;
    for (std::size_t v = 0; v < values.size(); ++v) {
      const Value& value = values[v][at[v]];
      k.name += (k.name.empty() ? "" : ",") + names[v] + "=" + value.label;
      k.values.push_back(value.literal);
      k.overrides.push_back(override_of(sweep.varied[v], value.literal));
    }
    if (k.name.empty()) k.name = "base";
    if (!seen.insert(k.name).second)
      c.fail(s.get("vary"), s.path("vary"),
             "two cases would share the directory name " + quote(k.name) + "; give distinct values");
    sweep.cases.push_back(std::move(k));
    more = false;
    for (std::size_t v = values.size(); v-- > 0;) {
      if (++at[v] < values[v].size()) {
        more = true;
        break;
      }
      at[v] = 0;
    }
  }

  // Each case's scene must load: a bad value is reported now, not hours into the sweep.
  for (std::size_t i = 0; i < sweep.cases.size(); ++i) {
    const SweepCase& k = sweep.cases[i];
    try {
      const scene::SceneSpec spec = load_scene(sweep.base, k.overrides);
      if (!spec.interface_shear)
        throw InputError(sweep.base.string() + ": not an interface shear scene (no [interface_shear] table)");
      sweep.cases[i].sample_seed = static_cast<std::int64_t>(spec.interface_shear->seed);
    } catch (const InputError& e) {
      const toml::node* at_node = sweep.varied.empty() ? s.get("base") : s.get("vary");
      c.fail(at_node != nullptr ? at_node : s.get("base"), "case " + k.name, e.what());
    }
  }
  if (replicates > 1)
    if (const auto why = replicates_conflict(sweep)) c.fail(s.get("replicates"), s.path("replicates"), *why);
  set_replicates(sweep, replicates, file.string() + ": " + s.path("replicates"));
  return sweep;
}

std::map<std::string, std::vector<std::string_view>> sweep_known_keys() {
  const auto list = [](Keys keys) { return std::vector<std::string_view>(keys.begin(), keys.end()); };
  return {{"", list(sweep_top_keys)},
          {"sweep", list(sweep_keys)},
          {"sweep.slurm", list(slurm_keys)},
          {"sweep.vary.KEY", list(range_keys)}};
}

nlohmann::json sweep_json(const Sweep& sweep) {
  nlohmann::json cases = nlohmann::json::array();
  for (const auto& k : sweep.cases)
    cases.push_back(
        {{"name", k.name}, {"values", k.values}, {"overrides", k.overrides}, {"sample_seed", k.sample_seed}});
  return {{"sweep_file", sweep.file.string()},
          {"base", sweep.base.string()},
          {"name", sweep.name},
          {"title", sweep.title},
          {"threads", sweep.threads},
          {"replicates", sweep.replicates},
          {"varied", sweep.varied},
          {"slurm",
           {{"partition", sweep.slurm.partition},
            {"time", sweep.slurm.time},
            {"account", sweep.slurm.account},
            {"directives", sweep.slurm.directives}}},
          {"cases", std::move(cases)}};
}

Sweep sweep_from_json(const nlohmann::json& j, const std::string& where) {
  try {
    Sweep s;
    s.file = j.at("sweep_file").get<std::string>();
    s.base = j.at("base").get<std::string>();
    s.name = j.at("name").get<std::string>();
    s.title = j.at("title").get<std::string>();
    s.threads = j.at("threads").get<int>();
    s.replicates = j.value("replicates", 1);  // records of sweeps before replicates have one
    s.varied = j.at("varied").get<std::vector<std::string>>();
    const auto& slurm = j.at("slurm");
    s.slurm = {slurm.at("partition").get<std::string>(), slurm.at("time").get<std::string>(),
               slurm.at("account").get<std::string>(), slurm.at("directives").get<std::vector<std::string>>()};
    for (const auto& k : j.at("cases"))
      s.cases.push_back({k.at("name").get<std::string>(), k.at("values").get<std::vector<std::string>>(),
                         k.at("overrides").get<std::vector<std::string>>(), k.value("sample_seed", std::int64_t{1})});
    return s;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(where + ": not a sweep record written by interphase sweep: " + e.what());
  }
}

}  // namespace interphase::cli
