// Render: the GLSL 3.30 programs of the renderer's opaque passes — the floor and the particle
// sphere impostors. Kept cheap: llvmpipe runs them on the CPU.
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

// One vertex per particle: position and speed.
inline constexpr const char* kParticleVertex = R"(#version 330 core
layout(location = 0) in vec4 particle;
uniform mat4 u_view_projection;
uniform float u_point_scale;
uniform vec3 u_slow, u_fast;
uniform float u_inverse_speed_scale;
flat out vec3 v_colour;
void main() {
  gl_Position = u_view_projection * vec4(particle.xyz, 1.0);
  gl_PointSize = u_point_scale / gl_Position.w;
  v_colour = mix(u_slow, u_fast, clamp(particle.w * u_inverse_speed_scale, 0.0, 1.0));
})";

// A sphere impostor: the normal from the sprite coordinate, Lambert plus a small highlight.
// The depth stays the sprite centre's: writing gl_FragDepth would cost the early depth test.
inline constexpr const char* kParticleFragment = R"(#version 330 core
flat in vec3 v_colour;
uniform vec3 u_light;
uniform vec3 u_half_vector;
out vec4 colour;
void main() {
  vec2 p = gl_PointCoord * 2.0 - 1.0;
  float r2 = dot(p, p);
  if (r2 > 1.0) discard;
  vec3 n = vec3(p.x, -p.y, sqrt(1.0 - r2));
  float diffuse = max(dot(n, u_light), 0.0);
  float highlight = max(dot(n, u_half_vector), 0.0);
  highlight *= highlight;
  highlight *= highlight;
  highlight *= highlight;
  colour = vec4(v_colour * (0.35 + 0.65 * diffuse) + vec3(0.3 * highlight), 1.0);
})";

}  // namespace decant::render::shaders
