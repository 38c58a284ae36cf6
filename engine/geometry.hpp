// Engine: small planar geometry for containers that only rotate about y: the xz outline of
// a box at a pose, its world bounds, and a separating-axis overlap test of two outlines.
#pragma once

#include <algorithm>
#include <array>

#include "engine/vec3.hpp"

namespace decant {

using OutlineXZ = std::array<Vec3, 4>;

// Corners of the local box's xz rectangle at `pose`, in order around it (y is unused).
inline OutlineXZ box_outline_xz(const Box& local, const Pose& pose) {
  return {pose.to_world({local.min.x, 0, local.min.z}), pose.to_world({local.max.x, 0, local.min.z}),
          pose.to_world({local.max.x, 0, local.max.z}), pose.to_world({local.min.x, 0, local.max.z})};
}

// The world-space axis-aligned bounds of the local box at `pose`.
inline Box world_bounds(const Box& local, const Pose& pose) {
  Box out{{1e30f, pose.y + local.min.y, 1e30f}, {-1e30f, pose.y + local.max.y, -1e30f}};
  for (const Vec3& p : box_outline_xz(local, pose)) {
    out.min.x = std::min(out.min.x, p.x);
    out.max.x = std::max(out.max.x, p.x);
    out.min.z = std::min(out.min.z, p.z);
    out.max.z = std::max(out.max.z, p.z);
  }
  return out;
}

// Whether two convex quadrilaterals overlap with positive area (touching is not overlap).
inline bool outlines_overlap_xz(const OutlineXZ& a, const OutlineXZ& b) {
  for (const OutlineXZ* poly : {&a, &b})
    for (int e = 0; e < 2; ++e) {
      const Vec3 edge = (*poly)[e + 1] - (*poly)[e];
      const float axis_x = -edge.z, axis_z = edge.x;
      float amin = 1e30f, amax = -1e30f, bmin = 1e30f, bmax = -1e30f;
      for (const Vec3& p : a) {
        const float d = p.x * axis_x + p.z * axis_z;
        amin = std::min(amin, d);
        amax = std::max(amax, d);
      }
      for (const Vec3& p : b) {
        const float d = p.x * axis_x + p.z * axis_z;
        bmin = std::min(bmin, d);
        bmax = std::max(bmax, d);
      }
      if (amax <= bmin || bmax <= amin) return false;
    }
  return true;
}

// Whether two boxes (each in its own frame, posed by a rotation about y) overlap.
inline bool posed_boxes_overlap(const Box& a, const Pose& pa, const Box& b, const Pose& pb) {
  const float amin = pa.y + a.min.y, amax = pa.y + a.max.y, bmin = pb.y + b.min.y, bmax = pb.y + b.max.y;
  if (amax <= bmin || bmax <= amin) return false;
  return outlines_overlap_xz(box_outline_xz(a, pa), box_outline_xz(b, pb));
}

}  // namespace decant
