#include "benchmarks/engine/naive_pbf.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace decant::bench {

namespace {
template <class F>
void for_all(std::size_t n, F&& f) {
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) { f(i); });
}
}  // namespace

NaivePbf::NaivePbf(const Model& model) : model_(model) {
  const State s = make_initial_state(model);
  for (std::size_t i = 0; i < s.size(); ++i) x_.push_back(s.position(i));
  const std::size_t n = x_.size();
  v_.assign(n, {});
  p_.assign(n, {});
  dp_.assign(n, {});
  omega_.assign(n, {});
  lambda_.assign(n, 0);
  neighbours_.resize(n);
  const ContainerDef& tank = model.scene().containers.at(0);
  const Box cavity = tank.shape().cavity();
  walls_ = Box{cavity.min + tank.position, cavity.max + tank.position}.expanded(-model.solver().collision_distance);
  bucket_start_.assign(2 * n + 1, 0);
  bucket_particles_.resize(n);
}

int NaivePbf::cell(float v) const { return static_cast<int>(std::floor(v / model_.kernels().h)); }

std::uint32_t NaivePbf::bucket(int ix, int iy, int iz) const {
  const auto h = (static_cast<std::uint32_t>(ix) * 73856093u) ^ (static_cast<std::uint32_t>(iy) * 19349663u) ^
                 (static_cast<std::uint32_t>(iz) * 83492791u);
  return h % static_cast<std::uint32_t>(bucket_start_.size() - 1);
}

void NaivePbf::step() {
  const Kernels& k = model_.kernels();
  const SolverSettings& s = model_.solver();
  const float dt = s.time_step, m = model_.particle_mass(), rho0 = model_.rest_density();
  const float volume = m / rho0;
  const std::size_t n = x_.size();

  for_all(n, [&](std::size_t i) {
    v_[i] += s.gravity * dt;
    p_[i] = x_[i] + v_[i] * dt;
  });

  // Hashed grid: a counting sort of the particles by bucket, then each particle's list.
  std::fill(bucket_start_.begin(), bucket_start_.end(), 0);
  for (const Vec3& p : p_) ++bucket_start_[bucket(cell(p.x), cell(p.y), cell(p.z)) + 1];
  for (std::size_t b = 1; b < bucket_start_.size(); ++b) bucket_start_[b] += bucket_start_[b - 1];
  std::vector<std::uint32_t> fill(bucket_start_.begin(), bucket_start_.end() - 1);
  for (std::uint32_t i = 0; i < n; ++i)
    bucket_particles_[fill[bucket(cell(p_[i].x), cell(p_[i].y), cell(p_[i].z))]++] = i;
  for_all(n, [&](std::size_t i) {
    std::vector<std::uint32_t>& list = neighbours_[i];
    list.clear();
    const int cx = cell(p_[i].x), cy = cell(p_[i].y), cz = cell(p_[i].z);
    std::uint32_t seen[27];
    int buckets = 0;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const std::uint32_t b = bucket(cx + dx, cy + dy, cz + dz);
          if (std::find(seen, seen + buckets, b) != seen + buckets) continue;  // two cells, one bucket
          seen[buckets++] = b;
          for (std::uint32_t q = bucket_start_[b]; q < bucket_start_[b + 1]; ++q) {
            const std::uint32_t j = bucket_particles_[q];
            if (j != i && length_squared(p_[i] - p_[j]) < k.h2) list.push_back(j);
          }
        }
  });

  const float scorr_scale = model_.tensile_scale(), w_dq = model_.tensile_reference_kernel();
  for (int it = 0; it < s.iterations; ++it) {
    for_all(n, [&](std::size_t i) {
      float rho = m * k.poly6(0);
      Vec3 grad_i{};
      float sum_grad2 = 0;
      for (std::uint32_t j : neighbours_[i]) {
        const Vec3 r = p_[i] - p_[j];
        const float r2 = length_squared(r);
        rho += m * k.poly6(r2);
        const Vec3 g = r * (k.spiky_gradient_scale(r2) * volume);
        grad_i += g;
        sum_grad2 += length_squared(g);
      }
      const float c = std::max(rho / rho0 - 1.0f, 0.0f);
      lambda_[i] = -c / (sum_grad2 + length_squared(grad_i) + model_.lambda_epsilon());
    });
    for_all(n, [&](std::size_t i) {
      Vec3 d{};
      for (std::uint32_t j : neighbours_[i]) {
        const Vec3 r = p_[i] - p_[j];
        const float r2 = length_squared(r);
        const float ratio = k.poly6(r2) / w_dq;
        float scorr = -scorr_scale;
        for (int e = 0; e < s.tensile_n; ++e) scorr *= ratio;
        d += r * ((lambda_[i] + lambda_[j] + scorr) * k.spiky_gradient_scale(r2));
      }
      dp_[i] = d * (volume * s.over_relaxation);
    });
    for_all(n, [&](std::size_t i) {
      const Vec3 q = p_[i] + dp_[i];
      p_[i] = {std::clamp(q.x, walls_.min.x, walls_.max.x), std::clamp(q.y, walls_.min.y, walls_.max.y),
               std::clamp(q.z, walls_.min.z, walls_.max.z)};
    });
  }

  for_all(n, [&](std::size_t i) { v_[i] = (p_[i] - x_[i]) / dt; });
  for_all(n, [&](std::size_t i) {  // vorticity omega_i = sum_j V grad_i W_ij x (v_j - v_i)
    Vec3 w{};
    for (std::uint32_t j : neighbours_[i]) {
      const Vec3 r = p_[i] - p_[j];
      w += cross(r * (k.spiky_gradient_scale(length_squared(r)) * volume), v_[j] - v_[i]);
    }
    omega_[i] = w;
  });
  for_all(n, [&](std::size_t i) {  // confinement eps h (N x omega) and XSPH: the new velocity, in dp
    Vec3 eta{}, xsph{};
    for (std::uint32_t j : neighbours_[i]) {
      const Vec3 r = p_[i] - p_[j];
      const float r2 = length_squared(r);
      eta += r * (k.spiky_gradient_scale(r2) * volume * (length(omega_[j]) - length(omega_[i])));
      xsph += (v_[j] - v_[i]) * (k.poly6(r2) * volume);
    }
    Vec3 dv = xsph * s.viscosity;
    if (length(eta) > 1e-12f) dv += cross(eta / length(eta), omega_[i]) * (dt * s.vorticity * k.h);
    dp_[i] = v_[i] + dv;
  });
  for_all(n, [&](std::size_t i) {
    v_[i] = dp_[i];
    x_[i] = p_[i];
  });
}

}  // namespace decant::bench
