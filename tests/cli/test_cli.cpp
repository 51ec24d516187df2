// The `interphase` command line: reading scene files (load_scene) and the program's exit
// statuses (interphase_main), in-process.
#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "cli.hpp"
#include "interphase/core/error.hpp"
#include "interphase/core/scene/scene_spec.hpp"
#include "interphase/core/version.hpp"
#include "scene_loader.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using interphase::InputError;
using interphase::cli::load_scene;
namespace scene = interphase::scene;

namespace {

/// A fresh, empty directory for one test, removed afterwards.
class TempDir {
 public:
  TempDir() {
    static std::atomic<unsigned> counter{0};
    const auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
    path_ = fs::temp_directory_path() / ("interphase-test-cli-" + std::to_string(std::random_device{}()) + "-" +
                                         std::to_string(stamp) + "-" + std::to_string(counter++));
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const fs::path& path() const { return path_; }
  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path p = path_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }

 private:
  fs::path path_;
};

// The line numbers in the expectations below refer to this scene: `head` is lines 1-25,
// `inline_particles` lines 26-40, `tail` lines 41-46.
const std::string head = R"([model]
rolling = "none"
damping_normal = 0.2
gravity = [0.0, -9.81]

[[materials]]
name = "sand"
density = 2650.0
shear_modulus = 29.0e9
poisson = 0.3

[[materials]]
name = "steel"
density = 7800
shear_modulus = 79e9
poisson = 0.28

[[friction]]
pair = ["sand", "sand"]
sliding = 0.5

[[friction]]
pair = ["steel", "sand"]
sliding = 0.9

)";
const std::string inline_particles = R"([[particles]]
id = 1
x = 0.0
y = 0.001
radius = 0.0005
material = "sand"

[[particles]]
id = 2
x = 0.002
y = 0.001
radius = 0.0006
vx = 0.1
material = "sand"

)";
const std::string tail = R"([[walls]]
points = [[-0.1, 0.0], [0.0, 0.0], [0.1, 0.0]]
material = "steel"

[time]
steps = 100
)";
const std::string base = head + inline_particles + tail;
const std::string csv_scene = head + "[particles_file]\npath = \"p.csv\"\n\n" + tail;  // lines 26-27

