// The built-in bitmap font used for figure legends.
#include <gtest/gtest.h>

#include "ridgeline/render/Font.hpp"

namespace rr = ridgeline::render;

namespace {
int dark_pixels(const rr::Canvas& c, int x0, int y0, int x1, int y1) {
  int n = 0;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      n += c.image().at(x, y)[0] < 128 ? 1 : 0;
    }
  }
  return n;
}
}  // namespace

TEST(Font, DrawsInsideItsAdvanceAndScales) {
  EXPECT_EQ(rr::Font::text_width("", 1), 0);
  EXPECT_EQ(rr::Font::text_width("ab", 1), 11);
  EXPECT_EQ(rr::Font::text_width("ab", 2), 22);
  rr::Canvas canvas(40, 20);
  rr::Font::draw(canvas, 2, 3, "1", {0, 0, 0});
  const int inside = dark_pixels(canvas, 2, 3, 7, 10);
  EXPECT_EQ(inside, dark_pixels(canvas, 0, 0, 40, 20)) << "nothing outside the 5x7 cell";
  EXPECT_EQ(inside, 10);  // the '1' glyph has 10 pixels set
  rr::Canvas big(40, 30);
  rr::Font::draw(big, 0, 0, "1", {0, 0, 0}, 3);
  EXPECT_EQ(dark_pixels(big, 0, 0, 40, 30), 90);
}

TEST(Font, LowerCaseIsUpperCaseAndUnknownIsABox) {
  rr::Canvas a(20, 10);
  rr::Canvas b(20, 10);
  rr::Font::draw(a, 0, 0, "k", {0, 0, 0});
  rr::Font::draw(b, 0, 0, "K", {0, 0, 0});
  EXPECT_EQ(a.image().pixels, b.image().pixels);
  rr::Canvas box(20, 10);
  rr::Font::draw(box, 0, 0, "\x01", {0, 0, 0});
  EXPECT_EQ(dark_pixels(box, 0, 0, 20, 10), 2 * 5 + 2 * 5);  // the outline of the 5x7 cell
}
