// Reads a scene file (TOML; its keys: docs/reference/scene-keys.md) into a validated SceneSpec.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "interphase/core/scene/scene_spec.hpp"

namespace interphase::cli {

/// Reads `file`, applies the `--set KEY=VALUE` overrides to the parsed document (VALUE is read
/// as a TOML value, else taken as a string; KEY is a dotted path, integers index arrays of
/// tables: `materials.0.density=2000`), validates every key and returns the scene.
///
/// Throws interphase::InputError for any bad input. Messages have the form
///   `<file>:<line>: <key path>: <reason>`           e.g. `a.toml:14: particles[3].radius: must be positive, got
///   -0.001`
///   `<file> (--set <KEY>): <key path>: <reason>`    for a value that came from an override
///   `<file>: <key path>: <reason>`                  where no line applies (a missing table)
///   `<file>:<line>:<column>: TOML syntax error: <toml++'s description>`
///   `<csv>:<line>: column <name>: <reason>`         for a row of [particles_file]
///   `--set <KEY>: <reason>`                         for a malformed override
scene::SceneSpec load_scene(const std::filesystem::path& file, const std::vector<std::string>& overrides = {});

/// The name messages give a scene read from text: `<string>:14: particles[3].radius: ...`.
inline constexpr const char* scene_text_name = "<string>";

/// load_scene for a scene held as text, its relative paths ([particles_file], a measured
/// surface's profile) taken from `base_dir`.
scene::SceneSpec load_scene_text(std::string_view text, const std::filesystem::path& base_dir,
                                 const std::vector<std::string>& overrides = {});

/// The loader's own lists of the keys each table accepts (for the key reference,
/// scene_reference.hpp, and its test), by the table's dotted path: "" for the top level (its
/// tables), "model", "materials" for each [[materials]] entry, "interface_shear.surface", ...
/// A scene with [interface_shear] accepts no other top-level table.
std::map<std::string, std::vector<std::string_view>> scene_known_keys();

/// The names each choice key accepts, by its dotted path: "model.rolling" -> "none", "epsd".
std::map<std::string, std::vector<std::string_view>> scene_choices();

/// The name a choice key gives a value, as written in the scene file.
std::string_view choice_name(scene::RollingModel v);
std::string_view choice_name(scene::MassModel v);
std::string_view choice_name(scene::InitialOverlaps v);
std::string_view choice_name(interphase::MassModel v);
std::string_view choice_name(scene::SurfaceKind v);
std::string_view choice_name(scene::SurfaceDatum v);
std::string_view choice_name(scene::InterfaceShearSpec::Precision v);

}  // namespace interphase::cli
