#include "render/renderer.hpp"

// libOSMesa exports the whole core API, so the prototypes are linked directly.
#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/glcorearb.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <initializer_list>
#include <string>
#include <vector>

#include <tbb/blocked_range.h>

#include "common/fork_join.hpp"
#include "render/container_mesh.hpp"
#include "render/shaders.hpp"
#include "render/visible_particles.hpp"

#if defined(__SANITIZE_ADDRESS__)
// Mesa's OSMesa never frees a few objects of its own (the screen, a framebuffer per context):
// every program that renders would fail LeakSanitizer's exit check in sanitizer builds.
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }
#endif

namespace decant::render {
namespace {

// `parts` are concatenated, as glShaderSource does.
GLuint compile(GLenum kind, std::initializer_list<const char*> parts, const char* name) {
  const GLuint shader = glCreateShader(kind);
  glShaderSource(shader, static_cast<GLsizei>(parts.size()), parts.begin(), nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    glGetShaderInfoLog(shader, sizeof log, nullptr, log);
    glDeleteShader(shader);
    throw RenderError(std::string("OpenGL: cannot compile the ") + name + " shader: " + log);
  }
  return shader;
}

GLuint link(const char* vertex, std::initializer_list<const char*> fragment, const char* name) {
  const GLuint vs = compile(GL_VERTEX_SHADER, {vertex}, name), fs = compile(GL_FRAGMENT_SHADER, fragment, name);
  const GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    glGetProgramInfoLog(program, sizeof log, nullptr, log);
    glDeleteProgram(program);
    throw RenderError(std::string("OpenGL: cannot link the ") + name + " program: " + log);
  }
  return program;
}

// Uniform setters by name; each makes its program current (OpenGL 3.3 sets uniforms of the
// current program only). A handful per frame: the lookups do not matter.
GLint location(GLuint program, const char* name) {
  glUseProgram(program);
  return glGetUniformLocation(program, name);
}
void set(GLuint program, const char* name, const Colour& c) { glUniform3f(location(program, name), c[0], c[1], c[2]); }
void set(GLuint program, const char* name, const Vec3& v) { glUniform3f(location(program, name), v.x, v.y, v.z); }
void set(GLuint program, const char* name, float v) { glUniform1f(location(program, name), v); }
void set(GLuint program, const char* name, int v) { glUniform1i(location(program, name), v); }
void set(GLuint program, const char* name, const Mat4& m) {
  glUniformMatrix4fv(location(program, name), 1, GL_FALSE, m.m.data());
}

GLuint make_texture(GLenum internal_format, GLenum format, GLenum type, int width, int height) {
  GLuint t = 0;
  glGenTextures(1, &t);
  glBindTexture(GL_TEXTURE_2D, t);
  glTexImage2D(GL_TEXTURE_2D, 0, static_cast<GLint>(internal_format), width, height, 0, format, type, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  return t;
}

template <class T>
void upload(GLuint buffer, const std::vector<T>& data) {
  glBindBuffer(GL_ARRAY_BUFFER, buffer);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(T)), data.data(), GL_STREAM_DRAW);
}

// A vertex array reading one buffer, left bound for attribute() calls.
void make_vertex_array(GLuint& vao, GLuint& buffer) {
  glGenVertexArrays(1, &vao);
  glGenBuffers(1, &buffer);
  glBindVertexArray(vao);
  glBindBuffer(GL_ARRAY_BUFFER, buffer);
}

void attribute(GLuint location, int components, std::size_t stride, std::size_t offset) {
  glEnableVertexAttribArray(location);
  glVertexAttribPointer(location, components, GL_FLOAT, GL_FALSE, static_cast<GLsizei>(stride),
                        reinterpret_cast<const void*>(offset));
}

// Light from the upper left, in front of the camera (view space: x right, y up, z to the eye).
const Vec3 kLight = Vec3{-0.35f, 0.6f, 0.72f} / length(Vec3{-0.35f, 0.6f, 0.72f});

