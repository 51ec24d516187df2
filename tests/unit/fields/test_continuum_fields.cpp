// The coarse-grained fields (core/fields/): the contact stress's integral against the
// Love-Weber sum, each field on a lattice where it is known, D2min of an affine motion, the
// fabric of a hexagonal packing, and a consolidated interface-shear sample's mean stress
// against its walls.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstddef>
#include <numbers>
#include <vector>

#include <interphase/core/fields/continuum_fields.hpp>
#include <interphase/core/io/snapshot.hpp>
#include <interphase/core/scene/interface_shear.hpp>

#include "closeness.hpp"
#include "worlds.hpp"

using namespace interphase;
using namespace interphase::fields;
using namespace interphase::testing;
using interphase::scene::InterfaceShearSpec;
using interphase::scene::InterfaceShearTest;

namespace {

/// Grains of radius r on a lattice: square (spacing 2r) or hexagonal (touching rows), ids 1..,
/// all with velocity (vx, vy), spin omega and rotation theta, mass m.
io::Snapshot lattice(int nx, int ny, double r, bool hexagonal, double vx = 0.0, double vy = 0.0, double omega = 0.0,
                     double theta = 0.0) {
  io::Snapshot s;
  const double row = hexagonal ? std::sqrt(3.0) * r : 2.0 * r;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      s.id.push_back(static_cast<std::int64_t>(s.id.size() + 1));
      s.x.push_back(2.0 * r * i + (hexagonal && j % 2 ? r : 0.0));
      s.y.push_back(row * j);
      s.radius.push_back(r);
      s.rotation.push_back(theta);
      s.vx.push_back(vx);
      s.vy.push_back(vy);
      s.omega.push_back(omega);
      s.fx.push_back(0.0);
      s.fy.push_back(0.0);
      s.torque.push_back(0.0);
      s.mass.push_back(1e-3);
    }
  return s;
}

/// The touching pairs of a lattice as contacts, each pushing with force `fn` and no friction.
std::vector<ContactRecord> touching(const io::Snapshot& s, double fn) {
  std::vector<ContactRecord> c;
  for (std::size_t a = 0; a < s.size(); ++a)
    for (std::size_t b = a + 1; b < s.size(); ++b) {
      const double dx = s.x[b] - s.x[a], dy = s.y[b] - s.y[a], d = std::hypot(dx, dy);
      if (d > s.radius[a] + s.radius[b] + 1e-12) continue;
      c.push_back({s.id[a], s.id[b], s.x[a] + 0.5 * dx, s.y[a] + 0.5 * dy, dx / d, dy / d, fn, 0.0, 0.0, false});
    }
  return c;
}

/// The grid points at least `margin` inside the lattice's centres.
template <class F>
void for_interior(const CoarseFields& f, const io::Snapshot& s, double margin, F&& each) {
  const auto [x0, x1] = std::minmax_element(s.x.begin(), s.x.end());
  const auto [y0, y1] = std::minmax_element(s.y.begin(), s.y.end());
  for (std::size_t k = 0; k < f.grid.size(); ++k) {
    const double x = f.grid.x_of(k), y = f.grid.y_of(k);
    if (x > *x0 + margin && x < *x1 - margin && y > *y0 + margin && y < *y1 - margin) each(k);
  }
}

}  // namespace

