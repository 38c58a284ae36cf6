// Engine: the documented limits every number read from a file or flag is checked against
// before any work (README, "Input limits"), and reading a text input file whole without
// ever holding more than its limit.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string_view>
#include <string>
#include <utility>

namespace decant {

namespace limits {

inline constexpr std::size_t kMiB = std::size_t{1} << 20;
// Input files: scenes, experiment configurations and manifests (JSON); CSV tables; PLY
// frames. Each can be raised with the environment variable DECANT_MAX_INPUT_MB.
inline constexpr std::size_t kJsonFileBytes = 16 * kMiB;
inline constexpr std::size_t kCsvFileBytes = 64 * kMiB;
// A PLY frame (binary; its vertex count is checked against its length): ~150 M particles.
inline constexpr std::size_t kFrameFileBytes = 4096 * kMiB;
// Nesting of arrays and objects in a JSON input: nlohmann's dump and copy recurse per
// level, and 70,000 levels overflowed the stack. Real files nest fewer than 10.
inline constexpr int kJsonDepth = 256;
// The step count a snapshot may carry (runs continued from snapshots add up).
inline constexpr std::int64_t kSnapshotSteps = 1'000'000'000'000;
// A container's angle in a snapshot, rad (rotations are not wrapped while running).
inline constexpr double kSnapshotAngle = 100;
// Time steps one command may run, and the last step an actions row may name.
inline constexpr std::int64_t kSteps = 10'000'000;
inline constexpr int kThreads = 256;
// Bootstrap resamples of `study` and `trade-off` (10,000 by default; 10⁸ hung, 2³¹−1 asked
// for 17 GB).
inline constexpr int kBootstrapResamples = 1'000'000;
// Particles a scene may ask for (fluid particles plus the containers' boundary samples);
// a scene raises it with solver.max_particles, up to kParticlesCeiling (ids are 32-bit).
inline constexpr std::int64_t kDefaultParticles = 2'000'000;
inline constexpr std::int64_t kParticlesCeiling = 2'000'000'000;
// Memory of one particle in a running simulation (state, solver scratch, neighbour lists),
// measured with `decant simulate`: peak RSS grows by 633 bytes per particle.
inline constexpr double kBytesPerParticle = 640;

}  // namespace limits

// A file that cannot be read, or that is larger than its limit. The message names the file.
class InputFileError : public std::runtime_error {
 public:
  InputFileError(std::string path, std::string reason)
      : std::runtime_error(path + ": " + reason), path_(std::move(path)), reason_(std::move(reason)) {}
  const std::string& path() const { return path_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string path_, reason_;
};

// The limit for one kind of text input in bytes, raised by DECANT_MAX_INPUT_MB when set to
// a larger whole number of MiB; any other text in it is an InputFileError naming it.
std::size_t input_file_limit(std::size_t default_bytes);

// The whole file, read in chunks; a file (or pipe, or device) holding more than
// `max_bytes` is refused before more than that is held. `what` names the kind of file.
std::string read_input_file(const std::string& path, std::size_t max_bytes, const std::string& what);
// The same, with the limit decided from the file's first `head_bytes` (a header that
// announces the length): `limit(head)` returns the most bytes the whole file may hold, or
// throws to refuse it, before more than the head is read (fewer when the file is shorter).
std::string read_input_file(const std::string& path, std::size_t head_bytes,
                            const std::function<std::size_t(std::string_view head)>& limit, const std::string& what);

// "2.5 GiB", "640 MiB", "12 KiB": a byte count for messages.
std::string format_bytes(double bytes);

}  // namespace decant
