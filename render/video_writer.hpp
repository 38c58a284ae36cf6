// Render: a video of a rollout, written frame by frame with FFmpeg's libraries (libavformat,
// libavcodec, libswscale): MP4 with H.264 (libx264) or WebM with VP9 (libvpx), 4:2:0 YUV,
// chosen by the file's extension. Encoded in memory; the file appears only when complete.
#pragma once

#include <memory>
#include <string>

#include "render/image.hpp"

namespace decant::render {

enum class VideoFormat { Mp4, WebM };

// The format a path's extension asks for (.mp4, .webm, case-insensitive); throws
// std::invalid_argument naming the path otherwise.
VideoFormat video_format_of(const std::string& path);
// Empty when a video of this size can be written, else why not (4:2:0 needs even sides).
std::string video_size_problem(int width, int height);

class VideoWriter {
 public:
  // fps: frames per second (> 0, at most 1000), kept as a fraction close to it. Throws
  // std::invalid_argument for a bad extension, size or rate (naming the path), and
  // std::runtime_error when the encoder cannot be set up.
  VideoWriter(std::string path, int width, int height, double fps);
  ~VideoWriter();  // a video never finished is discarded: nothing is written
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // Throws std::invalid_argument when the image size differs from the video's.
  void add_frame(const Image& image);
  // Flushes the encoder and writes the file atomically; throws std::runtime_error naming
  // the path (also when no frame was added).
  void finish();
  int frames() const { return frames_; }

 private:
  struct Encoder;
  std::string path_;
  int width_, height_;
  int frames_ = 0;
  std::unique_ptr<Encoder> encoder_;
};

}  // namespace decant::render
