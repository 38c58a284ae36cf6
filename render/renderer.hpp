// Render: the off-screen OpenGL 3.3 core renderer on OSMesa (llvmpipe: no GPU, no display):
// a floor, water as shaded sphere impostors in one draw call, containers as tinted glass.
#pragma once

#include <array>
#include <memory>
#include <stdexcept>

#include "render/camera.hpp"
#include "render/image.hpp"
#include "render/render_view.hpp"

namespace decant::render {

// OSMesa could not create or use an OpenGL 3.3 core context (the CLI exits 1).
class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

using Colour = std::array<float, 3>;  // linear 0..1

struct Style {
  Colour background{0.93f, 0.94f, 0.96f};
  Colour floor{0.80f, 0.78f, 0.74f};
  Colour water{0.12f, 0.40f, 0.88f};
  Colour fast_water{0.80f, 0.93f, 1.0f};  // colour at speed_for_full_colour when colouring by speed
  bool colour_by_speed = false;
  float speed_for_full_colour = 1.5f;     // m/s
  // Skip particles wholly hidden behind nearer ones (render/visible_particles.hpp): the image
  // is the same, only faster.
  bool cull_hidden_particles = true;
  // Glass tints by ContainerRole: pourer amber, target green, others grey.
  std::array<Colour, 3> glass{{{0.95f, 0.55f, 0.10f}, {0.15f, 0.65f, 0.30f}, {0.55f, 0.55f, 0.55f}}};
  float glass_absorption = 6;  // 1/m: a 2 cm wall covers 11%, a 30 cm wall seen edge-on 77%
  Colour edge{0.12f, 0.12f, 0.14f};
  float edge_pixels = 1.5f;    // width of the drawn container edges
};

// One OSMesa context with its framebuffers and programs, for images of a fixed size. Not
// thread-safe: use one Renderer per thread. Same inputs give bitwise the same image.
class Renderer {
 public:
  // Throws RenderError if OSMesa cannot create an OpenGL 3.3 core context of this size.
  Renderer(int width, int height);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }
  // Reads the view only; throws RenderError if OpenGL reports an error.
  Image render(const RenderView& view, const Camera& camera, const Style& style = {});

 private:
  struct Gl;
  int width_, height_;
  std::unique_ptr<Gl> gl_;
};

}  // namespace decant::render
