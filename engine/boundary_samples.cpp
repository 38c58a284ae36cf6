#include "engine/boundary_samples.hpp"

#include <algorithm>

#include "engine/assert.hpp"
#include "engine/parallel.hpp"

namespace decant {

WorldBoundarySamples make_world_boundary_samples(const Model& model) {
  WorldBoundarySamples b;
  std::uint32_t offset = 0;
  for (const ContainerGeometry& c : model.containers()) {
    b.offset.push_back(offset);
    offset += static_cast<std::uint32_t>(c.boundary_samples().size());
  }
  b.offset.push_back(offset);
  for (auto* v : {&b.x, &b.y, &b.z}) v->assign(offset + 1, kFar);  // the sentinel at `offset`
  for (auto* v : {&b.vx, &b.vy, &b.vz, &b.volume}) v->assign(offset + 1, 0.0f);
  for (std::size_t c = 0; c < model.containers().size(); ++c) {
    const auto& volumes = model.containers()[c].boundary_volumes();
    std::copy(volumes.begin(), volumes.end(), b.volume.begin() + b.offset[c]);
  }
  return b;
}

void place_boundary_samples(const Model& model, std::span<const PoseTransform> from,
                            std::span<const PoseTransform> to, float dt, WorldBoundarySamples& b) {
  DECANT_ASSERT(from.size() == model.containers().size() && to.size() == from.size(), "one pose per container");
  for (std::size_t c = 0; c < model.containers().size(); ++c) {
    const auto& samples = model.containers()[c].boundary_samples();
    const std::uint32_t offset = b.offset[c];
    const PoseTransform &xa = from[c], &xb = to[c];
    parallel_over(samples.size(), [&](std::size_t k) {
      const Vec3 pb = xb.to_world(samples[k]), pa = xa.to_world(samples[k]);
      const std::size_t i = offset + k;
      b.x[i] = pb.x;
      b.y[i] = pb.y;
      b.z[i] = pb.z;
      b.vx[i] = (pb.x - pa.x) / dt;
      b.vy[i] = (pb.y - pa.y) / dt;
      b.vz[i] = (pb.z - pa.z) / dt;
    });
  }
}

}  // namespace decant