struct EdgeVertex {
  std::array<float, 4> clip;
  float offset_pixels;
  float view_depth;
};

// Each edge as a screen-aligned quad `half_width` (+1 px of fringe) either side of the line,
// capped square (half_width past its ends) so that edges meet cleanly at corners.
std::vector<EdgeVertex> edge_quads(const std::vector<std::array<Vec3, 2>>& edges, const Mat4& clip_of,
                                   const Camera& camera, int width, int height, float half_width) {
  std::vector<EdgeVertex> out;
  const Vec3 f = camera.forward();
  const float reach = half_width + 1, min_w = camera.orthographic ? 0.0f : camera.near_plane;
  for (const auto& edge : edges) {
    std::array<float, 4> c[2] = {clip_of.transform(edge[0]), clip_of.transform(edge[1])};
    float depth[2] = {dot(edge[0] - camera.eye, f), dot(edge[1] - camera.eye, f)};
    if (!camera.orthographic) {  // cut the part behind the near plane
      if (c[0][3] < min_w && c[1][3] < min_w) continue;
      for (int k = 0; k < 2; ++k)
        if (c[k][3] < min_w) {
          const float s = (min_w - c[k][3]) / (c[1 - k][3] - c[k][3]);
          for (int m = 0; m < 4; ++m) c[k][m] += s * (c[1 - k][m] - c[k][m]);
          depth[k] += s * (depth[1 - k] - depth[k]);
        }
    }
    float sx[2], sy[2];
    for (int k = 0; k < 2; ++k) {
      sx[k] = (c[k][0] / c[k][3] + 1) * 0.5f * width;
      sy[k] = (c[k][1] / c[k][3] + 1) * 0.5f * height;
    }
    const float dx = sx[1] - sx[0], dy = sy[1] - sy[0], len = std::sqrt(dx * dx + dy * dy);
    if (len < 1e-3f) continue;  // seen end-on
    const float ux = dx / len, uy = dy / len, nx = -uy, ny = ux;
    EdgeVertex corner[4];
    for (int k = 0; k < 2; ++k)
      for (int side = 0; side < 2; ++side) {
        const float sign = side ? 1.0f : -1.0f, along = k ? half_width : -half_width;
        const float px = sx[k] + ux * along + nx * sign * reach, py = sy[k] + uy * along + ny * sign * reach;
        const float w = c[k][3];
        corner[k * 2 + side] = {{(px / width * 2 - 1) * w, (py / height * 2 - 1) * w, c[k][2], w}, sign * reach,
                                depth[k]};
      }
    for (int k : {0, 1, 3, 0, 3, 2}) out.push_back(corner[k]);
  }
  return out;
}

}  // namespace

struct Renderer::Gl {
  OSMesaContext context = nullptr;
  std::array<std::uint8_t, 4> unused_buffer{};  // OSMesa needs a buffer; we draw into framebuffers
  // The opaque pass draws into colour + depth; glass and edges into the same colour while
  // they sample the depth texture (so it is never attached while read).
  GLuint opaque_fbo = 0, glass_fbo = 0, colour_texture = 0, depth_texture = 0;
  GLuint floor_program = 0, particle_program = 0;
  std::array<GLuint, 2> glass_programs{}, edge_programs{};  // perspective, orthographic
  GLuint floor_vao = 0, particle_vao = 0, glass_vao = 0, edge_vao = 0;
  GLuint floor_buffer = 0, particle_buffer = 0, glass_buffer = 0, edge_buffer = 0;
  float max_point_size = 1;
  std::vector<std::uint8_t> readback;
  std::vector<float> particles;  // x, y, z, speed of the particles drawn, nearest first
  ParticleCuller culler;

  void make_current() {
    if (!OSMesaMakeCurrent(context, unused_buffer.data(), GL_UNSIGNED_BYTE, 1, 1))
      throw RenderError("OSMesa: cannot make the OpenGL context current");
  }

