// interphase.Simulation (a generic scene stepped from Python), interphase.InterfaceShear (the
// interface shear test, prepared and sheared from Python into a run directory) and their
// walls. Every particle array is a new copy in id order (AnyWorld), so it never reorders
// under the caller when the engine rebuilds its lists; the GIL is released while the engine
// steps, and SIGINT stops a run between steps with KeyboardInterrupt.
#include <omp.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstdint>
#include <exception>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "bindings.hpp"
#include "interface_shear_session.hpp"
#include "interphase/core/engine/any_world.hpp"
#include "interphase/core/engine/state_archive.hpp"
#include "interphase/core/error.hpp"
#include "interphase/core/io/csv_table.hpp"
#include "scene_loader.hpp"
#include "simulation.hpp"

namespace interphase::python {

namespace py = pybind11;
using namespace pybind11::literals;

namespace {

/// A Python value as the TOML text of a --set override; numbers of any kind (numpy's too) by
/// the numbers module's classes.
std::string toml_value(const py::handle& v) {
  const py::module_ numbers = py::module_::import("numbers");
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  if (py::isinstance(v, numbers.attr("Integral"))) return py::str(py::int_(py::reinterpret_borrow<py::object>(v)));
  if (py::isinstance(v, numbers.attr("Real"))) return py::repr(py::float_(py::reinterpret_borrow<py::object>(v)));
  if (py::isinstance<py::str>(v))
    return py::module_::import("json").attr("dumps")(v).cast<std::string>();  // a TOML basic string: the same escapes
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    std::string out = "[";
    for (const py::handle item : v) out += (out.size() > 1 ? ", " : "") + toml_value(item);
    return out + "]";
  }
  throw InputError("overrides: cannot write " + py::repr(v).cast<std::string>() + " as a TOML value");
}

/// What the particle accessors read a World through, and what to do after one is set.
///
/// The engine steps without the GIL, so another Python thread could reach the state while it
/// changes. Every access goes through world(), which refuses while a step is under way: the
/// flag is set and cleared with the GIL held, and an access holds the GIL throughout, so it
/// comes wholly before or wholly after the engine's work.
class Particles {
 public:
  virtual ~Particles() = default;
  /// The world, when no step is under way (RuntimeError otherwise).
  [[nodiscard]] AnyWorld& world() {
    check_idle();
    return engine_world();
  }
  /// RuntimeError while a step is under way.
  void check_idle() const {
    if (stepping_)
      throw std::runtime_error("interphase: the engine is stepping this object in another thread; wait for it");
  }
  /// The state was set from outside.
  virtual void state_set() {}
  /// Before the engine runs: the OpenMP thread count this object was opened with.
  void use_threads() const {
    if (threads_ > 0) omp_set_num_threads(threads_);
  }

  /// Marks the engine's work while it lives (made and destroyed with the GIL held); pause()
  /// lifts the mark while the work calls back into Python, which may then read the state.
  class Stepping {
   public:
    explicit Stepping(Particles& p) : p_(p) {
      p_.check_idle();
      p_.stepping_ = true;
    }
    Stepping(const Stepping&) = delete;
    Stepping& operator=(const Stepping&) = delete;
    ~Stepping() { p_.stepping_ = false; }
    /// While the returned guard lives, the state is open to Python again.
    [[nodiscard]] auto pause() {
      struct Paused {
        Particles& p;
        ~Paused() { p.stepping_ = true; }
      };
      p_.stepping_ = false;
      return Paused{p_};
    }

   private:
    Particles& p_;
  };

 protected:
  [[nodiscard]] virtual AnyWorld& engine_world() = 0;
  int threads_ = 0;

 private:
  bool stepping_ = false;
};

class PySimulation final : public Particles {
 public:
  PySimulation(const scene::SceneSpec& spec, int threads) {
    threads_ = threads;
    use_threads();
    sim_ = open_simulation(spec);
  }
  void state_set() override { sim_->restart_audit(); }
  [[nodiscard]] Simulation& sim() noexcept { return *sim_; }

 protected:
  [[nodiscard]] AnyWorld& engine_world() override { return sim_->world(); }

