#pragma once

#include <string>
#include <vector>

#include "ridgeline/grid/EnumNames.hpp"
#include "ridgeline/raster/Image.hpp"
#include "ridgeline/render/Canvas.hpp"

namespace ridgeline::render {

/**
 * Perceptually uniform colour maps (lightness grows monotonically): viridis and cividis (the
 * latter also reads for red-green colour blindness), after the matplotlib maps of van der Walt &
 * Smith and Nuñez et al. (2018), tabulated at a few anchors and interpolated linearly.
 */
enum class ColorMap { kViridis, kCividis };

//! The colour at t in [0, 1] (clamped; NaN gives the lowest colour).
Rgb sample(ColorMap map, double t);
const char* to_string(ColorMap map);
const EnumNames<ColorMap>& color_map_names();
Expected<ColorMap> color_map_from_string(const std::string& word);

//! One entry of a categorical legend.
struct LegendEntry {
  Rgb color;
  std::string label;
};

/**
 * Draws a vertical colour bar legend with its top-left corner at (x, y) into an RGB image: a title,
 * the bar (low values at the bottom) and `ticks` labelled values between `min_value` and
 * `max_value`. Returns the legend's width [px].
 */
int draw_colorbar(raster::Image& image, int x, int y, int bar_height_px, ColorMap map, double min_value,
                  double max_value, const std::string& title, int scale = 1, int ticks = 5);

//! Draws swatches with labels, one per line, from (x, y); returns the legend's width [px].
int draw_categorical_legend(raster::Image& image, int x, int y, const std::vector<LegendEntry>& entries,
                            const std::string& title, int scale = 1);

}  // namespace ridgeline::render
