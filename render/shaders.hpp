// Render: the GLSL 3.30 program of the renderer's OpenGL pass, the floor. Kept cheap:
// llvmpipe runs it on the CPU.
#pragma once

namespace decant::render::shaders {

inline constexpr const char* kFloorVertex = R"(#version 330 core
layout(location = 0) in vec3 position;
uniform mat4 u_view_projection;
out vec2 v_xy;
void main() {
  v_xy = position.xy;
  gl_Position = u_view_projection * vec4(position, 1.0);
})";

// A light floor with a darker line every 10 cm, anti-aliased by the screen-space derivative.
inline constexpr const char* kFloorFragment = R"(#version 330 core
in vec2 v_xy;
uniform vec3 u_colour;
out vec4 colour;
void main() {
  vec2 cells = v_xy * 10.0;
  vec2 to_line = abs(fract(cells - 0.5) - 0.5) / max(fwidth(cells), vec2(1e-6));
  float line = 1.0 - min(min(to_line.x, to_line.y), 1.0);
  colour = vec4(u_colour * (1.0 - 0.15 * line), 1.0);
})";

}  // namespace decant::render::shaders
