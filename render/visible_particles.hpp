// Render: which particles to draw, in which order — sorted front to back, without those whose
// whole sprite is already covered by nearer ones (most of a body of water), so the image is
// unchanged while llvmpipe rasterises only what can be seen.
#pragma once

#include <cstdint>
#include <vector>

#include "render/camera.hpp"
#include "render/render_view.hpp"

namespace decant::render {

struct SpriteRaster {
  int width = 0, height = 0;
  float max_point_size = 255;  // the implementation's largest gl_PointSize
};

// Sprite diameter in pixels at clip-space w: 2 r (height / 2) P[1][1] / w, as the shader has it.
float sprite_point_scale(const RenderView& view, const Camera& camera, int height);

namespace detail {
struct Sprite {
  float x = 0, y = 0, radius = 0;  // window pixels, origin bottom left
  float depth = 2;                 // normalised device z; behind the eye sorts last
  bool inside = false;             // centre inside the clip volume: OpenGL surely draws it
};
// One band of image rows culled on its own: the sprites touching it, those found visible,
// and the coverage mask's buffers.
struct CullBand {
  std::vector<std::uint32_t> members, visible;
  std::vector<std::uint64_t> mask_tiles;
};
}  // namespace detail

// Indices into the view's particles, nearest first (ties by index). With `cull`, a particle is
// left out only when every pixel its sprite could touch (its disc grown by one pixel) lies
// inside the disc (shrunk by one pixel) of a sprite drawn before it and clearly nearer.
// Sprites centred off the image or outside the depth range are always kept.
std::vector<std::uint32_t> visible_particles_front_to_back(const RenderView& view, const Camera& camera,
                                                           const SpriteRaster& raster, bool cull = true);

// The same, keeping its buffers from one call to the next: a renderer culls every frame, and
// fresh buffers of a frame's size cost page faults each time. The result lives until the
// next call.
class ParticleCuller {
 public:
  const std::vector<std::uint32_t>& front_to_back(const RenderView& view, const Camera& camera,
                                                  const SpriteRaster& raster, bool cull = true);

 private:
  std::vector<detail::Sprite> sprites_;
  std::vector<std::uint64_t> by_depth_, scratch_;  // depth key << 32 | index
  std::vector<std::uint32_t> order_, result_;
  std::vector<std::uint8_t> drawn_;
  std::vector<detail::CullBand> bands_;
};

}  // namespace decant::render
