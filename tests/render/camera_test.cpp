// Render tests: the camera's projection, its presets and --camera specs.
#include <gtest/gtest.h>

#include <cmath>

#include "render/camera.hpp"

namespace decant::render {
namespace {

const Box kFraming{{-0.2f, -0.2f, 0.0f}, {0.8f, 0.25f, 0.4f}};

TEST(Camera, TargetProjectsToTheImageCentre) {
  Camera spec = camera_from_spec("1,-2,0.5,0.25,0,0.1", kFraming, 4.0f / 3);
  for (const Camera& c : {side_camera(kFraming, 4.0f / 3), three_quarter_camera(kFraming, 4.0f / 3), spec}) {
    const Vec3 p = c.project(c.target, 640, 480);
    EXPECT_NEAR(p.x, 320, 1e-3);
    EXPECT_NEAR(p.y, 240, 1e-3);
    EXPECT_GT(p.z, 0);
    EXPECT_LT(p.z, 1);
  }
}

TEST(Camera, SideViewRunsXLeftToRightAndZUp) {
  const Camera c = side_camera(kFraming, 1);
  EXPECT_GT(c.forward().y, 0.9f);  // looks along +y
  const Vec3 left = c.project({0, 0, 0.2f}, 500, 500), right = c.project({0.5f, 0, 0.2f}, 500, 500);
  const Vec3 low = c.project({0.3f, 0, 0.0f}, 500, 500), high = c.project({0.3f, 0, 0.4f}, 500, 500);
  EXPECT_GT(right.x - left.x, 100);
  EXPECT_NEAR(right.y, left.y, 3);  // slightly from above: nearly level
  EXPECT_GT(low.y - high.y, 100);   // rows grow downwards
}

TEST(Camera, PresetsFitTheFramingBoxWithAMargin) {
  for (float aspect : {1.0f, 2.0f, 0.5f})
    for (const Camera& c : {side_camera(kFraming, aspect), three_quarter_camera(kFraming, aspect)}) {
      const int w = static_cast<int>(400 * aspect), h = 400;
      float min_x = 1e9f, max_x = -1e9f, min_y = 1e9f, max_y = -1e9f;
      for (float x : {kFraming.min.x, kFraming.max.x})
        for (float y : {kFraming.min.y, kFraming.max.y})
          for (float z : {kFraming.min.z, kFraming.max.z}) {
            const Vec3 p = c.project({x, y, z}, w, h);
            min_x = std::min(min_x, p.x);
            max_x = std::max(max_x, p.x);
            min_y = std::min(min_y, p.y);
            max_y = std::max(max_y, p.y);
          }
      EXPECT_GE(min_x, 0);
      EXPECT_LE(max_x, w);
      EXPECT_GE(min_y, 0);
      EXPECT_LE(max_y, h);
      // Centred, and tight in one direction: the box spans 1/1.08 of the width or the height.
      EXPECT_NEAR(0.5f * (min_x + max_x), 0.5f * w, 0.02f * w) << "aspect " << aspect;
      EXPECT_NEAR(0.5f * (min_y + max_y), 0.5f * h, 0.02f * h) << "aspect " << aspect;
      EXPECT_NEAR(std::max((max_x - min_x) / w, (max_y - min_y) / h), 1 / 1.08f, 0.01f) << "aspect " << aspect;
    }
}

TEST(Camera, PerspectiveMatchesPinholeGeometry) {
  Camera c;
  c.eye = {0, -2, 0};
  c.target = {0, 0, 0};
  c.fov_y_degrees = 60;
  // A point 1 m right of the axis at 2 m depth: x_ndc = (1 / 2) / tan(30 degrees) / aspect.
  const Vec3 p = c.project({1, 0, 0}, 200, 100);
  const float ndc = 0.5f / std::tan(30.0f * 3.14159265f / 180) / 2.0f;
  EXPECT_NEAR(p.x, (ndc + 1) * 100, 1e-3);
  EXPECT_NEAR(p.y, 50, 1e-3);
}

TEST(Camera, OrthographicKeepsSizeWithDistance) {
  Camera c;
  c.orthographic = true;
  c.ortho_height = 2;
  c.eye = {0, -5, 0};
  c.target = {0, 0, 0};
  const Vec3 near_point = c.project({0.5f, -1, 0}, 100, 100), far_point = c.project({0.5f, 2, 0}, 100, 100);
  EXPECT_NEAR(near_point.x, 75, 1e-3);
  EXPECT_NEAR(far_point.x, 75, 1e-3);
  EXPECT_LT(near_point.z, far_point.z);
}

TEST(Camera, SpecNamesPresetsOrGivesEyeTargetAndFov) {
  const Camera side = camera_from_spec("side", kFraming, 1);
  EXPECT_EQ(side.eye, side_camera(kFraming, 1).eye);
  const Camera tq = camera_from_spec("three-quarter", kFraming, 1);
  EXPECT_EQ(tq.eye, three_quarter_camera(kFraming, 1).eye);
  const Camera custom = camera_from_spec("1,-2,0.5,0.25,0,0.1,40", kFraming, 1);
  EXPECT_EQ(custom.eye, (Vec3{1, -2, 0.5f}));
  EXPECT_EQ(custom.target, (Vec3{0.25f, 0, 0.1f}));
  EXPECT_FLOAT_EQ(custom.fov_y_degrees, 40);
  EXPECT_FLOAT_EQ(camera_from_spec("1,-2,0.5,0.25,0,0.1", kFraming, 1).fov_y_degrees, Camera{}.fov_y_degrees);
}

TEST(Camera, BadSpecsSayWhatIsWrong) {
  auto message = [](const std::string& spec) {
    try {
      camera_from_spec(spec, kFraming, 1);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("top").find("not a number"), std::string::npos);
  EXPECT_NE(message("1,2,3").find("expected 6 or 7 numbers"), std::string::npos);
  EXPECT_NE(message("1,2,3,4,5,x").find("'x' is not a number"), std::string::npos);
  EXPECT_NE(message("1,2,3,4,5,6,").find("is not a number"), std::string::npos);
  EXPECT_NE(message("0,0,1,0,0,0").find("straight up or down"), std::string::npos);
  EXPECT_NE(message("1,1,1,1,1,1").find("coincide"), std::string::npos);
  EXPECT_NE(message("0,-1,0,0,0,0,180").find("field of view"), std::string::npos);
}

}  // namespace
}  // namespace decant::render