TEST_CASE("The contact stress field integrates to the Love-Weber sum, walls included, for either kernel and any width",
          "[fields]") {
  // A settled pile in a box with a bump in its floor: pairs and wall contacts with friction.
  auto w = make_world<FullModel>(rubbery(), 0.5, 0.1, 0.3, 0.3);
  add_random_packing(w, 12, 12, 0.45e-3, 0.5e-3, 0.0, 0.0, 5, 0.93e-3);
  w.add_wall(Wall::polyline("box", {-0.5e-3, -0.5e-3, 5e-3, 10.7e-3, 10.7e-3},
                            {12e-3, -0.46e-3, -0.42e-3, -0.46e-3, 12e-3}, 0));
  w.set_gravity(0.0, -500.0);
  w.set_time_step(0.2 * w.mode_steps_at_force(w.estimated_working_force()).critical());
  w.initialise();
  w.run(6000);
  const io::Snapshot s = io::snapshot_of(w);
  const std::vector<ContactRecord> contacts = w.contacts();
  const auto sum = love_weber_sum(s, contacts);
  REQUIRE(std::abs(sum[3]) > 0.0);
  for (const KernelShape shape : {KernelShape::gaussian, KernelShape::lucy})
    for (const double width : {0.25, 1.0, 3.0}) {
      FieldOptions o;
      o.kernel = shape;
      o.width_d50 = width;
      o.spacing = strain::RelativeSpacing{0.5, 0.5};
      o.thickness = 0.01;
      const CoarseFields f = coarse_fields(s, &contacts, nullptr, o);
      INFO(kernel_name(shape) << ", width " << width << " D50");
      double xx = 0, xy = 0, yy = 0, skew = 0;
      const double cell = f.grid.dx * f.grid.dy * o.thickness;
      for (std::size_t k = 0; k < f.grid.size(); ++k) {
        xx += (f.column("sxx")[k] - f.column("sxx_kinetic")[k]) * cell;
        yy += (f.column("syy")[k] - f.column("syy_kinetic")[k]) * cell;
        xy += (f.column("sxy")[k] - f.column("sxy_kinetic")[k]) * cell;
        skew += f.column("s_skew")[k] * cell;
      }
      const double scale = std::abs(sum[0]) + std::abs(sum[3]);
      CHECK_THAT(xx, within_abs(sum[0], 1e-13 * scale));
      CHECK_THAT(yy, within_abs(sum[3], 1e-13 * scale));
      CHECK_THAT(xy, within_abs(0.5 * (sum[1] + sum[2]), 1e-13 * scale));
      CHECK_THAT(skew, within_abs(0.5 * (sum[1] - sum[2]), 1e-13 * scale));
      // The solid fraction integrates to the grains' area, the same way.
      double area = 0.0, grains = 0.0;
      for (const double v : f.column("solid_fraction")) area += v * f.grid.dx * f.grid.dy;
      for (const double r : s.radius) grains += std::numbers::pi * r * r;
      CHECK_THAT(area, within_rel(grains, 1e-13));
    }
}

