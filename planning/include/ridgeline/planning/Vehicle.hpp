#pragma once

#include <vector>

#include "ridgeline/grid/Expected.hpp"
#include "ridgeline/grid/LayeredGrid.hpp"

namespace ridgeline::planning {

using grid::Position;

/**
 * A ground vehicle as the simulation drives it: a unicycle (it may turn on the spot, as a tracked or
 * skid-steered vehicle) with bounded speed, acceleration and turn rate, integrated at a fixed step.
 * For clearance it is a disc of footprint_radius_m.
 */
struct VehicleParams {
  double length_m{1.0};
  double width_m{0.6};
  //! Radius of the disc used for clearances and collisions [m].
  double footprint_radius_m{0.3};
  double max_speed_mps{1.5};
  //! Bound on both acceleration and braking [m/s^2].
  double max_accel_mps2{1.0};
  double max_turn_rate_radps{1.2};
  //! On terrain: full speed up to this slope, then linearly down to min_slope_speed_factor at
  //! max_slope_deg and beyond [deg].
  double slope_slowdown_start_deg{8.0};
  double max_slope_deg{30.0};
  double min_slope_speed_factor{0.25};

  //! Direction-aware limits (TerrainCost): a move climbing, descending or rolling (tilting sideways)
  //! beyond max_* is forbidden; between safe_* and max_* it costs a ramp from 0 to 1 like a terrain
  //! feature. A safe_* above its max_* counts as max_* [deg].
  double max_climb_deg{25.0};
  double safe_climb_deg{10.0};
  double max_descent_deg{25.0};
  double safe_descent_deg{10.0};
  double max_roll_deg{20.0};
  double safe_roll_deg{8.0};
  //! For the energy objective: mass [kg], rolling resistance coefficient Crr [dimensionless] and
  //! the fraction of the potential energy recovered when descending, in [0, 1].
  double mass_kg{200.0};
  double rolling_resistance_coeff{0.05};
  double descent_recovery_fraction{0.0};
};

struct VehicleState {
  Position position{0.0, 0.0};  //!< map frame [m]
  double z_m{0.0};              //!< ground height under the vehicle (0 on a flat map) [m]
  double heading_rad{0.0};      //!< counter-clockwise from +x [rad], in (-pi, pi]
  double speed_mps{0.0};        //!< forward speed, >= 0 [m/s]
};

//! What the local planner asks for: a heading to turn to and a speed to reach.
struct VehicleCommand {
  double heading_rad{0.0};
  double speed_mps{0.0};
};

//! Wraps an angle to (-pi, pi].
double wrap_angle(double a);

/**
 * The heading and speed after one step of dt_s, the position left as it is: the heading turns
 * towards the command by at most max_turn_rate * dt, the speed moves towards min(command,
 * speed_limit) by at most max_accel * dt.
 */
VehicleState turn_and_accelerate(const VehicleState& state, const VehicleCommand& command, double speed_limit_mps,
                                 const VehicleParams& params, double dt_s);

/**
 * One step of dt_s: turn_and_accelerate, then the position advances along the new heading
 * (semi-implicit Euler). z is left to the caller (TerrainSampler).
 */
VehicleState step_vehicle(const VehicleState& state, const VehicleCommand& command, double speed_limit_mps,
                          const VehicleParams& params, double dt_s);

//! The factor (in [min_slope_speed_factor, 1]) applied to max_speed on a slope [deg].
double slope_speed_factor(double slope_deg, const VehicleParams& params);

/**
 * The vehicle's speed on a slope: max_speed_mps * slope_speed_factor [m/s]. The one speed-on-slope
 * rule: the simulation's speed limit (with the terrain's slope under the vehicle) and the planner's
 * time objective (with a move's pitch) both use it.
 */
double speed_on_slope_mps(double slope_deg, const VehicleParams& params);

/**
 * Energy to drive a stretch of horizontal length L rising dz [m]: m g max(0, Crr L + dz) climbing,
 * m g max(0, Crr L - r |dz|) descending (r = descent_recovery_fraction); rolling resistance
 * Crr m g cos(pitch) over the slope length is Crr m g L [J]. The energy objective and run.json use it.
 */
double move_energy_j(double length_m, double dz_m, const VehicleParams& params);

//! Standard gravity [m/s^2].
constexpr double kGravity_mps2 = 9.80665;

//! Ok when the direction-aware fields are in range (limits in (0, 90], safe_* >= 0, mass > 0,
//! Crr >= 0, recovery in [0, 1], speed > 0); else kInvalidArgument naming the field.
Status validate_terrain_limits(const VehicleParams& params);

//! The vehicle's attitude on the ground for a heading: signed pitch along it (positive climbing)
//! and roll across it (>= 0) [deg].
struct Attitude {
  double pitch_deg{0.0};
  double roll_deg{0.0};
};

/**
 * The direction-aware speed rule: 0 when the attitude climbs beyond max_climb_deg, descends beyond
 * max_descent_deg or rolls beyond max_roll_deg (the vehicle refuses that heading), else
 * speed_on_slope_mps(|pitch|), the speed the planner's time objective assumes for the move [m/s].
 */
double speed_on_attitude_mps(const Attitude& attitude, const VehicleParams& params);

/**
 * Ground height and slope under the vehicle, bilinear in the layers `elevation` [m] and `slope`
 * [deg] of a LayeredGrid when they exist (a missing slope layer is derived from elevation as the
 * terrain pipeline does, grid::compute_slope_deg); without them the ground is flat at z = 0.
 * NaN cells read as 0 / flat.
 */
class TerrainSampler {
 public:
  TerrainSampler() = default;
  explicit TerrainSampler(const grid::LayeredGrid& layers);
  bool has_elevation() const { return !elevation_.empty(); }
  bool has_slope() const { return !slope_.empty(); }
  double elevation_m(const Position& p) const;
  double slope_deg(const Position& p) const;
  /**
   * Pitch and roll at `p` heading `heading_rad`: central differences of the bilinear elevation
   * half a cell ahead and behind, and half a cell either side (flat without elevation).
   */
  Attitude attitude(const Position& p, double heading_rad) const;

 private:
  double bilinear(const std::vector<float>& layer, const Position& p) const;
  grid::GridGeometry geometry_;
  std::vector<float> elevation_;
  std::vector<float> slope_;
};

}  // namespace ridgeline::planning
