// Render: an animated GIF of a rollout, written frame by frame with giflib: each frame stores
// only the rectangle that changed, with its own 256-colour palette (median cut); the file
// appears only when it is complete.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "render/image.hpp"

namespace decant::render {

// At most 256 colours chosen by median cut over a 15-bit histogram of `image`, and the
// index of the nearest of them for every pixel (row-major).
struct QuantisedImage {
  std::vector<Rgb> palette;
  std::vector<std::uint8_t> indices;
};
QuantisedImage quantise(const Image& image, int max_colours = 256);

class GifWriter {
 public:
  // delay: time each frame is shown, in hundredths of a second. The animation loops.
  GifWriter(std::string path, int width, int height, int delay_centiseconds);
  ~GifWriter();  // a GIF never finished is discarded: nothing is written
  GifWriter(const GifWriter&) = delete;
  GifWriter& operator=(const GifWriter&) = delete;

  // Throws std::invalid_argument when the image size differs from the GIF's.
  void add_frame(const Image& image);
  // Writes the file atomically; throws std::runtime_error naming the path.
  void finish();
  int frames() const { return frames_; }

 private:
  struct Encoder;
  std::string path_;
  int width_, height_, delay_;
  int frames_ = 0;
  Image previous_;  // the last frame added: later frames store only what differs from it
  std::unique_ptr<Encoder> encoder_;
};

}  // namespace decant::render
