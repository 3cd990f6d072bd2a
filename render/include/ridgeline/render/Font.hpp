#pragma once

#include <string>

#include "ridgeline/render/Canvas.hpp"

namespace ridgeline::render {

/**
 * A tiny built-in 5x7 bitmap font for labels on figures (legends, axes): digits, A-Z (lower case
 * is drawn as upper case) and common punctuation; unknown characters are drawn as a box.
 * Self-contained: it only needs Canvas::fill_rect.
 */
class Font {
 public:
  static constexpr int kGlyphWidth = 5;
  static constexpr int kGlyphHeight = 7;
  //! Horizontal advance per character at scale 1 [px].
  static constexpr int kAdvance = 6;

  //! Width of `text` drawn at `scale` (integer pixel magnification) [px].
  static int text_width(const std::string& text, int scale = 1);
  //! Height of a line at `scale` [px].
  static int text_height(int scale = 1) { return kGlyphHeight * scale; }
  //! Draws `text` with its top-left corner at (x, y) [px].
  static void draw(Canvas& canvas, int x, int y, const std::string& text, Rgb color, int scale = 1);
};

}  // namespace ridgeline::render