TEST_CASE("Each field of a uniform lattice is the lattice's own value in its interior", "[fields]") {
  const double r = 0.5e-3;
  SECTION("square lattice, moving and spinning as one, rotated since the reference") {
    const io::Snapshot ref = lattice(20, 20, r, false, 0.0, 0.0, 0.0, 0.0);
    const io::Snapshot s = lattice(20, 20, r, false, 0.2, -0.1, 3.0, 0.25);
    const double fn = 2.0;
    const auto contacts = touching(s, fn);
    FieldOptions o;
    o.width_d50 = 1.5;
    o.thickness = 2e-3;
    const CoarseFields f = coarse_fields(s, &contacts, &ref, o);
    // Sums over the lattice and means carry the Gaussian's cut at 4 w, the stresses also the
    // midpoint rule of the branch-line integral.
    std::size_t checked = 0;
    for_interior(f, s, 5.0 * o.width_d50 * 2.0 * r, [&](std::size_t k) {
      ++checked;
      CHECK_THAT(f.column("solid_fraction")[k], within_rel(std::numbers::pi / 4.0, 1e-4));
      // Each grain has two contacts a cell of (2r)^2 with branch 2r: sigma = fn 2r / (4 r^2 t).
      CHECK_THAT(f.column("sxx")[k], within_rel(fn / (2.0 * r * o.thickness), 5e-4));
      CHECK_THAT(f.column("syy")[k], within_rel(fn / (2.0 * r * o.thickness), 5e-4));
      CHECK_THAT(f.column("sxy")[k], within_abs(0.0, 1e-9 * fn / (r * o.thickness)));
      CHECK_THAT(f.column("sxx_kinetic")[k], within_abs(0.0, 1e-9));  // no fluctuation about the mean
      CHECK_THAT(f.column("vx")[k], within_rel(0.2, 1e-12));
      CHECK_THAT(f.column("vy")[k], within_rel(-0.1, 1e-12));
      CHECK_THAT(f.column("density")[k], within_rel(1e-3 / (4.0 * r * r * o.thickness), 1e-4));
      CHECK_THAT(f.column("coordination")[k], within_rel(4.0, 1e-12));
      CHECK_THAT(f.column("spin")[k], within_rel(3.0, 1e-12));
      CHECK_THAT(f.column("rotation_increment")[k], within_rel(0.25, 1e-12));
      CHECK_THAT(f.column("d2min")[k], within_abs(0.0, 1e-30));  // nothing moved relative to the others
      CHECK_THAT(f.column("fabric_xx")[k], within_rel(0.5, 1e-4));
      CHECK_THAT(f.column("fabric_anisotropy")[k], within_abs(0.0, 2e-4));
      CHECK(f.column("inside")[k] == 1.0);
    });
    CHECK(checked >= 9);
  }
  SECTION("hexagonal packing: isotropic fabric, six contacts a grain") {
    // The contacts near a point weigh a little unequally by direction: the Gaussian is cut off
    // at 4 w, and the contacts just inside and just outside the cut differ by direction.
    // Isotropic to that truncation.
    const io::Snapshot s = lattice(30, 30, r, true);
    FieldOptions o;
    o.width_d50 = 2.0;
    const auto hex_contacts = touching(s, 1.0);
    const CoarseFields f = coarse_fields(s, &hex_contacts, nullptr, o);
    std::size_t checked = 0;
    for_interior(f, s, 18.0 * r, [&](std::size_t k) {
      ++checked;
      CHECK_THAT(f.column("fabric_xx")[k], within_rel(0.5, 1e-4));
      CHECK_THAT(f.column("fabric_yy")[k], within_rel(0.5, 1e-4));
      CHECK_THAT(f.column("fabric_xy")[k], within_abs(0.0, 1e-4));
      CHECK_THAT(f.column("fabric_anisotropy")[k], within_abs(0.0, 2e-4));
      CHECK_THAT(f.column("coordination")[k], within_rel(6.0, 1e-4));
      CHECK_THAT(f.column("solid_fraction")[k], within_rel(std::numbers::pi / (2.0 * std::sqrt(3.0)), 1e-3));
    });
    CHECK(checked > 20);
    CHECK_FALSE(f.has("d2min"));
    CHECK(f.notes.size() == 1);
    const CoarseFields bare = coarse_fields(s, nullptr, nullptr, o);  // no contacts known
    CHECK_FALSE(bare.has("sxx"));
    CHECK_FALSE(bare.has("fabric_xx"));
    CHECK(bare.column("solid_fraction") == f.column("solid_fraction"));
    CHECK(bare.notes.size() == 2);
  }
}

