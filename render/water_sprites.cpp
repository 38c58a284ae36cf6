#include "render/water_sprites.hpp"

#include <cmath>

#include "engine/simd_path.hpp"
#include "render/disc_rows.hpp"

#define DECANT_SIMD_BODY "render/water_sprites_simd.inl"
#include "engine/simd_variants.hpp"

namespace decant::render {
WaterSprites::WaterSprites() {
#if DECANT_HAVE_X86_64_V3_PATH
  if (best_simd_path() == SimdPath::X86_64_V3) shade_row_ = &simd_x86_64_v3::shade_sprite_row;
#endif
}

void WaterSprites::set(const RenderView& view, const std::vector<Sprite>& sprites,
                       const std::vector<std::uint32_t>& drawn, const Style& style, int width, int height) {
  width_ = width, height_ = height;
  const bool with_speed = style.colour_by_speed && view.vx.size() == view.size() && view.vy.size() == view.size() &&
                          view.vz.size() == view.size();
  sprites_.clear();
  for (std::uint32_t i : drawn) {
    const Sprite& s = sprites[i];
    if (s.radius <= 0 || !(std::abs(s.depth) < 1)) continue;  // behind the eye, or clipped
    Colour colour = style.water;
    if (with_speed) {
      const float speed = std::sqrt(view.vx[i] * view.vx[i] + view.vy[i] * view.vy[i] + view.vz[i] * view.vz[i]);
      const float f = std::clamp(speed / style.speed_for_full_colour, 0.0f, 1.0f);
      for (int k = 0; k < 3; ++k) colour[k] = style.water[k] + f * (style.fast_water[k] - style.water[k]);
    }
    sprites_.push_back({s.x, s.y, s.radius, 0.5f * s.depth + 0.5f, colour});
  }
  const int bands = (height + kBandRows - 1) / kBandRows;
  bands_.resize(bands);
  for (auto& members : bands_) members.clear();
  for (std::uint32_t k = 0; k < sprites_.size(); ++k) {
    const Drawn& s = sprites_[k];
    const disc::PixelRect r = disc::rect(s.x, s.y, s.radius, width, height);
    if (r.x0 > r.x1 || r.y0 > r.y1) continue;  // off the image
    for (int b = r.y0 / kBandRows; b <= r.y1 / kBandRows; ++b) bands_[b].push_back(k);
  }
}

void WaterSprites::draw_band(int band, const OpaqueImage& image, const Vec3& light, const Vec3& half_vector) const {
  const int row0 = first_row(band), row1 = end_row(band) - 1;
  for (std::uint32_t k : bands_[band]) {
    const Drawn& s = sprites_[k];
    SpriteRow row{s.x, 1 / s.radius, 0, s.depth, light, half_vector, s.colour};
    disc::for_each_row(s.x, s.y, s.radius, width_, row0, row1, [&](int y, int x0, int x1) {
      const std::size_t at = static_cast<std::size_t>(y) * width_ + x0;
      row.ny = (static_cast<float>(y) + 0.5f - s.y) * row.inverse_radius;
      shade_row_(row, x0, x1 - x0 + 1, image.rgba + at, image.depth + at);
      return true;
    });
  }
}

}  // namespace decant::render
