#pragma once

#include <vector>

#include "ridgeline/grid/GridGeometry.hpp"

namespace ridgeline::grid {

//! One float layer with its geometry; NaN marks no data.
struct Raster {
  GridGeometry geometry;
  std::vector<float> values;  //!< row-major, y up (row 0 is the southern row)
};

}  // namespace ridgeline::grid
