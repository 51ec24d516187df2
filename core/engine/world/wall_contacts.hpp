// World's wall contacts: which feature of a wall each particle touches, the springs a contact
// keeps from step to step (across features, too), its force through the wall evaluator
// (kernels/wall_contact.hpp), and the walls' sums, in particle order.
// Part of World (core/engine/world.hpp, which includes this file after the class).
#pragma once

namespace interphase {

namespace detail {

/// Orders wall contacts (and a tag looked up among them) by their particle's current index.
struct TagOrder {
  const std::int32_t* index_of_tag;
  bool operator()(const WallContact& c, std::int32_t tag) const noexcept {
    return index_of_tag[c.tag] < index_of_tag[tag];
  }
  bool operator()(std::int32_t tag, const WallContact& c) const noexcept {
    return index_of_tag[tag] < index_of_tag[c.tag];
  }
  bool operator()(const WallContact& a, const WallContact& b) const noexcept {
    return index_of_tag[a.tag] < index_of_tag[b.tag];
  }
};

}  // namespace detail

/// The segment that owns a feature (a vertex belongs to the segment it starts, the last
/// vertex to the last segment), whose material and force bin it uses.
template <class Model, PrecisionPolicy Precision>
inline std::size_t World<Model, Precision>::owner_segment(const Wall& w, std::int32_t feature) noexcept {
  const auto f = static_cast<std::size_t>(feature);
  return std::min(f / 2, w.segments() - 1);
}

template <class Model, PrecisionPolicy Precision>
inline bool World<Model, Precision>::wall_feature_contact(const Wall& w, std::int32_t feature, double x, double y,
                                                          double r, SegmentContact& g) noexcept {
  const auto f = static_cast<std::size_t>(feature);
  if (f % 2 == 1) {
    const std::size_t s = f / 2;
    const double t = segment_parameter(w.x[s], w.y[s], w.x[s + 1], w.y[s + 1], x, y);
    g = point_contact(w.x[s] + t * (w.x[s + 1] - w.x[s]), w.y[s] + t * (w.y[s + 1] - w.y[s]), x, y, r);
  } else {
    g = point_contact(w.x[f / 2], w.y[f / 2], x, y, r);
  }
  return g.touching;
}

/// Particle-wall contacts: features found among each particle's candidate segments, springs
/// carried from the previous step (or from the neighbouring feature the particle slid off).
/// The particles near walls are shared among the threads (wall_contacts_of); the particles'
/// sums read the forces from the threads' scratches in particle order, and the contacts are
/// joined and the walls' sums taken in that order (join_wall_contacts, or in run()'s region
/// take_wall_turn and join_region_wall_contacts), so the result does not depend on the
/// number of threads.
/// This part, before the force phases, clears the walls' sums and readies the previous
/// contacts. It reads and writes nothing but the walls and their contacts, so one thread may
/// run it while the others kick and drift, or finish the previous step's sums (which read
/// only the threads' wall scratches).
template <class Model, PrecisionPolicy Precision>
inline void World<Model, Precision>::begin_wall_contacts() {
  begin_wall_sums();
  previous_wall_contacts_.swap(wall_contacts_);
  wall_contacts_.clear();
  if (walls_.empty()) return;
  order_previous_wall_contacts();
  claimed_.assign(previous_wall_contacts_.size(), 0);
}

/// begin_wall_contacts' part that readies the walls: their sums cleared, their centroids.
template <class Model, PrecisionPolicy Precision>
inline void World<Model, Precision>::begin_wall_sums() {
  for (auto& w : walls_) {
    w.fx = w.fy = w.torque = w.elastic_normal_force = w.normal_stiffness = 0.0;
    std::fill(w.segment_fx.begin(), w.segment_fx.end(), 0.0);
    std::fill(w.segment_fy.begin(), w.segment_fy.end(), 0.0);
  }
  centroids_.resize(walls_.size());
  for (std::size_t w = 0; w < walls_.size(); ++w) centroids_[w] = {walls_[w].centroid_x(), walls_[w].centroid_y()};
}

/// The previous contacts in the order of their particles' current indices: the order they
/// were made in, unless the particles were reordered since.
template <class Model, PrecisionPolicy Precision>
inline void World<Model, Precision>::order_previous_wall_contacts() {
  const detail::TagOrder by_index{index_of_tag_.data()};
  if (!std::is_sorted(previous_wall_contacts_.begin(), previous_wall_contacts_.end(), by_index))
    std::stable_sort(previous_wall_contacts_.begin(), previous_wall_contacts_.end(), by_index);
}

/// Joins step 0 of the first `threads` scratches in thread order (= particle order) and sums
/// onto the walls in that order.
template <class Model, PrecisionPolicy Precision>
inline void World<Model, Precision>::join_wall_contacts(int threads) {
  append_wall_contacts(wall_contacts_, threads, 0);
  for (int t = 0; t < threads; ++t) add_to_walls(wall_scratch_[static_cast<std::size_t>(t)].steps[0]);
}

/// Step `slot`'s contacts of the first `threads` scratches appended to `into`, in thread
/// order (= particle order).
template <class Model, PrecisionPolicy Precision>
inline void World<Model, Precision>::append_wall_contacts(std::vector<WallContact>& into, int threads, int slot) const {
  for (int t = 0; t < threads; ++t) {
    const auto& c = wall_scratch_[static_cast<std::size_t>(t)].steps[static_cast<std::size_t>(slot)].contacts;
    into.insert(into.end(), c.begin(), c.end());
  }
}

/// One thread's contacts of a step added to the walls' sums, in particle order.
template <class Model, PrecisionPolicy Precision>
inline void World<Model, Precision>::add_to_walls(const WallStep& local) {
  for (std::size_t q = 0; q < local.forces.size(); ++q) {
    const ParticleWallForce& f = local.forces[q];
    const WallContact& c = local.contacts[q];
    Wall& w = walls_[static_cast<std::size_t>(c.wall)];
    const std::size_t seg = owner_segment(w, c.feature);
    w.fx += f.fx;
    w.fy += f.fy;
    w.segment_fx[seg] += f.fx;
    w.segment_fy[seg] += f.fy;
    w.torque += f.wall_torque;
    w.elastic_normal_force += f.elastic_normal_force;
    w.normal_stiffness += f.normal_stiffness;
  }
}

/// The wall contacts of the q-th particle near a wall, with their springs (from `previous`)
/// and forces, appended to `local` (`found` a scratch of the calling thread's).
template <class Model, PrecisionPolicy Precision>
inline void World<Model, Precision>::wall_contacts_of(std::size_t q, WallStep& local, std::vector<FoundContact>& found,
                                                      SpringSource previous) {
  const auto k = static_cast<std::size_t>(wall_candidate_particles_[q]);
  const double* x = store_.template data<field::X>();
  const double* y = store_.template data<field::Y>();
  const double* vx = store_.template data<field::VX>();
  const double* vy = store_.template data<field::VY>();
  const double* r = store_.template data<field::Radius>();
  const ParticleMasses masses = particle_masses();
  const auto* mat = store_.template data<field::Material>();
  const auto* tag = store_.template data<field::Tag>();
  found.clear();
  for (std::int32_t c = wall_candidate_offsets_[q]; c < wall_candidate_offsets_[q + 1]; ++c) {
    const auto [wi, s] = wall_candidates_[static_cast<std::size_t>(c)];
    const Wall& w = walls_[static_cast<std::size_t>(wi)];
    SegmentContact g;
    const std::int32_t f =
        polyline_segment_contact(w.x.data(), w.y.data(), w.points(), static_cast<std::size_t>(s), x[k], y[k], r[k], g);
    if (f >= 0) found.push_back({wi, f, g});
  }
  if (found.empty()) return;
  // Springs: the same feature first, then a neighbouring feature of the same wall.
  const auto range = std::equal_range(previous.contacts.begin(), previous.contacts.end(), tag[k],
                                      detail::TagOrder{index_of_tag_.data()});
  const auto first = static_cast<std::size_t>(range.first - previous.contacts.begin());
  const auto last = static_cast<std::size_t>(range.second - previous.contacts.begin());
  const std::size_t base = local.contacts.size();
  for (const auto& fnd : found) {
    local.contacts.push_back({tag[k], fnd.wall, fnd.feature, 0.0, 0.0});
    local.claimed.push_back(0);
  }
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t f = 0; f < found.size(); ++f) {
      WallContact& c = local.contacts[base + f];
      if (pass == 1 && (c.spring_t != 0.0 || c.spring_r != 0.0)) continue;
      for (std::size_t o = first; o < last; ++o) {
        const WallContact& old = previous.contacts[o];
        if (previous.claimed[o] || old.wall != c.wall) continue;
        const bool match = pass == 0 ? old.feature == c.feature : std::abs(old.feature - c.feature) == 1;
        if (!match) continue;
        c.spring_t = old.spring_t;
        c.spring_r = old.spring_r;
        previous.claimed[o] = 1;
        break;
      }
    }
  }
  for (std::size_t f = 0; f < found.size(); ++f) {
    WallContact& c = local.contacts[base + f];
    const Wall& w = walls_[static_cast<std::size_t>(c.wall)];
    const SegmentContact& g = found[f].g;
    const std::size_t seg = owner_segment(w, c.feature);
    const PairParams& p = table_(static_cast<std::size_t>(mat[k]), static_cast<std::size_t>(w.segment_material[seg]));
    WallContactParticle body{vx[k], vy[k], 0.0, r[k], masses.mass(k), 0.0};
    if constexpr (Model::needs_rotation) body.omega = store_.template data<field::Omega>()[k];
    if constexpr (Model::has_rolling) body.inertia = masses.inertia(k);
    const WallContactForce force = wall_contact_force(model_, p, g, body, w.vx, w.vy, dt_, c.spring_t, c.spring_r);
    c.fx = force.fx;
    c.fy = force.fy;
    const auto& centre = centroids_[static_cast<std::size_t>(c.wall)];
    local.forces.push_back({static_cast<std::int32_t>(k), force.fx, force.fy, force.torque,
                            (g.px - centre[0]) * force.fy - (g.py - centre[1]) * force.fx,
                            Model::normal_slot::force(p, g.overlap, force.sqrt_rd),
                            Model::normal_slot::stiffness(p, force.sqrt_rd)});
  }
}

}  // namespace interphase
