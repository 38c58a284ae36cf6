// Render tests: the particles chosen for drawing — nearest first, and only those a nearer
// sprite does not hide entirely.
#include <gtest/gtest.h>

#include <algorithm>

#include "render/visible_particles.hpp"

namespace decant::render {
namespace {

struct Particles {
  std::vector<float> x, y, z;
  void add(float px, float py, float pz) {
    x.push_back(px);
    y.push_back(py);
    z.push_back(pz);
  }
  RenderView view(float radius) const {
    RenderView v;
    v.x = x;
    v.y = y;
    v.z = z;
    v.particle_radius = radius;
    v.bounds = {{-1, -1, -1}, {1, 1, 1}};
    return v;
  }
};

// Looking along +y, 1 m tall over 100 pixels: a 5 cm radius is a 10-pixel-wide disc.
Camera orthographic_front() {
  Camera c;
  c.orthographic = true;
  c.ortho_height = 1;
  c.eye = {0, -2, 0};
  c.target = {0, 0, 0};
  c.near_plane = 0.5f;
  c.far_plane = 4;
  return c;
}

const SpriteRaster kRaster{100, 100, 255};

TEST(VisibleParticles, SortedNearestFirstWithTiesInIndexOrder) {
  Particles p;
  p.add(0.3f, 0.5f, 0);
  p.add(-0.3f, -0.5f, 0);
  p.add(0.0f, 0.1f, 0.2f);
  p.add(0.2f, 0.1f, -0.2f);
  const auto order = visible_particles_front_to_back(p.view(0.02f), orthographic_front(), kRaster, false);
  EXPECT_EQ(order, (std::vector<std::uint32_t>{1, 2, 3, 0}));
}

TEST(VisibleParticles, AnEqualDiscRightBehindIsKeptForSafety) {
  // Orthographic sprites of equal size coincide: the one-pixel margins keep the back one.
  Particles p;
  p.add(0, 0.3f, 0);
  p.add(0, 0.0f, 0);
  const auto drawn = visible_particles_front_to_back(p.view(0.05f), orthographic_front(), kRaster);
  EXPECT_EQ(drawn, (std::vector<std::uint32_t>{1, 0}));
}

TEST(VisibleParticles, APartlyUncoveredParticleIsKept) {
  for (float shift : {0.005f, 0.02f, 0.08f}) {  // half a pixel, two pixels, most of the disc
    Particles p;
    p.add(shift, 0.3f, 0);
    p.add(0, 0.0f, 0);
    const auto drawn = visible_particles_front_to_back(p.view(0.05f), orthographic_front(), kRaster);
    EXPECT_EQ(drawn.size(), 2u) << "shift " << shift;
  }
}

TEST(VisibleParticles, UnionsOfNearerSpritesHideButTheirGapsDoNot) {
  // A dense front layer (spacing 0.6 radius) hides a particle behind it; a sparse one
  // (touching discs leave gaps between four of them) does not.
  for (float spacing : {0.03f, 0.1f}) {
    Particles p;
    for (int i = -3; i <= 3; ++i)
      for (int k = -3; k <= 3; ++k) p.add(i * spacing, 0, k * spacing);
    p.add(0.5f * spacing, 0.4f, 0.5f * spacing);  // behind the middle of four front particles
    const auto drawn = visible_particles_front_to_back(p.view(0.05f), orthographic_front(), kRaster);
    const bool behind_drawn = std::find(drawn.begin(), drawn.end(), 49u) != drawn.end();
    EXPECT_EQ(behind_drawn, spacing > 0.05f) << "spacing " << spacing;
  }
}

TEST(VisibleParticles, OnlyClearlyNearerSpritesHide) {
  // The dense layer that hides a particle 0.4 m behind it does not hide one 1e-7 m behind.
  for (float behind : {0.4f, 1e-7f}) {
    Particles p;
    for (int i = -3; i <= 3; ++i)
      for (int k = -3; k <= 3; ++k) p.add(i * 0.03f, 0, k * 0.03f);
    p.add(0.015f, behind, 0.015f);
    const auto drawn = visible_particles_front_to_back(p.view(0.05f), orthographic_front(), kRaster);
    EXPECT_EQ(std::count(drawn.begin(), drawn.end(), 49u), behind > 0.1f ? 0 : 1) << "behind " << behind;
  }
}

TEST(VisibleParticles, OffImageParticlesAreLeftToOpenGl) {
  Particles p;
  p.add(0, 0, 0);
  p.add(0.52f, 0.3f, 0);  // centre just off the right edge, its disc reaches in
  p.add(5, 0.3f, 0);      // far off
  p.add(0, -3, 0);        // behind the eye
  const auto drawn = visible_particles_front_to_back(p.view(0.05f), orthographic_front(), kRaster);
  EXPECT_EQ(drawn.size(), 4u);
}

TEST(VisibleParticles, PerspectiveSpritesShrinkWithDistance) {
  Camera c;
  c.eye = {0, -2, 0};
  c.target = {0, 0, 0};
  c.fov_y_degrees = 40;
  Particles p;
  p.add(0, 0.5f, 0);  // farther, so smaller on screen: inside the nearer disc
  p.add(0, 0, 0);
  EXPECT_EQ(visible_particles_front_to_back(p.view(0.05f), c, kRaster), (std::vector<std::uint32_t>{1}));
  p.z[0] = 0.05f;  // now half of it shows above the nearer one
  EXPECT_EQ(visible_particles_front_to_back(p.view(0.05f), c, kRaster), (std::vector<std::uint32_t>{1, 0}));
}

}  // namespace
}  // namespace decant::render