  // The floor covers the simulation domain.
  void draw_floor(const RenderView& view, const Mat4& view_projection, const Style& style) {
    const Box& b = view.bounds;
    const float z = view.floor_z();
    const std::vector<float> corners = {b.min.x, b.min.y, z, b.max.x, b.min.y, z, b.max.x, b.max.y, z,
                                        b.min.x, b.min.y, z, b.max.x, b.max.y, z, b.min.x, b.max.y, z};
    set(floor_program, "u_view_projection", view_projection);
    set(floor_program, "u_colour", style.floor);
    glBindVertexArray(floor_vao);
    upload(floor_buffer, corners);
    glDrawArrays(GL_TRIANGLES, 0, 6);
  }

  // The particles that can be seen, nearest first, as sphere impostors in one draw call.
  void draw_water(const RenderView& view, const Camera& camera, const Mat4& view_projection, const Style& style,
                  int width, int height) {
    const std::vector<std::uint32_t>& drawn =
        culler.front_to_back(view, camera, {width, height, max_point_size}, style.cull_hidden_particles);
    if (drawn.empty()) return;
    const bool with_speed = style.colour_by_speed && view.vx.size() == view.size() && view.vy.size() == view.size() &&
                            view.vz.size() == view.size();
    particles.resize(drawn.size() * 4);
    for (std::size_t k = 0; k < drawn.size(); ++k) {
      const std::uint32_t i = drawn[k];
      float* p = &particles[k * 4];
      p[0] = view.x[i];
      p[1] = view.y[i];
      p[2] = view.z[i];
      p[3] = with_speed ? std::sqrt(view.vx[i] * view.vx[i] + view.vy[i] * view.vy[i] + view.vz[i] * view.vz[i]) : 0;
    }
    set(particle_program, "u_view_projection", view_projection);
    set(particle_program, "u_point_scale", sprite_point_scale(view, camera, height));
    set(particle_program, "u_slow", style.water);
    set(particle_program, "u_fast", style.fast_water);
    set(particle_program, "u_inverse_speed_scale", with_speed ? 1 / style.speed_for_full_colour : 0.0f);
    set(particle_program, "u_light", kLight);
    set(particle_program, "u_half_vector", (kLight + Vec3{0, 0, 1}) / length(kLight + Vec3{0, 0, 1}));
    glBindVertexArray(particle_vao);
    upload(particle_buffer, particles);
    glDrawArrays(GL_POINTS, 0, static_cast<GLsizei>(drawn.size()));
  }

  // Farthest container first, each one's glass then its edges, blended over what is behind.
  void draw_containers(const RenderView& view, const Camera& camera, const Mat4& view_matrix,
                       const Mat4& view_projection, const Style& style, int width, int height) {
    glBindFramebuffer(GL_FRAMEBUFFER, glass_fbo);
    glDisable(GL_DEPTH_TEST);
    glDepthMask(GL_FALSE);
    glEnable(GL_BLEND);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, depth_texture);
    const GLuint glass_program = glass_programs[camera.orthographic], edge_program = edge_programs[camera.orthographic];
    for (GLuint program : {glass_program, edge_program}) {
      set(program, "u_opaque_depth", 0);
      set(program, "u_near", camera.near_plane);
      set(program, "u_far", camera.far_plane);
    }
    set(glass_program, "u_view", view_matrix);
    set(glass_program, "u_view_projection", view_projection);
    set(glass_program, "u_absorption", style.glass_absorption);
    set(glass_program, "u_light", kLight);
    set(edge_program, "u_edge_colour", style.edge);
    set(edge_program, "u_half_width", 0.5f * style.edge_pixels);

