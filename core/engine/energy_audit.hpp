// The energy audit: a run whose kinetic energy exceeds all the energy it has been given has
// gone numerically unstable, whatever its overlaps say.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <sstream>

#include "../error.hpp"
#include "particle_store.hpp"
#include "world.hpp"

namespace interphase {

/// Balances a World's kinetic energy against what could have supplied it: the kinetic and
/// elastic energy at the start, the potential energy gravity has released since, and the work
/// of the moving walls. Damping and friction only take energy away, so a stable run keeps
/// KE <= supplied; above the critical step the integrator itself makes energy, and KE grows
/// past it however far apart the particles fly (a step ten times too long ejects grains
/// without any overlap growing). The margin `factor` (2) covers the integrator's small
/// energy error at a stable step; rotation energy counts with the kinetic.
class EnergyAudit {
 public:
  template <class World>
  explicit EnergyAudit(const World& w, double factor = 2.0) : factor_(factor) {
    const auto e = w.energy();
    supplied_at_start_ = e.kinetic() + e.elastic_normal + e.elastic_tangential;
    gravity_at_start_ = e.gravity_potential;
    work_at_start_ = w.wall_work();
  }

  /// Energy the run has been given so far, J, for `w` whose energies are `e`.
  template <class World>
  [[nodiscard]] double supplied(const World& w, const EnergyReport& e) const {
    return supplied_at_start_ + std::max(0.0, gravity_at_start_ - e.gravity_potential) +
           std::max(0.0, w.wall_work() - work_at_start_);
  }

  /// Throws InstabilityError naming the step, the fastest particle and the time step when
  /// the kinetic energy exceeds `factor` times the energy supplied.
  template <class World>
  void check(const World& w) const {
    const EnergyReport e = w.energy();
    const double kinetic = e.kinetic();
    const double given = supplied(w, e);
    if (!(kinetic > factor_ * given + 1e-300)) return;
    const auto& s = w.particles();
    const auto* vx = s.template data<field::VX>();
    const auto* vy = s.template data<field::VY>();
    std::size_t fastest = 0;
    for (std::size_t k = 1; k < w.size(); ++k)
      if (std::hypot(vx[k], vy[k]) > std::hypot(vx[fastest], vy[fastest])) fastest = k;
    std::ostringstream m;
    m << "step " << w.steps() << ": the kinetic energy " << kinetic << " J exceeds " << factor_
      << " times all the energy the run has been given (" << given
      << " J: kinetic and elastic at the start, released by gravity, work of the walls); the fastest is particle "
      << s.template data<field::Id>()[fastest] << " at " << std::hypot(vx[fastest], vy[fastest]) << " m/s ("
      << s.template data<field::X>()[fastest] << ", " << s.template data<field::Y>()[fastest]
      << "). The integrator is making energy: the time step " << w.time_step()
      << " s is above the critical step of the contacts (" << w.current_mode_steps().critical()
      << " s now): lower time.safety or set a smaller time.dt";
    throw InstabilityError(m.str());
  }

 private:
  double factor_;
  double supplied_at_start_ = 0.0, gravity_at_start_ = 0.0, work_at_start_ = 0.0;
};

}  // namespace interphase
