// Engine: exact snapshots of a State — every bit a run needs to continue as if it had never
// stopped — as bytes or a file, tied to the scene they were taken in by a fingerprint.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include "engine/model.hpp"

namespace decant {

// A snapshot that cannot be used: unreadable, truncated, corrupted, of another format
// version or of another scene. The message names the source (file) and the field.
class SnapshotError : public std::invalid_argument {
 public:
  SnapshotError(const std::string& source, const std::string& field, const std::string& message);
};

// A 64-bit hash of everything in the scene that the dynamics depend on: its JSON with the
// thread count (results do not depend on it), the camera and the file name left out.
std::uint64_t scene_fingerprint(const SceneDef& scene);

// Layout, little-endian:
//   0  char[8] magic "DECANTSS"      24  u64 particles N        40  i64 step
//   8  u32 format version            32  u64 containers C       48  f64 time
//  12  u32 0 (reserved)              56  f32 x[N] y[N] z[N] vx[N] vy[N] vz[N], u32 id[N],
//  16  u64 scene fingerprint             f32 pose[C][4] (x, y, z, theta)
//  end: u64 FNV-1a checksum of all bytes before it
// Particles stay in the engine's memory order (the solver's sort starts from it). The
// solver keeps nothing between steps that changes results (its workspace is scratch), so
// the State is all a run needs: tests/engine/snapshot_test.cpp continues one bitwise.
inline constexpr char kSnapshotMagic[8] = {'D', 'E', 'C', 'A', 'N', 'T', 'S', 'S'};
inline constexpr std::uint32_t kSnapshotVersion = 1;

std::string encode_snapshot(const Model& model, const State& state);
// Checks magic, version, the scene fingerprint, the sizes against the length and the
// scene's solver.max_particles (before allocating anything), the checksum, ids 0..N-1 each
// once, and every value against what a step can produce (README, "Input limits"):
// positions and container positions inside the world bounds, speeds at most the bounds'
// diagonal per time step, angles within +-100 rad, 0 <= step <= 10^12, time finite.
State decode_snapshot(const Model& model, std::string_view bytes, const std::string& source = "<memory>");

// Written atomically. Throws std::runtime_error naming the path when it cannot be written.
void save_snapshot(const std::string& path, const Model& model, const State& state);
// Throws SnapshotError naming the path, or InputFileError for a file that cannot be read
// or is longer than a snapshot of solver.max_particles particles can be.
State load_snapshot(const std::string& path, const Model& model);

}  // namespace decant
