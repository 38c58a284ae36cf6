// Render (internal): the bilateral filter's loop, compiled once per SIMD path (see
// engine/simd_variants.hpp); included by fluid_surface.cpp only. Taps outer, pixels inner
// and branch-free, so that the compiler vectorises across pixels (contiguous loads for rows
// and for columns alike; fluid_surface.cpp is built without errno or trapping maths).

namespace decant::render::DECANT_SIMD_NAMESPACE {

void bilateral_row(const BilateralTaps& taps, const float* in, std::ptrdiff_t stride, int n, float* out) {
  const int half = taps.half;
  const float inverse_range_squared = taps.inverse_range_squared;
  for (int start = 0; start < n; start += BilateralTaps::kPixels) {
    const int count = n - start < BilateralTaps::kPixels ? n - start : BilateralTaps::kPixels;
    const float* centre = in + start;
    float sum[BilateralTaps::kPixels], weights[BilateralTaps::kPixels];
    for (int i = 0; i < count; ++i) sum[i] = 0, weights[i] = 0;
    for (int t = -half; t <= half; ++t) {
      const float w = taps.weight[t + half];
      const float* sample = centre + t * stride;
      for (int i = 0; i < count; ++i) {
        const float d = sample[i] - centre[i];
        float r = 1 - d * d * inverse_range_squared;
        r = r > 0 ? r : 0;
        const float wr = w * r * r;
        sum[i] += wr * sample[i];
        weights[i] += wr;
      }
    }
    // The centre's own tap has weight w_0 > 0, so the sum of weights is never 0 (a pixel
    // without water, kNone, stays kNone: its water neighbours weigh 0).
    for (int i = 0; i < count; ++i) out[start + i] = sum[i] / weights[i];
  }
}

void splat_depth_row(const SplatRow& row, int x0, int x1, float* depth) {
  const float cx = row.cx, inverse_radius = row.inverse_radius, rest = row.rest, centre = row.depth,
              radius = row.radius;
  for (int x = x0; x <= x1; ++x) {
    const float nx = (static_cast<float>(x) + 0.5f - cx) * inverse_radius, h = rest - nx * nx;
    const float front = centre - radius * std::sqrt(h > 0 ? h : 0.0f);
    depth[x] = front < depth[x] ? front : depth[x];
  }
}

void splat_thickness_row(const SplatRow& row, int x0, int x1, float* thickness) {
  const float cx = row.cx, inverse_radius = row.inverse_radius, rest = row.rest, c = row.radius;
  for (int x = x0; x <= x1; ++x) {
    const float nx = (static_cast<float>(x) + 0.5f - cx) * inverse_radius, h = rest - nx * nx;
    const float positive = h > 0 ? h : 0.0f;
    thickness[x] += c * positive * positive;
  }
}

}  // namespace decant::render::DECANT_SIMD_NAMESPACE
