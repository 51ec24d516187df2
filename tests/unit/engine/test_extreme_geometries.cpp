// Extreme geometries: size ratios of 1:20, two thousand grains in one cell, crowded wall
// corners, grains crossing several skins a step. Every contact is listed and felt.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <limits>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "closeness.hpp"
#include "worlds.hpp"

using namespace interphase;
using namespace interphase::testing;

namespace {

using TagPair = std::pair<int, int>;

/// The neighbour list's pairs by tag (smaller first), sorted, duplicates kept.
template <class W>
std::vector<TagPair> listed_tag_pairs(const W& w) {
  const auto tag = w.particles().template get<field::Tag>();
  const auto& nl = w.neighbours();
  std::vector<TagPair> out;
  out.reserve(nl.size());
  for (std::size_t k = 0; k < nl.size(); ++k) {
    const int a = tag[static_cast<std::size_t>(nl.i()[k])], b = tag[static_cast<std::size_t>(nl.j()[k])];
    out.push_back({std::min(a, b), std::max(a, b)});
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// Brute force over all pairs: those with |x_a - x_b| < r_a + r_b + extra, by tag, sorted.
/// extra = 0 gives the touching pairs; extra = skin gives, right after a rebuild, exactly the
/// pairs the list must hold (the same arithmetic as NeighbourList::build).
template <class W>
std::vector<TagPair> brute_tag_pairs(const W& w, double extra) {
  const auto x = w.particles().template get<field::X>();
  const auto y = w.particles().template get<field::Y>();
  const auto r = w.particles().template get<field::Radius>();
  const auto tag = w.particles().template get<field::Tag>();
  std::vector<TagPair> out;
  const std::size_t n = w.size();
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b) {
      const double dx = x[b] - x[a], dy = y[b] - y[a];
      const double reach = r[a] + r[b] + extra;
      if (dx * dx + dy * dy < reach * reach) out.push_back({std::min(tag[a], tag[b]), std::max(tag[a], tag[b])});
    }
  std::sort(out.begin(), out.end());
  return out;
}

bool has_duplicates(const std::vector<TagPair>& sorted) {
  return std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end();
}

/// Required pairs the listed ones lack.
std::vector<TagPair> missing_pairs(const std::vector<TagPair>& listed, const std::vector<TagPair>& required) {
  std::vector<TagPair> out;
  std::set_difference(required.begin(), required.end(), listed.begin(), listed.end(), std::back_inserter(out));
  return out;
}

}  // namespace

TEST_CASE("A 1:20 packing keeps every contact listed, once, and conserves energy", "[engine][stability]") {
  // 64 large grains (r 0.95..1 mm) on a 2.2 mm square lattice, and in each of its 49
  // interstices a cluster of 45 small ones (r 0.05..0.06 mm, 0.126 mm apart): 2269 grains,
  // r_max / r_min = 20 exactly. Rubber-like, frictionless and undamped, with random velocities
  // (small ones up to 1 m/s per component, large ones, 8000 times heavier, up to 0.02 m/s: a
  // similar kinetic energy per grain) so that small grains cross their interstice and hit the
  // large ones and each other within the run. The total energy (kinetic and Hertz)
  // must stay constant to 1e-3: it grows if the step is unstable, and a contact the list
  // misses for a while is found later at a deep overlap, which adds elastic energy.
  auto w = make_world<FrictionlessModel>(rubbery(), 0.0, 0.0);
  const unsigned seed = GENERATE(1u, 2u);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double big = 1e-3, small = 0.05e-3, pitch = 2.2e-3, sub = 0.126e-3;
  int id = 1;
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 8; ++i) {
      const double r = id == 1 ? big : big * (0.95 + 0.05 * u(rng));
      const double vx = 0.02 * (2 * u(rng) - 1), vy = 0.02 * (2 * u(rng) - 1);
      w.add_particle(id++, i * pitch, j * pitch, r, 0, vx, vy);
    }
  const int large = id - 1;
  const double room = pitch / std::sqrt(2.0) - big - 1.2 * small - 0.02e-3;  // for small centres
  bool first_small = true;
  for (int cj = 0; cj < 7; ++cj)
    for (int ci = 0; ci < 7; ++ci)
      for (int b = -3; b <= 3; ++b)
        for (int a = -3; a <= 3; ++a) {
          if (std::hypot(a * sub, b * sub) > room) continue;
          const double r = first_small ? small : small * (1.0 + 0.2 * u(rng));
          first_small = false;
          const double vx = 2 * u(rng) - 1, vy = 2 * u(rng) - 1;
          w.add_particle(id++, (ci + 0.5) * pitch + a * sub, (cj + 0.5) * pitch + b * sub, r, 0, vx, vy);
        }
  REQUIRE(w.size() > 2000);
  const auto radius = w.particles().get<field::Radius>();
  REQUIRE_THAT(*std::max_element(radius.begin(), radius.end()) / *std::min_element(radius.begin(), radius.end()),
               within_rel(20.0, 1e-5));
  w.set_skin(0.2 * small);
  w.set_reorder_every(5);
  w.set_time_step(0.1 * w.mode_steps_at_force(w.estimated_working_force()).critical());
  w.initialise();
  REQUIRE(brute_tag_pairs(w, 0.0).empty());  // nothing touches at the start
  const double e0 = w.energy().total();
  double worst_energy = 0.0, worst_overlap = 0.0;
  std::size_t mixed_contacts = 0, contacts = 0;
  for (int round = 0; round < 6; ++round) {
    w.run(500);
    const auto listed = listed_tag_pairs(w);
    const auto required = brute_tag_pairs(w, 0.0);
    const auto missing = missing_pairs(listed, required);
    INFO("after " << w.steps() << " steps: " << listed.size() << " listed, " << required.size() << " touching, "
                  << missing.size() << " missing, rebuilds " << w.statistics().neighbour_rebuilds);
    CHECK_FALSE(has_duplicates(listed));
    CHECK(missing.empty());
    contacts += required.size();
    for (const auto& p : required) mixed_contacts += (p.first < large) != (p.second < large);
    worst_energy = std::max(worst_energy, std::abs(w.energy().total() - e0) / e0);
    worst_overlap = std::max(worst_overlap, w.max_overlap_ratio());
  }
  INFO("dt " << w.time_step() << " s, " << w.size() << " grains, touching pairs seen " << contacts << " (large-small "
             << mixed_contacts << "), largest relative energy change " << worst_energy << ", largest overlap ratio "
             << worst_overlap << ", rebuilds " << w.statistics().neighbour_rebuilds);
  CHECK(mixed_contacts > 20);  // the 1:20 contacts happened
  CHECK(w.statistics().neighbour_rebuilds > 20);
  CHECK(worst_energy < 1e-3);
  // The deepest head-on impact of two small grains at the largest relative speed (2 sqrt 2
  // m/s), in their radius (d / r does not depend on r at a given speed). A small grain pinched
  // between a large one and another grain goes somewhat deeper (0.085..0.104 r over seeds 1..6;
  // with the large grains at 0.2 m/s a pinched one reached 0.19 r: physics, not a fault).
  const double m_small = mass_properties(MassModel::sphere, small, rubbery().density).mass;
  const double impact =
      hertz_impact_overlap(2.0 * std::sqrt(2.0), 0.5 * m_small, w.pair_table()(0, 0).e_star, 0.5 * small) / small;
  INFO("head-on impact overlap of two small grains at 2.8 m/s: " << impact << " r");
  CHECK(worst_overlap < 1.5 * impact);
  CHECK_NOTHROW(w.check_health(1.5 * impact));
}