/// `text` with the first occurrence of `from` replaced by `to`.
std::string edit(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

struct BadInput {
  std::string what;
  std::string scene;
  std::string csv;  ///< contents of p.csv beside the scene, if not empty
  std::vector<std::string> overrides;
  std::vector<std::string> fragments;  ///< all must appear in the message
};

std::string load_error(const TempDir& dir, const BadInput& c) {
  const fs::path file = dir.write("scene.toml", c.scene);
  if (!c.csv.empty()) dir.write("p.csv", c.csv);
  try {
    (void)load_scene(file, c.overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  FAIL("no InputError for: " << c.what);
  return {};
}

/// Runs interphase_main with `args`, capturing stdout and stderr.
struct MainResult {
  int status;
  std::string out, err;
};
MainResult run_main(std::vector<std::string> args) {
  args.insert(args.begin(), "interphase");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::ostringstream out, err;
  auto* old_out = std::cout.rdbuf(out.rdbuf());
  auto* old_err = std::cerr.rdbuf(err.rdbuf());
  int status = -1;
  try {
    status = interphase::cli::interphase_main(static_cast<int>(args.size()), argv.data());
  } catch (...) {
    std::cout.rdbuf(old_out);
    std::cerr.rdbuf(old_err);
    throw;
  }
  std::cout.rdbuf(old_out);
  std::cerr.rdbuf(old_err);
  return {status, out.str(), err.str()};
}

}  // namespace

TEST_CASE("A valid scene loads with the values it gives and the documented defaults", "[cli][input]") {
  const TempDir dir;
  const fs::path file = dir.write("scene.toml", base);
  const scene::SceneSpec s = load_scene(file);

  CHECK(s.source == file);
  CHECK(s.model.rolling == scene::RollingModel::none);
  CHECK(s.model.damping_normal == 0.2);
  CHECK(s.model.damping_tangential == 0.0);
  CHECK_FALSE(s.model.restitution.has_value());
  CHECK(s.model.gravity == std::array<double, 2>{0.0, -9.81});
  CHECK(s.model.thickness == 0.0);
  CHECK(s.model.mass == scene::MassModel::sphere);

  REQUIRE(s.materials.size() == 2);
  CHECK(s.materials[0].name == "sand");
  CHECK(s.materials[0].shear_modulus == 29.0e9);
  CHECK(s.materials[1].name == "steel");
  CHECK(s.materials[1].density == 7800.0);  // an integer accepted where a number is expected
  CHECK(s.materials[1].poisson == 0.28);

  REQUIRE(s.friction.size() == 2);
  CHECK(s.friction[0].material_a == 0);
  CHECK(s.friction[0].material_b == 0);
  CHECK(s.friction[1].material_a == 1);  // pair = ["steel", "sand"], in the order given
  CHECK(s.friction[1].material_b == 0);
  CHECK(s.friction[1].sliding == 0.9);
  CHECK(s.friction[1].rolling == 0.0);

  REQUIRE(s.particles.size() == 2);
  CHECK(s.particles[1].id == 2);
  CHECK(s.particles[1].x == 0.002);
  CHECK(s.particles[1].radius == 0.0006);
  CHECK(s.particles[1].vx == 0.1);
  CHECK(s.particles[1].vy == 0.0);
  CHECK(s.particles[1].omega == 0.0);
  CHECK(s.particles[1].material == 0);

  REQUIRE(s.walls.size() == 1);
  CHECK(s.walls[0].name == "wall-0");
  CHECK(s.walls[0].points == std::vector<std::array<double, 2>>{{-0.1, 0.0}, {0.0, 0.0}, {0.1, 0.0}});
  CHECK(s.walls[0].material == 1);
  CHECK(s.walls[0].velocity == std::array<double, 2>{0.0, 0.0});

  CHECK_FALSE(s.time.dt.has_value());  // "auto"
  CHECK(s.time.safety == 0.2);
  CHECK(s.time.steps == 100);
  CHECK_FALSE(s.time.duration.has_value());
  CHECK_FALSE(s.time.working_force.has_value());
  CHECK_FALSE(s.neighbours.skin.has_value());
  CHECK(s.neighbours.reorder_every == 20);
  CHECK(s.output.every == 10);
  CHECK(s.output.trajectory);
  CHECK(s.output.snapshot_every == 0);
}

TEST_CASE("Every optional key of a scene is read when given", "[cli][input]") {
  const TempDir dir;
  std::string text = edit(base, "damping_normal = 0.2\n", "restitution = 0.5\nthickness = 0.0007\nmass = \"disk\"\n");
  text = edit(text, "steps = 100\n",
              "duration = 1.0e-4\ndt = 1e-7\nsafety = 0.5\nworking_force = 2.5\n"
              "[neighbours]\nskin = 0.0001\nreorder_every = 0\n"
              "[output]\nevery = 5\ntrajectory = false\nsnapshot_every = 100\n");
  text +=
      "[[walls]]\nname = \"top\"\npoints = [[0.1, 0.01], [-0.1, 0.01]]\n"
      "material = \"steel\"\nvelocity = [0.0, -0.01]\n";
  const scene::SceneSpec s = load_scene(dir.write("scene.toml", text));
  CHECK(s.model.restitution == 0.5);
  CHECK(s.model.thickness == 0.0007);
  CHECK(s.model.mass == scene::MassModel::disk);
  CHECK(s.time.duration == 1.0e-4);
  CHECK(s.time.dt == 1e-7);
  CHECK(s.time.safety == 0.5);
  CHECK(s.time.working_force == 2.5);
  CHECK_FALSE(s.time.steps.has_value());
  CHECK(s.neighbours.skin == 0.0001);
  CHECK(s.neighbours.reorder_every == 0);
  CHECK(s.output.every == 5);
  CHECK_FALSE(s.output.trajectory);
  CHECK(s.output.snapshot_every == 100);
  REQUIRE(s.walls.size() == 2);
  CHECK(s.walls[1].name == "top");
  CHECK(s.walls[1].velocity == std::array<double, 2>{0.0, -0.01});
}

TEST_CASE("A scene with no particles is legal", "[cli][input]") {
  const TempDir dir;
  const scene::SceneSpec s = load_scene(dir.write("scene.toml", "[time]\nduration = 1.0\n"));
  CHECK(s.particles.empty());
  CHECK(s.walls.empty());
  CHECK(s.materials.empty());
  CHECK(s.time.duration == 1.0);
}

TEST_CASE("A particles_file is read with its columns in any order, relative to the scene file", "[cli][input]") {
  const TempDir dir;
  fs::create_directories(dir.path() / "scenes");
  dir.write("scenes/p.csv",
            "\xEF\xBB\xBF"  // a byte order mark, as some spreadsheets write
            "material, radius,omega,id,y,x\r\n"
            "sand,0.0005,1.5,7,0.001,-0.002\r\n"
            "\r\n"
            "sand,5e-4,0,8,+0.002,3\r\n");
  const scene::SceneSpec s = load_scene(dir.write("scenes/scene.toml", csv_scene));
  REQUIRE(s.particles.size() == 2);
  CHECK(s.particles[0].id == 7);
  CHECK(s.particles[0].x == -0.002);
  CHECK(s.particles[0].y == 0.001);
  CHECK(s.particles[0].radius == 0.0005);
  CHECK(s.particles[0].omega == 1.5);
  CHECK(s.particles[0].vx == 0.0);  // an absent optional column reads as 0
  CHECK(s.particles[0].material == 0);
  CHECK(s.particles[1].id == 8);
  CHECK(s.particles[1].x == 3.0);
  CHECK(s.particles[1].y == 0.002);
}

TEST_CASE("A large particles_file loads every row", "[cli][input]") {
  const TempDir dir;
  constexpr int rows = 200000;
  std::string csv = "id,x,y,radius,material,vx,vy,omega\n";
  csv.reserve(static_cast<std::size_t>(rows) * 48);
  for (int i = 0; i < rows; ++i) {
    csv += std::to_string(i) + "," + std::to_string(i * 1e-3) + ",0.25,0.0004,sand,0,0,0\n";
  }
  dir.write("p.csv", csv);
  const scene::SceneSpec s = load_scene(dir.write("scene.toml", csv_scene));
  REQUIRE(s.particles.size() == static_cast<std::size_t>(rows));
  CHECK(s.particles.back().id == rows - 1);
  CHECK(s.particles.back().x == Approx((rows - 1) * 1e-3));
}

TEST_CASE("--set overrides a key before validation, and may add a key the file omits", "[cli][input]") {
  const TempDir dir;
  const fs::path file = dir.write("scene.toml", base);
  const scene::SceneSpec s = load_scene(
      file, {"time.safety=0.1", "model.rolling=epsd", "materials.0.density=2000", "friction[0].rolling=0.05",
             "neighbours.skin=1e-4", "output.trajectory=false", "walls.0.velocity=[0.0, -0.5]", "model.mass=\"disk\""});
  CHECK(s.time.safety == 0.1);
  CHECK(s.model.rolling == scene::RollingModel::epsd);  // a bare word is taken as a string
  CHECK(s.model.mass == scene::MassModel::disk);
  CHECK(s.materials[0].density == 2000.0);
  CHECK(s.friction[0].rolling == 0.05);
  CHECK(s.neighbours.skin == 1e-4);
  CHECK_FALSE(s.output.trajectory);
  CHECK(s.walls[0].velocity == std::array<double, 2>{0.0, -0.5});
  CHECK(load_scene(file).time.safety == 0.2);  // the file itself is untouched
}

TEST_CASE("Each kind of bad scene is an InputError naming the file, the line, the key and the reason", "[cli][input]") {
  const std::string good_csv = "id,x,y,radius,material\n1,0,0,0.001,sand\n";
  const auto c = GENERATE_REF(values<BadInput>({
      {"unknown key, with a suggestion",
       edit(base, "sliding = 0.5", "slidng = 0.5"),
       "",
       {},
       {"scene.toml:20: friction[0].slidng: unknown key", "did you mean \"sliding\"?"}},
      {"unknown table",
       base + "[outputs]\nevery = 5\n",
       "",
       {},
       {"scene.toml:47: outputs: unknown table", "did you mean \"output\"?"}},
      {"wrong type",
       edit(base, "density = 7800", "density = \"heavy\""),
       "",
       {},
       {"scene.toml:14: materials[1].density: expected a number, got string \"heavy\""}},
      {"wrong type for a table",
       "output = 3\n" + base,
       "",
       {},
       {"scene.toml:1: output: expected a table, got integer 3"}},
      {"NaN", edit(base, "x = 0.002", "x = nan"), "", {}, {"scene.toml:35: particles[1].x: must be finite, got nan"}},
      {"infinity in an array",
       edit(base, "gravity = [0.0, -9.81]", "gravity = [0.0, -inf]"),
       "",
       {},
       {"scene.toml:4: model.gravity[1]: must be finite, got -inf"}},
      {"non-positive radius",
       edit(base, "radius = 0.0006", "radius = -0.001"),
       "",
       {},
       {"scene.toml:37: particles[1].radius: must be positive, got -0.001"}},
      {"non-positive modulus",
       edit(base, "shear_modulus = 79e9", "shear_modulus = 0"),
       "",
       {},
       {"scene.toml:15: materials[1].shear_modulus: must be positive, got 0"}},
      {"poisson out of range",
       edit(base, "poisson = 0.3", "poisson = 0.5"),
       "",
       {},
       {"scene.toml:10: materials[0].poisson: must be in (-1, 0.5), got 0.5"}},
      {"missing required key",
       edit(base, "density = 2650.0\n", ""),
       "",
       {},
       {"scene.toml:6: materials[0].density: missing required key"}},
      {"duplicate material",
       edit(base, "name = \"steel\"", "name = \"sand\""),
       "",
       {},
       {"scene.toml:13: materials[1].name: duplicate material name \"sand\""}},
      {"missing particle-wall friction pair",
       edit(base, "[[friction]]\npair = [\"steel\", \"sand\"]\nsliding = 0.9\n", ""),
       "",
       {},
       {"scene.toml:38: friction: no [[friction]] entry for the pair [\"sand\", \"steel\"]", "walls[0]"}},
      {"missing particle-particle friction pair",
       edit(base, "[[friction]]\npair = [\"sand\", \"sand\"]\nsliding = 0.5\n", ""),
       "",
       {},
       {"scene.toml: friction: no [[friction]] entry for the pair [\"sand\", \"sand\"]"}},
      {"duplicate friction pair, in the other order",
       edit(base, "sliding = 0.9\n", "sliding = 0.9\n[[friction]]\npair = [\"sand\", \"steel\"]\nsliding = 0.8\n"),
       "",
       {},
       {"scene.toml:26: friction[2].pair: duplicate entry for the pair [\"sand\", \"steel\"]",
        "already given in friction[1]"}},
      {"unknown material in a friction pair",
       edit(base, "[\"steel\", \"sand\"]", "[\"steel\", \"glass\"]"),
       "",
       {},
       {"scene.toml:23: friction[1].pair[1]: unknown material \"glass\""}},
      {"rolling friction without a rolling model",
       edit(base, "sliding = 0.5\n", "sliding = 0.5\nrolling = 0.1\n"),
       "",
       {},
       {"scene.toml:21: friction[0].rolling:", "set model.rolling = \"epsd\""}},
      {"restitution together with a damping ratio",
       edit(base, "damping_normal = 0.2\n", "damping_normal = 0.2\nrestitution = 0.5\n"),
       "",
       {},
       {"scene.toml:4: model.restitution: cannot be given together with a nonzero damping ratio"}},
      {"unknown choice",
       edit(base, "rolling = \"none\"", "rolling = \"epds\""),
       "",
       {},
       {"scene.toml:2: model.rolling: must be one of \"none\", \"epsd\", got \"epds\"", "did you mean \"epsd\"?"}},
      {"negative dt",
       edit(base, "steps = 100", "steps = 100\ndt = -1e-6"),
       "",
       {},
       {"scene.toml:47: time.dt: must be positive, got -1e-06"}},
      {"dt neither auto nor a number",
       edit(base, "steps = 100", "steps = 100\ndt = \"fast\""),
       "",
       {},
       {"scene.toml:47: time.dt: expected \"auto\" or a number, got string \"fast\""}},
      {"bad safety",
       edit(base, "steps = 100", "steps = 100\nsafety = 0"),
       "",
       {},
       {"scene.toml:47: time.safety: must be in (0, 1], got 0"}},
      {"both duration and steps",
       edit(base, "steps = 100", "steps = 100\nduration = 1.0"),
       "",
       {},
       {"scene.toml:46: time.steps: give exactly one of time.duration and time.steps, not both"}},
      {"neither duration nor steps",
       edit(base, "steps = 100", "safety = 0.5"),
       "",
       {},
       {"scene.toml:45: time: give exactly one of time.duration (s) and time.steps"}},
      {"no [time] at all",
       edit(base, "[time]\nsteps = 100\n", ""),
       "",
       {},
       {"scene.toml: time: give exactly one of time.duration (s) and time.steps"}},
      {"a float where an integer is expected",
       edit(base, "steps = 100", "steps = 100.0"),
       "",
       {},
       {"scene.toml:46: time.steps: expected an integer, got floating-point 100.0"}},
      {"a non-boolean flag",
       base + "[output]\ntrajectory = 1\n",
       "",
       {},
       {"scene.toml:48: output.trajectory: expected a boolean (true or false), got integer 1"}},
      {"duplicate particle id",
       edit(base, "id = 2", "id = 1"),
       "",
       {},
       {"scene.toml:34: particles[1].id: duplicate id 1 (already used by particles[0]", "on line 27)"}},
      {"unknown material",
       edit(base, "material = \"sand\"", "material = \"snad\""),
       "",
       {},
       {"scene.toml:31: particles[0].material: unknown material \"snad\"", "did you mean \"sand\"?"}},
      {"wall with one point",
       edit(base, "[[-0.1, 0.0], [0.0, 0.0], [0.1, 0.0]]", "[[-0.1, 0.0]]"),
       "",
       {},
       {"scene.toml:42: walls[0].points: needs at least 2 points, got 1"}},
      {"wall point that is not a pair",
       edit(base, "[0.1, 0.0]]", "[0.1]]"),
       "",
       {},
       {"scene.toml:42: walls[0].points[2]: expected an array of 2 numbers [x, y]"}},
      {"zero-length wall segment",
       edit(base, "[0.1, 0.0]]", "[0.0, 0.0]]"),
       "",
       {},
       {"scene.toml:42: walls[0].points[2]: zero-length segment"}},
      {"both inline particles and a particles_file",
       base + "[particles_file]\npath = \"p.csv\"\n",
       good_csv,
       {},
       {"scene.toml:47: particles_file: cannot be used together with inline [[particles]]"}},
      {"interface_shear beside generic tables",
       base + "[interface_shear]\nnormal_stress = 1.0e5\n",
       "",
       {},
       {"scene.toml:1: model: unknown table", "known top-level tables: interface_shear"}},
      {"interface_shear with a negative height",
       "[interface_shear]\nheight = -0.01\n",
       "",
       {},
       {"scene.toml:2: interface_shear.height: must be positive, got -0.01"}},
      {"interface_shear with a zero shear velocity",
       "[interface_shear]\nshear_velocity = 0.0\n",
       "",
       {},
       {"scene.toml:2: interface_shear.shear_velocity: must be positive"}},
      {"interface_shear with an unknown surface kind",
       "[interface_shear.surface]\nkind = \"wavy\"\n",
       "",
       {},
       {"scene.toml:2: interface_shear.surface.kind:", "wavy"}},
      {"interface_shear with dead zones longer than the box",
       "[interface_shear]\nlength = 0.03\ndead_zone = 0.02\n",
       "",
       {},
       {"interface_shear.dead_zone: two dead zones of 0.02 m leave no rough section"}},
      {"interface_shear with a one-point measured profile",
       "[interface_shear.surface]\nkind = \"measured\"\nprofile = \"p.csv\"\n",
       "x,y\n0.0,0.0\n",
       {},
       {"p.csv:2: a profile needs at least two points, got 1"}},
      {"interface_shear with a measured profile whose x goes back",
       "[interface_shear.surface]\nkind = \"measured\"\nprofile = \"p.csv\"\n",
       "x,y\n0.0,0.0\n0.002,0.0001\n0.001,0.0\n",
       {},
       {"p.csv:4: column x: must increase from row to row"}},
      {"interface_shear measured without a profile",
       "[interface_shear.surface]\nkind = \"measured\"\n",
       "",
       {},
       {"interface_shear.surface.profile: kind = \"measured\" needs profile"}},
      {"interface_shear with an unknown precision",
       "[interface_shear]\nprecision = \"half\"\n",
       "",
       {},
       {"scene.toml:2: interface_shear.precision:", "half", "double", "mixed"}},
      {"interface_shear with a negative checkpoint interval",
       "[interface_shear]\ncheckpoint_minutes = -1.0\n",
       "",
       {},
       {"scene.toml:2: interface_shear.checkpoint_minutes:"}},
      {"interface_shear with an expected porosity above one",
       "[interface_shear.preparation]\nexpected_porosity = 1.5\n",
       "",
       {},
       {"scene.toml:2: interface_shear.preparation.expected_porosity:"}},
      {"TOML syntax error",
       edit(base, "density = 7800", "density = = 7800"),
       "",
       {},
       {"scene.toml:14:11: TOML syntax error: "}},
      {"CSV: missing column",
       csv_scene,
       "id,x,y,material\n1,0,0,sand\n",
       {},
       {"p.csv:1: column radius: missing from the header"}},
      {"CSV: unknown column",
       csv_scene,
       "id,x,y,radius,material,colour\n1,0,0,0.001,sand,red\n",
       {},
       {"p.csv:1: column colour: unknown column"}},
      {"CSV: wrong number of fields",
       csv_scene,
       good_csv + "2,0,0,0.001\n",
       {},
       {"p.csv:3: expected 5 fields as in the header, got 4"}},
      {"CSV: non-numeric",
       csv_scene,
       "id,x,y,radius,material\n1,abc,0,0.001,sand\n",
       {},
       {"p.csv:2: column x: not a number: \"abc\""}},
      {"CSV: non-integer id",
       csv_scene,
       "id,x,y,radius,material\n1.5,0,0,0.001,sand\n",
       {},
       {"p.csv:2: column id: expected an integer, got \"1.5\""}},
      {"CSV: NaN", csv_scene, good_csv + "2,0,nan,0.001,sand\n", {}, {"p.csv:3: column y: must be finite, got nan"}},
      {"CSV: non-positive radius",
       csv_scene,
       good_csv + "2,0,0,-0.1,sand\n",
       {},
       {"p.csv:3: column radius: must be positive, got -0.1"}},
      {"CSV: duplicate id",
       csv_scene,
       good_csv + "1,0,0,0.001,sand\n",
       {},
       {"p.csv:3: column id: duplicate id 1 (first on line 2)"}},
      {"CSV: unknown material",
       csv_scene,
       good_csv + "2,0,0,0.001,glass\n",
       {},
       {"p.csv:3: column material: unknown material \"glass\""}},
      {"CSV: missing file",
       edit(csv_scene, "p.csv", "nope.csv"),
       "",
       {},
       {"scene.toml:27: particles_file.path: cannot read", "nope.csv\": no such file"}},
      {"--set without '='", base, "", {"time.safety"}, {"--set time.safety: expected KEY=VALUE"}},
      {"--set with an empty key", base, "", {"=0.1"}, {"--set =0.1: empty key"}},
      {"--set with an empty path component", base, "", {"time..safety=0.1"}, {"--set time..safety: empty component"}},
      {"--set through a non-table",
       base,
       "",
       {"model.rolling.kind=1"},
       {"--set model.rolling.kind: model.rolling is a string, not a table"}},
      {"--set with an index out of range",
       base,
       "",
       {"materials.5.density=1"},
       {"--set materials.5.density: index 5 is out of range: materials has 2 entries"}},
      {"--set with a word for an index",
       base,
       "",
       {"materials.sand.density=1"},
       {"--set materials.sand.density: materials is an array; expected an index"}},
      {"--set with a bad value",
       base,
       "",
       {"time.safety=2"},
       {"scene.toml (--set time.safety): time.safety: must be in (0, 1], got 2"}},
      {"--set with a mistyped key",
       base,
       "",
       {"time.saftey=0.1"},
       {"scene.toml (--set time.saftey): time.saftey: unknown key", "did you mean \"safety\"?"}},
  }));
  const TempDir dir;
  const std::string message = load_error(dir, c);
  INFO(c.what << "\n  message: " << message);
  for (const auto& fragment : c.fragments) CHECK_THAT(message, Contains(fragment));
}

TEST_CASE("A missing or unreadable scene file is an InputError naming it", "[cli][input]") {
  const TempDir dir;
  const fs::path missing = dir.path() / "nope.toml";
  CHECK_THROWS_WITH(load_scene(missing), Contains(missing.string() + ": cannot read the scene file: no such file"));
  fs::create_directories(dir.path() / "folder.toml");
  CHECK_THROWS_WITH(load_scene(dir.path() / "folder.toml"),
                    Contains("folder.toml: cannot read the scene file: is a directory"));
}

TEST_CASE("interphase --version prints the version and returns 0", "[cli][input]") {
  const auto r = run_main({"--version"});
  CHECK(r.status == 0);
  CHECK_THAT(r.out, Contains(std::string("interphase ") + interphase::version_string));
}

TEST_CASE("interphase --help returns 0 and names the run command", "[cli][input]") {
  const auto r = run_main({"--help"});
  CHECK(r.status == 0);
  CHECK_THAT(r.out, Contains("run"));
}

TEST_CASE("interphase run with a bad scene prints the error and returns 2", "[cli][input]") {
  const TempDir dir;
  const fs::path file = dir.write("scene.toml", edit(base, "radius = 0.0006", "radius = -0.001"));
  const auto r = run_main({"run", file.string(), "--out", (dir.path() / "out").string()});
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Contains("interphase: error: ") && Contains("scene.toml:37: particles[1].radius"));
  CHECK_FALSE(fs::exists(dir.path() / "out"));  // nothing written for a rejected scene
}

TEST_CASE("interphase run with a bad --set returns 2", "[cli][input]") {
  const TempDir dir;
  const fs::path file = dir.write("scene.toml", base);
  const auto r = run_main({"run", file.string(), "--set", "time.safety"});
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Contains("interphase: error: --set time.safety"));
}

