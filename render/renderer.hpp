// Render: the off-screen renderer, OpenGL 3.3 core on OSMesa (llvmpipe: no GPU, no display)
// for the floor, then, on the CPU over what OpenGL drew, the water as shaded sphere impostors
// (render/water_sprites.hpp) and the containers as tinted glass (render/glass.hpp).
#pragma once

#include <memory>
#include <stdexcept>

#include "render/camera.hpp"
#include "render/image.hpp"
#include "render/render_view.hpp"
#include "render/style.hpp"

namespace decant::render {

// OSMesa could not create or use an OpenGL 3.3 core context (the CLI exits 1).
class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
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
