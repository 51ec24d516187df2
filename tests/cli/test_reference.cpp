// The scene-key reference (docs/reference/scene-keys.md) against the readers' own key lists and defaults.
#include <catch2/catch.hpp>

#include <toml++/toml.h>

#include <map>
#include <set>
#include <string>
#include <vector>

#include "scene_loader.hpp"
#include "scene_reference.hpp"
#include "sweep_file.hpp"

#include "cli_support.hpp"

using namespace interphase::cli_testing;
using interphase::cli::load_scene;

namespace {
namespace cli = interphase::cli;

/// The keys the reference lists, by table path: each table's keys and the tables directly
/// below it ("" holds the top-level tables), as the loaders' lists have them.
std::map<std::string, std::multiset<std::string>> reference_keys(const std::vector<cli::FileDoc>& ref,
                                                                 cli::FileDoc::Kind kind) {
  std::map<std::string, std::multiset<std::string>> out;
  for (const auto& f : ref) {
    if (f.kind != kind) continue;
    for (const auto& t : f.tables) {
      auto& keys = out[t.path];
      for (const auto& k : t.keys) keys.insert(k.name);
      const auto dot = t.path.rfind('.');
      const std::string parent = dot == std::string::npos ? "" : t.path.substr(0, dot);
      if (parent.empty() || out.contains(parent))
        out[parent].insert(t.path.substr(dot == std::string::npos ? 0 : dot + 1));
    }
  }
  return out;
}

std::map<std::string, std::multiset<std::string>> as_sets(
    const std::map<std::string, std::vector<std::string_view>>& m) {
  std::map<std::string, std::multiset<std::string>> out;
  for (const auto& [path, keys] : m) out[path] = {keys.begin(), keys.end()};
  return out;
}

/// Every key of the reference by its path, with its table's path for array tables as "[0]".
std::map<std::string, cli::KeyDoc> keys_by_path(const std::vector<cli::FileDoc>& ref) {
  std::map<std::string, cli::KeyDoc> out;
  for (const auto& f : ref)
    for (const auto& t : f.tables)
      for (const auto& k : t.keys) {
        std::string path = t.key_path(k);
        if (const auto at = path.find("[i]"); at != std::string::npos) path.replace(at, 3, "[0]");
        out.emplace(path, k);
      }
  return out;
}

/// A TOML value in toml++'s own spelling, so that 0.5 and 5e-1 compare equal.
std::string canonical(const toml::node& n) {
  std::ostringstream os;
  n.visit([&](const auto& v) { os << v; });
  return os.str();
}
std::string canonical(const std::string& literal) {
  const toml::table t = toml::parse("v = " + literal);
  return canonical(*t.get("v"));
}

const std::string generic_keys_scene = R"([model]
rolling = "epsd"
damping_normal = 0.2
damping_tangential = 0.1
gravity = [1.0, -9.81]
thickness = 0.002
mass = "disk"

[[materials]]
name = "m"
density = 1000.0
shear_modulus = 1.0e9
poisson = 0.25

[[friction]]
pair = ["m", "m"]
sliding = 0.4
rolling = 0.1

[[particles]]
id = 7
x = 0.5
y = 0.25
radius = 0.001
vx = 0.1
vy = -0.2
omega = 3.0
material = "m"

[[walls]]
name = "floor"
points = [[-1.0, 0.0], [1.0, 0.0]]
material = "m"
velocity = [0.5, 0.0]

[time]
dt = 1.0e-6
safety = 0.1
steps = 10
working_force = 2.0

[neighbours]
skin = 0.0001
reorder_every = 5

[output]
every = 3
trajectory = false
snapshot_every = 7
contacts = true
vtk = true

[initial_state]
max_overlap_fraction = 0.25
overlaps = "warn"
)";

const std::string interface_keys_scene = R"([interface_shear]
length = 0.064
height = 0.014
dead_zone = 0.01
normal_stress = 50.0e3
precision = "mixed"
skin_d50 = 0.2
shear_velocity = 0.02
target_inertial_number = 1.0e-3
quasi_static_limit = 2.0e-3
shear_displacement = 0.003
snapshots = [0.001, 0.003]
columns = 8
column_width_d50 = 3.0
density_scaling = 10.0
thickness = 0.0
max_overlap_fraction = 0.5
safety = 0.3
output_interval = 2.0e-5
checkpoint_minutes = 0.0
frames = 24

[interface_shear.surface]
kind = "irregular"
datum = "tips"
rt_d50 = 0.5
sw_d50 = 3.0
sr_d50 = 1.0
apex = 0.4
height_spread = 0.25
width_spread = 0.3
spacing_spread = 0.2
skew = 0.1
seed = 42

[interface_shear.sample]
d_min = 0.5e-3
d_max = 1.5e-3
seed = 7
porosity = 0.2

[interface_shear.material]
density = 2500.0
shear_modulus = 1.0e9
poisson = 0.25
mass = "sphere"

[interface_shear.contact]
rolling = "none"
friction_particles = 0.4
friction_surface = 0.1
friction_walls = 0.8
friction_dead_zone = 0.05
friction_preparation = 0.1
rolling_friction = 0.2
damping_normal = 0.7
damping_tangential = 0.6

[interface_shear.preparation]
initial_radius_fraction = 0.5
growth_per_step = 1.0e-5
growth_porosity = 0.3
jamming_stress_fraction = 0.1
inertial_number = 0.02
expected_porosity = 0.15
expansion_stress_factor = 4.0
consolidation_tolerance = 0.02
unbalanced_force_limit = 0.01
max_steps = 1000
)";

