#include "engine/solver.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <numeric>

#include "engine/geometry.hpp"
#include "engine/local_grid.hpp"

// The neighbour loops are compiled twice, for AVX2+FMA and for the baseline ISA, and the
// loader picks one at start-up: the hot loops vectorise (with gathers) where the CPU can.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__)
#define DECANT_SIMD_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define DECANT_SIMD_CLONES
#endif

namespace decant {

namespace {
constexpr int kMaxFluidNeighbours = 64;
constexpr int kMaxBoundaryNeighbours = 64;
constexpr std::size_t kGrain = 256;
constexpr float kTinySquared = 1e-20f;
// Neighbour lists are padded to a multiple of kLanes with the index of a sentinel particle
// placed far away (kFar), whose every kernel term is exactly zero: the SIMD loops then run
// whole vectors only. Per-particle arrays carry kLanes sentinel slots past the end.
constexpr int kLanes = 8;
constexpr float kFar = 1e10f;
static_assert(kMaxFluidNeighbours % kLanes == 0 && kMaxBoundaryNeighbours % kLanes == 0);

// Runs body(begin, end) over blocks of [0, n) in parallel.
template <class F>
void parallel_blocks(std::size_t n, F&& body) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, kGrain),
                    [&](const tbb::blocked_range<std::size_t>& r) { body(r.begin(), r.end()); });
}

