// Render tests: the MP4 and WebM writer, read back with FFmpeg's demuxers and decoders — the
// frame count, the size, the duration, the frames in their order and close to what was
// given — and what it refuses.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "render/video_writer.hpp"
#include "tests/engine/test_support.hpp"
#include "tests/render/video_reader.hpp"

namespace decant::render {
namespace {

using decant::testing::temporary_directory;
using test::decode_video;
using test::DecodedVideo;

// Frame k: a dark grey background with a coloured square whose position and colour tell k.
Image test_frame(int k, int width, int height) {
  Image image(width, height, {40, 40, 40});
  const Rgb colour{static_cast<std::uint8_t>(200 - 10 * k), 60, static_cast<std::uint8_t>(40 + 12 * k)};
  for (int y = 8; y < 24; ++y)
    for (int x = 2 * k; x < 2 * k + 16; ++x) image.set(x, y, colour);
  return image;
}

double mean_difference(const Image& a, const Image& b) {
  double sum = 0;
  for (std::size_t k = 0; k < a.rgb.size(); ++k) sum += std::abs(int(a.rgb[k]) - int(b.rgb[k]));
  return sum / static_cast<double>(a.rgb.size());
}

void check_round_trip(const std::string& name, const std::string& expected_codec) {
  const auto dir = temporary_directory("video-" + name);
  const std::string path = (dir / name).string();
  constexpr int kFrames = 12, kWidth = 64, kHeight = 48;
  {
    VideoWriter video(path, kWidth, kHeight, 20);
    for (int k = 0; k < kFrames; ++k) video.add_frame(test_frame(k, kWidth, kHeight));
    EXPECT_EQ(video.frames(), kFrames);
    EXPECT_FALSE(std::filesystem::exists(path));  // nothing until finished
    video.finish();
  }
  const DecodedVideo decoded = decode_video(path);
  EXPECT_EQ(decoded.codec, expected_codec);
  EXPECT_EQ(decoded.width, kWidth);
  EXPECT_EQ(decoded.height, kHeight);
  EXPECT_NEAR(decoded.duration, kFrames / 20.0, 0.011);  // 12 frames at 20 per second
  ASSERT_EQ(decoded.frames.size(), static_cast<std::size_t>(kFrames));
  for (int k = 0; k < kFrames; ++k) {
    // Each frame is closest to the one given at its place, and close to it (lossy, 4:2:0).
    const Image& got = decoded.frames[static_cast<std::size_t>(k)];
    const double own = mean_difference(got, test_frame(k, kWidth, kHeight));
    EXPECT_LT(own, 4.0) << name << " frame " << k;
    for (int other : {k - 2, k + 2}) {
      if (other < 0 || other >= kFrames) continue;
      EXPECT_LT(own, mean_difference(got, test_frame(other, kWidth, kHeight))) << name << " frame " << k;
    }
  }
  std::filesystem::remove_all(dir);
}

TEST(VideoWriter, Mp4ReadsBackWithItsFramesSizeAndDuration) { check_round_trip("rollout.mp4", "h264"); }

TEST(VideoWriter, WebMReadsBackWithItsFramesSizeAndDuration) { check_round_trip("rollout.webm", "vp9"); }

TEST(VideoWriter, RefusesWhatItCannotWrite) {
  const auto dir = temporary_directory("video-bad");
  const std::string path = (dir / "v.mp4").string();
  EXPECT_THROW(VideoWriter((dir / "v.gif").string(), 64, 48, 20), std::invalid_argument);
  EXPECT_THROW(VideoWriter((dir / "v").string(), 64, 48, 20), std::invalid_argument);
  EXPECT_THROW(VideoWriter(path, 65, 48, 20), std::invalid_argument);  // 4:2:0 needs even sides
  EXPECT_THROW(VideoWriter(path, 64, 8, 20), std::invalid_argument);
  EXPECT_THROW(VideoWriter(path, 64, 48, 0), std::invalid_argument);
  EXPECT_THROW(VideoWriter(path, 64, 48, std::nan("")), std::invalid_argument);
  EXPECT_EQ(video_format_of("A.MP4"), VideoFormat::Mp4);
  EXPECT_EQ(video_format_of("a.webm"), VideoFormat::WebM);
  EXPECT_NE(video_size_problem(721, 720).find("even"), std::string::npos);
  {
    VideoWriter video(path, 64, 48, 20);
    EXPECT_THROW(video.add_frame(Image(32, 48)), std::invalid_argument);
    EXPECT_THROW(video.finish(), std::runtime_error);  // no frame
  }
  {
    VideoWriter abandoned(path, 64, 48, 20);
    abandoned.add_frame(test_frame(0, 64, 48));
  }  // never finished: no file
  EXPECT_FALSE(std::filesystem::exists(path));
  {
    VideoWriter video((dir / "missing" / "v.mp4").string(), 64, 48, 20);
    video.add_frame(test_frame(0, 64, 48));
    try {
      video.finish();
      ADD_FAILURE() << "a missing folder was written to";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("missing/v.mp4"), std::string::npos) << e.what();
    }
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace decant::render
