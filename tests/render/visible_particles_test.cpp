// Render tests: the particles chosen for drawing — nearest first, and only those a nearer
// sprite does not hide entirely — and the pixels of a sprite's disc.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "render/disc_rows.hpp"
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

TEST(VisibleParticles, AnEqualDiscRightBehindIsHidden) {
  // Orthographic sprites of equal size cover the same pixels: the back one cannot show.
  Particles p;
  p.add(0, 0.3f, 0);
  p.add(0, 0.0f, 0);
  const auto drawn = visible_particles_front_to_back(p.view(0.05f), orthographic_front(), kRaster);
  EXPECT_EQ(drawn, (std::vector<std::uint32_t>{1}));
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

TEST(VisibleParticles, OnlyStrictlyNearerSpritesHide) {
  // The dense layer that hides a particle 0.4 m (or 1e-6 m) behind it does not hide one at
  // its own depth: the rasteriser's depth test keeps the first of equal depths, and a
  // sprite's pixels outside the layer's would show.
  for (float behind : {0.4f, 1e-6f, 0.0f}) {
    Particles p;
    for (int i = -3; i <= 3; ++i)
      for (int k = -3; k <= 3; ++k) p.add(i * 0.03f, 0, k * 0.03f);
    p.add(0.015f, behind, 0.015f);
    const auto drawn = visible_particles_front_to_back(p.view(0.05f), orthographic_front(), kRaster);
    EXPECT_EQ(std::count(drawn.begin(), drawn.end(), 49u), behind > 0 ? 0 : 1) << "behind " << behind;
  }
}

TEST(VisibleParticles, OffImageParticlesAreAlwaysKept) {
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

// The culler against a count made pixel by pixel: a particle is drawn iff one of its pixels
// is not yet covered by a strictly nearer sprite (centred in the image and in the depth range:
// the culler keeps the others and does not let them hide anything). Blobs of random particles,
// perspective and orthographic, an image whose sides are not multiples of the 8-pixel tiles
// or the 64-row bands.
TEST(VisibleParticles, CullingAgreesWithAPixelByPixelCount) {
  const int width = 150, height = 130;
  std::uint64_t seed = 12345;
  auto uniform = [&seed] {  // 0..1
    seed = seed * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<float>(seed >> 40) / static_cast<float>(1ull << 24);
  };
  Camera perspective;
  perspective.eye = {0.4f, -2, 0.6f};
  perspective.target = {0, 0, 0};
  perspective.fov_y_degrees = 35;
  for (const Camera& camera : {perspective, orthographic_front()}) {
    Particles p;
    for (int i = 0; i < 3000; ++i) p.add(0.8f * uniform() - 0.4f, 0.6f * uniform() - 0.3f, 0.7f * uniform() - 0.35f);
    for (int i = 0; i < 20; ++i) p.add(1.2f * uniform() - 0.6f, 0, 0.3f);  // some off the image's sides
    const RenderView view = p.view(0.03f);
    ParticleCuller culler;
    const std::vector<std::uint32_t> all = culler.front_to_back(view, camera, {width, height, 255}, false);
    const std::vector<Sprite> sprites = culler.sprites();
    std::vector<float> nearest(static_cast<std::size_t>(width) * height, 1e30f);  // ndc depth
    std::vector<std::uint32_t> expected;
    for (std::uint32_t i : all) {
      const Sprite& s = sprites[i];
      bool shows = !s.inside;
      disc::for_each_row(s.x, s.y, s.radius, width, 0, height - 1, [&](int y, int x0, int x1) {
        for (int x = x0; x <= x1; ++x) {
          float& n = nearest[static_cast<std::size_t>(y) * width + x];
          shows = shows || !(n < s.depth);
          if (s.inside) n = std::min(n, s.depth);
        }
        return true;
      });
      if (shows) expected.push_back(i);
    }
    const std::vector<std::uint32_t> drawn = culler.front_to_back(view, camera, {width, height, 255}, true);
    EXPECT_EQ(drawn, expected) << (camera.orthographic ? "orthographic" : "perspective");
    EXPECT_LT(drawn.size(), all.size() / 2) << "most of a blob is hidden";
    EXPECT_GT(drawn.size(), 100u);
  }
}

// The pixels of a disc are those whose centres lie within its radius (to rounding on the rim).
TEST(VisibleParticles, DiscRowsHoldThePixelsWithinTheRadius) {
  for (const Sprite& s : {Sprite{10.3f, 7.8f, 4.6f}, Sprite{0.2f, 12.5f, 3.0f}, Sprite{5.5f, 5.5f, 0.5f}}) {
    std::vector<int> in(20 * 20, 0);
    disc::for_each_row(s.x, s.y, s.radius, 20, 0, 19, [&](int y, int x0, int x1) {
      for (int x = x0; x <= x1; ++x) ++in[y * 20 + x];
      return true;
    });
    for (int y = 0; y < 20; ++y)
      for (int x = 0; x < 20; ++x) {
        const float d = std::hypot(x + 0.5f - s.x, y + 0.5f - s.y);
        if (std::abs(d - s.radius) > 1e-4f) {
          EXPECT_EQ(in[y * 20 + x], d < s.radius ? 1 : 0) << x << "," << y;
        }
      }
  }
}

}  // namespace
}  // namespace decant::render
