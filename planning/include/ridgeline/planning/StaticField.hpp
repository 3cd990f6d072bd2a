#pragma once

#include <cstdint>
#include <vector>

#include "ridgeline/grid/CostGrid.hpp"

namespace ridgeline::planning {

/**
 * The static obstacles as the local planner sees them: the exact Euclidean distance from every
 * cell centre to the nearest blocked cell centre (grid::obstacle_distance) and its gradient by
 * central differences, both read with bilinear interpolation, so a query costs O(1) whatever the
 * number of obstacle cells. Blocked cells are the lethal ones (and unknown ones when asked), and
 * everything outside the grid: the field is built on the grid padded with a one-cell blocked
 * border, so the map edge repels like a wall.
 */
class StaticField {
 public:
  StaticField() = default;
  //! `exact_within_m`: up to this distance from obstacles, clearance_m() is exact [m].
  explicit StaticField(const grid::CostGrid& grid, bool unknown_is_obstacle = true, double exact_within_m = 3.0);

  struct Sample {
    //! Interpolated distance to the nearest blocked cell centre [m].
    double distance_m{0.0};
    //! Interpolated gradient of that distance (points away from obstacles; norm about 1) [m/m].
    grid::Position gradient{0.0, 0.0};
  };
  //! O(1): four cells read.
  Sample sample(const grid::Position& p) const;

  /**
   * Distance from `p` to the nearest blocked cell (its square, not its centre) [m]; 0 inside one.
   * O(1): the minimum over the nearest obstacle cells (precomputed per cell centre) of the 4x4
   * cells around p; that is the exact distance unless two obstacle cells are nearly tied (tested
   * against brute force to within 2% of a cell). Where an obstacle lies farther than
   * `exact_within_m`, the lower bound distance_m - resolution / sqrt(2).
   */
  double clearance_m(const grid::Position& p) const;
  //! The same by brute force over all blocked cells within reach (for tests), O((d / resolution)^2).
  double clearance_exact_m(const grid::Position& p) const;
  //! The lower bound distance_m - resolution / sqrt(2) [m], O(1); what the safety filter uses.
  double clearance_bound_m(const grid::Position& p) const;
  //! A lower bound of clearance_m(p), O(1), one cell read: the distance at the centre of p's cell
  //! less 2.125 resolutions (how far p, and the sampled or nearest cells, can be from that centre);
  //! -infinity outside the grid. For skipping clearance_m where it cannot matter.
  double clearance_floor_m(const grid::Position& p) const;
  //! True when p lies in a blocked cell or outside the grid.
  bool blocked(const grid::Position& p) const;

  const grid::GridGeometry& geometry() const { return geometry_; }
  double exact_within_m() const { return exact_within_m_; }

 private:
  grid::GridGeometry geometry_;  // the unpadded grid
  grid::GridGeometry padded_;    // one cell more on every side
  std::vector<float> distance_;  // padded, [m]
  std::vector<float> grad_x_;
  std::vector<float> grad_y_;
  std::vector<std::uint8_t> blocked_;  // padded
  std::vector<grid::Index> nearest_;   // padded: the nearest blocked cell, (-1, -1) if beyond reach
  double exact_within_m_{3.0};
};

}  // namespace ridgeline::planning
