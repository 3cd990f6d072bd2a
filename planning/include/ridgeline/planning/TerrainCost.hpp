#pragma once

#include <limits>
#include <vector>

#include "ridgeline/planning/CostModel.hpp"
#include "ridgeline/planning/SearchParams.hpp"
#include "ridgeline/planning/Vehicle.hpp"

namespace ridgeline::planning {

//! What a straight move or segment does to the vehicle (TerrainCost::measure).
struct SegmentTerms {
  //! Horizontal length [m].
  double length_m{0.0};
  //! Steepest climb and steepest descent along it, both >= 0 [deg].
  double max_climb_deg{0.0};
  double max_descent_deg{0.0};
  //! Steepest tilt across it [deg].
  double max_roll_deg{0.0};
  //! Driving time at speed_on_slope_mps of each piece's pitch [s] and energy (TerrainCost) [J].
  double time_s{0.0};
  double energy_j{0.0};
  //! Cost in the objective's unit, +infinity when forbidden (blocked cell or a limit exceeded).
  double cost{0.0};

  bool allowed() const { return cost < std::numeric_limits<double>::infinity(); }
  double max_pitch_deg() const { return max_climb_deg > max_descent_deg ? max_climb_deg : max_descent_deg; }
};

/**
 * Direction-aware edge costs (issue 16): the price of a straight move from a to b depends on the
 * direction it crosses the terrain in, not only on the cells.
 *
 * - pitch = atan((z_b - z_a) / L): the signed slope along the move, L its horizontal length, z the
 *   elevation at the cell centres;
 * - roll = atan(|grad z . n|): the slope across the move, n the unit normal of the move in the
 *   plane and grad z the bilinear interpolation, at the move's midpoint, of the cell gradients
 *   (central differences, one-sided at the border or next to an unknown cell).
 *
 * A move whose pitch exceeds max_climb_deg (climbing) or max_descent_deg (descending), or whose roll
 * exceeds max_roll_deg (VehicleParams), is forbidden; inside the limits each angle costs the ramp
 * clamp((angle - safe) / (max - safe), 0, 1), as the terrain features do. With the cell integral I
 * of (1 + w * cost) along the move (CostModel; w = SearchParams::cost_weight) the penalty per metre
 * is P = I / L + w * (ramp_pitch + ramp_roll) >= 1, and the move costs P * Q with Q:
 *
 * - Objective::kDistance: L [m] (on flat ground exactly the isotropic step cost);
 * - Objective::kTime: L * sqrt(1 + tan^2 pitch) / speed_on_slope_mps(|pitch|) [s];
 * - Objective::kEnergy: m g max(0, Crr L + dz+ - r dz-) [J], dz+ / dz- the climb / drop, r the
 *   descent recovery fraction (rolling resistance Crr m g cos(pitch) over the slope length is
 *   Crr m g L).
 *
 * Cells with unknown (NaN) elevation are blocked, whatever the unknown policy, and so is a move whose
 * midpoint gradient needs one. Moves are the 16 steps of Connectivity::kSixteen (straight,
 * diagonal, knight); a diagonal checks its two side cells (unless corner cutting is allowed), a
 * knight move the two cells it crosses. Without an elevation layer the ground is flat.
 */
class TerrainCost {
 public:
  /**
   * `elevation_m`: row-major, one value per cell of `grid` [m] (NaN unknown), or empty for flat
   * ground. Throws std::invalid_argument for a size mismatch or parameters that validate() and
   * validate_terrain_limits() refuse (a programming error: check them first).
   */
  TerrainCost(const CostGrid& grid, std::vector<float> elevation_m, const VehicleParams& vehicle,
              const SearchParams& params);
  //! Flat ground with the default vehicle.
  TerrainCost(const CostGrid& grid, const SearchParams& params);

  //! The cell costs, with cells of unknown elevation blocked.
  const CostModel& cell_model() const { return cells_; }
  const GridGeometry& geometry() const { return cells_.geometry(); }
  const VehicleParams& vehicle() const { return vehicle_; }
  const SearchParams& params() const { return params_; }
  bool has_elevation() const { return !elevation_.empty(); }
  //! Elevation at a cell centre (0 on flat ground, NaN unknown) [m].
  double elevation_m(const Index& c) const { return elevation_.empty() ? 0.0 : elevation_[geometry().linear(c)]; }

  /**
   * A grid move of the 16-neighbourhood (|dx|, |dy| <= 2, not both 2, not 0): its exact terms.
   * Any other segment between cell centres is cut into pieces no longer than one cell step (the
   * pieces of a straight run of moves are those moves); each piece is priced as a move with the
   * elevation and gradient interpolated bilinearly, and every cell the segment touches is checked
   * (CostModel's supercover). O(|dx| + |dy|).
   */
  SegmentTerms measure(const Index& a, const Index& b) const;
  double segment_cost(const Index& a, const Index& b) const { return measure(a, b).cost; }

  //! A lower bound on cost per metre of horizontal distance (1 / max speed for time, Crr m g for
  //! energy): times a distance it is an admissible heuristic.
  double least_cost_per_m() const;
  //! Energy only: r m g [J/m]. Every path from n to the goal costs at least r m g (z_goal - z_n) plus
  //! least_cost_per_m() times its length, which keeps the energy heuristic consistent; 0 otherwise.
  double climb_credit_per_m() const;

 private:
  struct Piece {
    double length_m;
    double dz_m;
    double gx;  // elevation gradient at the midpoint [m/m]
    double gy;
    double ux;  // unit direction in the plane
    double uy;
  };
  void add_piece(const Piece& piece, double mean_multiplier, SegmentTerms& terms) const;
  bool is_move(int dx, int dy) const;
  SegmentTerms measure_move(const Index& a, int dx, int dy) const;
  //! Bilinear elevation and gradient at a point in cell units (centre of cell (0, 0) at 0, 0);
  //! false when a corner with a nonzero weight is unknown.
  bool interpolate(double u, double v, double& z, double& gx, double& gy) const;

  SearchParams params_;
  VehicleParams vehicle_;
  CostModel cells_;
  std::vector<float> elevation_;
  std::vector<double> grad_x_;  // per cell [m/m]; NaN where the elevation is unknown
  std::vector<double> grad_y_;
};

/**
 * The terms of a polyline through cell centres (a planned path or pruned waypoints): lengths,
 * times, energies and costs add up, angles take the maximum (TerrainCost::measure per piece).
 * Zero terms for fewer than two points.
 */
SegmentTerms measure_path(const TerrainCost& cost, const std::vector<Index>& points);

}  // namespace ridgeline::planning
