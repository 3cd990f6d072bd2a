#include "ridgeline/render/Canvas.hpp"

#include <algorithm>
#include <cmath>

namespace ridgeline::render {

Canvas::Canvas(int width, int height, Rgb background) : image_(width, height, 3) {
  for (std::size_t i = 0; i < image_.pixels.size(); i += 3) {
    image_.pixels[i] = background[0];
    image_.pixels[i + 1] = background[1];
    image_.pixels[i + 2] = background[2];
  }
}

void Canvas::fill_rect(int x0, int y0, int x1, int y1, Rgb color) {
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, image_.width);
  y1 = std::min(y1, image_.height);
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      std::uint8_t* px = image_.at(x, y);
      px[0] = color[0];
      px[1] = color[1];
      px[2] = color[2];
    }
  }
}

void Canvas::blend(int x, int y, Rgb color, double alpha) {
  if (x < 0 || y < 0 || x >= image_.width || y >= image_.height || alpha <= 0.0) {
    return;
  }
  alpha = std::min(alpha, 1.0);
  std::uint8_t* px = image_.at(x, y);
  for (int c = 0; c < 3; ++c) {
    px[c] = static_cast<std::uint8_t>(std::lround(px[c] + (color[c] - px[c]) * alpha));
  }
}

// Coverage of a pixel by a shape at signed distance d (negative inside), one pixel of smoothing.
static double coverage(double d) { return std::clamp(0.5 - d, 0.0, 1.0); }

void Canvas::line(double x0, double y0, double x1, double y1, double thickness_px, Rgb color) {
  const double r = 0.5 * thickness_px;
  const int bx0 = static_cast<int>(std::floor(std::min(x0, x1) - r - 1));
  const int bx1 = static_cast<int>(std::ceil(std::max(x0, x1) + r + 1));
  const int by0 = static_cast<int>(std::floor(std::min(y0, y1) - r - 1));
  const int by1 = static_cast<int>(std::ceil(std::max(y0, y1) + r + 1));
  const double dx = x1 - x0;
  const double dy = y1 - y0;
  const double len2 = dx * dx + dy * dy;
  for (int y = std::max(by0, 0); y <= std::min(by1, image_.height - 1); ++y) {
    for (int x = std::max(bx0, 0); x <= std::min(bx1, image_.width - 1); ++x) {
      const double px = x + 0.5 - x0;
      const double py = y + 0.5 - y0;
      const double t = len2 > 0.0 ? std::clamp((px * dx + py * dy) / len2, 0.0, 1.0) : 0.0;
      const double d = std::hypot(px - t * dx, py - t * dy) - r;
      blend(x, y, color, coverage(d));
    }
  }
}

void Canvas::disc(double cx, double cy, double radius_px, Rgb color) { line(cx, cy, cx, cy, 2.0 * radius_px, color); }

void Canvas::ring(double cx, double cy, double radius_px, double thickness_px, Rgb color) {
  const double outer = radius_px + 0.5 * thickness_px;
  for (int y = static_cast<int>(cy - outer - 1); y <= static_cast<int>(cy + outer + 1); ++y) {
    for (int x = static_cast<int>(cx - outer - 1); x <= static_cast<int>(cx + outer + 1); ++x) {
      const double d = std::abs(std::hypot(x + 0.5 - cx, y + 0.5 - cy) - radius_px) - 0.5 * thickness_px;
      blend(x, y, color, coverage(d));
    }
  }
}

}  // namespace ridgeline::render