TEST_CASE("interphase run with a missing scene file returns 2", "[cli][input]") {
  const TempDir dir;
  const auto r = run_main({"run", (dir.path() / "nope.toml").string()});
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Contains("nope.toml: cannot read the scene file"));
}

TEST_CASE("interphase with an unknown flag, a bad option value or no command returns 2", "[cli][input]") {
  const auto args = GENERATE(values<std::vector<std::string>>({
      {"run", "scene.toml", "--bogus"},
      {"run", "scene.toml", "--threads", "0"},
      {"run", "scene.toml", "--threads", "many"},
      {"run"},
      {"strain", "a.csv", "b.csv"},
      {},
  }));
  const auto r = run_main(args);
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Contains("interphase: error:"));
}

namespace {
/// The text of a file.
std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// tests/cli/tiny-shear.toml: the small interface shear test (about 10 s a run).
std::string tiny_shear() { return slurp(INTERPHASE_TINY_SHEAR); }
}  // namespace

TEST_CASE("interphase run writes the summary, series, trajectory and snapshots of the contract", "[cli][run]") {
  const TempDir dir;
  const fs::path file =
      dir.write("scene.toml", edit(base, "steps = 100", "steps = 100\n\n[output]\nevery = 25\nsnapshot_every = 50"));
  const fs::path out = dir.path() / "out";
  const auto r = run_main({"run", file.string(), "--out", out.string(), "--threads", "1"});
  INFO(r.err);
  REQUIRE(r.status == 0);
  const std::string summary = slurp(out / "summary.json");
  for (const char* key :
       {"\"particles\": 2", "\"steps\": 100", "\"dt_s\"", "\"wall_seconds\"", "\"particle_steps_per_second\"",
        "\"dt_rayleigh_s\"", "\"dt_critical_at_working_force_s\"", "\"model\": \"hertz+viscous+mindlin+rolling:none\""})
    CHECK_THAT(summary, Contains(key));
  const std::string trajectory = slurp(out / "trajectory.csv");
  CHECK(trajectory.rfind("step,time,id,x,y,vx,vy,omega,rotation,fx,fy,torque\n", 0) == 0);
  CHECK(std::count(trajectory.begin(), trajectory.end(), '\n') == 1 + 5 * 2);  // steps 0, 25, 50, 75, 100
  const std::string series = slurp(out / "series.csv");
  CHECK(series.rfind(
            "step,time_s,kinetic_energy_j,elastic_energy_j,contacts,wall_contacts,max_overlap_ratio,wall_wall-0_fx_n",
            0) == 0);
  for (const char* snap : {"initial.csv", "step-50.csv", "step-100.csv", "final.csv"}) {
    INFO(snap);
    const std::string s = slurp(out / "snapshots" / snap);
    CHECK(s.rfind("id,x,y,radius,rotation", 0) == 0);
    CHECK(std::count(s.begin(), s.end(), '\n') == 3);
  }
  for (const auto& entry : fs::recursive_directory_iterator(out))
    CHECK_THAT(entry.path().string(), !Contains(".tmp-"));  // no temporary file left behind
}

TEST_CASE("A rejected scene leaves the files of an earlier run in DIR untouched", "[cli][run]") {
  const TempDir dir;
  const fs::path out = dir.path() / "out";
  const fs::path good = dir.write("good.toml", base);
  REQUIRE(run_main({"run", good.string(), "--out", out.string(), "--no-progress"}).status == 0);
  const std::string before = slurp(out / "summary.json") + slurp(out / "trajectory.csv");
  const fs::path bad = dir.write("bad.toml", edit(base, "shear_modulus = 29.0e9", "shear_modulus = -1"));
  CHECK(run_main({"run", bad.string(), "--out", out.string()}).status == 2);
  CHECK(slurp(out / "summary.json") + slurp(out / "trajectory.csv") == before);
}

TEST_CASE("A listed packing that overlaps too deeply is refused, or run with a warning when it is meant to relax",
          "[cli][run]") {
  const TempDir dir;
  const fs::path out = dir.path() / "out";
  SECTION("two grains") {
    // Particles 1 (r = 0.5 mm) and 2 (r = 0.6 mm) 0.35 mm apart: an overlap of 1.5 radii of the smaller.
    const std::string deep = edit(base, "x = 0.002", "x = 0.00035");
    const auto refused = run_main({"run", dir.write("scene.toml", deep).string(), "--out", out.string()});
    CHECK(refused.status == 2);
    CHECK_THAT(refused.err, Contains("scene.toml: particles 1 and 2 overlap by 1.") &&
                                Contains("of the smaller radius at the start (limit "
                                         "initial_state.max_overlap_fraction = 0.1)") &&
                                Contains("initial_state.overlaps = \"warn\""));
    CHECK_FALSE(fs::exists(out));  // refused before anything is written
    const fs::path relax = dir.write("relax.toml", deep + "\n[initial_state]\noverlaps = \"warn\"\n");
    const auto warned = run_main({"run", relax.string(), "--out", out.string(), "--no-progress"});
    CHECK(warned.status != 2);
    CHECK_THAT(warned.err, Contains("warning: particles 1 and 2 overlap by 1.") &&
                               Contains("the packing relaxes as the run begins"));
    const fs::path loose = dir.write("loose.toml", deep + "\n[initial_state]\nmax_overlap_fraction = 2.0\n");
    const auto allowed = run_main({"run", loose.string(), "--out", out.string(), "--no-progress"});
    CHECK_THAT(allowed.err, !Contains("overlap by"));
  }
  SECTION("a grain and a wall") {
    // Particle 1 (r = 0.5 mm) 0.2 mm above the floor: 0.6 of its radius into it.
    const std::string deep = edit(base, "y = 0.001", "y = 0.0002");
    const auto refused = run_main({"run", dir.write("scene.toml", deep).string(), "--out", out.string()});
    CHECK(refused.status == 2);
    CHECK_THAT(refused.err, Contains("scene.toml: particle 1 overlaps wall 0 (wall-0) by 0.6"));
    CHECK_FALSE(fs::exists(out));
  }
}

TEST_CASE("A legal but degenerate scene (no particles, no walls) runs and reports sensibly", "[cli][run]") {
  const TempDir dir;
  const std::string empty = R"([[materials]]
name = "sand"
density = 2650.0
shear_modulus = 29.0e9
poisson = 0.3

[time]
steps = 10
)";
  const fs::path file = dir.write("empty.toml", empty);
  const fs::path out = dir.path() / "out";
  const auto r = run_main({"run", file.string(), "--out", out.string()});
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(slurp(out / "summary.json"), Contains("\"particles\": 0") && Contains("\"steps\": 10"));
}

// ---- interphase orient ----------------------------------------------------------------------

#include <nlohmann/json.hpp>  // here rather than at the top: this section is appended to a shared file

TEST_CASE("interphase orient prints the four band orientations of Simulation A as one JSON object", "[cli][orient]") {
  const auto r = run_main({"orient", "--phi", "30", "--psi", "4.9", "--beta", "44"});
  INFO(r.err);
  REQUIRE(r.status == 0);
  const auto j = nlohmann::json::parse(r.out);  // throws unless stdout is exactly one JSON value
  REQUIRE(j.is_object());
  CHECK(j.at("phi").get<double>() == 30.0);
  CHECK(j.at("psi").get<double>() == 4.9);
  CHECK(j.at("beta").get<double>() == 44.0);
  CHECK(j.at("units").get<std::string>() == "degrees");
  // The paper's 12.6, 6.5 and 6.3 within their rounding; its theta_R = 1.0 does not follow
  // from these inputs (Eq. 3-7 gives 44 - (45 - 4.9/2) = 1.45; see the list of inconsistent
  // cells in tests/unit/test_orientation.cpp), so the formula's value is checked.
  CHECK_THAT(j.at("theta_C").get<double>(), Catch::Matchers::WithinAbs(12.6, 0.05 + 1e-9));
  CHECK_THAT(j.at("theta_R").get<double>(), Catch::Matchers::WithinAbs(1.45, 1e-9));
  CHECK_THAT(j.at("theta_V").get<double>(), Catch::Matchers::WithinAbs(6.5, 0.05));
  CHECK_THAT(j.at("theta_A").get<double>(), Catch::Matchers::WithinAbs(6.3, 0.05 + 1e-9));
  CHECK(r.err.empty());
}

TEST_CASE("interphase orient takes negative angles, a leading plus and the --opt=value form", "[cli][orient]") {
  const auto r = run_main({"orient", "--phi=+12.2", "--psi", "-2.5", "--beta", "-10"});
  INFO(r.err);
  REQUIRE(r.status == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j.at("psi").get<double>() == -2.5);
  CHECK_THAT(j.at("theta_R").get<double>(), Catch::Matchers::WithinAbs(-10.0 - (45.0 + 1.25), 1e-9));
}

TEST_CASE("interphase orient with a bad or missing angle returns 2 and names the option and the reason",
          "[cli][orient]") {
  struct BadOrient {
    std::vector<std::string> args;
    std::vector<std::string> fragments;
  };
  const auto c = GENERATE_REF(values<BadOrient>({
      {{"--phi", "abc", "--psi", "4.9", "--beta", "44"}, {"--phi: not a number: \"abc\""}},
      {{"--phi", "30", "--psi", "4.9x", "--beta", "44"}, {"--psi: not a number: \"4.9x\""}},
      {{"--phi", "30", "--psi", "4.9", "--beta", ""}, {"--beta: not a number: \"\""}},
      {{"--phi", "nan", "--psi", "4.9", "--beta", "44"}, {"--phi: must be a finite angle in degrees, got nan"}},
      {{"--phi", "30", "--psi", "4.9", "--beta", "inf"}, {"--beta: must be a finite angle in degrees, got inf"}},
      {{"--phi", "95", "--psi", "4.9", "--beta", "44"}, {"--phi: must be in (0, 90) degrees, got 95"}},
      {{"--phi", "30", "--psi", "35", "--beta", "44"}, {"--psi: must be less than --phi = 30 degrees"}},
      {{"--phi", "30", "--psi", "4.9", "--beta", "120"}, {"--beta: must be in [-90, 90] degrees"}},
      {{"--phi", "1e999", "--psi", "4.9", "--beta", "44"}, {"--phi: out of range"}},
      {{"--psi", "4.9", "--beta", "44"}, {"--phi", "required"}},
      {{"--phi", "30", "--beta", "44"}, {"--psi", "required"}},
      {{"--phi", "30", "--psi", "4.9"}, {"--beta", "required"}},
  }));
  std::vector<std::string> args = c.args;
  args.insert(args.begin(), "orient");
  const auto r = run_main(args);
  INFO("stderr: " << r.err);
  CHECK(r.status == 2);
  CHECK(r.out.empty());
  CHECK_THAT(r.err, Contains("interphase: error:"));
  for (const auto& fragment : c.fragments) CHECK_THAT(r.err, Contains(fragment));
}