    std::vector<std::pair<float, const ContainerView*>> by_distance;
    for (const ContainerView& c : view.containers) {
      const Box box = container_world_box(c);
      by_distance.push_back({length((box.min + box.max) * 0.5f - camera.eye), &c});
    }
    std::stable_sort(by_distance.begin(), by_distance.end(),
                     [](const auto& a, const auto& b) { return a.first > b.first; });
    for (const auto& [distance, c] : by_distance) {
      const Vec3 eye = c->pose.to_local(camera.eye);
      // Perspective rays all start at the eye: the boxes' corners relative to it are the same
      // for every fragment.
      const Vec3 origin = camera.orthographic ? Vec3{} : eye;
      const Box outer = c->shape.outer_box(), cavity = c->shape.cavity();
      set(glass_program, "u_eye_local", eye);
      set(glass_program, "u_forward_local", c->pose.rotate_to_local(camera.forward()));
      set(glass_program, "u_outer_min", outer.min - origin);
      set(glass_program, "u_outer_max", outer.max - origin);
      set(glass_program, "u_cavity_min", cavity.min - origin);
      set(glass_program, "u_cavity_max", cavity.max - origin);
      set(glass_program, "u_cavity_top", cavity.max.z);
      glUniform2f(glGetUniformLocation(glass_program, "u_cavity_half"), cavity.max.x, cavity.max.y);
      set(glass_program, "u_glass", style.glass[static_cast<int>(c->role)]);
      const std::vector<GlassVertex> box = outer_box_triangles(*c);
      glBindVertexArray(glass_vao);
      upload(glass_buffer, box);
      glEnable(GL_CULL_FACE);  // the front faces: one fragment per pixel
      glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(box.size()));
      glDisable(GL_CULL_FACE);

      const std::vector<EdgeVertex> edges =
          edge_quads(container_edges(*c), view_projection, camera, width, height, 0.5f * style.edge_pixels);
      glUseProgram(edge_program);
      glBindVertexArray(edge_vao);
      upload(edge_buffer, edges);
      glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(edges.size()));
    }
  }
};

Renderer::Renderer(int width, int height) : width_(width), height_(height), gl_(std::make_unique<Gl>()) {
  if (width < 1 || height < 1)
    throw RenderError("cannot render " + std::to_string(width) + "x" + std::to_string(height) + " images");
  const int attributes[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0, OSMESA_STENCIL_BITS, 0,
                            OSMESA_PROFILE, OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 3,
                            OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
  Gl& g = *gl_;
  g.context = OSMesaCreateContextAttribs(attributes, nullptr);
  if (!g.context)
    throw RenderError("OSMesa cannot create an OpenGL 3.3 core context (Mesa's llvmpipe is needed; "
                      "MESA_GL_VERSION_OVERRIDE below 3.3 also prevents it)");
  try {
    g.make_current();
    GLint max_texture = 0, max_renderbuffer = 0;
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_texture);
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_renderbuffer);
    const int max_size = std::min(max_texture, max_renderbuffer);
    if (width > max_size || height > max_size)
      throw RenderError("OSMesa cannot render " + std::to_string(width) + "x" + std::to_string(height) +
                        " images: at most " + std::to_string(max_size) + " pixels on a side");
    GLfloat point_sizes[2] = {1, 1};
    glGetFloatv(GL_POINT_SIZE_RANGE, point_sizes);
    g.max_point_size = point_sizes[1];

    g.colour_texture = make_texture(GL_RGBA8, GL_RGBA, GL_UNSIGNED_BYTE, width, height);
    g.depth_texture = make_texture(GL_DEPTH_COMPONENT24, GL_DEPTH_COMPONENT, GL_UNSIGNED_INT, width, height);
    glGenFramebuffers(1, &g.opaque_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, g.opaque_fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, g.colour_texture, 0);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, g.depth_texture, 0);
    const bool opaque_complete = glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
    glGenFramebuffers(1, &g.glass_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, g.glass_fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, g.colour_texture, 0);
    if (!opaque_complete || glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw RenderError("OpenGL: cannot set up the off-screen framebuffers");

    g.floor_program = link(shaders::kFloorVertex, {shaders::kFloorFragment}, "floor");
    g.particle_program = link(shaders::kParticleVertex, {shaders::kParticleFragment}, "particle");
    for (int lens : {0, 1}) {
      const char* defines = shaders::kProjectionDefines[lens];
      g.glass_programs[lens] = link(shaders::kGlassVertex, {shaders::kVersion, defines, shaders::kGlassFragment}, "glass");
      g.edge_programs[lens] = link(shaders::kEdgeVertex, {shaders::kVersion, defines, shaders::kEdgeFragment}, "edge");
    }

    make_vertex_array(g.floor_vao, g.floor_buffer);
    attribute(0, 3, 3 * sizeof(float), 0);
    make_vertex_array(g.particle_vao, g.particle_buffer);
    attribute(0, 4, 4 * sizeof(float), 0);
    make_vertex_array(g.glass_vao, g.glass_buffer);
    attribute(0, 3, sizeof(GlassVertex), offsetof(GlassVertex, world));
    attribute(1, 3, sizeof(GlassVertex), offsetof(GlassVertex, local));
    attribute(2, 3, sizeof(GlassVertex), offsetof(GlassVertex, normal));
    make_vertex_array(g.edge_vao, g.edge_buffer);
    attribute(0, 4, sizeof(EdgeVertex), offsetof(EdgeVertex, clip));
    attribute(1, 1, sizeof(EdgeVertex), offsetof(EdgeVertex, offset_pixels));
    attribute(2, 1, sizeof(EdgeVertex), offsetof(EdgeVertex, view_depth));
    glBindVertexArray(0);
    glEnable(GL_PROGRAM_POINT_SIZE);
    glCullFace(GL_BACK);
    glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);  // glass and edges give premultiplied colour
    g.readback.resize(static_cast<std::size_t>(width) * height * 4);
    if (const GLenum error = glGetError(); error != GL_NO_ERROR)
      throw RenderError("OpenGL error " + std::to_string(error) + " while setting up the renderer");
  } catch (...) {
    OSMesaDestroyContext(g.context);
    throw;
  }
}

