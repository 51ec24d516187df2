// The Python module's compiled part, interphase._interphase: the library's exceptions as
// Python ones, the four orientation theories, the strain of snapshots given as numpy arrays or
// as files, snapshot and contacts files read into arrays, and runs and band analyses exactly as
// the command line makes them. The engine's classes are engine_bindings.cpp's;
// python/interphase/__init__.py is the package around them (docs/python.md).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstdint>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "bands_command.hpp"
#include "bindings.hpp"
#include "grid_options.hpp"
#include "interphase/core/analysis/band_orientation.hpp"
#include "interphase/core/error.hpp"
#include "interphase/core/io/contacts_csv.hpp"
#include "interphase/core/io/snapshot_reader.hpp"
#include "interphase/core/strain/strain.hpp"
#include "interphase/core/version.hpp"
#include "run_scene.hpp"
#include "scene_loader.hpp"

namespace py = pybind11;
using namespace interphase;

namespace {

std::string path_of(const py::object& path_like) {
  return py::str(py::module_::import("os").attr("fspath")(path_like)).cast<std::string>();
}

/// A float64 array copied from any array-like of numbers, one-dimensional, `n` long when n > 0.
std::vector<double> doubles(const py::handle& value, std::string_view name, std::size_t n) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!a || a.ndim() != 1) throw InputError(std::string(name) + ": expected a one-dimensional array of numbers");
  if (n > 0 && static_cast<std::size_t>(a.size()) != n)
    throw InputError(std::string(name) + ": expected " + std::to_string(n) + " values as in id, got " +
                     std::to_string(a.size()));
  return {a.data(), a.data() + a.size()};
}

/// A snapshot from a dict of arrays (id, x, y, radius, rotation; rotation zero when absent) or
/// from a snapshot file (CSV or LAMMPS dump), with the reason for bad input.
io::SnapshotFile snapshot_of(const py::handle& source, std::string_view what) {
  if (py::isinstance<py::str>(source) || py::hasattr(source, "__fspath__")) {
    return io::read_snapshot(path_of(py::reinterpret_borrow<py::object>(source)));
  }
  if (!py::isinstance<py::dict>(source))
    throw InputError(std::string(what) + ": expected a dict of arrays (id, x, y, radius, rotation) or a file path");
  const auto d = source.cast<py::dict>();
  for (const char* key : {"id", "x", "y", "radius"})
    if (!d.contains(key)) throw InputError(std::string(what) + ": the dict has no \"" + key + "\" array");
  io::SnapshotFile f;
  f.file = std::string(what);
  f.format = "arrays";
  const auto ids = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(d["id"]);
  if (!ids || ids.ndim() != 1)
    throw InputError(std::string(what) + "[\"id\"]: expected a one-dimensional array of integers");
  io::Snapshot& s = f.snapshot;
  s.id.assign(ids.data(), ids.data() + ids.size());
  const std::size_t n = s.id.size();
  s.x = doubles(d["x"], std::string(what) + "[\"x\"]", n);
  s.y = doubles(d["y"], std::string(what) + "[\"y\"]", n);
  s.radius = doubles(d["radius"], std::string(what) + "[\"radius\"]", n);
  s.rotation = d.contains("rotation") ? doubles(d["rotation"], std::string(what) + "[\"rotation\"]", n)
                                      : std::vector<double>(n, 0.0);
  s.vx = s.vy = s.omega = s.fx = s.fy = s.torque = std::vector<double>(n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    f.line.push_back(k + 1);  // "line" k + 1 of an array source: its k-th element, counted from 1
    if (!(s.radius[k] > 0.0) || !std::isfinite(s.x[k]) || !std::isfinite(s.y[k]) || !std::isfinite(s.rotation[k]))
      throw InputError(std::string(what) + ": particle " + std::to_string(s.id[k]) +
                       " needs a positive radius and finite x, y and rotation");
  }
  io::detail::check_unique_ids(f);  // a repeated id would match the wrong particle silently
  return f;
}

/// The spacing: a number of metres, "0.5d50", or a pair of either.
strain::Spacing spacing_of(const py::handle& value) {
  if (value.is_none()) return strain::RelativeSpacing{};
  if (py::isinstance<py::str>(value)) return cli::parse_spacing(value.cast<std::string>());
  if (py::isinstance<py::tuple>(value) || py::isinstance<py::list>(value)) {
    const auto pair = value.cast<std::vector<py::object>>();
    if (pair.size() != 2) throw InputError("spacing: expected one value or two (dx, dy)");
    if (py::isinstance<py::str>(pair[0]))
      return cli::parse_spacing(pair[0].cast<std::string>() + "," + pair[1].cast<std::string>());
    return strain::AbsoluteSpacing{pair[0].cast<double>(), pair[1].cast<double>()};
  }
  const double h = value.cast<double>();
  return strain::AbsoluteSpacing{h, h};
}