 private:
  std::unique_ptr<Simulation> sim_;
};

class PyInterfaceShear final : public Particles {
 public:
  PyInterfaceShear(const scene::SceneSpec& spec, const cli::RunOptions& options) : out_(options.out_dir.string()) {
    threads_ = options.threads;
    session_ = cli::open_interface_shear(spec, options);
  }
  /// The session, when no step is under way (RuntimeError otherwise).
  [[nodiscard]] cli::InterfaceShearSession& session() {
    check_idle();
    return *session_;
  }
  /// The session for the engine's work (under a Stepping guard).
  [[nodiscard]] cli::InterfaceShearSession& engine_session() noexcept { return *session_; }
  [[nodiscard]] const std::string& out() const noexcept { return out_; }

 protected:
  [[nodiscard]] AnyWorld& engine_world() override { return session_->world(); }

 private:
  std::string out_;
  std::unique_ptr<cli::InterfaceShearSession> session_;
};

/// One wall of a simulation or test: the owner is kept alive while the wall is held.
struct PyWall {
  std::shared_ptr<Particles> owner;
  std::size_t index = 0;
  [[nodiscard]] Wall& wall() const { return owner->world().walls().at(index); }
};

py::array_t<double> pair(double a, double b) {
  py::array_t<double> v(2);
  v.mutable_data()[0] = a, v.mutable_data()[1] = b;
  return v;
}

py::array_t<double> read(Particles& p, ParticleQuantity q) {
  AnyWorld& w = p.world();
  const auto n = static_cast<py::ssize_t>(w.size());
  py::array_t<double> a = components(q) == 2 ? py::array_t<double>({n, py::ssize_t{2}}) : py::array_t<double>(n);
  w.read(q, a.mutable_data());  // with the GIL held: no step can start meanwhile
  return a;
}

/// Sets quantity `q` of the particles `ids` (None: all, in id order) from `values`.
void write(Particles& p, ParticleQuantity q, const py::handle& ids, const py::handle& values, const char* name) {
  AnyWorld& w = p.world();
  std::vector<std::size_t> rows;
  if (ids.is_none()) {
    rows.resize(w.size());
    for (std::size_t r = 0; r < rows.size(); ++r) rows[r] = r;
  } else {
    const auto a = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(ids);
    if (!a || a.ndim() != 1) throw InputError(std::string(name) + ": ids: expected a one-dimensional array of ids");
    if (const auto missing = w.rows_of({a.data(), static_cast<std::size_t>(a.size())}, rows))
      throw InputError(std::string(name) + ": no particle has id " + std::to_string(*missing));
  }
  const std::size_t k = components(q);
  const auto v = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(values);
  const bool shaped = v && (k == 2 ? v.ndim() == 2 && v.shape(1) == 2 : v.ndim() == 1) &&
                      static_cast<std::size_t>(v.shape(0)) == rows.size();
  if (!shaped)
    throw InputError(std::string(name) + ": expected " + (k == 2 ? "an array of shape (" : "an array of length ") +
                     std::to_string(rows.size()) + (k == 2 ? ", 2)" : "") + ", one row a particle");
  for (py::ssize_t m = 0; m < v.size(); ++m)
    if (!std::isfinite(v.data()[m])) throw InputError(std::string(name) + ": the values must be finite");
  try {
    w.write(q, rows, v.data());
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string(name) + ": " + e.what());
  }
  p.state_set();
}

}  // namespace

py::dict contact_arrays(const std::vector<ContactRecord>& c) {
  const auto n = static_cast<py::ssize_t>(c.size());
  py::array_t<std::int64_t> i(n), j(n);
  py::array_t<double> x(n), y(n), nx(n), ny(n), fn(n), ft(n), overlap(n);
  py::array_t<bool> sliding(n);
  for (py::ssize_t k = 0; k < n; ++k) {
    const ContactRecord& r = c[static_cast<std::size_t>(k)];
    i.mutable_data()[k] = r.i, j.mutable_data()[k] = r.j;
    x.mutable_data()[k] = r.x, y.mutable_data()[k] = r.y, nx.mutable_data()[k] = r.nx, ny.mutable_data()[k] = r.ny;
    fn.mutable_data()[k] = r.fn, ft.mutable_data()[k] = r.ft, overlap.mutable_data()[k] = r.overlap;
    sliding.mutable_data()[k] = r.sliding;
  }
  py::dict d;
  d["i"] = i, d["j"] = j, d["x"] = x, d["y"] = y, d["nx"] = nx, d["ny"] = ny;
  d["fn"] = fn, d["ft"] = ft, d["overlap"] = overlap, d["sliding"] = sliding;
  return d;
}

