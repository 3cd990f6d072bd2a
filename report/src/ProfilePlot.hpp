#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace ridgeline::report {

//! One curve of a profile plot: y values aligned with the plot's x values (NaN = no sample).
struct PlotSeries {
  std::string label;  //!< e.g. "elevation"
  std::string unit;   //!< e.g. "m"
  std::string color;  //!< an SVG colour, e.g. "#1f77b4"
  std::vector<double> y;
};

//! A vertical marker across every panel at one x value (an event along the route).
struct PlotMarker {
  double x{0.0};
  std::string label;  //!< the legend entry; markers with the same label share one entry
  std::string color;
};

/**
 * Indices of the samples of `y` kept by min/max decimation: all finite samples when there are at
 * most `max_points`, otherwise the smallest and largest finite sample of each of max_points / 2
 * equal index buckets, in index order (so peaks and troughs survive).
 */
std::vector<std::size_t> decimate_min_max(const std::vector<double>& y, std::size_t max_points);

/**
 * An inline <svg> with one panel per series stacked over a shared x axis: each panel has a
 * frame, a y axis with ticks, labels and grid lines, an axis title "label [unit]" and one
 * <polyline> (none when the series has no finite value); each marker is a dashed vertical <line>
 * with a <title>; a legend on top names every series and marker label.
 * Text is escaped. The SVG has no xmlns (inline SVG in HTML5 needs none).
 */
std::string render_profile_plot(const std::vector<double>& x, const std::vector<PlotSeries>& series,
                                const std::string& x_label, std::size_t max_points,
                                const std::vector<PlotMarker>& markers = {});

}  // namespace ridgeline::report
