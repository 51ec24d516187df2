// The band read from coarse-grained fields (core/analysis/field_bands.hpp): a sample whose
// grains rotate, dilate and move non-affinely only in a layer above the surface gives that
// layer's thickness from each field, and a rigid motion gives no band.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include <interphase/core/analysis/field_bands.hpp>

#include "closeness.hpp"

using interphase::testing::within_abs;
namespace analysis = interphase::analysis;
namespace io = interphase::io;

namespace {

constexpr double grain = 0.5e-3, grain_d50 = 2.0 * grain;  // radius and D50 of the sample

/// A hexagonal sample of 60 x 40 grains standing on y = 0 (the surface), D50 = 1 mm.
io::Snapshot sample() {
  io::Snapshot s;
  for (int j = 0; j < 46; ++j)
    for (int i = 0; i < 60; ++i) {
      s.id.push_back(static_cast<std::int64_t>(s.id.size() + 1));
      s.x.push_back(2.0 * grain * i + (j % 2 ? grain : 0.0));
      s.y.push_back(grain + std::sqrt(3.0) * grain * j);
      s.radius.push_back(grain);
      s.rotation.push_back(0.0);
    }
  s.vx = s.vy = s.omega = std::vector<double>(s.size(), 0.0);
  return s;
}

analysis::BandFrame frame() {
  analysis::BandFrame f;
  f.d50 = grain_d50;
  f.surface_top = 0.0;
  f.rough_x0 = 5.0 * grain_d50;
  f.rough_x1 = 55.0 * grain_d50;
  f.box_height = 40.0 * grain_d50;
  return f;
}

}  // namespace

TEST_CASE("Rotation, dilation and D2min each find the layer that sheared, and a rigid motion none", "[analysis]") {
  const io::Snapshot start = sample();
  // In the lowest 8 D50: grains turn by 0.3 rad, jiggle by 0.05 D50 at random (non-affine),
  // and the layer's rows spread apart by 10 % (the layer dilates, the grains above rise).
  const double layer = 8.0 * grain_d50;
  io::Snapshot now = start;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> jiggle(-0.05 * grain_d50, 0.05 * grain_d50);
  for (std::size_t k = 0; k < now.size(); ++k) {
    const double y = start.y[k];
    now.y[k] = y < layer ? 1.1 * y : y + 0.1 * layer;
    if (y < layer) {
      now.rotation[k] = 0.3;
      now.x[k] += jiggle(rng);
      now.y[k] += jiggle(rng);
    }
  }
  const analysis::FieldBands b = analysis::field_bands(start, now, frame());
  // The kernel (one D50) blurs the edge at 8.8 D50 (the layer after dilation) by about a width.
  for (const auto* band : {&b.rotation, &b.dilation, &b.d2min}) {
    INFO(band->edges.reason);
    REQUIRE(band->found());
    CHECK_THAT(band->thickness_d50(), within_abs(8.8, 1.5));
  }
  CHECK(b.rotation.edges.peak > 0.25);
  CHECK(b.dilation.edges.peak > 0.05);

  io::Snapshot moved = start;  // rigidly shifted and turned as one: nothing to find
  for (std::size_t k = 0; k < moved.size(); ++k) moved.x[k] += 0.3 * grain_d50;
  const analysis::FieldBands none = analysis::field_bands(start, moved, frame());
  INFO("rigid: dilation " << none.dilation.edges.peak << ", rotation " << none.rotation.edges.peak << ", D2min "
                          << none.d2min.edges.peak);
  CHECK_FALSE(none.rotation.found());
  CHECK_FALSE(none.dilation.found());
  CHECK_FALSE(none.d2min.found());
}
