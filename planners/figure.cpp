#include "planners/figure.hpp"

#include <png.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdint>
#include <cstdio>
#include <map>
#include <stdexcept>

#include "engine/atomic_file.hpp"

namespace decant::planning {
namespace {

// A 5x7 bitmap font, upper case: each glyph is seven rows of five cells.
const std::map<char, std::array<const char*, 7>>& font() {
  static const std::map<char, std::array<const char*, 7>> glyphs = {
      {' ', {".....", ".....", ".....", ".....", ".....", ".....", "....."}},
      {'0', {".###.", "#...#", "#..##", "#.#.#", "##..#", "#...#", ".###."}},
      {'1', {"..#..", ".##..", "..#..", "..#..", "..#..", "..#..", ".###."}},
      {'2', {".###.", "#...#", "....#", "...#.", "..#..", ".#...", "#####"}},
      {'3', {"#####", "...#.", "..#..", "...#.", "....#", "#...#", ".###."}},
      {'4', {"...#.", "..##.", ".#.#.", "#..#.", "#####", "...#.", "...#."}},
      {'5', {"#####", "#....", "####.", "....#", "....#", "#...#", ".###."}},
      {'6', {"..##.", ".#...", "#....", "####.", "#...#", "#...#", ".###."}},
      {'7', {"#####", "....#", "...#.", "..#..", ".#...", ".#...", ".#..."}},
      {'8', {".###.", "#...#", "#...#", ".###.", "#...#", "#...#", ".###."}},
      {'9', {".###.", "#...#", "#...#", ".####", "....#", "...#.", ".##.."}},
      {'A', {".###.", "#...#", "#...#", "#####", "#...#", "#...#", "#...#"}},
      {'B', {"####.", "#...#", "#...#", "####.", "#...#", "#...#", "####."}},
      {'C', {".###.", "#...#", "#....", "#....", "#....", "#...#", ".###."}},
      {'D', {"###..", "#..#.", "#...#", "#...#", "#...#", "#..#.", "###.."}},
      {'E', {"#####", "#....", "#....", "####.", "#....", "#....", "#####"}},
      {'F', {"#####", "#....", "#....", "####.", "#....", "#....", "#...."}},
      {'G', {".###.", "#...#", "#....", "#.###", "#...#", "#...#", ".####"}},
      {'H', {"#...#", "#...#", "#...#", "#####", "#...#", "#...#", "#...#"}},
      {'I', {".###.", "..#..", "..#..", "..#..", "..#..", "..#..", ".###."}},
      {'J', {"..###", "...#.", "...#.", "...#.", "...#.", "#..#.", ".##.."}},
      {'K', {"#...#", "#..#.", "#.#..", "##...", "#.#..", "#..#.", "#...#"}},
      {'L', {"#....", "#....", "#....", "#....", "#....", "#....", "#####"}},
      {'M', {"#...#", "##.##", "#.#.#", "#.#.#", "#...#", "#...#", "#...#"}},
      {'N', {"#...#", "#...#", "##..#", "#.#.#", "#..##", "#...#", "#...#"}},
      {'O', {".###.", "#...#", "#...#", "#...#", "#...#", "#...#", ".###."}},
      {'P', {"####.", "#...#", "#...#", "####.", "#....", "#....", "#...."}},
      {'Q', {".###.", "#...#", "#...#", "#...#", "#.#.#", "#..#.", ".##.#"}},
      {'R', {"####.", "#...#", "#...#", "####.", "#.#..", "#..#.", "#...#"}},
      {'S', {".####", "#....", "#....", ".###.", "....#", "....#", "####."}},
      {'T', {"#####", "..#..", "..#..", "..#..", "..#..", "..#..", "..#.."}},
      {'U', {"#...#", "#...#", "#...#", "#...#", "#...#", "#...#", ".###."}},
      {'V', {"#...#", "#...#", "#...#", "#...#", "#...#", ".#.#.", "..#.."}},
      {'W', {"#...#", "#...#", "#...#", "#.#.#", "#.#.#", "#.#.#", ".#.#."}},
      {'X', {"#...#", "#...#", ".#.#.", "..#..", ".#.#.", "#...#", "#...#"}},
      {'Y', {"#...#", "#...#", ".#.#.", "..#..", "..#..", "..#..", "..#.."}},
      {'Z', {"#####", "....#", "...#.", "..#..", ".#...", "#....", "#####"}},
      {'.', {".....", ".....", ".....", ".....", ".....", ".##..", ".##.."}},
      {',', {".....", ".....", ".....", ".....", ".##..", "..#..", ".#..."}},
      {':', {".....", ".##..", ".##..", ".....", ".##..", ".##..", "....."}},
      {'%', {"##...", "##..#", "...#.", "..#..", ".#...", "#..##", "...##"}},
      {'(', {"...#.", "..#..", ".#...", ".#...", ".#...", "..#..", "...#."}},
      {')', {".#...", "..#..", "...#.", "...#.", "...#.", "..#..", ".#..."}},
      {'/', {".....", "....#", "...#.", "..#..", ".#...", "#....", "....."}},
      {'-', {".....", ".....", ".....", "#####", ".....", ".....", "....."}},
      {'|', {"..#..", "..#..", "..#..", "..#..", "..#..", "..#..", "..#.."}},
      {'=', {".....", ".....", "#####", ".....", "#####", ".....", "....."}},
  };
  return glyphs;
}

struct Rgb {
  std::uint8_t r, g, b;
};

class Canvas {
 public:
  Canvas(int width, int height, Rgb background)
      : width_(width), height_(height), pixels_(static_cast<std::size_t>(width) * height * 3) {
    fill(0, 0, width, height, background);
  }
  void fill(int x0, int y0, int x1, int y1, Rgb c) {
    for (int y = std::max(0, y0); y < std::min(height_, y1); ++y)
      for (int x = std::max(0, x0); x < std::min(width_, x1); ++x) {
        std::uint8_t* p = &pixels_[(static_cast<std::size_t>(y) * width_ + x) * 3];
        p[0] = c.r;
        p[1] = c.g;
        p[2] = c.b;
      }
  }
  // Text with its top-left corner at (x, y); `scale` pixels per font cell.
  void text(int x, int y, const std::string& s, int scale, Rgb c) {
    for (char ch : s) {
      auto it = font().find(static_cast<char>(std::toupper(static_cast<unsigned char>(ch))));
      if (it != font().end())
        for (int row = 0; row < 7; ++row)
          for (int col = 0; col < 5; ++col)
            if (it->second[row][col] == '#') fill(x + col * scale, y + row * scale, x + (col + 1) * scale, y + (row + 1) * scale, c);
      x += 6 * scale;
    }
  }
  static int text_width(const std::string& s, int scale) { return static_cast<int>(s.size()) * 6 * scale; }

