#include "engine/solver.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <numeric>

#include "engine/geometry.hpp"
#include "engine/local_grid.hpp"

namespace decant {

namespace {
constexpr int kMaxFluidNeighbours = 64;
constexpr int kMaxBoundaryNeighbours = 64;
constexpr std::size_t kGrain = 512;

template <class F>
void parallel_over(std::size_t n, F&& f) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, kGrain),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i) f(i);
                    });
}

class StageTimer {
 public:
  StageTimer(StageProfile& profile, Stage stage)
      : profile_(profile), stage_(stage), start_(std::chrono::steady_clock::now()) {}
  ~StageTimer() {
    profile_.seconds[static_cast<int>(stage_)] +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  StageProfile& profile_;
  Stage stage_;
  std::chrono::steady_clock::time_point start_;
};
}  // namespace

std::string_view stage_name(Stage stage) {
  switch (stage) {
    case Stage::Predict: return "predict";
    case Stage::Neighbours: return "neighbours";
    case Stage::Density: return "density";
    case Stage::Position: return "position";
    case Stage::Collision: return "collision";
    case Stage::Velocity: return "velocity";
    case Stage::Reorder: return "reorder";
    case Stage::Count: break;
  }
  return "?";
}

double StageProfile::total() const { return std::accumulate(seconds.begin(), seconds.end(), 0.0); }

// A dense uniform grid of cell size h over the world bounds.
struct WorldGrid {
  Vec3 origin;
  float inv_cell = 1;
  int nx = 1, ny = 1, nz = 1;
  std::vector<std::uint32_t> cell_start;  // size cells + 1
  std::vector<std::uint32_t> order;       // particle indices ordered by cell
  std::vector<std::uint32_t> key;         // cell of each particle

  void init(const Box& bounds, float h) {
    origin = bounds.min;
    inv_cell = 1.0f / h;
    nx = std::max(1, static_cast<int>((bounds.max.x - bounds.min.x) * inv_cell) + 1);
    ny = std::max(1, static_cast<int>((bounds.max.y - bounds.min.y) * inv_cell) + 1);
    nz = std::max(1, static_cast<int>((bounds.max.z - bounds.min.z) * inv_cell) + 1);
    cell_start.assign(static_cast<std::size_t>(nx) * ny * nz + 1, 0);
  }
  int cx(float x) const { return std::clamp(static_cast<int>((x - origin.x) * inv_cell), 0, nx - 1); }
  int cy(float y) const { return std::clamp(static_cast<int>((y - origin.y) * inv_cell), 0, ny - 1); }
  int cz(float z) const { return std::clamp(static_cast<int>((z - origin.z) * inv_cell), 0, nz - 1); }
  std::uint32_t cell(float x, float y, float z) const {
    return static_cast<std::uint32_t>((static_cast<std::size_t>(cz(z)) * ny + cy(y)) * nx + cx(x));
  }
};

struct Workspace {
  std::size_t n = 0;
  // Positions at the start of the substep, predicted positions and a second buffer.
  std::vector<float> ox, oy, oz, px, py, pz, qx, qy, qz;
  std::vector<float> lambda, density;
  std::vector<float> wx, wy, wz, wmag;  // vorticity
  std::vector<float> nvx, nvy, nvz;     // velocities being written
  std::vector<std::uint32_t> neighbours, boundary_neighbours;
  std::vector<std::uint8_t> neighbour_count, boundary_count;
  std::vector<std::uint8_t> overflowed;
  WorldGrid grid;
  // Boundary samples of every container, in world space at the substep's end pose.
  std::vector<std::uint32_t> boundary_offset;  // first sample of each container
  std::vector<float> bx, by, bz, bvx, bvy, bvz, bvolume;
  std::vector<std::uint32_t> permutation;
  std::vector<float> scratch;
  std::vector<std::uint32_t> scratch_ids;
  StageProfile profile;
};

void WorkspaceDeleter::operator()(Workspace* w) const { delete w; }