TEST_CASE("Two thousand grains in the one cell of a huge grain are listed exactly, and no contact is missed",
          "[engine][stability]") {
  // 2250 grains (r 0.09..0.1 mm, 0.2 mm apart, a 10 x 9 mm block) beside one of r = 10 mm,
  // which makes the cells 20 mm wide: the centres' bounding box (19.9 x 8.8 mm) is one cell,
  // so the list is built from 2251 grains in one cell. The huge grain drives into the block
  // at 0.5 m/s; the small ones move at up to 1 m/s and spin.
  auto w = make_world<FullModel>(rubbery(), 0.5, 0.1, 0.2, 0.2);
  add_random_packing(w, 50, 45, 0.09e-3, 0.1e-3, 1.0, 2000.0, 17, 0.2e-3);
  const double R = 10e-3;
  w.add_particle(9999, -R - 0.1e-3 + 2e-6, 4.4e-3, R, 0, 0.5, 0.0, 0.0);  // touches the grain at (0, 4.4 mm)
  const double skin = 0.01e-3;
  w.set_skin(skin);
  w.set_reorder_every(3);
  w.set_time_step(0.1 * w.mode_steps_at_force(w.estimated_working_force()).critical());
  w.initialise();
  auto extent = [&] {
    const auto x = w.particles().get<field::X>();
    const auto y = w.particles().get<field::Y>();
    const auto [x0, x1] = std::minmax_element(x.begin(), x.end());
    const auto [y0, y1] = std::minmax_element(y.begin(), y.end());
    return std::max(*x1 - *x0, *y1 - *y0);
  };
  REQUIRE(extent() < 2.0 * R);  // one cell holds every centre

  const auto listed0 = listed_tag_pairs(w);
  const auto reach0 = brute_tag_pairs(w, skin);
  const std::size_t lacking = missing_pairs(listed0, reach0).size(), extra = missing_pairs(reach0, listed0).size();
  INFO("at the start: " << listed0.size() << " pairs listed, " << reach0.size() << " within reach, " << lacking
                        << " of them not listed, " << extra << " listed beyond reach");
  CHECK_FALSE(has_duplicates(listed0));
  CHECK(lacking == 0);
  CHECK(extra == 0);
  // The lattice's nearest neighbours and a grain by the huge one, not the n^2 / 2 = 2.5e6
  // pairs of the cell: at most the four lattice neighbours of each grain (2 n pairs), of which
  // those whose radii add up to more than 0.2 mm - skin are within reach (about half).
  CHECK(listed0.size() > w.size() / 2);
  CHECK(listed0.size() < 2 * w.size());

  std::size_t missed = 0, duplicated = 0, exact_checks = 0, wrong_after_rebuild = 0, big_contacts = 0;
  const int huge_tag = static_cast<int>(w.size()) - 1;
  for (int s = 0; s < 200; ++s) {
    const auto rebuilds = w.statistics().neighbour_rebuilds;
    w.step();
    const auto listed = listed_tag_pairs(w);
    const auto required = brute_tag_pairs(w, 0.0);
    missed += missing_pairs(listed, required).size();
    duplicated += has_duplicates(listed);
    for (const auto& p : required) big_contacts += p.second == huge_tag;
    if (w.statistics().neighbour_rebuilds != rebuilds) {
      // Rebuilt in this step, after the drift: positions are those the list was built from.
      ++exact_checks;
      wrong_after_rebuild += listed != brute_tag_pairs(w, skin);
    }
  }
  INFO("dt " << w.time_step() << " s, rebuilds " << w.statistics().neighbour_rebuilds << " (" << exact_checks
             << " compared exactly), contacts with the huge grain summed over steps " << big_contacts
             << ", pairs listed now " << w.neighbours().size() << ", largest overlap ratio " << w.max_overlap_ratio());
  CHECK(missed == 0);
  CHECK(duplicated == 0);
  CHECK(wrong_after_rebuild == 0);
  CHECK(exact_checks >= 8);   // rebuilt every 20 steps or so
  CHECK(big_contacts > 200);  // the huge grain kept touching small ones
  CHECK(w.neighbours().size() < 2 * w.size());
  CHECK(extent() < 2.0 * R);
  CHECK_NOTHROW(w.check_health(0.1));
}

