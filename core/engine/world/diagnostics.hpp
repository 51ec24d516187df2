// World's diagnostics: the energies of a state, the health check, the critical steps of the
// current contacts (the stiffness monitor) and those expected at a working force (the time
// step's plan), and the touching contacts seen whole. They read the state and change nothing.
// Part of World (core/engine/world.hpp, which includes this file after the class).
#pragma once

namespace interphase {

template <class Model, PrecisionPolicy Precision>
inline EnergyReport World<Model, Precision>::energy() const {
  constexpr std::size_t block = 1024;
  const std::size_t n = size(), pairs = neighbours_.size();
  const std::size_t particle_blocks = (n + block - 1) / block, pair_blocks = (pairs + block - 1) / block;
  std::vector<EnergyReport> part(particle_blocks + pair_blocks);
  const auto range = [&](std::size_t b, std::size_t end) {
    return IndexRange{b * block, std::min(end, (b + 1) * block)};
  };
#pragma omp parallel for schedule(static) if (std::max(n, pairs) >= parallel_threshold)
  for (std::size_t b = 0; b < part.size(); ++b)
    part[b] = b < particle_blocks ? particle_energy(range(b, n)) : pair_energy(range(b - particle_blocks, pairs));
  EnergyReport e;
  for (const EnergyReport& p : part) e += p;
  for_each_touching_wall([&](const WallContact& c, std::size_t i, const SegmentContact& g) {
    const double radius = store_.template data<field::Radius>()[i];
    add_elastic_energy(e, wall_pair_params(c, i), g.overlap, radius, c.spring_t);
  });
  return e;
}

template <class Model, PrecisionPolicy Precision>
inline double World<Model, Precision>::max_overlap_ratio() const {
  const std::size_t pairs = neighbours_.size();
  std::uint64_t worst = 0;
#pragma omp parallel reduction(max : worst) if (pairs >= parallel_threshold)
  {
    const IndexRange share = thread_share(pairs);
    worst = with_kernel_isa([&]() INTERPHASE_ALWAYS_INLINE { return overlap_ratio_bits(share); });
  }
  double deepest = std::bit_cast<double>(worst);
  const auto* r = store_.template data<field::Radius>();
  for_each_touching_wall([&](const WallContact&, std::size_t i, const SegmentContact& g) {
    deepest = std::max(deepest, g.overlap / r[i]);
  });
  return deepest;
}

template <class Model, PrecisionPolicy Precision>
inline ModeSteps World<Model, Precision>::current_mode_steps() const {
  const std::size_t pairs = neighbours_.size();
  constexpr double none = std::numeric_limits<double>::infinity();
  double normal = none, tangential = none, rolling = none;
#pragma omp parallel reduction(min : normal, tangential, rolling) if (pairs >= parallel_threshold)
  {
    ModeSteps mine;
    for_each_touching_pair(thread_share(pairs), [&](std::size_t k, std::size_t i, std::size_t j, double overlap) {
      mine.take_smaller(modes_of(pair_contact(k, i, j, overlap)));
    });
    normal = mine.normal;
    tangential = mine.tangential;
    rolling = mine.rolling;
  }
  ModeSteps worst{normal, tangential, rolling};
  for_each_touching_wall([&](const WallContact& c, std::size_t i, const SegmentContact& g) {
    worst.take_smaller(modes_of(wall_contact(c, i, g)));
  });
  return worst;
}

template <class Model, PrecisionPolicy Precision>
inline ModeSteps World<Model, Precision>::mode_steps_at_force(double force) const {
  ModeSteps worst;
  const std::size_t nm = materials_.size();
  std::vector<double> rmin(nm, std::numeric_limits<double>::infinity()), rmax(nm, 0.0);
  const auto* r = store_.template data<field::Radius>();
  const auto* mat = store_.template data<field::Material>();
  for (std::size_t k = 0; k < size(); ++k) {
    const auto m = static_cast<std::size_t>(mat[k]);
    rmin[m] = std::min(rmin[m], r[k]);
    rmax[m] = std::max(rmax[m], r[k]);
  }
  auto body = [&](std::size_t m, double radius, double lever) {
    const MassProperties mp = mass_properties(mass_model_, radius, materials_[m].density);
    return ContactBody{1.0 / mp.mass, Model::needs_rotation ? 1.0 / mp.inertia : 0.0, lever};
  };
  auto consider = [&](const PairParams& p, std::size_t ma, double ra, std::size_t mb, double rb, bool wall) {
    const double r_eff = wall ? ra : ra * rb / (ra + rb);
    const double overlap = hertz_overlap_at_force(force, p.e_star, r_eff);
    const ContactBody bi = body(ma, ra, ra - (wall ? overlap : 0.5 * overlap));
    const ContactBody bj = wall ? ContactBody{} : body(mb, rb, rb - 0.5 * overlap);
    worst.take_smaller(modes_of(p, std::sqrt(r_eff * overlap), r_eff, bi, bj));
  };
  for (std::size_t a = 0; a < nm; ++a) {
    if (rmax[a] == 0.0) continue;
    for (std::size_t b = a; b < nm; ++b) {
      if (rmax[b] == 0.0) continue;
      for (const double ra : {rmin[a], rmax[a]})
        for (const double rb : {rmin[b], rmax[b]}) consider(table_(a, b), a, ra, b, rb, false);
    }
    for (const auto& w : walls_)
      for (const auto wm : w.segment_material)
        for (const double ra : {rmin[a], rmax[a]})
          consider(table_(a, static_cast<std::size_t>(wm)), a, ra, 0, 0.0, true);
  }
  return worst;
}

template <class Model, PrecisionPolicy Precision>
inline double World<Model, Precision>::estimated_working_force() const {
  const auto* x = store_.template data<field::X>();
  const auto* y = store_.template data<field::Y>();
  const auto* vx = store_.template data<field::VX>();
  const auto* vy = store_.template data<field::VY>();
  const auto* r = store_.template data<field::Radius>();
  const ParticleMasses masses = particle_masses();
  double speed = 0.0, weight = 0.0, mean_d = 0.0, mmin = std::numeric_limits<double>::infinity();
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  const double g = std::hypot(gravity_[0], gravity_[1]);
  for (std::size_t k = 0; k < size(); ++k) {
    double v = std::hypot(vx[k], vy[k]);
    if constexpr (Model::needs_rotation) v += std::abs(store_.template data<field::Omega>()[k]) * r[k];
    speed = std::max(speed, v);
    const double m = masses.mass(k);
    weight += g * m;
    mean_d += 2.0 * r[k];
    mmin = std::min(mmin, m);
    x0 = std::min(x0, x[k] - r[k]);
    x1 = std::max(x1, x[k] + r[k]);
    y0 = std::min(y0, y[k] - r[k]);
    y1 = std::max(y1, y[k] + r[k]);
  }
  if (size() == 0) return 0.0;
  mean_d /= static_cast<double>(size());
  for (const auto& w : walls_) {
    speed = std::max(speed, 2.0 * std::hypot(w.vx, w.vy));
    for (std::size_t p = 0; p < w.points(); ++p) {
      x0 = std::min(x0, w.x[p]);
      x1 = std::max(x1, w.x[p]);
      y0 = std::min(y0, w.y[p]);
      y1 = std::max(y1, w.y[p]);
    }
  }
  double height = 0.0, width = x1 - x0;
  if (g > 0.0) {
    // Extent along gravity and across it.
    const double ux = gravity_[0] / g, uy = gravity_[1] / g;
    height = std::abs(ux * (x1 - x0)) + std::abs(uy * (y1 - y0));
    width = std::abs(uy * (x1 - x0)) + std::abs(ux * (y1 - y0));
    speed = std::max(speed, std::sqrt(2.0 * g * height));
  }
  double e_max = 0.0, r_max = 0.0;
  for (const auto& p : table_.entries()) e_max = std::max(e_max, p.e_star);
  for (std::size_t k = 0; k < size(); ++k) r_max = std::max(r_max, r[k]);
  const double m_eff = 0.5 * mmin;
  const double r_eff = r_max;
  const double impact_overlap = hertz_impact_overlap(speed, m_eff, e_max, r_eff);
  const double impact = 4.0 / 3.0 * e_max * std::sqrt(r_eff) * std::pow(impact_overlap, 1.5);
  const double columns = std::max(1.0, width / std::max(mean_d, 1e-300));
  return std::max(impact, 3.0 * weight / columns);
}

template <class Model, PrecisionPolicy Precision>
inline double World<Model, Precision>::rayleigh_step() const {
  double dt = std::numeric_limits<double>::infinity();
  const auto* r = store_.template data<field::Radius>();
  const auto* mat = store_.template data<field::Material>();
  for (std::size_t k = 0; k < size(); ++k) {
    const auto& m = materials_[static_cast<std::size_t>(mat[k])];
    dt = std::min(dt, rayleigh_time_step(r[k], m.density, m.shear_modulus, m.poisson));
  }
  return dt;
}

template <class Model, PrecisionPolicy Precision>
inline double World<Model, Precision>::check_health(double max_overlap_fraction) const {
  const auto* x = store_.template data<field::X>();
  const auto* y = store_.template data<field::Y>();
  const auto* vx = store_.template data<field::VX>();
  const auto* vy = store_.template data<field::VY>();
  const auto* id = store_.template data<field::Id>();
  for (std::size_t k = 0; k < size(); ++k) {
    if (!std::isfinite(x[k]) || !std::isfinite(y[k]) || !std::isfinite(vx[k]) || !std::isfinite(vy[k])) {
      std::ostringstream s;
      s << "step " << steps_ << ": particle " << id[k] << " has a non-finite position or velocity; "
        << "the time step " << dt_ << " s is likely above the critical step (" << current_mode_steps().critical()
        << " s for the current contacts): lower time.safety or set a smaller time.dt";
      throw InstabilityError(s.str());
    }
  }
  const double worst = max_overlap_ratio();
  if (worst > max_overlap_fraction) {
    const auto deepest = deepest_contact();
    const auto* r = store_.template data<field::Radius>();
    std::ostringstream s;
    s << "step " << steps_ << ": an overlap reached " << worst << " of the smaller radius of its contact (limit "
      << max_overlap_fraction << "): particle " << id[deepest->i] << " (r = " << r[deepest->i] << " m at "
      << x[deepest->i] << ", " << y[deepest->i] << ")";
    if (deepest->wall >= 0)
      s << " against wall " << deepest->wall << " (" << walls_[static_cast<std::size_t>(deepest->wall)].name << ")";
    else
      s << " and particle " << id[deepest->j] << " (r = " << r[deepest->j] << " m)";
    s << "; the critical step of the current contacts is " << current_mode_steps().critical()
      << " s against dt = " << dt_
      << " s: lower time.safety or dt if that is close, else the load crushes the grains (softer than the forces on "
         "them)";
    throw InstabilityError(s.str());
  }
  return worst;
}

template <class Model, PrecisionPolicy Precision>
inline ModeSteps World<Model, Precision>::modes_of(const TouchingContact& c) const {
  return modes_of(c.params, std::sqrt(c.r_eff * c.overlap), c.r_eff, c.body_i, c.body_j);
}

template <class Model, PrecisionPolicy Precision>
inline auto World<Model, Precision>::deepest_contact() const -> std::optional<TouchingContact> {
  std::optional<TouchingContact> deepest;
  for_each_contact([&](const TouchingContact& c) {
    if (!deepest || c.overlap / c.r_min > deepest->overlap / deepest->r_min) deepest = c;
  });
  return deepest;
}

template <class Model, PrecisionPolicy Precision>
template <class F>
inline void World<Model, Precision>::for_each_contact(F&& f) const {
  for_each_touching_pair({0, neighbours_.size()}, [&](std::size_t k, std::size_t i, std::size_t j, double overlap) {
    f(pair_contact(k, i, j, overlap));
  });
  for_each_touching_wall(
      [&](const WallContact& c, std::size_t i, const SegmentContact& g) { f(wall_contact(c, i, g)); });
}

template <class Model, PrecisionPolicy Precision>
inline std::vector<ContactRecord> World<Model, Precision>::contacts() const {
  if (!initialised_ || !pair_results_current_)
    throw std::logic_error(initialised_ ? "World::contacts: the neighbour lists were refreshed since the last force "
                                          "pass; step first"
                                        : "World::contacts: no force pass yet; initialise() or step first");
  const auto* x = store_.template data<field::X>();
  const auto* y = store_.template data<field::Y>();
  const auto* r = store_.template data<field::Radius>();
  const auto* id = store_.template data<field::Id>();
  const auto* mat = store_.template data<field::Material>();
  // The kernels' forces carry kernel_real's rounding: the Coulomb cap is met to a few of its
  // units, not exactly, once the force is projected back on the normal.
  constexpr double cap_tolerance = 64.0 * std::numeric_limits<kernel_real>::epsilon();
  const auto at_cap = [&](double ft, double fn, double mu) {
    return std::abs(ft) >= (1.0 - cap_tolerance) * mu * std::max(fn, 0.0);
  };
  std::vector<ContactRecord> out;
  for_each_touching_pair({0, neighbours_.size()}, [&](std::size_t k, std::size_t i, std::size_t j, double overlap) {
    const double dx = x[j] - x[i], dy = y[j] - y[i];
    const double d = std::sqrt(dx * dx + dy * dy);
    ContactRecord c;
    c.nx = dx / d;
    c.ny = dy / d;
    const double fx = pair_fx_[k], fy = pair_fy_[k];
    c.fn = fx * c.nx + fy * c.ny;
    c.ft = -fx * c.ny + fy * c.nx;
    c.x = x[i] + (r[i] - 0.5 * overlap) * c.nx;
    c.y = y[i] + (r[i] - 0.5 * overlap) * c.ny;
    c.overlap = overlap;
    c.i = id[i];
    c.j = id[j];
    // Seen from the other side, n and t turn over and so does the force: fn and ft stay.
    if (c.j < c.i) {
      std::swap(c.i, c.j);
      c.nx = -c.nx;
      c.ny = -c.ny;
    }
    c.sliding = at_cap(
        c.ft, c.fn,
        Model::has_friction ? table_(static_cast<std::size_t>(mat[i]), static_cast<std::size_t>(mat[j])).sliding : 0.0);
    out.push_back(c);
  });
  for_each_touching_wall([&](const WallContact& w, std::size_t i, const SegmentContact& g) {
    ContactRecord c;
    c.i = id[i];
    c.j = -1 - static_cast<std::int64_t>(w.wall);
    c.x = g.px;
    c.y = g.py;
    c.nx = g.nx;
    c.ny = g.ny;
    c.fn = w.fx * g.nx + w.fy * g.ny;
    c.ft = -w.fx * g.ny + w.fy * g.nx;
    c.overlap = g.overlap;
    c.sliding = at_cap(c.ft, c.fn, Model::has_friction ? wall_pair_params(w, i).sliding : 0.0);
    out.push_back(c);
  });
  std::sort(out.begin(), out.end(), [](const ContactRecord& a, const ContactRecord& b) {
    return std::tie(a.i, a.j, a.x, a.y) < std::tie(b.i, b.j, b.x, b.y);
  });
  return out;
}

template <class Model, PrecisionPolicy Precision>
inline double World<Model, Precision>::friction_stiffness(const PairParams& p, double s) {
  if constexpr (Model::has_friction) return Model::tangential_slot::stiffness(p, s);
  return 0.0;
}

template <class Model, PrecisionPolicy Precision>
inline double World<Model, Precision>::rolling_stiffness(const PairParams& p, double s, double r_eff) {
  if constexpr (Model::has_rolling)
    return Model::rolling_slot::stiffness(p, Model::normal_slot::stiffness(p, s), r_eff);
  return 0.0;
}

/// The critical steps of one contact's modes at s = sqrt(R* d), with the dashpots the
/// model gives them (the same coefficients the kernels use).
template <class Model, PrecisionPolicy Precision>
inline ModeSteps World<Model, Precision>::modes_of(const PairParams& p, double s, double r_eff, const ContactBody& bi,
                                                   const ContactBody& bj) const {
  const double k_n = Model::normal_slot::stiffness(p, s);
  const double k_t = friction_stiffness(p, s);
  const double k_r = rolling_stiffness(p, s, r_eff);
  ModeDashpots c;
  if constexpr (Model::has_damping) {
    const double m_eff = 1.0 / (bi.inv_mass + bj.inv_mass);
    c.normal = model_.damping.normal(m_eff, k_n);
    if constexpr (Model::has_friction) c.tangential = model_.damping.tangential(m_eff, k_t);
    if constexpr (Model::has_rolling) {
      // I_r as the kernels form it (Ai et al. 2011, Eq. 15); a wall adds no inertia.
      auto about_contact = [](const ContactBody& b) {
        return b.inv_inertia > 0.0 ? 1.0 / b.inv_inertia + b.lever * b.lever / b.inv_mass : 0.0;
      };
      const double ii = about_contact(bi), ij = about_contact(bj);
      const double i_roll = ij > 0.0 ? ii * ij / (ii + ij) : ii;
      c.rolling = 2.0 * model_.damping.ratio_tangential * std::sqrt(i_roll * k_r);
    }
  }
  return contact_mode_steps(k_n, k_t, k_r, bi, bj, c);
}

/// Listed pair k of particles i and j, overlapping by `overlap` > 0, whole.
template <class Model, PrecisionPolicy Precision>
inline auto World<Model, Precision>::pair_contact(std::size_t k, std::size_t i, std::size_t j, double overlap) const
    -> TouchingContact {
  const auto* r = store_.template data<field::Radius>();
  const auto* mat = store_.template data<field::Material>();
  return {table_(static_cast<std::size_t>(mat[i]), static_cast<std::size_t>(mat[j])),
          overlap,
          r[i] * r[j] / (r[i] + r[j]),
          std::min(r[i], r[j]),
          Model::has_friction ? neighbours_.spring_t()[k] : 0.0,
          Model::has_rolling ? neighbours_.spring_r()[k] : 0.0,
          body_of(i, r[i] - 0.5 * overlap),
          body_of(j, r[j] - 0.5 * overlap),
          -1,
          i,
          j};
}

/// Wall contact c of particle i, touching as g says, whole.
template <class Model, PrecisionPolicy Precision>
inline auto World<Model, Precision>::wall_contact(const WallContact& c, std::size_t i, const SegmentContact& g) const
    -> TouchingContact {
  const double radius = store_.template data<field::Radius>()[i];
  return {wall_pair_params(c, i),         g.overlap,     radius, radius, c.spring_t, c.spring_r,
          body_of(i, radius - g.overlap), ContactBody{}, c.wall, i,      i};
}

/// pair(k, i, j, overlap) for every listed pair k in `pairs` whose particles i and j touch
/// (overlap > 0), in order, nothing built for them.
template <class Model, PrecisionPolicy Precision>
template <class Pair>
inline void World<Model, Precision>::for_each_touching_pair(IndexRange pairs, Pair&& pair) const {
  const auto* x = store_.template data<field::X>();
  const auto* y = store_.template data<field::Y>();
  const auto* r = store_.template data<field::Radius>();
  const std::int32_t* pi = neighbours_.i();
  const std::int32_t* pj = neighbours_.j();
  for (std::size_t k = pairs.begin; k < pairs.end; ++k) {
    const auto i = static_cast<std::size_t>(pi[k]), j = static_cast<std::size_t>(pj[k]);
    const double overlap = pair_overlap(x, y, r, i, j);
    if (overlap > 0.0) pair(k, i, j, overlap);
  }
}

/// wall(c, i, g) for every wall contact c whose feature touches its particle i (g: where
/// and how deep), nothing built for them.
template <class Model, PrecisionPolicy Precision>
template <class WallTouch>
inline void World<Model, Precision>::for_each_touching_wall(WallTouch&& wall) const {
  const auto* x = store_.template data<field::X>();
  const auto* y = store_.template data<field::Y>();
  const auto* r = store_.template data<field::Radius>();
  for (const auto& c : wall_contacts_) {
    const auto i = static_cast<std::size_t>(index_of_tag(c.tag));
    SegmentContact g;
    if (wall_feature_contact(walls_[static_cast<std::size_t>(c.wall)], c.feature, x[i], y[i], r[i], g)) wall(c, i, g);
  }
}

/// How far particles i and j overlap (negative: the gap between them).
template <class Model, PrecisionPolicy Precision>
INTERPHASE_ALWAYS_INLINE inline double World<Model, Precision>::pair_overlap(const double* x, const double* y,
                                                                             const double* r, std::size_t i,
                                                                             std::size_t j) noexcept {
  const double dx = x[j] - x[i], dy = y[j] - y[i];
  return r[i] + r[j] - std::sqrt(dx * dx + dy * dy);
}

/// The constants of wall contact `c` of particle `i`: its material against the touched
/// segment's.
template <class Model, PrecisionPolicy Precision>
inline PairParams World<Model, Precision>::wall_pair_params(const WallContact& c, std::size_t i) const noexcept {
  const Wall& w = walls_[static_cast<std::size_t>(c.wall)];
  return table_(static_cast<std::size_t>(store_.template data<field::Material>()[i]),
                static_cast<std::size_t>(w.segment_material[owner_segment(w, c.feature)]));
}

template <class Model, PrecisionPolicy Precision>
inline ContactBody World<Model, Precision>::body_of(std::size_t k, double lever) const {
  ContactBody b;
  const ParticleMasses masses = particle_masses();
  b.inv_mass = 1.0 / masses.mass(k);
  if constexpr (Model::needs_rotation) b.inv_inertia = 1.0 / masses.inertia(k);
  b.lever = lever;
  return b;
}

/// Kinetic energies and gravity's potential of particles `share` (energy()).
template <class Model, PrecisionPolicy Precision>
inline EnergyReport World<Model, Precision>::particle_energy(IndexRange share) const {
  EnergyReport e;
  const auto* x = store_.template data<field::X>();
  const auto* y = store_.template data<field::Y>();
  const auto* vx = store_.template data<field::VX>();
  const auto* vy = store_.template data<field::VY>();
  const ParticleMasses masses = particle_masses();
  for (std::size_t k = share.begin; k < share.end; ++k) {
    const double m = masses.mass(k);
    e.kinetic_translation += 0.5 * m * (vx[k] * vx[k] + vy[k] * vy[k]);
    e.gravity_potential -= m * (gravity_[0] * x[k] + gravity_[1] * y[k]);
    if constexpr (Model::needs_rotation) {
      const double w = store_.template data<field::Omega>()[k];
      e.kinetic_rotation += 0.5 * w * w * masses.inertia(k);
    }
  }
  return e;
}

/// Elastic energies of the touching pairs among listed pairs `pairs` (energy()).
template <class Model, PrecisionPolicy Precision>
inline EnergyReport World<Model, Precision>::pair_energy(IndexRange pairs) const {
  EnergyReport e;
  const auto* r = store_.template data<field::Radius>();
  const auto* mat = store_.template data<field::Material>();
  for_each_touching_pair(pairs, [&](std::size_t k, std::size_t i, std::size_t j, double overlap) {
    add_elastic_energy(e, table_(static_cast<std::size_t>(mat[i]), static_cast<std::size_t>(mat[j])), overlap,
                       r[i] * r[j] / (r[i] + r[j]), Model::has_friction ? neighbours_.spring_t()[k] : 0.0);
  });
  return e;
}

/// Adds a contact's elastic energies to `e`: the Hertz energy of its overlap, and
/// F_s^2 / (2 k_t) of its tangential spring.
template <class Model, PrecisionPolicy Precision>
inline void World<Model, Precision>::add_elastic_energy(EnergyReport& e, const PairParams& p, double overlap,
                                                        double r_eff, double spring_t) {
  const double s = std::sqrt(r_eff * overlap);
  e.elastic_normal += Model::normal_slot::energy(p, overlap, s);
  if constexpr (Model::has_friction) {
    const double k_t = Model::tangential_slot::stiffness(p, s);
    if (k_t > 0.0) e.elastic_tangential += 0.5 * spring_t * spring_t / k_t;
  }
}

/// The bits of the largest overlap over the smaller radius of pairs [begin, end), pairs
/// apart counting as 0: non-negative doubles order as their bit patterns do, and an integer
/// max reduction vectorises with every compiler (see kick_and_drift).
template <class Model, PrecisionPolicy Precision>
INTERPHASE_ALWAYS_INLINE inline std::uint64_t World<Model, Precision>::overlap_ratio_bits(
    IndexRange pairs) const noexcept {
  const auto* x = store_.template data<field::X>();
  const auto* y = store_.template data<field::Y>();
  const auto* r = store_.template data<field::Radius>();
  const std::int32_t* pi = neighbours_.i();
  const std::int32_t* pj = neighbours_.j();
  std::uint64_t worst = 0;
#pragma omp simd reduction(max : worst)
  for (std::size_t k = pairs.begin; k < pairs.end; ++k) {
    const auto i = static_cast<std::size_t>(pi[k]), j = static_cast<std::size_t>(pj[k]);
    const double ratio = pair_overlap(x, y, r, i, j) / std::min(r[i], r[j]);
    worst = std::max(worst, std::bit_cast<std::uint64_t>(ratio > 0.0 ? ratio : 0.0));
  }
  return worst;
}

}  // namespace interphase
