#pragma once
// The replay's 2D overlays, drawn into the read-back image on the CPU (private to ridgeline::render):
// the legend, the scale bar and the caption. No OpenGL here, so they are tested without a context.

#include <string>
#include <vector>

#include "ridgeline/raster/Image.hpp"
#include "ridgeline/render/ColorMap.hpp"

namespace ridgeline::render::detail {

//! What the layer colours mean: a colour bar (continuous layers) and/or categorical entries.
struct LayerLegend {
  bool colorbar{true};
  double min_value{0.0};
  double max_value{1.0};
  std::string title;
  std::vector<LegendEntry> entries;  //!< categorical entries (lethal, unknown, classes)
};

//! The legend panel of a frame, and the width it takes from the frame's right side [px].
struct Legend {
  raster::Image image;  //!< empty (width 0) when there is none
  int reserved_width_px{0};
};

//! Scale of the legend's and scale bar's text for a frame `height_px` rows high: 2 at 720 rows, 1
//! below 540.
int overlay_text_scale(int height_px);

/**
 * The legend panel: the layer's colour bar and entries, then the replay's `symbols` (planned path,
 * waypoints, ...), at most as high as the frame (`height_px`).
 */
Legend build_legend(const LayerLegend& layer, ColorMap colormap, const std::vector<LegendEntry>& symbols,
                    int height_px);

//! Blends the legend into the top right corner of `image`, 8 px (times `ui_scale`) from the edges.
void paste_legend(raster::Image& image, const raster::Image& legend, double ui_scale);

/**
 * A scale bar of a round length (1, 2 or 5 times a power of ten, about 18 % of `usable_width_px`)
 * in the bottom left corner of a top view with `pixels_per_metre`, labelled in metres. Returns the
 * bar's length [m].
 */
double paste_scale_bar(raster::Image& image, double pixels_per_metre, int usable_width_px);

//! The caption (time, speed, mode ...) in a dark panel at the top left.
void paste_caption(raster::Image& image, const std::string& text, double ui_scale);

}  // namespace ridgeline::render::detail
