// Render: captions on filmstrips — a built-in 5x7 pixel font (digits, letters, a little
// punctuation) drawn into an Image, so labels need no font files on the machine.
#pragma once

#include <string>

#include "render/image.hpp"

namespace decant::render {

// Glyph cell of the font in pixels at scale 1 (5x7 glyph plus one column/row of spacing).
inline constexpr int kGlyphWidth = 6, kGlyphHeight = 8;

// Width in pixels of `text` drawn at `scale`.
int text_width(const std::string& text, int scale);
// Draws `text` with its top-left corner at (x, y), clipped to the image. Lower case is drawn
// as upper case; characters without a glyph are drawn as '?'.
void draw_text(Image& image, int x, int y, const std::string& text, int scale, Rgb colour);

}  // namespace decant::render