// ---- interphase strain ---------------------------------------------------------------------------

namespace {
/// A 12 x 8 jittered lattice of polydisperse disks as a snapshot CSV, after the simple shear
/// ux = shear * y (rotations -shear/2), listing the particles from `first` on.
std::string strain_snapshot(double shear, std::size_t first = 0, const std::string& header = "id,x,y,radius,rotation") {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::string csv = header + "\n";
  for (std::size_t k = 0; k < 96; ++k) {
    const double x = (static_cast<double>(k % 12) + 0.5 * static_cast<double>((k / 12) % 2) + 0.2 * u(rng)) * 7e-4;
    const double y = (static_cast<double>(k / 12) * 0.866 + 0.2 * u(rng)) * 7e-4, r = (1.75 + 3.5 * u(rng)) * 1e-4;
    if (k < first) continue;
    std::ostringstream row;
    row.precision(17);
    row << k + 1 << ',' << x + shear * y << ',' << y << ',' << r << ',' << -0.5 * shear << '\n';
    csv += row.str();
  }
  return csv;
}
/// The same particles as a LAMMPS dump with the rotation in column c_rot.
std::string strain_dump(double shear) {
  std::istringstream csv(strain_snapshot(shear));
  std::string line, dump =
                        "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n96\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\n"
                        "ITEM: ATOMS id x y radius c_rot\n";
  std::getline(csv, line);
  while (std::getline(csv, line)) {
    std::replace(line.begin(), line.end(), ',', ' ');
    dump += line + "\n";
  }
  return dump;
}
}  // namespace

TEST_CASE("interphase strain writes the grid CSV of the contract and a .vti beside it", "[cli][strain]") {
  const TempDir dir;
  const fs::path ref = dir.write("ref.csv", strain_snapshot(0.0)), cur = dir.write("cur.csv", strain_snapshot(0.01));
  const fs::path out = dir.path() / "fields" / "shear.csv";
  const auto r = run_main(
      {"strain", ref.string(), cur.string(), "--spacing", "0.5d50", "--measure", "small", "--out", out.string()});
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Contains("96 particles") && Contains("measure small, method nearest") && Contains("shear.vti"));
  const std::string csv = slurp(out);
  CHECK(csv.rfind("x,y,owner,ux,uy,exx,eyy,exy,gamma_max,e_vol,", 0) == 0);
  CHECK(std::count(csv.begin(), csv.end(), '\n') > 200);
  const std::string vti = slurp(dir.path() / "fields" / "shear.vti");
  CHECK_THAT(vti,
             Contains("<VTKFile type=\"ImageData\"") && Contains("Name=\"gamma_max\"") && Contains("Name=\"inside\""));
  CHECK_THAT(vti, !Contains("nan"));
  for (const auto& entry : fs::recursive_directory_iterator(dir.path()))
    CHECK_THAT(entry.path().string(), !Contains(".tmp-"));

  const fs::path os = dir.path() / "os.csv";
  const auto o = run_main({"strain", ref.string(), cur.string(), "--method", "osullivan", "--support", "2.5d50",
                           "--out", os.string(), "--threads", "2"});
  INFO(o.err);
  CHECK(o.status == 0);
  CHECK_THAT(o.out, Contains("measure green, method osullivan"));
}

TEST_CASE("interphase strain gives the same grid from LAMMPS dumps as from snapshot CSVs", "[cli][strain]") {
  const TempDir dir;
  const fs::path from_csv = dir.path() / "csv.csv", from_dump = dir.path() / "dump.csv";
  REQUIRE(run_main({"strain", dir.write("a.csv", strain_snapshot(0.0)).string(),
                    dir.write("b.csv", strain_snapshot(0.02)).string(), "--out", from_csv.string()})
              .status == 0);
  const auto r = run_main({"strain", dir.write("a.dump", strain_dump(0.0)).string(),
                           dir.write("b.dump", strain_dump(0.02)).string(), "--rotation-column", "c_rot", "--out",
                           from_dump.string()});
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(slurp(from_csv) == slurp(from_dump));
}

TEST_CASE(
    "interphase strain with bad input returns 2, names the file, line and column or the option, and writes nothing",
    "[cli][strain]") {
  struct BadStrain {
    std::string what, cur;
    std::vector<std::string> options, fragments;
  };
  const auto c = GENERATE_REF(values<BadStrain>({
      {"a particle missing from CUR",
       strain_snapshot(0.01, 2),
       {},
       {"ref.csv:2: column id: particle 1 is missing from", "cur.csv"}},
      {"a NaN in CUR", edit(strain_snapshot(0.01), "\n1,", "\n1,nan"), {}, {"cur.csv:2: column x: not a number"}},
      {"a non-positive radius",
       strain_snapshot(0.01) + "97,0,0,0,0\n",
       {},
       {"cur.csv:98: column radius: must be positive, got 0"}},
      {"a missing column",
       strain_snapshot(0.01, 0, "id,x,y,radius,spin"),
       {},
       {"cur.csv:1: column rotation: missing from the header"}},
      {"a dump without the rotation column",
       strain_dump(0.01),
       {"--rotation-column", "c_spin"},
       {"cur.csv:9: column c_spin: missing from ITEM: ATOMS (columns: id x y radius c_rot)"}},
      {"a bad spacing", strain_snapshot(0.01), {"--spacing", "fine"}, {"--spacing: not a number: \"fine\""}},
      {"a negative spacing",
       strain_snapshot(0.01),
       {"--spacing", "1e-3,-1e-3"},
       {"--spacing: must be a positive number, got -1e-3"}},
      {"mixed spacings",
       strain_snapshot(0.01),
       {"--spacing", "0.5d50,1e-3"},
       {"--spacing: give both spacings in m or both in D50"}},
      {"an unknown measure", strain_snapshot(0.01), {"--measure", "large"}, {"--measure"}},
      {"an unknown method", strain_snapshot(0.01), {"--method", "voronoi"}, {"--method"}},
      {"--support without osullivan",
       strain_snapshot(0.01),
       {"--support", "2d50"},
       {"--support: applies to --method osullivan only"}},
      {"a bad mask ratio",
       strain_snapshot(0.01),
       {"--mask-ratio", "0"},
       {"--mask-ratio: must be a positive number, got 0"}},
      {"--out naming the .vti", strain_snapshot(0.01), {"--out", "field.vti"}, {"--out: names the grid CSV"}},
  }));
  const TempDir dir;
  const fs::path ref = dir.write("ref.csv", strain_snapshot(0.0)), cur = dir.write("cur.csv", c.cur);
  const fs::path out = dir.path() / "field.csv";
  std::vector<std::string> args{"strain", ref.string(), cur.string()};
  if (std::find(c.options.begin(), c.options.end(), "--out") == c.options.end())
    args.insert(args.end(), {"--out", out.string()});
  args.insert(args.end(), c.options.begin(), c.options.end());
  const auto r = run_main(args);
  INFO(c.what << "\n  stderr: " << r.err);
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Contains("interphase: error:"));
  for (const auto& fragment : c.fragments) CHECK_THAT(r.err, Contains(fragment));
  CHECK_FALSE(fs::exists(out));
  CHECK_FALSE(fs::exists(dir.path() / "field.vti"));
}

TEST_CASE("A rejected strain command leaves an earlier grid untouched", "[cli][strain]") {
  const TempDir dir;
  const fs::path ref = dir.write("ref.csv", strain_snapshot(0.0)), out = dir.path() / "field.csv";
  REQUIRE(
      run_main({"strain", ref.string(), dir.write("cur.csv", strain_snapshot(0.01)).string(), "--out", out.string()})
          .status == 0);
  const std::string before = slurp(out) + slurp(dir.path() / "field.vti");
  const fs::path bad = dir.write("bad.csv", strain_snapshot(0.01, 5));
  CHECK(run_main({"strain", ref.string(), bad.string(), "--out", out.string()}).status == 2);
  CHECK(slurp(out) + slurp(dir.path() / "field.vti") == before);
}

TEST_CASE("interphase strain --help names the options and the default output", "[cli][strain]") {
  const auto r = run_main({"strain", "--help"});
  CHECK(r.status == 0);
  CHECK_THAT(r.out, Contains("--spacing") && Contains("--measure") && Contains("--method") &&
                        Contains("--rotation-column") && Contains("strain.csv"));
}

TEST_CASE("interphase run of a small interface shear test writes the contract's files and keys", "[cli][run][slow]") {
  const TempDir dir;
  const fs::path file = dir.write("shear.toml", tiny_shear());
  const fs::path out = dir.path() / "out";
  const auto r = run_main({"run", file.string(), "--out", out.string(), "--no-progress"});
  INFO(r.err);
  REQUIRE(r.status == 0);
  const std::string summary = slurp(out / "summary.json");
  for (const char* key : {"\"particles\"", "\"steps\"", "\"dt_s\"", "\"wall_seconds\"", "\"particle_steps_per_second\"",
                          "\"peak_stress_ratio\"", "\"shear_displacement_at_peak_mm\"", "\"residual_stress_ratio\"",
                          "\"first_peak_stress_ratio\"", "\"shear_displacement_at_first_peak_mm\"",
                          "\"max_dilation_mm\"", "\"max_inertial_number\"", "\"porosity\"", "\"rn\": 1.0"})
    CHECK_THAT(summary, Contains(key));
  const std::string series = slurp(out / "series.csv");
  CHECK(series.rfind("step,time_s,shear_displacement_mm,normal_stress_kpa,shear_stress_kpa", 0) == 0);
  CHECK(std::count(series.begin(), series.end(), '\n') >= 11);  // the start and every 0.02 mm
  const std::string columns = slurp(out / "columns.csv");
  CHECK(columns.rfind("snapshot_mm,column,id,x0_mm,y0_mm,x_mm,y_mm,ux_mm,uy_mm\n0.10,1,", 0) == 0);
  CHECK_THAT(columns, Contains("\n0.20,16,"));
  for (const char* snap : {"start.csv", "shear-0.10mm.csv", "shear-0.20mm.csv", "final.csv"})
    CHECK(fs::exists(out / "snapshots" / snap));
  CHECK(fs::exists(out / "surface.csv"));
  CHECK_FALSE(fs::exists(out / "checkpoint.bin"));  // a finished run leaves none
  // The figures (tools/install-deps installs python3-matplotlib).
  for (const char* fig : {"stress_ratio_dilation.png", "columns.png", "column_profile.png"})
    CHECK(fs::exists(out / "figures" / fig));

  // Stopped at 0.1 mm and resumed on another thread count: the same outputs, to the byte.
  const fs::path split = dir.path() / "split";
  const auto stopped =
      run_main({"run", file.string(), "--out", split.string(), "--no-progress", "--no-figures", "--stop-at", "0.1"});
  INFO(stopped.err);
  REQUIRE(stopped.status == 0);
  CHECK(fs::exists(split / "checkpoint.bin"));
  CHECK_FALSE(fs::exists(split / "summary.json"));
  CHECK_THAT(stopped.err, Contains("interphase run --resume"));
  const auto resumed = run_main({"run", "--resume", split.string(), "--no-progress", "--no-figures", "--threads", "1"});
  INFO(resumed.err);
  REQUIRE(resumed.status == 0);
  CHECK(slurp(split / "series.csv") == series);
  CHECK(slurp(split / "columns.csv") == columns);
  for (const char* snap : {"start.csv", "shear-0.10mm.csv", "shear-0.20mm.csv", "final.csv"})
    CHECK(slurp(split / "snapshots" / snap) == slurp(out / "snapshots" / snap));
  CHECK_THAT(slurp(split / "summary.json"), Contains("\"resumed\": true"));
  // A finished run has nothing to resume; a changed scene refuses to resume.
  const auto again = run_main({"run", "--resume", split.string(), "--no-progress"});
  CHECK(again.status == 2);
  CHECK_THAT(again.err, Contains("nothing to resume"));
  const fs::path changed = dir.path() / "changed";
  REQUIRE(
      run_main({"run", file.string(), "--out", changed.string(), "--no-progress", "--no-figures", "--stop-at", "0.05"})
          .status == 0);
  dir.write("shear.toml", slurp(file) + "\n# edited\n");
  const auto refused = run_main({"run", "--resume", changed.string(), "--no-progress"});
  CHECK(refused.status == 2);
  CHECK_THAT(refused.err, Contains("has changed since the run began"));
}

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <thread>

