// The scene schema's internals, shared by its translation units: each table's keys and each
// choice key's names (the readers and the key lists of scene_loader.cpp use them), and the
// entry points of one scene kind each (generic_scene_schema.cpp, interface_shear_schema.cpp)
// and of the overrides (scene_overrides.cpp). Not a public header.
#pragma once

#include <toml++/toml.h>

#include <array>
#include <string>
#include <string_view>

#include "interphase/core/scene/scene_spec.hpp"
#include "toml_schema.hpp"

namespace interphase::cli::scene_detail {

using schema::Choice;
using schema::Ctx;

// ---- the generic scene ----------------------------------------------------------------------

inline constexpr std::array<std::string_view, 11> top_keys{
    "model", "materials",  "friction", "particles",     "particles_file", "walls",
    "time",  "neighbours", "output",   "initial_state", "interface_shear"};
inline constexpr std::array<std::string_view, 7> model_keys{
    "rolling", "damping_normal", "damping_tangential", "restitution", "gravity", "thickness", "mass"};
inline constexpr std::array<std::string_view, 4> material_keys{"name", "density", "shear_modulus", "poisson"};
inline constexpr std::array<std::string_view, 3> friction_keys{"pair", "sliding", "rolling"};
inline constexpr std::array<std::string_view, 8> particle_keys{"id", "x",  "y",     "radius",
                                                               "vx", "vy", "omega", "material"};
inline constexpr std::array<std::string_view, 1> particles_file_keys{"path"};
inline constexpr std::array<std::string_view, 4> wall_keys{"name", "points", "material", "velocity"};
inline constexpr std::array<std::string_view, 5> time_keys{"dt", "safety", "duration", "steps", "working_force"};
inline constexpr std::array<std::string_view, 2> neighbour_keys{"skin", "reorder_every"};
inline constexpr std::array<std::string_view, 5> output_keys{"every", "trajectory", "snapshot_every", "contacts",
                                                             "vtk"};
inline constexpr std::array<std::string_view, 2> initial_state_keys{"max_overlap_fraction", "overlaps"};

inline constexpr std::array<Choice<scene::RollingModel>, 2> rolling_models{
    {{"none", scene::RollingModel::none}, {"epsd", scene::RollingModel::epsd}}};
inline constexpr std::array<Choice<scene::MassModel>, 2> mass_models{
    {{"sphere", scene::MassModel::sphere}, {"disk", scene::MassModel::disk}}};
inline constexpr std::array<Choice<scene::InitialOverlaps>, 2> initial_overlaps{
    {{"refuse", scene::InitialOverlaps::refuse}, {"warn", scene::InitialOverlaps::warn}}};

/// A generic scene (no [interface_shear]): every table but [interface_shear], validated.
scene::SceneSpec read_generic_scene(const Ctx& c, const toml::table& root);

// ---- [interface_shear] ----------------------------------------------------------------------

inline constexpr std::array<std::string_view, 1> interface_top_keys{"interface_shear"};
inline constexpr std::array<std::string_view, 25> interface_keys{"length",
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
                                                                 "frames",
                                                                 "max_overlap_fraction",
                                                                 "surface",
                                                                 "sample",
                                                                 "material",
                                                                 "contact",
                                                                 "preparation",
                                                                 "precision",
                                                                 "skin_d50"};
inline constexpr std::array<std::string_view, 12> surface_keys{
    "kind",          "datum",        "rt_d50",         "sw_d50", "sr_d50", "apex",
    "height_spread", "width_spread", "spacing_spread", "skew",   "seed",   "profile"};
inline constexpr std::array<std::string_view, 4> sample_keys{"d_min", "d_max", "seed", "porosity"};
inline constexpr std::array<std::string_view, 4> is_material_keys{"density", "shear_modulus", "poisson", "mass"};
inline constexpr std::array<Choice<scene::InterfaceShearSpec::Precision>, 2> precisions{
    {{"double", scene::InterfaceShearSpec::Precision::double_precision},
     {"mixed", scene::InterfaceShearSpec::Precision::mixed}}};
inline constexpr std::array<Choice<MassModel>, 2> body_masses{
    {{"sphere", MassModel::sphere}, {"disk", MassModel::disk}}};
inline constexpr std::array<std::string_view, 9> contact_keys{
    "rolling",          "friction_particles", "friction_surface",
    "friction_walls",   "friction_dead_zone", "friction_preparation",
    "rolling_friction", "damping_normal",     "damping_tangential"};
inline constexpr std::array<std::string_view, 10> preparation_keys{
    "initial_radius_fraction", "growth_per_step",   "growth_porosity",         "jamming_stress_fraction",
    "inertial_number",         "expected_porosity", "expansion_stress_factor", "consolidation_tolerance",
    "unbalanced_force_limit",  "max_steps"};
inline constexpr std::array<Choice<scene::SurfaceDatum>, 2> surface_datums{
    {{"valleys", scene::SurfaceDatum::valleys}, {"tips", scene::SurfaceDatum::tips}}};
inline constexpr std::array<Choice<scene::SurfaceKind>, 3> surface_kinds{{{"regular", scene::SurfaceKind::regular},
                                                                          {"irregular", scene::SurfaceKind::irregular},
                                                                          {"measured", scene::SurfaceKind::measured}}};

/// The [interface_shear] table of a scene that has one (no other top-level table allowed).
scene::InterfaceShearSpec read_interface_shear(const Ctx& c, const toml::table& root);

// ---- --set KEY=VALUE ------------------------------------------------------------------------

/// Applies one `--set KEY=VALUE` override to the parsed document.
void apply_override(toml::table& root, const std::string& text);

}  // namespace interphase::cli::scene_detail
