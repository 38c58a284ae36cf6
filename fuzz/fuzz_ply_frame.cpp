// Fuzz target: the PLY frame reader (parse_ply_frame), as `decant render --frames` uses it.
#include <cmath>

#include "engine/frames.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace decant;
  Frame frame;
  try {
    frame = parse_ply_frame(fuzz::bytes(data, size), "fuzz.ply");
  } catch (const FrameError&) {
    return 0;
  }
  const std::size_t n = frame.x.size();
  FUZZ_CHECK(frame.y.size() == n && frame.z.size() == n && frame.vx.size() == n && frame.id.size() == n);
  FUZZ_CHECK(n * 12 <= size);  // never more particles than the bytes could hold
  for (std::size_t i = 0; i < n; ++i) FUZZ_CHECK(std::isfinite(frame.x[i]) && std::isfinite(frame.vz[i]));
  for (const FrameContainer& c : frame.containers) FUZZ_CHECK(c.inner_size.x > 0 && std::isfinite(c.pose.theta));
  return 0;
}