extern char** environ;

TEST_CASE(
    "An interface shear run killed with SIGKILL mid-shear resumes to the same outputs, to the byte; a truncated "
    "checkpoint is refused",
    "[cli][run][slow]") {
  const TempDir dir;
  const fs::path file = dir.write("shear.toml", tiny_shear());
  // A checkpoint every 0.06 s, and a shear slow enough (about 4 s of wall time) to be killed in.
  const std::string often = "interface_shear.checkpoint_minutes=0.001", slow = "interface_shear.shear_velocity=0.001";
  const fs::path whole = dir.path() / "whole";
  REQUIRE(run_main({"run", file.string(), "--out", whole.string(), "--no-progress", "--no-figures", "--set", often,
                    "--set", slow})
              .status == 0);

  // The same run as a process of its own, killed (no chance to clean up) while it is shearing,
  // after it has rewritten its checkpoint a few times since preparation ended.
  const fs::path killed = dir.path() / "killed";
  std::vector<std::string> argv{INTERPHASE_PROGRAM_PATH,
                                "run",
                                file.string(),
                                "--out",
                                killed.string(),
                                "--no-progress",
                                "--no-figures",
                                "--set",
                                often,
                                "--set",
                                slow,
                                "--status-file",
                                (killed / "status.json").string()};
  std::vector<char*> args;
  for (auto& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  pid_t pid = 0;
  REQUIRE(posix_spawn(&pid, argv[0].c_str(), nullptr, nullptr, args.data(), environ) == 0);
  bool shearing = false;
  for (int i = 0; i < 6000 && !shearing; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    std::ifstream status(killed / "status.json");
    std::string text((std::istreambuf_iterator<char>(status)), std::istreambuf_iterator<char>());
    shearing = text.find("\"shearing\"") != std::string::npos;
  }
  REQUIRE(shearing);
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));  // a quarter into the shear, many checkpoints on
  ::kill(pid, SIGKILL);
  int wait_status = 0;
  REQUIRE(::waitpid(pid, &wait_status, 0) == pid);
  REQUIRE(WIFSIGNALED(wait_status));
  REQUIRE(fs::exists(killed / "checkpoint.bin"));
  CHECK_FALSE(fs::exists(killed / "summary.json"));
  // Killed part way: the rows written at its last checkpoint are fewer than the whole run's.
  CHECK(slurp(killed / "series.csv").size() < slurp(whole / "series.csv").size());

  // A truncated copy is refused, naming the file; the checkpoint itself is untouched.
  const fs::path cut = dir.path() / "cut";
  fs::create_directories(cut);
  const std::string bytes = slurp(killed / "checkpoint.bin");
  std::ofstream(cut / "checkpoint.bin", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  const auto truncated = run_main({"run", "--resume", cut.string(), "--no-progress"});
  CHECK(truncated.status == 2);
  CHECK_THAT(truncated.err, Contains((cut / "checkpoint.bin").string()));

  const auto resumed = run_main({"run", "--resume", killed.string(), "--no-progress", "--no-figures"});
  INFO(resumed.err);
  REQUIRE(resumed.status == 0);
  CHECK(slurp(killed / "series.csv") == slurp(whole / "series.csv"));
  CHECK(slurp(killed / "columns.csv") == slurp(whole / "columns.csv"));
  for (const char* snap : {"start.csv", "shear-0.10mm.csv", "shear-0.20mm.csv", "final.csv"})
    CHECK(slurp(killed / "snapshots" / snap) == slurp(whole / "snapshots" / snap));
}

// ---- interphase bands ----------------------------------------------------------------------------

#include <array>  // here rather than at the top: this section is appended to a shared file
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>

namespace {
/// A synthetic run directory of an interface shear test, written as `interphase run` writes
/// one: a box 60 x 30 D50 (D50 = 0.7 mm) with dead zones of 10 D50 and a saw-tooth surface 1 D50
/// high, a hexagonal packing above it, and at each snapshot u the prescribed motion of a band
/// `band_d50` thick on the surface: ux = -u (1 - z/T), uy = u tan(5 deg) z/T for z < T (simple
/// shear dilating at 5 degrees, the grains turning with it), and the rigid lift u tan(5 deg)
/// above. Peak stress ratio tan(30 deg) at 1 mm; snapshots at 0.5, 1 and 2 mm.
struct SyntheticRun {
  static constexpr double d50 = 0.7e-3, length = 60 * d50, height = 30 * d50, dead = 10 * d50, top = d50;
  double band_d50 = 8.0;
  fs::path dir;

  struct Grain {
    std::int64_t id;
    double x, y, r;
  };
  std::vector<Grain> grains() const {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<Grain> g;
    std::int64_t id = 1;
    for (int j = 0; (0.5 + j * 0.866) * d50 < height - top - 0.5 * d50; ++j)
      for (int i = 0; (i + 0.5 + 0.5 * (j % 2)) * d50 < length; ++i)
        g.push_back({id++, (i + 0.5 + 0.5 * (j % 2) + 0.3 * (u(rng) - 0.5)) * d50,
                     top + (0.5 + j * 0.866 + 0.3 * (u(rng) - 0.5)) * d50, (0.42 + 0.08 * u(rng)) * d50});
    return g;
  }
  /// (ux, uy, rotation) of a grain at height y after the lower boundary moved u (m) left.
  std::array<double, 3> motion(double y, double u) const {
    const double t = band_d50 * d50, z = std::max(y - top, 0.0), lift = u * std::tan(5.0 * std::numbers::pi / 180.0);
    if (z >= t) return {0.0, lift, 0.0};
    return {-u * (1.0 - z / t), lift * z / t, -0.5 * u / t};
  }
  std::string snapshot(double u) const {
    std::ostringstream s;
    s.precision(17);
    s << "id,x,y,radius,rotation,vx,vy,omega\n";
    for (const auto& g : grains()) {
      const auto m = motion(g.y, u);
      s << g.id << ',' << g.x + m[0] << ',' << g.y + m[1] << ',' << g.r << ',' << m[2] << ",0,0,0\n";
    }
    return s.str();
  }
  std::string columns() const {
    std::ostringstream s;
    s.precision(17);
    s << "snapshot_mm,column,id,x0_mm,y0_mm,x_mm,y_mm,ux_mm,uy_mm\n";
    for (const char* label : {"0.50", "1.00", "2.00"}) {
      const double u = std::stod(label) * 1e-3;
      for (int c = 0; c < 16; ++c)
        for (const auto& g : grains()) {
          if (std::abs(g.x - length * (c + 0.5) / 16) > d50) continue;
          const auto m = motion(g.y, u);
          s << label << ',' << c + 1 << ',' << g.id << ',' << 1e3 * g.x << ',' << 1e3 * g.y << ',' << 1e3 * (g.x + m[0])
            << ',' << 1e3 * (g.y + m[1]) << ',' << 1e3 * m[0] << ',' << 1e3 * m[1] << '\n';
        }
    }
    return s.str();
  }
  std::string summary() const {
    std::ostringstream s;
    s.precision(17);
    s << "{\n  \"particles\": " << grains().size()
      << ",\n  \"steps\": 1000,\n  \"peak_stress_ratio\": " << std::tan(std::numbers::pi / 6)
      << ",\n  \"shear_displacement_at_peak_mm\": 1.0,\n  \"residual_stress_ratio\": 0.4,\n  \"d50_m\": " << d50
      << ",\n  \"box\": {\"length_m\": " << length << ", \"height_m\": " << height << ", \"dead_zone_m\": " << dead
      << "},\n  \"surface_top_m\": " << top << ",\n  \"snapshots_mm\": [0.5, 1.0, 2.0]\n}\n";
    return s.str();
  }
  std::string surface() const {
    std::ostringstream s;
    s.precision(17);
    s << "x_m,y_m\n";
    for (int k = 0; k <= 40; ++k) s << dead + k * d50 << ',' << (k % 2 ? top : 0.0) << '\n';
    return s.str();
  }
  void write(const fs::path& to) {
    dir = to;
    fs::create_directories(dir / "snapshots");
    std::ofstream(dir / "summary.json") << summary();
    std::ofstream(dir / "surface.csv") << surface();
    std::ofstream(dir / "columns.csv") << columns();
    std::ofstream(dir / "snapshots" / "start.csv") << snapshot(0.0);
    for (const double u : {0.5, 1.0, 2.0}) {
      char name[32];
      std::snprintf(name, sizeof name, "shear-%.2fmm.csv", u);
      std::ofstream(dir / "snapshots" / name) << snapshot(u * 1e-3);
    }
    std::ofstream(dir / "snapshots" / "final.csv") << snapshot(2e-3);
  }
};
}  // namespace

TEST_CASE("interphase bands on a synthetic run finds the band, its orientation and the theory inputs", "[cli][bands]") {
  const TempDir dir;
  SyntheticRun run;
  run.write(dir.path() / "run");
  const std::string summary_before = slurp(run.dir / "summary.json");
  const auto r = run_main({"bands", run.dir.string(), "--no-plots"});
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Contains("thickness at 2.00 mm"));
  const auto j = nlohmann::json::parse(slurp(run.dir / "bands.json"));
  // The thickness at 2 mm (twice the peak displacement), both ways, within one grid spacing.
  CHECK(j.at("shear_band_thickness_d50").at("snapshot_mm").get<double>() == 2.0);
  CHECK_THAT(j.at("shear_band_thickness_d50").at("profile").get<double>(), Catch::Matchers::WithinAbs(8.0, 1.0));
  CHECK_THAT(j.at("shear_band_thickness_d50").at("strain").get<double>(), Catch::Matchers::WithinAbs(8.0, 1.0));
  // A uniform layer: the mound is the band, S2 horizontal, no rupture band above it.
  CHECK(j.at("mound").at("snapshot_mm").get<double>() == 1.0);
  CHECK_THAT(j.at("mound").at("height_d50").get<double>(), Catch::Matchers::WithinAbs(8.5, 1.5));
  CHECK_THAT(j.at("orientations").at("S2").at("theta_deg").get<double>(), Catch::Matchers::WithinAbs(0.0, 1.0));
  CHECK_FALSE(j.at("orientations").at("rupture_right").at("found").get<bool>());
  // Theory inputs: phi_p = atan(tan 30), the increment 0.5 -> 1 mm dilating at 5 degrees in
  // simple shear, so beta = 45 - psi/2 from -x and Roscoe's band is horizontal.
  const auto& t = j.at("theory");
  CHECK_THAT(t.at("phi_p_deg").get<double>(), Catch::Matchers::WithinAbs(30.0, 1e-9));
  CHECK(t.at("increment_mm") == nlohmann::json::array({0.5, 1.0}));
  for (const char* region : {"lower_half", "right_third"}) {
    INFO(region);
    // Within 1.5 degrees: the grains' rigid rotations (Eq. 3-4) make the grid displacement
    // jump at their boundaries, and on a lattice this regular the rows at the region's edges
    // do not average that out (about 1 degree here; 0.1 on a finer grid or a random packing).
    CHECK_THAT(t.at(region).at("psi_p_deg").get<double>(), Catch::Matchers::WithinAbs(5.0, 1.5));
    CHECK_THAT(t.at(region).at("beta_deg").get<double>(), Catch::Matchers::WithinAbs(42.5, 1.5));
    CHECK_THAT(t.at(region).at("theta_R").get<double>(), Catch::Matchers::WithinAbs(0.0, 1.0));
    CHECK_THAT(t.at(region).at("theta_C").get<double>(),
               Catch::Matchers::WithinAbs(0.5 * (30.0 - t.at(region).at("psi_p_deg").get<double>()), 1e-9));
  }
  CHECK(j.at("snapshots").size() == 3);
  // The tables, the strain grids, and summary.json with its keys in order and the new one.
  const std::string csv = slurp(run.dir / "orientations.csv");
  CHECK(csv.rfind("table,band,region,snapshot_mm,theta_b_deg,phi_p_deg,psi_p_deg,beta_deg,theta_C_deg,theta_R_deg,"
                  "theta_V_deg,theta_A_deg",
                  0) == 0);
  CHECK_THAT(csv, Contains("\n3.2,S2,lower_half,1,") && Contains("\n3.3,S1 right end,right_third,1,"));
  std::istringstream lines(csv);
  for (std::string line; std::getline(lines, line);) CHECK(std::count(line.begin(), line.end(), ',') == 12);
  CHECK_THAT(slurp(run.dir / "orientations.md"), Contains("| S2 |") && Contains("theta_R"));
  for (const char* grid : {"nearest-0.50mm.csv", "osullivan-2.00mm.csv", "nearest-final.csv", "nearest-2.00mm.vti",
                           "increment-0.50-1.00mm.csv"})
    CHECK(fs::exists(run.dir / "strain" / grid));
  CHECK(slurp(run.dir / "strain" / "nearest-1.00mm.csv").rfind("x,y,owner,ux,uy,exx,eyy,exy,gamma_max,e_vol,", 0) == 0);
  const auto s = nlohmann::ordered_json::parse(slurp(run.dir / "summary.json"));
  CHECK_THAT(s.at("shear_band_thickness_d50").get<double>(),
             Catch::Matchers::WithinAbs(j.at("shear_band_thickness_d50").at("profile").get<double>(), 1e-12));
  std::vector<std::string> keys;
  for (const auto& [key, value] : s.items()) keys.push_back(key);
  const auto before = nlohmann::ordered_json::parse(summary_before);
  std::vector<std::string> old_keys;
  for (const auto& [key, value] : before.items()) old_keys.push_back(key);
  old_keys.push_back("shear_band_thickness_d50");
  CHECK(keys == old_keys);
  for (const auto& entry : fs::recursive_directory_iterator(run.dir))
    CHECK_THAT(entry.path().string(), !Contains(".tmp-"));

  // A second run replaces the key rather than adding another; --column and --snapshot choose.
  const auto again = run_main({"bands", run.dir.string(), "--no-plots", "--column", "4", "--snapshot", "1.00"});
  INFO(again.err);
  REQUIRE(again.status == 0);
  const auto j2 = nlohmann::json::parse(slurp(run.dir / "bands.json"));
  CHECK(j2.at("column").get<int>() == 4);
  CHECK(j2.at("shear_band_thickness_d50").at("snapshot_mm").get<double>() == 1.0);
  CHECK_THAT(j2.at("shear_band_thickness_d50").at("profile").get<double>(), Catch::Matchers::WithinAbs(8.0, 1.0));
  CHECK(nlohmann::ordered_json::parse(slurp(run.dir / "summary.json")).size() == before.size() + 1);
}