WorkspacePtr make_workspace(const Model& model) {
  WorkspacePtr w(new Workspace);
  w->grid.init(model.bounds(), model.kernels().h);
  std::uint32_t offset = 0;
  for (const ContainerGeometry& c : model.containers()) {
    w->boundary_offset.push_back(offset);
    offset += static_cast<std::uint32_t>(c.boundary_samples().size());
  }
  w->boundary_offset.push_back(offset);
  for (auto* v : {&w->bx, &w->by, &w->bz, &w->bvx, &w->bvy, &w->bvz, &w->bvolume}) v->resize(offset);
  for (std::size_t c = 0; c < model.containers().size(); ++c) {
    const auto& vol = model.containers()[c].boundary_volumes();
    std::copy(vol.begin(), vol.end(), w->bvolume.begin() + w->boundary_offset[c]);
  }
  return w;
}

const StageProfile& workspace_profile(const Workspace& workspace) { return workspace.profile; }
void reset_workspace_profile(Workspace& workspace) { workspace.profile.reset(); }

namespace {

void resize_for(Workspace& w, std::size_t n) {
  if (w.n == n) return;
  w.n = n;
  for (auto* v : {&w.ox, &w.oy, &w.oz, &w.px, &w.py, &w.pz, &w.qx, &w.qy, &w.qz, &w.lambda,
                  &w.density, &w.wx, &w.wy, &w.wz, &w.wmag, &w.nvx, &w.nvy, &w.nvz, &w.scratch})
    v->resize(n);
  w.neighbours.resize(n * kMaxFluidNeighbours);
  w.boundary_neighbours.resize(n * kMaxBoundaryNeighbours);
  w.neighbour_count.resize(n);
  w.boundary_count.resize(n);
  w.overflowed.resize(n);
  w.grid.order.resize(n);
  w.grid.key.resize(n);
  w.permutation.resize(n);
  w.scratch_ids.resize(n);
}

// --- Containers: boundary samples and the rejection of impossible moves -------------

void place_boundary_samples(const Model& model, const State& state, const std::vector<Pose>& from,
                            const std::vector<Pose>& to, float dt, Workspace& w) {
  (void)state;
  for (std::size_t c = 0; c < model.containers().size(); ++c) {
    const auto& samples = model.containers()[c].boundary_samples();
    const std::uint32_t offset = w.boundary_offset[c];
    const Pose a = from[c], b = to[c];
    parallel_over(samples.size(), [&](std::size_t k) {
      const Vec3 pb = b.to_world(samples[k]);
      const Vec3 pa = a.to_world(samples[k]);
      const std::size_t i = offset + k;
      w.bx[i] = pb.x;
      w.by[i] = pb.y;
      w.bz[i] = pb.z;
      w.bvx[i] = (pb.x - pa.x) / dt;
      w.bvy[i] = (pb.y - pa.y) / dt;
      w.bvz[i] = (pb.z - pa.z) / dt;
    });
  }
}

// --- Neighbours ---------------------------------------------------------------------

void sort_into_grid(Workspace& w) {
  WorldGrid& g = w.grid;
  const std::size_t n = w.n;
  parallel_over(n, [&](std::size_t i) { g.key[i] = g.cell(w.px[i], w.py[i], w.pz[i]); });
  std::fill(g.cell_start.begin(), g.cell_start.end(), 0u);
  for (std::size_t i = 0; i < n; ++i) ++g.cell_start[g.key[i] + 1];
  for (std::size_t c = 1; c < g.cell_start.size(); ++c) g.cell_start[c] += g.cell_start[c - 1];
  // Stable: within a cell, particles keep their memory order.
  std::vector<std::uint32_t>& fill = w.permutation;
  fill.assign(g.cell_start.begin(), g.cell_start.end() - 1);
  for (std::size_t i = 0; i < n; ++i) g.order[fill[g.key[i]]++] = static_cast<std::uint32_t>(i);
}

void find_neighbours(const Model& model, const std::vector<Pose>& poses, Workspace& w) {
  const WorldGrid& g = w.grid;
  const float h2 = model.kernels().h2, h = model.kernels().h;
  const auto& containers = model.containers();
  parallel_over(w.n, [&](std::size_t i) {
    const float xi = w.px[i], yi = w.py[i], zi = w.pz[i];
    const int cx = g.cx(xi), cy = g.cy(yi), cz = g.cz(zi);
    std::uint32_t* list = &w.neighbours[i * kMaxFluidNeighbours];
    int count = 0;
    bool overflow = false;
    for (int z = std::max(cz - 1, 0); z <= std::min(cz + 1, g.nz - 1); ++z)
      for (int y = std::max(cy - 1, 0); y <= std::min(cy + 1, g.ny - 1); ++y) {
        const std::size_t row = (static_cast<std::size_t>(z) * g.ny + y) * g.nx;
        const std::uint32_t begin = g.cell_start[row + std::max(cx - 1, 0)];
        const std::uint32_t end = g.cell_start[row + std::min(cx + 1, g.nx - 1) + 1];
        for (std::uint32_t k = begin; k < end; ++k) {
          const std::uint32_t j = g.order[k];
          if (j == i) continue;
          const float dx = xi - w.px[j], dy = yi - w.py[j], dz = zi - w.pz[j];
          if (dx * dx + dy * dy + dz * dz < h2) {
            if (count < kMaxFluidNeighbours) list[count++] = j;
            else overflow = true;
          }
        }
      }
    w.neighbour_count[i] = static_cast<std::uint8_t>(count);

    // Boundary samples, looked up in each container's own static grid.
    std::uint32_t* blist = &w.boundary_neighbours[i * kMaxBoundaryNeighbours];
    int bcount = 0;
    const Vec3 p{xi, yi, zi};
    for (std::size_t c = 0; c < containers.size(); ++c) {
      const ContainerGeometry& geom = containers[c];
      const Vec3 local = poses[c].to_local(p);
      if (!geom.outer_box().expanded(h).contains(local)) continue;
      const Box& in = geom.inner_box();
      if (local.x > in.min.x + h && local.x < in.max.x - h && local.y > in.min.y + h &&
          local.y < in.max.y - h && local.z > in.min.z + h)
        continue;  // deep inside the cavity: no wall within h
      const auto& samples = geom.boundary_samples();
      const std::uint32_t offset = w.boundary_offset[c];
      geom.boundary_grid().for_each_near(local, [&](std::uint32_t k) {
        if (length_squared(local - samples[k]) < h2) {
          if (bcount < kMaxBoundaryNeighbours) blist[bcount++] = offset + k;
          else overflow = true;
        }
      });
    }
    w.boundary_count[i] = static_cast<std::uint8_t>(bcount);
    w.overflowed[i] = overflow;
  });
  std::int64_t overflows = 0;
  for (std::size_t i = 0; i < w.n; ++i) overflows += w.overflowed[i];
  w.profile.neighbour_overflows += overflows;
}

// --- Density constraint ---------------------------------------------------------------

void solve_density(const Model& model, Workspace& w) {
  const Kernels& k = model.kernels();
  const float m = model.particle_mass(), rho0 = model.rest_density();
  const float m_over_rho0 = m / rho0, eps = model.lambda_epsilon();
  parallel_over(w.n, [&](std::size_t i) {
    const float xi = w.px[i], yi = w.py[i], zi = w.pz[i];
    float rho = m * k.poly6(0.0f);
    float gx = 0, gy = 0, gz = 0, sum_grad = 0;
    const std::uint32_t* list = &w.neighbours[i * kMaxFluidNeighbours];
    for (int a = 0; a < w.neighbour_count[i]; ++a) {
      const std::uint32_t j = list[a];
      const float dx = xi - w.px[j], dy = yi - w.py[j], dz = zi - w.pz[j];
      const float r2 = dx * dx + dy * dy + dz * dz;
      rho += m * k.poly6(r2);
      const float s = m_over_rho0 * k.spiky_gradient_scale(r2);
      const float sx = s * dx, sy = s * dy, sz = s * dz;
      gx += sx;
      gy += sy;
      gz += sz;
      sum_grad += sx * sx + sy * sy + sz * sz;
    }
    const std::uint32_t* blist = &w.boundary_neighbours[i * kMaxBoundaryNeighbours];
    for (int a = 0; a < w.boundary_count[i]; ++a) {
      const std::uint32_t b = blist[a];
      const float dx = xi - w.bx[b], dy = yi - w.by[b], dz = zi - w.bz[b];
      const float r2 = dx * dx + dy * dy + dz * dz;
      const float vb = w.bvolume[b];
      rho += rho0 * vb * k.poly6(r2);
      const float s = vb * k.spiky_gradient_scale(r2);
      gx += s * dx;
      gy += s * dy;
      gz += s * dz;
    }
    w.density[i] = rho;
    const float c = std::max(rho / rho0 - 1.0f, 0.0f);
    sum_grad += gx * gx + gy * gy + gz * gz;
    w.lambda[i] = -c / (sum_grad + eps);
  });
}

void correct_positions(const Model& model, Workspace& w) {
  const Kernels& k = model.kernels();
  const float m_over_rho0 = model.particle_mass() / model.rest_density();
  const float tensile_scale = model.tensile_scale();
  const float inv_w_dq = 1.0f / model.tensile_reference_kernel();
  const int tensile_n = model.solver().tensile_n;
  parallel_over(w.n, [&](std::size_t i) {
    const float xi = w.px[i], yi = w.py[i], zi = w.pz[i], li = w.lambda[i];
    float dx_sum = 0, dy_sum = 0, dz_sum = 0;
    const std::uint32_t* list = &w.neighbours[i * kMaxFluidNeighbours];
    for (int a = 0; a < w.neighbour_count[i]; ++a) {
      const std::uint32_t j = list[a];
      const float dx = xi - w.px[j], dy = yi - w.py[j], dz = zi - w.pz[j];
      const float r2 = dx * dx + dy * dy + dz * dz;
      float ratio = k.poly6(r2) * inv_w_dq, corr = 1.0f;
      for (int e = 0; e < tensile_n; ++e) corr *= ratio;
      const float s = m_over_rho0 * (li + w.lambda[j] - tensile_scale * corr) * k.spiky_gradient_scale(r2);
      dx_sum += s * dx;
      dy_sum += s * dy;
      dz_sum += s * dz;
    }
    const std::uint32_t* blist = &w.boundary_neighbours[i * kMaxBoundaryNeighbours];
    for (int a = 0; a < w.boundary_count[i]; ++a) {
      const std::uint32_t b = blist[a];
      const float dx = xi - w.bx[b], dy = yi - w.by[b], dz = zi - w.bz[b];
      const float s = w.bvolume[b] * li * k.spiky_gradient_scale(dx * dx + dy * dy + dz * dz);
      dx_sum += s * dx;
      dy_sum += s * dy;
      dz_sum += s * dz;
    }
    w.qx[i] = xi + dx_sum;
    w.qy[i] = yi + dy_sum;
    w.qz[i] = zi + dz_sum;
  });
}

// --- Collision --------------------------------------------------------------------------

// Moves `to` (container frame) so that the segment from `from` (outside the solid) to it
// crosses no wall and ends at least `distance` from every surface.
Vec3 resolve_container(const ContainerGeometry& c, const Vec3& from, Vec3 to, float distance,
                       float friction, std::int64_t& queries) {
  const Box& in = c.inner_box();
  const float m = distance;
  auto deep_inside = [&](const Vec3& p) {
    return p.x > in.min.x + m && p.x < in.max.x - m && p.y > in.min.y + m && p.y < in.max.y - m &&
           p.z > in.min.z + m && p.z < in.max.z - m;
  };
  if (deep_inside(from) && deep_inside(to)) return to;
  const Box outer = c.outer_box().expanded(m);
  if (std::max(from.x, to.x) < outer.min.x || std::min(from.x, to.x) > outer.max.x ||
      std::max(from.y, to.y) < outer.min.y || std::min(from.y, to.y) > outer.max.y ||
      std::max(from.z, to.z) < outer.min.z || std::min(from.z, to.z) > outer.max.z)
    return to;
  ++queries;
  bool contact = false;
  Vec3 normal{};
  if (auto hit = c.first_hit(from, to); hit && dot(to - from, hit->normal) < 0) {
    to = hit->point + hit->normal * distance;
    normal = hit->normal;
    contact = true;
  }
  if (auto cp = c.closest_point(to, distance)) {
    const Vec3 away = to - cp->point;
    const float len = length(away);
    const Vec3 dir = len > 1e-7f ? away / len : cp->normal;
    to = cp->point + dir * distance;
    normal = dir;
    contact = true;
  }
  if (!contact) return to;
  if (friction > 0) {
    const Vec3 d = to - from;
    to -= (d - normal * dot(d, normal)) * friction;
  }
  // The push-out near an edge may cross another face: then stay where it was (valid).
  if (auto hit = c.first_hit(from, to); hit && dot(to - from, hit->normal) < 0) return from;
  return to;
}

// Collides the move from the o* positions (at the `from` poses) to the p* positions (at the
// `to` poses) in place.
void collide(const Model& model, const std::vector<Pose>& from, const std::vector<Pose>& to,
             const float* fx, const float* fy, const float* fz, float* x, float* y, float* z,
             Workspace& w) {
  const auto& containers = model.containers();
  const float d = model.solver().collision_distance;
  const float friction = model.solver().wall_friction;
  const Box& b = model.bounds();
  std::atomic<std::int64_t> total_queries{0};
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, w.n, kGrain), [&](const auto& r) {
    std::int64_t queries = 0;
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      Vec3 p{x[i], y[i], z[i]};
      const Vec3 start{fx[i], fy[i], fz[i]};
      for (std::size_t c = 0; c < containers.size(); ++c) {
        const Vec3 a = from[c].to_local(start);
        const Vec3 local = to[c].to_local(p);
        const Vec3 resolved = resolve_container(containers[c], a, local, d, friction, queries);
        if (!(resolved == local)) p = to[c].to_world(resolved);
      }
      x[i] = std::clamp(p.x, b.min.x + d, b.max.x - d);
      y[i] = std::clamp(p.y, b.min.y + d, b.max.y - d);
      z[i] = std::clamp(p.z, b.min.z + d, b.max.z - d);
    }
    total_queries += queries;
  });
  w.profile.collision_queries += total_queries.load();
}

