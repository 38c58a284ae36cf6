// Render: the GLSL 3.30 programs of the renderer's passes — floor, particle sphere impostors,
// ray-cast glass and container edges. Kept cheap: llvmpipe runs them on the CPU.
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

// The distance to the first opaque surface along this pixel's ray, as a multiple of
// `view_depth` (the fragment's own depth): one division for the linearisation and the ratio.
// The glass and edge programs are built twice, with DECANT_ORTHOGRAPHIC 0 and 1 (see
// kProjectionDefines): a uniform switch would make llvmpipe evaluate both lenses per pixel.
#define DECANT_OPAQUE_RATIO                                                     \
  "uniform sampler2D u_opaque_depth;\n"                                         \
  "uniform float u_near, u_far;\n"                                              \
  "float opaque_ratio(float view_depth) {\n"                                    \
  "  float d = texelFetch(u_opaque_depth, ivec2(gl_FragCoord.xy), 0).r;\n"      \
  "#if DECANT_ORTHOGRAPHIC\n"                                                   \
  "  return (u_near + d * (u_far - u_near)) / view_depth;\n"                    \
  "#else\n"                                                                     \
  "  return u_near * u_far / ((u_far - d * (u_far - u_near)) * view_depth);\n"  \
  "#endif\n"                                                                    \
  "}\n"

// Put between the version line and a glass or edge fragment shader: perspective, orthographic.
inline constexpr const char* kProjectionDefines[2] = {"#define DECANT_ORTHOGRAPHIC 0\n",
                                                      "#define DECANT_ORTHOGRAPHIC 1\n"};
inline constexpr const char* kVersion = "#version 330 core\n";

inline constexpr const char* kGlassVertex = R"(#version 330 core
layout(location = 0) in vec3 world;
layout(location = 1) in vec3 local;
layout(location = 2) in vec3 normal;
uniform mat4 u_view, u_view_projection;
uniform vec3 u_light;
out vec3 v_local;
out float v_view_depth;
flat out float v_lit;
void main() {
  v_local = local;
  v_view_depth = -(u_view * vec4(world, 1.0)).z;
  v_lit = max(dot(mat3(u_view) * normal, u_light), 0.0);
  gl_Position = u_view_projection * vec4(world, 1.0);
})";

// Glass as absorbing material, ray-cast over the front faces of the outer box: the length
// of the ray inside the solid (outer box minus cavity) up to the first opaque surface, and
// Beer-Lambert cover 1 - exp(-x), x = k length, as 1 - 1 / (1 + x + x^2 / 2) (within 1% for
// thin walls; exp is dear on llvmpipe). Seen edge-on, the side walls are long and look solid.
// The ray is scaled so that t = 1 at this fragment, where it enters the outer box.
// A faint sheen that follows the light shades the walls' faces (not the opening).
// Output is premultiplied by alpha.
inline constexpr const char* kGlassFragment = DECANT_OPAQUE_RATIO R"(
in vec3 v_local;
in float v_view_depth;
flat in float v_lit;
uniform vec3 u_eye_local;      // perspective: the eye (the rays' origin) in the container's frame
uniform vec3 u_forward_local;  // orthographic: the view direction in the container's frame
// The boxes' corners relative to the eye (perspective) or to the container's origin (orthographic).
uniform vec3 u_outer_min, u_outer_max, u_cavity_min, u_cavity_max;
uniform float u_cavity_top;
uniform vec2 u_cavity_half;
uniform vec3 u_glass;
uniform float u_absorption;
out vec4 colour;
void main() {
  float t_end = opaque_ratio(v_view_depth);
  if (t_end < 0.9999) discard;  // something opaque stands in front of the glass
#if DECANT_ORTHOGRAPHIC
  vec3 ray = u_forward_local * v_view_depth;
  vec3 shift = ray - v_local;  // the corners relative to the ray's origin
  vec3 outer_min = u_outer_min + shift, outer_max = u_outer_max + shift;
  vec3 cavity_min = u_cavity_min + shift, cavity_max = u_cavity_max + shift;
#else
  vec3 ray = v_local - u_eye_local;
  vec3 outer_min = u_outer_min, outer_max = u_outer_max, cavity_min = u_cavity_min, cavity_max = u_cavity_max;
#endif
  vec3 inverse_ray = 1.0 / mix(vec3(1e-9), ray, greaterThan(abs(ray), vec3(1e-9)));
  vec3 to_outer = max(outer_min * inverse_ray, outer_max * inverse_ray);
  float leave_outer = min(min(to_outer.x, to_outer.y), min(to_outer.z, t_end));
  vec3 c0 = cavity_min * inverse_ray, c1 = cavity_max * inverse_ray;
  vec3 c_near = min(c0, c1), c_far = max(c0, c1);
  float in_cavity = max(min(min(c_far.x, c_far.y), min(c_far.z, t_end)) - max(max(c_near.x, c_near.y), max(c_near.z, 1.0)), 0.0);
  float glass = max(leave_outer - 1.0 - in_cavity, 0.0) * length(ray);
  float x = u_absorption * glass;
  float cover = 1.0 - 1.0 / (1.0 + x + 0.5 * x * x);
  bool opening = v_local.z > u_cavity_top - 1e-5 && all(lessThan(abs(v_local.xy), u_cavity_half));
  float sheen = opening ? 0.0 : 0.10;
  float alpha = 1.0 - (1.0 - cover) * (1.0 - sheen);
  if (alpha < 0.002) discard;
  colour = vec4(u_glass * (cover * (1.0 - sheen)) + vec3(v_lit * sheen), alpha);
})";

// Edges are screen-space quads built on the CPU (clip coordinates in, no transform).
inline constexpr const char* kEdgeVertex = R"(#version 330 core
layout(location = 0) in vec4 clip;
layout(location = 1) in float offset_pixels;
layout(location = 2) in float view_depth;
out float v_offset;
out float v_view_depth;
void main() {
  v_offset = offset_pixels;
  v_view_depth = view_depth;
  gl_Position = clip;
})";

// Anti-aliased by the distance to the line's centre; hidden behind opaque water and floor.
// Output is premultiplied by alpha.
inline constexpr const char* kEdgeFragment = DECANT_OPAQUE_RATIO R"(
in float v_offset;
in float v_view_depth;
uniform vec3 u_edge_colour;
uniform float u_half_width;
out vec4 colour;
void main() {
  if (opaque_ratio(v_view_depth) < 0.9995) discard;
  float alpha = 0.85 * clamp(u_half_width + 0.5 - abs(v_offset), 0.0, 1.0);
  if (alpha <= 0.0) discard;
  colour = vec4(u_edge_colour * alpha, alpha);
})";

#undef DECANT_OPAQUE_RATIO

}  // namespace decant::render::shaders
