// The reference of every key of a scene file (generic scene and interface shear test) and of
// a sweep file: type, default, unit, allowed values and meaning, rendered as Markdown for
// docs/reference/scene-keys.md (`interphase reference scene-keys`). The defaults are read from
// spec structs, not typed in: by default from default-constructed ones, the values the loader
// falls back on; the test reads them from loaded scenes to check that the two agree.
#pragma once

#include <string>
#include <vector>

#include "interphase/core/scene/scene_spec.hpp"
#include "sweep_file.hpp"

namespace interphase::cli {

/// One key of a table.
struct KeyDoc {
  std::string name;   ///< the key itself, e.g. "rt_d50"
  std::string type;   ///< "number", "integer", "string", "boolean", "array of 2 numbers [x, y]", ...
  std::string value;  ///< the default: a TOML value when `literal`, else words ("required", ...)
  bool literal = true;
  std::string unit;     ///< "m", "Pa", "D50", ...; "-" for none
  std::string allowed;  ///< the range or the choices (Markdown)
  std::string meaning;  ///< one or two sentences (Markdown)
};

/// One table of a file, with its keys in the order the loader reads them.
struct TableDoc {
  std::string path;    ///< dotted: "interface_shear.surface"; "materials" for [[materials]]
  bool array = false;  ///< an array of tables: each entry has these keys
  std::string about;   ///< a sentence under the table's heading (Markdown)
  std::vector<KeyDoc> keys;

  /// A key's path as in messages and --set: "interface_shear.surface.rt_d50", "materials[i].name".
  [[nodiscard]] std::string key_path(const KeyDoc& k) const { return path + (array ? "[i]." : ".") + k.name; }
};

/// One kind of file and its tables.
struct FileDoc {
  enum class Kind { scene, sweep } kind = Kind::scene;  ///< which reader accepts these tables
  std::string title;
  std::string about;
  std::vector<TableDoc> tables;
};

/// Where the defaults are read from. Default-constructed: the spec structs' initialisers. For
/// the tables of which a scene has a list ([[friction]], [[particles]], [[walls]]), the first
/// entry of `scene` if it has one.
struct ReferenceDefaults {
  scene::SceneSpec scene;
  scene::InterfaceShearSpec shear;
  Sweep sweep;
};

/// The generic scene, the interface shear test and the sweep file, in that order.
std::vector<FileDoc> scene_key_reference(const ReferenceDefaults& defaults = {});

/// docs/reference/scene-keys.md: an introduction, then one Markdown table per TOML table.
std::string scene_keys_markdown(const std::vector<FileDoc>& reference = scene_key_reference());

}  // namespace interphase::cli
