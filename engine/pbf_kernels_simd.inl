// Engine (internal): the PBF kernels, compiled once per SIMD path (see
// engine/simd_variants.hpp); included by pbf_kernels.cpp only.
//
// Kernel values are accumulated without their constant factors (applied once per
// particle): poly6 as (h^2 - r^2)^3, the spiky gradient as (h - r)^2 / r times the offset.
// Out-of-range pairs, the list padding among them, contribute exactly zero through the
// max(., 0) clamps. The `omp simd` reductions vectorise across neighbours.

namespace decant::DECANT_SIMD_NAMESPACE {
namespace {

constexpr float kTinySquared = 1e-20f;
constexpr int kFluid = NeighbourLists::kFluidCapacity, kBoundary = NeighbourLists::kBoundaryCapacity;

// The spiky gradient's radial factor (h - r)^2 / r, zero beyond h.
inline float spiky_term(float r2, float h) {
  const float r = std::sqrt(std::max(r2, kTinySquared));
  const float e = std::max(h - r, 0.0f);
  return e * e / r;
}
// The poly6 kernel's (h^2 - r^2)^3, zero beyond h.
inline float poly6_term(float r2, float h2) {
  const float d = std::max(h2 - r2, 0.0f);
  return d * d * d;
}

void density_block(const StepContext& c, std::size_t begin, std::size_t end) {
  const Workspace& w = c.w;
  const PbfConstants& k = c.k;
  const float *__restrict px = w.px.data(), *__restrict py = w.py.data(), *__restrict pz = w.pz.data();
  const WorldBoundarySamples& b = w.boundary;
  const float *__restrict bx = b.x.data(), *__restrict by = b.y.data(), *__restrict bz = b.z.data();
  const float* __restrict bvolume = b.volume.data();
  float *__restrict density = c.w.density.data(), *__restrict lambda = c.w.lambda.data();
  const float m_over_rho0 = k.mass / k.rest_density;
  for (std::size_t i = begin; i < end; ++i) {
    const float xi = px[i], yi = py[i], zi = pz[i];
    float w_sum = 0, gx = 0, gy = 0, gz = 0, grad2 = 0;
    const std::uint32_t* list = w.neighbours.fluid.data() + i * kFluid;
    const int count = w.neighbours.fluid_count[i];
#pragma omp simd reduction(+ : w_sum, gx, gy, gz, grad2)
    for (int q = 0; q < count; ++q) {
      const std::uint32_t j = list[q];
      const float dx = xi - px[j], dy = yi - py[j], dz = zi - pz[j];
      const float r2 = dx * dx + dy * dy + dz * dz;
      w_sum += poly6_term(r2, k.h2);
      const float s = spiky_term(r2, k.h);
      gx += s * dx;
      gy += s * dy;
      gz += s * dz;
      grad2 += s * s * r2;
    }
    float bw_sum = 0, bgx = 0, bgy = 0, bgz = 0;
    const std::uint32_t* blist = w.neighbours.boundary.data() + i * kBoundary;
    const int bcount = w.neighbours.boundary_count[i];
#pragma omp simd reduction(+ : bw_sum, bgx, bgy, bgz)
    for (int q = 0; q < bcount; ++q) {
      const std::uint32_t j = blist[q];
      const float dx = xi - bx[j], dy = yi - by[j], dz = zi - bz[j];
      const float r2 = dx * dx + dy * dy + dz * dz;
      const float vb = bvolume[j];
      bw_sum += vb * poly6_term(r2, k.h2);
      const float s = vb * spiky_term(r2, k.h);
      bgx += s * dx;
      bgy += s * dy;
      bgz += s * dz;
    }
    const float h6 = k.h2 * k.h2 * k.h2;
    const float rho = k.poly6 * (k.mass * (h6 + w_sum) + k.rest_density * bw_sum);
    density[i] = rho;
    // grad_j C_i = -(m / rho0) grad W_ij; grad_i C_i is minus their sum plus the boundary's.
    const float kf = m_over_rho0 * k.spiky;
    const float kb = k.spiky;
    const float gix = kf * gx + kb * bgx, giy = kf * gy + kb * bgy, giz = kf * gz + kb * bgz;
    const float sum_grad = kf * kf * grad2 + gix * gix + giy * giy + giz * giz;
    const float constraint = std::max(rho / k.rest_density - 1.0f, 0.0f);
    lambda[i] = -constraint / (sum_grad + k.lambda_epsilon);
  }
}

// x^N, unrolled.
template <int N>
inline float power(float x) {
  if constexpr (N == 1) return x;
  else if constexpr (N % 2 == 0) {
    const float half = power<N / 2>(x);
    return half * half;
  } else return x * power<N - 1>(x);
}

// The tensile exponent n is a template parameter so that x^n unrolls and the loop
// vectorises; position_block picks the instance.
template <int TensileN>
void position_range(const StepContext& c, std::size_t begin, std::size_t end) {
  const Workspace& w = c.w;
  const PbfConstants& k = c.k;
  const float *__restrict px = w.px.data(), *__restrict py = w.py.data(), *__restrict pz = w.pz.data();
  const float* __restrict lambda = w.lambda.data();
  const WorldBoundarySamples& b = w.boundary;
  const float *__restrict bx = b.x.data(), *__restrict by = b.y.data(), *__restrict bz = b.z.data();
  const float* __restrict bvolume = b.volume.data();
  float *__restrict qx = c.w.qx.data(), *__restrict qy = c.w.qy.data(), *__restrict qz = c.w.qz.data();
  const float kf = k.mass / k.rest_density * k.spiky;
  for (std::size_t i = begin; i < end; ++i) {
    const float xi = px[i], yi = py[i], zi = pz[i], li = lambda[i];
    float sx = 0, sy = 0, sz = 0;
    const std::uint32_t* list = w.neighbours.fluid.data() + i * kFluid;
    const int count = w.neighbours.fluid_count[i];
#pragma omp simd reduction(+ : sx, sy, sz)
    for (int q = 0; q < count; ++q) {
      const std::uint32_t j = list[q];
      const float dx = xi - px[j], dy = yi - py[j], dz = zi - pz[j];
      const float r2 = dx * dx + dy * dy + dz * dz;
      const float corr = power<TensileN>(poly6_term(r2, k.h2) * k.tensile_inv_w_dq);
      const float s = (li + lambda[j] - k.tensile_scale * corr) * spiky_term(r2, k.h);
      sx += s * dx;
      sy += s * dy;
      sz += s * dz;
    }
    float bsx = 0, bsy = 0, bsz = 0;
    const std::uint32_t* blist = w.neighbours.boundary.data() + i * kBoundary;
    const int bcount = w.neighbours.boundary_count[i];
#pragma omp simd reduction(+ : bsx, bsy, bsz)
    for (int q = 0; q < bcount; ++q) {
      const std::uint32_t j = blist[q];
      const float dx = xi - bx[j], dy = yi - by[j], dz = zi - bz[j];
      const float r2 = dx * dx + dy * dy + dz * dz;
      const float s = bvolume[j] * spiky_term(r2, k.h);
      bsx += s * dx;
      bsy += s * dy;
      bsz += s * dz;
    }
    const float kb = k.spiky * li;
    qx[i] = xi + k.over_relaxation * (kf * sx + kb * bsx);
    qy[i] = yi + k.over_relaxation * (kf * sy + kb * bsy);
    qz[i] = zi + k.over_relaxation * (kf * sz + kb * bsz);
  }
}

void position_block(const StepContext& c, std::size_t begin, std::size_t end) {
  switch (c.k.tensile_n) {  // the scene's range, solver.tensile_n in 1..8
    case 1: return position_range<1>(c, begin, end);
    case 2: return position_range<2>(c, begin, end);
    case 3: return position_range<3>(c, begin, end);
    case 4: return position_range<4>(c, begin, end);
    case 5: return position_range<5>(c, begin, end);
    case 6: return position_range<6>(c, begin, end);
    case 7: return position_range<7>(c, begin, end);
    case 8: return position_range<8>(c, begin, end);
  }
  DECANT_ASSERT(false, "tensile_n is in 1..8");
}

// omega_i = sum_j V grad_i W_ij x (v_j - v_i), the SPH curl.
void vorticity_block(const StepContext& c, std::size_t begin, std::size_t end) {
  const Workspace& w = c.w;
  const float *__restrict px = w.px.data(), *__restrict py = w.py.data(), *__restrict pz = w.pz.data();
  const float *__restrict vx = w.vx.data(), *__restrict vy = w.vy.data(), *__restrict vz = w.vz.data();
  float *__restrict wx = c.w.wx.data(), *__restrict wy = c.w.wy.data(), *__restrict wz = c.w.wz.data();
  float* __restrict wmag = c.w.wmag.data();
  const float kv = c.k.volume * c.k.spiky, h = c.k.h;
  for (std::size_t i = begin; i < end; ++i) {
    const float xi = px[i], yi = py[i], zi = pz[i], vxi = vx[i], vyi = vy[i], vzi = vz[i];
    float ox = 0, oy = 0, oz = 0;
    const std::uint32_t* list = w.neighbours.fluid.data() + i * kFluid;
    const int count = w.neighbours.fluid_count[i];
#pragma omp simd reduction(+ : ox, oy, oz)
    for (int q = 0; q < count; ++q) {
      const std::uint32_t j = list[q];
      const float dx = xi - px[j], dy = yi - py[j], dz = zi - pz[j];
      const float r2 = dx * dx + dy * dy + dz * dz;
      const float s = spiky_term(r2, h);
      const float gx = s * dx, gy = s * dy, gz = s * dz;
      const float ux = vx[j] - vxi, uy = vy[j] - vyi, uz = vz[j] - vzi;
      ox += gy * uz - gz * uy;
      oy += gz * ux - gx * uz;
      oz += gx * uy - gy * ux;
    }
    wx[i] = kv * ox;
    wy[i] = kv * oy;
    wz[i] = kv * oz;
    wmag[i] = std::abs(kv) * std::sqrt(ox * ox + oy * oy + oz * oz);
  }
}

// One particle's XSPH, |omega|-gradient and cohesion sums; the disabled terms compile away.
struct VelocitySums {
  float sx = 0, sy = 0, sz = 0, ex = 0, ey = 0, ez = 0, cx = 0, cy = 0, cz = 0;
};

template <bool Vorticity, bool Cohesion>
inline VelocitySums velocity_sums(const StepContext& c, std::size_t i) {
  const Workspace& w = c.w;
  const float h = c.k.h, h2 = c.k.h2;
  const float *__restrict px = w.px.data(), *__restrict py = w.py.data(), *__restrict pz = w.pz.data();
  const float *__restrict vx = w.vx.data(), *__restrict vy = w.vy.data(), *__restrict vz = w.vz.data();
  const float* __restrict wmag = w.wmag.data();
  const float xi = px[i], yi = py[i], zi = pz[i], vxi = vx[i], vyi = vy[i], vzi = vz[i];
  const float wi = Vorticity ? wmag[i] : 0.0f;
  const float h6 = h2 * h2 * h2;
  float sx = 0, sy = 0, sz = 0, ex = 0, ey = 0, ez = 0, cx = 0, cy = 0, cz = 0;
  const std::uint32_t* list = w.neighbours.fluid.data() + i * kFluid;
  const int count = w.neighbours.fluid_count[i];
#pragma omp simd reduction(+ : sx, sy, sz, ex, ey, ez, cx, cy, cz)
  for (int q = 0; q < count; ++q) {
    const std::uint32_t j = list[q];
    const float dx = xi - px[j], dy = yi - py[j], dz = zi - pz[j];
    const float r2 = dx * dx + dy * dy + dz * dz;
    const float wij = poly6_term(r2, h2);
    sx += (vx[j] - vxi) * wij;
    sy += (vy[j] - vyi) * wij;
    sz += (vz[j] - vzi) * wij;
    if constexpr (Vorticity || Cohesion) {
      const float r = std::sqrt(std::max(r2, kTinySquared));
      const float e = std::max(h - r, 0.0f);
      if constexpr (Vorticity) {
        const float g = (wmag[j] - wi) * e * e / r;
        ex += g * dx;
        ey += g * dy;
        ez += g * dz;
      }
      if constexpr (Cohesion) {
        // Akinci et al. 2013 cohesion spline, branch-free; zero beyond h since e is.
        const float e3 = e * e * e * r2 * r;
        const float spline = ((2.0f * r > h) ? e3 : 2.0f * e3 - h6 / 64.0f * (r2 < h2)) / r;
        cx += spline * dx;
        cy += spline * dy;
        cz += spline * dz;
      }
    }
  }
  return {sx, sy, sz, ex, ey, ez, cx, cy, cz};
}

template <bool Vorticity, bool Cohesion>
void velocity_range(const StepContext& c, std::size_t begin, std::size_t end) {
  const Workspace& w = c.w;
  const PbfConstants& k = c.k;
  const float *__restrict px = w.px.data(), *__restrict py = w.py.data(), *__restrict pz = w.pz.data();
  const float *__restrict vx = w.vx.data(), *__restrict vy = w.vy.data(), *__restrict vz = w.vz.data();
  const float *__restrict wx = w.wx.data(), *__restrict wy = w.wy.data(), *__restrict wz = w.wz.data();
  const WorldBoundarySamples& b = w.boundary;
  const float *__restrict bx = b.x.data(), *__restrict by = b.y.data(), *__restrict bz = b.z.data();
  const float *__restrict bvx = b.vx.data(), *__restrict bvy = b.vy.data(), *__restrict bvz = b.vz.data();
  const float* __restrict bvolume = b.volume.data();
  float *__restrict out_x = c.state.vx.data(), *__restrict out_y = c.state.vy.data(),
        *__restrict out_z = c.state.vz.data();
  const float kg = k.volume * k.spiky;
  const float xk = k.viscosity * k.poly6;
  const float ck = -k.dt * k.cohesion * k.mass * k.cohesion_kernel;
  for (std::size_t i = begin; i < end; ++i) {
    const VelocitySums f = velocity_sums<Vorticity, Cohesion>(c, i);
    const float xi = px[i], yi = py[i], zi = pz[i], vxi = vx[i], vyi = vy[i], vzi = vz[i];
    const std::uint32_t* blist = w.neighbours.boundary.data() + i * kBoundary;
    const int bcount = w.neighbours.boundary_count[i];
    float bsx = 0, bsy = 0, bsz = 0;
#pragma omp simd reduction(+ : bsx, bsy, bsz)
    for (int q = 0; q < bcount; ++q) {
      const std::uint32_t j = blist[q];
      const float dx = xi - bx[j], dy = yi - by[j], dz = zi - bz[j];
      const float wib = bvolume[j] * poly6_term(dx * dx + dy * dy + dz * dz, k.h2);
      bsx += (bvx[j] - vxi) * wib;
      bsy += (bvy[j] - vyi) * wib;
      bsz += (bvz[j] - vzi) * wib;
    }
    float ux = vxi + xk * (k.volume * f.sx + bsx);
    float uy = vyi + xk * (k.volume * f.sy + bsy);
    float uz = vzi + xk * (k.volume * f.sz + bsz);
    if constexpr (Cohesion) {
      ux += ck * f.cx;
      uy += ck * f.cy;
      uz += ck * f.cz;
    }
    if constexpr (Vorticity) {
      const float gx = kg * f.ex, gy = kg * f.ey, gz = kg * f.ez;
      const float len = std::sqrt(gx * gx + gy * gy + gz * gz);
      if (len > 1e-12f) {
        const float nx = gx / len, ny = gy / len, nz = gz / len;
        const float s = k.dt * k.vorticity;
        ux += s * (ny * wz[i] - nz * wy[i]);
        uy += s * (nz * wx[i] - nx * wz[i]);
        uz += s * (nx * wy[i] - ny * wx[i]);
      }
    }
    out_x[i] = ux;
    out_y[i] = uy;
    out_z[i] = uz;
  }
}

void velocity_block(const StepContext& c, std::size_t begin, std::size_t end) {
  const bool vorticity = c.k.vorticity > 0, cohesion = c.k.cohesion > 0;
  if (vorticity && cohesion) velocity_range<true, true>(c, begin, end);
  else if (vorticity) velocity_range<true, false>(c, begin, end);
  else if (cohesion) velocity_range<false, true>(c, begin, end);
  else velocity_range<false, false>(c, begin, end);
}

}  // namespace

const PbfKernels kernels{
    .density = density_block,
    .position = position_block,
    .vorticity = vorticity_block,
    .velocity = velocity_block,
};

}  // namespace decant::DECANT_SIMD_NAMESPACE