TEST_CASE("Grains crowding a wall corner stay inside it, with small overlaps, and come to rest",
          "[engine][stability]") {
  // Two corners at the origin: a floor and a side wall (two walls) with gravity at 45 degrees
  // into the corner, and a 40 degree V (one polyline, an acute vertex) with gravity down.
  // 200 rubber-like grains (r 0.4..0.5 mm) on a 1.1 mm lattice, nearest the corner first,
  // settle under 10 g with friction and damping. Each wall is a line through the origin,
  // described by its inward normal.
  const int geometry = GENERATE(0, 1);
  const double g = 98.1, r_min = 0.4e-3, r_max = 0.5e-3;
  auto w = make_world<FullModel>(rubbery(), 0.5, 0.1, 0.3, 0.3);
  std::vector<std::array<double, 2>> normals;
  const double L = 50e-3;
  if (geometry == 0) {
    w.add_wall(Wall::polyline("floor", {-1e-3, L}, {0.0, 0.0}, 0));
    w.add_wall(Wall::polyline("side", {0.0, 0.0}, {-1e-3, L}, 0));
    normals = {{0.0, 1.0}, {1.0, 0.0}};
    w.set_gravity(-g / std::sqrt(2.0), -g / std::sqrt(2.0));
  } else {
    const double half = 20.0 * std::acos(-1.0) / 180.0;
    const double sx = std::sin(half), cy = std::cos(half);
    w.add_wall(Wall::polyline("funnel", {-L * sx, 0.0, L * sx}, {L * cy, 0.0, L * cy}, 0));
    normals = {{cy, sx}, {-cy, sx}};  // left arm, right arm
    w.set_gravity(0.0, -g);
  }
  auto clearance = [&](double x, double y) {  // distance of a centre inside both walls
    double d = std::numeric_limits<double>::infinity();
    for (const auto& n : normals) d = std::min(d, n[0] * x + n[1] * y);
    return d;
  };
  std::vector<std::array<double, 2>> sites;
  for (int j = 0; j < 60; ++j)
    for (int i = -30; i < 30; ++i) {
      const double x = (i + 0.5) * 1.1e-3, y = (j + 0.5) * 1.1e-3;
      if (clearance(x, y) > r_max + 0.05e-3) sites.push_back({x, y});
    }
  std::sort(sites.begin(), sites.end(),
            [](const auto& a, const auto& b) { return std::hypot(a[0], a[1]) < std::hypot(b[0], b[1]); });
  REQUIRE(sites.size() >= 200);
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (std::size_t k = 0; k < 200; ++k) {
    const double radius = r_min + (r_max - r_min) * u(rng);
    const double vx = 0.05 * (2 * u(rng) - 1), vy = 0.05 * (2 * u(rng) - 1);
    w.add_particle(static_cast<std::int64_t>(k) + 1, sites[k][0], sites[k][1], radius, 0, vx, vy);
  }
  w.set_time_step(0.2 * w.mode_steps_at_force(w.estimated_working_force()).critical());
  w.initialise();
  // Wall contacts brute force: every (grain, wall) whose centre lies within r of one of the
  // wall's segments must have a contact in wall_contacts().
  auto missed_wall_contacts = [&] {
    const auto px = w.particles().get<field::X>();
    const auto py = w.particles().get<field::Y>();
    const auto pr = w.particles().get<field::Radius>();
    const auto tag = w.particles().get<field::Tag>();
    std::set<std::pair<int, int>> found;
    for (const auto& c : w.wall_contacts()) found.insert({c.tag, c.wall});
    std::size_t missed = 0;
    for (std::size_t k = 0; k < w.size(); ++k)
      for (std::size_t wi = 0; wi < w.walls().size(); ++wi) {
        const Wall& wall = w.walls()[wi];
        bool touching = false;
        for (std::size_t sgm = 0; sgm < wall.segments(); ++sgm) {
          const double t = std::clamp(
              segment_parameter(wall.x[sgm], wall.y[sgm], wall.x[sgm + 1], wall.y[sgm + 1], px[k], py[k]), 0.0, 1.0);
          const double cx = wall.x[sgm] + t * (wall.x[sgm + 1] - wall.x[sgm]);
          const double cy = wall.y[sgm] + t * (wall.y[sgm + 1] - wall.y[sgm]);
          touching = touching || std::hypot(cx - px[k], cy - py[k]) < pr[k];
        }
        missed += touching && found.count({tag[k], static_cast<int>(wi)}) == 0;
      }
    return missed;
  };
  double ke_peak = 0.0, ke_late = 0.0, worst_overlap = 0.0;
  std::size_t wall_missed = 0;
  const int steps = 20000;
  for (int s = 0; s < steps; s += 100) {
    w.run(100);
    wall_missed += missed_wall_contacts();
    const double ke = w.energy().kinetic();
    ke_peak = std::max(ke_peak, ke);
    if (s >= steps - 2000) ke_late = std::max(ke_late, ke);
    worst_overlap = std::max(worst_overlap, w.max_overlap_ratio());
    REQUIRE_NOTHROW(w.check_health());
  }
  const auto x = w.particles().get<field::X>();
  const auto y = w.particles().get<field::Y>();
  const auto r = w.particles().get<field::Radius>();
  double worst_wall = -1.0, lowest = 1.0;
  std::size_t at_both = 0;
  for (std::size_t k = 0; k < w.size(); ++k) {
    const double c = clearance(x[k], y[k]);
    worst_wall = std::max(worst_wall, 1.0 - c / r[k]);  // overlap with the nearer wall, in radii
    lowest = std::min(lowest, c / r[k]);
    int touching = 0;
    for (const auto& n : normals) touching += n[0] * x[k] + n[1] * y[k] < r[k];
    at_both += touching == 2;
  }
  INFO("geometry " << geometry << ", dt " << w.time_step() << " s over " << w.steps() << " steps: wall contacts "
                   << w.wall_contacts().size() << ", grains touching both walls " << at_both
                   << ", deepest wall overlap " << worst_wall << " r (lowest clearance " << lowest
                   << " r), deepest overlap of all " << worst_overlap << ", kinetic energy peak " << ke_peak
                   << " J, in the last 2000 steps at most " << ke_late << " J; wall contacts missed (sampled every "
                   << "100 steps) " << wall_missed);
  CHECK(wall_missed == 0);
  CHECK(lowest > 0.0);          // no centre beyond either wall
  CHECK(worst_wall < 0.05);     // wall overlaps below 0.05 r, measured from the geometry
  CHECK(worst_overlap < 0.05);  // every contact, as the engine measures it
  CHECK(w.wall_contacts().size() > 20);
  CHECK(ke_late < 1e-3 * ke_peak);
  CHECK_NOTHROW(w.check_health(0.05));
}

