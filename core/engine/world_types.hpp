// The value types World hands out: which particle fields a model stores, the energies of a
// state, a wall contact with its springs, and the world's counters.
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
};

struct WorldStatistics {
  std::int64_t neighbour_rebuilds = 0;
  std::int64_t reorders = 0;
};

}  // namespace interphase
