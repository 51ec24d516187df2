// The particle data the strain module reads: ids, centroids, radii and accumulated rotations as
// spans over anyone's arrays (an interphase snapshot, another code's output, a user's vectors).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <vector>

namespace interphase::strain {

/// One configuration, as views. SI units by convention (any consistent length unit works);
/// rotation in radians, counter-clockwise positive, accumulated since any fixed instant.
struct Particles {
  std::span<const std::int64_t> id;
  std::span<const double> x, y, radius, rotation;

  [[nodiscard]] std::size_t size() const noexcept { return id.size(); }

  /// Throws std::invalid_argument unless every span has size() elements.
  void check_sizes() const {
    const std::size_t n = size();
    if (x.size() != n || y.size() != n || radius.size() != n || rotation.size() != n)
      throw std::invalid_argument("strain::Particles: id, x, y, radius and rotation must have equal sizes");
  }
};

/// Anything with contiguous members id, x, y, radius and rotation (io::Snapshot is one).
template <class S>
concept SnapshotLike = requires(const S& s) {
  std::span<const std::int64_t>(s.id);
  std::span<const double>(s.x);
  std::span<const double>(s.y);
  std::span<const double>(s.radius);
  std::span<const double>(s.rotation);
};

template <SnapshotLike S>
[[nodiscard]] Particles particles_of(const S& s) {
  Particles p{s.id, s.x, s.y, s.radius, s.rotation};
  p.check_sizes();
  return p;
}

/// D50: the median particle diameter, by number (the middle of the sorted diameters; the mean of
/// the two middle ones for an even count). Zero for no particles.
[[nodiscard]] inline double median_diameter(const Particles& p) {
  if (p.size() == 0) return 0.0;
  std::vector<double> r(p.radius.begin(), p.radius.end());
  const std::size_t mid = r.size() / 2;
  std::nth_element(r.begin(), r.begin() + static_cast<std::ptrdiff_t>(mid), r.end());
  double median = r[mid];
  if (r.size() % 2 == 0)
    median = 0.5 * (median + *std::max_element(r.begin(), r.begin() + static_cast<std::ptrdiff_t>(mid)));
  return 2.0 * median;
}

}  // namespace interphase::strain
