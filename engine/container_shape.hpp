// Engine: the shape of an open-topped container with walls of one thickness, in its own
// frame: origin at the centre of the inner floor surface, z up. The one place the cavity,
// the outer box and the wall solids are derived from a size and a thickness.
#pragma once

#include <array>

#include "engine/vec3.hpp"

namespace decant {

// The axis-aligned rectangle spanned by corner + u and corner + v.
struct Rectangle {
  Vec3 corner, u, v;
};

struct ContainerShape {
  Vec3 inner_size;           // m, the cavity's x, y, z extent
  float wall_thickness = 0;  // m, the walls grow outwards, the floor downwards

  // [-sx/2, sx/2] x [-sy/2, sy/2] x [0, sz].
  Box cavity() const {
    const float a = inner_size.x / 2, b = inner_size.y / 2;
    return {{-a, -b, 0}, {a, b, inner_size.z}};
  }
  // The cavity grown by the wall thickness sideways and below: the solid's bounding box.
  Box outer_box() const {
    const float t = wall_thickness, a = inner_size.x / 2 + t, b = inner_size.y / 2 + t;
    return {{-a, -b, -t}, {a, b, inner_size.z}};
  }
  // The five wall solids (floor, -x, +x, -y, +y): they do not overlap and their union is
  // the outer box minus the cavity.
  std::array<Box, 5> walls() const {
    const Box in = cavity(), out = outer_box();
    return {Box{out.min, {out.max.x, out.max.y, 0}},
            Box{{out.min.x, out.min.y, 0}, {in.min.x, out.max.y, out.max.z}},
            Box{{in.max.x, out.min.y, 0}, out.max},
            Box{{in.min.x, out.min.y, 0}, {in.max.x, in.min.y, out.max.z}},
            Box{{in.min.x, in.max.y, 0}, {in.max.x, out.max.y, out.max.z}}};
  }
  // The solid's surface as 14 rectangles that meet only at their edges: the five outer
  // faces, the rim as four strips, the four inner walls and the inner floor.
  std::array<Rectangle, 14> surface() const {
    const Box in = cavity(), out = outer_box();
    const float a = in.max.x, b = in.max.y, H = in.max.z;
    const float t = wall_thickness, A = out.max.x, B = out.max.y;
    return {{{{-A, -B, -t}, {2 * A, 0, 0}, {0, 2 * B, 0}},  // outer bottom
             {{-A, -B, -t}, {0, 2 * B, 0}, {0, 0, H + t}},  // outer -x
             {{A, -B, -t}, {0, 2 * B, 0}, {0, 0, H + t}},   // outer +x
             {{-A, -B, -t}, {2 * A, 0, 0}, {0, 0, H + t}},  // outer -y
             {{-A, B, -t}, {2 * A, 0, 0}, {0, 0, H + t}},   // outer +y
             {{-A, -B, H}, {t, 0, 0}, {0, 2 * B, 0}},       // rim -x
             {{a, -B, H}, {t, 0, 0}, {0, 2 * B, 0}},        // rim +x
             {{-a, -B, H}, {2 * a, 0, 0}, {0, t, 0}},       // rim -y
             {{-a, b, H}, {2 * a, 0, 0}, {0, t, 0}},        // rim +y
             {{-a, -b, 0}, {0, 2 * b, 0}, {0, 0, H}},       // inner -x
             {{a, -b, 0}, {0, 2 * b, 0}, {0, 0, H}},        // inner +x
             {{-a, -b, 0}, {2 * a, 0, 0}, {0, 0, H}},       // inner -y
             {{-a, b, 0}, {2 * a, 0, 0}, {0, 0, H}},        // inner +y
             {{-a, -b, 0}, {2 * a, 0, 0}, {0, 2 * b, 0}}}}; // inner floor
  }
};

}  // namespace decant
