// The key reference; see scene_reference.hpp. The tables below follow the order in which
// scene_loader.cpp and sweep_file.cpp read the keys; the test checks that they list exactly
// the keys those accept and the defaults they give.
#include "scene_reference.hpp"

#include <cstdint>
#include <optional>
#include <string_view>
#include <utility>

#include "scene_loader.hpp"
#include "toml_schema.hpp"

namespace interphase::cli {
namespace {

/// A default as the catalogue shows it: a TOML value, or words.
struct Default {
  std::string text;
  bool literal = true;
};

/// A float as TOML writes it: the shortest text that reads back the same, "1e5" rather than "1e+05".
std::string number_text(double v) {
  std::string s = schema::fmt(v);
  const std::size_t e = s.find('e');
  if (e == std::string::npos) return s.find('.') == std::string::npos ? s + ".0" : s;
  std::size_t digits = e + 1;
  if (s[digits] == '+') s.erase(digits, 1);
  if (s[digits] == '-') ++digits;
  while (digits + 1 < s.size() && s[digits] == '0') s.erase(digits, 1);
  return s;
}

Default number(double v) { return {number_text(v)}; }
Default integer(std::int64_t v) { return {std::to_string(v)}; }
Default boolean(bool v) { return {v ? "true" : "false"}; }
Default string(std::string_view s) { return {schema::toml_basic_string(s)}; }
Default vec2(const std::array<double, 2>& v) {
  return {std::string("[") + number_text(v[0]) + ", " + number_text(v[1]) + "]"};
}
Default numbers(const std::vector<double>& v) {
  std::string s;
  for (const double x : v) s += (s.empty() ? "" : ", ") + number_text(x);
  return {"[" + s + "]"};
}
Default strings(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + schema::toml_basic_string(x);
  return {"[" + s + "]"};
}
/// An "auto" key: absent (or "auto") is std::nullopt.
Default auto_or(const std::optional<double>& v) { return v ? number(*v) : string("auto"); }
Default words(std::string s) { return {std::move(s), false}; }
const Default required = words("required");

KeyDoc key(std::string name, std::string type, Default d, std::string unit, std::string allowed, std::string meaning) {
  return {std::move(name), std::move(type),    std::move(d.text), d.literal,
          std::move(unit), std::move(allowed), std::move(meaning)};
}

/// The choices of a choice key, from the loader: `"none"`, `"epsd"`.
std::string one_of(const std::string& path) {
  const auto choices = scene_choices();
  std::string out;
  for (const auto name : choices.at(path)) out += std::string(out.empty() ? "`" : ", `") + schema::quote(name) + "`";
  return out;
}

const std::string number_t = "number", integer_t = "integer", string_t = "string", boolean_t = "boolean",
                  vec2_t = "array of 2 numbers [x, y]", auto_t = "\"auto\" or number", table_t = "table";
const std::string positive = "> 0", non_negative = ">= 0", unit_half_open = "(0, 1]", unit_open = "(0, 1)",
                  poisson = "(-1, 0.5)", any = "any";

std::vector<TableDoc> generic_tables(const scene::SceneSpec& g) {
  const scene::ModelSpec& m = g.model;
  const scene::FrictionSpec f = g.friction.empty() ? scene::FrictionSpec{} : g.friction.front();
  const scene::ParticleSpec p = g.particles.empty() ? scene::ParticleSpec{} : g.particles.front();
  const scene::WallSpec w = g.walls.empty() ? scene::WallSpec{} : g.walls.front();
  const scene::TimeSpec& t = g.time;
  return {
      {"model",
       false,
       "The contact model and the body forces.",
       {key("rolling", string_t, string(choice_name(m.rolling)), "-", one_of("model.rolling"),
            "Rolling resistance: `\"epsd\"` switches on the elastic-plastic spring-dashpot rolling model, which a "
            "nonzero "
            "`friction[i].rolling` needs."),
        key("damping_normal", number_t, number(m.damping_normal), "-", non_negative,
            "Critical damping ratio of the normal contact dashpot."),
        key("damping_tangential", number_t, number(m.damping_tangential), "-", non_negative,
            "Critical damping ratio of the tangential (and rolling) dashpots."),
        key("restitution", number_t, m.restitution ? number(*m.restitution) : words("unset"), "-", unit_half_open,
            "Coefficient of restitution; when given, both damping ratios are derived from it (Hertz contact), and "
            "`damping_normal` and `damping_tangential` must be left at 0."),
        key("gravity", vec2_t, vec2(m.gravity), "m/s^2", any, "Gravitational acceleration."),
        key("thickness", number_t, number(m.thickness), "m", non_negative,
            "Out-of-plane thickness for stresses, 0 = one mean diameter: recorded in summary.json "
            "(`out_of_plane_thickness_m`, as given); the run itself computes no stress from it."),
        key("mass", string_t, string(choice_name(m.mass)), "-", one_of("model.mass"),
            "Particle mass and inertia: `\"sphere\"`, m = 4/3 pi r^3 rho (3D grains moving in a plane); `\"disk\"`, "
            "m = pi r^2 rho, a disk 1 m thick.")}},
      {"materials",
       true,
       "One entry per material; particles and walls name them.",
       {key("name", string_t, required, "-", "not empty, unique",
            "The name particles, walls and `[[friction]]` pairs use."),
        key("density", number_t, required, "kg/m^3", positive, "Density."),
        key("shear_modulus", number_t, required, "Pa", positive, "Shear modulus G of the Hertz-Mindlin contact."),
        key("poisson", number_t, required, "-", poisson, "Poisson's ratio.")}},
      {"friction",
       true,
       "The friction of one unordered pair of materials. Every pair that can meet (particles of the two materials, or "
       "particles and a wall) needs an entry, and a pair may have only one.",
       {key("pair", "array of 2 strings", required, "-", "names of `[[materials]]`",
            "The two materials, in either order."),
        key("sliding", number_t, required, "-", non_negative, "Coulomb sliding friction coefficient mu."),
        key("rolling", number_t, number(f.rolling), "-", non_negative,
            "Rolling friction mu_r (limit moment mu_r R* F_n); above 0 it needs `model.rolling = \"epsd\"`.")}},
      {"particles",
       true,
       "One entry per particle, given in the scene; or all of them in `[particles_file]`, not both.",
       {key("id", integer_t, required, "-", "unique", "The particle's identifier in the outputs."),
        key("x", number_t, required, "m", any, "Initial x of the centre."),
        key("y", number_t, required, "m", any, "Initial y of the centre."),
        key("radius", number_t, required, "m", positive, "Radius."),
        key("vx", number_t, number(p.vx), "m/s", any, "Initial x velocity."),
        key("vy", number_t, number(p.vy), "m/s", any, "Initial y velocity."),
        key("omega", number_t, number(p.omega), "rad/s", any, "Initial angular velocity (counter-clockwise)."),
        key("material", string_t, required, "-", "a name of `[[materials]]`", "The particle's material.")}},
      {"particles_file",
       false,
       "The particles from a CSV file instead of `[[particles]]` (not both).",
       {key("path", string_t, required, "-", "not empty",
            "The CSV file, relative to the scene file: a header row naming the columns `id,x,y,radius,material` and "
            "optionally `vx,vy,omega`, in any order, then one row per particle with the units of `[[particles]]`.")}},
      {"walls",
       true,
       "One entry per rigid wall: a polyline moving at a constant velocity.",
       {key("name", string_t, words("`\"wall-N\"`, N its index"), "-", "not empty, unique",
            "The wall's name in the outputs."),
        key("points", "array of [x, y]", required, "m", "at least 2 points, no two in a row equal",
            "The polyline's vertices, in order."),
        key("material", string_t, required, "-", "a name of `[[materials]]`", "The wall's material."),
        key("velocity", vec2_t, vec2(w.velocity), "m/s", any, "The wall's constant velocity.")}},
      {"time",
       false,
       "The time step and the length of the run; the table is required.",
       {key("dt", auto_t, auto_or(t.dt), "s", positive,
            "The time step; `\"auto\"`: `safety` times the critical step at the working force."),
        key("safety", number_t, number(t.safety), "-", unit_half_open,
            "Fraction of the critical step that `dt = \"auto\"` takes; the run also warns when the contacts turn out "
            "stiffer than this allows."),
        key("duration", number_t, words("required: this or `steps`"), "s", positive,
            "Simulated time; give exactly one of `duration` and `steps`."),
        key("steps", integer_t, words("required: this or `duration`"), "-", ">= 1", "Number of time steps."),
        key("working_force", number_t, t.working_force ? number(*t.working_force) : words("estimated"), "N", positive,
            "Largest contact force expected, which sets the contact stiffness of the critical step; absent: estimated "
            "from gravity and the fastest particle or wall.")}},
      {"neighbours",
       false,
       "The neighbour list.",
       {key("skin", auto_t, auto_or(g.neighbours.skin), "m", positive,
            "Pairs closer than r_i + r_j + skin are listed; `\"auto\"`: 0.2 mean diameters."),
        key("reorder_every", integer_t, integer(g.neighbours.reorder_every), "-", "[0, 2147483647]",
            "Neighbour-list rebuilds between reorderings of the particles by cell; 0 = never.")}},
      {"output",
       false,
       "What the run writes (docs/reference/outputs.md).",
       {key("every", integer_t, integer(g.output.every), "steps", ">= 1",
            "Steps between rows of trajectory.csv and series.csv."),
        key("trajectory", boolean_t, boolean(g.output.trajectory), "-", "`true`, `false`",
            "Whether to write trajectory.csv."),
        key("snapshot_every", integer_t, integer(g.output.snapshot_every), "steps", ">= 0",
            "Steps between snapshots; 0 = the initial and final ones only."),
        key("contacts", boolean_t, boolean(g.output.contacts), "-", "`true`, `false`",
            "Whether to write NAME-contacts.csv (every touching contact, with its forces) beside each snapshot."),
        key("vtk", boolean_t, boolean(g.output.vtk), "-", "`true`, `false`",
            "Whether to write a ParaView frame (particles, contacts and walls as .vtp) at each snapshot, listed in "
            "paraview/run.pvd.")}},
      {"initial_state",
       false,
       "How the listed packing is judged before the run begins (nothing is written if it is refused).",
       {key("max_overlap_fraction", number_t, number(g.initial_state.max_overlap_fraction), "-", positive,
            "The deepest overlap a contact of the listed packing may have, as a fraction of the smaller radius "
            "(the particle's own against a wall)."),
        key("overlaps", string_t, string(choice_name(g.initial_state.overlaps)), "-", one_of("initial_state.overlaps"),
            "A deeper overlap: `\"refuse\"` stops with exit status 2 naming both bodies (released at once, the "
            "contact would throw them apart); `\"warn\"` says so and runs, for a packing meant to relax.")}},
  };
}

std::vector<TableDoc> interface_shear_tables(const scene::InterfaceShearSpec& s) {
  const scene::SurfaceSpec& sf = s.surface;
  return {
      {"interface_shear",
       false,
       "The box, the loading and the numerics. A scene with this table has no other top-level table: the test builds "
       "its own materials, particles and walls.",
       {key("length", number_t, number(s.length), "m", positive, "Length of the box."),
        key("height", number_t, number(s.height), "m", positive,
            "Height of the sample: enough grains are placed to fill the box to it."),
        key("dead_zone", number_t, number(s.dead_zone), "m", ">= 0, 2 dead_zone < length",
            "Length of the flat section at each end of the lower boundary, beside the rough section (its friction: "
            "`contact.friction_dead_zone`)."),
        key("normal_stress", number_t, number(s.normal_stress), "Pa", positive,
            "Normal stress the top wall's servo holds during consolidation and shearing."),
        key("precision", string_t, string(choice_name(s.precision)), "-", one_of("interface_shear.precision"),
            "The engine's arithmetic: `\"double\"`, or `\"mixed\"` (float pair arithmetic after double position "
            "differences)."),
        key("skin_d50", number_t, number(s.skin_d50), "D50", positive,
            "Neighbour skin: pairs closer than r_i + r_j + skin_d50 D50 are listed."),
        key("shear_velocity", auto_t, auto_or(s.shear_velocity), "m/s", positive,
            "Speed of the lower boundary while shearing; `\"auto\"`: the speed of `target_inertial_number`."),
        key("target_inertial_number", number_t, number(s.target_inertial_number), "-", positive,
            "The inertial number I = (v / h) D50 sqrt(rho / sigma_n) that `shear_velocity = \"auto\"` chooses v for, "
            "with h the consolidated sample's height."),
        key("quasi_static_limit", number_t, number(s.quasi_static_limit), "-", positive,
            "Largest inertial number of a quasi-static test: the run warns when shearing exceeds it, and it caps the "
            "servo's speed."),
        key("shear_displacement", number_t, number(s.shear_displacement), "m", positive,
            "Shear displacement at which the run ends."),
        key("snapshots", "array of numbers", numbers(s.snapshot_displacements), "m", "each > 0",
            "Shear displacements at which a snapshot and the rows of columns.csv are written; those beyond "
            "`shear_displacement` are never reached."),
        key("columns", integer_t, integer(s.columns), "-", "[1, 1000]",
            "Number of vertical columns of grains, evenly spaced along the box, whose displacements columns.csv "
            "records."),
        key("column_width_d50", number_t, number(s.column_width_d50), "D50", positive, "Width of each column."),
        key("density_scaling", number_t, number(s.density_scaling), "-", positive,
            "Factor on the grains' density (mass scaling); the inertial numbers use the scaled density."),
        key("thickness", number_t, number(s.thickness), "m", non_negative,
            "Out-of-plane thickness that turns stresses into forces; 0 = one D50. 1 m is PFC2D's unit-thickness disks, "
            "the paper's model."),
        key("max_overlap_fraction", number_t, number(s.max_overlap_fraction), "-", unit_half_open,
            "The run stops with exit status 3 when an overlap exceeds this fraction of the smaller radius."),
        key("safety", number_t, number(s.safety), "-", unit_half_open,
            "Time step as a fraction of the damped critical step at the working load."),
        key("output_interval", number_t, number(s.output_interval), "m", positive,
            "Shear displacement between rows of series.csv."),
        key("checkpoint_minutes", number_t, number(s.checkpoint_minutes), "min", non_negative,
            "Wall-clock time between checkpoints while shearing; 0 = none."),
        key("frames", integer_t, integer(s.frames), "-", "0, or [2, 100000]",
            "Frames of figures/shear.mp4 (figures/shear.gif without ffmpeg), evenly spaced over the shear; written "
            "when the run draws its figures; 0 = no animation.")}},
      {"interface_shear.surface",
       false,
       "The rough section of the lower boundary, in D50 units.",
       {key("kind", string_t, string(choice_name(sf.kind)), "-", one_of("interface_shear.surface.kind"),
            "A regular saw-tooth, an irregular one drawn at random (from `seed`), or a measured profile (`profile`)."),
        key("datum", string_t, string(choice_name(sf.datum)), "-", one_of("interface_shear.surface.datum"),
            "What stands level with the dead zones: the valleys (the paper's box: the asperities rise above the dead "
            "zones) or the tips (the asperities cut below them, so no tooth stands proud of the dead zone)."),
        key("rt_d50", number_t, number(sf.rt_d50), "D50", non_negative,
            "Asperity height R_t (the mean, for irregular)."),
        key("sw_d50", number_t, number(sf.sw_d50), "D50", positive,
            "Asperity base width S_w (the mean, for irregular)."),
        key("sr_d50", number_t, number(sf.sr_d50), "D50", non_negative,
            "Flat spacing S_r between asperities (the mean, for irregular)."),
        key("apex", number_t, number(sf.apex), "-", unit_open,
            "Regular: where the peak sits across an asperity's base; 0.5 is symmetric."),
        key("height_spread", number_t, number(sf.height_spread), "-", "[0, 1]",
            "Irregular: each height is uniform in `rt_d50` (1 +- height_spread)."),
        key("width_spread", number_t, number(sf.width_spread), "-", "[0, 1)",
            "Irregular: each width is uniform in `sw_d50` (1 +- width_spread)."),
        key("spacing_spread", number_t, number(sf.spacing_spread), "-", "[0, 1]",
            "Irregular: each spacing is uniform in `sr_d50` (1 +- spacing_spread)."),
        key("skew", number_t, number(sf.skew), "-", "[0, 1)",
            "Irregular: each apex is uniform in [0.5 - skew/2, 0.5 + skew/2] of its base."),
        key("seed", integer_t, integer(static_cast<std::int64_t>(sf.seed)), "-", ">= 0",
            "Irregular: the seed of the random draws (std::mt19937_64)."),
        key("profile", string_t, words("required with `kind = \"measured\"`"), "-", "only with `kind = \"measured\"`",
            "The measured profile, a CSV file relative to the scene file: the header `x,y` (m), then at least two rows "
            "of increasing x; repeated along the rough section.")}},
      {"interface_shear.sample",
       false,
       "The grains.",
       {key("d_min", number_t, number(s.d_min), "m", positive,
            "Smallest diameter; diameters are uniform in [d_min, d_max], and D50 = (d_min + d_max) / 2."),
        key("d_max", number_t, number(s.d_max), "m", ">= d_min", "Largest diameter."),
        key("seed", integer_t, integer(static_cast<std::int64_t>(s.seed)), "-", ">= 0",
            "The seed of the grains' sizes and places (std::mt19937_64)."),
        key("porosity", number_t, number(s.target_porosity), "-", unit_open,
            "Target porosity; the number of grains is set for the larger of it and `preparation.expected_porosity`.")}},
      {"interface_shear.material",
       false,
       "The one material of grains and boundaries.",
       {key("density", number_t, number(s.density), "kg/m^3", positive, "Density."),
        key("shear_modulus", number_t, number(s.shear_modulus), "Pa", positive, "Shear modulus G."),
        key("poisson", number_t, number(s.poisson), "-", poisson, "Poisson's ratio."),
        key("mass", string_t, string(choice_name(s.mass)), "-", one_of("interface_shear.material.mass"),
            "`\"disk\"`: m = pi r^2 rho (a disk 1 m thick, PFC2D's); `\"sphere\"`: m = 4/3 pi r^3 rho.")}},
      {"interface_shear.contact",
       false,
       "Friction and damping.",
       {key("rolling", string_t, string(choice_name(s.rolling ? scene::RollingModel::epsd : scene::RollingModel::none)),
            "-", one_of("interface_shear.contact.rolling"), "Rolling resistance: the EPSD model, or none."),
        key("friction_particles", number_t, number(s.friction_particles), "-", non_negative,
            "Sliding friction between grains while shearing."),
        key("friction_surface", number_t, number(s.friction_surface), "-", non_negative,
            "Sliding friction between grains and the rough section's faces."),
        key("friction_walls", number_t, number(s.friction_walls), "-", non_negative,
            "Sliding friction between grains and the top and side walls."),
        key("friction_dead_zone", number_t, number(s.friction_dead_zone), "-", non_negative,
            "Sliding friction between grains and the dead zones."),
        key("friction_preparation", number_t, number(s.friction_preparation), "-", non_negative,
            "Sliding friction of every contact during radius expansion and the first consolidation."),
        key("rolling_friction", number_t, number(s.rolling_friction), "-", non_negative,
            "mu_r of the EPSD model, between grains and on every boundary with nonzero sliding friction."),
        key("damping_normal", number_t, number(s.damping_normal), "-", non_negative,
            "Critical damping ratio of the normal dashpot."),
        key("damping_tangential", number_t, number(s.damping_tangential), "-", non_negative,
            "Critical damping ratio of the tangential (and rolling) dashpots.")}},
      {"interface_shear.preparation",
       false,
       "Sample preparation: the grains are placed small, grown to full size, then consolidated under the normal "
       "stress.",
       {key("initial_radius_fraction", number_t, number(s.initial_radius_fraction), "-", unit_half_open,
            "The radii start at this fraction of their size."),
        key("growth_per_step", number_t, number(s.growth_per_step), "-", positive,
            "Relative radius growth per step before the grains jam."),
        key("growth_porosity", number_t, number(s.growth_porosity), "-", unit_open,
            "The grains grow in a box tall enough to hold them at this porosity at full size."),
        key("jamming_stress_fraction", number_t, number(s.jamming_stress_fraction), "-", unit_open,
            "The grains count as jammed when the mean wall stress reaches this fraction of `normal_stress`."),
        key("inertial_number", number_t, number(s.preparation_inertial_number), "-", positive,
            "Growth rate once jammed, as an inertial number, which also caps the servo's speed then."),
        key("expected_porosity", number_t, number(s.expected_porosity), "-", unit_open,
            "The porosity preparation reaches when `sample.porosity` is out of its reach: it sets the number of "
            "grains."),
        key("expansion_stress_factor", number_t, number(s.expansion_stress_factor), "-", ">= 1",
            "Growth stops early when the mean wall stress reaches this multiple of `normal_stress`."),
        key("consolidation_tolerance", number_t, number(s.consolidation_tolerance), "-", positive,
            "Consolidation is done when abs(sigma - normal_stress) / normal_stress on the top wall is below this and "
            "the unbalanced force ratio below `unbalanced_force_limit`."),
        key("unbalanced_force_limit", number_t, number(s.unbalanced_force_limit), "-", positive,
            "Consolidation is done when the mean unbalanced force over the mean contact force is below this and the "
            "stress within `consolidation_tolerance`."),
        key("max_steps", integer_t, integer(s.max_preparation_steps), "steps", ">= 1",
            "Upper bound on the preparation's steps; it stops earlier once settled, and shears with a warning if it "
            "did not settle.")}},
  };
}

std::vector<TableDoc> sweep_tables(const Sweep& w) {
  return {
      {"sweep",
       false,
       "The base scene, and what every case sets and what the cases vary.",
       {key("name", string_t, words("the file's stem"), "-", any,
            "The sweep's name, in its records and as the Slurm job's name."),
        key("title", string_t, words("`name`"), "-", any, "A title for figures and reports."),
        key("base", string_t, required, "-", "an interface shear scene",
            "The base scene file, relative to the sweep file."),
        key("threads", integer_t, integer(w.threads), "-", "[1, 4096]",
            "Threads per case (`interphase sweep --threads` overrides it)."),
        key("replicates", integer_t, integer(w.replicates), "-", "[1, 100000]",
            "Grain samples per case: each case runs with `interface_shear.sample.seed` = 1 to N, in directories "
            "`NAME,seed=K`, and ensemble.csv gives each metric's mean, sd and 95 % interval over them "
            "(`interphase sweep --replicates` overrides it). A sweep that gives the sample seed itself keeps 1: its "
            "varied seeds are the replicates."),
        key("set", table_t, words("none"), "-", "scene keys",
            "Overrides for every case: scene keys (dotted, or as nested tables) and their values, as `--set` takes "
            "them."),
        key("vary", table_t, words("none: one case, `base`"), "-", "scene keys",
            "The varied scene keys, each with a list of values or a range (below); the cases are the product of the "
            "lists, the first key outermost, named `key=value,...` by the last component of each key.")}},
      {"sweep.vary.KEY",
       false,
       "A range of values for the varied key KEY, written `KEY = {from = 0.1, to = 0.5, step = 0.1}` in "
       "`[sweep.vary]`; "
       "integers when `from`, `to` and `step` are.",
       {key("from", number_t, required, "KEY's", any, "The first value."),
        key("to", number_t, required, "KEY's", ">= from", "The last value (with `step`: the last one not beyond it)."),
        key("step", number_t, words("required: this or `count`"), "KEY's", positive, "The step between values."),
        key("count", integer_t, words("required: this or `step`"), "-", "[1, 100000]",
            "The number of values, evenly spaced from `from` to `to`.")}},
      {"sweep.slurm",
       false,
       "What `interphase sweep --emit slurm` writes into the job-array script.",
       {key("partition", string_t, string(w.slurm.partition), "-", any, "`#SBATCH --partition`; empty: none."),
        key("time", string_t, string(w.slurm.time), "-", any, "`#SBATCH --time` of each case; empty: none."),
        key("account", string_t, string(w.slurm.account), "-", any, "`#SBATCH --account`; empty: none."),
        key("directives", "array of strings", strings(w.slurm.directives), "-", any,
            "Further `#SBATCH` lines, e.g. `\"--mem=2G\"`.")}},
  };
}

/// A cell of a Markdown table: `|` escaped.
std::string cell(std::string_view s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '|' && (i == 0 || s[i - 1] != '\\')) out += '\\';
    out += s[i];
  }
  return out;
}

}  // namespace

