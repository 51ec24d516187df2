// Reads a scene file (TOML) into a validated SceneSpec; see scene_loader.hpp and, for every
// key, docs/reference/scene-keys.md. Validation goes through the typed converters and the Table wrapper
// of toml_schema.hpp, so that each key of the schema is one line below.
#include "scene_loader.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <utility>

#include "interphase/core/error.hpp"
#include "interphase/core/io/csv_table.hpp"
#include "interphase/core/io/text_file.hpp"
#include "interphase/core/version.hpp"
#include "toml_schema.hpp"

namespace interphase::cli {
namespace {

namespace fs = std::filesystem;
using scene::SceneSpec;
using namespace schema;

// ---------------------------------------------------------------------------------------------
// The schema
// ---------------------------------------------------------------------------------------------

constexpr std::array<std::string_view, 11> top_keys{"model",          "materials",     "friction",       "particles",
                                                    "particles_file", "walls",         "time",           "neighbours",
                                                    "output",         "initial_state", "interface_shear"};
constexpr std::array<std::string_view, 7> model_keys{
    "rolling", "damping_normal", "damping_tangential", "restitution", "gravity", "thickness", "mass"};
constexpr std::array<std::string_view, 4> material_keys{"name", "density", "shear_modulus", "poisson"};
constexpr std::array<std::string_view, 3> friction_keys{"pair", "sliding", "rolling"};
constexpr std::array<std::string_view, 8> particle_keys{"id", "x", "y", "radius", "vx", "vy", "omega", "material"};
constexpr std::array<std::string_view, 1> particles_file_keys{"path"};
constexpr std::array<std::string_view, 4> wall_keys{"name", "points", "material", "velocity"};
constexpr std::array<std::string_view, 5> time_keys{"dt", "safety", "duration", "steps", "working_force"};
constexpr std::array<std::string_view, 2> neighbour_keys{"skin", "reorder_every"};
constexpr std::array<std::string_view, 3> output_keys{"every", "trajectory", "snapshot_every"};
constexpr std::array<std::string_view, 2> initial_state_keys{"max_overlap_fraction", "overlaps"};

constexpr std::array<Choice<scene::RollingModel>, 2> rolling_models{
    {{"none", scene::RollingModel::none}, {"epsd", scene::RollingModel::epsd}}};
constexpr std::array<Choice<scene::MassModel>, 2> mass_models{
    {{"sphere", scene::MassModel::sphere}, {"disk", scene::MassModel::disk}}};
constexpr std::array<Choice<scene::InitialOverlaps>, 2> initial_overlaps{
    {{"refuse", scene::InitialOverlaps::refuse}, {"warn", scene::InitialOverlaps::warn}}};

/// The first repeated id in input order: (index of its first use, index of the repeat).
std::optional<std::pair<std::size_t, std::size_t>> first_duplicate(const std::vector<std::int64_t>& ids) {
  std::vector<std::size_t> order(ids.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return ids[a] != ids[b] ? ids[a] < ids[b] : a < b; });
  std::optional<std::pair<std::size_t, std::size_t>> best;
  for (std::size_t k = 1; k < order.size(); ++k) {
    if (ids[order[k]] != ids[order[k - 1]]) continue;
    std::size_t first = k - 1;
    while (first > 0 && ids[order[first - 1]] == ids[order[k]]) --first;
    if (!best || order[k] < best->second) best = std::pair{order[first], order[k]};
  }
  return best;
}

void read_model(const Table& m, scene::ModelSpec& model) {
  model.rolling = m.opt("rolling", m.choice(rolling_models)).value_or(model.rolling);
  model.damping_normal = m.opt("damping_normal", m.num(non_negative)).value_or(model.damping_normal);
  model.damping_tangential = m.opt("damping_tangential", m.num(non_negative)).value_or(model.damping_tangential);
  model.restitution = m.opt("restitution", m.num(zero_to_one));
  model.gravity = m.opt("gravity", m.vec2()).value_or(model.gravity);
  model.thickness = m.opt("thickness", m.num(non_negative)).value_or(model.thickness);
  model.mass = m.opt("mass", m.choice(mass_models)).value_or(model.mass);
  if (model.restitution && (model.damping_normal != 0.0 || model.damping_tangential != 0.0)) {
    m.fail("restitution", "cannot be given together with a nonzero damping ratio (damping_normal = " +
                              fmt(model.damping_normal) + ", damping_tangential = " + fmt(model.damping_tangential) +
                              "): the ratios are derived from the restitution; give one or the other");
  }
}

void read_materials(const Table& top, SceneSpec& spec) {
  for (const Table& m : top.list("materials", material_keys)) {
    scene::MaterialSpec mat;
    mat.name = m.req("name", m.str());
    if (mat.name.empty()) m.fail("name", "must not be empty");
    for (std::size_t j = 0; j < spec.materials.size(); ++j) {
      if (spec.materials[j].name == mat.name) {
        m.fail("name",
               "duplicate material name " + quote(mat.name) + " (already used by " + index_path("materials", j) + ")");
      }
    }
    mat.density = m.req("density", m.num(positive));
    mat.shear_modulus = m.req("shear_modulus", m.num(positive));
    mat.poisson = m.req("poisson", m.num(poisson_range));
    spec.materials.push_back(std::move(mat));
  }
}

void read_friction(const Table& top, SceneSpec& spec) {
  const Ctx& c = top.ctx();
  std::map<std::pair<std::size_t, std::size_t>, std::size_t> seen;
  for (const Table& f : top.list("friction", friction_keys)) {
    const auto pair = f.req("pair", [&](const toml::node& n, const std::string& p) {
      const auto& a = to_array(c, n, p, "an array of two material names");
      if (a.size() != 2) c.fail(&n, p, "expected an array of two material names, got " + describe(n));
      return std::pair{find_material(c, &a[0], index_path(p, 0), spec.materials, to_string(c, a[0], index_path(p, 0))),
                       find_material(c, &a[1], index_path(p, 1), spec.materials, to_string(c, a[1], index_path(p, 1)))};
    });
    const auto key = std::minmax(pair.first, pair.second);
    if (const auto it = seen.find(key); it != seen.end()) {
      f.fail("pair", "duplicate entry for the pair [" + quote(spec.materials[pair.first].name) + ", " +
                         quote(spec.materials[pair.second].name) + "] (already given in " +
                         index_path("friction", it->second) + ")");
    }
    seen.emplace(key, spec.friction.size());
    scene::FrictionSpec fs;
    fs.material_a = pair.first;
    fs.material_b = pair.second;
    fs.sliding = f.req("sliding", f.num(non_negative));
    fs.rolling = f.opt("rolling", f.num(non_negative)).value_or(0.0);
    if (fs.rolling > 0.0 && spec.model.rolling == scene::RollingModel::none) {
      f.fail("rolling", "rolling friction " + fmt(fs.rolling) +
                            " needs a rolling model, but model.rolling = \"none\": set model.rolling = "
                            "\"epsd\" (or give rolling = 0)");
    }
    spec.friction.push_back(fs);
  }
}

void read_inline_particles(const Table& top, SceneSpec& spec) {
  const auto tables = top.list("particles", particle_keys);
  std::vector<std::int64_t> ids;
  ids.reserve(tables.size());
  spec.particles.reserve(tables.size());
  for (const Table& t : tables) {
    scene::ParticleSpec p;
    p.id = t.req("id", t.integer(any_integer));
    p.x = t.req("x", t.num(any_number));
    p.y = t.req("y", t.num(any_number));
    p.radius = t.req("radius", t.num(positive));
    p.vx = t.opt("vx", t.num(any_number)).value_or(0.0);
    p.vy = t.opt("vy", t.num(any_number)).value_or(0.0);
    p.omega = t.opt("omega", t.num(any_number)).value_or(0.0);
    p.material = t.req("material", t.material(spec.materials));
    spec.particles.push_back(p);
    ids.push_back(p.id);
  }
  if (const auto dup = first_duplicate(ids)) {
    const Table& t = tables[dup->second];
    t.fail("id", "duplicate id " + std::to_string(ids[dup->second]) + " (already used by " +
                     index_path("particles", dup->first) + " on " + top.ctx().line_of(tables[dup->first].get("id")) +
                     ")");
  }
}

// ---- [particles_file] -------------------------------------------------------------------------

void read_particles_csv(const fs::path& csv_path, const std::vector<scene::MaterialSpec>& materials,
                        std::vector<scene::ParticleSpec>& out, const std::string& text) {
  enum Col : std::size_t { id, x, y, radius, material, vx, vy, omega, ncols };
  static constexpr std::array<std::string_view, ncols> names{"id", "x", "y", "radius", "material", "vx", "vy", "omega"};
  constexpr std::size_t nrequired = 5;
  const std::string file = csv_path.string();

  io::CsvReader csv(text, file);
  if (!csv.read_header()) {
    throw io::input_error(file, std::max<std::size_t>(csv.line(), 1), "",
                          "no header row; the first line must name the columns: id,x,y,radius,material and "
                          "optionally vx,vy,omega");
  }
  const io::CsvHeader& header = csv.header();
  header.allow_only(names, [](std::string_view name) {
    return "unknown column" + suggest(name, names) + " (known columns: " + join(names, ",") + ")";
  });
  std::array<std::optional<std::size_t>, ncols> field_of;
  for (std::size_t col = 0; col < ncols; ++col) field_of[col] = header.first(names[col]);
  for (std::size_t col = 0; col < nrequired; ++col)
    if (!field_of[col]) throw header.missing(names[col], " (required columns: id,x,y,radius,material)");

  std::vector<std::int64_t> ids;
  std::vector<std::size_t> lines;
  std::size_t last_material = 0;
  while (csv.next_row()) {
    const io::FieldRow row = csv.row();
    auto number = [&](Col col) { return field_of[col] ? row.number(*field_of[col], names[col]) : 0.0; };
    scene::ParticleSpec p;
    p.id = row.integer(*field_of[id], "id");
    p.x = number(x);
    p.y = number(y);
    p.radius = row.positive(*field_of[radius], "radius");
    p.vx = number(vx);
    p.vy = number(vy);
    p.omega = number(omega);
    const std::string_view mat = row.fields[*field_of[material]];
    if (last_material < materials.size() && materials[last_material].name == mat) {
      p.material = last_material;
    } else {
      std::vector<std::string_view> mnames;
      bool found = false;
      for (std::size_t i = 0; i < materials.size() && !found; ++i) {
        found = materials[i].name == mat;
        if (found) last_material = i;
        mnames.push_back(materials[i].name);
      }
      if (!found) {
        throw csv.error("material", "unknown material " + quote(mat) +
                                        (mnames.empty() ? std::string(" (no [[materials]] are defined)")
                                                        : " (defined materials: " + join(mnames) + ")") +
                                        suggest(mat, mnames));
      }
      p.material = last_material;
    }
    out.push_back(p);
    ids.push_back(p.id);
    lines.push_back(csv.line());
  }
  if (const auto dup = first_duplicate(ids)) {
    throw io::input_error(file, lines[dup->second], "id",
                          "duplicate id " + std::to_string(ids[dup->second]) + " (first on line " +
                              std::to_string(lines[dup->first]) + ")");
  }
}

void read_particles(const Table& top, SceneSpec& spec) {
  const toml::node* file_node = top.get("particles_file");
  if (file_node == nullptr) return read_inline_particles(top, spec);
  if (const toml::node* inline_node = top.get("particles")) {
    top.fail("particles_file", "cannot be used together with inline [[particles]] (" + top.ctx().line_of(inline_node) +
                                   "): give the particles in one place or the other");
  }
  const Table pf = top.table("particles_file", particles_file_keys);
  const std::string rel = pf.req("path", pf.str());
  if (rel.empty()) pf.fail("path", "must not be empty");
  const fs::path dir = top.ctx().path.parent_path();
  const fs::path csv = dir.empty() ? fs::path(rel) : dir / rel;
  std::string why;
  const auto text = read_text(csv, why);
  if (!text) pf.fail("path", "cannot read " + quote(csv.string()) + ": " + why);
  read_particles_csv(csv, spec.materials, spec.particles, *text);
}

void read_walls(const Table& top, SceneSpec& spec, std::vector<const toml::node*>& nodes) {
  const Ctx& c = top.ctx();
  for (const Table& w : top.list("walls", wall_keys)) {
    scene::WallSpec wall;
    const auto name = w.opt("name", w.str());
    if (name && name->empty()) w.fail("name", "must not be empty");
    wall.name = name ? *name : "wall-" + std::to_string(spec.walls.size());
    for (std::size_t j = 0; j < spec.walls.size(); ++j) {
      if (spec.walls[j].name == wall.name) {
        c.fail(name ? w.get("name") : w.node(), w.path("name"),
               "duplicate wall name " + quote(wall.name) + " (already used by " + index_path("walls", j) + ")");
      }
    }
    wall.points = w.req("points", [&](const toml::node& n, const std::string& p) {
      const auto& a = to_array(c, n, p, "an array of [x, y] points");
      if (a.size() < 2) c.fail(&n, p, "needs at least 2 points, got " + std::to_string(a.size()));
      std::vector<std::array<double, 2>> pts;
      for (std::size_t k = 0; k < a.size(); ++k) {
        pts.push_back(to_vec2(c, a[k], index_path(p, k)));
        if (k > 0 && pts[k] == pts[k - 1]) {
          c.fail(&a[k], index_path(p, k),
                 "zero-length segment: point " + std::to_string(k) + " repeats point " + std::to_string(k - 1) + " [" +
                     fmt(pts[k][0]) + ", " + fmt(pts[k][1]) + "]");
        }
      }
      return pts;
    });
    wall.material = w.req("material", w.material(spec.materials));
    wall.velocity = w.opt("velocity", w.vec2()).value_or(wall.velocity);
    spec.walls.push_back(std::move(wall));
    nodes.push_back(w.node());
  }
}

void read_time(const Table& t, scene::TimeSpec& time) {
  time.dt = t.auto_or_number("dt", positive);
  time.safety = t.opt("safety", t.num(zero_to_one)).value_or(time.safety);
  time.duration = t.opt("duration", t.num(positive));
  time.steps = t.opt("steps", t.integer(at_least_one));
  time.working_force = t.opt("working_force", t.num(positive));
  if (time.duration && time.steps) {
    t.fail("steps", "give exactly one of time.duration and time.steps, not both");
  }
  if (!time.duration && !time.steps) {
    t.ctx().fail(t.node(), "time", "give exactly one of time.duration (s) and time.steps; neither is set");
  }
}

/// Every pair of materials that can meet needs a [[friction]] entry (a lone particle of a
/// material cannot meet its own).
void check_friction_coverage(const Ctx& c, const SceneSpec& spec, const std::vector<const toml::node*>& wall_nodes) {
  const std::size_t n = spec.materials.size();
  std::vector<std::size_t> in_particles(n, 0);
  std::vector<char> has(n * n, 0);
  for (const auto& p : spec.particles) ++in_particles[p.material];
  for (const auto& f : spec.friction) has[f.material_a * n + f.material_b] = has[f.material_b * n + f.material_a] = 1;
  auto need = [&](std::size_t a, std::size_t b, const toml::node* at, const std::string& why) {
    if (has[a * n + b]) return;
    const std::string pair = "[" + quote(spec.materials[a].name) + ", " + quote(spec.materials[b].name) + "]";
    c.fail(
        at, "friction",
        "no [[friction]] entry for the pair " + pair + ", which can meet (" + why + "); add one with pair = " + pair);
  };
  for (std::size_t a = 0; a < n; ++a) {
    if (!in_particles[a]) continue;
    for (std::size_t b = a; b < n; ++b) {
      if (!in_particles[b] || (a == b && in_particles[a] < 2)) continue;
      need(a, b, nullptr,
           a == b ? "particles of " + quote(spec.materials[a].name) + " touch each other"
                  : "particles of " + quote(spec.materials[a].name) + " touch particles of " +
                        quote(spec.materials[b].name));
    }
    for (std::size_t w = 0; w < spec.walls.size(); ++w) {
      need(a, spec.walls[w].material, wall_nodes[w],
           "particles of " + quote(spec.materials[a].name) + " touch " + index_path("walls", w) + " " +
               quote(spec.walls[w].name));
    }
  }
}

// ---- [interface_shear] ----------------------------------------------------------------------

constexpr std::array<std::string_view, 1> interface_top_keys{"interface_shear"};
constexpr std::array<std::string_view, 24> interface_keys{"length",
                                                          "height",
                                                          "dead_zone",
                                                          "normal_stress",
                                                          "shear_velocity",
                                                          "target_inertial_number",
                                                          "quasi_static_limit",
                                                          "shear_displacement",
                                                          "snapshots",
                                                          "columns",
                                                          "column_width_d50",
                                                          "density_scaling",
                                                          "thickness",
                                                          "safety",
                                                          "output_interval",
                                                          "checkpoint_minutes",
                                                          "max_overlap_fraction",
                                                          "surface",
                                                          "sample",
                                                          "material",
                                                          "contact",
                                                          "preparation",
                                                          "precision",
                                                          "skin_d50"};
constexpr std::array<std::string_view, 11> surface_keys{"kind", "rt_d50",        "sw_d50",       "sr_d50",
                                                        "apex", "height_spread", "width_spread", "spacing_spread",
                                                        "skew", "seed",          "profile"};
constexpr std::array<std::string_view, 4> sample_keys{"d_min", "d_max", "seed", "porosity"};
constexpr std::array<std::string_view, 4> is_material_keys{"density", "shear_modulus", "poisson", "mass"};
constexpr std::array<Choice<scene::InterfaceShearSpec::Precision>, 2> precisions{
    {{"double", scene::InterfaceShearSpec::Precision::double_precision},
     {"mixed", scene::InterfaceShearSpec::Precision::mixed}}};
constexpr std::array<Choice<MassModel>, 2> body_masses{{{"sphere", MassModel::sphere}, {"disk", MassModel::disk}}};
constexpr std::array<std::string_view, 9> contact_keys{"rolling",          "friction_particles", "friction_surface",
                                                       "friction_walls",   "friction_dead_zone", "friction_preparation",
                                                       "rolling_friction", "damping_normal",     "damping_tangential"};
constexpr std::array<std::string_view, 10> preparation_keys{
    "initial_radius_fraction", "growth_per_step",   "growth_porosity",         "jamming_stress_fraction",
    "inertial_number",         "expected_porosity", "expansion_stress_factor", "consolidation_tolerance",
    "unbalanced_force_limit",  "max_steps"};
constexpr std::array<Choice<scene::SurfaceKind>, 3> surface_kinds{{{"regular", scene::SurfaceKind::regular},
                                                                   {"irregular", scene::SurfaceKind::irregular},
                                                                   {"measured", scene::SurfaceKind::measured}}};
constexpr Range unit_open{0.0, 1.0, true, true};  // (0, 1)

/// A measured profile: a CSV with the header `x,y` (m) and at least two rows of increasing x.
scene::Profile read_profile_csv(const fs::path& csv_path) {
  const std::string file = csv_path.string();
  std::string why;
  const auto text = read_text(csv_path, why);
  if (!text) throw InputError(file + ": cannot read the profile file: " + why);
  scene::Profile p;
  // No byte order mark skipped: the header must be exactly x,y.
  io::CsvReader csv(*text, file, {.skip_bom = false});
  if (!csv.read_header()) throw io::input_error(file, std::max<std::size_t>(csv.line(), 1), "", "no header row x,y");
  if (csv.text() != "x,y") throw csv.error("", "the header must be exactly x,y (metres), got " + quote(csv.text()));
  while (csv.next_row(true)) {
    if (csv.fields().size() != 2) throw csv.error("", "expected two fields x,y");
    double x = 0.0, y = 0.0;
    if (!io::parse_number(csv.fields()[0], x) || !std::isfinite(x)) throw csv.error("x", "not a finite number");
    if (!io::parse_number(csv.fields()[1], y) || !std::isfinite(y)) throw csv.error("y", "not a finite number");
    if (!p.x.empty() && !(x > p.x.back()))
      throw csv.error("x", "must increase from row to row, got " + fmt(x) + " after " + fmt(p.x.back()));
    p.x.push_back(x);
    p.y.push_back(y);
  }
  if (p.size() < 2) throw csv.error("", "a profile needs at least two points, got " + std::to_string(p.size()));
  return p;
}

scene::InterfaceShearSpec read_interface_shear(const Ctx& c, const toml::table& root) {
  const Table top(c, root, "", interface_top_keys);
  const Table t = top.table("interface_shear", interface_keys);
  scene::InterfaceShearSpec s;
  auto num = [&](const Table& tab, std::string_view key, double& v, Range r) {
    v = tab.opt(key, tab.num(r)).value_or(v);
  };
  num(t, "length", s.length, positive);
  num(t, "height", s.height, positive);
  num(t, "dead_zone", s.dead_zone, non_negative);
  if (!(s.length > 2.0 * s.dead_zone))
    t.fail("dead_zone",
           "two dead zones of " + fmt(s.dead_zone) + " m leave no rough section in a box " + fmt(s.length) + " m long");
  num(t, "normal_stress", s.normal_stress, positive);
  s.precision = t.opt("precision", t.choice(precisions)).value_or(s.precision);
  num(t, "skin_d50", s.skin_d50, positive);
  s.shear_velocity = t.auto_or_number("shear_velocity", positive);
  num(t, "target_inertial_number", s.target_inertial_number, positive);
  num(t, "quasi_static_limit", s.quasi_static_limit, positive);
  num(t, "shear_displacement", s.shear_displacement, positive);
  if (const toml::node* n = t.get("snapshots")) {
    const auto& a = to_array(c, *n, t.path("snapshots"), "an array of shear displacements (m)");
    s.snapshot_displacements.clear();
    for (std::size_t i = 0; i < a.size(); ++i)
      s.snapshot_displacements.push_back(to_number(c, a[i], index_path(t.path("snapshots"), i), positive));
  }
  s.columns = static_cast<int>(t.opt("columns", t.integer({1, 1000})).value_or(s.columns));
  num(t, "column_width_d50", s.column_width_d50, positive);
  num(t, "density_scaling", s.density_scaling, positive);
  num(t, "thickness", s.thickness, non_negative);
  num(t, "max_overlap_fraction", s.max_overlap_fraction, zero_to_one);
  num(t, "safety", s.safety, zero_to_one);
  num(t, "output_interval", s.output_interval, positive);
  num(t, "checkpoint_minutes", s.checkpoint_minutes, non_negative);

  const Table sf = t.table("surface", surface_keys);
  s.surface.kind = sf.opt("kind", sf.choice(surface_kinds)).value_or(s.surface.kind);
  num(sf, "rt_d50", s.surface.rt_d50, non_negative);
  num(sf, "sw_d50", s.surface.sw_d50, positive);
  num(sf, "sr_d50", s.surface.sr_d50, non_negative);
  num(sf, "apex", s.surface.apex, unit_open);
  num(sf, "height_spread", s.surface.height_spread, {0.0, 1.0, false, false});
  num(sf, "width_spread", s.surface.width_spread, {0.0, 1.0, false, true});
  num(sf, "spacing_spread", s.surface.spacing_spread, {0.0, 1.0, false, false});
  num(sf, "skew", s.surface.skew, {0.0, 1.0, false, true});
  s.surface.seed = static_cast<std::uint64_t>(sf.opt("seed", sf.integer(at_least_zero)).value_or(1));
  if (const auto profile = sf.opt("profile", sf.str())) {
    if (s.surface.kind != scene::SurfaceKind::measured)
      sf.fail("profile", "a profile file is read only with kind = \"measured\"");
    s.surface.measured = read_profile_csv(c.path.parent_path() / *profile);
  } else if (s.surface.kind == scene::SurfaceKind::measured) {
    sf.fail("profile", "kind = \"measured\" needs profile = \"file.csv\" (columns x,y in metres)");
  }

  const Table sm = t.table("sample", sample_keys);
  num(sm, "d_min", s.d_min, positive);
  num(sm, "d_max", s.d_max, positive);
  if (s.d_max < s.d_min) sm.fail("d_max", "must be at least d_min = " + fmt(s.d_min) + ", got " + fmt(s.d_max));
  s.seed = static_cast<std::uint64_t>(sm.opt("seed", sm.integer(at_least_zero)).value_or(1));
  num(sm, "porosity", s.target_porosity, {0.0, 1.0, true, true});

  const Table mt = t.table("material", is_material_keys);
  num(mt, "density", s.density, positive);
  num(mt, "shear_modulus", s.shear_modulus, positive);
  num(mt, "poisson", s.poisson, poisson_range);
  s.mass = mt.opt("mass", mt.choice(body_masses)).value_or(s.mass);

  const Table ct = t.table("contact", contact_keys);
  s.rolling =
      ct.opt("rolling", ct.choice(rolling_models)).value_or(scene::RollingModel::epsd) == scene::RollingModel::epsd;
  num(ct, "friction_particles", s.friction_particles, non_negative);
  num(ct, "friction_surface", s.friction_surface, non_negative);
  num(ct, "friction_walls", s.friction_walls, non_negative);
  num(ct, "friction_dead_zone", s.friction_dead_zone, non_negative);
  num(ct, "friction_preparation", s.friction_preparation, non_negative);
  num(ct, "rolling_friction", s.rolling_friction, non_negative);
  num(ct, "damping_normal", s.damping_normal, non_negative);
  num(ct, "damping_tangential", s.damping_tangential, non_negative);

  const Table pr = t.table("preparation", preparation_keys);
  num(pr, "initial_radius_fraction", s.initial_radius_fraction, {0.0, 1.0, true, false});
  num(pr, "growth_per_step", s.growth_per_step, positive);
  num(pr, "growth_porosity", s.growth_porosity, unit_open);
  num(pr, "jamming_stress_fraction", s.jamming_stress_fraction, unit_open);
  num(pr, "inertial_number", s.preparation_inertial_number, positive);
  num(pr, "expected_porosity", s.expected_porosity, unit_open);
  num(pr, "expansion_stress_factor", s.expansion_stress_factor, {1.0, inf, false, false});
  num(pr, "consolidation_tolerance", s.consolidation_tolerance, positive);
  num(pr, "unbalanced_force_limit", s.unbalanced_force_limit, positive);
  s.max_preparation_steps = pr.opt("max_steps", pr.integer(at_least_one)).value_or(s.max_preparation_steps);
  return s;
}

SceneSpec build(const Ctx& c, const toml::table& root) {
  if (root.get("interface_shear") != nullptr) {
    // The test builds its own materials, particles and walls: no other table may stand beside it.
    SceneSpec spec;
    spec.source = c.path;
    spec.interface_shear = read_interface_shear(c, root);
    return spec;
  }
  const Table top(c, root, "", top_keys);
  SceneSpec spec;
  spec.source = c.path;
  read_model(top.table("model", model_keys), spec.model);
  read_materials(top, spec);
  read_friction(top, spec);
  read_particles(top, spec);
  std::vector<const toml::node*> wall_nodes;
  read_walls(top, spec, wall_nodes);
  read_time(top.table("time", time_keys), spec.time);

  const Table nb = top.table("neighbours", neighbour_keys);
  spec.neighbours.skin = nb.auto_or_number("skin", positive);
  spec.neighbours.reorder_every =
      static_cast<int>(nb.opt("reorder_every", nb.integer({0, INT_MAX})).value_or(spec.neighbours.reorder_every));

  const Table out = top.table("output", output_keys);
  spec.output.every = out.opt("every", out.integer(at_least_one)).value_or(spec.output.every);
  spec.output.trajectory = out.opt("trajectory", out.boolean()).value_or(spec.output.trajectory);
  spec.output.snapshot_every =
      out.opt("snapshot_every", out.integer(at_least_zero)).value_or(spec.output.snapshot_every);

  const Table init = top.table("initial_state", initial_state_keys);
  spec.initial_state.max_overlap_fraction =
      init.opt("max_overlap_fraction", init.num(positive)).value_or(spec.initial_state.max_overlap_fraction);
  spec.initial_state.overlaps =
      init.opt("overlaps", init.choice(initial_overlaps)).value_or(spec.initial_state.overlaps);

  check_friction_coverage(c, spec, wall_nodes);
  return spec;
}

// ---------------------------------------------------------------------------------------------
// --set KEY=VALUE
// ---------------------------------------------------------------------------------------------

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

}  // namespace

