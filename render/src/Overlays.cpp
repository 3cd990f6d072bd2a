#include "Overlays.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "ridgeline/render/Font.hpp"

namespace ridgeline::render::detail {
namespace {

std::string format(const char* fmt, double a) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, fmt, a);
  return buffer;
}

}  // namespace

int overlay_text_scale(int height_px) { return std::max(1, static_cast<int>(std::lround(height_px / 360.0))); }

Legend build_legend(const LayerLegend& layer, ColorMap colormap, const std::vector<LegendEntry>& symbols,
                    int height_px) {
  const int scale = overlay_text_scale(height_px);
  raster::Image scratch(400 * scale, height_px, 3, 255);
  int widest = 0;
  int y = 10 * scale;
  const int x = 10 * scale;
  if (layer.colorbar) {
    const int bar = std::min(200 * scale, height_px / 3);
    widest = std::max(
        widest, draw_colorbar(scratch, x, y, bar, colormap, layer.min_value, layer.max_value, layer.title, scale));
    y += Font::text_height_px(layer.title, scale) + bar + 16 * scale;
  }
  if (!layer.entries.empty()) {
    const std::string title = layer.colorbar ? "" : layer.title;
    widest = std::max(widest, draw_categorical_legend(scratch, x, y, layer.entries, title, scale));
    y += (title.empty() ? 0 : Font::text_height_px(title, scale) + 6 * scale) +
         static_cast<int>(layer.entries.size()) * 15 * scale + 8 * scale;
  }
  widest = std::max(widest, draw_categorical_legend(scratch, x, y, symbols, "", scale));
  y += static_cast<int>(symbols.size()) * 15 * scale;
  // Clipped to the scratch image: on small frames the legend is taller than the frame (the
  // sanitizer build found the copy below reading past the scratch image).
  const int w = std::min(widest + 20 * scale, scratch.width);
  const int h = std::min(y + 6 * scale, scratch.height);
  Legend legend;
  legend.image = raster::Image(w, h, 3);
  for (int row = 0; row < h; ++row) {
    std::copy_n(scratch.at(0, row), static_cast<std::size_t>(w) * 3, legend.image.at(0, row));
  }
  legend.reserved_width_px = w + 14 * scale;
  return legend;
}

void paste_legend(raster::Image& image, const raster::Image& legend, double ui_scale) {
  const int scale = static_cast<int>(ui_scale + 0.5);
  const int x0 = image.width - legend.width - 8 * scale;
  const int y0 = 8 * scale;
  blend_rect(image, x0 - 2, y0 - 2, x0 + legend.width + 2, y0 + legend.height + 2, {40, 40, 40}, 0.5);
  for (int y = 0; y < legend.height && y0 + y < image.height; ++y) {
    for (int x = 0; x < legend.width && x0 + x < image.width; ++x) {
      const std::uint8_t* s = legend.at(x, y);
      std::uint8_t* d = image.at(x0 + x, y0 + y);
      for (int c = 0; c < 3; ++c) {
        d[c] = static_cast<std::uint8_t>((s[c] * 9 + d[c]) / 10);
      }
    }
  }
}

double paste_scale_bar(raster::Image& image, double pixels_per_metre, int usable_width_px) {
  const double ppm = pixels_per_metre;
  const double target_m = 0.18 * usable_width_px / ppm;
  const double decade = std::pow(10.0, std::floor(std::log10(target_m)));
  double length_m = decade;
  for (double f : {2.0, 5.0, 10.0}) {
    if (f * decade <= target_m) {
      length_m = f * decade;
    }
  }
  const int scale = overlay_text_scale(image.height);
  const int bar = static_cast<int>(std::lround(length_m * ppm));
  const std::string label = length_m >= 1.0 ? format("%.0f m", length_m) : format("%.1f m", length_m);
  const int x0 = 8 * scale;
  const int y1 = image.height - 8 * scale;
  const int panel_w = std::max(bar, Font::text_width_px(label, scale)) + 16 * scale;
  const int panel_h = Font::text_height_px(label, scale) + 22 * scale;
  blend_rect(image, x0, y1 - panel_h, x0 + panel_w, y1, {15, 18, 24}, 0.72);
  const int bx = x0 + 8 * scale;
  const int by = y1 - 9 * scale;
  blend_rect(image, bx, by, bx + bar, by + 3 * scale, {255, 255, 255}, 1.0);
  blend_rect(image, bx, by - 4 * scale, bx + scale, by + 3 * scale, {255, 255, 255}, 1.0);
  blend_rect(image, bx + bar - scale, by - 4 * scale, bx + bar, by + 3 * scale, {255, 255, 255}, 1.0);
  draw_text(image, bx, y1 - panel_h + 6 * scale, label, {255, 255, 255}, scale);
  return length_m;
}

void paste_caption(raster::Image& image, const std::string& text, double ui_scale) {
  const int scale = static_cast<int>(ui_scale + 0.5) * (image.height >= 480 ? 2 : 1);
  const int pad = 6 * scale;
  const int x0 = 8 * static_cast<int>(ui_scale + 0.5);
  const int y0 = x0;
  blend_rect(image, x0, y0, x0 + Font::text_width_px(text, scale) + 2 * pad,
             y0 + Font::text_height_px(text, scale) + 2 * pad, {15, 18, 24}, 0.72);
  draw_text(image, x0 + pad, y0 + pad, text, {255, 255, 255}, scale);
}

}  // namespace ridgeline::render::detail
