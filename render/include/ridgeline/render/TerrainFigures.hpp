#pragma once
// Figures of terrain layers and plans (PNG-ready images): the layer maps of `ridgeline grid` and
// the plan figure of `ridgeline plan --image`.

#include <optional>
#include <string>
#include <vector>

#include "ridgeline/grid/CostGrid.hpp"
#include "ridgeline/grid/GridGeometry.hpp"
#include "ridgeline/raster/Image.hpp"

namespace ridgeline::render {

//! How a layer is coloured.
enum class LayerStyle {
  kElevation,   //!< hypsometric tint under a hillshade
  kSequential,  //!< light to dark, from `lo` to `hi`
  kDiverging,   //!< blue (negative) - white - red (positive), symmetric about 0
  kCost,        //!< green - yellow - red on [0, 1], lethal black
};

//! A layer to draw and the text of its legend.
struct LayerFigure {
  std::string title;  //!< e.g. "slope [deg]"
  LayerStyle style{LayerStyle::kSequential};
  //! Colour range; NaN takes the layer's own range.
  double lo{0.0};
  double hi{0.0};
  //! Draw infinite values as unknown (e.g. distances where no obstacle exists), not as lethal.
  bool infinite_unknown{false};
};

/**
 * A top-down colour image of one layer (north up, unknown cells grey, infinite values black) with
 * a legend below: the colour bar with its end values and the title; swatches for unknown and
 * lethal. Large grids are subsampled to about 1200 px on the longer side.
 */
raster::Image draw_layer(const grid::GridGeometry& geometry, const std::vector<float>& values,
                         const std::vector<float>& elevation, const LayerFigure& figure);

//! Pitch and roll along a route (one value per move, at the distance where it ends) and the
//! vehicle's limits when the plan had them.
struct AttitudeProfile {
  std::vector<double> distance_m;  //!< from the start, along the route, increasing [m]
  std::vector<double> pitch_deg;   //!< signed: positive climbing [deg]
  std::vector<double> roll_deg;    //!< >= 0 [deg]
  std::optional<double> max_climb_deg;
  std::optional<double> max_descent_deg;
  std::optional<double> max_roll_deg;
};

/**
 * A plan drawn on the terrain: hillshaded elevation tinted by cost (lethal cells dark red, unknown
 * grey), the raw path red, the pruned waypoints yellow, the start a red and the goal a blue disc.
 * North up; about 900 px on the longer side. With a `profile` (non-empty), a strip below the map
 * plots pitch (red) and roll (blue) against the distance along the route, with the limits dashed.
 */
raster::Image draw_terrain_plan(const grid::CostGrid& cost, const std::vector<float>& elevation,
                                const std::vector<grid::Index>& path, const std::vector<grid::Index>& pruned,
                                const grid::Index* start, const grid::Index* goal,
                                const AttitudeProfile* profile = nullptr);

}  // namespace ridgeline::render
