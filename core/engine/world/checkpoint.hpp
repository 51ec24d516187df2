// World's checkpoint: the one walk over its whole state that save_state() and restore_state()
// share (state_archive.hpp), so a restored world continues bit for bit.
// Part of World (core/engine/world.hpp, which includes this file after the class).
#pragma once

namespace interphase {

template <class Model, PrecisionPolicy Precision>
template <class Archive>
inline void World<Model, Precision>::serialize(Archive& a) {
  a.expect("model", Model::describe());
  a.expect("precision", std::string(Precision::name));
  a.expect("materials", std::to_string(materials_.size()));
  a.expect("mass model", std::string(mass_model_ == MassModel::sphere ? "sphere" : "disk"));
  a(materials_);
  store_.serialize(a);
  if constexpr (Archive::reading) {
    set_mass_coefficients();
    reference_rounding_ = reference_rounding();
    const auto* mat = store_.template data<field::Material>();
    uniform_material_ = size() > 0 ? mat[0] : -1;
    for (std::size_t k = 1; k < size(); ++k)
      if (mat[k] != uniform_material_) uniform_material_ = -1;
  }
  a(index_of_tag_);
  std::uint64_t walls = walls_.size();
  a(walls);
  if constexpr (Archive::reading) walls_.resize(static_cast<std::size_t>(walls));
  for (auto& w : walls_) w.serialize(a);
  a(wall_ref_);
  neighbours_.serialize(a);
  for (auto* v : {&pair_fx_, &pair_fy_, &pair_ti_, &pair_tj_}) a(*v);
  a(wall_candidate_particles_);
  a(wall_candidate_offsets_);
  a(wall_candidates_);
  a(wall_contacts_);
  for (std::size_t i = 0; i < materials_.size(); ++i)
    for (std::size_t j = i; j < materials_.size(); ++j) {
      PairParams p = table_(i, j);
      a(p);
      if constexpr (Archive::reading) table_.set(i, j, p);
    }
  a(gravity_);
  a(dt_);
  a(skin_);
  a(growth_since_rebuild_);
  a(reorder_every_);
  a(time_);
  a(wall_work_);
  a(steps_);
  a(initialised_);
  a(pair_results_current_);
  a(stats_);
}

}  // namespace interphase
