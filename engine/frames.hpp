// Engine: rollout frames on disk: binary little-endian PLY point clouds (x y z, velocity,
// id) whose header comments carry the containers' geometry and poses, and measure.csv.
#pragma once

#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "engine/measure.hpp"
#include "engine/model.hpp"

namespace decant {

struct FrameContainer {
  std::string name;
  Vec3 inner_size;
  float wall_thickness = 0;
  Pose pose;
  bool controllable = false;
};

// One frame as read back from a PLY file (the renderer's input).
struct Frame {
  std::int64_t step = 0;
  double time = 0;
  std::vector<float> x, y, z, vx, vy, vz;
  std::vector<std::uint32_t> id;
  std::vector<FrameContainer> containers;
};

// A PLY frame that cannot be read: the message names the file and what is wrong.
class FrameError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Writes atomically (a temporary file renamed into place). Throws std::runtime_error.
void write_ply_frame(const std::string& path, const Model& model, const State& state);
// Reads a frame written by write_ply_frame; any binary little-endian PLY with float x y z
// vertices is accepted. The header is parsed strictly and its vertex count checked against
// the bytes that follow before anything is allocated; positions and velocities must be
// finite. Throws FrameError.
Frame read_ply_frame(const std::string& path);
Frame parse_ply_frame(std::string_view bytes, const std::string& source);

// Writes DIR/frame_<step>.ply every `every` steps (and the initial state), and one row per
// frame to DIR/measure.csv: step,time,x,z,theta,in_<name>...,spilled. The header is
// written atomically and each row appended with one write(2), cut back to the last whole
// row when that write fails (a full disk): an interrupted run leaves a valid CSV, never a
// half row. (Rewriting the table per row would cost a quadratic amount of writing.)
class FrameExporter {
 public:
  FrameExporter(std::string directory, const Model& model, int every);
  ~FrameExporter();
  FrameExporter(const FrameExporter&) = delete;
  FrameExporter& operator=(const FrameExporter&) = delete;
  // Exports if state.step is 0 or a multiple of `every`.
  void maybe_export(const State& state);
  void export_frame(const State& state);
  int frames_written() const { return frames_; }

 private:
  std::string directory_;
  const Model& model_;
  int every_ = 1;
  int frames_ = 0;
  std::string csv_path_;
  int csv_fd_ = -1;
  std::int64_t csv_bytes_ = 0;  // the whole rows written so far
};

std::string frame_file_name(std::int64_t step);

}  // namespace decant
