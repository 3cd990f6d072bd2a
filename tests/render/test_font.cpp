#include <gtest/gtest.h>

#include <set>

#include "ridgeline/render/ColorMap.hpp"
#include "ridgeline/render/Font.hpp"

namespace ridgeline::render {
namespace {

TEST(Font, EveryPrintableCharacterHasItsOwnGlyph) {
  std::set<std::array<std::uint8_t, 7>> seen;
  for (char c = 33; c < 127; ++c) {
    const auto& g = Font::glyph(c);
    int ink = 0;
    for (std::uint8_t row : g) {
      EXPECT_EQ(row & ~0x1FU, 0U) << "glyph '" << c << "' is wider than 5 columns";
      ink += __builtin_popcount(row);
    }
    EXPECT_GT(ink, 0) << "glyph '" << c << "' is empty";
    EXPECT_TRUE(seen.insert(g).second) << "glyph '" << c << "' looks like another one";
  }
  EXPECT_EQ(Font::glyph('\x01'), Font::glyph('?'));
}

TEST(Font, TextStaysInsideItsMeasuredBox) {
  raster::Image image(200, 60, 3, 0);
  const std::string text = "t 12.5 s\nmode: tracking";
  const int scale = 2;
  draw_text(image, 10, 5, text, {255, 255, 255}, scale);
  const int w = Font::text_width_px(text, scale);
  const int h = Font::text_height_px(text, scale) + 2 * scale;  // the descenders of g, p, q, y
  int inside = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      if (image.at(x, y)[0] != 0) {
        EXPECT_TRUE(x >= 10 && x < 10 + w && y >= 5 && y < 5 + h) << x << "," << y;
        ++inside;
      }
    }
  }
  EXPECT_GT(inside, 100);
  EXPECT_EQ(Font::text_width_px("ab", 1), 11);
  EXPECT_EQ(Font::text_height_px("a\nb", 1), 16);
}

TEST(ColorMap, LightnessGrowsAlongTheMap) {
  for (ColorMap map : {ColorMap::kViridis, ColorMap::kCividis}) {
    double previous = -1.0;
    for (int i = 0; i <= 20; ++i) {
      const Rgb c = sample(map, i / 20.0);
      const double luma = 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
      EXPECT_GT(luma, previous) << to_string(map) << " at " << i / 20.0;
      previous = luma;
    }
    EXPECT_EQ(sample(map, -1.0), sample(map, 0.0));
    EXPECT_EQ(sample(map, 2.0), sample(map, 1.0));
  }
}

}  // namespace
}  // namespace ridgeline::render