TEST_CASE("D2min is zero for an affine motion and marks the one grain that moved otherwise", "[fields]") {
  const double r = 0.5e-3;
  const io::Snapshot ref = lattice(15, 15, r, true);
  io::Snapshot cur = ref;
  // x' = F x + c with a shear, a stretch and a rotation in F.
  const double fxx = 1.02, fxy = 0.15, fyx = -0.05, fyy = 0.97;
  for (std::size_t k = 0; k < cur.size(); ++k) {
    cur.x[k] = fxx * ref.x[k] + fxy * ref.y[k] + 1e-3;
    cur.y[k] = fyx * ref.x[k] + fyy * ref.y[k] - 2e-3;
  }
  const double cutoff = 2.5 * 2.0 * r;
  const auto affine = d2min({ref.x, ref.y, cur.x, cur.y}, cutoff);
  for (const double v : affine) CHECK_THAT(v, within_abs(0.0, 1e-28));  // (1e-14 m)^2
  const std::size_t moved = 7 * 15 + 7;
  cur.x[moved] += 0.1 * r;
  const auto kicked = d2min({ref.x, ref.y, cur.x, cur.y}, cutoff);
  CHECK(kicked[moved] > 1e-3 * r * r);
  CHECK(kicked[0] == affine[0]);  // beyond the cutoff, nothing changed
  // A grain alone has no neighbourhood.
  const std::vector<double> one{0.0};
  CHECK(std::isnan(d2min({one, one, one, one}, cutoff)[0]));
}

TEST_CASE("A consolidated interface-shear sample's mean stress is its walls' tractions", "[fields][slow]") {
  InterfaceShearSpec spec;
  spec.length = 0.016;
  spec.height = 0.008;
  spec.dead_zone = 0.003;
  InterfaceShearTest<FullModel> test(spec);
  test.prepare([](const char*, double) {});
  const auto& w = test.world();
  const io::Snapshot s = io::snapshot_of(w);
  const auto contacts = w.contacts();
  FieldOptions o;
  o.thickness = spec.out_of_plane();
  o.width_d50 = 1.0;
  const CoarseFields f = coarse_fields(s, &contacts, nullptr, o);
  // Every horizontal line through the sample carries the top wall's force (there is no
  // gravity): the integral of syy along each row of points, across the whole grid (what the
  // kernel spreads past the side walls included), is that force.
  const double top = w.walls()[1].y.front(), d50 = spec.d50(), margin = 3.0 * d50;
  const double normal_force = w.walls()[1].fy;
  std::size_t rows = 0;
  for (std::int32_t j = 0; j < f.grid.ny; ++j) {
    const double y = f.grid.y(j);
    if (y < margin || y > top - margin) continue;
    double sum = 0.0;
    for (std::int32_t i = 0; i < f.grid.nx; ++i) sum += f.column("syy")[f.grid.index(i, j)] * f.grid.dx;
    INFO("row at y = " << y << " m, top wall " << normal_force << " N");
    CHECK_THAT(sum * o.thickness, within_rel(normal_force, 0.03));
    ++rows;
  }
  CHECK(rows >= 4);
  // The whole stress, the sample's mean times its area, is the moment of the boundary
  // tractions, sum over wall contacts of f (x) x_c, up to the grains' unbalanced forces
  // (sum F (x) x over the grains, zero at equilibrium).
  double boundary[4] = {}, whole[3] = {};
  for (const ContactRecord& c : contacts)
    if (c.with_wall()) {
      const double fx = c.fn * c.nx - c.ft * c.ny, fy = c.fn * c.ny + c.ft * c.nx;
      boundary[0] += fx * c.x, boundary[1] += fx * c.y, boundary[2] += fy * c.x, boundary[3] += fy * c.y;
    }
  for (std::size_t k = 0; k < f.grid.size(); ++k) {
    const double cell = f.grid.dx * f.grid.dy * o.thickness;
    whole[0] += (f.column("sxx")[k] - f.column("sxx_kinetic")[k]) * cell;
    whole[1] += (f.column("syy")[k] - f.column("syy_kinetic")[k]) * cell;
    whole[2] += (f.column("sxy")[k] - f.column("sxy_kinetic")[k]) * cell;
  }
  INFO("boundary moment xx " << boundary[0] << ", yy " << boundary[3] << " N m");
  CHECK_THAT(whole[0], within_rel(boundary[0], 0.02));
  CHECK_THAT(whole[1], within_rel(boundary[3], 0.02));
  CHECK_THAT(whole[2], within_abs(0.5 * (boundary[1] + boundary[2]), 0.02 * boundary[3]));
}
