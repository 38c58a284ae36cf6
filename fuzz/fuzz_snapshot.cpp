// Fuzz target: the snapshot decoder (decode_snapshot), as `simulate --from-state` and
// `run-skill --from-state` use it, for a tiny scene; an accepted state is stepped once.
// The input's fingerprint and checksum are made consistent first, so that mutations reach
// the size and value checks instead of failing the checksum every time.
#include <cmath>
#include <cstring>
#include <string>

#include "common/fnv1a.hpp"
#include "engine/simulation.hpp"
#include "engine/snapshot.hpp"
#include "fuzz/fuzz_support.hpp"
#include "fuzz/tiny_scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace decant;
  static Simulation sim(fuzz::tiny_scene(), 1);
  static const State initial = sim.state();
  std::string file(fuzz::bytes(data, size));
  if (file.size() >= 64) {  // header (56) and checksum (8); little-endian hosts only
    const std::uint64_t fingerprint = scene_fingerprint(sim.model().scene());
    std::memcpy(file.data() + 16, &fingerprint, 8);
    const std::uint64_t checksum = fnv1a64(std::string_view(file).substr(0, file.size() - 8));
    std::memcpy(file.data() + file.size() - 8, &checksum, 8);
  }
  State state;
  try {
    state = decode_snapshot(sim.model(), file, "fuzz.snapshot");
  } catch (const SnapshotError&) {
    return 0;
  }
  const std::size_t n = state.size();
  FUZZ_CHECK(state.y.size() == n && state.vz.size() == n && state.id.size() == n);
  FUZZ_CHECK(n * 28 + 64 <= size);
  FUZZ_CHECK(state.container_poses.size() == sim.model().containers().size());
  sim.set_state(state);
  sim.step({});
  for (std::size_t i = 0; i < n; ++i) FUZZ_CHECK(std::isfinite(sim.state().x[i]) && std::isfinite(sim.state().vz[i]));
  sim.set_state(initial);
  return 0;
}
