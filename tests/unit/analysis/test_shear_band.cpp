// Shear band measures (core/analysis/shear_band.hpp): thickness from synthetic column profiles
// and strain fields with known bands, the mound, orientations of inclined bands, the theory
// inputs, and what degenerate inputs give.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <random>
#include <utility>
#include <vector>

#include <interphase/core/analysis/shear_band.hpp>
#include <interphase/core/strain/strain.hpp>

#include "band_fields.hpp"
#include "closeness.hpp"
#include "units.hpp"

using namespace interphase;
using namespace interphase::analysis;
using Catch::Matchers::Contains;
using interphase::testing::deg;
using interphase::testing::shear_field;
using interphase::testing::unit_frame;
using interphase::testing::unit_grid;
using interphase::testing::within_abs;

namespace {

constexpr double d50 = 0.7e-3;

/// A box of 40 D50 with a rough surface 1 D50 high: the frame of the column tests.
BandFrame column_frame() {
  BandFrame f;
  f.d50 = d50;
  f.surface_top = d50;
  f.rough_x0 = 20 * d50, f.rough_x1 = 100 * d50;
  f.box_height = 40 * d50;
  return f;
}

/// A column of particles 2 D50 wide (about 2.5 per D50 of height) from the valleys (1 D50
/// below the surface top) to the top wall, whose normalised displacement v = ux / u_b is 1
/// below the surface, falls linearly by 1 - b over the band width W above it and then
/// linearly from b to 0 at the top (the far-field slope of Figure 3.8b), plus Gaussian noise
/// of `noise` (a fraction of u_b) on every particle.
std::vector<ColumnParticle> ramp_column(double width_d50, double b, double noise, unsigned seed, double ub) {
  const BandFrame f = column_frame();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> height(-1.0, 39.0 - 0.5);
  std::normal_distribution<double> jitter(0.0, noise);
  const double top = 39.0 - 0.5;
  std::vector<ColumnParticle> c;
  for (int k = 0; k < 100; ++k) {
    const double z = height(rng);
    double v = 1.0;
    if (z >= 0.0 && z < width_d50) v = 1.0 - (1.0 - b) * z / width_d50;
    if (z >= width_d50) v = b * (1.0 - (z - width_d50) / (top - width_d50));
    c.push_back({f.surface_top + z * d50, (v + jitter(rng)) * ub});
  }
  return c;
}

/// Distance from (x, y) to the segment through (cx, cy) at `angle` degrees counter-clockwise
/// from +x, of half-length h.
double to_segment(double x, double y, double cx, double cy, double angle, double h) {
  const double ux = std::cos(angle * deg), uy = std::sin(angle * deg);
  const double t = std::clamp((x - cx) * ux + (y - cy) * uy, -h, h);
  return std::hypot(x - cx - t * ux, y - cy - t * uy);
}

/// Particles for the strain module, owned by the test.
struct Assembly {
  std::vector<std::int64_t> id;
  std::vector<double> x, y, radius, rotation;
  [[nodiscard]] strain::Particles view() const { return strain::particles_of(*this); }
};

/// A jittered hexagonal packing of polydisperse disks (mean diameter D50) over
/// [0, 60 D50] x [0, 40 D50], sheared by ux = -u (1 - y/T) in the layer 0 <= y < T above
/// the surface (y = 0) and at rest above it; each particle in the layer turns by the
/// layer's rigid rotation -u/(2T). Returns {reference, current}.
std::pair<Assembly, Assembly> sheared_layer(double thickness_d50, double gamma, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Assembly ref, cur;
  const double t = thickness_d50 * d50, shift = gamma * t;
  std::int64_t id = 1;
  for (int j = 0; j < 46; ++j)
    for (int i = 0; i < 60; ++i) {
      const double x = (i + 0.5 * (j % 2) + 0.1 * (u(rng) - 0.5)) * d50;
      const double y = (0.5 + j * std::sqrt(3.0) / 2.0 + 0.1 * (u(rng) - 0.5)) * d50;
      const double r = (0.4 + 0.2 * u(rng)) * d50;
      const bool in_layer = y < t;
      ref.id.push_back(id), ref.x.push_back(x), ref.y.push_back(y), ref.radius.push_back(r),
          ref.rotation.push_back(0.0);
      cur.id.push_back(id), cur.y.push_back(y), cur.radius.push_back(r);
      cur.x.push_back(x - (in_layer ? shift * (1.0 - y / t) : 0.0));
      cur.rotation.push_back(in_layer ? -0.5 * gamma : 0.0);
      ++id;
    }
  return {ref, cur};
}

BandFrame layer_frame() {
  BandFrame f;
  f.d50 = d50;
  f.surface_top = 0.0;
  f.rough_x0 = 10 * d50, f.rough_x1 = 50 * d50;
  f.box_height = 40 * d50;
  return f;
}

}  // namespace