scene::SceneSpec load_scene(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  const Ctx c{file, file.string()};
  toml::table root = parse_file(c, "scene file");
  for (const auto& o : overrides) apply_override(root, o);
  return build(c, root);
}

namespace {
std::vector<std::string_view> list(Keys keys) { return {keys.begin(), keys.end()}; }

template <class E, std::size_t N>
std::vector<std::string_view> names(const std::array<Choice<E>, N>& options) {
  std::vector<std::string_view> out;
  for (const auto& o : options) out.push_back(o.name);
  return out;
}

template <class E, std::size_t N>
std::string_view name_of(const std::array<Choice<E>, N>& options, E v) {
  for (const auto& o : options)
    if (o.value == v) return o.name;
  throw std::logic_error("choice_name: a value without a name");
}
}  // namespace

std::map<std::string, std::vector<std::string_view>> scene_known_keys() {
  return {{"", list(top_keys)},
          {"model", list(model_keys)},
          {"materials", list(material_keys)},
          {"friction", list(friction_keys)},
          {"particles", list(particle_keys)},
          {"particles_file", list(particles_file_keys)},
          {"walls", list(wall_keys)},
          {"time", list(time_keys)},
          {"neighbours", list(neighbour_keys)},
          {"output", list(output_keys)},
          {"initial_state", list(initial_state_keys)},
          {"interface_shear", list(interface_keys)},
          {"interface_shear.surface", list(surface_keys)},
          {"interface_shear.sample", list(sample_keys)},
          {"interface_shear.material", list(is_material_keys)},
          {"interface_shear.contact", list(contact_keys)},
          {"interface_shear.preparation", list(preparation_keys)}};
}

std::map<std::string, std::vector<std::string_view>> scene_choices() {
  return {{"model.rolling", names(rolling_models)},
          {"model.mass", names(mass_models)},
          {"initial_state.overlaps", names(initial_overlaps)},
          {"interface_shear.precision", names(precisions)},
          {"interface_shear.surface.kind", names(surface_kinds)},
          {"interface_shear.material.mass", names(body_masses)},
          {"interface_shear.contact.rolling", names(rolling_models)}};
}

std::string_view choice_name(scene::RollingModel v) { return name_of(rolling_models, v); }
std::string_view choice_name(scene::MassModel v) { return name_of(mass_models, v); }
std::string_view choice_name(scene::InitialOverlaps v) { return name_of(initial_overlaps, v); }
std::string_view choice_name(interphase::MassModel v) { return name_of(body_masses, v); }
std::string_view choice_name(scene::SurfaceKind v) { return name_of(surface_kinds, v); }
std::string_view choice_name(scene::InterfaceShearSpec::Precision v) { return name_of(precisions, v); }

}  // namespace interphase::cli
