// The interface shear test's schema: [interface_shear] and its tables [surface] (with a
// measured profile's CSV), [sample], [material], [contact] and [preparation]; for every key,
// docs/reference/scene-keys.md.
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "interphase/core/error.hpp"
#include "interphase/core/io/csv_table.hpp"
#include "interphase/core/io/text_file.hpp"
#include "schema_detail.hpp"
#include "toml_schema.hpp"

namespace interphase::cli::scene_detail {
namespace {

namespace fs = std::filesystem;
using namespace schema;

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

}  // namespace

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
  if (const auto frames = t.opt("frames", t.integer({0, 100000}))) {
    if (*frames == 1) t.fail("frames", "must be 0 (no animation) or at least 2 (the start and the end), got 1");
    s.frames = static_cast<int>(*frames);
  }

  const Table sf = t.table("surface", surface_keys);
  s.surface.kind = sf.opt("kind", sf.choice(surface_kinds)).value_or(s.surface.kind);
  s.surface.datum = sf.opt("datum", sf.choice(surface_datums)).value_or(s.surface.datum);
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

}  // namespace interphase::cli::scene_detail