  std::string png() const {
    std::string out;
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png_create_info_struct(png);
    if (!png || !info || setjmp(png_jmpbuf(png))) {
      png_destroy_write_struct(&png, &info);
      throw std::runtime_error("libpng failed to encode the figure");
    }
    png_set_write_fn(
        png, &out,
        [](png_structp p, png_bytep data, png_size_t size) {
          static_cast<std::string*>(png_get_io_ptr(p))->append(reinterpret_cast<const char*>(data), size);
        },
        nullptr);
    png_set_IHDR(png, info, width_, height_, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (int y = 0; y < height_; ++y)
      png_write_row(png, const_cast<png_bytep>(&pixels_[static_cast<std::size_t>(y) * width_ * 3]));
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    return out;
  }

 private:
  int width_, height_;
  std::vector<std::uint8_t> pixels_;
};

constexpr Rgb kWhite{255, 255, 255}, kBlack{20, 20, 20}, kGrey{200, 200, 200};
constexpr Rgb kOurs{31, 119, 180}, kControl{255, 127, 14};

}  // namespace

void write_figure4(const std::vector<SummaryRow>& all_rows, int round, const std::string& path) {
  std::vector<SummaryRow> rows;
  for (const SummaryRow& r : all_rows)
    if (r.round == round) rows.push_back(r);
  const std::vector<std::string> tasks{"box-at-location", "water-in-box"};
  const std::vector<std::string> planners{"ours", "control"};
  auto find = [&](const std::string& task, const std::string& planner) -> const SummaryRow* {
    for (const SummaryRow& r : rows)
      if (r.task == task && r.planner == planner) return &r;
    return nullptr;
  };

  const int width = 1000, height = 560, panel_width = 420, panel_height = 340, top = 120, scale = 2;
  Canvas canvas(width, height, kWhite);
  const std::string title = "PLANNING WITH AND WITHOUT MODEL PRECONDITIONS, ROUND " + std::to_string(round);
  canvas.text((width - Canvas::text_width(title, scale)) / 2, 20, title, scale, kBlack);
  const char* titles[2] = {"PLAN FOUND (%)", "SUCCESS GIVEN A PLAN (%)"};
  for (int panel = 0; panel < 2; ++panel) {
    const int x0 = 70 + panel * (panel_width + 80), y0 = top, y1 = top + panel_height;
    canvas.text(x0 + (panel_width - Canvas::text_width(titles[panel], scale)) / 2, y0 - 50, titles[panel], scale, kBlack);
    for (int tick = 0; tick <= 100; tick += 25) {  // grid and axis labels
      const int y = y1 - tick * panel_height / 100;
      canvas.fill(x0, y, x0 + panel_width, y + 1, kGrey);
      const std::string label = std::to_string(tick);
      canvas.text(x0 - 8 - Canvas::text_width(label, scale), y - 7, label, scale, kBlack);
    }
    canvas.fill(x0, y0, x0 + 2, y1 + 1, kBlack);
    canvas.fill(x0, y1, x0 + panel_width, y1 + 2, kBlack);
    const int group_width = panel_width / static_cast<int>(tasks.size()), bar_width = 70;
    for (std::size_t t = 0; t < tasks.size(); ++t) {
      const int gx = x0 + static_cast<int>(t) * group_width + group_width / 2;
      for (std::size_t p = 0; p < planners.size(); ++p) {
        const SummaryRow* r = find(tasks[t], planners[p]);
        if (!r) continue;
        const double value = panel == 0 ? r->plan_found_rate : r->success_given_plan;
        const int bx = gx - bar_width - 4 + static_cast<int>(p) * (bar_width + 8);
        const int bar_top = y1 - static_cast<int>(value * panel_height + 0.5);
        canvas.fill(bx, bar_top, bx + bar_width, y1, p == 0 ? kOurs : kControl);
        char label[32];
        std::snprintf(label, sizeof label, "%.0f", 100 * value);
        canvas.text(bx + (bar_width - Canvas::text_width(label, scale)) / 2, bar_top - 18, label, scale, kBlack);
      }
      const std::string name = tasks[t] == "box-at-location" ? "BOXATLOCATION" : "WATERINBOX";
      canvas.text(gx - Canvas::text_width(name, scale) / 2, y1 + 12, name, scale, kBlack);
    }
  }
  // Legend.
  const int ly = height - 50;
  canvas.fill(300, ly, 330, ly + 20, kOurs);
  canvas.text(340, ly + 3, "OURS (MODEL PRECONDITIONS)", scale, kBlack);
  canvas.fill(660, ly, 690, ly + 20, kControl);
  canvas.text(700, ly + 3, "CONTROL", scale, kBlack);
  write_file_atomically(path, canvas.png());
}

}  // namespace decant::planning
