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
  b.normal.assign(offset + 1, {});
  for (std::size_t c = 0; c < model.containers().size(); ++c) {
    const auto& masses = model.containers()[c].boundary_masses();
    for (std::size_t k = 0; k < masses.size(); ++k) b.position_mass[b.offset[c] + k].w = masses[k];
  }
  return b;
}

void place_boundary_samples(const Model& model, std::span<const PoseTransform> poses, WorldBoundarySamples& b) {
  DECANT_ASSERT(poses.size() == model.containers().size(), "one pose per container");
  for (std::size_t c = 0; c < model.containers().size(); ++c) {
    const auto& samples = model.containers()[c].boundary_samples();
    const auto& normals = model.containers()[c].boundary_normals();
    const std::uint32_t offset = b.offset[c];
    const PoseTransform& pose = poses[c];
    parallel_over(samples.size(), [&](std::size_t k) {
      const Vec3 p = pose.to_world(samples[k]), n = pose.rotate_to_world(normals[k]);
      Packed4& q = b.position_mass[offset + k];
      q = {p.x, p.y, p.z, q.w};
      b.normal[offset + k] = {n.x, n.y, n.z, 0.0f};
    });
  }
}

}  // namespace decant