const std::string sweep_keys_file = R"([sweep]
name = "n"
title = "T"
base = "base.toml"
threads = 2
replicates = 3

[sweep.set]
"interface_shear.shear_displacement" = 0.002

[sweep.vary]
"interface_shear.surface.rt_d50" = {from = 0.5, to = 1.0, step = 0.5}

[sweep.slurm]
partition = "p"
time = "1:00:00"
account = "a"
directives = ["--mem=2G"]
)";

const char* const regenerate =
    "regenerate it with `build/release/tools/interphase reference scene-keys > docs/reference/scene-keys.md`";
}  // namespace

TEST_CASE(
    "The scene-key reference lists exactly the loaders' keys, their defaults, and is docs/reference/scene-keys.md",
    "[cli][reference]") {
  const auto reference = cli::scene_key_reference();

  SECTION("Table by table, its keys are the keys the loaders accept") {
    for (const auto& [kind, known] : {std::pair{cli::FileDoc::Kind::scene, as_sets(cli::scene_known_keys())},
                                      std::pair{cli::FileDoc::Kind::sweep, as_sets(cli::sweep_known_keys())}}) {
      const auto listed = reference_keys(reference, kind);
      std::set<std::string> paths;
      for (const auto& [p, k] : known) paths.insert(p);
      for (const auto& [p, k] : listed) paths.insert(p);
      for (const auto& p : paths) {
        INFO("table \"" << p << "\"");
        CHECK(listed.contains(p));
        CHECK(known.contains(p));
        if (listed.contains(p) && known.contains(p)) CHECK(listed.at(p) == known.at(p));
      }
    }
  }

  SECTION("Every literal default is a TOML value, and a minimal file that leaves a key out gets that default") {
    const TempDir dir;
    cli::ReferenceDefaults loaded;
    loaded.scene = load_scene(dir.write("generic.toml", R"([[materials]]
name = "m"
density = 1000.0
shear_modulus = 1.0e9
poisson = 0.3

[[friction]]
pair = ["m", "m"]
sliding = 0.5

[[particles]]
id = 1
x = 0.0
y = 0.01
radius = 0.001
material = "m"

[[walls]]
points = [[-1.0, 0.0], [1.0, 0.0]]
material = "m"

[time]
steps = 1
)"));
    REQUIRE(loaded.scene.friction.size() == 1);
    REQUIRE(loaded.scene.particles.size() == 1);
    REQUIRE(loaded.scene.walls.size() == 1);
    const auto shear = load_scene(dir.write("base.toml", "[interface_shear]\n"));
    REQUIRE(shear.interface_shear.has_value());
    loaded.shear = *shear.interface_shear;
    loaded.sweep = cli::load_sweep(dir.write("sweep.toml", "[sweep]\nbase = \"base.toml\"\n"));

    const auto defaults = keys_by_path(reference);
    const auto from_loaded = keys_by_path(cli::scene_key_reference(loaded));
    REQUIRE(defaults.size() == from_loaded.size());
    for (const auto& [path, k] : defaults) {
      INFO(path << " = " << k.value);
      if (k.literal) CHECK_NOTHROW(canonical(k.value));
      CHECK(from_loaded.at(path).value == k.value);
      CHECK(from_loaded.at(path).literal == k.literal);
    }
  }

  SECTION("A file that sets a key shows its value through the reference: each key reads its own member") {
    const TempDir dir;
    const std::string restitution_scene = edit(
        edit(generic_keys_scene, "damping_normal = 0.2\n", "restitution = 0.5\n"), "damping_tangential = 0.1\n", "");
    std::vector<std::pair<std::string, cli::ReferenceDefaults>> cases;
    for (const std::string& text : {generic_keys_scene, restitution_scene}) {
      cli::ReferenceDefaults d;
      d.scene = load_scene(dir.write("generic.toml", text));
      cases.emplace_back(text, d);
    }
    {
      cli::ReferenceDefaults d;
      d.shear = *load_scene(dir.write("shear.toml", interface_keys_scene)).interface_shear;
      cases.emplace_back(interface_keys_scene, d);
      dir.write("base.toml", "[interface_shear]\n");
      d = {};
      d.sweep = cli::load_sweep(dir.write("sweep.toml", sweep_keys_file));
      cases.emplace_back(sweep_keys_file, d);
    }
    const auto defaults = keys_by_path(reference);
    std::set<std::string> set_somewhere;
    for (const auto& [text, d] : cases) {
      const toml::table file = toml::parse(text);
      for (const auto& [path, k] : keys_by_path(cli::scene_key_reference(d))) {
        INFO(path << " = " << k.value);
        const toml::node* given = file.at_path(path).node();
        if (given == nullptr) {
          CHECK(k.value == defaults.at(path).value);
        } else if (k.literal) {
          CHECK(canonical(k.value) == canonical(*given));
          set_somewhere.insert(path);
        }
      }
    }
    // Every key with a literal default is checked above by a value other than its default.
    for (const auto& [path, k] : defaults) {
      INFO(path << " is set by none of the test's files");
      if (k.literal) CHECK(set_somewhere.contains(path));
    }
  }

  SECTION("docs/reference/scene-keys.md is the Markdown the program prints") {
    const std::string markdown = cli::scene_keys_markdown();
    const auto r = run_main({"reference", "scene-keys"});
    CHECK(r.status == 0);
    CHECK(r.out == markdown);
    const fs::path doc = fs::path(INTERPHASE_SOURCE_DIR) / "docs" / "reference" / "scene-keys.md";
    INFO(doc.string() << " is missing or out of date: " << regenerate);
    CHECK((fs::exists(doc) && slurp(doc) == markdown));
  }
}
