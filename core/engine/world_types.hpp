// The value types World hands out: which particle fields a model stores, the energies of a
// state, a wall contact with its springs, a contact as reported, and the world's counters.
#pragma once

#include <cstdint>

#include "particle_store.hpp"

namespace interphase {

/// Fields every model stores; rotation fields only when the model makes torque.
template <class Model>
using particle_fields_for =
    append_fields_if<Model::needs_rotation,
                     FieldList<field::X, field::Y, field::VX, field::VY, field::FX, field::FY, field::Radius,
                               field::XRef, field::YRef, field::Material, field::Tag, field::Id>,
                     field::Omega, field::Torque, field::Rotation>;

/// Energies of the system, J (for balances and tests).
struct EnergyReport {
  double kinetic_translation = 0.0;
  double kinetic_rotation = 0.0;
  double elastic_normal = 0.0;      ///< exact Hertz energy of the current overlaps
  double elastic_tangential = 0.0;  ///< F_s^2 / (2 k_t) of the tangential springs
  double gravity_potential = 0.0;   ///< -sum m g.x
  [[nodiscard]] double kinetic() const noexcept { return kinetic_translation + kinetic_rotation; }
  [[nodiscard]] double total() const noexcept {
    return kinetic() + elastic_normal + elastic_tangential + gravity_potential;
  }
  EnergyReport& operator+=(const EnergyReport& o) noexcept {
    kinetic_translation += o.kinetic_translation;
    kinetic_rotation += o.kinetic_rotation;
    elastic_normal += o.elastic_normal;
    elastic_tangential += o.elastic_tangential;
    gravity_potential += o.gravity_potential;
    return *this;
  }
};

/// A contact of a particle with one feature of a wall, with its springs. Kept from step to
/// step; a contact that moves onto the neighbouring feature of the same wall keeps its springs.
struct WallContact {
  std::int32_t tag = 0;  ///< particle tag
  std::int32_t wall = 0;
  std::int32_t feature = 0;  ///< see segment_contact.hpp
  double spring_t = 0.0;
  double spring_r = 0.0;
  /// Its force on the wall at the last force pass, N: reported (World::contacts), never read
  /// by a step.
  double fx = 0.0, fy = 0.0;
};

/// A touching contact of the current state as World::contacts reports it (the contacts CSV,
/// the coarse-grained fields, ParaView). Body i is a particle, body j another particle
/// (j > i) or wall w (j = -1 - w); both are ids, not indices. n is the unit normal from i
/// towards j (towards the contact point for a wall), t = (-n_y, n_x). j receives the force
/// fn n + ft t and i its opposite, as at the last force pass; fn >= 0 pushes them apart.
struct ContactRecord {
  std::int64_t i = 0, j = 0;
  double x = 0.0, y = 0.0;    ///< the contact point: mid-overlap on the line of centres, or on the wall, m
  double nx = 0.0, ny = 0.0;  ///< unit normal from i towards j
  double fn = 0.0, ft = 0.0;  ///< normal and tangential force on j, N
  double overlap = 0.0;       ///< m
  /// The tangential force is at its Coulomb limit mu fn (always, for a frictionless contact).
  bool sliding = false;
  [[nodiscard]] bool with_wall() const noexcept { return j < 0; }
  [[nodiscard]] std::int64_t wall() const noexcept { return -1 - j; }
};

struct WorldStatistics {
  std::int64_t neighbour_rebuilds = 0;
  std::int64_t reorders = 0;
};

}  // namespace interphase
