#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "ridgeline/grid/Crs.hpp"
#include "ridgeline/grid/TypeDefs.hpp"

namespace ridgeline::grid {

/**
 * Geometry of a regular 2D grid in the map frame.
 *
 * Cell (x, y) covers [origin + (x, y) * resolution, origin + (x + 1, y + 1) * resolution): x grows
 * along the map's x axis (columns) and y along its y axis (rows, upwards, as in ROS costmaps; an
 * image's top row is the grid's last row). Cells are stored row-major: index = y * width + x.
 */
struct GridGeometry {
  //! Map-frame position of the outer corner of cell (0, 0) [m].
  Position origin_m{0.0, 0.0};
  //! Edge length of a square cell [m/cell].
  double resolution_m{1.0};
  //! Number of cells along x [cells].
  int width{0};
  //! Number of cells along y [cells].
  int height{0};
  //! The CRS of the map frame (x, y are then its easting and northing in metres); unknown for a
  //! local frame. It travels with the geometry into every layer written, but operator== compares
  //! only the cells.
  Crs crs;

  std::size_t cell_count() const { return static_cast<std::size_t>(width) * static_cast<std::size_t>(height); }
  bool empty() const { return width <= 0 || height <= 0; }
  bool contains(const Index& cell) const {
    return cell.x() >= 0 && cell.y() >= 0 && cell.x() < width && cell.y() < height;
  }
  std::size_t linear(const Index& cell) const {
    return static_cast<std::size_t>(cell.y()) * static_cast<std::size_t>(width) + static_cast<std::size_t>(cell.x());
  }
  Index cell_of_linear(std::size_t i) const {
    return Index(static_cast<int>(i % static_cast<std::size_t>(width)),
                 static_cast<int>(i / static_cast<std::size_t>(width)));
  }
  //! Map-frame centre of a cell [m].
  Position center(const Index& cell) const {
    return origin_m + resolution_m * Position(cell.x() + 0.5, cell.y() + 0.5);
  }
  //! The cell containing a map-frame position (may lie outside the grid: check contains()).
  //! Indices saturate at +-2^30, so a far-away or NaN position gives an outside cell, never an
  //! undefined cast.
  Index cell_at(const Position& p) const {
    const Position q = (p - origin_m) / resolution_m;
    return Index(saturated_index(q.x()), saturated_index(q.y()));
  }
  //! floor(v) as an index, clamped to [-2^30, 2^30]; NaN gives -2^30.
  static int saturated_index(double v) {
    constexpr double kMax = 1073741824.0;
    const double f = std::floor(v);
    return f < kMax ? (f > -kMax ? static_cast<int>(f) : -static_cast<int>(kMax)) : static_cast<int>(kMax);
  }
  //! Map-frame extent along x and y [m].
  Position extent_m() const { return resolution_m * Position(width, height); }

  bool operator==(const GridGeometry& o) const {
    return origin_m == o.origin_m && resolution_m == o.resolution_m && width == o.width && height == o.height;
  }
  bool operator!=(const GridGeometry& o) const { return !(*this == o); }
};

}  // namespace ridgeline::grid
