#include "ridgeline/render/ColorMap.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "ridgeline/render/Font.hpp"

namespace ridgeline::render {
namespace {

// Evenly spaced anchors of each map (sRGB).
constexpr std::array<Rgb, 9> kViridis = {{{68, 1, 84},
                                          {71, 45, 123},
                                          {59, 82, 139},
                                          {44, 114, 142},
                                          {33, 144, 140},
                                          {39, 173, 129},
                                          {93, 200, 99},
                                          {170, 220, 50},
                                          {253, 231, 37}}};
constexpr std::array<Rgb, 10> kCividis = {{{0, 32, 77},
                                           {0, 51, 111},
                                           {57, 72, 107},
                                           {87, 92, 109},
                                           {112, 113, 115},
                                           {138, 135, 121},
                                           {166, 157, 117},
                                           {196, 181, 108},
                                           {228, 207, 91},
                                           {255, 234, 70}}};

template <std::size_t N>
Rgb interpolate(const std::array<Rgb, N>& table, double t) {
  if (!(t > 0.0)) {
    return table.front();
  }
  if (t >= 1.0) {
    return table.back();
  }
  const double f = t * static_cast<double>(N - 1);
  const std::size_t i = static_cast<std::size_t>(f);
  const double w = f - static_cast<double>(i);
  Rgb out{};
  for (std::size_t c = 0; c < 3; ++c) {
    out[c] = static_cast<std::uint8_t>(std::lround(table[i][c] * (1.0 - w) + table[i + 1][c] * w));
  }
  return out;
}

void fill(raster::Image& image, int x0, int y0, int x1, int y1, Rgb color) {
  for (int y = std::max(y0, 0); y < std::min(y1, image.height); ++y) {
    for (int x = std::max(x0, 0); x < std::min(x1, image.width); ++x) {
      std::uint8_t* px = image.at(x, y);
      px[0] = color[0];
      px[1] = color[1];
      px[2] = color[2];
    }
  }
}

// A short label for a tick value: fewer decimals for larger ranges.
std::string tick_label(double value, double range) {
  char buffer[32];
  const int decimals = range >= 50.0 ? 0 : (range >= 5.0 ? 1 : 2);
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

}  // namespace

Rgb sample(ColorMap map, double t) {
  return map == ColorMap::kViridis ? interpolate(kViridis, t) : interpolate(kCividis, t);
}

const char* to_string(ColorMap map) { return map == ColorMap::kViridis ? "viridis" : "cividis"; }

const EnumNames<ColorMap>& color_map_names() {
  static const auto table = enum_names({ColorMap::kViridis, ColorMap::kCividis});
  return table;
}

Expected<ColorMap> color_map_from_string(const std::string& word) {
  return parse_enum(color_map_names(), word, "colormap");
}

int draw_colorbar(raster::Image& image, int x, int y, int bar_height_px, ColorMap map, double min_value,
                  double max_value, const std::string& title, int scale, int ticks) {
  const Rgb ink{20, 20, 20};
  const int bar_width = 14 * scale;
  draw_text(image, x, y, title, ink, scale);
  const int top = y + Font::text_height_px(title, scale) + 6 * scale;
  for (int row = 0; row < bar_height_px; ++row) {
    const double t = 1.0 - static_cast<double>(row) / std::max(bar_height_px - 1, 1);
    fill(image, x, top + row, x + bar_width, top + row + 1, sample(map, t));
  }
  // a thin dark frame around the bar
  fill(image, x - 1, top - 1, x + bar_width + 1, top, ink);
  fill(image, x - 1, top + bar_height_px, x + bar_width + 1, top + bar_height_px + 1, ink);
  fill(image, x - 1, top, x, top + bar_height_px, ink);
  fill(image, x + bar_width, top, x + bar_width + 1, top + bar_height_px, ink);
  int widest = Font::text_width_px(title, scale);
  const double range = max_value - min_value;
  for (int k = 0; k < ticks; ++k) {
    const double f = ticks > 1 ? static_cast<double>(k) / (ticks - 1) : 0.0;
    const int row = top + static_cast<int>(std::lround((1.0 - f) * (bar_height_px - 1)));
    fill(image, x + bar_width, row, x + bar_width + 4 * scale, row + 1, ink);
    const std::string label = tick_label(min_value + f * range, std::abs(range));
    const int lx = x + bar_width + 6 * scale;
    draw_text(image, lx, row - Font::kGlyphHeight * scale / 2, label, ink, scale);
    widest = std::max(widest, lx - x + Font::text_width_px(label, scale));
  }
  return widest;
}

int draw_categorical_legend(raster::Image& image, int x, int y, const std::vector<LegendEntry>& entries,
                            const std::string& title, int scale) {
  const Rgb ink{20, 20, 20};
  int widest = 0;
  int pen_y = y;
  if (!title.empty()) {
    draw_text(image, x, pen_y, title, ink, scale);
    widest = Font::text_width_px(title, scale);
    pen_y += Font::text_height_px(title, scale) + 6 * scale;
  }
  const int box = 10 * scale;
  for (const LegendEntry& e : entries) {
    fill(image, x - 1, pen_y - 1, x + box + 1, pen_y + box + 1, ink);
    fill(image, x, pen_y, x + box, pen_y + box, e.color);
    draw_text(image, x + box + 5 * scale, pen_y + (box - Font::kGlyphHeight * scale) / 2, e.label, ink, scale);
    widest = std::max(widest, box + 5 * scale + Font::text_width_px(e.label, scale));
    pen_y += box + 5 * scale;
  }
  return widest;
}

}  // namespace ridgeline::render
