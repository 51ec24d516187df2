// World's neighbour rebuild: the cell list, the reordering of particles by cell, the Verlet
// list with its springs carried across, the reference positions of the drift criterion, and
// each particle's candidate wall segments.
// Part of World (core/engine/world.hpp, which includes this file after the class).
#pragma once

namespace interphase {

template <class Model, PrecisionPolicy Precision>
inline void World<Model, Precision>::rebuild(bool count) {
  // The per-pair results are dead until the next force pass writes them all: freed first,
  // the rebuild's own scratch (the springs carried across it, each thread's new pairs, the
  // cells) takes their place, and the rebuild's peak stays near the state between rebuilds.
  for (auto* v : {&pair_fx_, &pair_fy_, &pair_ti_, &pair_tj_}) release_storage(*v);
  pair_results_current_ = false;
  try {
    rebuild_lists(count);
  } catch (...) {
    size_pair_results();  // an allocation failed: the results still match whichever list is left
    throw;
  }
  size_pair_results();
  peak_footprint_ = std::max(peak_footprint_, footprint_bytes());
}

/// Everything of a rebuild but the per-pair results: neighbour list, reordering, reference
/// positions, wall candidates. Its cell list is freed when it returns.
template <class Model, PrecisionPolicy Precision>
inline void World<Model, Precision>::rebuild_lists(bool count) {
  const std::size_t n = size();
  // By the indices the list holds, before the particles are reordered.
  neighbours_.save_springs(store_.template get<field::Tag>());
  double r_max = 0.0;
  const double* r = store_.template data<field::Radius>();
  for (std::size_t k = 0; k < n; ++k) r_max = std::max(r_max, r[k]);
  const double cell = 2.0 * r_max + skin_;
  // Needed only here (for the pairs and the wall candidates): a local, freed when done.
  CellList cells;
  cells.build(store_.template get<field::X>(), store_.template get<field::Y>(), cell);
  if (count) ++stats_.neighbour_rebuilds;
  // Reordered on the first build too: particles read from a file in any order would
  // otherwise keep it until the reorder_every-th rebuild, with scattered gathers.
  if (reorder_every_ > 0 && (!count || stats_.neighbour_rebuilds % reorder_every_ == 0)) {
    store_.permute(cells.order());
    const auto* tag = store_.template data<field::Tag>();
    for (std::size_t k = 0; k < n; ++k) index_of_tag_[static_cast<std::size_t>(tag[k])] = static_cast<std::int32_t>(k);
    cells.build(store_.template get<field::X>(), store_.template get<field::Y>(), cell);
    ++stats_.reorders;
  }
  neighbours_.build(cells, store_.template get<field::X>(), store_.template get<field::Y>(),
                    store_.template get<field::Radius>(), store_.template get<field::Tag>(), skin_);
  peak_footprint_ = std::max(peak_footprint_, footprint_bytes() + cells.bytes());
  neighbours_.release_scratch();
  // Reference positions for the drift criterion.
  // Kept as floats (kick_and_drift adds their rounding to the drift): 8 bytes a particle.
  float* xr = store_.template data<field::XRef>();
  float* yr = store_.template data<field::YRef>();
  const double* xs = store_.template data<field::X>();
  const double* ys = store_.template data<field::Y>();
  for (std::size_t k = 0; k < n; ++k) {
    xr[k] = static_cast<float>(xs[k]);
    yr[k] = static_cast<float>(ys[k]);
  }
  reference_rounding_ = reference_rounding();
  wall_ref_.resize(walls_.size());
  for (std::size_t w = 0; w < walls_.size(); ++w) wall_ref_[w] = {walls_[w].displacement_x, walls_[w].displacement_y};
  build_wall_candidates(cells, r_max);
  growth_since_rebuild_ = 0.0;
}

/// The per-pair results sized to the list (their values are the next force pass's).
template <class Model, PrecisionPolicy Precision>
inline void World<Model, Precision>::size_pair_results() {
  const std::size_t m = neighbours_.size();
  pair_fx_.resize(m);
  pair_fy_.resize(m);
  if constexpr (Model::needs_rotation) {
    pair_ti_.resize(m);
    pair_tj_.resize(m);
  }
}

/// For every particle, the wall segments within r + skin of it, found through the cells.
template <class Model, PrecisionPolicy Precision>
inline void World<Model, Precision>::build_wall_candidates(const CellList& cells, double r_max) {
  const std::size_t n = size();
  wall_candidate_particles_.clear();
  wall_candidate_offsets_.assign(1, 0);
  wall_candidates_.clear();
  if (walls_.empty() || n == 0) return;
  // Bin segments into the cells their bounding box (grown by r_max + skin) covers.
  const double grow = r_max + skin_;
  const std::size_t cell_count = cells.cells();
  std::vector<std::int32_t> seg_count(cell_count + 1, 0);
  struct SegmentRef {
    std::int32_t wall, segment;
  };
  std::vector<std::pair<std::int32_t, SegmentRef>> binned;
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    const Wall& wall = walls_[w];
    for (std::size_t s = 0; s < wall.segments(); ++s) {
      const double xa = std::min(wall.x[s], wall.x[s + 1]) - grow, xb = std::max(wall.x[s], wall.x[s + 1]) + grow;
      const double ya = std::min(wall.y[s], wall.y[s + 1]) - grow, yb = std::max(wall.y[s], wall.y[s + 1]) + grow;
      const std::int32_t c0 = std::max(cells.column(xa), 0), c1 = std::min(cells.column(xb), cells.columns() - 1);
      const std::int32_t r0 = std::max(cells.row(ya), 0), r1 = std::min(cells.row(yb), cells.rows() - 1);
      for (std::int32_t row = r0; row <= r1; ++row)
        for (std::int32_t col = c0; col <= c1; ++col)
          binned.push_back({cells.cell_at(col, row), {static_cast<std::int32_t>(w), static_cast<std::int32_t>(s)}});
    }
  }
  for (const auto& b : binned) ++seg_count[static_cast<std::size_t>(b.first) + 1];
  for (std::size_t c = 0; c < cell_count; ++c) seg_count[c + 1] += seg_count[c];
  std::vector<SegmentRef> by_cell(binned.size());
  {
    std::vector<std::int32_t> cursor(seg_count.begin(), seg_count.end() - 1);
    for (const auto& b : binned)
      by_cell[static_cast<std::size_t>(cursor[static_cast<std::size_t>(b.first)]++)] = b.second;
  }
  const double* x = store_.template data<field::X>();
  const double* y = store_.template data<field::Y>();
  const double* r = store_.template data<field::Radius>();
  for (std::size_t k = 0; k < n; ++k) {
    const auto c = static_cast<std::size_t>(cells.cell_of(k));
    const std::size_t before = wall_candidates_.size();
    for (std::int32_t q = seg_count[c]; q < seg_count[c + 1]; ++q) {
      const SegmentRef& ref = by_cell[static_cast<std::size_t>(q)];
      const Wall& wall = walls_[static_cast<std::size_t>(ref.wall)];
      const auto s = static_cast<std::size_t>(ref.segment);
      const double t =
          std::clamp(segment_parameter(wall.x[s], wall.y[s], wall.x[s + 1], wall.y[s + 1], x[k], y[k]), 0.0, 1.0);
      const double px = wall.x[s] + t * (wall.x[s + 1] - wall.x[s]), py = wall.y[s] + t * (wall.y[s + 1] - wall.y[s]);
      const double reach = r[k] + skin_;
      if ((px - x[k]) * (px - x[k]) + (py - y[k]) * (py - y[k]) < reach * reach)
        wall_candidates_.push_back({ref.wall, ref.segment});
    }
    if (wall_candidates_.size() == before) continue;
    wall_candidate_particles_.push_back(static_cast<std::int32_t>(k));
    wall_candidate_offsets_.push_back(static_cast<std::int32_t>(wall_candidates_.size()));
  }
}

}  // namespace interphase
