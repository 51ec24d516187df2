// The generic scene's schema: [model], [[materials]], [[friction]], the particles (inline
// [[particles]] or [particles_file]), [[walls]], [time], [neighbours], [output] and
// [initial_state]; for every key, docs/reference/scene-keys.md. Validation goes through the
// typed converters and the Table wrapper of toml_schema.hpp, so that each key is one line below.
#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <climits>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "interphase/core/error.hpp"
#include "interphase/core/io/csv_table.hpp"
#include "interphase/core/io/text_file.hpp"
#include "schema_detail.hpp"
#include "toml_schema.hpp"

namespace interphase::cli::scene_detail {
namespace {

namespace fs = std::filesystem;
using scene::SceneSpec;
using namespace schema;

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

}  // namespace

SceneSpec read_generic_scene(const Ctx& c, const toml::table& root) {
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
  spec.output.contacts = out.opt("contacts", out.boolean()).value_or(spec.output.contacts);
  spec.output.vtk = out.opt("vtk", out.boolean()).value_or(spec.output.vtk);

  const Table init = top.table("initial_state", initial_state_keys);
  spec.initial_state.max_overlap_fraction =
      init.opt("max_overlap_fraction", init.num(positive)).value_or(spec.initial_state.max_overlap_fraction);
  spec.initial_state.overlaps =
      init.opt("overlaps", init.choice(initial_overlaps)).value_or(spec.initial_state.overlaps);

  check_friction_coverage(c, spec, wall_nodes);
  return spec;
}

}  // namespace interphase::cli::scene_detail
