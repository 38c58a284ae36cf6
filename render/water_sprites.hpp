// Render: the water's sphere impostors, rasterised on the CPU into the opaque image that
// OpenGL drew (the floor) with a depth test, in bands of rows that can run in parallel.
// llvmpipe's fixed cost per point sprite (vertex work, binning, a fragment shader per 4x4
// block) made the water about half of a 10k-particle frame; here a sprite is about a hundred
// pixels of a few dozen operations each (render/README.md).
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "engine/vec3.hpp"
#include "render/glass.hpp"
#include "render/render_view.hpp"
#include "render/style.hpp"
#include "render/visible_particles.hpp"

namespace decant::render {

// One row of a sprite's pixels, for the per-pixel loop (render/water_sprites_simd.inl).
struct SpriteRow {
  float x = 0, inverse_radius = 0;  // centre column (window pixels) and 1 / radius
  float ny = 0;                     // the row's normal y: (row centre - sprite centre) / radius
  float depth = 1;                  // window depth
  Vec3 light, half_vector;
  Colour colour{};
};
// The loop, one per SIMD path: pixels x0 .. x0 + n - 1 of the row, given from x0.
namespace simd_baseline {
void shade_sprite_row(const SpriteRow& row, int x0, int n, std::uint32_t* rgba, float* depth);
}
namespace simd_x86_64_v3 {
void shade_sprite_row(const SpriteRow& row, int x0, int n, std::uint32_t* rgba, float* depth);
}

// The water's sprites of one frame, by band of image rows.
class WaterSprites {
 public:
  static constexpr int kBandRows = 16;

  WaterSprites();

  // Takes the particles `drawn` (indices into `view` and `sprites`, nearest first, as the
  // culler orders them), coloured as `style` says, for an image of width x height pixels.
  // Sprites behind the eye or outside the depth range are not drawn (as OpenGL clips points).
  void set(const RenderView& view, const std::vector<Sprite>& sprites, const std::vector<std::uint32_t>& drawn,
           const Style& style, int width, int height);

  int bands() const { return static_cast<int>(bands_.size()); }
  int first_row(int band) const { return band * kBandRows; }
  int end_row(int band) const { return std::min(height_, (band + 1) * kBandRows); }

  // Draws the sprites' pixels in the rows of `band` where each is nearer than what the pixel
  // holds (OpenGL's GL_LESS), colour and depth: since they come nearest first, the first
  // sprite over a pixel wins ties. A sphere impostor: the normal (x, y, sqrt(1 - x^2 - y^2))
  // across the disc, `light` diffuse over 35 % ambient and a small highlight along
  // `half_vector` (unit vectors in view space: x right, y up, z to the eye); the depth is the
  // centre's (window depth 0..1).
  void draw_band(int band, const OpaqueImage& image, const Vec3& light, const Vec3& half_vector) const;

 private:
  struct Drawn {
    float x, y, radius, depth;  // window pixels (origin bottom left), window depth
    Colour colour;
  };
  // Kept from frame to frame: fresh buffers of a frame's size cost page faults every time.
  std::vector<Drawn> sprites_;
  std::vector<std::vector<std::uint32_t>> bands_;  // the sprites touching each band, in order
  decltype(&simd_baseline::shade_sprite_row) shade_row_ = &simd_baseline::shade_sprite_row;
  int width_ = 0, height_ = 0;
};

}  // namespace decant::render