template <class F>
void parallel_over(std::size_t n, F&& f) {
  parallel_blocks(n, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i != end; ++i) f(i);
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

// A dense uniform grid of cell size h over the particles' bounding box (so its size
// follows the water, not the world). Particles are kept sorted by cell, so the particles
// of cell c are the index range [cell_start[c], cell_start[c+1]).
struct WorldGrid {
  Vec3 origin;
  float inv_cell = 1;
  int nx = 1, ny = 1, nz = 1;
  std::vector<std::uint32_t> cell_start;  // size cells + 1
  std::vector<std::uint32_t> key;         // cell of each particle
  std::vector<std::uint32_t> order;       // new position k holds old particle order[k]
  float h = 1;

  void fit(const Box& region, float cell_size) {
    origin = region.min;
    inv_cell = 1.0f / cell_size;
    nx = std::max(1, static_cast<int>((region.max.x - region.min.x) * inv_cell) + 1);
    ny = std::max(1, static_cast<int>((region.max.y - region.min.y) * inv_cell) + 1);
    nz = std::max(1, static_cast<int>((region.max.z - region.min.z) * inv_cell) + 1);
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
  std::vector<float> vx, vy, vz;        // velocities read by the neighbour loops
  std::vector<std::uint32_t> neighbours, boundary_neighbours;
  std::vector<std::uint8_t> neighbour_count, boundary_count;
  std::vector<std::uint8_t> overflowed;
  WorldGrid grid;
  // Boundary samples of every container, in world space at the substep's end pose.
  std::vector<std::uint32_t> boundary_offset;  // first sample of each container
  std::vector<float> bx, by, bz, bvx, bvy, bvz, bvolume;
  std::vector<float> scratch;
  std::vector<std::uint32_t> scratch_ids, fill;
  StageProfile profile;
};

void WorkspaceDeleter::operator()(Workspace* w) const { delete w; }

WorkspacePtr make_workspace(const Model& model) {
  WorkspacePtr w(new Workspace);
  w->grid.h = model.kernels().h;
  std::uint32_t offset = 0;
  for (const ContainerGeometry& c : model.containers()) {
    w->boundary_offset.push_back(offset);
    offset += static_cast<std::uint32_t>(c.boundary_samples().size());
  }
  w->boundary_offset.push_back(offset);
  for (auto* v : {&w->bx, &w->by, &w->bz}) v->assign(offset + 1, kFar);  // one sentinel sample
  for (auto* v : {&w->bvx, &w->bvy, &w->bvz, &w->bvolume}) v->assign(offset + 1, 0.0f);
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
  // Sentinel slots [n, n + kLanes): far away, at rest, with no pressure or vorticity.
  for (auto* v : {&w.px, &w.py, &w.pz, &w.qx, &w.qy, &w.qz}) v->assign(n + kLanes, kFar);
  for (auto* v : {&w.ox, &w.oy, &w.oz, &w.lambda, &w.density, &w.wx, &w.wy, &w.wz, &w.wmag, &w.vx, &w.vy, &w.vz,
                  &w.scratch})
    v->assign(n + kLanes, 0.0f);
  w.neighbours.resize(n * kMaxFluidNeighbours);
  w.boundary_neighbours.resize(n * kMaxBoundaryNeighbours);
  w.neighbour_count.resize(n);
  w.boundary_count.resize(n);
  w.overflowed.resize(n);
  w.grid.order.resize(n);
  w.grid.key.resize(n);
  w.scratch_ids.resize(n);
}

std::vector<PoseTransform> transforms(const std::vector<Pose>& poses) {
  return {poses.begin(), poses.end()};
}

// --- Containers: boundary samples --------------------------------------------------

void place_boundary_samples(const Model& model, const std::vector<Pose>& from, const std::vector<Pose>& to,
                            float dt, Workspace& w) {
  for (std::size_t c = 0; c < model.containers().size(); ++c) {
    const auto& samples = model.containers()[c].boundary_samples();
    const std::uint32_t offset = w.boundary_offset[c];
    const PoseTransform a(from[c]), b(to[c]);
    parallel_over(samples.size(), [&](std::size_t k) {
      const Vec3 pb = b.to_world(samples[k]), pa = a.to_world(samples[k]);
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

// --- Memory order and neighbours --------------------------------------------------------

// Sorts the particles by the grid cell of their predicted position (stable counting sort)
// and permutes every per-particle array, so that a cell's particles are contiguous.
void sort_by_cell(Workspace& w, State& state) {
  WorldGrid& g = w.grid;
  const std::size_t n = w.n;
  Box region{{kFar, kFar, kFar}, {-kFar, -kFar, -kFar}};
  for (std::size_t i = 0; i < n; ++i) {
    region.min = {std::min(region.min.x, w.px[i]), std::min(region.min.y, w.py[i]), std::min(region.min.z, w.pz[i])};
    region.max = {std::max(region.max.x, w.px[i]), std::max(region.max.y, w.py[i]), std::max(region.max.z, w.pz[i])};
  }
  if (n == 0) region = {};
  g.fit(region, g.h);
  parallel_over(n, [&](std::size_t i) { g.key[i] = g.cell(w.px[i], w.py[i], w.pz[i]); });
  for (std::size_t i = 0; i < n; ++i) ++g.cell_start[g.key[i] + 1];
  for (std::size_t c = 1; c < g.cell_start.size(); ++c) g.cell_start[c] += g.cell_start[c - 1];
  w.fill.assign(g.cell_start.begin(), g.cell_start.end() - 1);
  bool identity = true;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t k = w.fill[g.key[i]]++;
    g.order[k] = static_cast<std::uint32_t>(i);
    identity = identity && k == i;
  }
  if (identity) return;
  for (auto* v : {&w.ox, &w.oy, &w.oz, &w.px, &w.py, &w.pz, &state.vx, &state.vy, &state.vz}) {
    parallel_over(n, [&](std::size_t k) { w.scratch[k] = (*v)[g.order[k]]; });
    std::copy(w.scratch.begin(), w.scratch.begin() + static_cast<std::ptrdiff_t>(n), v->begin());
  }
  parallel_over(n, [&](std::size_t k) { w.scratch_ids[k] = state.id[g.order[k]]; });
  state.id.swap(w.scratch_ids);
}

// For a 4-bit mask, the positions of its set bits in order (the rest padded with 0).
constexpr std::array<std::array<std::uint8_t, 4>, 16> kSetBitPositions = [] {
  std::array<std::array<std::uint8_t, 4>, 16> table{};
  for (unsigned m = 0; m < 16; ++m) {
    int k = 0;
    for (std::uint8_t b = 0; b < 4; ++b)
      if (m & (1u << b)) table[m][k++] = b;
  }
  return table;
}();

// Appends to `list` offset + j for each j in [begin, end) within h of (xi, yi, zi),
// skipping j == skip. Four candidates at a time: SSE distances give a bit mask, and the
// hits are compacted through kSetBitPositions without a branch (four slots are always
// written; `count` advances by the hits). The list keeps four slots of slack: at most
// `capacity` - 4 entries are kept; more only raise `count`, which the caller reports.
// Reads up to three candidates past `end`, which the callers' padding makes safe.
inline int append_in_range(const float* __restrict px, const float* __restrict py, const float* __restrict pz,
                           std::uint32_t skip, float xi, float yi, float zi, float h2, std::uint32_t begin,
                           std::uint32_t end, std::uint32_t offset, std::uint32_t* __restrict list, int capacity,
                           int count) {
  const int last_write = capacity - 4;
#if defined(__SSE2__)
  const __m128 x = _mm_set1_ps(xi), y = _mm_set1_ps(yi), z = _mm_set1_ps(zi), radius2 = _mm_set1_ps(h2);
  for (std::uint32_t j0 = begin; j0 < end; j0 += 4) {
    const __m128 dx = _mm_sub_ps(x, _mm_loadu_ps(px + j0));
    const __m128 dy = _mm_sub_ps(y, _mm_loadu_ps(py + j0));
    const __m128 dz = _mm_sub_ps(z, _mm_loadu_ps(pz + j0));
    const __m128 r2 = _mm_add_ps(_mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy)), _mm_mul_ps(dz, dz));
    unsigned bits = static_cast<unsigned>(_mm_movemask_ps(_mm_cmplt_ps(r2, radius2)));
    if (end - j0 < 4) bits &= (1u << (end - j0)) - 1u;
    if (skip - j0 < 4) bits &= ~(1u << (skip - j0));
    std::uint32_t* out = list + std::min(count, last_write);
    const auto& lane = kSetBitPositions[bits];
    for (int k = 0; k < 4; ++k) out[k] = offset + j0 + lane[k];
    count += __builtin_popcount(bits);
  }
#else
  for (std::uint32_t j = begin; j < end; ++j) {
    const float dx = xi - px[j], dy = yi - py[j], dz = zi - pz[j];
    list[std::min(count, last_write)] = offset + j;
    count += (dx * dx + dy * dy + dz * dz < h2) & (j != skip);
  }
#endif
  return count;
}

// Pads a list of `count` entries (at most `capacity` - 4 are kept) with `sentinel` up to a
// multiple of kLanes; returns the padded length.
inline int pad_list(std::uint32_t* list, int count, int capacity, std::uint32_t sentinel) {
  count = std::min(count, capacity - 4);
  const int padded = (count + kLanes - 1) / kLanes * kLanes;
  for (int q = count; q < padded; ++q) list[q] = sentinel;
  return padded;
}

DECANT_SIMD_CLONES void find_neighbours_block(const Model& model, const std::vector<PoseTransform>& xf, Workspace& w,
                                              std::size_t begin_i, std::size_t end_i) {
  const WorldGrid& g = w.grid;
  const float h2 = model.kernels().h2, h = model.kernels().h;
  const auto& containers = model.containers();
  const std::uint32_t fluid_sentinel = static_cast<std::uint32_t>(w.n);
  const std::uint32_t boundary_sentinel = w.boundary_offset.back();
  const float *px = w.px.data(), *py = w.py.data(), *pz = w.pz.data();
  for (std::size_t i = begin_i; i < end_i; ++i) {
    const float xi = px[i], yi = py[i], zi = pz[i];
    const int cx = g.cx(xi), cy = g.cy(yi), cz = g.cz(zi);
    std::uint32_t* list = &w.neighbours[i * kMaxFluidNeighbours];
    int count = 0;
    for (int z = std::max(cz - 1, 0); z <= std::min(cz + 1, g.nz - 1); ++z)
      for (int y = std::max(cy - 1, 0); y <= std::min(cy + 1, g.ny - 1); ++y) {
        const std::size_t row = (static_cast<std::size_t>(z) * g.ny + y) * g.nx;
        count = append_in_range(px, py, pz, static_cast<std::uint32_t>(i), xi, yi, zi, h2,
                                g.cell_start[row + std::max(cx - 1, 0)],
                                g.cell_start[row + std::min(cx + 1, g.nx - 1) + 1], 0, list, kMaxFluidNeighbours,
                                count);
      }
    bool overflow = count > kMaxFluidNeighbours - 4;
    w.neighbour_count[i] = static_cast<std::uint8_t>(pad_list(list, count, kMaxFluidNeighbours, fluid_sentinel));

    // Boundary samples, looked up in each container's own static grid.
    std::uint32_t* blist = &w.boundary_neighbours[i * kMaxBoundaryNeighbours];
    int bcount = 0;
    const Vec3 p{xi, yi, zi};
    for (std::size_t c = 0; c < containers.size(); ++c) {
      const ContainerGeometry& geom = containers[c];
      const Vec3 local = xf[c].to_local(p);
      if (!geom.outer_box().expanded(h).contains(local)) continue;
      const Box& in = geom.inner_box();
      if (local.x > in.min.x + h && local.x < in.max.x - h && local.y > in.min.y + h && local.y < in.max.y - h &&
          local.z > in.min.z + h)
        continue;  // deep inside the cavity: no wall within h
      const std::uint32_t offset = w.boundary_offset[c];
      const float *sx = geom.sample_x().data(), *sy = geom.sample_y().data(), *sz = geom.sample_z().data();
      geom.boundary_grid().for_each_run(local, [&](std::uint32_t begin, std::uint32_t end) {
        bcount = append_in_range(sx, sy, sz, ~0u, local.x, local.y, local.z, h2, begin, end, offset, blist,
                                 kMaxBoundaryNeighbours, bcount);
      });
    }
    overflow = overflow || bcount > kMaxBoundaryNeighbours - 4;
    w.boundary_count[i] =
        static_cast<std::uint8_t>(pad_list(blist, bcount, kMaxBoundaryNeighbours, boundary_sentinel));
    w.overflowed[i] = overflow;
  }
}

void find_neighbours(const Model& model, const std::vector<Pose>& poses, Workspace& w) {
  const std::vector<PoseTransform> xf = transforms(poses);
  parallel_blocks(w.n, [&](std::size_t begin, std::size_t end) { find_neighbours_block(model, xf, w, begin, end); });
  std::int64_t overflows = 0;
  for (std::size_t i = 0; i < w.n; ++i) overflows += w.overflowed[i];
  w.profile.neighbour_overflows += overflows;
}

// --- Density constraint: the SIMD kernels ------------------------------------------------
//
// Kernel values are accumulated without their constant factors (applied once per
// particle): poly6 as (h^2 - r^2)^3, the spiky gradient as (h - r)^2 / r times the offset.
// Out-of-range pairs contribute exactly zero through the max(., 0) clamps.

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

struct DensityArgs {
  const float *px, *py, *pz, *bx, *by, *bz, *bvolume;
  const std::uint32_t *neighbours, *boundary_neighbours;
  const std::uint8_t *neighbour_count, *boundary_count;
  float *density, *lambda;
  float h, h2, mass, rho0, poly6, spiky, epsilon;
};

DECANT_SIMD_CLONES void density_block(const DensityArgs& a, std::size_t begin, std::size_t end) {
  const float m_over_rho0 = a.mass / a.rho0;
  for (std::size_t i = begin; i < end; ++i) {
    const float xi = a.px[i], yi = a.py[i], zi = a.pz[i];
    float w_sum = 0, gx = 0, gy = 0, gz = 0, grad2 = 0;
    const std::uint32_t* list = a.neighbours + i * kMaxFluidNeighbours;
    const int count = a.neighbour_count[i];
#pragma omp simd reduction(+ : w_sum, gx, gy, gz, grad2)
    for (int q = 0; q < count; ++q) {
      const std::uint32_t j = list[q];
      const float dx = xi - a.px[j], dy = yi - a.py[j], dz = zi - a.pz[j];
      const float r2 = dx * dx + dy * dy + dz * dz;
      w_sum += poly6_term(r2, a.h2);
      const float s = spiky_term(r2, a.h);
      gx += s * dx;
      gy += s * dy;
      gz += s * dz;
      grad2 += s * s * r2;
    }
    float bw_sum = 0, bgx = 0, bgy = 0, bgz = 0;
    const std::uint32_t* blist = a.boundary_neighbours + i * kMaxBoundaryNeighbours;
    const int bcount = a.boundary_count[i];
#pragma omp simd reduction(+ : bw_sum, bgx, bgy, bgz)
    for (int q = 0; q < bcount; ++q) {
      const std::uint32_t b = blist[q];
      const float dx = xi - a.bx[b], dy = yi - a.by[b], dz = zi - a.bz[b];
      const float r2 = dx * dx + dy * dy + dz * dz;
      const float vb = a.bvolume[b];
      bw_sum += vb * poly6_term(r2, a.h2);
      const float s = vb * spiky_term(r2, a.h);
      bgx += s * dx;
      bgy += s * dy;
      bgz += s * dz;
    }
    const float h6 = a.h2 * a.h2 * a.h2;
    const float rho = a.poly6 * (a.mass * (h6 + w_sum) + a.rho0 * bw_sum);
    a.density[i] = rho;
    // grad_j C_i = -(m / rho0) grad W_ij; grad_i C_i is minus their sum plus the boundary's.
    const float k = m_over_rho0 * a.spiky;
    const float kb = a.spiky;
    const float gix = k * gx + kb * bgx, giy = k * gy + kb * bgy, giz = k * gz + kb * bgz;
    const float sum_grad = k * k * grad2 + gix * gix + giy * giy + giz * giz;
    const float c = std::max(rho / a.rho0 - 1.0f, 0.0f);
    a.lambda[i] = -c / (sum_grad + a.epsilon);
  }
}

struct PositionArgs {
  const float *px, *py, *pz, *bx, *by, *bz, *bvolume, *lambda;
  const std::uint32_t *neighbours, *boundary_neighbours;
  const std::uint8_t *neighbour_count, *boundary_count;
  float *qx, *qy, *qz;
  float h, h2, mass, rho0, spiky, tensile_scale, inv_w_dq_unscaled, omega;
  int tensile_n;
};

inline float power(float x, int n) {
  float r = 1.0f;
  for (int e = 0; e < n; ++e) r *= x;
  return r;
}

DECANT_SIMD_CLONES void position_block(const PositionArgs& a, std::size_t begin, std::size_t end) {
  const float k = a.mass / a.rho0 * a.spiky;
  for (std::size_t i = begin; i < end; ++i) {
    const float xi = a.px[i], yi = a.py[i], zi = a.pz[i], li = a.lambda[i];
    float sx = 0, sy = 0, sz = 0;
    const std::uint32_t* list = a.neighbours + i * kMaxFluidNeighbours;
    const int count = a.neighbour_count[i];
    if (a.tensile_n == 4) {
#pragma omp simd reduction(+ : sx, sy, sz)
      for (int q = 0; q < count; ++q) {
        const std::uint32_t j = list[q];
        const float dx = xi - a.px[j], dy = yi - a.py[j], dz = zi - a.pz[j];
        const float r2 = dx * dx + dy * dy + dz * dz;
        const float d = std::max(a.h2 - r2, 0.0f);
        const float ratio = d * d * d * a.inv_w_dq_unscaled;
        const float ratio2 = ratio * ratio;
        const float s = (li + a.lambda[j] - a.tensile_scale * ratio2 * ratio2) * spiky_term(r2, a.h);
        sx += s * dx;
        sy += s * dy;
        sz += s * dz;
      }
    } else {
      for (int q = 0; q < count; ++q) {
        const std::uint32_t j = list[q];
        const float dx = xi - a.px[j], dy = yi - a.py[j], dz = zi - a.pz[j];
        const float r2 = dx * dx + dy * dy + dz * dz;
        const float d = std::max(a.h2 - r2, 0.0f);
        const float corr = power(d * d * d * a.inv_w_dq_unscaled, a.tensile_n);
        const float s = (li + a.lambda[j] - a.tensile_scale * corr) * spiky_term(r2, a.h);
        sx += s * dx;
        sy += s * dy;
        sz += s * dz;
      }
    }
    float bsx = 0, bsy = 0, bsz = 0;
    const std::uint32_t* blist = a.boundary_neighbours + i * kMaxBoundaryNeighbours;
    const int bcount = a.boundary_count[i];
#pragma omp simd reduction(+ : bsx, bsy, bsz)
    for (int q = 0; q < bcount; ++q) {
      const std::uint32_t b = blist[q];
      const float dx = xi - a.bx[b], dy = yi - a.by[b], dz = zi - a.bz[b];
      const float r2 = dx * dx + dy * dy + dz * dz;
      const float s = a.bvolume[b] * spiky_term(r2, a.h);
      bsx += s * dx;
      bsy += s * dy;
      bsz += s * dz;
    }
    const float kb = a.spiky * li;
    a.qx[i] = xi + a.omega * (k * sx + kb * bsx);
    a.qy[i] = yi + a.omega * (k * sy + kb * bsy);
    a.qz[i] = zi + a.omega * (k * sz + kb * bsz);
  }
}

DensityArgs density_args(const Model& model, Workspace& w) {
  const Kernels& k = model.kernels();
  return {w.px.data(), w.py.data(), w.pz.data(), w.bx.data(), w.by.data(), w.bz.data(), w.bvolume.data(),
          w.neighbours.data(), w.boundary_neighbours.data(), w.neighbour_count.data(), w.boundary_count.data(),
          w.density.data(), w.lambda.data(), k.h, k.h2, model.particle_mass(), model.rest_density(),
          k.poly6_coefficient, k.spiky_gradient_coefficient, model.lambda_epsilon()};
}

void solve_density(const Model& model, Workspace& w) {
  const DensityArgs args = density_args(model, w);
  parallel_blocks(w.n, [&](std::size_t begin, std::size_t end) { density_block(args, begin, end); });
}

void correct_positions(const Model& model, Workspace& w) {
  const Kernels& k = model.kernels();
  // s_corr = -k (W / W(dq))^n; W's constant factor cancels in the ratio.
  const float inv_w_dq = k.poly6_coefficient / model.tensile_reference_kernel();
  const PositionArgs args{w.px.data(), w.py.data(), w.pz.data(), w.bx.data(), w.by.data(), w.bz.data(),
                          w.bvolume.data(), w.lambda.data(), w.neighbours.data(), w.boundary_neighbours.data(),
                          w.neighbour_count.data(), w.boundary_count.data(), w.qx.data(), w.qy.data(),
                          w.qz.data(), k.h, k.h2, model.particle_mass(), model.rest_density(),
                          k.spiky_gradient_coefficient, model.tensile_scale(), inv_w_dq,
                          model.solver().over_relaxation, model.solver().tensile_n};
  parallel_blocks(w.n, [&](std::size_t begin, std::size_t end) { position_block(args, begin, end); });
}

// --- Collision --------------------------------------------------------------------------

// Moves `to` (container frame) so that the segment from `from` (outside the solid) to it
// crosses no wall and ends at least `distance` from every surface.
Vec3 resolve_container(const ContainerGeometry& c, const Vec3& from, Vec3 to, float distance, float friction,
                       std::int64_t& queries) {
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

// Per particle of [begin, end): whether the move from (fx, fy, fz) at pose `from` to
// (x, y, z) at pose `to` may touch container c at all. A cheap, vectorised broad phase:
// false only when both ends are deep inside the cavity, or the move's bounding box misses
// the outer box grown by the collision distance.
DECANT_SIMD_CLONES void broad_phase(const ContainerGeometry& c, const PoseTransform& from, const PoseTransform& to,
                                    const float* fx, const float* fy, const float* fz, const float* x,
                                    const float* y, const float* z, float distance, std::size_t begin,
                                    std::size_t end, std::uint8_t* near) {
  const Box in = c.inner_box(), out = c.outer_box().expanded(distance);
  const float m = distance;
#pragma omp simd
  for (std::size_t i = begin; i < end; ++i) {
    const float adx = fx[i] - from.x, adz = fz[i] - from.z;
    const float ax = from.c * adx - from.s * adz, ay = fy[i] - from.y, az = from.s * adx + from.c * adz;
    const float bdx = x[i] - to.x, bdz = z[i] - to.z;
    const float bx = to.c * bdx - to.s * bdz, by = y[i] - to.y, bz = to.s * bdx + to.c * bdz;
    const bool deep = (ax > in.min.x + m) & (ax < in.max.x - m) & (ay > in.min.y + m) & (ay < in.max.y - m) &
                      (az > in.min.z + m) & (az < in.max.z - m) & (bx > in.min.x + m) & (bx < in.max.x - m) &
                      (by > in.min.y + m) & (by < in.max.y - m) & (bz > in.min.z + m) & (bz < in.max.z - m);
    const bool apart = (std::max(ax, bx) < out.min.x) | (std::min(ax, bx) > out.max.x) |
                       (std::max(ay, by) < out.min.y) | (std::min(ay, by) > out.max.y) |
                       (std::max(az, bz) < out.min.z) | (std::min(az, bz) > out.max.z);
    near[i - begin] = !(deep | apart);
  }
}

// Collides the moves from (fx, fy, fz) at the `from` poses to (x, y, z) at the `to` poses,
// in place, then keeps every particle inside the world bounds.
void collide(const Model& model, const std::vector<Pose>& from, const std::vector<Pose>& to, const float* fx,
             const float* fy, const float* fz, float* x, float* y, float* z, Workspace& w) {
  const auto& containers = model.containers();
  const float d = model.solver().collision_distance;
  const float friction = model.solver().wall_friction;
  const Box& b = model.bounds();
  const std::vector<PoseTransform> xf_from = transforms(from), xf_to = transforms(to);
  constexpr std::size_t kChunk = 64;
  std::atomic<std::int64_t> total_queries{0};
  parallel_blocks(w.n, [&](std::size_t begin, std::size_t end) {
    std::int64_t queries = 0;
    std::uint8_t near[8][kChunk];
    const std::size_t count = std::min<std::size_t>(containers.size(), 8);
    for (std::size_t chunk = begin; chunk < end; chunk += kChunk) {
      const std::size_t chunk_end = std::min(end, chunk + kChunk);
      for (std::size_t c = 0; c < count; ++c)
        broad_phase(containers[c], xf_from[c], xf_to[c], fx, fy, fz, x, y, z, d, chunk, chunk_end, near[c]);
      for (std::size_t i = chunk; i < chunk_end; ++i) {
        Vec3 p{x[i], y[i], z[i]};
        bool moved = false;  // by an earlier container: the broad phase no longer applies
        for (std::size_t c = 0; c < containers.size(); ++c) {
          if (c < count && !near[c][i - chunk] && !moved) continue;
          const Vec3 a = xf_from[c].to_local({fx[i], fy[i], fz[i]});
          const Vec3 local = xf_to[c].to_local(p);
          const Vec3 resolved = resolve_container(containers[c], a, local, d, friction, queries);
          if (!(resolved == local)) {
            p = xf_to[c].to_world(resolved);
            moved = true;
          }
        }
        x[i] = std::clamp(p.x, b.min.x + d, b.max.x - d);
        y[i] = std::clamp(p.y, b.min.y + d, b.max.y - d);
        z[i] = std::clamp(p.z, b.min.z + d, b.max.z - d);
      }
    }
    total_queries += queries;
  });
  w.profile.collision_queries += total_queries.load();
}

// --- Velocity: vorticity confinement, XSPH viscosity, cohesion ------------------------

struct VelocityArgs {
  const float *px, *py, *pz, *vx, *vy, *vz, *bx, *by, *bz, *bvx, *bvy, *bvz, *bvolume, *wmag;
  const std::uint32_t *neighbours, *boundary_neighbours;
  const std::uint8_t *neighbour_count, *boundary_count;
  float *wx, *wy, *wz, *wmag_out, *nvx, *nvy, *nvz;
  float h, h2, volume, mass, poly6, spiky, cohesion_coefficient, xsph, confinement, cohesion, dt;
};

// omega_i = sum_j V grad_i W_ij x (v_j - v_i), the SPH curl.
DECANT_SIMD_CLONES void vorticity_block(const VelocityArgs& a, std::size_t begin, std::size_t end) {
  const float k = a.volume * a.spiky;
  for (std::size_t i = begin; i < end; ++i) {
    const float xi = a.px[i], yi = a.py[i], zi = a.pz[i], vxi = a.vx[i], vyi = a.vy[i], vzi = a.vz[i];
    float ox = 0, oy = 0, oz = 0;
    const std::uint32_t* list = a.neighbours + i * kMaxFluidNeighbours;
    const int count = a.neighbour_count[i];
#pragma omp simd reduction(+ : ox, oy, oz)
    for (int q = 0; q < count; ++q) {
      const std::uint32_t j = list[q];
      const float dx = xi - a.px[j], dy = yi - a.py[j], dz = zi - a.pz[j];
      const float r2 = dx * dx + dy * dy + dz * dz;
      const float s = spiky_term(r2, a.h);
      const float gx = s * dx, gy = s * dy, gz = s * dz;
      const float ux = a.vx[j] - vxi, uy = a.vy[j] - vyi, uz = a.vz[j] - vzi;
      ox += gy * uz - gz * uy;
      oy += gz * ux - gx * uz;
      oz += gx * uy - gy * ux;
    }
    a.wx[i] = k * ox;
    a.wy[i] = k * oy;
    a.wz[i] = k * oz;
    a.wmag_out[i] = std::abs(k) * std::sqrt(ox * ox + oy * oy + oz * oz);
  }
}

// One particle's XSPH, |omega|-gradient and cohesion sums; the disabled terms compile away.
struct VelocitySums {
  float sx = 0, sy = 0, sz = 0, ex = 0, ey = 0, ez = 0, cx = 0, cy = 0, cz = 0;
};

template <bool Vorticity, bool Cohesion>
inline VelocitySums velocity_sums(const VelocityArgs& a, std::size_t i) {
  const float xi = a.px[i], yi = a.py[i], zi = a.pz[i], vxi = a.vx[i], vyi = a.vy[i], vzi = a.vz[i];
  const float wi = Vorticity ? a.wmag[i] : 0.0f;
  const float h6 = a.h2 * a.h2 * a.h2;
  float sx = 0, sy = 0, sz = 0, ex = 0, ey = 0, ez = 0, cx = 0, cy = 0, cz = 0;
  const std::uint32_t* list = a.neighbours + i * kMaxFluidNeighbours;
  const int count = a.neighbour_count[i];
#pragma omp simd reduction(+ : sx, sy, sz, ex, ey, ez, cx, cy, cz)
  for (int q = 0; q < count; ++q) {
    const std::uint32_t j = list[q];
    const float dx = xi - a.px[j], dy = yi - a.py[j], dz = zi - a.pz[j];
    const float r2 = dx * dx + dy * dy + dz * dz;
    const float d = std::max(a.h2 - r2, 0.0f);
    const float wij = d * d * d;
    sx += (a.vx[j] - vxi) * wij;
    sy += (a.vy[j] - vyi) * wij;
    sz += (a.vz[j] - vzi) * wij;
    if constexpr (Vorticity || Cohesion) {
      const float r = std::sqrt(std::max(r2, kTinySquared));
      const float e = std::max(a.h - r, 0.0f);
      if constexpr (Vorticity) {
        const float g = (a.wmag[j] - wi) * e * e / r;
        ex += g * dx;
        ey += g * dy;
        ez += g * dz;
      }
      if constexpr (Cohesion) {
        // Akinci et al. 2013 cohesion spline, branch-free; zero beyond h since e is.
        const float e3 = e * e * e * r2 * r;
        const float c = ((2.0f * r > a.h) ? e3 : 2.0f * e3 - h6 / 64.0f * (r2 < a.h2)) / r;
        cx += c * dx;
        cy += c * dy;
        cz += c * dz;
      }
    }
  }
  return {sx, sy, sz, ex, ey, ez, cx, cy, cz};
}

template <bool Vorticity, bool Cohesion>
inline void velocity_range(const VelocityArgs& a, std::size_t begin, std::size_t end) {
  const float kg = a.volume * a.spiky;
  const float xk = a.xsph * a.poly6;
  const float ck = -a.dt * a.cohesion * a.mass * a.cohesion_coefficient;
  for (std::size_t i = begin; i < end; ++i) {
    const VelocitySums f = velocity_sums<Vorticity, Cohesion>(a, i);
    const float xi = a.px[i], yi = a.py[i], zi = a.pz[i], vxi = a.vx[i], vyi = a.vy[i], vzi = a.vz[i];
    const std::uint32_t* blist = a.boundary_neighbours + i * kMaxBoundaryNeighbours;
    const int bcount = a.boundary_count[i];
    float bsx = 0, bsy = 0, bsz = 0;
#pragma omp simd reduction(+ : bsx, bsy, bsz)
    for (int q = 0; q < bcount; ++q) {
      const std::uint32_t b = blist[q];
      const float dx = xi - a.bx[b], dy = yi - a.by[b], dz = zi - a.bz[b];
      const float d = std::max(a.h2 - (dx * dx + dy * dy + dz * dz), 0.0f);
      const float wib = a.bvolume[b] * d * d * d;
      bsx += (a.bvx[b] - vxi) * wib;
      bsy += (a.bvy[b] - vyi) * wib;
      bsz += (a.bvz[b] - vzi) * wib;
    }
    float vx = vxi + xk * (a.volume * f.sx + bsx);
    float vy = vyi + xk * (a.volume * f.sy + bsy);
    float vz = vzi + xk * (a.volume * f.sz + bsz);
    if constexpr (Cohesion) {
      vx += ck * f.cx;
      vy += ck * f.cy;
      vz += ck * f.cz;
    }
    if constexpr (Vorticity) {
      const float gx = kg * f.ex, gy = kg * f.ey, gz = kg * f.ez;
      const float len = std::sqrt(gx * gx + gy * gy + gz * gz);
      if (len > 1e-12f) {
        const float nx = gx / len, ny = gy / len, nz = gz / len;
        const float s = a.dt * a.confinement;
        vx += s * (ny * a.wz[i] - nz * a.wy[i]);
        vy += s * (nz * a.wx[i] - nx * a.wz[i]);
        vz += s * (nx * a.wy[i] - ny * a.wx[i]);
      }
    }
    a.nvx[i] = vx;
    a.nvy[i] = vy;
    a.nvz[i] = vz;
  }
}

DECANT_SIMD_CLONES void velocity_block(const VelocityArgs& a, std::size_t begin, std::size_t end) {
  const bool vorticity = a.confinement > 0, cohesion = a.cohesion > 0;
  if (vorticity && cohesion) velocity_range<true, true>(a, begin, end);
  else if (vorticity) velocity_range<true, false>(a, begin, end);
  else if (cohesion) velocity_range<false, true>(a, begin, end);
  else velocity_range<false, false>(a, begin, end);
}

void update_velocities(const Model& model, State& state, Workspace& w, float dt) {
  const Kernels& k = model.kernels();
  const SolverSettings& s = model.solver();
  const float inv_dt = 1.0f / dt;
  parallel_over(w.n, [&](std::size_t i) {
    w.vx[i] = (w.px[i] - w.ox[i]) * inv_dt;
    w.vy[i] = (w.py[i] - w.oy[i]) * inv_dt;
    w.vz[i] = (w.pz[i] - w.oz[i]) * inv_dt;
  });
  // Reads the workspace's velocities (with sentinels), writes the state's.
  const VelocityArgs args{w.px.data(), w.py.data(), w.pz.data(), w.vx.data(), w.vy.data(), w.vz.data(),
                          w.bx.data(), w.by.data(), w.bz.data(), w.bvx.data(), w.bvy.data(), w.bvz.data(),
                          w.bvolume.data(), w.wmag.data(), w.neighbours.data(), w.boundary_neighbours.data(),
                          w.neighbour_count.data(), w.boundary_count.data(), w.wx.data(), w.wy.data(), w.wz.data(),
                          w.wmag.data(), state.vx.data(), state.vy.data(), state.vz.data(), k.h, k.h2,
                          model.particle_mass() / model.rest_density(), model.particle_mass(), k.poly6_coefficient,
                          k.spiky_gradient_coefficient, k.cohesion_coefficient, s.viscosity, s.vorticity * k.h,
                          s.cohesion, dt};
  if (s.vorticity > 0)
    parallel_blocks(w.n, [&](std::size_t begin, std::size_t end) { vorticity_block(args, begin, end); });
  parallel_blocks(w.n, [&](std::size_t begin, std::size_t end) { velocity_block(args, begin, end); });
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
      place_boundary_samples(model, from, to, dt, w);
    }
    {
      StageTimer t(w.profile, Stage::Collision);
      collide(model, from, to, w.ox.data(), w.oy.data(), w.oz.data(), w.px.data(), w.py.data(), w.pz.data(), w);
    }
    {
      StageTimer t(w.profile, Stage::Reorder);
      sort_by_cell(w, state);
    }
    {
      StageTimer t(w.profile, Stage::Neighbours);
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
        collide(model, to, to, w.px.data(), w.py.data(), w.pz.data(), w.qx.data(), w.qy.data(), w.qz.data(), w);
      }
      w.px.swap(w.qx);
      w.py.swap(w.qy);
      w.pz.swap(w.qz);
    }
    {
      StageTimer t(w.profile, Stage::Velocity);
      update_velocities(model, state, w, dt);
    }
    std::copy(w.px.begin(), w.px.begin() + static_cast<std::ptrdiff_t>(w.n), state.x.begin());
    std::copy(w.py.begin(), w.py.begin() + static_cast<std::ptrdiff_t>(w.n), state.y.begin());
    std::copy(w.pz.begin(), w.pz.begin() + static_cast<std::ptrdiff_t>(w.n), state.z.begin());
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
  State sorted = state;
  std::copy(state.x.begin(), state.x.end(), w->px.begin());
  std::copy(state.y.begin(), state.y.end(), w->py.begin());
  std::copy(state.z.begin(), state.z.end(), w->pz.begin());
  place_boundary_samples(model, state.container_poses, state.container_poses, 1.0f, *w);
  sort_by_cell(*w, sorted);
  find_neighbours(model, state.container_poses, *w);
  solve_density(model, *w);
  // Back to the caller's order: sorted position k holds the particle with id sorted.id[k].
  std::vector<std::uint32_t> index_of_id(state.size());
  for (std::size_t i = 0; i < state.size(); ++i) index_of_id[state.id[i]] = static_cast<std::uint32_t>(i);
  std::vector<float> density(state.size());
  for (std::size_t k = 0; k < state.size(); ++k) density[index_of_id[sorted.id[k]]] = w->density[k];
  return density;
}

}  // namespace decant
