// What the compiled module's two source files share: the engine's classes (Simulation,
// InterfaceShear, Wall) are bound in engine_bindings.cpp, the analyses in module.cpp.
#pragma once

#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "interphase/core/engine/world_types.hpp"
#include "run_scene.hpp"

namespace interphase::python {

/// A dict {"key.path": value} as `--set key.path=VALUE` overrides, each value written as TOML
/// (bool, int, float, str, or a list of them); None gives none. InputError otherwise.
std::vector<std::string> overrides_of(const pybind11::handle& overrides);

/// The command line's run options for scene file `scene` (as named, with its `--set`
/// overrides) written into `out`.
cli::RunOptions run_options(const std::string& scene, const std::vector<std::string>& overrides, const std::string& out,
                            int threads, bool figures, bool progress);

/// Contacts as the dict of arrays Python gets: i, j, x, y, nx, ny, fn, ft, overlap, sliding.
pybind11::dict contact_arrays(const std::vector<ContactRecord>& contacts);

/// Simulation, InterfaceShear and Wall.
void bind_engine(pybind11::module_& m);

}  // namespace interphase::python
