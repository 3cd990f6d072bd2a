// The replay's 2D overlays (render/src/Overlays.hpp), drawn on plain images: no OpenGL context.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "Overlays.hpp"
#include "ridgeline/render/Font.hpp"

namespace ridgeline::render::detail {
namespace {

bool white(const raster::Image& image, int x, int y) {
  const std::uint8_t* p = image.at(x, y);
  return p[0] == 255 && p[1] == 255 && p[2] == 255;
}

TEST(Overlays, TextScaleFollowsTheFrameHeight) {
  EXPECT_EQ(overlay_text_scale(200), 1);
  EXPECT_EQ(overlay_text_scale(480), 1);  // 480 / 360 rounds to 1
  EXPECT_EQ(overlay_text_scale(720), 2);
  EXPECT_EQ(overlay_text_scale(1080), 3);
}

TEST(Overlays, ScaleBarIsARoundLengthDrawnToScale) {
  // About 18 % of the usable width: 180 m at 1 px/m is 100 m (200 m would be longer), 18 m at 10
  // px/m is 10 m, 0.18 m at 1000 px/m is 0.1 m, 45 m at 4 px/m is 20 m.
  const struct {
    double ppm;
    int usable;
    double length_m;
  } cases[] = {{1.0, 1000, 100.0}, {10.0, 1000, 10.0}, {1000.0, 1000, 0.1}, {4.0, 1000, 20.0}};
  for (const auto& c : cases) {
    raster::Image image(1280, 720, 3, 0);
    EXPECT_DOUBLE_EQ(paste_scale_bar(image, c.ppm, c.usable), c.length_m) << c.ppm;
    // The bar: white from bx for length * ppm pixels on the row below by (scale 2 at 720 rows).
    const int bx = 8 * 2 + 8 * 2;
    const int by = 720 - 8 * 2 - 9 * 2;
    const int bar = static_cast<int>(std::lround(c.length_m * c.ppm));
    EXPECT_TRUE(white(image, bx + bar / 2, by + 1)) << c.ppm;
    EXPECT_TRUE(white(image, bx + bar - 1, by + 1)) << c.ppm;
    EXPECT_FALSE(white(image, bx + bar + 2, by + 1)) << c.ppm;
    EXPECT_FALSE(white(image, 640, 360)) << "nothing drawn outside the corner";
  }
}

TEST(Overlays, LegendFitsSmallFramesAndReservesItsWidth) {
  LayerLegend layer;
  layer.title = "slope [deg]";
  layer.min_value = 0.0;
  layer.max_value = 35.0;
  layer.entries = {{{20, 20, 20}, "lethal"}, {{128, 128, 128}, "unknown"}};
  const std::vector<LegendEntry> symbols = {{{214, 25, 28}, "planned path"}, {{31, 102, 242}, "driven"}};
  for (const int height : {100, 360, 720}) {
    const Legend legend = build_legend(layer, ColorMap::kViridis, symbols, height);
    const int scale = overlay_text_scale(height);
    ASSERT_GT(legend.image.width, 0);
    EXPECT_LE(legend.image.height, height);  // a legend taller than its frame is clipped
    EXPECT_LE(legend.image.width, 400 * scale);
    EXPECT_EQ(legend.reserved_width_px, legend.image.width + 14 * scale);
    EXPECT_GE(legend.image.width, Font::text_width_px("planned path", scale));

    raster::Image frame(640, height, 3, 0);
    paste_legend(frame, legend.image, 1.0);
    // Blended into the top right corner (9/10 legend), the left and bottom left untouched.
    bool changed = false;
    for (int x = frame.width - legend.image.width; x < frame.width - 8; ++x) {
      changed = changed || frame.at(x, 20)[0] != 0;
    }
    EXPECT_TRUE(changed);
    EXPECT_EQ(frame.at(2, height - 2)[0], 0);
  }
}

TEST(Overlays, CaptionSitsInItsPanelAtTheTopLeft) {
  raster::Image image(640, 360, 3, 100);
  paste_caption(image, "t    1.0 s\nmode tracking", 1.0);
  const int w = Font::text_width_px("mode tracking", 1) + 12;
  const int h = Font::text_height_px("t    1.0 s\nmode tracking", 1) + 12;
  bool text = false;
  for (int y = 8; y < 8 + h; ++y) {
    for (int x = 8; x < 8 + w; ++x) {
      text = text || white(image, x, y);
    }
  }
  EXPECT_TRUE(text);
  EXPECT_LT(image.at(9, 9)[0], 100);  // the dark panel
  EXPECT_EQ(image.at(8 + w + 2, 9)[0], 100);
  EXPECT_EQ(image.at(9, 8 + h + 2)[0], 100);
}

}  // namespace
}  // namespace ridgeline::render::detail