// --- Velocity: vorticity confinement, XSPH viscosity, cohesion ------------------------

void update_velocities(const Model& model, State& state, Workspace& w, float dt) {
  const Kernels& k = model.kernels();
  const SolverSettings& s = model.solver();
  const float m = model.particle_mass(), rho0 = model.rest_density();
  const float volume = m / rho0;
  const float inv_dt = 1.0f / dt;
  parallel_over(w.n, [&](std::size_t i) {
    state.vx[i] = (w.px[i] - w.ox[i]) * inv_dt;
    state.vy[i] = (w.py[i] - w.oy[i]) * inv_dt;
    state.vz[i] = (w.pz[i] - w.oz[i]) * inv_dt;
  });
  const bool vorticity = s.vorticity > 0;
  if (vorticity) {
    parallel_over(w.n, [&](std::size_t i) {
      const float xi = w.px[i], yi = w.py[i], zi = w.pz[i];
      const float vxi = state.vx[i], vyi = state.vy[i], vzi = state.vz[i];
      float ox = 0, oy = 0, oz = 0;
      const std::uint32_t* list = &w.neighbours[i * kMaxFluidNeighbours];
      for (int a = 0; a < w.neighbour_count[i]; ++a) {
        const std::uint32_t j = list[a];
        const float dx = xi - w.px[j], dy = yi - w.py[j], dz = zi - w.pz[j];
        const float g = volume * k.spiky_gradient_scale(dx * dx + dy * dy + dz * dz);
        const float gx = g * dx, gy = g * dy, gz = g * dz;  // grad_i W_ij
        const float ux = state.vx[j] - vxi, uy = state.vy[j] - vyi, uz = state.vz[j] - vzi;
        ox += gy * uz - gz * uy;
        oy += gz * ux - gx * uz;
        oz += gx * uy - gy * ux;
      }
      w.wx[i] = ox;
      w.wy[i] = oy;
      w.wz[i] = oz;
      w.wmag[i] = std::sqrt(ox * ox + oy * oy + oz * oz);
    });
  }
  const float xsph = s.viscosity, confinement = s.vorticity * k.h, cohesion = s.cohesion;
  parallel_over(w.n, [&](std::size_t i) {
    const float xi = w.px[i], yi = w.py[i], zi = w.pz[i];
    const float vxi = state.vx[i], vyi = state.vy[i], vzi = state.vz[i];
    float sx = 0, sy = 0, sz = 0;     // XSPH sum
    float ex = 0, ey = 0, ez = 0;     // gradient of |omega|
    float cx = 0, cy = 0, cz = 0;     // cohesion acceleration
    const std::uint32_t* list = &w.neighbours[i * kMaxFluidNeighbours];
    for (int a = 0; a < w.neighbour_count[i]; ++a) {
      const std::uint32_t j = list[a];
      const float dx = xi - w.px[j], dy = yi - w.py[j], dz = zi - w.pz[j];
      const float r2 = dx * dx + dy * dy + dz * dz;
      const float wij = volume * k.poly6(r2);
      sx += (state.vx[j] - vxi) * wij;
      sy += (state.vy[j] - vyi) * wij;
      sz += (state.vz[j] - vzi) * wij;
      if (vorticity) {
        const float g = volume * (w.wmag[j] - w.wmag[i]) * k.spiky_gradient_scale(r2);
        ex += g * dx;
        ey += g * dy;
        ez += g * dz;
      }
      if (cohesion > 0) {
        const float r = std::sqrt(r2);
        if (r > 0) {
          const float f = -cohesion * m * k.cohesion(r2) / r;
          cx += f * dx;
          cy += f * dy;
          cz += f * dz;
        }
      }
    }
    const std::uint32_t* blist = &w.boundary_neighbours[i * kMaxBoundaryNeighbours];
    for (int a = 0; a < w.boundary_count[i]; ++a) {
      const std::uint32_t b = blist[a];
      const float dx = xi - w.bx[b], dy = yi - w.by[b], dz = zi - w.bz[b];
      const float wib = w.bvolume[b] * k.poly6(dx * dx + dy * dy + dz * dz);
      sx += (w.bvx[b] - vxi) * wib;
      sy += (w.bvy[b] - vyi) * wib;
      sz += (w.bvz[b] - vzi) * wib;
    }
    float vx = vxi + xsph * sx + dt * cx, vy = vyi + xsph * sy + dt * cy, vz = vzi + xsph * sz + dt * cz;
    if (vorticity) {
      const float len = std::sqrt(ex * ex + ey * ey + ez * ez);
      if (len > 1e-12f) {
        const float nx = ex / len, ny = ey / len, nz = ez / len;
        vx += dt * confinement * (ny * w.wz[i] - nz * w.wy[i]);
        vy += dt * confinement * (nz * w.wx[i] - nx * w.wz[i]);
        vz += dt * confinement * (nx * w.wy[i] - ny * w.wx[i]);
      }
    }
    w.nvx[i] = vx;
    w.nvy[i] = vy;
    w.nvz[i] = vz;
  });
  state.vx.swap(w.nvx);
  state.vy.swap(w.nvy);
  state.vz.swap(w.nvz);
}

