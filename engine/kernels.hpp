// Engine: SPH smoothing kernels of support h (Mueller et al. 2003): poly6 for density,
// spiky for gradients, Akinci's spline for cohesion. Inline: they sit in every hot loop.
#pragma once

#include <cmath>
#include <numbers>

namespace decant {

struct Kernels {
  float h = 0, h2 = 0;
  float poly6_coefficient = 0;       // 315 / (64 pi h^9)
  float spiky_gradient_coefficient = 0;  // -45 / (pi h^6)
  float cohesion_coefficient = 0;    // 32 / (pi h^9)

  explicit Kernels(float support = 1.0f) : h(support), h2(support * support) {
    const double hd = support, pi = std::numbers::pi;
    poly6_coefficient = static_cast<float>(315.0 / (64.0 * pi * std::pow(hd, 9)));
    spiky_gradient_coefficient = static_cast<float>(-45.0 / (pi * std::pow(hd, 6)));
    cohesion_coefficient = static_cast<float>(32.0 / (pi * std::pow(hd, 9)));
  }

  // W_poly6 from the squared distance; zero outside the support.
  float poly6(float r2) const {
    if (r2 >= h2) return 0.0f;
    const float d = h2 - r2;
    return poly6_coefficient * d * d * d;
  }
  // The scalar s with grad W_spiky(r) = s * r (r the vector from neighbour to particle).
  float spiky_gradient_scale(float r2) const {
    if (r2 >= h2 || r2 <= 0.0f) return 0.0f;
    const float r = std::sqrt(r2);
    const float d = h - r;
    return spiky_gradient_coefficient * d * d / r;
  }
  // The scalar s with grad W_poly6(r) = s * r.
  float poly6_gradient_scale(float r2) const {
    if (r2 >= h2) return 0.0f;
    const float d = h2 - r2;
    return -6.0f * poly6_coefficient * d * d;
  }
  // Akinci et al. 2013 cohesion spline C(r).
  float cohesion(float r2) const {
    if (r2 >= h2 || r2 <= 0.0f) return 0.0f;
    const float r = std::sqrt(r2);
    const float a = (h - r) * (h - r) * (h - r) * r * r * r;
    if (2.0f * r > h) return cohesion_coefficient * a;
    const float h6 = h2 * h2 * h2;
    return cohesion_coefficient * (2.0f * a - h6 / 64.0f);
  }
};

}  // namespace decant
