// Render tests: a rollout's framing. The pourer lifted 30 cm out of what the first state's
// framing shows stays in the picture, with every particle of every drawn state, when the
// framing grows by each of them (include_view), as `decant render` and
// decant.render_rollout frame a rollout.
#include <gtest/gtest.h>

#include <vector>

#include "engine/simulation.hpp"
#include "render/rollout.hpp"

namespace decant::render {
namespace {

constexpr int kWidth = 160, kHeight = 120;

bool in_picture(const Camera& camera, const Vec3& p) {
  const Vec3 pixel = camera.project(p, kWidth, kHeight);
  return pixel.x >= 0 && pixel.x <= kWidth && pixel.y >= 0 && pixel.y <= kHeight && pixel.z >= 0 && pixel.z <= 1;
}

// Whether every particle and every corner of every container of the view is in the picture.
bool all_in_picture(const Camera& camera, const RenderView& view) {
  for (std::size_t i = 0; i < view.size(); ++i)
    if (!in_picture(camera, {view.x[i], view.y[i], view.z[i]})) return false;
  for (const ContainerView& c : view.containers)
    for (const Vec3& corner : box_corners(container_world_box(c)))
      if (!in_picture(camera, corner)) return false;
  return true;
}

TEST(RolloutFraming, EveryDrawnStateKeepsTheLiftedPourerAndEveryParticleInThePicture) {
  Simulation sim(load_scene_file("scenes/pour_water.json"));
  std::vector<State> drawn{sim.state()};
  for (int k = 1; k <= 30; ++k) {
    ASSERT_TRUE(sim.step({0, 0.01f, 0}));  // up 1 cm a step
    if (k % 10 == 0) drawn.push_back(sim.state());
  }
  Box framing = view_extent(make_render_view(sim.model(), drawn.front()));
  for (const State& state : drawn) framing = include_view(framing, make_render_view(sim.model(), state));
  const float aspect = static_cast<float>(kWidth) / kHeight;
  const Box first = view_extent(make_render_view(sim.model(), drawn.front()));
  for (const char* spec : {"side", "three-quarter"}) {
    const Camera whole = camera_from_spec(spec, framing, aspect);
    for (const State& state : drawn)
      EXPECT_TRUE(all_in_picture(whole, make_render_view(sim.model(), state))) << spec << " step " << state.step;
    // The complaint: the first state's framing loses the lifted pourer.
    EXPECT_FALSE(all_in_picture(camera_from_spec(spec, first, aspect), make_render_view(sim.model(), drawn.back())))
        << spec;
  }
}

}  // namespace
}  // namespace decant::render
