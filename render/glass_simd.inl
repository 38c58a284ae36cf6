// Render (internal): the glass's per-pixel loop, compiled once per SIMD path (see
// engine/simd_variants.hpp); included by glass.cpp only. Branch-free, so that the compiler
// vectorises it (glass.cpp is built without errno or trapping maths for that).

namespace decant::render::DECANT_SIMD_NAMESPACE {
namespace {
// By value, so that they become SIMD min, max and abs.
float min_of(float a, float b) { return a < b ? a : b; }
float max_of(float a, float b) { return a > b ? a : b; }
float abs_of(float a) { return a < 0 ? -a : a; }
}  // namespace

// Glass as absorbing material: the length of the ray inside the solid (outer box minus
// cavity) up to the first opaque surface, and the cover 1 - exp(-x), x = k length, taken as
// 1 - 1 / (1 + x + x^2 / 2) (within 1% for thin walls). Seen edge-on, the side walls are long
// and look solid. A faint sheen that follows the light shades the walls' faces (not the
// opening); nothing is drawn where an opaque surface stands in front of the glass.
void shade_glass(const GlassRow& row, int first, int n, const float* depth, GlassShade& out) {
  // Copies, so that the stores to `out` cannot alias them.
  const Vec3 o0 = row.origin, ox = row.origin_per_x, d0 = row.direction, dx = row.direction_per_x;
  const GlassSolid& solid = *row.solid;
  const float lo[3] = {solid.outer.min.x, solid.outer.min.y, solid.outer.min.z};
  const float hi[3] = {solid.outer.max.x, solid.outer.max.y, solid.outer.max.z};
  const float c_lo[3] = {solid.cavity.min.x, solid.cavity.min.y, solid.cavity.min.z};
  const float c_hi[3] = {solid.cavity.max.x, solid.cavity.max.y, solid.cavity.max.z};
  const float light_x0 = solid.sheen_light[0], light_x1 = solid.sheen_light[1], light_y0 = solid.sheen_light[2],
              light_y1 = solid.sheen_light[3], light_z0 = solid.sheen_light[4], light_z1 = solid.sheen_light[5];
  const float near = row.near, absorption = row.absorption;
  const float va = row.to_view.a, vb = row.to_view.b, vc = row.to_view.c, vd = row.to_view.e;
  float* alpha = out.alpha.data();
  float* tint = out.tint.data();
  float* sheen_light = out.sheen_light.data();
  for (int i = 0; i < n; ++i) {
    const float px = static_cast<float>(first + i) + 0.5f;
    const float o[3] = {o0.x + ox.x * px, o0.y + ox.y * px, o0.z + ox.z * px};
    const float d[3] = {d0.x + dx.x * px, d0.y + dx.y * px, d0.z + dx.z * px};
    // One division for the three axes: 1 / d_x = d_y d_z / (d_x d_y d_z).
    const float s[3] = {abs_of(d[0]) > 1e-9f ? d[0] : 1e-9f, abs_of(d[1]) > 1e-9f ? d[1] : 1e-9f,
                        abs_of(d[2]) > 1e-9f ? d[2] : 1e-9f};
    const float product_inverse = 1 / (s[0] * s[1] * s[2]);
    const float inverses[3] = {s[1] * s[2] * product_inverse, s[0] * s[2] * product_inverse,
                               s[0] * s[1] * product_inverse};
    float near_t[3], enter_cavity = -1e30f, leave = 1e30f, leave_cavity = 1e30f;
    for (int a = 0; a < 3; ++a) {
      const float inverse = inverses[a];
      const float t0 = (lo[a] - o[a]) * inverse, t1 = (hi[a] - o[a]) * inverse;
      const float u0 = (c_lo[a] - o[a]) * inverse, u1 = (c_hi[a] - o[a]) * inverse;
      near_t[a] = min_of(t0, t1);
      leave = min_of(leave, max_of(t0, t1));
      enter_cavity = max_of(enter_cavity, min_of(u0, u1));
      leave_cavity = min_of(leave_cavity, max_of(u0, u1));
    }
    const float enter = max_of(max_of(near_t[0], near_t[1]), near_t[2]);
    const float t_end = (va + vb * depth[i]) / (vc + vd * depth[i]);
    const float in_cavity = max_of(min_of(leave_cavity, t_end) - max_of(enter_cavity, enter), 0.0f);
    const float glass =
        max_of(min_of(leave, t_end) - enter - in_cavity, 0.0f) * std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    const float k = absorption * glass, cover = 1 - 1 / (1 + k + 0.5f * k * k);
    // The face the ray enters through: the last slab entered, ties to the first axis.
    const bool through_z = near_t[2] > max_of(near_t[0], near_t[1]), through_y = near_t[1] > near_t[0];
    const float light_x = d[0] < 0 ? light_x1 : light_x0, light_y = d[1] < 0 ? light_y1 : light_y0;
    const float light_z = d[2] < 0 ? light_z1 : light_z0;
    const float face_light = through_z ? light_z : through_y ? light_y : light_x;
    const float ex = o[0] + d[0] * enter, ey = o[1] + d[1] * enter, ez = o[2] + d[2] * enter;
    const bool opening = through_z & (ez > c_hi[2] - 1e-5f) & (abs_of(ex) < c_hi[0]) & (abs_of(ey) < c_hi[1]);
    const float sheen = opening ? 0.0f : 0.10f;
    // Missed, entered behind the near plane, or something opaque stands in front of the glass.
    const bool seen = (enter < leave) & (enter >= near) & (t_end >= 0.9999f * enter);
    alpha[i] = seen ? 1 - (1 - cover) * (1 - sheen) : 0.0f;
    tint[i] = cover * (1 - sheen);
    sheen_light[i] = face_light * sheen;
  }
}

// The shaded pixels over the row's RGBA words, as OpenGL blends premultiplied colour
// (ONE, ONE_MINUS_SRC_ALPHA) into 8-bit channels; pixels of alpha below 0.002 are left as
// they are, as a discarded fragment would leave them, and the alpha byte is kept. One word
// per pixel, so that a vector holds whole pixels.
void blend_glass(const GlassShade& shade, const Colour& glass, int n, std::uint32_t* rgba) {
  const float r = glass[0], g = glass[1], b = glass[2];
  const float* alpha = shade.alpha.data();
  const float* tint = shade.tint.data();
  const float* sheen_light = shade.sheen_light.data();
  auto channel = [](float v) {  // 0..1 (never negative here) to a byte, rounded
    return static_cast<std::uint32_t>(static_cast<std::int32_t>(min_of(v, 1.0f) * 255 + 0.5f));
  };
  for (int i = 0; i < n; ++i) {
    const bool drawn = alpha[i] >= 0.002f;
    const float a = drawn ? alpha[i] : 0.0f, t = drawn ? tint[i] : 0.0f, l = drawn ? sheen_light[i] : 0.0f;
    const float keep = (1 - a) * (1 / 255.0f);
    const std::uint32_t p = rgba[i];
    const float p_r = static_cast<float>(static_cast<std::int32_t>(p & 255u));
    const float p_g = static_cast<float>(static_cast<std::int32_t>((p >> 8) & 255u));
    const float p_b = static_cast<float>(static_cast<std::int32_t>((p >> 16) & 255u));
    rgba[i] = channel(r * t + l + p_r * keep) | channel(g * t + l + p_g * keep) << 8 |
              channel(b * t + l + p_b * keep) << 16 | (p & 0xff000000u);
  }
}

}  // namespace decant::render::DECANT_SIMD_NAMESPACE