// ---- the rule shared by both thicknesses ----------------------------------------------------------

TEST_CASE("locate_band: the half level of a box, noise dips of fewer than three samples, the band's median",
          "[analysis]") {
  // q = 1 from z = 0 to 10, 0.1 above, up to z = 30; samples every 1.
  std::vector<ProfileSample> box;
  for (int z = 0; z <= 30; ++z) box.push_back({double(z), z <= 10 ? 1.0 : 0.1});
  BandEdges e = locate_band(box);
  REQUIRE(e.found);
  CHECK_THAT(e.thickness_d50, within_abs(10.5, 1e-12));  // half-way between the last 1 and the first 0.1
  CHECK_THAT(e.background, within_abs(0.1, 1e-12));
  CHECK_THAT(e.level, within_abs(0.55, 1e-12));

  // A dip of two samples inside the band is noise; one of three is the edge.
  std::vector<ProfileSample> dip2 = box, dip3 = box;
  dip2[4].value = dip2[5].value = 0.3;
  dip3[4].value = dip3[5].value = dip3[6].value = 0.3;
  CHECK_THAT(locate_band(dip2).thickness_d50, within_abs(10.5, 1e-9));
  CHECK(locate_band(dip3).thickness_d50 < 4.0);

  // One spike does not set the band's value: q_0 is the band's median, not its maximum.
  std::vector<ProfileSample> spike = box;
  spike[3].value = 5.0;
  e = locate_band(spike);
  REQUIRE(e.found);
  CHECK_THAT(e.peak, within_abs(1.0, 1e-12));
  CHECK_THAT(e.thickness_d50, within_abs(10.5, 1e-12));

  // A band scattered between 1 and 1.6 whose edge is a ramp down to 0.1 at z = 20: its value
  // is the median 1, not the maximum 1.6, so the edge is at 1 - 0.09 (z - 10) = 0.55, z = 15
  // (11.7 from the maximum).
  std::vector<ProfileSample> ramp;
  for (int z = 0; z <= 40; ++z)
    ramp.push_back({double(z), z <= 10 ? (z % 2 ? 1.6 : 1.0) : std::max(0.1, 1.0 - 0.09 * (z - 10))});
  e = locate_band(ramp);
  REQUIRE(e.found);
  CHECK_THAT(e.peak, within_abs(1.0, 1e-12));
  CHECK_THAT(e.thickness_d50, within_abs(15.0, 1e-9));
}

// ---- (a) column profiles -------------------------------------------------------------------------

TEST_CASE("A column with a linear ramp of known width gives the band thickness within one bin", "[analysis]") {
  const double width = GENERATE(4.0, 6.5, 10.0, 13.0);
  const double b = GENERATE(0.0, 0.2);
  const auto seed = GENERATE(1u, 2u, 3u, 4u, 5u);
  const double ub = -2.0e-3;  // the paper's 2 mm, leftward
  const auto column = ramp_column(width, b, 0.02, seed, ub);
  const ColumnBand band = column_band(column, ub, column_frame());
  INFO("W = " << width << ", b = " << b << ", seed " << seed << ": " << band.edges.reason);
  REQUIRE(band.found());
  CHECK_THAT(band.thickness_d50(), within_abs(width, 1.0));
  CHECK_FALSE(band.edges.reaches_top);
  CHECK(band.drop > 0.5 * (1.0 - b));  // a linear interpolation between bin centres cuts the corners of the ramp
  CHECK(band.edges.peak > 0.6 * (1.0 - b) / width);  // the band's gradient (the filter lowers it at the edges)
  CHECK(band.edges.peak < 1.6 * (1.0 - b) / width);
}

