// One interface to a World of any contact model and precision, its particles in id order
// whatever order the store keeps them in: what a binding (the Python module) or a driver that
// does not know the World's type reads and writes.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "particle_store.hpp"
#include "wall.hpp"
#include "world_types.hpp"

namespace interphase {

/// The per-particle quantities AnyWorld copies. Position, velocity and force have two values a
/// particle (x, y); the others one.
enum class ParticleQuantity { position, velocity, force, omega, rotation, torque, radius, mass };

[[nodiscard]] constexpr std::size_t components(ParticleQuantity q) noexcept {
  return q == ParticleQuantity::position || q == ParticleQuantity::velocity || q == ParticleQuantity::force ? 2 : 1;
}

/// A World behind virtual calls. Row r of every array is the particle with the r-th smallest
/// id, and stays so across neighbour rebuilds and reorders of the store: rows are mapped to
/// the store's current indices through the particles' tags at every call.
class AnyWorld {
 public:
  virtual ~AnyWorld() = default;

  [[nodiscard]] std::size_t size() const noexcept { return ids_.size(); }
  /// The particles' ids, ascending.
  [[nodiscard]] const std::vector<std::int64_t>& ids() const noexcept { return ids_; }
  /// The row of particle `id`, if there is one.
  [[nodiscard]] std::optional<std::size_t> row_of(std::int64_t id) const noexcept {
    const auto it = std::lower_bound(ids_.begin(), ids_.end(), id);
    if (it == ids_.end() || *it != id) return std::nullopt;
    return static_cast<std::size_t>(it - ids_.begin());
  }

  /// The rows of particles `ids`, in their order; the first id no particle has, if any. Sorted
  /// ids are matched in one pass over both lists, others by binary search.
  [[nodiscard]] std::optional<std::int64_t> rows_of(std::span<const std::int64_t> ids,
                                                    std::vector<std::size_t>& rows) const {
    rows.clear();
    rows.reserve(ids.size());
    if (std::is_sorted(ids.begin(), ids.end())) {
      std::size_t r = 0;
      for (const std::int64_t id : ids) {
        while (r < ids_.size() && ids_[r] < id) ++r;
        if (r == ids_.size() || ids_[r] != id) return id;
        rows.push_back(r);
      }
      return std::nullopt;
    }
    for (const std::int64_t id : ids) {
      const auto row = row_of(id);
      if (!row) return id;
      rows.push_back(*row);
    }
    return std::nullopt;
  }

  /// Whether the model holds spins, rotations and torques (a frictionless one does not; they
  /// read as zero and cannot be written).
  [[nodiscard]] virtual bool rotates() const noexcept = 0;
  [[nodiscard]] virtual double time() const noexcept = 0;
  [[nodiscard]] virtual double time_step() const noexcept = 0;
  [[nodiscard]] virtual std::int64_t steps() const noexcept = 0;
  /// How often the neighbour lists were rebuilt and the store reordered by cell.
  [[nodiscard]] virtual WorldStatistics statistics() const noexcept = 0;

  /// Writes quantity `q` of every particle, in row order, to `out` (size() * components(q)
  /// values, x and y interleaved).
  virtual void read(ParticleQuantity q, double* out) const = 0;
  /// Sets quantity `q` of the particles in `rows` from `values` (rows.size() * components(q)).
  /// Radius and mass cannot be written (std::invalid_argument). New positions rebuild the
  /// neighbour lists at once, as a displacement beyond the skin would.
  virtual void write(ParticleQuantity q, std::span<const std::size_t> rows, const double* values) = 0;

  /// World::contacts(): every touching contact with the forces of the last force pass.
  [[nodiscard]] virtual std::vector<ContactRecord> contacts() const = 0;
  [[nodiscard]] virtual std::vector<Wall>& walls() noexcept = 0;

 protected:
  /// Sorts the tags by id (the ids must be unique).
  explicit AnyWorld(std::vector<std::int64_t> id_of_tag) : tag_of_row_(id_of_tag.size()) {
    std::iota(tag_of_row_.begin(), tag_of_row_.end(), 0);
    std::sort(tag_of_row_.begin(), tag_of_row_.end(),
              [&](std::int32_t a, std::int32_t b) { return id_of_tag[a] < id_of_tag[b]; });
    ids_.reserve(id_of_tag.size());
    for (const std::int32_t t : tag_of_row_) ids_.push_back(id_of_tag[static_cast<std::size_t>(t)]);
    if (std::adjacent_find(ids_.begin(), ids_.end()) != ids_.end())
      throw std::invalid_argument("AnyWorld: two particles share an id");
  }
  std::vector<std::int32_t> tag_of_row_;
  std::vector<std::int64_t> ids_;
};

/// AnyWorld over a World it does not own (which must outlive it and keep its particles).
template <class W>
class AnyWorldOf final : public AnyWorld {
 public:
  explicit AnyWorldOf(W& w) : AnyWorld(ids_by_tag(w)), w_(w) {}

