#include "render/visible_particles.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>

#include <tbb/parallel_for.h>

namespace decant::render {
namespace {

// A float's bits as an unsigned key with the same order (negative depths first).
std::uint32_t ordered_bits(float f) {
  const std::uint32_t u = std::bit_cast<std::uint32_t>(f);
  return (u & 0x80000000u) ? ~u : (u | 0x80000000u);
}

// Stable LSD radix sort of indices by key, 3 passes of 11 bits.
std::vector<std::uint32_t> sorted_by_key(const std::vector<std::uint32_t>& keys) {
  const std::size_t n = keys.size();
  std::vector<std::uint32_t> order(n), scratch(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<std::uint32_t>(i);
  for (int shift = 0; shift < 32; shift += 11) {
    std::array<std::uint32_t, 2048> count{};
    for (std::uint32_t i : order) ++count[(keys[i] >> shift) & 2047];
    std::uint32_t sum = 0;
    for (std::uint32_t& c : count) {
      const std::uint32_t here = c;
      c = sum;
      sum += here;
    }
    for (std::uint32_t i : order) scratch[count[(keys[i] >> shift) & 2047]++] = i;
    order.swap(scratch);
  }
  return order;
}

// One bit per pixel: set where a drawn sprite surely wins the depth test against anything
// farther (sprites are drawn at their centre's depth, nearest first). A second mask marks
// 8x8 tiles that are wholly covered, so that sprites deep inside the water are found hidden
// with a few word tests.
class CoverageMask {
 public:
  CoverageMask(int width, int height)
      : width_(width), height_(height), words_per_row_((width + 63) / 64), tiles_x_((width + 7) / 8),
        tiles_y_((height + 7) / 8), bits_(static_cast<std::size_t>(words_per_row_) * height, 0),
        full_tiles_(static_cast<std::size_t>(tiles_x_) * tiles_y_, 0) {}

  bool covered(int row, int x0, int x1) const {  // pixels x0..x1 inclusive
    const std::uint64_t* words = &bits_[static_cast<std::size_t>(row) * words_per_row_];
    for (int w = x0 / 64; w <= x1 / 64; ++w) {
      const std::uint64_t m = mask(w, x0, x1);
      if ((words[w] & m) != m) return false;
    }
    return true;
  }
  void cover(int row, int x0, int x1) {
    std::uint64_t* words = &bits_[static_cast<std::size_t>(row) * words_per_row_];
    for (int w = x0 / 64; w <= x1 / 64; ++w) words[w] |= mask(w, x0, x1);
  }
  // Whether every tile meeting the pixel rectangle [x0,x1] x [y0,y1] is wholly covered.
  bool tiles_full(int x0, int y0, int x1, int y1) const {
    for (int ty = y0 / 8; ty <= y1 / 8; ++ty)
      for (int tx = x0 / 8; tx <= x1 / 8; ++tx)
        if (!full_tiles_[static_cast<std::size_t>(ty) * tiles_x_ + tx]) return false;
    return true;
  }
  // Re-examines the tiles meeting the rectangle after cover() calls.
  void update_tiles(int x0, int y0, int x1, int y1) {
    for (int ty = y0 / 8; ty <= y1 / 8; ++ty)
      for (int tx = x0 / 8; tx <= x1 / 8; ++tx) {
        std::uint8_t& full = full_tiles_[static_cast<std::size_t>(ty) * tiles_x_ + tx];
        if (full) continue;
        const int px0 = tx * 8, px1 = std::min(px0 + 7, width_ - 1), py1 = std::min(ty * 8 + 7, height_ - 1);
        bool all = true;
        for (int y = ty * 8; all && y <= py1; ++y) all = covered(y, px0, px1);
        full = all;
      }
  }

 private:
  static std::uint64_t mask(int word, int x0, int x1) {
    const int lo = std::max(x0 - word * 64, 0), hi = std::min(x1 - word * 64, 63);
    const std::uint64_t upto_hi = hi == 63 ? ~0ull : (2ull << hi) - 1;
    return upto_hi & ~((1ull << lo) - 1);
  }
  int width_, height_, words_per_row_, tiles_x_, tiles_y_;
  std::vector<std::uint64_t> bits_;
  std::vector<std::uint8_t> full_tiles_;
};

// The pixels a disc's rows can touch: [x0,x1] x [y0,y1], clipped; empty if x0 > x1.
struct PixelRect {
  int x0, y0, x1, y1;
};

// floor and ceil without a libm call (x86-64's baseline has no rounding instruction).
int floor_to_int(float v) {
  const int i = static_cast<int>(v);
  return i - (v < static_cast<float>(i));
}
int ceil_to_int(float v) { return -floor_to_int(-v); }

PixelRect disc_rect(float cx, float cy, float radius, int width, int height) {
  return {std::max(0, ceil_to_int(cx - radius - 0.5f)), std::max(0, ceil_to_int(cy - radius - 0.5f)),
          std::min(width - 1, floor_to_int(cx + radius - 0.5f)), std::min(height - 1, floor_to_int(cy + radius - 0.5f))};
}

// Calls f(row, x0, x1) for the pixels whose centres lie within `radius` of (cx, cy), in rows
// [row0, row1] and columns [0, width), until f returns false.
template <class F>
void for_each_disc_row(float cx, float cy, float radius, int width, int row0, int row1, F&& f) {
  if (radius <= 0) return;
  const PixelRect r = disc_rect(cx, cy, radius, width, row1 + 1);
  const float r2 = radius * radius;
  for (int y = std::max(r.y0, row0); y <= r.y1; ++y) {
    const float dy = static_cast<float>(y) + 0.5f - cy;
    const float half = std::sqrt(std::max(0.0f, r2 - dy * dy));
    const int x0 = std::max(0, ceil_to_int(cx - half - 0.5f));
    const int x1 = std::min(width - 1, floor_to_int(cx + half - 0.5f));
    if (x0 <= x1 && !f(y, x0, x1)) return;
  }
}

struct Sprite {
  float x = 0, y = 0, radius = 0;  // window pixels, origin bottom left
  float depth = 2;                 // normalised device z; behind the eye sorts last
  bool inside = false;             // centre inside the clip volume: OpenGL surely draws it
};

// OpenGL computes depths in its own float arithmetic: a sprite only hides those at least
// kDepthGap farther, so rounding can never turn a hidden sprite into a visible one.
constexpr float kDepthGap = 2e-5f;
constexpr float kMargin = 0.1f;  // pixels; OpenGL snaps sprite centres to 1/256 pixel
constexpr int kBandRows = 64;    // a multiple of the 8-pixel tiles

// The front-to-back pass restricted to the image rows [row0, row1]: `members` are the ranks
// (positions in depth order) of the inside sprites touching these rows, ascending. Returns
// the ranks of those visible in these rows. Pixels are independent, so bands are too.
std::vector<std::uint32_t> visible_in_band(const std::vector<Sprite>& sprites, const std::vector<std::uint32_t>& order,
                                           const std::vector<std::uint32_t>& members, int width, int row0, int row1) {
  std::vector<std::uint32_t> visible;
  CoverageMask mask(width, row1 - row0 + 1);
  std::size_t next_to_cover = 0;  // visible sprites before this one have been added to the mask
  for (std::uint32_t rank : members) {
    const Sprite& s = sprites[order[rank]];
    for (; next_to_cover < visible.size() && sprites[order[visible[next_to_cover]]].depth < s.depth - kDepthGap;
         ++next_to_cover) {
      const Sprite& near = sprites[order[visible[next_to_cover]]];
      if (near.radius <= kMargin) continue;
      for_each_disc_row(near.x, near.y, near.radius - kMargin, width, row0, row1, [&](int row, int x0, int x1) {
        mask.cover(row - row0, x0, x1);
        return true;
      });
      const PixelRect r = disc_rect(near.x, near.y, near.radius - kMargin, width, row1 + 1);
      if (r.x0 <= r.x1 && std::max(r.y0, row0) <= r.y1)
        mask.update_tiles(r.x0, std::max(r.y0, row0) - row0, r.x1, r.y1 - row0);
    }
    const PixelRect r = disc_rect(s.x, s.y, s.radius + kMargin, width, row1 + 1);
    bool hidden = mask.tiles_full(r.x0, std::max(r.y0, row0) - row0, r.x1, r.y1 - row0);
    if (!hidden) {
      hidden = true;
      for_each_disc_row(s.x, s.y, s.radius + kMargin, width, row0, row1, [&](int row, int x0, int x1) {
        hidden = mask.covered(row - row0, x0, x1);
        return hidden;
      });
    }
    if (!hidden) visible.push_back(rank);
  }
  return visible;
}

}  // namespace

float sprite_point_scale(const RenderView& view, const Camera& camera, int height) {
  const float aspect = 1;  // P[1][1] does not depend on the aspect ratio
  return view.particle_radius * static_cast<float>(height) * camera.projection_matrix(aspect)(1, 1);
}

std::vector<std::uint32_t> visible_particles_front_to_back(const RenderView& view, const Camera& camera,
                                                           const SpriteRaster& raster, bool cull) {
  const std::size_t n = view.size();
  const Mat4 clip = camera.projection_matrix(static_cast<float>(raster.width) / raster.height) * camera.view_matrix();
  const float scale = sprite_point_scale(view, camera, raster.height);
  std::vector<Sprite> sprites(n);
  std::vector<std::uint32_t> keys(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = clip.transform({view.x[i], view.y[i], view.z[i]});
    Sprite& s = sprites[i];
    if (c[3] > 0) {
      const float nx = c[0] / c[3], ny = c[1] / c[3];
      s = {(nx + 1) * 0.5f * raster.width, (ny + 1) * 0.5f * raster.height,
           0.5f * std::clamp(scale / c[3], 1.0f, raster.max_point_size), c[2] / c[3], false};
      s.inside = std::abs(nx) < 1 && std::abs(ny) < 1 && std::abs(s.depth) < 1;
    }
    keys[i] = ordered_bits(s.depth);
  }
  const std::vector<std::uint32_t> order = sorted_by_key(keys);
  if (!cull) return order;

  // Sprites centred off the image or outside the depth range are left to OpenGL; the others
  // join the bands of rows their discs touch.
  const int bands = (raster.height + kBandRows - 1) / kBandRows;
  std::vector<std::vector<std::uint32_t>> members(bands);
  std::vector<std::uint8_t> drawn(n, 0);  // by rank
  for (std::uint32_t rank = 0; rank < n; ++rank) {
    const Sprite& s = sprites[order[rank]];
    if (!s.inside) {
      drawn[rank] = 1;
      continue;
    }
    const PixelRect r = disc_rect(s.x, s.y, s.radius + kMargin, raster.width, raster.height);
    for (int b = r.y0 / kBandRows; b <= r.y1 / kBandRows; ++b) members[b].push_back(rank);
  }
  std::vector<std::vector<std::uint32_t>> visible(bands);
  tbb::parallel_for(0, bands, [&](int b) {
    visible[b] = visible_in_band(sprites, order, members[b], raster.width, b * kBandRows,
                                 std::min(raster.height, (b + 1) * kBandRows) - 1);
  });
  for (const auto& band : visible)
    for (std::uint32_t rank : band) drawn[rank] = 1;
  std::vector<std::uint32_t> result;
  for (std::uint32_t rank = 0; rank < n; ++rank)
    if (drawn[rank]) result.push_back(order[rank]);
  return result;
}

}  // namespace decant::render
