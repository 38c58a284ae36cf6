// Render tests: the screen-space fluid surface (render/fluid_surface.hpp) — a flat pool's
// smoothed surface has flat normals, a ball of water shades with a sphere's normals and
// holds its thickness, and the renderer's two water looks cover the same pixels.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "render/fluid_surface.hpp"
#include "render/renderer.hpp"
#include "tests/render/render_test_support.hpp"

namespace decant::render {
namespace {

const Vec3 kLight = Vec3{-0.35f, 0.6f, 0.72f} / length(Vec3{-0.35f, 0.6f, 0.72f});

struct Water {
  std::vector<float> x, y, z, zero;
  RenderView view(float radius) {
    zero.assign(x.size(), 0.0f);
    RenderView v;
    v.x = x, v.y = y, v.z = z, v.vx = v.vy = v.vz = zero;
    v.particle_radius = radius;
    v.bounds = {{-1, -1, -1}, {1, 1, 1}};
    return v;
  }
};

// The surface drawn over a grey image at the far plane, for a camera and image size.
struct Drawn {
  FluidSurface surface;
  std::vector<std::uint32_t> rgba;
  std::vector<float> depth;
  Drawn(Water& water, float spacing, const Camera& camera, int w, int h)
      : rgba(static_cast<std::size_t>(w) * h, 0xff808080u), depth(static_cast<std::size_t>(w) * h, 1.0f) {
    const RenderView view = water.view(spacing / 2);
    ParticleCuller culler;
    culler.front_to_back(view, camera, {w, h, 255}, false);
    surface.set(view, camera, culler.sprites(), Style{}, w, h);
    surface.draw({w, h, rgba.data(), depth.data()}, kLight);
  }
};

float degrees_between(const Vec3& a, const Vec3& b) {
  return std::acos(std::clamp(dot(a, b), -1.0f, 1.0f)) * 180 / std::numbers::pi_v<float>;
}

Camera orthographic(const Vec3& eye, const Vec3& target, const Vec3& up, float height_m) {
  Camera c;
  c.orthographic = true;
  c.ortho_height = height_m;
  c.eye = eye, c.target = target, c.up = up;
  c.near_plane = 0.5f, c.far_plane = 6;
  return c;
}

// A pool three layers deep seen from straight above: the spheres' tops are bumps of up to
// a radius, one diameter apart; smoothed, the surface is level away from its rim.
TEST(FluidSurface, AFlatPoolRendersFlat) {
  const float s = 0.01f;
  Water water;
  for (int i = 0; i < 24; ++i)
    for (int j = 0; j < 24; ++j)
      for (int k = 0; k < 3; ++k)
        water.x.push_back((i - 11.5f) * s), water.y.push_back((j - 11.5f) * s), water.z.push_back(0.005f + k * s);
  const int W = 160, H = 160;
  const Camera camera = orthographic({0, 0, 2}, {0, 0, 0}, {0, 1, 0}, 0.3f);
  const Drawn drawn(water, s, camera, W, H);
  // The pool spans 0.24 m of 0.3 m: pixels 16 .. 144; its inner part, 12 pixels (4 sprite
  // radii) from the rim.
  int inner = 0;
  float worst = 0, raw_bumps = 0;
  double sum = 0;
  for (int y = 28; y < 132; ++y)
    for (int x = 28; x < 132; ++x) {
      ASSERT_TRUE(drawn.surface.covered(x, y)) << x << "," << y;
      ++inner;
      const float angle = degrees_between(drawn.surface.normal(x, y), {0, 0, 1});
      worst = std::max(worst, angle);
      sum += angle;
      raw_bumps = std::max(raw_bumps, std::abs(drawn.surface.raw_depth(x, y) - drawn.surface.raw_depth(28, 28)));
    }
  EXPECT_GT(raw_bumps, 0.3f * s / 2) << "the splatted spheres are bumps (else the test tests nothing)";
  // Unsmoothed, the spheres' fronts tilt up to 90 degrees; what is left is a ripple of a
  // few hundredths of a radius where the filter skipped the gaps between discs.
  EXPECT_LT(sum / inner, 2.0) << "mean degrees from level over " << inner << " pixels";
  EXPECT_LT(worst, 6.0f) << "degrees from level";
  // Three layers: 0.03 m of water everywhere inside.
  EXPECT_NEAR(drawn.surface.thickness(80, 80), 3 * s, 0.1f * 3 * s);
  // Covered where, and only where, the pool is (its sprites reach half a spacing out).
  EXPECT_FALSE(drawn.surface.covered(10, 80));
  EXPECT_FALSE(drawn.surface.covered(80, 150));
}

// A ball of water, seen side on: its normals are a sphere's, its thickness through the
// middle its diameter.
TEST(FluidSurface, ABallOfWaterShadesLikeASphere) {
  const float s = 0.01f, radius_in_spacings = 10;
  Water water;
  for (int i = -10; i <= 10; ++i)
    for (int j = -10; j <= 10; ++j)
      for (int k = -10; k <= 10; ++k)
        if (i * i + j * j + k * k <= radius_in_spacings * radius_in_spacings)
          water.x.push_back(i * s), water.y.push_back(j * s), water.z.push_back(0.3f + k * s);
  const float radius = std::cbrt(3.0f * water.x.size() / (4 * std::numbers::pi_v<float>)) * s;
  const int W = 128, H = 128;
  const float height_m = 0.3f;
  const Camera camera = orthographic({0, -3, 0.3f}, {0, 0, 0.3f}, {0, 0, 1}, height_m);
  const Drawn drawn(water, s, camera, W, H);
  const float pixels_per_m = H / height_m, centre = 0.5f * W;
  double sum = 0;
  int n = 0, off = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const float u = (x + 0.5f - centre) / (radius * pixels_per_m), v = (y + 0.5f - centre) / (radius * pixels_per_m);
      if (u * u + v * v > 0.8f * 0.8f) continue;  // the rim: the filter's half kernel
      ASSERT_TRUE(drawn.surface.covered(x, y));
      const float angle = degrees_between(drawn.surface.normal(x, y), {u, v, std::sqrt(1 - u * u - v * v)});
      sum += angle, ++n, off += angle > 20;
    }
  // A ball of particles on a lattice is terraced a spacing deep; smoothed over a spacing,
  // the terraces leave a few degrees.
  EXPECT_LT(sum / n, 8.0) << "mean degrees from the sphere's normal over " << n << " pixels";
  EXPECT_LT(off, n / 50) << "pixels more than 20 degrees off";
  EXPECT_NEAR(drawn.surface.thickness(W / 2, H / 2), 2 * radius, 0.1f * 2 * radius);
  // Lit from the upper left: the upper left of the ball is brighter than its lower right.
  auto brightness = [&](int x, int y) {
    const std::uint32_t c = drawn.rgba[static_cast<std::size_t>(y) * W + x];
    return (c & 255u) + ((c >> 8) & 255u) + ((c >> 16) & 255u);
  };
  const int d = static_cast<int>(0.45f * radius * pixels_per_m);
  EXPECT_GT(brightness(W / 2 - d, H / 2 + d), brightness(W / 2 + d, H / 2 - d) + 20);
}

// The renderer: spheres and surface cover the same pixels of the shipped scene, and the
// surface does not depend on culling (it culls nothing).
TEST(FluidSurface, TheTwoWaterLooksCoverTheSamePixels) {
  const State& state = test::pour_water_state(0);
  const Model& model = test::pour_water().model();
  const RenderView view = make_render_view(model, state);
  const int W = 240, H = 180;
  const Camera camera = side_camera(view_extent(view), static_cast<float>(W) / H);
  Renderer renderer(W, H);
  RenderView dry = view;
  dry.x = dry.y = dry.z = dry.vx = dry.vy = dry.vz = {};
  const Image empty = renderer.render(dry, camera);
  const Image spheres = renderer.render(view, camera);
  Style look;
  look.water_look = WaterLook::Surface;
  const Image surface = renderer.render(view, camera, look);
  look.cull_hidden_particles = false;
  EXPECT_EQ(renderer.render(view, camera, look).rgb, surface.rgb);
  int both = 0, either = 0;
  for (std::size_t p = 0; p < empty.rgb.size(); p += 3) {
    auto wet = [&](const Image& im) {
      int d = 0;
      for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(im.rgb[p + c] - empty.rgb[p + c]));
      return d > 6;
    };
    const bool a = wet(spheres), b = wet(surface);
    both += a && b, either += a || b;
  }
  ASSERT_GT(either, 500);
  EXPECT_GT(static_cast<double>(both) / either, 0.97) << both << " of " << either << " pixels";
}

}  // namespace
}  // namespace decant::render
