// Glass tests: the CPU ray-cast of render/glass.hpp against Beer-Lambert worked by hand for
// rays through known walls, cut where an opaque surface stands, and the edges' lines.
// No OpenGL: the opaque image and its depths are made here.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "render/glass.hpp"

namespace decant::render {
namespace {

constexpr int kSize = 64;
constexpr float kWall = 0.02f;
constexpr std::uint8_t kBackground = 200;

// Looking along +y at a 0.4 m cube-shaped cavity with 2 cm walls, orthographic, 1 m high
// frame: the centre pixel's ray crosses the front wall, the cavity and the back wall face-on.
Camera camera_along_y() {
  Camera c;
  c.eye = {0, -3, 0.15f};
  c.target = {0, 0, 0.15f};
  c.orthographic = true;
  c.ortho_height = 1;
  return c;
}

RenderView one_container(ContainerRole role = ContainerRole::Target) {
  RenderView view;
  ContainerView c;
  c.name = "glass";
  c.shape.inner_size = {0.4f, 0.4f, 0.3f};
  c.shape.wall_thickness = kWall;
  c.role = role;
  view.containers.push_back(c);
  return view;
}

// A grey opaque image, every pixel at the given window depth.
struct Opaque {
  std::vector<std::uint32_t> rgba = std::vector<std::uint32_t>(kSize * kSize, 0xff000000u | kBackground * 0x010101u);
  std::vector<float> depth;
  explicit Opaque(float window_depth) : depth(kSize * kSize, window_depth) {}
  OpaqueImage image() { return {kSize, kSize, rgba.data(), depth.data()}; }
  const std::uint8_t* pixel(int x, int y) const {  // its R, G, B, A bytes
    return reinterpret_cast<const std::uint8_t*>(&rgba[static_cast<std::size_t>(y) * kSize + x]);
  }
};

// Window depth of view depth t for the orthographic camera.
float window_depth(const Camera& c, float t) { return (t - c.near_plane) / (c.far_plane - c.near_plane); }

// The glass's expected pixel over the background: cover of `length` metres, sheen 0.1 lit
// by `lit`, blended over grey.
float expected(float tint, float length, float lit, const Style& style) {
  const float x = style.glass_absorption * length, cover = 1 - 1 / (1 + x + 0.5f * x * x);
  const float alpha = 1 - (1 - cover) * 0.9f;
  return 255 * (tint * cover * 0.9f + lit * 0.1f) + kBackground * (1 - alpha);
}

const Vec3 kLight = Vec3{-0.35f, 0.6f, 0.72f} / length(Vec3{-0.35f, 0.6f, 0.72f});

TEST(Glass, ARayThroughTwoWallsIsTintedByTheirThickness) {
  const Camera camera = camera_along_y();
  const Style style;
  const GlassLayer glass(one_container(), camera, style, kLight, kSize, kSize);
  Opaque opaque(1);  // nothing opaque: the ray leaves through the back wall
  glass.composite_rows(opaque.image(), 0, kSize);
  // The front face's normal points at the eye: its light is the light's z.
  const Colour tint = style.glass[static_cast<int>(ContainerRole::Target)];
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(opaque.pixel(kSize / 2, kSize / 2)[k], expected(tint[k], 2 * kWall, kLight.z, style), 1.0) << k;
}

TEST(Glass, AnOpaqueSurfaceInsideTheCavityLeavesOnlyTheFrontWall) {
  const Camera camera = camera_along_y();
  const Style style;
  const GlassLayer glass(one_container(), camera, style, kLight, kSize, kSize);
  Opaque opaque(window_depth(camera, 3.0f));  // water at the cavity's centre plane, y = 0
  glass.composite_rows(opaque.image(), 0, kSize);
  const Colour tint = style.glass[static_cast<int>(ContainerRole::Target)];
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(opaque.pixel(kSize / 2, kSize / 2)[k], expected(tint[k], kWall, kLight.z, style), 1.0) << k;
  // One wall or two are told apart (red, the channel the green glass absorbs most).
  EXPECT_GT(std::abs(expected(tint[0], 2 * kWall, kLight.z, style) - expected(tint[0], kWall, kLight.z, style)), 5);
}

TEST(Glass, NothingIsDrawnOverWhatStandsInFrontOfIt) {
  const Camera camera = camera_along_y();
  const GlassLayer glass(one_container(), camera, Style{}, kLight, kSize, kSize);
  Opaque opaque(window_depth(camera, 2.5f));  // 28 cm in front of the front wall
  glass.composite_rows(opaque.image(), 0, kSize);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(opaque.pixel(kSize / 2, kSize / 2)[k], kBackground);
}

TEST(Glass, SideWallsSeenEdgeOnLookDenserThanFaceOnWalls) {
  const Camera camera = camera_along_y();
  const GlassLayer glass(one_container(), camera, Style{}, kLight, kSize, kSize);
  Opaque opaque(1);
  glass.composite_rows(opaque.image(), 0, kSize);
  // Column of the left wall (x in [-0.22, -0.20]) at 64 px per metre, and the centre column.
  const int wall_column = static_cast<int>((-0.21f + 0.5f) * kSize), row = kSize / 2;
  const std::uint8_t* side = opaque.pixel(wall_column, row);
  const std::uint8_t* face = opaque.pixel(kSize / 2, row);
  // A 44 cm run through the side wall absorbs far more than 4 cm: further from grey.
  EXPECT_GT(std::abs(side[2] - kBackground), 3 * std::abs(face[2] - kBackground));
}

TEST(Glass, PixelsOffTheContainerAreUntouched) {
  const Camera camera = camera_along_y();
  const GlassLayer glass(one_container(), camera, Style{}, kLight, kSize, kSize);
  Opaque opaque(1);
  glass.composite_rows(opaque.image(), 0, kSize);
  // x = -0.45 m is left of the outer box (-0.22): column 3; and above the rim (z > 0.3).
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(opaque.pixel(3, kSize / 2)[k], kBackground);
    EXPECT_EQ(opaque.pixel(kSize / 2, kSize - 3)[k], kBackground);
  }
}

TEST(Glass, EdgesAreDarkLinesHiddenBehindOpaqueSurfaces) {
  const Camera camera = camera_along_y();
  Style style;
  style.glass_absorption = 0;  // edges only (the sheen stays: walls' faces keep alpha 0.1)
  const GlassLayer glass(one_container(), camera, style, kLight, kSize, kSize);
  // The outer box's bottom front edge runs along x at z = -0.02: window row (z - 0.15 + 0.5) * 64.
  const int edge_row = static_cast<int>((-kWall - 0.15f + 0.5f) * kSize);
  Opaque seen(1);
  glass.composite_rows(seen.image(), 0, kSize);
  EXPECT_LT(seen.pixel(kSize / 2, edge_row)[0], kBackground / 2) << "an edge is drawn";
  Opaque hidden(window_depth(camera, 2.5f));
  glass.composite_rows(hidden.image(), 0, kSize);
  EXPECT_EQ(hidden.pixel(kSize / 2, edge_row)[0], kBackground) << "behind the opaque surface";
}

}  // namespace
}  // namespace decant::render