TEST_CASE("interphase bands with bad input returns 2, names the file and the reason, and writes nothing",
          "[cli][bands]") {
  struct BadBands {
    std::string what;
    std::function<void(const fs::path&)> spoil;
    std::vector<std::string> options, fragments;
  };
  const auto replace_in = [](const fs::path& file, const std::string& from, const std::string& to) {
    std::string text = slurp(file);
    const auto at = text.find(from);
    REQUIRE(at != std::string::npos);
    std::ofstream(file, std::ios::binary) << text.replace(at, from.size(), to);
  };
  const auto c = GENERATE_REF(values<BadBands>({
      {"no run directory", [](const fs::path& d) { fs::remove_all(d); }, {}, {"run: no such directory"}},
      {"no summary",
       [](const fs::path& d) { fs::remove(d / "summary.json"); },
       {},
       {"summary.json: cannot read the run summary: no such file"}},
      {"a summary that is not JSON",
       [](const fs::path& d) { std::ofstream(d / "summary.json") << "{\"d50_m\": 0.0007,"; },
       {},
       {"summary.json: not valid JSON"}},
      {"a summary without d50_m",
       [&](const fs::path& d) { replace_in(d / "summary.json", "\"d50_m\"", "\"d_50\""); },
       {},
       {"summary.json: key d50_m: missing"}},
      {"a summary with a text peak",
       [&](const fs::path& d) {
         replace_in(d / "summary.json", "\"shear_displacement_at_peak_mm\": 1.0",
                    "\"shear_displacement_at_peak_mm\": \"1\"");
       },
       {},
       {"summary.json: key shear_displacement_at_peak_mm: must be a number"}},
      {"no columns.csv",
       [](const fs::path& d) { fs::remove(d / "columns.csv"); },
       {},
       {"columns.csv: cannot read the particle columns: no such file"}},
      {"a malformed columns.csv row",
       [&](const fs::path& d) { replace_in(d / "columns.csv", "\n0.50,1,", "\n0.50,one,"); },
       {},
       {"columns.csv:2: column column: not a number: \"one\""}},
      {"a short columns.csv row",
       [](const fs::path& d) { std::ofstream(d / "columns.csv", std::ios::app) << "2.00,9,1,0\n"; },
       {},
       {"columns.csv:", "expected 9 fields as in the header, got 4"}},
      {"columns.csv without ux_mm",
       [&](const fs::path& d) { replace_in(d / "columns.csv", "ux_mm", "u_mm"); },
       {},
       {"columns.csv:1: column ux_mm: missing from the header"}},
      {"a column that is not there",
       [](const fs::path&) {},
       {"--column", "17"},
       {"columns.csv: no rows for particle column 17 (columns 1 to 16)"}},
      {"no start.csv",
       [](const fs::path& d) { fs::remove(d / "snapshots" / "start.csv"); },
       {},
       {"start.csv: cannot read the snapshot: no such file"}},
      {"a listed snapshot missing",
       [](const fs::path& d) { fs::remove(d / "snapshots" / "shear-1.00mm.csv"); },
       {},
       {"shear-1.00mm.csv: cannot read the snapshot: no such file"}},
      {"a malformed snapshot",
       [&](const fs::path& d) { replace_in(d / "snapshots" / "shear-2.00mm.csv", "\n1,", "\n1,x"); },
       {},
       {"shear-2.00mm.csv:2: column x: not a number"}},
      {"a particle missing from a snapshot",
       [&](const fs::path& d) { replace_in(d / "snapshots" / "shear-0.50mm.csv", "\n1,", "\n100000,"); },
       {},
       {"start.csv:2: column id: particle 1 is missing from", "shear-0.50mm.csv"}},
      {"a malformed surface.csv",
       [&](const fs::path& d) { replace_in(d / "surface.csv", "x_m", "x"); },
       {},
       {"surface.csv:1: column x_m: missing from the header"}},
      {"a bad spacing", [](const fs::path&) {}, {"--spacing", "0"}, {"--spacing: must be a positive number, got 0"}},
      {"a snapshot that is not there",
       [](const fs::path&) {},
       {"--snapshot", "3"},
       {"--snapshot: no snapshot at 3 mm", "0.50, 1.00, 2.00"}},
      {"column 0", [](const fs::path&) {}, {"--column", "0"}, {"--column"}},
  }));
  const TempDir dir;
  SyntheticRun run;
  run.write(dir.path() / "run");
  c.spoil(run.dir);
  const std::string summary = fs::exists(run.dir / "summary.json") ? slurp(run.dir / "summary.json") : "";
  std::vector<std::string> args{"bands", run.dir.string(), "--no-plots"};
  args.insert(args.end(), c.options.begin(), c.options.end());
  const auto r = run_main(args);
  INFO(c.what << "\n  stderr: " << r.err);
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Contains("interphase: error:"));
  for (const auto& fragment : c.fragments) CHECK_THAT(r.err, Contains(fragment));
  CHECK_FALSE(fs::exists(run.dir / "bands.json"));
  CHECK_FALSE(fs::exists(run.dir / "strain"));
  if (!summary.empty()) CHECK(slurp(run.dir / "summary.json") == summary);
}

// ---- interphase sweep ----------------------------------------------------------------------------

#include <cstdlib>

#include "sweep_file.hpp"

namespace {

std::string sweep_error(const TempDir& dir, const std::string& sweep) {
  dir.write("shear.toml", tiny_shear());
  const fs::path file = dir.write("sweep.toml", sweep);
  try {
    (void)interphase::cli::load_sweep(file);
  } catch (const InputError& e) {
    return e.what();
  }
  FAIL("no InputError for:\n" << sweep);
  return {};
}
}  // namespace

TEST_CASE("A sweep file's cases are the product of its varied keys, first key outermost", "[cli][sweep]") {
  const TempDir dir;
  dir.write("shear.toml", tiny_shear());
  const fs::path file = dir.write("group.toml", R"([sweep]
base = "shear.toml"
threads = 2
[sweep.set]
interface_shear.surface.sr_d50 = 0.5
[sweep.vary]
"interface_shear.surface.rt_d50" = [0.5, 2]
[sweep.vary.interface_shear.surface]
seed = { from = 1, to = 3, step = 2 }
[sweep.vary.interface_shear.sample]
seed = [7]
[sweep.vary.interface_shear]
safety = { from = 0.1, to = 0.3, step = 0.1 }
)");
  const auto s = interphase::cli::load_sweep(file);
  CHECK(s.name == "group");  // the file's stem
  CHECK(s.title == "group");
  CHECK(s.threads == 2);
  CHECK(s.base == fs::absolute(dir.path() / "shear.toml").lexically_normal());
  REQUIRE(s.varied == std::vector<std::string>{"interface_shear.surface.rt_d50", "interface_shear.surface.seed",
                                               "interface_shear.sample.seed", "interface_shear.safety"});
  REQUIRE(s.cases.size() == 12);
  // Two last components are both "seed": those keys are named in full.
  CHECK(s.cases[0].name == "rt_d50=0.5,interface_shear.surface.seed=1,interface_shear.sample.seed=7,safety=0.1");
  CHECK(s.cases[2].values ==
        std::vector<std::string>{"0.5", "1", "7", "0.3"});  // 0.1 + 2 x 0.1, tidied; integers stay integers
  CHECK(s.cases[3].values == std::vector<std::string>{"0.5", "3", "7", "0.1"});
  CHECK(s.cases[6].values == std::vector<std::string>{"2", "1", "7", "0.1"});  // the file's integer 2 stays one
  CHECK(s.cases[11].overrides ==
        std::vector<std::string>{"interface_shear.surface.sr_d50=0.5", "interface_shear.surface.rt_d50=2",
                                 "interface_shear.surface.seed=3", "interface_shear.sample.seed=7",
                                 "interface_shear.safety=0.3"});
  // The record in sweep.json reads back to the same sweep.
  const auto back = interphase::cli::sweep_from_json(interphase::cli::sweep_json(s), "sweep.json");
  CHECK(back.cases.size() == s.cases.size());
  CHECK(back.cases[5].overrides == s.cases[5].overrides);
  CHECK(back.varied == s.varied);
}