// --- Memory order ----------------------------------------------------------------------

// Re-sorts the particles of `state` by grid cell so that neighbours sit close in memory.
void reorder_by_cell(Workspace& w, State& state) {
  const std::size_t n = state.size();
  // Reuse the grid with the current positions as "predicted" ones.
  std::copy(state.x.begin(), state.x.end(), w.px.begin());
  std::copy(state.y.begin(), state.y.end(), w.py.begin());
  std::copy(state.z.begin(), state.z.end(), w.pz.begin());
  sort_into_grid(w);
  const auto& order = w.grid.order;
  bool sorted = true;
  for (std::size_t i = 0; i < n && sorted; ++i) sorted = order[i] == i;
  if (sorted) return;
  for (auto* v : {&state.x, &state.y, &state.z, &state.vx, &state.vy, &state.vz}) {
    parallel_over(n, [&](std::size_t k) { w.scratch[k] = (*v)[order[k]]; });
    v->swap(w.scratch);
  }
  parallel_over(n, [&](std::size_t k) { w.scratch_ids[k] = state.id[order[k]]; });
  state.id.swap(w.scratch_ids);
}

}  // namespace

bool pose_allowed(const Model& model, const State& state, const Pose& candidate) {
  const int ci = model.controllable_index();
  if (ci < 0) return true;
  const ContainerGeometry& mine = model.containers()[ci];
  const float margin = 2.0f * model.solver().collision_distance;
  const Box& b = model.bounds();
  for (const Vec3& p : box_outline_xz(mine.outer_box(), candidate))
    if (p.z < b.min.z + margin || p.z > b.max.z || p.x < b.min.x || p.x > b.max.x) return false;
  const Box grown = mine.outer_box().expanded(margin);
  for (std::size_t c = 0; c < model.containers().size(); ++c)
    if (static_cast<int>(c) != ci &&
        posed_boxes_overlap(grown, candidate, model.containers()[c].outer_box(), state.container_poses[c]))
      return false;
  return true;
}

