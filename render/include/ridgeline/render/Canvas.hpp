#pragma once

#include <array>
#include <cstdint>

#include "ridgeline/raster/Image.hpp"

namespace ridgeline::render {

using Rgb = std::array<std::uint8_t, 3>;

/**
 * A small 2D raster canvas for figures (top-down maps, plots): filled rectangles, anti-aliased thick
 * lines and discs, in pixel coordinates with (0, 0) at the top-left corner of the image.
 */
class Canvas {
 public:
  Canvas(int width, int height, Rgb background = {255, 255, 255});

  int width() const { return image_.width; }
  int height() const { return image_.height; }
  void fill_rect(int x0, int y0, int x1, int y1, Rgb color);  //!< [x0, x1) x [y0, y1)
  void line(double x0, double y0, double x1, double y1, double thickness_px, Rgb color);
  void disc(double cx, double cy, double radius_px, Rgb color);
  void ring(double cx, double cy, double radius_px, double thickness_px, Rgb color);
  //! Blends `color` into one pixel with coverage alpha in [0, 1].
  void blend(int x, int y, Rgb color, double alpha);

  const raster::Image& image() const { return image_; }
  raster::Image& image() { return image_; }

 private:
  raster::Image image_;
};

}  // namespace ridgeline::render