TEST_CASE("A sweep with no varied key has one case; a string value is named by its file stem", "[cli][sweep]") {
  const TempDir dir;
  dir.write("shear.toml", tiny_shear());
  dir.write("a.csv", "x,y\n0,0\n0.001,0.0005\n0.002,0\n");
  dir.write("b.csv", "x,y\n0,0\n0.001,0.0002\n0.002,0\n");
  const auto one = interphase::cli::load_sweep(dir.write("one.toml", "[sweep]\nbase = \"shear.toml\"\n"));
  REQUIRE(one.cases.size() == 1);
  CHECK(one.cases[0].name == "base");
  const auto profiles = interphase::cli::load_sweep(dir.write("profiles.toml", R"([sweep]
base = "shear.toml"
[sweep.set]
interface_shear.surface.kind = "measured"
[sweep.vary]
interface_shear.surface.profile = ["a.csv", "b.csv"]
)"));
  REQUIRE(profiles.cases.size() == 2);
  CHECK(profiles.cases[1].name == "profile=b");
  CHECK(profiles.cases[1].values[0] == "\"b.csv\"");
}

TEST_CASE("Each kind of bad sweep file is an InputError naming the file, line, key or case and the reason",
          "[cli][sweep][input]") {
  struct Bad {
    std::string what, sweep;
    std::vector<std::string> fragments;
  };
  const std::string head = "[sweep]\nbase = \"shear.toml\"\n";
  const auto c = GENERATE_REF(values<Bad>({
      {"no [sweep] table", "[vary]\nx = [1]\n", {"sweep.toml:1: vary: unknown table", "known top-level tables: sweep"}},
      {"no sweep table at all", "", {"sweep.toml: sweep: missing table [sweep]"}},
      {"a typo in [sweep]",
       head + "thread = 2\n",
       {"sweep.toml:3: sweep.thread: unknown key; did you mean \"threads\"?"}},
      {"no base", "[sweep]\nname = \"x\"\n", {"sweep.toml", "sweep.base: missing required key"}},
      {"a base that is not there",
       "[sweep]\nbase = \"nope.toml\"\n",
       {"case base", "nope.toml: cannot read the scene file: no such file"}},
      {"zero threads", head + "threads = 0\n", {"sweep.toml:3: sweep.threads: must be in [1, 4096], got 0"}},
      {"an empty list",
       head + "[sweep.vary]\n\"interface_shear.surface.rt_d50\" = []\n",
       {"sweep.toml:4: sweep.vary.interface_shear.surface.rt_d50: an empty list gives no cases"}},
      {"a single value to vary",
       head + "[sweep.vary]\n\"interface_shear.height\" = 0.01\n",
       {"sweep.toml:4: sweep.vary.interface_shear.height: expected a list of values or a range",
        "belongs in [sweep.set]"}},
      {"a list the scene rejects in [sweep.set]",
       head + "[sweep.set]\n\"interface_shear.height\" = [0.01]\n",
       {"case base", "interface_shear.height: expected a number, got array of 1 element"}},
      {"a table in a list",
       head + "[sweep.vary]\n\"interface_shear.height\" = [{a = 1}]\n",
       {"sweep.toml:4: sweep.vary.interface_shear.height[0]: expected a number, string, boolean or an array of them, "
        "got table"}},
      {"a range going down",
       head + "[sweep.vary]\n\"interface_shear.height\" = {from = 0.02, to = 0.01, step = 0.005}\n",
       {"sweep.toml:4: sweep.vary.interface_shear.height.to: must be >= from (0.02), got 0.01"}},
      {"a range with step and count",
       head + "[sweep.vary]\n\"interface_shear.height\" = {from = 0.01, to = 0.02, step = 0.005, count = 2}\n",
       {"sweep.vary.interface_shear.height.count: give either step or count, not both or neither"}},
      {"a range with a typo",
       head + "[sweep.vary]\n\"interface_shear.height\" = {from = 0.01, to = 0.02, stp = 0.005}\n",
       {"sweep.vary.interface_shear.height.stp: unknown key; did you mean \"step\"?"}},
      {"a key in both tables",
       head +
           "[sweep.set]\n\"interface_shear.height\" = 0.01\n[sweep.vary]\n\"interface_shear.height\" = [0.01, 0.02]\n",
       {"sweep.toml:6: sweep.vary.interface_shear.height: is also given in [sweep.set]"}},
      {"a value the scene rejects",
       head + "[sweep.vary]\n\"interface_shear.height\" = [0.01, -0.02]\n",
       {"sweep.toml:3: case height=-0.02: ",
        "shear.toml (--set interface_shear.height): interface_shear.height: must be positive, got -0.02"}},
      {"a key the scene does not know",
       head + "[sweep.vary]\n\"interface_shear.heigth\" = [0.01]\n",
       {"case heigth=0.01", "interface_shear.heigth: unknown key"}},
      {"two cases of one name",
       head + "[sweep.vary]\n\"interface_shear.surface.kind\" = [\"regular\", \"regular\"]\n",
       {"sweep.toml:3: sweep.vary: two cases would share the directory name \"kind=regular\""}},
      {"a TOML syntax error", head + "[sweep.vary\n", {"sweep.toml:3:", "TOML syntax error"}},
  }));
  const TempDir dir;
  const std::string message = sweep_error(dir, c.sweep);
  INFO(c.what << "\n  message: " << message);
  for (const auto& f : c.fragments) CHECK_THAT(message, Contains(f));
}

TEST_CASE("interphase sweep refuses bad options and a base scene that is not an interface shear test, writing nothing",
          "[cli][sweep][input]") {
  const TempDir dir;
  dir.write("shear.toml", tiny_shear());
  const fs::path file = dir.write(
      "sweep.toml", "[sweep]\nbase = \"shear.toml\"\n[sweep.vary]\n\"interface_shear.height\" = [0.008, 0.01]\n");
  const fs::path out = dir.path() / "out";
  for (const auto& [args, fragment] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"--case", "2"}, "--case: 2 is out of range: " + file.string() + " has 2 cases (0 to 1)"},
           {{"--stop-at", "-1"}, "--stop-at: must be a positive number, got -1"},
           {{"--jobs", "0"}, "--jobs"},
           {{"--emit", "pbs"}, "--emit"}}) {
    std::vector<std::string> argv{"sweep", file.string(), "--out", out.string()};
    argv.insert(argv.end(), args.begin(), args.end());
    const auto r = run_main(argv);
    INFO(r.err);
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Contains(fragment));
    CHECK_FALSE(fs::exists(out));
  }
  dir.write("generic.toml", base);
  const fs::path generic = dir.write("generic-sweep.toml", "[sweep]\nbase = \"generic.toml\"\n");
  const auto r = run_main({"sweep", generic.string(), "--out", out.string()});
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Contains("not an interface shear scene"));
  const auto none = run_main({"sweep", "--collect", out.string()});
  CHECK(none.status == 2);
  CHECK_THAT(none.err, Contains("sweep.json: no such file"));
}

TEST_CASE(
    "interphase sweep runs its cases two at a time, skips finished ones, resumes stopped ones and emits a Slurm array",
    "[cli][sweep][slow]") {
  ::setenv("INTERPHASE_PROGRAM", INTERPHASE_PROGRAM_PATH, 1);  // the cases run the real program, not this test
  const TempDir dir;
  dir.write("shear.toml", tiny_shear());
  const fs::path file = dir.write("sweep.toml", R"([sweep]
title = "asperity height"
base = "shear.toml"
[sweep.vary]
"interface_shear.surface.rt_d50" = [0.5, 1.0]
)");
  const fs::path out = dir.path() / "out";
  const auto first = run_main({"sweep", file.string(), "--out", out.string(), "--jobs", "2", "--no-progress"});
  INFO(first.out << first.err);
  REQUIRE(first.status == 0);
  CHECK_THAT(first.out, Contains("2 cases in") && Contains("0 already finished, 2 to run, 2 at a time"));
  for (const char* name : {"rt_d50=0.5", "rt_d50=1"}) {
    const fs::path c = out / "cases" / name;
    CHECK(fs::exists(c / "summary.json"));
    CHECK(fs::exists(c / "bands.json"));
    CHECK_THAT(slurp(c / "status.json"), Contains("\"stage\":\"finished\""));
    CHECK_THAT(slurp(c / "run.log"), Contains("==== interphase sweep: case"));
  }
  const std::string summary = slurp(out / "summary.csv");
  CHECK(summary.rfind("case,interface_shear.surface.rt_d50,status,wall_seconds,particles,porosity,rt_d50,r_max_d50,rn,"
                      "first_peak_stress_ratio",
                      0) == 0);
  CHECK_THAT(summary, Contains("\nrt_d50=0.5,0.5,finished,") && Contains("\nrt_d50=1,1.0,finished,"));
  CHECK(std::count(summary.begin(), summary.end(), '\n') == 3);
  for (const char* fig : {"sweep_peak.png", "sweep_thickness.png"}) CHECK(fs::exists(out / "figures" / fig));

  // Again: nothing to do.
  const auto again = run_main({"sweep", file.string(), "--out", out.string(), "--no-progress", "--no-figures"});
  CHECK(again.status == 0);
  CHECK_THAT(again.out, Contains("2 already finished, 0 to run"));

  // Stopped at 0.1 mm, then continued from the checkpoints.
  const fs::path split = dir.path() / "split";
  const auto stopped = run_main({"sweep", file.string(), "--out", split.string(), "--jobs", "2", "--no-progress",
                                 "--no-figures", "--stop-at", "0.1"});
  INFO(stopped.out << stopped.err);
  REQUIRE(stopped.status == 0);
  CHECK_THAT(slurp(split / "summary.csv"), Contains(",stopped at 0.10 mm,"));
  const auto rest =
      run_main({"sweep", file.string(), "--out", split.string(), "--jobs", "2", "--no-progress", "--no-figures"});
  INFO(rest.out << rest.err);
  REQUIRE(rest.status == 0);
  CHECK_THAT(slurp(split / "cases" / "rt_d50=1" / "summary.json"), Contains("\"resumed\": true"));
  CHECK(slurp(split / "cases" / "rt_d50=1" / "series.csv") == slurp(out / "cases" / "rt_d50=1" / "series.csv"));

  // An edited sweep into the same directory is refused before anything runs.
  const fs::path edited = dir.write("edited.toml", slurp(file) + "[sweep.set]\n\"interface_shear.safety\" = 0.3\n");
  const auto refused = run_main({"sweep", edited.string(), "--out", out.string(), "--no-progress"});
  CHECK(refused.status == 2);
  CHECK_THAT(refused.err, Contains("the case directory holds a run of other settings"));

  // The Slurm job array: one task per case, each running `sweep --case $SLURM_ARRAY_TASK_ID`.
  const auto emitted = run_main({"sweep", file.string(), "--out", out.string(), "--emit", "slurm"});
  REQUIRE(emitted.status == 0);
  const std::string script = slurp(out / "slurm" / "sweep.sbatch");
  CHECK_THAT(script, Contains("#SBATCH --array=0-1\n") && Contains("--case \"$SLURM_ARRAY_TASK_ID\""));
  CHECK(slurp(out / "slurm" / "cases.csv") == "task,case\n0,rt_d50=0.5\n1,rt_d50=1\n");
  const auto one = run_main({"sweep", file.string(), "--out", out.string(), "--case", "1", "--no-progress"});
  CHECK(one.status == 0);
  CHECK_THAT(one.out, Contains("1 already finished, 0 to run"));
  const auto collected = run_main({"sweep", "--collect", out.string(), "--no-figures"});
  CHECK(collected.status == 0);
  CHECK(slurp(out / "summary.csv") == summary);

  // The report over every sweep below a directory: the findings with this sweep's cases where
  // it can (the orientations), and the command that runs each missing group.
  const auto report = run_main({"sweep", "--report", dir.path().string()});
  INFO(report.out << report.err);
  REQUIRE(report.status == 0);
  const std::string md = slurp(dir.path() / "REPRODUCTION.md");
  CHECK_THAT(md, Contains("| `sweep` | 2 of 2 |"));
  CHECK_THAT(md, Contains("Not run: `interphase sweep tools/scenes/sweeps/group-1.toml"));
  CHECK_THAT(
      md, Contains("## 5. Roscoe's solution predicts the S2 orientation best") && Contains("| sweep | rt_d50=0.5 |"));
  const fs::path empty = dir.path() / "empty";
  fs::create_directories(empty);
  const auto nothing = run_main({"sweep", "--report", empty.string()});
  CHECK(nothing.status == 2);
  CHECK_THAT(nothing.err, Contains("holds no sweep"));
}

// ---- stiff and soft grains ------------------------------------------------------------------------

#include "interphase/core/io/snapshot_reader.hpp"
#include "interphase/kernels/viscous_damping.hpp"

namespace {
/// The largest value of a column of series.csv (after the header), and its last value.
std::pair<double, double> column_extremes(const std::string& csv, const std::string& name) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  std::size_t col = 0;
  {
    std::istringstream h(line);
    std::string f;
    for (std::size_t i = 0; std::getline(h, f, ','); ++i)
      if (f == name) col = i;
  }
  double largest = 0.0, last = 0.0;
  while (std::getline(in, line)) {
    std::istringstream r(line);
    std::string f;
    for (std::size_t i = 0; std::getline(r, f, ','); ++i)
      if (i == col) last = std::stod(f);
    largest = std::max(largest, last);
  }
  return {largest, last};
}
}  // namespace

