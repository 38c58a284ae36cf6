// The plotting canvas: what a figure shows is where the layout says it is — a bar's
// colour inside its extent and not above its value, an error bar's black span ending at
// its interval, a line through its points, a scatter point in its value's colour — and
// the PNG decodes to the same pixels at the figure's size.
#include <gtest/gtest.h>

#include <png.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "planners/figure.hpp"
#include "planners/plot.hpp"
#include "tests/engine/test_support.hpp"

namespace decant::planning::plot {
namespace {

// Decodes a PNG held in memory into an Image (RGB, 8 bits).
Image decode_png(const std::string& bytes) {
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  EXPECT_NE(png_image_begin_read_from_memory(&image, bytes.data(), bytes.size()), 0) << image.message;
  image.format = PNG_FORMAT_RGB;
  std::vector<std::uint8_t> rgb(PNG_IMAGE_SIZE(image));
  EXPECT_NE(png_image_finish_read(&image, nullptr, rgb.data(), 0, nullptr), 0) << image.message;
  Image out(static_cast<int>(image.width), static_cast<int>(image.height));
  for (int y = 0; y < out.height(); ++y)
    for (int x = 0; x < out.width(); ++x) {
      const std::uint8_t* p = &rgb[(static_cast<std::size_t>(y) * out.width() + x) * 3];
      out.fill(x, y, x + 1, y + 1, {p[0], p[1], p[2]});
    }
  return out;
}

Figure bar_figure() {
  Figure figure(500, 360, "Bars");
  Panel& p = figure.add_panel("Rates");
  p.x.categories = {"A", "B"};
  p.y.min = 0;
  p.y.max = 100;
  p.bars.push_back({"first", colour(0), {50, 80}, {40, kAuto}, {60, kAuto}, "%.0f"});
  p.bars.push_back({"second", colour(1), {20, 30}, {}, {}, ""});
  return figure;
}

TEST(Plot, ABarFillsItsExtentUpToItsValueAndItsErrorBarSpansTheInterval) {
  const Figure figure = bar_figure();
  const Frame f = figure.frames().at(0);
  const Image img = figure.render();
  const auto [x0, x1] = f.bar(0, 0);
  ASSERT_LT(x0 + 10, x1);
  const int centre = (x0 + x1) / 2;
  // Inside the bar, beside the error bar: the series colour below 50, background above.
  EXPECT_EQ(img.pixel(x0 + 2, f.y_pixel(25)), colour(0));
  EXPECT_EQ(img.pixel(x0 + 2, f.y_pixel(49)), colour(0));
  EXPECT_EQ(img.pixel(x0 + 2, f.y_pixel(53)), kWhite);
  // The error bar: black from 40 to 60 at the bar's centre, nothing black above 60.
  EXPECT_EQ(img.pixel(centre, f.y_pixel(45)), kBlack);
  EXPECT_EQ(img.pixel(centre, f.y_pixel(58)), kBlack);
  EXPECT_NE(img.pixel(centre, f.y_pixel(63)), kBlack);
  // The second category's first bar has no error bar: its centre stays in the bar colour.
  const auto [b0, b1] = f.bar(1, 0);
  EXPECT_EQ(img.pixel((b0 + b1) / 2, f.y_pixel(70)), colour(0));
  EXPECT_EQ(img.pixel((b0 + b1) / 2, f.y_pixel(85)), kWhite);
  // The second series stands right of the first, lower.
  const auto [s0, s1] = f.bar(0, 1);
  EXPECT_GE(s0, x1);
  EXPECT_EQ(img.pixel((s0 + s1) / 2, f.y_pixel(10)), colour(1));
  EXPECT_EQ(img.pixel((s0 + s1) / 2, f.y_pixel(25)), kWhite);
  // Everything lies inside the image.
  EXPECT_GE(f.left, 0);
  EXPECT_LE(f.right, img.width());
  EXPECT_GE(f.top, 0);
  EXPECT_LE(f.bottom, img.height());
}

TEST(Plot, ThePngHasTheFiguresSizeAndPixels) {
  const Figure figure = bar_figure();
  const Image img = figure.render();
  const std::string bytes = img.png();
  ASSERT_GT(bytes.size(), 8u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  const Image back = decode_png(bytes);
  ASSERT_EQ(back.width(), 500);
  ASSERT_EQ(back.height(), 360);
  for (int y = 0; y < img.height(); y += 7)
    for (int x = 0; x < img.width(); x += 5) ASSERT_EQ(back.pixel(x, y), img.pixel(x, y)) << x << "," << y;

  const auto dir = testing::temporary_directory("plot");
  figure.write_png((dir / "bars.png").string());
  std::ifstream in(dir / "bars.png", std::ios::binary);
  std::stringstream file;
  file << in.rdbuf();
  EXPECT_EQ(file.str(), bytes);
  std::filesystem::remove_all(dir);
}

TEST(Plot, ALineRunsThroughItsPointsAndErrorBarsInBothAxes) {
  Figure figure(400, 400);
  Panel& p = figure.add_panel();
  p.x.min = 0;
  p.x.max = 1;
  p.y.min = 0;
  p.y.max = 1;
  Series s{.label = "diagonal", .colour = colour(2), .x = {0.1, 0.9}, .y = {0.1, 0.9}};
  s.y_low = {0.05, kAuto};
  s.y_high = {0.3, kAuto};
  s.x_low = {kAuto, 0.7};
  s.x_high = {kAuto, 0.95};
  s.marker = Marker::Square;
  p.series.push_back(s);
  p.legend = LegendPlace::BottomRight;
  const Frame f = figure.frames().at(0);
  const Image img = figure.render();
  EXPECT_EQ(img.pixel(f.x_pixel(0.5), f.y_pixel(0.5)), colour(2));   // on the line
  EXPECT_NE(img.pixel(f.x_pixel(0.5), f.y_pixel(0.65)), colour(2));  // off it
  EXPECT_EQ(img.pixel(f.x_pixel(0.1), f.y_pixel(0.25)), kBlack);     // y error bar of the first point
  EXPECT_NE(img.pixel(f.x_pixel(0.1), f.y_pixel(0.35)), kBlack);
  EXPECT_EQ(img.pixel(f.x_pixel(0.75), f.y_pixel(0.9)), kBlack);  // x error bar of the second
  EXPECT_NE(img.pixel(f.x_pixel(0.65), f.y_pixel(0.9)), kBlack);
}

TEST(Plot, AutomaticRangesEndOnWholeTicksAroundTheData) {
  Figure figure(400, 300);
  Panel& p = figure.add_panel();
  p.series.push_back({.colour = colour(0), .x = {0.13, 0.87}, .y = {-3.2, 41.0}});
  const Frame f = figure.frames().at(0);
  EXPECT_NEAR(f.x_min, 0.1, 1e-12);  // ticks every 0.1
  EXPECT_NEAR(f.x_max, 0.9, 1e-12);
  EXPECT_DOUBLE_EQ(f.y_min, -10.0);  // ticks every 10
  EXPECT_DOUBLE_EQ(f.y_max, 50.0);
}

TEST(Plot, AScatterPointTakesItsValuesColourOnTheColourBar) {
  Figure figure(500, 400);
  Panel& p = figure.add_panel("Heat");
  p.x.min = 0;
  p.x.max = 1;
  p.y.min = 0;
  p.y.max = 1;
  p.scatters.push_back({{0.25, 0.75}, {0.5, 0.5}, {0.0, 2.0}, "value"});
  const Frame f = figure.frames().at(0);
  const Image img = figure.render();
  ASSERT_GT(f.colour_bar_left, f.right);
  EXPECT_DOUBLE_EQ(f.value_min, 0.0);
  EXPECT_DOUBLE_EQ(f.value_max, 2.0);
  EXPECT_EQ(img.pixel(f.x_pixel(0.25), f.y_pixel(0.5)), viridis(0.0));
  EXPECT_EQ(img.pixel(f.x_pixel(0.75), f.y_pixel(0.5)), viridis(1.0));
  EXPECT_EQ(img.pixel(f.colour_bar_left + 4, f.bottom - 1), viridis(0.0));
  EXPECT_EQ(img.pixel(f.colour_bar_left + 4, f.top), viridis(1.0));
  EXPECT_EQ(viridis(0.0), (Rgb{68, 1, 84}));
  EXPECT_EQ(viridis(1.0), (Rgb{253, 231, 37}));
}

TEST(Plot, HistogramBarsAreAsTallAsTheirCounts) {
  Figure figure(400, 300);
  Panel& p = figure.add_panel();
  p.histograms.push_back({"h", colour(3), {0.1, 0.2, 0.3, 0.6, 1.0}, 2, 0.0, 1.0});
  const Frame f = figure.frames().at(0);
  const Image img = figure.render();
  EXPECT_DOUBLE_EQ(f.y_min, 0.0);
  EXPECT_GE(f.y_max, 3.0);
  // Bin [0, 0.5) holds 3 values, bin [0.5, 1] holds 2 (1.0 is in the last bin).
  EXPECT_EQ(img.pixel(f.x_pixel(0.25), f.y_pixel(2.9)), colour(3));
  EXPECT_EQ(img.pixel(f.x_pixel(0.75), f.y_pixel(1.9)), colour(3));
  EXPECT_NE(img.pixel(f.x_pixel(0.75), f.y_pixel(2.5)), colour(3));
}

TEST(Plot, TextIsMeasuredInFontCells) {
  EXPECT_EQ(Image::text_width("AB", 2), 2 * 12 - 2);
  EXPECT_EQ(Image::text_width("β=1", 1), 3 * 6 - 1);  // one cell per character, not per byte
  Image img(60, 20);
  img.text(0, 0, "I", kBlack, 2);
  EXPECT_EQ(img.pixel(5, 1), kBlack);  // the top bar of the I
  EXPECT_EQ(img.pixel(0, 5), kWhite);
}

TEST(Plot, Figure4DrawsEachRateAsItsBarsHeight) {
  const std::vector<Figure4Bar> bars = {{"box-at-location", "ours", 1.0, 0.93, 1.0, 0.96, 0.86, 0.99},
                                        {"water-in-box", "control", 0.5, 0.36, 0.64, 0.25, kAuto, kAuto}};
  const auto dir = testing::temporary_directory("figure4");
  const std::string path = (dir / "figure4.png").string();
  write_figure4(bars, "Figure 4", "10 seeds", path);
  std::ifstream in(path, std::ios::binary);
  std::stringstream file;
  file << in.rdbuf();
  const Image img = decode_png(file.str());
  EXPECT_EQ(img.width(), 1000);
  EXPECT_EQ(img.height(), 560);
  const std::vector<Frame> frames = figure4(bars, "Figure 4", "10 seeds").frames();
  const Frame& found = frames[0];
  const Frame& success = frames[1];
  const auto [c0, c1] = found.bar(1, 1);  // water-in-box, control: 50%
  EXPECT_EQ(img.pixel(c0 + 2, found.y_pixel(45)), colour(1));
  EXPECT_EQ(img.pixel(c0 + 2, found.y_pixel(56)), kWhite);
  EXPECT_EQ(img.pixel((c0 + c1) / 2, found.y_pixel(62)), kBlack);  // its interval reaches 64
  const auto [o0, o1] = success.bar(0, 0);                         // box-at-location, ours: 96%
  EXPECT_EQ(img.pixel(o0 + 2, success.y_pixel(94)), colour(0));
  EXPECT_EQ(img.pixel((o0 + o1) / 2, success.y_pixel(88)), kBlack);
  // A missing bar (water-in-box, ours) draws nothing.
  const auto [m0, m1] = found.bar(1, 0);
  EXPECT_EQ(img.pixel((m0 + m1) / 2, found.y_pixel(10)), kWhite);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace decant::planning::plot