/// A grid column as a 2D array (rows of y, x fastest).
py::array_t<double> grid_array(const strain::Grid& g, const std::vector<double>& v) {
  py::array_t<double> a({static_cast<py::ssize_t>(g.ny), static_cast<py::ssize_t>(g.nx)});
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

/// A snapshot's columns as arrays, in the file's order; mass only where the file has it.
py::dict snapshot_arrays(const io::Snapshot& s) {
  py::dict d;
  const auto n = static_cast<py::ssize_t>(s.size());
  d["id"] = py::array_t<std::int64_t>(n, s.id.data());
  const std::pair<const char*, const std::vector<double>*> columns[] = {
      {"x", &s.x},   {"y", &s.y},          {"radius", &s.radius}, {"rotation", &s.rotation},
      {"vx", &s.vx}, {"vy", &s.vy},        {"omega", &s.omega},   {"fx", &s.fx},
      {"fy", &s.fy}, {"torque", &s.torque}};
  for (const auto& [name, values] : columns) d[name] = py::array_t<double>(n, values->data());
  if (s.has_mass()) d["mass"] = py::array_t<double>(n, s.mass.data());
  return d;
}

py::dict strain_field(const py::handle& ref_source, const py::handle& cur_source, const py::handle& spacing,
                      const std::string& measure, const std::string& method) {
  if (measure != "green" && measure != "small")
    throw InputError("measure: expected \"green\" or \"small\", got \"" + measure + "\"");
  if (method != "nearest" && method != "osullivan")
    throw InputError("method: expected \"nearest\" or \"osullivan\", got \"" + method + "\"");
  const io::SnapshotFile ref = snapshot_of(ref_source, "ref");
  const io::SnapshotFile cur = snapshot_of(cur_source, "cur");
  const io::Snapshot aligned = io::aligned_to(ref, cur);
  const strain::Particles p = strain::particles_of(ref.snapshot), q = strain::particles_of(aligned);
  if (p.size() == 0) throw InputError(ref.file + ": no particles");
  const strain::Grid grid = strain::grid_over(p, spacing_of(spacing));
  strain::StrainField f;
  {
    py::gil_scoped_release release;
    const auto run = [&](auto measure_tag) {
      using Measure = decltype(measure_tag);
      if (method == "osullivan") return strain::compute_strain<Measure>(p, q, grid, strain::OSullivan2003{});
      return strain::compute_strain<Measure>(p, q, grid, strain::NearestRatio{});
    };
    f = measure == "small" ? run(strain::SmallStrain{}) : run(strain::GreenStrain{});
  }
  const std::size_t n = f.size();
  std::vector<double> x(n), y(n), owner(n), exx(n), eyy(n), exy(n), gamma(n), vol(n);
  for (std::size_t k = 0; k < n; ++k) {
    const strain::PointStrain s = f.at(k);
    x[k] = grid.x_of(k), y[k] = grid.y_of(k), owner[k] = static_cast<double>(f.owner_id(k));
    exx[k] = s.exx, eyy[k] = s.eyy, exy[k] = s.exy, gamma[k] = s.gamma_max, vol[k] = s.e_vol;
  }
  py::dict out;
  out["x"] = grid_array(grid, x);
  out["y"] = grid_array(grid, y);
  py::array_t<std::int64_t> owners({static_cast<py::ssize_t>(grid.ny), static_cast<py::ssize_t>(grid.nx)});
  for (std::size_t k = 0; k < n; ++k) owners.mutable_data()[k] = f.owner_id(k);
  out["owner"] = owners;
  out["ux"] = grid_array(grid, f.ux);
  out["uy"] = grid_array(grid, f.uy);
  out["exx"] = grid_array(grid, exx);
  out["eyy"] = grid_array(grid, eyy);
  out["exy"] = grid_array(grid, exy);
  out["gamma_max"] = grid_array(grid, gamma);
  out["e_vol"] = grid_array(grid, vol);
  std::vector<double> inside(f.inside.begin(), f.inside.end());
  out["inside"] = grid_array(grid, inside).attr("astype")("bool");
  out["measure"] = f.measure;
  out["method"] = f.method;
  return out;
}

}  // namespace

PYBIND11_MODULE(_interphase, m) {
  m.doc() = "The compiled part of the interphase package; import interphase instead.";
  m.attr("__version__") = version_string;
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<InstabilityError>(m, "InstabilityError", PyExc_RuntimeError);
  m.def(
      "orient",
      [](double phi, double psi, double beta) {
        const analysis::BandOrientations o = analysis::band_orientations(phi, psi, beta);
        py::dict d;
        d["theta_C"] = o.theta_C;
        d["theta_R"] = o.theta_R;
        d["theta_V"] = o.theta_V;
        d["theta_A"] = o.theta_A;
        d["zeta"] = o.zeta;
        return d;
      },
      py::arg("phi"), py::arg("psi"), py::arg("beta"));
  m.def(
      "run",
      [](const std::string& scene, const std::string& out, const py::handle& overrides_dict, int threads,
         bool figures) {
        const std::vector<std::string> overrides = python::overrides_of(overrides_dict);
        const cli::RunOptions o = python::run_options(scene, overrides, out, threads, figures, false);
        const scene::SceneSpec spec = cli::load_scene(scene, overrides);
        py::gil_scoped_release release;
        return cli::run_scene(spec, o);
      },
      py::arg("scene"), py::arg("out"), py::arg("overrides"), py::arg("threads"), py::arg("figures"));
  m.def(
      "bands",
      [](const std::string& run_dir, bool plots) {
        cli::BandsArgs a;
        a.run_dir = run_dir;
        a.no_plots = !plots;
        std::ostringstream said;
        py::gil_scoped_release release;
        return cli::run_bands(a, said);
      },
      py::arg("run_dir"), py::arg("plots"));
  python::bind_engine(m);
  m.def(
      "read_snapshot",
      [](const py::object& path) { return snapshot_arrays(io::read_snapshot(path_of(path)).snapshot); },
      py::arg("path"));
  m.def(
      "read_contacts",
      [](const py::object& path) { return python::contact_arrays(io::read_contacts_csv(path_of(path))); },
      py::arg("path"));
  m.def("strain", &strain_field, py::arg("ref"), py::arg("cur"), py::arg("spacing") = py::none(),
        py::arg("measure") = "green", py::arg("method") = "nearest");
}