Renderer::~Renderer() {
  OSMesaDestroyContext(gl_->context);  // frees every object of the context
}

Image Renderer::render(const RenderView& view, const Camera& camera, const Style& style) {
  Gl& g = *gl_;
  g.make_current();
  const Mat4 view_matrix = camera.view_matrix();
  const Mat4 view_projection = camera.projection_matrix(static_cast<float>(width_) / height_) * view_matrix;

  glViewport(0, 0, width_, height_);
  glBindFramebuffer(GL_FRAMEBUFFER, g.opaque_fbo);
  glClearColor(style.background[0], style.background[1], style.background[2], 1);
  glClearDepth(1);
  glDepthMask(GL_TRUE);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
  // Water first: the depth test then skips the floor's fragments behind it.
  g.draw_water(view, camera, view_projection, style, width_, height_);
  g.draw_floor(view, view_projection, style);
  if (!view.containers.empty()) g.draw_containers(view, camera, view_matrix, view_projection, style, width_, height_);

  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, g.readback.data());
  glBindVertexArray(0);
  if (const GLenum error = glGetError(); error != GL_NO_ERROR)
    throw RenderError("OpenGL error " + std::to_string(error) + " while rendering");

  // OpenGL's rows run bottom to top. Each pixel is copied as 4 bytes, the 4th overwritten by
  // the next pixel (the last one of a row is copied as 3). Bands of rows in parallel: on one
  // thread the copy takes about 0.2 ms of a 720x720 frame.
  Image image(width_, height_);
  fork_join::for_range(tbb::blocked_range<int>(0, height_, 64), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y < rows.end(); ++y) {
      const std::uint8_t* src = &g.readback[static_cast<std::size_t>(height_ - 1 - y) * width_ * 4];
      std::uint8_t* dst = &image.rgb[static_cast<std::size_t>(y) * width_ * 3];
      for (int x = 0; x + 1 < width_; ++x) std::memcpy(dst + 3 * x, src + 4 * x, 4);
      std::memcpy(dst + 3 * (width_ - 1), src + 4 * (width_ - 1), 3);
    }
  });
  return image;
}

}  // namespace decant::render