namespace {

py::dict contacts_of(Particles& p) { return contact_arrays(p.world().contacts()); }

/// The state in id order as interphase.strain takes it: id, x, y, radius, rotation and the
/// rest of a snapshot file's columns.
py::dict snapshot_of(Particles& p) {
  AnyWorld& w = p.world();
  py::dict d;
  d["id"] = py::array_t<std::int64_t>(static_cast<py::ssize_t>(w.size()), w.ids().data());
  const py::array_t<double> xy = read(p, ParticleQuantity::position), v = read(p, ParticleQuantity::velocity),
                            f = read(p, ParticleQuantity::force);
  const py::object column = py::module_::import("numpy").attr("ascontiguousarray");
  const auto split = [&](const py::array_t<double>& a, const char* first, const char* second) {
    d[first] = column(a[py::make_tuple(py::slice(py::none(), py::none(), py::none()), 0)]);
    d[second] = column(a[py::make_tuple(py::slice(py::none(), py::none(), py::none()), 1)]);
  };
  split(xy, "x", "y");
  d["radius"] = read(p, ParticleQuantity::radius);
  d["rotation"] = read(p, ParticleQuantity::rotation);
  split(v, "vx", "vy");
  d["omega"] = read(p, ParticleQuantity::omega);
  split(f, "fx", "fy");
  d["torque"] = read(p, ParticleQuantity::torque);
  d["mass"] = read(p, ParticleQuantity::mass);
  d["time"] = w.time();
  d["step"] = w.steps();
  return d;
}

/// The particle arrays, contacts, walls and clock of Simulation and InterfaceShear.
template <class T>
void add_particle_access(py::class_<T, std::shared_ptr<T>>& c) {
  using Q = ParticleQuantity;
  const auto getter = [](Q q) { return [q](T& p) { return read(p, q); }; };
  const auto setter = [](Q q, const char* name) {
    return [q, name](T& p, const py::handle& values) { write(p, q, py::none(), values, name); };
  };
  c.def("__len__", [](T& p) { return p.world().size(); })
      .def_property_readonly(
          "ids",
          [](T& p) {
            const auto& ids = p.world().ids();
            return py::array_t<std::int64_t>(static_cast<py::ssize_t>(ids.size()), ids.data());
          },
          "The particles' ids, ascending: row r of every particle array is particle ids[r].")
      .def_property("positions", getter(Q::position), setter(Q::position, "positions"),
                    "Centres, m, shape (N, 2), in id order; a new copy. Setting it moves every particle.")
      .def_property("velocities", getter(Q::velocity), setter(Q::velocity, "velocities"),
                    "Velocities, m/s, shape (N, 2), in id order; a new copy.")
      .def_property("omega", getter(Q::omega), setter(Q::omega, "omega"),
                    "Spins, rad/s, shape (N,) (zero for a frictionless model); a new copy.")
      .def_property_readonly("rotation", getter(Q::rotation),
                             "Accumulated rotations, rad, shape (N,), counter-clockwise positive; a new copy.")
      .def_property_readonly("radius", getter(Q::radius), "Radii, m, shape (N,); a new copy.")
      .def_property_readonly("mass", getter(Q::mass), "Masses, kg, shape (N,); a new copy.")
      .def_property_readonly(
          "forces", getter(Q::force),
          "Net forces of the last force pass, N, shape (N, 2) (contacts and body force); a new copy.")
      .def_property_readonly("torques", getter(Q::torque), "Net torques of the last force pass, N m, shape (N,).")
      .def(
          "set_positions",
          [](T& p, const py::handle& ids, const py::handle& v) { write(p, Q::position, ids, v, "set_positions"); },
          py::arg("ids"), py::arg("values"),
          "Moves the particles `ids` to `values` (shape (len(ids), 2), m); the neighbour lists are rebuilt.")
      .def(
          "set_velocities",
          [](T& p, const py::handle& ids, const py::handle& v) { write(p, Q::velocity, ids, v, "set_velocities"); },
          py::arg("ids"), py::arg("values"), "Sets the velocities of the particles `ids` (shape (len(ids), 2), m/s).")
      .def(
          "set_omega",
          [](T& p, const py::handle& ids, const py::handle& v) { write(p, Q::omega, ids, v, "set_omega"); },
          py::arg("ids"), py::arg("values"), "Sets the spins of the particles `ids` (rad/s).")
      .def(
          "contacts", [](T& p) { return contacts_of(p); },
          "Every touching contact as a dict of arrays: i, j (ids, i < j; a wall contact has j = -1 - wall), x, y "
          "(the contact point, m), nx, ny (the unit normal from i to j), fn, ft (N, on j), overlap (m), sliding "
          "(bool). Forces are the last force pass's; RuntimeError after positions were set, until the next step.")
      .def(
          "snapshot", [](T& p) { return snapshot_of(p); },
          "The state as a dict of arrays in id order (id, x, y, radius, rotation, vx, vy, omega, fx, fy, torque, "
          "mass) plus time and step: what interphase.strain takes as ref or cur.")
      .def_property_readonly(
          "walls",
          [](const std::shared_ptr<T>& p) {
            std::vector<PyWall> walls;
            for (std::size_t k = 0; k < p->world().walls().size(); ++k) walls.push_back({p, k});
            return walls;
          },
          "The walls, in the scene's order (an interface shear test: lower, top, left, right).")
      .def_property_readonly(
          "time", [](T& p) { return p.world().time(); }, "Simulated time, s.")
      .def_property_readonly(
          "dt", [](T& p) { return p.world().time_step(); }, "The time step, s.")
      .def_property_readonly(
          "steps_done", [](T& p) { return p.world().steps(); }, "Steps taken so far.")
      .def_property_readonly(
          "neighbour_rebuilds", [](T& p) { return p.world().statistics().neighbour_rebuilds; },
          "How often the neighbour lists were rebuilt.")
      .def_property_readonly(
          "reorders", [](T& p) { return p.world().statistics().reorders; },
          "How often the engine reordered its particle store by cell (the arrays here stay in id order).");
}

/// A Python callable's answer: only False stops.
bool says_stop(const py::object& answer) { return answer.ptr() == Py_False; }

/// `steps` steps of `sim` with callback(sim) after every `every`; SIGINT between steps raises
/// KeyboardInterrupt. Returns the steps taken.
std::int64_t run_simulation(const std::shared_ptr<PySimulation>& self, std::optional<std::int64_t> steps,
                            std::int64_t every, const py::object& callback) {
  Simulation& sim = self->sim();
  const std::int64_t total = steps ? *steps : sim.scene_steps();
  if (total < 0) throw InputError("run: steps must not be negative, got " + std::to_string(total));
  if (every < 0) throw InputError("run: every must not be negative, got " + std::to_string(every));
  if (!callback.is_none() && every == 0) every = 1;
  constexpr std::int64_t signal_every = 1000;  // steps between looks at SIGINT when no callback is due sooner
  std::int64_t done = 0;
  self->use_threads();
  while (done < total) {
    std::int64_t next = std::min(total, done + signal_every);
    if (every > 0) next = std::min(next, (done / every + 1) * every);
    {
      const Particles::Stepping stepping(*self);
      py::gil_scoped_release release;
      sim.advance(next - done);
    }
    done = next;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    if (every > 0 && done % every == 0 && !callback.is_none() && says_stop(callback(self))) break;
  }
  return done;
}

/// The columns of series.csv as arrays (step as integers).
py::dict series_of(const std::string& csv) {
  std::vector<std::string_view> header;
  io::split(std::string_view(csv).substr(0, csv.find('\n')), ',', header);
  const std::vector<std::string> names(header.begin(), header.end());
  const io::CsvColumns table = io::read_csv_columns(csv, "series.csv", names);
  py::dict d;
  for (std::size_t c = 0; c < names.size(); ++c) {
    py::array_t<double> a(static_cast<py::ssize_t>(table.rows.size()));
    for (std::size_t r = 0; r < table.rows.size(); ++r) a.mutable_data()[r] = table.rows[r][c];
    d[py::str(names[c])] = names[c] == "step" ? py::object(a.attr("astype")("int64")) : py::object(a);
  }
  return d;
}

/// The test as a Python object: a temporary run directory is tied to that object's life.
py::object open_shear(const py::object& path_like, const py::handle& overrides, const py::object& out_like, int threads,
                      bool figures, bool progress) {
  const py::module_ os = py::module_::import("os");
  const std::string path = py::str(os.attr("fspath")(path_like));
  const std::vector<std::string> sets = overrides_of(overrides);
  const scene::SceneSpec spec = cli::load_scene(path, sets);
  if (!spec.interface_shear)
    throw InputError(path + ": not an [interface_shear] scene: open it with interphase.Simulation");
  // Without an `out`, a temporary directory that goes with the object.
  const bool temporary = out_like.is_none();
  const std::string out =
      temporary ? py::module_::import("tempfile").attr("mkdtemp")("prefix"_a = "interphase-shear-").cast<std::string>()
                : py::str(os.attr("fspath")(out_like)).cast<std::string>();
  py::object test;
  try {
    test = py::cast(std::make_shared<PyInterfaceShear>(spec, run_options(path, sets, out, threads, figures, progress)));
  } catch (...) {
    if (temporary) py::module_::import("shutil").attr("rmtree")(out, true);
    throw;
  }
  if (temporary)
    py::module_::import("weakref").attr("finalize")(test, py::module_::import("shutil").attr("rmtree"), out, true);
  return test;
}

bool shear_test(const std::shared_ptr<PyInterfaceShear>& self, std::optional<double> until_mm,
                std::optional<double> every_mm, const py::object& callback) {
  if (until_mm && !(*until_mm > 1e3 * self->session().shear_displacement()))
    throw InputError("shear: until_mm = " + std::to_string(*until_mm) + " is not beyond the shear reached, " +
                     std::to_string(1e3 * self->session().shear_displacement()) + " mm");
  if (every_mm && !(*every_mm > 0.0)) throw InputError("shear: every_mm must be positive");
  double next_call =
      every_mm ? (std::floor(1e3 * self->session().shear_displacement() / *every_mm) + 1) * *every_mm : 0.0;
  std::exception_ptr pending;  // a Python error met inside the shear, raised once it has stopped
  std::optional<Particles::Stepping> stepping;
  const auto on_row = [&](const scene::ShearState& s) {
    py::gil_scoped_acquire gil;
    const auto paused = stepping->pause();
    try {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      if (callback.is_none()) return false;
      const double u_mm = 1e3 * s.shear_displacement;
      if (every_mm) {
        if (u_mm < next_call - 1e-9) return false;
        while (next_call <= u_mm + 1e-9) next_call += *every_mm;
      }
      return says_stop(callback(self));
    } catch (...) {
      pending = std::current_exception();
      return true;
    }
  };
  self->use_threads();
  bool finished = false;
  {
    stepping.emplace(*self);  // lifted while on_row calls back into Python
    py::gil_scoped_release release;
    finished = self->engine_session().shear(until_mm ? std::optional<double>(1e-3 * *until_mm) : std::nullopt, on_row);
  }
  if (pending) std::rethrow_exception(pending);
  return finished;
}

}  // namespace