bool step(const Model& model, State& state, Workspace& w, const PoseIncrement& increment) {
  const SolverSettings& s = model.solver();
  resize_for(w, state.size());
  const std::vector<Pose> start_poses = state.container_poses;
  std::vector<Pose> end_poses = start_poses;
  bool accepted = true;
  const int ci = model.controllable_index();
  if (ci >= 0 && !increment.is_zero()) {
    Pose& p = end_poses[ci];
    p.x += increment.dx;
    p.z += increment.dz;
    p.theta += increment.dtheta;
    if (!pose_allowed(model, state, p)) {
      end_poses[ci] = start_poses[ci];
      accepted = false;
    }
  }

  {
    StageTimer t(w.profile, Stage::Reorder);
    reorder_by_cell(w, state);
  }

  const int substeps = std::max(1, s.substeps);
  const float dt = s.time_step / substeps;
  std::vector<Pose> from = start_poses, to = start_poses;
  for (int sub = 0; sub < substeps; ++sub) {
    const float fraction = static_cast<float>(sub + 1) / substeps;
    for (std::size_t c = 0; c < to.size(); ++c) {
      to[c] = start_poses[c];
      to[c].x += (end_poses[c].x - start_poses[c].x) * fraction;
      to[c].z += (end_poses[c].z - start_poses[c].z) * fraction;
      to[c].theta += (end_poses[c].theta - start_poses[c].theta) * fraction;
    }
    {
      StageTimer t(w.profile, Stage::Predict);
      const Vec3 g = s.gravity;
      parallel_over(w.n, [&](std::size_t i) {
        w.ox[i] = state.x[i];
        w.oy[i] = state.y[i];
        w.oz[i] = state.z[i];
        state.vx[i] += dt * g.x;
        state.vy[i] += dt * g.y;
        state.vz[i] += dt * g.z;
        w.px[i] = state.x[i] + dt * state.vx[i];
        w.py[i] = state.y[i] + dt * state.vy[i];
        w.pz[i] = state.z[i] + dt * state.vz[i];
      });
      place_boundary_samples(model, state, from, to, dt, w);
    }
    {
      StageTimer t(w.profile, Stage::Collision);
      collide(model, from, to, w.ox.data(), w.oy.data(), w.oz.data(), w.px.data(), w.py.data(),
              w.pz.data(), w);
    }
    {
      StageTimer t(w.profile, Stage::Neighbours);
      sort_into_grid(w);
      find_neighbours(model, to, w);
    }
    for (int it = 0; it < s.iterations; ++it) {
      {
        StageTimer t(w.profile, Stage::Density);
        solve_density(model, w);
      }
      {
        StageTimer t(w.profile, Stage::Position);
        correct_positions(model, w);
      }
      {
        StageTimer t(w.profile, Stage::Collision);
        // Both ends are in the substep's end frame: from p* (valid) to the corrected q.
        collide(model, to, to, w.px.data(), w.py.data(), w.pz.data(), w.qx.data(), w.qy.data(),
                w.qz.data(), w);
      }
      w.px.swap(w.qx);
      w.py.swap(w.qy);
      w.pz.swap(w.qz);
    }
    {
      StageTimer t(w.profile, Stage::Velocity);
      update_velocities(model, state, w, dt);
      std::copy(w.px.begin(), w.px.end(), state.x.begin());
      std::copy(w.py.begin(), w.py.end(), state.y.begin());
      std::copy(w.pz.begin(), w.pz.end(), state.z.begin());
    }
    from = to;
  }
  state.container_poses = end_poses;
  state.time += s.time_step;
  ++state.step;
  ++w.profile.steps;
  return accepted;
}

std::vector<float> compute_densities(const Model& model, const State& state) {
  WorkspacePtr w = make_workspace(model);
  resize_for(*w, state.size());
  std::copy(state.x.begin(), state.x.end(), w->px.begin());
  std::copy(state.y.begin(), state.y.end(), w->py.begin());
  std::copy(state.z.begin(), state.z.end(), w->pz.begin());
  place_boundary_samples(model, state, state.container_poses, state.container_poses, 1.0f, *w);
  sort_into_grid(*w);
  find_neighbours(model, state.container_poses, *w);
  solve_density(model, *w);
  return w->density;
}

}  // namespace decant
