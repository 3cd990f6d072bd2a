#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "ridgeline/raster/Image.hpp"
#include "ridgeline/render/Canvas.hpp"

namespace ridgeline::render {

/**
 * A tiny self-contained bitmap font: 5x7 pixel glyphs for printable ASCII (32..126) in a 6x9 cell (g, p, q, y
 * hang two rows below the baseline),
 * drawn at an integer scale. Other characters draw as '?'. Text is placed by its top-left corner
 * in image pixels (row 0 at the top); '\n' starts a new line. Works on any 3- or 4-channel image.
 */
struct Font {
  static constexpr int kGlyphWidth = 5;
  static constexpr int kGlyphHeight = 7;
  static constexpr int kAdvance = 6;      //!< horizontal advance per character [px at scale 1]
  static constexpr int kLineAdvance = 9;  //!< vertical advance per line [px at scale 1]

  //! The glyph's 7 rows, top first; bit 4 is the leftmost column.
  static const std::array<std::uint8_t, 7>& glyph(char c);
  //! Width and height of `text` as drawn at `scale` [px].
  static int text_width_px(const std::string& text, int scale = 1);
  static int text_height_px(const std::string& text, int scale = 1);
};

//! Draws `text` with its top-left corner at (x, y); `alpha` in [0, 1] blends it over the image.
void draw_text(raster::Image& image, int x, int y, const std::string& text, Rgb color, int scale = 1,
               double alpha = 1.0);
void draw_text(Canvas& canvas, int x, int y, const std::string& text, Rgb color, int scale = 1, double alpha = 1.0);

//! Darkens (alpha < 1 blends toward `color`) the rectangle [x0, x1) x [y0, y1): a panel behind text.
void blend_rect(raster::Image& image, int x0, int y0, int x1, int y1, Rgb color, double alpha);

}  // namespace ridgeline::render
