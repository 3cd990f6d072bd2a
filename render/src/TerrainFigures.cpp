#include "ridgeline/render/TerrainFigures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>

#include "ridgeline/grid/Slope.hpp"
#include "ridgeline/grid/Units.hpp"
#include "ridgeline/render/Canvas.hpp"
#include "ridgeline/render/Font.hpp"

namespace ridgeline::render {
namespace {

using render::Rgb;

Rgb lerp(const Rgb& a, const Rgb& b, double t) {
  t = std::clamp(t, 0.0, 1.0);
  Rgb out;
  for (int i = 0; i < 3; ++i) {
    out[i] = static_cast<std::uint8_t>(std::lround(a[i] + (b[i] - a[i]) * t));
  }
  return out;
}

Rgb ramp(const std::vector<Rgb>& stops, double t) {
  t = std::clamp(t, 0.0, 1.0) * static_cast<double>(stops.size() - 1);
  const auto i = std::min(static_cast<std::size_t>(t), stops.size() - 2);
  return lerp(stops[i], stops[i + 1], t - static_cast<double>(i));
}

const std::vector<Rgb> kTerrain = {{40, 110, 60}, {120, 160, 80}, {200, 190, 120}, {150, 110, 70}, {240, 240, 240}};
const std::vector<Rgb> kSequential = {{255, 255, 229}, {254, 196, 79}, {236, 112, 20}, {153, 52, 4}, {60, 20, 4}};
const std::vector<Rgb> kDiverging = {{33, 102, 172}, {146, 197, 222}, {247, 247, 247}, {244, 165, 130}, {178, 24, 43}};
const std::vector<Rgb> kCost = {{26, 150, 65}, {166, 217, 106}, {255, 255, 191}, {253, 174, 97}, {215, 25, 28}};
constexpr Rgb kUnknown = {170, 170, 170};
constexpr Rgb kLethal = {0, 0, 0};
constexpr Rgb kInk = {20, 20, 20};

Rgb colour(LayerStyle style, double t) {
  switch (style) {
    case LayerStyle::kElevation:
      return ramp(kTerrain, t);
    case LayerStyle::kSequential:
      return ramp(kSequential, t);
    case LayerStyle::kDiverging:
      return ramp(kDiverging, t);
    case LayerStyle::kCost:
      return ramp(kCost, t);
  }
  return kUnknown;
}

std::string number(double v) {
  char buf[32];
  const double a = std::abs(v);
  std::snprintf(buf, sizeof buf, a >= 100 ? "%.0f" : (a >= 10 ? "%.1f" : "%.2f"), v);
  return buf;
}

}  // namespace

raster::Image draw_layer(const grid::GridGeometry& g, const std::vector<float>& values,
                         const std::vector<float>& elevation, const LayerFigure& figure) {
  double lo = figure.lo;
  double hi = figure.hi;
  if (std::isnan(lo) || std::isnan(hi)) {
    lo = INFINITY;
    hi = -INFINITY;
    for (float v : values) {
      if (std::isfinite(v)) {
        lo = std::min(lo, static_cast<double>(v));
        hi = std::max(hi, static_cast<double>(v));
      }
    }
    if (!std::isfinite(lo)) {
      lo = 0.0;
      hi = 1.0;
    }
    if (figure.style == LayerStyle::kDiverging) {
      hi = std::max(std::abs(lo), std::abs(hi));
      lo = -hi;
    }
  }
  if (!(hi > lo)) {
    hi = lo + 1.0;
  }
  // Pixels per cell (up to 4) or cells per pixel (subsampling) for about 1200 px.
  const int longer = std::max(g.width, g.height);
  const int px_per_cell = std::clamp(800 / std::max(longer, 1), 1, 4);
  const int step = std::max(1, (longer + 1199) / 1200);
  const int map_w = (g.width + step - 1) / step * px_per_cell;
  const int map_h = (g.height + step - 1) / step * px_per_cell;
  const int legend_h = 56;
  const int width = std::max(map_w, 360);
  render::Canvas canvas(width, map_h + legend_h, {255, 255, 255});
  const bool shaded = figure.style == LayerStyle::kElevation;
  for (int py = 0; py < map_h / px_per_cell; ++py) {
    const int y = g.height - 1 - py * step;  // north up
    for (int px = 0; px < map_w / px_per_cell; ++px) {
      const int x = px * step;
      const std::size_t i = static_cast<std::size_t>(y) * g.width + x;
      const float v = values[i];
      Rgb c = kUnknown;
      if (std::isinf(v)) {
        c = figure.infinite_unknown ? kUnknown : kLethal;
      } else if (!std::isnan(v)) {
        c = colour(figure.style, (v - lo) / (hi - lo));
        const float shade = shaded ? grid::hillshade_at(g, elevation, x, y) : NAN;
        if (!std::isnan(shade)) {
          const double s = 0.35 + 0.65 * shade;
          for (auto& ch : c) {
            ch = static_cast<std::uint8_t>(std::lround(ch * s));
          }
        }
      }
      canvas.fill_rect(px * px_per_cell, py * px_per_cell, (px + 1) * px_per_cell, (py + 1) * px_per_cell, c);
    }
  }
  // Legend: the title, the colour bar with its end values, and the unknown/lethal swatches.
  const int top = map_h + 6;
  render::draw_text(canvas, 8, top, figure.title, kInk);
  const int bar_x = 8;
  const int bar_y = top + 12;
  const int bar_w = 200;
  for (int i = 0; i < bar_w; ++i) {
    canvas.fill_rect(bar_x + i, bar_y, bar_x + i + 1, bar_y + 12, colour(figure.style, i / (bar_w - 1.0)));
  }
  render::draw_text(canvas, bar_x, bar_y + 16, number(lo), kInk);
  const std::string hi_text = number(hi);
  render::draw_text(canvas, bar_x + bar_w - render::Font::text_width_px(hi_text), bar_y + 16, hi_text, kInk);
  int sx = bar_x + bar_w + 14;
  canvas.fill_rect(sx, bar_y, sx + 12, bar_y + 12, kUnknown);
  render::draw_text(canvas, sx + 16, bar_y + 3, "unknown", kInk);
  sx += 16 + render::Font::text_width_px("unknown") + 10;
  if (sx + 60 < width) {
    canvas.fill_rect(sx, bar_y, sx + 12, bar_y + 12, kLethal);
    render::draw_text(canvas, sx + 16, bar_y + 3, "lethal", kInk);
  }
  return canvas.image();
}

namespace {

constexpr Rgb kPitchInk = {200, 40, 40};
constexpr Rgb kRollInk = {40, 80, 200};
constexpr int kProfileHeight = 180;

// A horizontal dashed line from x0 to x1 at y.
void dashed(render::Canvas& canvas, double x0, double x1, double y, Rgb color) {
  for (double x = x0; x < x1; x += 10.0) {
    canvas.line(x, y, std::min(x + 6.0, x1), y, 1.0, color);
  }
}

// The profile strip in [0, width) x [top, top + kProfileHeight).
void draw_profile(render::Canvas& canvas, int top, const AttitudeProfile& p) {
  const int left = 44;
  const int right = canvas.width() - 12;
  const int plot_top = top + 22;
  const int plot_bottom = top + kProfileHeight - 22;
  // The scale fits the route's angles (a limit far above them would flatten the curves): limits
  // within twice the largest angle widen it to show them, the others are named in the title.
  double largest = 1.0;
  for (std::size_t i = 0; i < p.pitch_deg.size(); ++i) {
    largest = std::max({largest, std::abs(p.pitch_deg[i]), p.roll_deg[i]});
  }
  double extent = largest;
  std::string off_scale;
  for (const auto& [limit, name] : {std::pair{p.max_climb_deg, "climb"}, std::pair{p.max_descent_deg, "descent"},
                                    std::pair{p.max_roll_deg, "roll"}}) {
    if (limit && *limit <= 2.0 * largest) {
      extent = std::max(extent, *limit);
    } else if (limit) {
      off_scale += std::string(off_scale.empty() ? "; off the scale: " : ", ") + name + " " + number(*limit);
    }
  }
  extent = 5.0 * std::ceil(extent * 1.05 / 5.0);
  const double length = std::max(p.distance_m.back(), 1e-9);
  auto px = [&](double d) { return left + (right - left) * d / length; };
  auto py = [&](double deg) { return plot_top + (plot_bottom - plot_top) * (extent - deg) / (2.0 * extent); };
  render::draw_text(canvas, 8, top + 6, "pitch", kPitchInk);
  render::draw_text(canvas, 8 + render::Font::text_width_px("pitch "), top + 6, "and", kInk);
  render::draw_text(canvas, 8 + render::Font::text_width_px("pitch and "), top + 6, "roll", kRollInk);
  render::draw_text(canvas, 8 + render::Font::text_width_px("pitch and roll "), top + 6,
                    "along the route [deg] (climbing positive; limits dashed" + off_scale + ")", kInk);
  canvas.line(left, plot_top, left, plot_bottom, 1.0, kInk);
  canvas.line(left, py(0.0), right, py(0.0), 1.0, {150, 150, 150});
  for (const double tick : {extent, 0.0, -extent}) {
    char text[16];
    std::snprintf(text, sizeof text, "%.0f", tick);
    render::draw_text(canvas, left - 4 - render::Font::text_width_px(text), static_cast<int>(py(tick)) - 3, text, kInk);
  }
  for (const auto& [limit, sign, ink] :
       {std::tuple{p.max_climb_deg, 1.0, kPitchInk}, std::tuple{p.max_descent_deg, -1.0, kPitchInk},
        std::tuple{p.max_roll_deg, 1.0, kRollInk}}) {
    if (limit && *limit <= extent) {
      dashed(canvas, left, right, py(sign * *limit), ink);
    }
  }
  for (const auto& [values, color] : {std::pair<const std::vector<double>*, Rgb>{&p.roll_deg, kRollInk},
                                      std::pair<const std::vector<double>*, Rgb>{&p.pitch_deg, kPitchInk}}) {
    double x0 = px(0.0);
    double y0 = py((*values)[0]);
    for (std::size_t i = 0; i < values->size(); ++i) {
      const double x1 = px(p.distance_m[i]);
      const double y1 = py((*values)[i]);
      canvas.line(x0, y0, x1, y1, 1.5, color);
      x0 = x1;
      y0 = y1;
    }
  }
  render::draw_text(canvas, left, plot_bottom + 6, "0 m", kInk);
  const std::string end = number(length) + " m";
  render::draw_text(canvas, right - render::Font::text_width_px(end), plot_bottom + 6, end, kInk);
}

}  // namespace

raster::Image draw_terrain_plan(const grid::CostGrid& cost, const std::vector<float>& elevation,
                                const std::vector<grid::Index>& path, const std::vector<grid::Index>& pruned,
                                const grid::Index* start, const grid::Index* goal, const AttitudeProfile* profile) {
  const grid::GridGeometry& g = cost.geometry;
  const int longer = std::max(g.width, g.height);
  const double scale = std::min(8.0, 900.0 / std::max(longer, 1));  // pixels per cell (may be < 1)
  const int map_w = std::max(1, static_cast<int>(std::lround(g.width * scale)));
  const int h = std::max(1, static_cast<int>(std::lround(g.height * scale)));
  const bool with_profile = profile != nullptr && !profile->distance_m.empty() &&
                            profile->pitch_deg.size() == profile->distance_m.size() &&
                            profile->roll_deg.size() == profile->distance_m.size();
  const int w = with_profile ? std::max(map_w, 600) : map_w;  // room for the title
  render::Canvas canvas(w, with_profile ? h + kProfileHeight : h, with_profile ? Rgb{255, 255, 255} : kUnknown);
  if (with_profile) {
    canvas.fill_rect(0, 0, map_w, h, kUnknown);
  }
  for (int py = 0; py < h; ++py) {
    const int y = std::min(g.height - 1, static_cast<int>((h - 1 - py) / scale));
    for (int px = 0; px < map_w; ++px) {
      const int x = std::min(g.width - 1, static_cast<int>(px / scale));
      const std::size_t i = static_cast<std::size_t>(y) * g.width + x;
      const float c = cost.cost[i];
      Rgb col = kUnknown;
      const float shade = grid::hillshade_at(g, elevation, x, y);
      if (!std::isnan(shade)) {
        const auto grey = static_cast<std::uint8_t>(std::lround(60 + 180 * shade));
        col = {grey, grey, grey};
        if (std::isinf(c)) {
          col = lerp(col, {120, 0, 0}, 0.65);
        } else if (!std::isnan(c)) {
          col = lerp(col, colour(LayerStyle::kCost, c), 0.35);
        }
      }
      canvas.fill_rect(px, py, px + 1, py + 1, col);
    }
  }
  auto to_px = [&](const grid::Index& c) {
    return std::pair<double, double>((c.x() + 0.5) * scale, (g.height - c.y() - 0.5) * scale);
  };
  const double thick = std::max(2.0, scale * 0.4);
  for (std::size_t k = 1; k < path.size(); ++k) {
    const auto [x0, y0] = to_px(path[k - 1]);
    const auto [x1, y1] = to_px(path[k]);
    canvas.line(x0, y0, x1, y1, thick, {220, 30, 30});
  }
  for (std::size_t k = 1; k < pruned.size(); ++k) {
    const auto [x0, y0] = to_px(pruned[k - 1]);
    const auto [x1, y1] = to_px(pruned[k]);
    canvas.line(x0, y0, x1, y1, thick * 0.7, {250, 210, 0});
  }
  for (const auto& p : pruned) {
    const auto [x, y] = to_px(p);
    canvas.disc(x, y, thick * 1.2, {250, 210, 0});
  }
  if (start != nullptr) {
    const auto [x, y] = to_px(*start);
    canvas.disc(x, y, thick * 2.5, {220, 30, 30});
  }
  if (goal != nullptr) {
    const auto [x, y] = to_px(*goal);
    canvas.disc(x, y, thick * 2.5, {30, 60, 220});
  }
  if (with_profile) {
    draw_profile(canvas, h, *profile);
  }
  return canvas.image();
}

}  // namespace ridgeline::render