TEST_CASE("The column thickness follows the bin width: half-D50 bins give it within half a D50", "[analysis]") {
  const auto seed = GENERATE(7u, 8u, 9u);
  const double ub = -2.0e-3;
  std::vector<ColumnParticle> column;
  for (unsigned s = 0; s < 4; ++s) {  // four columns' worth of particles, so half-D50 bins stay full
    const auto c = ramp_column(8.0, 0.2, 0.01, seed * 10 + s, ub);
    column.insert(column.end(), c.begin(), c.end());
  }
  const ColumnBand band = column_band(column, ub, column_frame(), 0.5);
  INFO(band.edges.reason);
  REQUIRE(band.found());
  CHECK_THAT(band.thickness_d50(), within_abs(8.0, 0.5));
  CHECK(band.bins.front().z == -0.75);  // bins start at the surface top: [-1, -0.5) is the first
}

TEST_CASE("The column band does not depend on the sign of the boundary motion", "[analysis]") {
  const auto left = ramp_column(9.0, 0.1, 0.02, 3, -1e-3), right = ramp_column(9.0, 0.1, 0.02, 3, 1e-3);
  const ColumnBand a = column_band(left, -1e-3, column_frame()), b = column_band(right, 1e-3, column_frame());
  REQUIRE(a.found());
  REQUIRE(b.found());
  CHECK_THAT(a.thickness_d50(), within_abs(b.thickness_d50(), 1e-9));
}

TEST_CASE("Degenerate columns give no band, with the reason and NaN lengths", "[analysis]") {
  const BandFrame f = column_frame();
  SECTION("an empty column") {
    const ColumnBand band = column_band({}, -1e-3, f);
    CHECK_FALSE(band.found());
    CHECK_THAT(band.edges.reason, Contains("no particles"));
    CHECK(std::isnan(band.thickness_d50()));
  }
  SECTION("no boundary displacement") {
    const ColumnBand band = column_band(ramp_column(8.0, 0.0, 0.0, 1, -1e-3), 0.0, f);
    CHECK_FALSE(band.found());
    CHECK_THAT(band.edges.reason, Contains("boundary displacement is zero"));
    CHECK(std::isnan(band.thickness_d50()));
  }
  SECTION("particles in one bin only") {
    const std::vector<ColumnParticle> c{{f.surface_top + 0.1 * d50, -1e-3}, {f.surface_top + 0.2 * d50, -0.5e-3}};
    const ColumnBand band = column_band(c, -1e-3, f);
    CHECK_FALSE(band.found());
    CHECK_THAT(band.edges.reason, Contains("fewer than 3 samples"));
  }
  SECTION("uniform shear from the surface to the top: no localisation") {
    std::vector<ColumnParticle> c;
    for (int k = 0; k < 100; ++k) {
      const double z = -1.0 + 0.39 * k;
      c.push_back({f.surface_top + z * d50, -1e-3 * std::clamp(1.0 - z / 38.5, 0.0, 1.0)});
    }
    const ColumnBand band = column_band(c, -1e-3, f);
    CHECK_FALSE(band.found());
    CHECK_THAT(band.edges.reason, Contains("no localisation"));
    CHECK(std::isnan(band.thickness_d50()));
  }
  SECTION("a rigid column moving with the boundary, with noise") {
    std::mt19937_64 rng(4);
    std::normal_distribution<double> jitter(0.0, 0.01);
    std::vector<ColumnParticle> c;
    for (int k = 0; k < 100; ++k) c.push_back({f.surface_top + (-1.0 + 0.39 * k) * d50, -1e-3 * (1.0 + jitter(rng))});
    const ColumnBand band = column_band(c, -1e-3, f);
    CHECK_FALSE(band.found());
    CHECK(std::isnan(band.thickness_d50()));
  }
}