TEST_CASE("A grain crossing several skins in one step is felt on the first step it touches", "[engine][stability]") {
  // A rubber-like grain (r = 0.5 mm) moving at 1 m/s, with the skin set to a fifth of its
  // travel in one step (several skins a step, a small fraction of its radius): the list is
  // rebuilt every step. Frictionless and undamped, so the force is exactly Hertz at the overlap.
  const double r = 0.5e-3, v = 1.0;
  const bool against_wall = GENERATE(false, true);
  auto w = make_world<FrictionlessModel>(rubbery(), 0.0, 0.0);
  const double gap = 0.2e-3;  // between surfaces at the start
  w.add_particle(1, -gap - (against_wall ? r : 2.0 * r), 0.0, r, 0, v, 0.0);
  if (against_wall)
    w.add_wall(Wall::polyline("wall", {0.0, 0.0}, {-5e-3, 5e-3}, 0));
  else
    w.add_particle(2, 0.0, 0.0, r, 0);  // at rest
  w.set_time_step(0.1 * w.mode_steps_at_force(w.estimated_working_force()).critical());
  const double travel = v * w.time_step();
  w.set_skin(travel / 5.0);
  REQUIRE(travel < 0.05 * r);
  const PairParams p = w.pair_table()(0, 0);
  const double r_eff = against_wall ? r : 0.5 * r;
  w.initialise();
  int first_overlap = -1, first_force = -1, steps_touching = 0;
  double worst_force_error = 0.0;
  for (int s = 1; s <= 1000; ++s) {
    w.step();
    const auto x = w.particles().get<field::X>();
    const auto fx = w.particles().get<field::FX>();
    const auto mover = static_cast<std::size_t>(w.index_of_tag(0));
    const double overlap = against_wall ? r + x[mover] : 2.0 * r - std::abs(x[1 - mover] - x[mover]);
    const double force = against_wall ? w.walls()[0].fx : fx[1 - mover];  // on the wall / resting grain
    if (overlap > 0.0 && first_overlap < 0) first_overlap = s;
    if (force != 0.0 && first_force < 0) first_force = s;
    if (overlap > 0.0) {
      ++steps_touching;
      const double hertz = 4.0 / 3.0 * p.e_star * std::sqrt(r_eff) * std::pow(overlap, 1.5);
      worst_force_error = std::max(worst_force_error, std::abs(force - hertz) / hertz);
      if (!against_wall) {
        const auto listed = listed_tag_pairs(w);
        const bool just_the_pair = listed.size() == 1 && listed[0] == TagPair{0, 1};
        CHECK(just_the_pair);
      }
    } else {
      CHECK(force == 0.0);
    }
    if (s > first_overlap + 10 && overlap <= 0.0 && first_overlap > 0) break;  // bounced off
  }
  INFO((against_wall ? "against a wall" : "against a grain")
       << ": dt " << w.time_step() << " s, travel per step " << travel / w.skin() << " skins = " << travel / r
       << " r; first overlap at step " << first_overlap << ", first force at step " << first_force << ", touching for "
       << steps_touching << " steps, largest relative deviation from Hertz " << worst_force_error << ", rebuilds "
       << w.statistics().neighbour_rebuilds << " in " << w.steps() << " steps");
  REQUIRE(first_overlap > 1);
  CHECK(first_force == first_overlap);
  CHECK(steps_touching > 5);
  CHECK(worst_force_error < 1e-9);
  CHECK(w.statistics().neighbour_rebuilds > w.steps() / 2);
  // Nothing passed through: off the wall the grain bounced back at its speed; on the grain,
  // the two exchanged their velocities (equal masses, elastic).
  const auto vx = w.particles().get<field::VX>();
  const auto mover = static_cast<std::size_t>(w.index_of_tag(0));
  if (against_wall) {
    CHECK_THAT(vx[mover], within_rel(-v, 1e-3));
  } else {
    CHECK_THAT(vx[mover], within_abs(0.0, 1e-3 * v));
    CHECK_THAT(vx[1 - mover], within_rel(v, 1e-3));
  }
}