std::vector<std::string> overrides_of(const py::handle& overrides) {
  if (overrides.is_none()) return {};
  if (!py::isinstance<py::dict>(overrides))
    throw InputError("overrides: expected a dict of scene keys and values, such as {\"time.safety\": 0.1}");
  std::vector<std::string> out;
  for (const auto& [key, value] : overrides.cast<py::dict>())
    out.push_back(py::str(key).cast<std::string>() + "=" + toml_value(value));
  return out;
}

cli::RunOptions run_options(const std::string& scene, const std::vector<std::string>& overrides, const std::string& out,
                            int threads, bool figures, bool progress) {
  cli::RunOptions o;
  o.out_dir = out;
  o.threads = threads;
  o.progress = progress;
  o.figures = figures;
  o.scene_file = scene;
  o.overrides = overrides;
  return o;
}

void bind_engine(py::module_& m) {
  py::class_<PyWall>(m, "Wall", "A rigid wall of a Simulation or InterfaceShear, read and set in place.")
      .def_property_readonly("name", [](const PyWall& w) { return w.wall().name; })
      .def_property_readonly("index", [](const PyWall& w) { return w.index; })
      .def_property_readonly(
          "force", [](const PyWall& w) { return pair(w.wall().fx, w.wall().fy); },
          "The force the particles exert on the wall in the last force pass, N, (fx, fy).")
      .def_property(
          "velocity", [](const PyWall& w) { return pair(w.wall().vx, w.wall().vy); },
          [](const PyWall& w, const std::vector<double>& v) {
            if (v.size() != 2 || !std::isfinite(v[0]) || !std::isfinite(v[1]))
              throw InputError("velocity: expected two finite numbers (vx, vy), m/s");
            w.wall().vx = v[0], w.wall().vy = v[1];
          },
          "The prescribed velocity, m/s, (vx, vy): set it between steps (a servo in a callback, say).")
      .def_property_readonly(
          "displacement", [](const PyWall& w) { return pair(w.wall().displacement_x, w.wall().displacement_y); },
          "The translation since the start, m, (dx, dy).")
      .def_property_readonly(
          "points",
          [](const PyWall& w) {
            const Wall& wall = w.wall();
            py::array_t<double> a({static_cast<py::ssize_t>(wall.x.size()), py::ssize_t{2}});
            for (std::size_t k = 0; k < wall.x.size(); ++k)
              a.mutable_data()[2 * k] = wall.x[k], a.mutable_data()[2 * k + 1] = wall.y[k];
            return a;
          },
          "The polyline's points now, m, shape (n, 2); a new copy.")
      .def("__repr__",
           [](const PyWall& w) { return "<interphase.Wall " + std::to_string(w.index) + " '" + w.wall().name + "'>"; });

  py::class_<PySimulation, std::shared_ptr<PySimulation>> sim(
      m, "Simulation",
      "A generic scene (no [interface_shear]) stepped from Python: built, its time step chosen and its state "
      "checked as `interphase run` does. Open one with Simulation.from_file or Simulation.from_string.");
  sim.def_static(
         "from_file",
         [](const py::object& path, const py::handle& overrides, int threads) {
           const std::string file = py::str(py::module_::import("os").attr("fspath")(path));
           const scene::SceneSpec spec = cli::load_scene(file, overrides_of(overrides));
           return std::make_shared<PySimulation>(spec, threads);
         },
         py::arg("path"), py::arg("overrides") = py::none(), py::arg("threads") = 1,
         "Opens scene file `path` with `overrides` ({\"time.safety\": 0.1}, as --set) on `threads` OpenMP threads "
         "(0: OpenMP's default). InputError names the file, line or key of bad input.")
      .def_static(
          "from_string",
          [](const std::string& text, const py::object& base_dir, const py::handle& overrides, int threads) {
            const std::string dir = py::str(py::module_::import("os").attr("fspath")(base_dir));
            const scene::SceneSpec spec = cli::load_scene_text(text, dir, overrides_of(overrides));
            return std::make_shared<PySimulation>(spec, threads);
          },
          py::arg("text"), py::arg("base_dir") = ".", py::arg("overrides") = py::none(), py::arg("threads") = 1,
          "Opens a scene given as TOML text; its relative paths are taken from `base_dir`. Messages name it "
          "<string>.")
      .def(
          "step",
          [](const std::shared_ptr<PySimulation>& self, std::int64_t n) {
            return run_simulation(self, n, 0, py::none());
          },
          py::arg("n") = 1, "Takes n steps (the GIL released); returns n.")
      .def("run", &run_simulation, py::arg("steps") = py::none(), py::arg("every") = 0,
           py::arg("callback") = py::none(),
           "Takes `steps` steps (None: the scene's [time] length), calling callback(sim) after every `every` "
           "(1 when a callback is given without it); a callback returning False stops the run. Ctrl-C stops it "
           "between steps with KeyboardInterrupt, the state consistent. Returns the steps taken.")
      .def_property_readonly(
          "scene_steps", [](PySimulation& s) { return s.sim().scene_steps(); },
          "The steps of the scene's [time] table: what run() takes by default.")
      .def_property_readonly(
          "model", [](PySimulation& s) { return s.sim().model(); }, "The contact model bundle, described.")
      .def(
          "save_state",
          [](PySimulation& s) {
            s.check_idle();
            return py::bytes(s.sim().save_state());
          },
          "The whole state (particles, walls, contact springs, clock) as bytes, to restore_state() later.")
      .def(
          "restore_state",
          [](PySimulation& s, const py::bytes& state) {
            s.check_idle();
            try {
              s.sim().restore_state(std::string_view(state));
            } catch (const StateError& e) {
              throw InputError(std::string("restore_state: ") + e.what());
            }
          },
          py::arg("state"),
          "Continues from a state save_state() gave, bit for bit, on a simulation of the same contact model. "
          "InputError for bytes that are not such a state.");
  add_particle_access(sim);

  py::class_<PyInterfaceShear, std::shared_ptr<PyInterfaceShear>> shear(
      m, "InterfaceShear",
      "The interface shear test of an [interface_shear] scene, driven from Python: prepare(), then shear() in as "
      "many calls as wanted. It writes the run directory `out` as `interphase run` does.");
  shear
      .def_static("from_file", &open_shear, py::arg("path"), py::arg("overrides") = py::none(),
                  py::arg("out") = py::none(), py::arg("threads") = 1, py::arg("figures") = false,
                  py::arg("progress") = false,
                  "Opens the test of scene file `path` with `overrides` (as --set), writing into directory `out` "
                  "(None: a temporary directory removed with the object). figures: draw the run's figures at the "
                  "end; progress: the command line's progress line on stderr.")
      .def(
          "prepare",
          [](const std::shared_ptr<PyInterfaceShear>& self) {
            self->use_threads();
            std::exception_ptr pending;  // the Python error a signal raised, raised once the preparation stops
            const auto interrupted = [&] {
              py::gil_scoped_acquire gil;
              if (PyErr_CheckSignals() == 0) return false;
              pending = std::make_exception_ptr(py::error_already_set());
              return true;
            };
            try {
              const Particles::Stepping stepping(*self);
              py::gil_scoped_release release;
              self->engine_session().prepare(interrupted);
            } catch (const cli::PreparationInterrupted&) {
              if (pending) std::rethrow_exception(pending);
              throw;
            }
          },
          "Prepares the sample (radius expansion and consolidation under the normal stress) and writes the start of "
          "shearing. The GIL is released. Ctrl-C stops it within a few thousand steps with KeyboardInterrupt; the "
          "half-made sample is then lost, and the test must be opened again.")
      .def("shear", &shear_test, py::arg("until_mm") = py::none(), py::arg("every_mm") = py::none(),
           py::arg("callback") = py::none(),
           "Shears on to until_mm of shear displacement (None: the scene's end), stopping at the first row of the "
           "series at or beyond it, and calls callback(test) at the first row past each multiple of every_mm (every "
           "row without it); a callback returning False stops there, short of the end. Returns True once the shear is "
           "finished (the "
           "run's summary.json, bands and figures are then written). Ctrl-C stops at the next row with "
           "KeyboardInterrupt; a stop short of the end leaves a checkpoint that `interphase run --resume OUT` "
           "finishes.")
      .def_property_readonly(
          "series", [](PyInterfaceShear& t) { return series_of(t.session().series_csv()); },
          "The columns of series.csv so far, a dict of arrays.")
      .def(
          "summary",
          [](PyInterfaceShear& t) { return py::module_::import("json").attr("loads")(t.session().summary_json()); },
          "summary.json as a dict: the finished run's, or the run's so far.")
      .def_property_readonly(
          "shear_displacement_mm", [](PyInterfaceShear& t) { return 1e3 * t.session().shear_displacement(); },
          "The shear displacement reached, mm.")
      .def_property_readonly("prepared", [](PyInterfaceShear& t) { return t.session().prepared(); })
      .def_property_readonly("finished", [](PyInterfaceShear& t) { return t.session().finished(); })
      .def_property_readonly("out", &PyInterfaceShear::out, "The run directory.");
  add_particle_access(shear);
}

}  // namespace interphase::python
