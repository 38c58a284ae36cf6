#include "render/caption_font.hpp"

#include <cctype>
#include <map>

namespace decant::render {
namespace {

using Glyph = const char* [7];

const std::map<char, const char* const*>& glyphs() {
  // Each glyph: 7 rows of 5 columns, '#' lit.
  static const Glyph g_space = {"     ", "     ", "     ", "     ", "     ", "     ", "     "};
  static const Glyph g0 = {" ### ", "#   #", "#  ##", "# # #", "##  #", "#   #", " ### "};
  static const Glyph g1 = {"  #  ", " ##  ", "  #  ", "  #  ", "  #  ", "  #  ", " ### "};
  static const Glyph g2 = {" ### ", "#   #", "    #", "   # ", "  #  ", " #   ", "#####"};
  static const Glyph g3 = {"#####", "   # ", "  #  ", "   # ", "    #", "#   #", " ### "};
  static const Glyph g4 = {"   # ", "  ## ", " # # ", "#  # ", "#####", "   # ", "   # "};
  static const Glyph g5 = {"#####", "#    ", "#### ", "    #", "    #", "#   #", " ### "};
  static const Glyph g6 = {"  ## ", " #   ", "#    ", "#### ", "#   #", "#   #", " ### "};
  static const Glyph g7 = {"#####", "    #", "   # ", "  #  ", " #   ", " #   ", " #   "};
  static const Glyph g8 = {" ### ", "#   #", "#   #", " ### ", "#   #", "#   #", " ### "};
  static const Glyph g9 = {" ### ", "#   #", "#   #", " ####", "    #", "   # ", " ##  "};
  static const Glyph gA = {" ### ", "#   #", "#   #", "#####", "#   #", "#   #", "#   #"};
  static const Glyph gB = {"#### ", "#   #", "#   #", "#### ", "#   #", "#   #", "#### "};
  static const Glyph gC = {" ### ", "#   #", "#    ", "#    ", "#    ", "#   #", " ### "};
  static const Glyph gD = {"###  ", "#  # ", "#   #", "#   #", "#   #", "#  # ", "###  "};
  static const Glyph gE = {"#####", "#    ", "#    ", "#### ", "#    ", "#    ", "#####"};
  static const Glyph gF = {"#####", "#    ", "#    ", "#### ", "#    ", "#    ", "#    "};
  static const Glyph gG = {" ### ", "#   #", "#    ", "# ###", "#   #", "#   #", " ####"};
  static const Glyph gH = {"#   #", "#   #", "#   #", "#####", "#   #", "#   #", "#   #"};
  static const Glyph gI = {" ### ", "  #  ", "  #  ", "  #  ", "  #  ", "  #  ", " ### "};
  static const Glyph gJ = {"  ###", "   # ", "   # ", "   # ", "   # ", "#  # ", " ##  "};
  static const Glyph gK = {"#   #", "#  # ", "# #  ", "##   ", "# #  ", "#  # ", "#   #"};
  static const Glyph gL = {"#    ", "#    ", "#    ", "#    ", "#    ", "#    ", "#####"};
  static const Glyph gM = {"#   #", "## ##", "# # #", "# # #", "#   #", "#   #", "#   #"};
  static const Glyph gN = {"#   #", "#   #", "##  #", "# # #", "#  ##", "#   #", "#   #"};
  static const Glyph gO = {" ### ", "#   #", "#   #", "#   #", "#   #", "#   #", " ### "};
  static const Glyph gP = {"#### ", "#   #", "#   #", "#### ", "#    ", "#    ", "#    "};
  static const Glyph gQ = {" ### ", "#   #", "#   #", "#   #", "# # #", "#  # ", " ## #"};
  static const Glyph gR = {"#### ", "#   #", "#   #", "#### ", "# #  ", "#  # ", "#   #"};
  static const Glyph gS = {" ####", "#    ", "#    ", " ### ", "    #", "    #", "#### "};
  static const Glyph gT = {"#####", "  #  ", "  #  ", "  #  ", "  #  ", "  #  ", "  #  "};
  static const Glyph gU = {"#   #", "#   #", "#   #", "#   #", "#   #", "#   #", " ### "};
  static const Glyph gV = {"#   #", "#   #", "#   #", "#   #", "#   #", " # # ", "  #  "};
  static const Glyph gW = {"#   #", "#   #", "#   #", "# # #", "# # #", "# # #", " # # "};
  static const Glyph gX = {"#   #", "#   #", " # # ", "  #  ", " # # ", "#   #", "#   #"};
  static const Glyph gY = {"#   #", "#   #", " # # ", "  #  ", "  #  ", "  #  ", "  #  "};
  static const Glyph gZ = {"#####", "    #", "   # ", "  #  ", " #   ", "#    ", "#####"};
  static const Glyph g_dot = {"     ", "     ", "     ", "     ", "     ", " ##  ", " ##  "};
  static const Glyph g_comma = {"     ", "     ", "     ", "     ", " ##  ", "  #  ", " #   "};
  static const Glyph g_colon = {"     ", " ##  ", " ##  ", "     ", " ##  ", " ##  ", "     "};
  static const Glyph g_equals = {"     ", "     ", "#####", "     ", "#####", "     ", "     "};
  static const Glyph g_minus = {"     ", "     ", "     ", "#####", "     ", "     ", "     "};
  static const Glyph g_plus = {"     ", "  #  ", "  #  ", "#####", "  #  ", "  #  ", "     "};
  static const Glyph g_percent = {"##   ", "##  #", "   # ", "  #  ", " #   ", "#  ##", "   ##"};
  static const Glyph g_slash = {"     ", "    #", "   # ", "  #  ", " #   ", "#    ", "     "};
  static const Glyph g_open = {"   # ", "  #  ", " #   ", " #   ", " #   ", "  #  ", "   # "};
  static const Glyph g_close = {" #   ", "  #  ", "   # ", "   # ", "   # ", "  #  ", " #   "};
  static const Glyph g_underscore = {"     ", "     ", "     ", "     ", "     ", "     ", "#####"};
  static const Glyph g_question = {" ### ", "#   #", "    #", "   # ", "  #  ", "     ", "  #  "};
  static const std::map<char, const char* const*> table = {
      {' ', g_space}, {'0', g0}, {'1', g1}, {'2', g2}, {'3', g3}, {'4', g4}, {'5', g5}, {'6', g6},
      {'7', g7}, {'8', g8}, {'9', g9}, {'A', gA}, {'B', gB}, {'C', gC}, {'D', gD}, {'E', gE},
      {'F', gF}, {'G', gG}, {'H', gH}, {'I', gI}, {'J', gJ}, {'K', gK}, {'L', gL}, {'M', gM},
      {'N', gN}, {'O', gO}, {'P', gP}, {'Q', gQ}, {'R', gR}, {'S', gS}, {'T', gT}, {'U', gU},
      {'V', gV}, {'W', gW}, {'X', gX}, {'Y', gY}, {'Z', gZ}, {'.', g_dot}, {',', g_comma},
      {':', g_colon}, {'=', g_equals}, {'-', g_minus}, {'+', g_plus}, {'%', g_percent},
      {'/', g_slash}, {'(', g_open}, {')', g_close}, {'_', g_underscore}, {'?', g_question}};
  return table;
}

}  // namespace

int text_width(const std::string& text, int scale) {
  return text.empty() ? 0 : (static_cast<int>(text.size()) * kGlyphWidth - 1) * scale;
}

void draw_text(Image& image, int x, int y, const std::string& text, int scale, Rgb colour) {
  const auto& table = glyphs();
  for (std::size_t k = 0; k < text.size(); ++k) {
    auto it = table.find(static_cast<char>(std::toupper(static_cast<unsigned char>(text[k]))));
    const char* const* rows = (it == table.end() ? table.at('?') : it->second);
    const int left = x + static_cast<int>(k) * kGlyphWidth * scale;
    for (int row = 0; row < 7; ++row)
      for (int col = 0; col < 5; ++col) {
        if (rows[row][col] != '#') continue;
        for (int dy = 0; dy < scale; ++dy)
          for (int dx = 0; dx < scale; ++dx) {
            const int px = left + col * scale + dx, py = y + row * scale + dy;
            if (px >= 0 && py >= 0 && px < image.width && py < image.height) image.set(px, py, colour);
          }
      }
  }
}

}  // namespace decant::render
