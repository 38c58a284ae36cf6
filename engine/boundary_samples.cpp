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
  b.position_mass.assign(offset + 1, {kFar, kFar, kFar, 0.0f});  // the sentinel at `offset`
  b.velocity.assign(offset + 1, {});
  const float mass_ratio = model.rest_density() / model.particle_mass();
  for (std::size_t c = 0; c < model.containers().size(); ++c) {
    const auto& volumes = model.containers()[c].boundary_volumes();
    for (std::size_t k = 0; k < volumes.size(); ++k) b.position_mass[b.offset[c] + k].w = volumes[k] * mass_ratio;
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
      Packed4& p = b.position_mass[offset + k];
      p = {pb.x, pb.y, pb.z, p.w};
      b.velocity[offset + k] = {(pb.x - pa.x) / dt, (pb.y - pa.y) / dt, (pb.z - pa.z) / dt, 0.0f};
    });
  }
}

}  // namespace decant