TEST_CASE(
    "From G = 1e6 to 1e12 Pa with dt = auto, impacts return the damping ratio's restitution and a settling packing "
    "stays stable",
    "[cli][stability][slow]") {
  const double zeta = 0.3;
  const double expected = interphase::restitution_for_damping_ratio(zeta);
  std::vector<double> restitutions;
  for (const double g : {1e6, 1e8, 1e10, 1e12}) {
    INFO("G = " << g);
    const TempDir dir;
    std::ostringstream m;
    m << "[[materials]]\nname = \"grain\"\ndensity = 2650.0\nshear_modulus = " << g
      << "\npoisson = 0.3\n\n[[friction]]\npair = [\"grain\", \"grain\"]\nsliding = 0.5\n";
    const std::string material = m.str();
    // Two grains head-on at 1 m/s: the automatic step must resolve the impact at every stiffness.
    std::ostringstream model;
    model << "[model]\ndamping_normal = " << zeta << "\n\n" << material;
    const fs::path impact = dir.write("impact.toml", model.str() + R"(
[[particles]]
id = 1
x = -0.00051
y = 0.0
radius = 0.0005
vx = 0.5
material = "grain"

[[particles]]
id = 2
x = 0.00051
y = 0.0
radius = 0.0005
vx = -0.5
material = "grain"

[time]
duration = 0.002

[output]
every = 100
)");
    const fs::path out = dir.path() / "impact";
    const auto r = run_main({"run", impact.string(), "--out", out.string(), "--no-progress"});
    INFO(r.err);
    REQUIRE(r.status == 0);
    const auto final = interphase::io::read_snapshot(out / "snapshots" / "final.csv").snapshot;
    REQUIRE(final.vx.size() == 2);
    const std::size_t left = final.id[0] == 1 ? 0 : 1;
    // At the automatic step (about ten steps per contact) the restitution comes back 3.6 % low
    // at every stiffness; at t_c / 2000 it is within 1 % (test_contact.cpp).
    const double e = final.vx[1 - left] - final.vx[left];
    CHECK_THAT(e, Catch::Matchers::WithinRel(expected, 0.05));
    restitutions.push_back(e);
    const std::string series = slurp(out / "series.csv");
    CHECK(column_extremes(series, "max_overlap_ratio").first < 0.2);

    // Thirty grains dropped into a box: no energy growth, small overlaps, settled at the end.
    std::ostringstream particles;
    particles << "id,x,y,radius,material\n";
    for (int k = 0; k < 30; ++k)
      particles << k + 1 << ',' << 0.0015 + 0.0015 * (k % 6) + 0.0002 * (k / 6 % 2) << ',' << 0.001 + 0.0012 * (k / 6)
                << ',' << 0.0004 + 0.00005 * (k % 3) << ",grain\n";
    dir.write("grains.csv", particles.str());
    std::ostringstream gravity;
    gravity << "[model]\ndamping_normal = 0.3\ndamping_tangential = 0.3\ngravity = [0.0, -9.81]\n\n" << material;
    const fs::path settle = dir.write("settle.toml", gravity.str() + R"(
[particles_file]
path = "grains.csv"

[[walls]]
points = [[0.0, 0.012], [0.0, 0.0], [0.011, 0.0], [0.011, 0.012]]
material = "grain"

[time]
duration = 0.08

[output]
every = 200
)");
    const fs::path settled = dir.path() / "settle";
    const auto s = run_main({"run", settle.string(), "--out", settled.string(), "--no-progress", "--threads", "1"});
    INFO(s.err);
    REQUIRE(s.status == 0);
    const std::string rows = slurp(settled / "series.csv");
    const auto [kinetic_max, kinetic_end] = column_extremes(rows, "kinetic_energy_j");
    CHECK(kinetic_end < 0.05 * kinetic_max);
    CHECK(column_extremes(rows, "max_overlap_ratio").first < 0.1);
  }
  // The same restitution over six decades of stiffness: the automatic step scales with it.
  const auto [lo, hi] = std::minmax_element(restitutions.begin(), restitutions.end());
  CHECK(*hi - *lo < 0.01 * expected);
}

TEST_CASE(
    "A time step above the critical one stops the run within a few hundred steps with exit 3, the reason and the last "
    "good state",
    "[cli][stability]") {
  const TempDir dir;
  // Sixty quartz grains stacked in touch on a floor, settling under their weight.
  std::ostringstream particles;
  particles << "id,x,y,radius,material\n";
  for (int k = 0; k < 60; ++k)
    particles << k + 1 << ',' << 0.0005 + 0.001 * (k % 10) << ',' << 0.0005 + 0.001 * (k / 10) << ",0.0005,sand\n";
  dir.write("grains.csv", particles.str());
  const std::string scene = head + "[particles_file]\npath = \"grains.csv\"\n\n" + R"([[walls]]
points = [[-0.0001, 0.02], [-0.0001, 0.0], [0.0101, 0.0], [0.0101, 0.02]]
material = "steel"

[time]
steps = 2000
)";
  const fs::path file = dir.write("scene.toml", scene);
  const fs::path probe = dir.path() / "probe";
  REQUIRE(run_main({"run", file.string(), "--out", probe.string(), "--no-progress", "--set", "time.steps=1"}).status ==
          0);
  const double planned =
      nlohmann::json::parse(slurp(probe / "summary.json")).at("dt_critical_at_working_force_s").get<double>();
  REQUIRE(planned > 0.0);
  auto set_dt = [](double dt) {
    std::ostringstream set;
    set << std::setprecision(17) << "time.dt=" << dt;
    return set.str();
  };
  // Below the step planned for the working force the run finishes; the critical step of the
  // contacts it actually has (lighter than planned) is the limit the unstable runs exceed.
  const fs::path stable = dir.path() / "stable";
  const auto ok =
      run_main({"run", file.string(), "--out", stable.string(), "--no-progress", "--set", set_dt(0.5 * planned)});
  INFO(ok.err);
  REQUIRE(ok.status == 0);
  CHECK(column_extremes(slurp(stable / "series.csv"), "max_overlap_ratio").first < 0.05);
  const double critical =
      nlohmann::json::parse(slurp(stable / "summary.json")).at("dt_critical_smallest_observed_s").get<double>();
  REQUIRE(critical > planned);

  const double factor = GENERATE(1.5, 3.0, 10.0);
  const fs::path out = dir.path() / "unstable";
  const auto r =
      run_main({"run", file.string(), "--out", out.string(), "--no-progress", "--set", set_dt(factor * critical)});
  INFO("dt = " << factor << " x the critical step; " << r.err);
  REQUIRE(r.status == 3);
  CHECK_THAT(r.err,
             Contains("particle") && Contains("critical step") && Contains("time.dt") && Contains("last-good.csv"));
  // "step N: ..." names the step of the check that failed; the one before passed.
  const auto at = r.err.find("error: step ");
  REQUIRE(at != std::string::npos);
  const long failed_at = std::stol(r.err.substr(at + 12));
  WARN("dt = " << factor << " x critical: stopped at step " << failed_at);
  CHECK(failed_at <= 200);
  const auto good = interphase::io::read_snapshot(out / "snapshots" / "last-good.csv").snapshot;
  REQUIRE(good.x.size() == 60);
  for (std::size_t k = 0; k < good.x.size(); ++k) CHECK((std::isfinite(good.x[k]) && std::isfinite(good.vx[k])));
  CHECK(fs::exists(out / "series.csv"));
  CHECK_FALSE(fs::exists(out / "summary.json"));
}

TEST_CASE("Degenerate but legal scenes run and give the analytic answer: one particle, zero gravity, zero friction",
          "[cli][run][stability]") {
  const TempDir dir;
  const std::string material = R"([[materials]]
name = "sand"
density = 2650.0
shear_modulus = 29.0e9
poisson = 0.3
)";
  auto final_state = [&](const std::string& name, const std::string& scene) {
    const fs::path file = dir.write(name + ".toml", scene);
    const fs::path out = dir.path() / name;
    const auto r = run_main({"run", file.string(), "--out", out.string(), "--no-progress"});
    INFO(name << ": " << r.err);
    REQUIRE(r.status == 0);
    const auto summary = nlohmann::json::parse(slurp(out / "summary.json"));
    CHECK(std::isfinite(summary.at("final_kinetic_energy_j").get<double>()));
    return std::pair{summary, interphase::io::read_snapshot(out / "snapshots" / "final.csv").snapshot};
  };

  SECTION("one particle, no walls, no [[friction]]: a free fall, exact for velocity Verlet") {
    const auto [summary, s] = final_state("one", "[model]\ngravity = [0.0, -9.81]\n\n" + material + R"(
[[particles]]
id = 7
x = 0.0
y = 0.0
radius = 0.0005
vx = 0.01
material = "sand"

[time]
duration = 0.01
)");
    CHECK(summary.at("particles").get<int>() == 1);
    const double t = summary.at("simulated_time_s").get<double>();
    REQUIRE(s.id.size() == 1);
    CHECK_THAT(s.vy[0], Catch::Matchers::WithinRel(-9.81 * t, 1e-9));
    CHECK_THAT(s.y[0], Catch::Matchers::WithinRel(-0.5 * 9.81 * t * t, 1e-9));
    CHECK_THAT(s.x[0], Catch::Matchers::WithinRel(0.01 * t, 1e-9));
  }
  SECTION("zero gravity: two undamped grains collide, momentum and energy come back") {
    const auto [summary, s] = final_state("space", material + R"(
[[friction]]
pair = ["sand", "sand"]
sliding = 0.5

[[particles]]
id = 1
x = -0.0006
y = 0.0
radius = 0.0005
vx = 0.2
material = "sand"

[[particles]]
id = 2
x = 0.0006
y = 0.0001
radius = 0.0005
vx = -0.2
material = "sand"

[time]
duration = 0.005
)");
    REQUIRE(s.id.size() == 2);
    CHECK(std::abs(s.vx[0] + s.vx[1]) < 1e-12);  // equal masses: the momentum stays zero
    CHECK(std::abs(s.vy[0] + s.vy[1]) < 1e-12);
    const double speed2 = s.vx[0] * s.vx[0] + s.vy[0] * s.vy[0] + s.vx[1] * s.vx[1] + s.vy[1] * s.vy[1];
    // Off-centre: some energy goes into spin and sliding friction takes a little; most returns.
    CHECK(speed2 < 2 * 0.2 * 0.2 * (1 + 1e-6));
    CHECK(speed2 > 0.8 * 2 * 0.2 * 0.2);
    CHECK(s.vx[0] < 0.0);  // they rebounded
  }
  SECTION("zero friction: a grain sliding on a floor keeps its speed and never spins") {
    const auto [summary, s] =
        final_state("slide", "[model]\ngravity = [0.0, -9.81]\ndamping_normal = 0.5\n\n" + material + R"(
[[friction]]
pair = ["sand", "sand"]
sliding = 0.0

[[particles]]
id = 1
x = 0.0
y = 0.0005
radius = 0.0005
vx = 0.05
omega = 0.0
material = "sand"

[[walls]]
points = [[-0.01, 0.0], [0.01, 0.0]]
material = "sand"

[time]
duration = 0.02
)");
    REQUIRE(s.id.size() == 1);
    CHECK_THAT(s.vx[0], Catch::Matchers::WithinRel(0.05, 1e-12));
    CHECK(s.omega[0] == 0.0);
    CHECK(std::abs(s.y[0] - 0.0005) < 1e-6);  // resting on the floor, up to its Hertz overlap
  }
}

TEST_CASE("The interface shear test runs in the mixed precision policy and says so", "[cli][run][slow]") {
  const TempDir dir;
  const fs::path file = dir.write("shear.toml", tiny_shear());
  const fs::path out = dir.path() / "mixed";
  const auto r = run_main({"run", file.string(), "--out", out.string(), "--no-progress", "--no-figures", "--set",
                           "interface_shear.precision=\"mixed\""});
  INFO(r.err);
  REQUIRE(r.status == 0);
  const auto j = nlohmann::json::parse(slurp(out / "summary.json"));
  CHECK(j.at("precision").get<std::string>() == "mixed");
  // A different rounding is a different trajectory of a chaotic system: the same physics, not
  // the same numbers (the tiny box's peaks differ by a few hundredths).
  const double peak = j.at("peak_stress_ratio").get<double>();
  CHECK(peak > 0.2);
  CHECK(peak < 0.8);
}

// ---- The scene-key reference (docs/reference/scene-keys.md) ----------------------------------

#include <toml++/toml.h>  // here rather than at the top: this section is appended to a shared file

#include <map>
#include <set>

#include "scene_reference.hpp"
#include "sweep_file.hpp"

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

[interface_shear.surface]
kind = "irregular"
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
