// The plain description of an interface shear test ([interface_shear] of a scene file):
// box, rough surface, sample, materials, loading and numerics, with the paper's defaults.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "../../kernels/mass_model.hpp"
#include "surface.hpp"

namespace interphase::scene {

enum class SurfaceKind { regular, irregular, measured };

/// The rough section of the lower boundary, in D50 units as in Table 3.1.
/// Which part of the rough section stands level with the dead zones: the valleys (the
/// paper's box, the asperities rise R_t above the dead zones, so the leading tooth pushes the
/// sample like a blade) or the tips (the asperities cut into the sample below the dead zones).
enum class SurfaceDatum { valleys, tips };

struct SurfaceSpec {
  SurfaceKind kind = SurfaceKind::regular;
  SurfaceDatum datum = SurfaceDatum::valleys;
  double rt_d50 = 1.0;  ///< asperity height R_t / D50 (mean, for irregular)
  double sw_d50 = 2.0;  ///< asperity width S_w / D50
  double sr_d50 = 0.0;  ///< spacing between asperities S_r / D50
  double apex = 0.5;    ///< peak position across an asperity's base (0.5: symmetric)
  double height_spread = 0.5, width_spread = 0.5, spacing_spread = 0.5, skew = 0.6;  ///< irregular
  std::uint64_t seed = 1;                                                            ///< irregular
  Profile measured;  ///< measured profile (m), for SurfaceKind::measured
};

/// [interface_shear]: everything the test needs. Lengths in m, stresses in Pa.
struct InterfaceShearSpec {
  static constexpr double default_safety = 0.4;  ///< the default time step, as a fraction of the critical step

  // Box (Figure 3.2a).
  double length = 0.128;
  double height = 0.028;
  double dead_zone = 0.020;
  SurfaceSpec surface;
  // Sample.
  double d_min = 0.35e-3, d_max = 1.05e-3;  ///< diameters uniform in [d_min, d_max]
  std::uint64_t seed = 1;
  double target_porosity = 0.12;
  // Materials and contacts (section 3.3.1).
  double density = 2650.0, shear_modulus = 29.0e9, poisson = 0.3;
  MassModel mass = MassModel::disk;  ///< disk: pi r^2 rho (a disk 1 m thick, PFC2D's); sphere: 4/3 pi r^3 rho
  /// The engine's precision policy (core/engine/precision.hpp): double, or mixed (float pair
  /// arithmetic after double position differences).
  enum class Precision { double_precision, mixed } precision = Precision::double_precision;
  double skin_d50 = 0.1;  ///< neighbour skin in D50: pairs closer than r_i + r_j + skin are listed
  double friction_particles = 0.5;
  /// The paper's "particle to surface asperity friction coefficient 0.05": the faces of the
  /// rough section are nearly frictionless, so the interface resists by the asperities' slopes
  /// (a face at 11 degrees, surface B's, then mobilises about tan(11 + 3) = 0.25; the paper
  /// reports 0.215) and, on steep ones, by the grains locked in the valleys.
  double friction_surface = 0.05;
  double friction_walls = 0.9;  ///< top and side walls (the paper's particle-boundary 0.9)
  double friction_dead_zone = 0.0;
  double friction_preparation = 0.05;  ///< all contacts during radius expansion
  /// mu_r of the EPSD model. The paper (Wang et al. 2004's model) gives no value; 0.15 makes
  /// Simulation A's first peak 0.57 against the paper's 0.58 (0.48 at 0.1, 0.61 at 0.2).
  double rolling_friction = 0.15;
  bool rolling = true;  ///< rolling resistance (EPSD) on
  double damping_normal = 1.0, damping_tangential = 1.0;
  /// Out-of-plane thickness that turns stresses into forces, m; 0 = one D50. The paper's model
  /// is PFC2D's: disks of unit thickness (1 m, with disk masses below), which at 100 kPa press
  /// on each other 1/D50 = 1,430 times harder than disks one D50 thick. Hertz overlaps grow
  /// with that force, and with them the packing density (porosity 0.12) and the softness the
  /// paper's stress-displacement curves show (docs/guide/interface-shear.md).
  double thickness = 1.0;
  double density_scaling = 1.0;
  // Loading.
  double normal_stress = 100.0e3;
  std::optional<double> shear_velocity;  ///< m/s; absent = from target_inertial_number
  double target_inertial_number = 5.0e-4;
  double quasi_static_limit = 1.0e-3;
  double shear_displacement = 6.3e-3;
  std::vector<double> snapshot_displacements{0.5e-3, 0.7e-3, 1.0e-3, 1.5e-3, 2.0e-3, 2.5e-3, 3.0e-3, 4.0e-3, 6.3e-3};
  int columns = 16;
  double column_width_d50 = 2.0;
  // Numerics.
  double safety = default_safety;    ///< time step as a fraction of the damped critical step at the working load
  double output_interval = 0.01e-3;  ///< shear displacement between rows of series.csv, m
  double checkpoint_minutes = 10.0;  ///< wall time between checkpoints while shearing; 0 = none
  /// Frames of figures/shear.mp4, evenly spaced from the start to the end of the shear
  /// (written when the run draws its figures); 0 = no animation.
  int frames = 100;
  double servo_relaxation = 0.5;  ///< alpha of the servo: fraction of the stress error corrected in its time constant
  // Preparation.
  double expected_porosity = 0.13;              ///< what preparation reaches when target_porosity cannot be
  double growth_porosity = 0.32;                ///< the grains grow to full size in a box this loose
  double initial_radius_fraction = 0.6;         ///< radii start at this fraction of their size
  double growth_per_step = 2.0e-5;              ///< relative radius growth per step before the grains jam
  double jamming_stress_fraction = 0.05;        ///< the grains count as jammed at this fraction of the target stress
  double preparation_inertial_number = 1.0e-2;  ///< growth rate once jammed, and the servo's speed cap then
  double expansion_stress_factor = 5.0;         ///< expansion stops early at this multiple of the target stress
  double consolidation_tolerance = 0.01;        ///< |sigma - target| / target to accept consolidation
  double unbalanced_force_limit = 0.02;         ///< mean unbalanced force / mean contact force
  /// The run stops (exit status 3) when an overlap exceeds this fraction of the smaller radius:
  /// past it Hertz's law describes nothing. With unit-thickness disks, single contacts at the
  /// leading asperity reach half the radius in a stable run.
  double max_overlap_fraction = 0.9;
  std::int64_t max_preparation_steps = 800000;  // an upper bound: preparation stops once it has settled

  [[nodiscard]] double d50() const noexcept { return 0.5 * (d_min + d_max); }
  [[nodiscard]] double out_of_plane() const noexcept { return thickness > 0.0 ? thickness : d50(); }
};

}  // namespace interphase::scene