std::vector<FileDoc> scene_key_reference(const ReferenceDefaults& d) {
  return {
      {FileDoc::Kind::scene, "Generic scene",
       "A scene file without `[interface_shear]`: the materials, friction pairs, particles and walls are given. Every "
       "table is optional but `[time]`.",
       generic_tables(d.scene)},
      {FileDoc::Kind::scene, "Interface shear test",
       "A scene file with `[interface_shear]`: the paper's direct interface shear test, which builds its own "
       "materials, particles and walls. Every key is optional; the defaults are the paper's (Simulation A).",
       interface_shear_tables(d.shear)},
      {FileDoc::Kind::sweep, "Sweep file",
       "The file `interphase sweep` reads: a base interface shear scene and the cases to run from it. Every case's "
       "scene is loaded before the sweep starts.",
       sweep_tables(d.sweep)},
  };
}

std::string scene_keys_markdown(const std::vector<FileDoc>& reference) {
  std::string md =
      "# Scene file keys\n\n"
      "Every key of a scene file, of both kinds (a generic scene and an interface shear test), and of a sweep file: "
      "its type, its default, its unit, the values it allows and what it means. Keys are written as their dotted "
      "paths, as in error messages and in `interphase run --set KEY=VALUE` (docs/reference/command-line.md); `[i]` "
      "stands for the index of an entry of an array of tables (`--set materials[0].density=2000`). A number may be "
      "written as an integer or a float, an integer only as an integer; an unknown key is an error. \"D50\" as a unit "
      "means multiples of the median grain diameter. Generated by `interphase reference scene-keys` from "
      "tools/cli/scene_reference.cpp, which reads the defaults from the structs the loaders fill; the test "
      "`[cli][reference]` checks that the tables list exactly the keys the loaders accept and the defaults they "
      "give, and that this file is current. Do not edit it by hand: regenerate it with\n"
      "`build/release/tools/interphase reference scene-keys > docs/reference/scene-keys.md`.\n";
  for (const FileDoc& f : reference) {
    md += "\n## " + f.title + "\n\n" + f.about + "\n";
    for (const TableDoc& t : f.tables) {
      md += std::string("\n### `") + (t.array ? "[[" : "[") + t.path + (t.array ? "]]" : "]") + "`\n\n" + t.about +
            "\n\n";
      md += "| Key | Type | Default | Unit | Allowed | Meaning |\n|---|---|---|---|---|---|\n";
      for (const KeyDoc& k : t.keys) {
        const std::string value = k.literal ? std::string("`") + cell(k.value) + "`" : cell(k.value);
        md += std::string("| `") + t.key_path(k) + "` | " + cell(k.type) + " | " + value + " | " + cell(k.unit) +
              " | " + cell(k.allowed) + " | " + cell(k.meaning) + " |\n";
      }
    }
  }
  return md;
}

}  // namespace interphase::cli