  [[nodiscard]] bool rotates() const noexcept override { return Store::template has<field::Rotation>; }
  [[nodiscard]] double time() const noexcept override { return w_.time(); }
  [[nodiscard]] double time_step() const noexcept override { return w_.time_step(); }
  [[nodiscard]] std::int64_t steps() const noexcept override { return w_.steps(); }
  [[nodiscard]] WorldStatistics statistics() const noexcept override { return w_.statistics(); }

  void read(ParticleQuantity q, double* out) const override {
    const auto& p = w_.particles();
    const std::size_t n = size();
    const auto gather = [&]<class F>(F) {
      const auto* v = p.template data<F>();
      for (std::size_t r = 0; r < n; ++r) out[r] = v[index(r)];
    };
    // Both components from one look-up of the row's index: the gather is random access.
    const auto gather_pair = [&]<class F, class G>(F, G) {
      const auto *a = p.template data<F>(), *b = p.template data<G>();
      for (std::size_t r = 0; r < n; ++r) {
        const std::size_t k = index(r);
        out[2 * r] = a[k];
        out[2 * r + 1] = b[k];
      }
    };
    switch (q) {
      case ParticleQuantity::position:
        gather_pair(field::X{}, field::Y{});
        return;
      case ParticleQuantity::velocity:
        gather_pair(field::VX{}, field::VY{});
        return;
      case ParticleQuantity::force:
        gather_pair(field::FX{}, field::FY{});
        return;
      case ParticleQuantity::radius:
        gather(field::Radius{});
        return;
      case ParticleQuantity::mass: {
        const auto masses = w_.particle_masses();
        for (std::size_t r = 0; r < n; ++r) out[r] = masses.mass(index(r));
        return;
      }
      case ParticleQuantity::omega:
      case ParticleQuantity::rotation:
      case ParticleQuantity::torque:
        if constexpr (Store::template has<field::Rotation>) {
          if (q == ParticleQuantity::omega) gather(field::Omega{});
          if (q == ParticleQuantity::rotation) gather(field::Rotation{});
          if (q == ParticleQuantity::torque) gather(field::Torque{});
        } else {
          std::fill(out, out + n, 0.0);
        }
        return;
    }
  }

  void write(ParticleQuantity q, std::span<const std::size_t> rows, const double* values) override {
    auto& p = w_.particles();
    const auto scatter = [&]<class F>(F, std::size_t stride, std::size_t offset) {
      auto* v = p.template data<F>();
      for (std::size_t m = 0; m < rows.size(); ++m) v[index(rows[m])] = values[m * stride + offset];
    };
    switch (q) {
      case ParticleQuantity::position:
        scatter(field::X{}, 2, 0), scatter(field::Y{}, 2, 1);
        w_.refresh_neighbours();
        return;
      case ParticleQuantity::velocity:
        scatter(field::VX{}, 2, 0), scatter(field::VY{}, 2, 1);
        return;
      case ParticleQuantity::omega:
      case ParticleQuantity::rotation:
        if constexpr (Store::template has<field::Rotation>) {
          if (q == ParticleQuantity::omega) scatter(field::Omega{}, 1, 0);
          if (q == ParticleQuantity::rotation) scatter(field::Rotation{}, 1, 0);
          return;
        } else {
          throw std::invalid_argument("this contact model has no particle rotation to set");
        }
      case ParticleQuantity::force:
      case ParticleQuantity::torque:
      case ParticleQuantity::radius:
      case ParticleQuantity::mass:
        throw std::invalid_argument("forces, torques, radii and masses follow from the state and cannot be set");
    }
  }

  [[nodiscard]] std::vector<ContactRecord> contacts() const override { return w_.contacts(); }
  [[nodiscard]] std::vector<Wall>& walls() noexcept override { return w_.walls(); }

 private:
  using Store = std::decay_t<decltype(std::declval<const W&>().particles())>;

  static std::vector<std::int64_t> ids_by_tag(const W& w) {
    std::vector<std::int64_t> ids(w.size());
    const auto* id = w.particles().template data<field::Id>();
    for (std::size_t t = 0; t < ids.size(); ++t) ids[t] = id[w.index_of_tag(static_cast<std::int32_t>(t))];
    return ids;
  }
  [[nodiscard]] std::size_t index(std::size_t row) const noexcept {
    return static_cast<std::size_t>(w_.index_of_tag(tag_of_row_[row]));
  }

  W& w_;
};

}  // namespace interphase