TEST_CASE("A band thicker than half the sample is refused or flagged as unreliable", "[analysis]") {
  // The far field is taken from the upper half: a band of 25 D50 in a column of 39.5 reaches
  // into it (the sample-height effect of section 3.4.3). With little noise (0.5 % of the
  // boundary displacement) that is seen; with much more the band's own gradient is no longer
  // told from the noise and no measure of one column can be trusted.
  const auto seed = GENERATE(1u, 2u, 3u);
  const ColumnBand band = column_band(ramp_column(25.0, 0.2, 0.005, seed, -2e-3), -2e-3, column_frame());
  INFO(band.edges.reason << "; thickness " << band.thickness_d50());
  if (band.found()) CHECK(band.edges.beyond_half);
  const ColumnBand thin = column_band(ramp_column(10.0, 0.2, 0.02, seed, -2e-3), -2e-3, column_frame());
  REQUIRE(thin.found());
  CHECK_FALSE(thin.edges.beyond_half);
}

// ---- (b) strain fields -----------------------------------------------------------------------------

TEST_CASE("Simple shear confined to a layer gives the strain band thickness within one grid spacing", "[analysis]") {
  const double thickness = GENERATE(6.0, 10.0, 15.5);
  const auto [ref, cur] = sheared_layer(thickness, 0.05, 11);
  const strain::Particles p = ref.view(), q = cur.view();
  const strain::Grid grid = strain::grid_over(p, strain::AbsoluteSpacing{d50, d50});
  const strain::StrainField field = strain::compute_strain<strain::GreenStrain>(p, q, grid);
  const StrainBand band = strain_band(field, layer_frame());
  INFO("T = " << thickness << ": " << band.edges.reason);
  REQUIRE(band.found());
  CHECK_THAT(band.thickness_d50(), within_abs(thickness, 1.0));
  CHECK_THAT(band.edges.peak, within_abs(0.05, 0.01));
  CHECK(band.edges.background < 0.005);
  CHECK_FALSE(band.edges.reaches_top);

  // The same layer on a grid of half a D50: within half a D50.
  const strain::Grid fine = strain::grid_over(p, strain::AbsoluteSpacing{0.5 * d50, 0.5 * d50});
  const StrainBand b2 = strain_band(strain::compute_strain<strain::GreenStrain>(p, q, fine), layer_frame());
  REQUIRE(b2.found());
  CHECK_THAT(b2.thickness_d50(), within_abs(thickness, 0.5));
}

TEST_CASE("Rows outside the rough section and masked points do not enter the strain profile", "[analysis]") {
  // A band 6 thick over the rough section and 20 thick over the dead zones; masked points
  // inside the band carry a huge strain that must not count.
  const strain::StrainField f = shear_field(
      unit_grid(), [](double x, double y) { return y <= ((x >= 10.0 && x <= 110.0) ? 6.0 : 20.0) ? 1.0 : 0.0; },
      [](double x, double y) { return !(x > 50.0 && x < 60.0 && y < 3.0); });
  strain::StrainField g = f;
  for (std::size_t k = 0; k < g.size(); ++k)
    if (!g.inside[k]) g.strain[k] = {0.0, 0.0, 50.0};  // what a careless average would pick up
  const StrainBand band = strain_band(g, unit_frame());
  REQUIRE(band.found());
  CHECK_THAT(band.thickness_d50(), within_abs(6.5, 1e-9));  // 1 at y = 6, 0 at y = 7: half-way
  CHECK_THAT(band.edges.peak, within_abs(1.0, 1e-12));
  CHECK(band.rows.front().points == 92);  // 101 points of the rough section less the 9 masked
}

