// Packaging smoke test: compiles against the installed (or add_subdirectory) interphase through
// the umbrella header alone, and drops one sphere onto a wall with the engine.
#include <interphase/interphase.hpp>

#include <cstdint>
#include <cstdio>
#include <string_view>

int main() {
  using namespace interphase;
  std::printf("interphase %s\n", version_string);
  if (std::string_view(version_string).empty()) return 1;

  const ElasticMaterial sand{2650.0, 29.0e9, 0.3};
  PairTable table(1);
  table.set(0, 0, make_pair_params(sand, sand, 0.5, 0.1));
  FullModel model;
  model.damping = {0.5, 0.5};
  World<FullModel> world(model, {sand}, table);
  world.add_particle(1, 0.0, 1.0e-3, 0.5e-3, 0, 0.0, -0.1);
  world.add_wall(Wall::polyline("floor", {-0.01, 0.01}, {0.0, 0.0}, 0));
  world.set_gravity(0.0, -9.81);
  world.set_time_step(0.2 * world.mode_steps_at_force(world.estimated_working_force()).critical());
  // 20 ms: the fall from 1 mm, the bounces and settling (the step is a fraction of a microsecond).
  world.run(static_cast<std::int64_t>(0.02 / world.time_step()));
  const double y = world.particles().get<field::Y>()[0];
  std::printf("a sphere dropped onto a wall is at y = %g m after %lld steps\n", y,
              static_cast<long long>(world.steps()));
  return y > 0.0 && y < 0.6e-3 ? 0 : 1;
}
