// Render: each particle's sprite in the window, and which to draw, in which order — sorted
// front to back, without those whose whole sprite is already covered by nearer ones (most of
// a body of water), so the image is unchanged while only what can be seen is rasterised
// (render/water_sprites.hpp).
#pragma once

#include <cstdint>
#include <vector>

#include "render/camera.hpp"
#include "render/render_view.hpp"

namespace decant::render {

struct SpriteRaster {
  int width = 0, height = 0;
  float max_sprite_diameter = 255;  // pixels; sprites are at least 1 pixel across
};

// Sprite diameter in pixels at clip-space w is this over w: 2 r (height / 2) P[1][1].
float sprite_diameter_scale(const RenderView& view, const Camera& camera, int height);

// A particle's sprite in the window: a disc of pixels (render/disc_rows.hpp) at one depth.
struct Sprite {
  float x = 0, y = 0, radius = 0;  // window pixels, origin bottom left
  float depth = 2;                 // normalised device z; behind the eye sorts last
  bool inside = false;             // centre inside the clip volume
};

namespace detail {
// One band of image rows culled on its own: the sprites touching it, those found visible,
// and the coverage mask's buffers.
struct CullBand {
  std::vector<std::uint32_t> members, visible;
  std::vector<std::uint64_t> mask_tiles;
};
}  // namespace detail

// Indices into the view's particles, nearest first (ties by index). With `cull`, a particle is
// left out only when every pixel of its sprite (render/disc_rows.hpp) lies in the sprite of a
// particle drawn before it and strictly nearer: the rasteriser, drawing nearest first with a
// strict depth test, would not change that pixel. Sprites centred off the image or outside the
// depth range are always kept.
std::vector<std::uint32_t> visible_particles_front_to_back(const RenderView& view, const Camera& camera,
                                                           const SpriteRaster& raster, bool cull = true);

// The same, keeping its buffers from one call to the next: a renderer culls every frame, and
// fresh buffers of a frame's size cost page faults each time. The result lives until the
// next call.
class ParticleCuller {
 public:
  const std::vector<std::uint32_t>& front_to_back(const RenderView& view, const Camera& camera,
                                                  const SpriteRaster& raster, bool cull = true);
  // Every particle's sprite, by particle index, as of the last call.
  const std::vector<Sprite>& sprites() const { return sprites_; }

 private:
  std::vector<Sprite> sprites_;
  std::vector<std::uint64_t> by_depth_, scratch_;  // depth key << 32 | index
  std::vector<std::uint32_t> order_, result_;
  std::vector<std::uint8_t> drawn_;
  std::vector<detail::CullBand> bands_;
};

}  // namespace decant::render