TEST_CASE("Degenerate strain fields give no band, with the reason", "[analysis]") {
  SECTION("no strain at all") {
    const StrainBand band = strain_band(shear_field(unit_grid(), [](double, double) { return 0.0; }), unit_frame());
    CHECK_FALSE(band.found());
    CHECK_THAT(band.edges.reason, Contains("no shear"));
    CHECK(std::isnan(band.thickness_d50()));
  }
  SECTION("uniform shear everywhere") {
    const StrainBand band = strain_band(shear_field(unit_grid(), [](double, double) { return 0.03; }), unit_frame());
    CHECK_FALSE(band.found());
    CHECK_THAT(band.edges.reason, Contains("no localisation"));
  }
  SECTION("every point masked") {
    const StrainBand band =
        strain_band(shear_field(
                        unit_grid(), [](double, double) { return 1.0; }, [](double, double) { return false; }),
                    unit_frame());
    CHECK_FALSE(band.found());
    CHECK_THAT(band.edges.reason, Contains("no inside grid points"));
    const Mound m = mound_of(shear_field(unit_grid(), [](double, double) { return 1.0; }), band, unit_frame());
    CHECK_FALSE(m.found);
    CHECK(std::isnan(m.height_d50));
    CHECK_FALSE(s2_orientation(shear_field(unit_grid(), [](double, double) { return 1.0; }), band, unit_frame()).found);
  }
}

// ---- (c) the mound ---------------------------------------------------------------------------------

TEST_CASE("A mound-shaped zone gives its peak height and position", "[analysis]") {
  // Strain 1 under a triangle 8 D50 high at the ends of the rough section and 25 at x = 70,
  // a little noise elsewhere.
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> noise(0.0, 0.02);
  std::vector<double> n(unit_grid().size());
  for (auto& v : n) v = noise(rng);
  const strain::Grid g = unit_grid();
  const strain::StrainField f = shear_field(g, [&](double x, double y) {
    const double h = 8.0 + 17.0 * std::max(0.0, 1.0 - std::abs(x - 70.0) / 50.0);
    return y <= h && x >= 10.0 && x <= 110.0 ? 1.0
                                             : n[g.index(static_cast<std::int32_t>(x), static_cast<std::int32_t>(y))];
  });
  const StrainBand band = strain_band(f, unit_frame());
  REQUIRE(band.found());
  const Mound m = mound_of(f, band, unit_frame());
  INFO(m.reason);
  REQUIRE(m.found);
  CHECK_THAT(m.height_d50, within_abs(25.0, 1.0));
  CHECK_THAT(m.x, within_abs(70.0, 2.0));
  CHECK_FALSE(m.reaches_top);
  CHECK(m.height_d50 > band.thickness_d50() + 5.0);  // the mound stands above the band's average
}

TEST_CASE("A high-strain patch not touching the surface is no mound", "[analysis]") {
  // A band of 5 at the surface and a detached patch at heights 20 to 24: the mound is the band.
  const strain::StrainField f = shear_field(unit_grid(), [](double x, double y) {
    if (y <= 5.0) return 1.0;
    return (y >= 20.0 && y <= 24.0 && x > 60.0 && x < 70.0) ? 1.0 : 0.0;
  });
  const StrainBand band = strain_band(f, unit_frame());
  REQUIRE(band.found());
  const Mound m = mound_of(f, band, unit_frame());
  REQUIRE(m.found);
  CHECK_THAT(m.height_d50, within_abs(6.0, 1e-9));  // the smoothed edge: y = 6 holds 1/3 of the band's strain
}

// ---- (d) orientations ------------------------------------------------------------------------------

TEST_CASE("The principal axis of an inclined band gives its angle within 1 degree", "[analysis]") {
  const double angle = GENERATE(0.0, 15.0, -26.0, 40.0, 75.0, 90.0);  // counter-clockwise from +x
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> noise(0.0, 0.05);
  const strain::StrainField f = shear_field(unit_grid(), [&](double x, double y) {
    return to_segment(x, y, 60.0, 20.0, angle, 15.0) <= 1.5 ? 1.0 : noise(rng);
  });
  std::vector<std::uint8_t> region(f.size());
  for (std::size_t k = 0; k < f.size(); ++k) region[k] = strain::max_shear(f.strain[k]) > 0.5;
  const BandAxis a = principal_axis(f, region, unit_frame());
  INFO("angle " << angle << ": " << a.reason);
  REQUIRE(a.found);
  CHECK_THAT(strain::detail::axis_angle(a.from_plus_x_deg - angle), within_abs(0.0, 1.0));  // modulo 180
  // The paper's frame is the mirror image: a band rising towards -x is positive.
  CHECK_THAT(strain::detail::axis_angle(a.theta_deg + angle), within_abs(0.0, 1.0));
  CHECK_THAT(a.cx, within_abs(60.0, 0.5));
  CHECK_THAT(a.cy, within_abs(20.0, 0.5));
  CHECK_THAT(a.length_d50, within_abs(33.0, 3.0));
  CHECK(a.elongation > 5.0);
}

