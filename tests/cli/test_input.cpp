// Reading scene files (load_scene) and the exit statuses of bad input, in-process.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "interphase/core/error.hpp"
#include "interphase/core/scene/scene_spec.hpp"
#include "interphase/core/version.hpp"
#include "scene_loader.hpp"

using interphase::InputError;
using interphase::cli::load_scene;
namespace scene = interphase::scene;

#include "cli_support.hpp"

using namespace interphase::cli_testing;

namespace {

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
      {"interface_shear with one frame",
       "[interface_shear]\nframes = 1\n",
       "",
       {},
       {"scene.toml:2: interface_shear.frames: must be 0 (no animation) or at least 2"}},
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