TEST_CASE("A grain crossing twenty skins a step through a field of grains misses no contact", "[engine][stability]") {
  // A 12 x 12 field of resting grains (r 0.4..0.5 mm, 1.6 mm apart) and a projectile
  // (r = 0.3 mm) fired at 3 m/s at a shallow angle through it, the skin a twentieth of its
  // travel per step; particles are reordered at every rebuild. Frictionless and undamped:
  // at every step every touching pair (brute force) must be listed, and a grain feels a
  // force exactly when it touches another.
  auto w = make_world<FrictionlessModel>(rubbery(), 0.0, 0.0);
  add_random_packing(w, 12, 12, 0.4e-3, 0.5e-3, 0.0, 0.0, 23, 1.6e-3);
  const double v = 3.0;
  w.add_particle(999, -1.2e-3, 0.5e-3, 0.3e-3, 0, v * std::cos(0.3), v * std::sin(0.3));
  w.set_time_step(0.1 * w.mode_steps_at_force(w.estimated_working_force()).critical());
  const double travel = v * w.time_step();
  w.set_skin(travel / 20.0);
  w.set_reorder_every(1);
  w.initialise();
  std::size_t missed = 0, wrong_force = 0, contacts = 0, duplicated = 0;
  std::set<int> hit;
  for (int s = 0; s < 3000; ++s) {
    w.step();
    const auto listed = listed_tag_pairs(w);
    const auto required = brute_tag_pairs(w, 0.0);
    missed += missing_pairs(listed, required).size();
    duplicated += has_duplicates(listed);
    contacts += required.size();
    std::vector<char> touching(w.size(), 0);
    for (const auto& pr : required) {
      touching[static_cast<std::size_t>(pr.first)] = touching[static_cast<std::size_t>(pr.second)] = 1;
      hit.insert(pr.first);
      hit.insert(pr.second);
    }
    const auto fx = w.particles().get<field::FX>();
    const auto fy = w.particles().get<field::FY>();
    for (std::int32_t t = 0; t < static_cast<std::int32_t>(w.size()); ++t) {
      const auto k = static_cast<std::size_t>(w.index_of_tag(t));
      wrong_force += (fx[k] != 0.0 || fy[k] != 0.0) != (touching[static_cast<std::size_t>(t)] != 0);
    }
  }
  INFO("dt " << w.time_step() << " s, travel per step " << travel / w.skin() << " skins; touching pair-steps "
             << contacts << ", grains ever touched " << hit.size() << ", rebuilds " << w.statistics().neighbour_rebuilds
             << ", reorders " << w.statistics().reorders);
  CHECK(missed == 0);
  CHECK(duplicated == 0);
  CHECK(wrong_force == 0);
  CHECK(hit.size() > 5);  // the projectile hit several grains (and they hit others)
  CHECK(w.statistics().reorders > 100);
  CHECK_NOTHROW(w.check_health(0.2));
}