TEST_CASE("paper_angle mirrors a line into the -x frame of band_orientation.hpp", "[analysis]") {
  CHECK(paper_angle(-26.0) == 26.0);  // rising towards -x
  CHECK(paper_angle(19.0) == -19.0);  // rising towards +x
  CHECK(paper_angle(0.0) == 0.0);
  CHECK(paper_angle(90.0) == 90.0);
  CHECK(paper_angle(154.0) == 26.0);
}

TEST_CASE("S2 along the surface and rupture bands at both ends come back with their angles", "[analysis]") {
  // S2: strain 1 from the surface to 6 D50 over the rough section. Above it, at 0.4: at the
  // right end a band rising towards -x at 26 degrees (the paper's right-end S1), at the left
  // end one rising towards +x at 19 degrees (in the paper's frame -19).
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> noise(0.0, 0.02);
  const strain::StrainField f = shear_field(unit_grid(), [&](double x, double y) {
    if (x >= 10.0 && x <= 110.0 && y <= 6.0) return 1.0;
    if (to_segment(x, y, 95.0, 12.5, 180.0 - 26.0, 10.0) <= 1.2) return 0.4;
    if (to_segment(x, y, 25.0, 12.5, 19.0, 10.0) <= 1.2) return 0.4;
    return noise(rng);
  });
  const BandFrame frame = unit_frame();
  const StrainBand band = strain_band(f, frame);
  REQUIRE(band.found());
  CHECK_THAT(band.thickness_d50(), within_abs(6.0, 1.0));

  const BandAxis s2 = s2_orientation(f, band, frame);
  INFO(s2.reason);
  REQUIRE(s2.found);
  CHECK_THAT(s2.theta_deg, within_abs(0.0, 0.5));
  CHECK_THAT(s2.length_d50, within_abs(100.0, 5.0));

  const RuptureBand right = rupture_orientation(f, band, frame, SurfaceEnd::right);
  INFO(right.band.reason);
  REQUIRE(right.band.found);
  CHECK_THAT(right.band.theta_deg, within_abs(26.0, 2.0));
  CHECK(right.band.cx > 80.0);
  const RuptureBand left = rupture_orientation(f, band, frame, SurfaceEnd::left);
  REQUIRE(left.band.found);
  CHECK_THAT(left.band.theta_deg, within_abs(-19.0, 2.0));
  CHECK(left.band.cx < 40.0);
  // The whole window is dominated by S2: nearly horizontal.
  REQUIRE(right.window.found);
  CHECK(std::abs(right.window.theta_deg) < 5.0);
}

TEST_CASE("Degenerate regions have no orientation, with the reason", "[analysis]") {
  const strain::StrainField f =
      shear_field(unit_grid(), [](double x, double y) { return std::hypot(x - 60.0, y - 20.0) <= 5.0 ? 1.0 : 0.0; });
  std::vector<std::uint8_t> region(f.size());
  for (std::size_t k = 0; k < f.size(); ++k) region[k] = strain::max_shear(f.strain[k]) > 0.5;
  const BandAxis blob = principal_axis(f, region, unit_frame());
  CHECK_FALSE(blob.found);
  CHECK_THAT(blob.reason, Contains("not elongated"));
  const BandAxis none = principal_axis(f, std::vector<std::uint8_t>(f.size(), 0), unit_frame());
  CHECK_FALSE(none.found);
  CHECK_THAT(none.reason, Contains("0 points"));
  CHECK(std::isnan(none.theta_deg));

  // A layer band with nothing above it: no rupture band at the ends.
  const strain::StrainField layer = shear_field(unit_grid(), [](double, double y) { return y <= 6.0 ? 1.0 : 0.0; });
  const StrainBand band = strain_band(layer, unit_frame());
  REQUIRE(band.found());
  const RuptureBand r = rupture_orientation(layer, band, unit_frame(), SurfaceEnd::right);
  CHECK_FALSE(r.band.found);
  CHECK_THAT(r.band.reason, Contains("no local band above S2"));
}

