// Structure-of-arrays particle storage whose fields are declared by tags, so a scene stores
// only what its contact model needs; particles keep a stable tag across reorderings.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <vector>

#include "aligned_vector.hpp"

namespace interphase {

/// Field tags. Each names its value type and a column name for output.
namespace field {
#define INTERPHASE_FIELD(Tag, Type, Name)          \
  struct Tag {                                     \
    using type = Type;                             \
    static constexpr std::string_view name = Name; \
  }
INTERPHASE_FIELD(X, double, "x");
INTERPHASE_FIELD(Y, double, "y");
INTERPHASE_FIELD(VX, double, "vx");
INTERPHASE_FIELD(VY, double, "vy");
INTERPHASE_FIELD(FX, double, "fx");
INTERPHASE_FIELD(FY, double, "fy");
INTERPHASE_FIELD(Radius, double, "radius");
INTERPHASE_FIELD(XRef, float, "x_ref");  ///< position at the last neighbour rebuild (see World::rebuild)
INTERPHASE_FIELD(YRef, float, "y_ref");
INTERPHASE_FIELD(Material, std::int32_t, "material");
INTERPHASE_FIELD(Tag, std::int32_t, "tag");  ///< dense, stable index 0..N-1 given at creation
INTERPHASE_FIELD(Id, std::int64_t, "id");    ///< the user's id, for input and output
// Rotation: present only when the model transmits torque (friction or rolling resistance).
INTERPHASE_FIELD(Omega, double, "omega");
INTERPHASE_FIELD(Torque, double, "torque");
INTERPHASE_FIELD(Rotation, double, "rotation");  ///< accumulated since the start, rad, ccw +
#undef INTERPHASE_FIELD
}  // namespace field

template <class... Fields>
struct FieldList {};

namespace detail {
template <class List, class... More>
struct append_fields;
template <class... Fields, class... More>
struct append_fields<FieldList<Fields...>, More...> {
  using type = FieldList<Fields..., More...>;
};
}  // namespace detail

/// `FieldList<A..., B...>`; appends nothing when `enabled` is false.
template <bool enabled, class List, class... More>
using append_fields_if = std::conditional_t<enabled, typename detail::append_fields<List, More...>::type, List>;

template <class List>
class ParticleStore;

template <class... Fields>
class ParticleStore<FieldList<Fields...>> {
 public:
  template <class F>
  static constexpr bool has = (std::is_same_v<F, Fields> || ...);

  [[nodiscard]] std::size_t size() const noexcept { return size_; }

  void resize(std::size_t n) {
    (array<Fields>().resize(n), ...);
    size_ = n;
  }
  /// Room for n particles in every field, so adding up to n moves nothing.
  void reserve(std::size_t n) { (array<Fields>().reserve(n), ...); }
  /// Gives back the room beyond size() in every field.
  void shrink_to_fit() { (array<Fields>().shrink_to_fit(), ...); }

  template <class F>
  std::span<typename F::type> get() noexcept {
    static_assert(has<F>, "this particle store does not hold the requested field");
    return array<F>().span();
  }
  template <class F>
  std::span<const typename F::type> get() const noexcept {
    static_assert(has<F>, "this particle store does not hold the requested field");
    return array<F>().span();
  }
  template <class F>
  typename F::type* data() noexcept {
    return array<F>().data();
  }
  template <class F>
  const typename F::type* data() const noexcept {
    return array<F>().data();
  }

  /// Reorders every field so that new index k holds old index order[k].
  void permute(std::span<const std::int32_t> order) { (permute_one<Fields>(order), ...); }

  /// Writes or reads every field (see state_archive.hpp); the field names must match.
  template <class Archive>
  void serialize(Archive& a) {
    std::string names;
    ((names += std::string(Fields::name) + ","), ...);
    a.expect("particle fields", names);
    a(size_);
    (a(array<Fields>()), ...);
  }

  /// Bytes held by all fields, padding included.
  [[nodiscard]] std::size_t bytes() const noexcept { return (array<Fields>().bytes() + ... + 0); }

 private:
  template <class F>
  AlignedVector<typename F::type>& array() noexcept {
    return std::get<index_of<F>()>(arrays_);
  }
  template <class F>
  const AlignedVector<typename F::type>& array() const noexcept {
    return std::get<index_of<F>()>(arrays_);
  }
  template <class F>
  static constexpr std::size_t index_of() {
    std::size_t i = 0, found = sizeof...(Fields);
    ((std::is_same_v<F, Fields> ? (found = i, ++i) : ++i), ...);
    return found;
  }
  template <class F>
  void permute_one(std::span<const std::int32_t> order) {
    auto& a = array<F>();
    // Scratch for this call only: a reorder comes every few rebuilds, and a buffer kept for it
    // would add 24 bytes a particle to the footprint.
    AlignedVector<typename F::type> tmp(a.size());
    for (std::size_t k = 0; k < order.size(); ++k) tmp[k] = a[static_cast<std::size_t>(order[k])];
    a.swap(tmp);
  }

  std::tuple<AlignedVector<typename Fields::type>...> arrays_;
  std::size_t size_ = 0;
};

}  // namespace interphase
