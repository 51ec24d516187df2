// A plain, validated description of a generic scene (materials, friction pairs, particles,
// walls, time and output settings), as read from a scene file; the engine is built from it.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "interface_shear_spec.hpp"

namespace interphase::scene {

enum class RollingModel { none, epsd };
enum class MassModel { sphere, disk };

/// [model]: which contact slots are switched on and the global body forces.
struct ModelSpec {
  RollingModel rolling = RollingModel::none;
  double damping_normal = 0.0;      ///< critical damping ratio, normal
  double damping_tangential = 0.0;  ///< critical damping ratio, tangential (and rolling)
  /// Coefficient of restitution in (0, 1]; when set, both damping ratios are derived from it by
  /// the standard Hertz relation and the two ratios above must be left at zero.
  std::optional<double> restitution;
  std::array<double, 2> gravity{0.0, 0.0};  ///< m/s^2
  double thickness = 0.0;                   ///< out-of-plane thickness for stresses, m; 0 = one mean diameter
  MassModel mass = MassModel::sphere;
};

/// [[materials]]
struct MaterialSpec {
  std::string name;
  double density = 0.0;        ///< kg/m^3
  double shear_modulus = 0.0;  ///< Pa
  double poisson = 0.0;        ///< -
};

/// [[friction]]: one unordered pair of materials (indices into SceneSpec::materials).
struct FrictionSpec {
  std::size_t material_a = 0;
  std::size_t material_b = 0;
  double sliding = 0.0;  ///< Coulomb coefficient mu
  double rolling = 0.0;  ///< rolling friction mu_r (limit moment mu_r R* F_n)
};

/// [[particles]] or one row of [particles_file].
struct ParticleSpec {
  std::int64_t id = 0;
  double x = 0.0, y = 0.0, radius = 0.0;
  double vx = 0.0, vy = 0.0, omega = 0.0;
  std::size_t material = 0;  ///< index into SceneSpec::materials
};

/// [[walls]]: a rigid polyline moving at a prescribed velocity.
struct WallSpec {
  std::string name;  ///< optional; "wall-<n>" when not given
  std::vector<std::array<double, 2>> points;
  std::size_t material = 0;
  std::array<double, 2> velocity{0.0, 0.0};
};

/// [time]
struct TimeSpec {
  std::optional<double> dt;        ///< absent = "auto"
  double safety = 0.2;             ///< fraction of the critical step used by "auto"
  std::optional<double> duration;  ///< exactly one of duration and steps is set
  std::optional<std::int64_t> steps;
  /// Largest contact force expected, N, that sets the stiffness of the "auto" time step;
  /// absent = estimated from gravity and the fastest particle or wall.
  std::optional<double> working_force;
};

/// [neighbours]
struct NeighbourSpec {
  std::optional<double> skin;  ///< m; absent = "auto" (0.2 mean diameters)
  int reorder_every = 20;      ///< neighbour rebuilds between reorderings by cell; 0 = never
};

/// [output]
struct OutputSpec {
  std::int64_t every = 10;  ///< steps between rows of trajectory.csv
  bool trajectory = true;
  std::int64_t snapshot_every = 0;  ///< steps between snapshots; 0 = initial and final only
  bool contacts = false;            ///< NAME-contacts.csv beside each snapshot
  bool vtk = false;                 ///< a ParaView frame at each snapshot (paraview/, run.pvd)
};

/// What to do with a listed packing whose grains overlap deeper than allowed at the start.
enum class InitialOverlaps {
  refuse,  ///< bad input: released at once, the contact would throw its grains apart
  warn,    ///< a packing meant to relax: say so and run
};

/// [initial_state]: how the listed packing is judged before the run begins.
struct InitialStateSpec {
  double max_overlap_fraction = 0.1;  ///< the deepest overlap allowed, of the smaller radius of its contact
  InitialOverlaps overlaps = InitialOverlaps::refuse;
};

struct SceneSpec {
  std::filesystem::path source;  ///< the scene file it was read from
  ModelSpec model;
  std::vector<MaterialSpec> materials;
  std::vector<FrictionSpec> friction;
  std::vector<ParticleSpec> particles;
  std::vector<WallSpec> walls;
  TimeSpec time;
  NeighbourSpec neighbours;
  OutputSpec output;
  InitialStateSpec initial_state;
  /// Set for an interface shear test: it builds its own materials, particles and walls, and
  /// the generic tables above stay empty.
  std::optional<InterfaceShearSpec> interface_shear;
};

}  // namespace interphase::scene