// ---- (e) theory inputs -----------------------------------------------------------------------------

TEST_CASE("phi_p is the arctangent of the peak stress ratio", "[analysis]") {
  CHECK_THAT(friction_angle_deg(std::tan(30.0 * deg)), within_abs(30.0, 1e-12));
  CHECK_THAT(friction_angle_deg(0.215), within_abs(12.13, 0.01));  // surface B of the paper
  CHECK(std::isnan(friction_angle_deg(0.0)));
  CHECK(std::isnan(friction_angle_deg(-0.3)));
}

TEST_CASE("The sampling regions are the paper's, over the displaced surface", "[analysis]") {
  BandFrame f;
  f.d50 = 0.7e-3, f.rough_x0 = 0.020, f.rough_x1 = 0.108, f.box_height = 0.028;
  const SamplingRegions r = sampling_regions(f, -1e-3);
  CHECK_THAT(r.lower_half.x0, within_abs(0.019, 1e-15));
  CHECK_THAT(r.lower_half.x1, within_abs(0.107, 1e-15));
  CHECK(r.lower_half.y0 == 0.0);
  CHECK_THAT(r.lower_half.y1, within_abs(0.014, 1e-15));
  CHECK_THAT(r.right_third.x0, within_abs(0.107 - 0.088 / 3.0, 1e-15));
  CHECK_THAT(r.right_third.x1, within_abs(0.107, 1e-15));
  CHECK_THAT(r.left_third.x1, within_abs(0.019 + 0.088 / 3.0, 1e-15));
  CHECK_THAT(r.right_third.y1, within_abs(0.014, 1e-15));
}

TEST_CASE("psi_p and beta of a region come from its own increments and give the four theories", "[analysis]") {
  // In the region: simple shear du_x/dy = 0.02 with a dilation e_yy = 0.002; outside it a
  // compression that would change both if it were averaged in.
  const strain::Grid g = unit_grid();
  strain::StrainField f = shear_field(g, [](double, double) { return 0.0; });
  const strain::Bounds region{10.0, 0.0, 110.0, 20.0};
  for (std::size_t k = 0; k < f.size(); ++k)
    f.strain[k] = region.contains(g.x_of(k), g.y_of(k)) ? strain::SymmetricStrain{0.0, 0.002, 0.01}
                                                        : strain::SymmetricStrain{-0.01, -0.01, 0.0};
  const double psi = std::asin(0.002 / std::hypot(0.002, 0.02)) / deg;
  const RegionTheory t = region_theory(30.0, f, region);
  INFO(t.reason);
  REQUIRE(t.theory);
  CHECK_THAT(t.dilation.psi_deg, within_abs(psi, 1e-9));
  // Compressive principal direction of this shear: -x frame, 45 + psi/2 from the mirrored
  // e1 direction; Roscoe's zero extension line of simple shear is horizontal.
  CHECK_THAT(t.theory->theta_R, within_abs(0.0, 1e-9));
  CHECK_THAT(t.theory->theta_C, within_abs(0.5 * (30.0 - psi), 1e-9));
  CHECK(t.dilation.points == 101 * 21);

  const RegionTheory none = region_theory(30.0, f, {200.0, 0.0, 300.0, 10.0});
  CHECK_FALSE(none.theory);
  CHECK_THAT(none.reason, Contains("no inside grid points"));
  const RegionTheory low = region_theory(3.0, f, region);  // psi above phi: outside the theories' domain
  CHECK_FALSE(low.theory);
  CHECK_THAT(low.reason, Contains("must be less than"));
}
