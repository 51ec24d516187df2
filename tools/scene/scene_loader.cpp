// Reads a scene file (TOML) into a validated SceneSpec; see scene_loader.hpp and, for every
// key, docs/reference/scene-keys.md. This file reads the file, applies the overrides
// (scene_overrides.cpp) and hands the document to its kind's schema (generic_scene_schema.cpp,
// interface_shear_schema.cpp); it also lists every table's keys and every choice's names.
#include "scene_loader.hpp"

#include <toml++/toml.h>

#include <array>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "interphase/core/error.hpp"
#include "schema_detail.hpp"
#include "toml_schema.hpp"

namespace interphase::cli {
namespace {

using scene::SceneSpec;
using namespace schema;
using namespace scene_detail;

SceneSpec build(const Ctx& c, const toml::table& root) {
  if (root.get("interface_shear") != nullptr) {
    // The test builds its own materials, particles and walls: no other table may stand beside it.
    SceneSpec spec;
    spec.source = c.path;
    spec.interface_shear = read_interface_shear(c, root);
    return spec;
  }
  return read_generic_scene(c, root);
}

}  // namespace

scene::SceneSpec load_scene(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  const Ctx c{file, file.string()};
  toml::table root = parse_file(c, "scene file");
  for (const auto& o : overrides) apply_override(root, o);
  return build(c, root);
}

scene::SceneSpec load_scene_text(std::string_view text, const std::filesystem::path& base_dir,
                                 const std::vector<std::string>& overrides) {
  const Ctx c{base_dir / scene_text_name, scene_text_name};
  toml::table root = parse_text(c, text);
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
          {"interface_shear.surface.datum", names(surface_datums)},
          {"interface_shear.material.mass", names(body_masses)},
          {"interface_shear.contact.rolling", names(rolling_models)}};
}

std::string_view choice_name(scene::RollingModel v) { return name_of(rolling_models, v); }
std::string_view choice_name(scene::MassModel v) { return name_of(mass_models, v); }
std::string_view choice_name(scene::InitialOverlaps v) { return name_of(initial_overlaps, v); }
std::string_view choice_name(interphase::MassModel v) { return name_of(body_masses, v); }
std::string_view choice_name(scene::SurfaceKind v) { return name_of(surface_kinds, v); }
std::string_view choice_name(scene::SurfaceDatum v) { return name_of(surface_datums, v); }
std::string_view choice_name(scene::InterfaceShearSpec::Precision v) { return name_of(precisions, v); }

}  // namespace interphase::cli
