#pragma once

#include <algorithm>
#include <cmath>
#include <string>

#include "ridgeline/grid/EnumNames.hpp"
#include "ridgeline/grid/TypeDefs.hpp"

namespace ridgeline::planning {

using grid::Position;

//! How a moving obstacle moves (Chen et al., Vehicles 2025, Sec. 4.2).
enum class MotionModel {
  kConstantVelocity,  //!< straight from `from` in the direction of `to`, forever
  kReciprocal,        //!< back and forth on the segment from `from` to `to` (the paper's main model)
  kSinusoidal,        //!< back and forth along from->to with a sideways sine offset (erratic motion)
};

//! "constant_velocity", "reciprocal", "sinusoidal".
const char* to_string(MotionModel model);
const EnumNames<MotionModel>& motion_model_names();
Expected<MotionModel> motion_model_from_string(const std::string& word);

/**
 * A disc obstacle moving by a deterministic model, a function of time only: position(t) and
 * velocity(t) are closed forms, so a run is repeatable bit for bit. Moving obstacles do not
 * interact with static ones or with each other.
 */
struct MovingObstacle {
  int id{0};
  MotionModel model{MotionModel::kReciprocal};
  //! Start point and the point that sets the direction (and for reciprocal/sinusoidal, the far end) [m].
  Position from{0.0, 0.0};
  Position to{1.0, 0.0};
  //! Speed along the base line from->to [m/s] (the paper uses 0.5 to 1.0).
  double speed_mps{0.8};
  //! Radius of the obstacle's disc [m].
  double radius_m{0.5};
  //! Sinusoidal only: sideways amplitude [m] and wavelength along the base line [m].
  double amplitude_m{1.0};
  double wavelength_m{6.0};
  //! Time offset: the obstacle is where it would be `phase_s` seconds into its motion at t = 0 [s].
  double phase_s{0.0};

  Position position(double t_s) const;
  Position velocity(double t_s) const;
};

/**
 * A weaving obstacle's path as its track has fitted it (ObstacleTracker::Track::weave): the point s
 * along `axis` from `origin` lies lateral_m(s) = c + d s + a sin(k s) + b cos(k s) to the left of
 * the axis, the shape MotionModel::kSinusoidal moves along whichever way it goes. None (axis zero)
 * until a path fits.
 */
struct WeavePath {
  Position origin{Position::Zero()};
  Position axis{Position::Zero()};  //!< unit, or zero: no fit
  double k_radpm{0.0};              //!< 2 pi / wavelength [rad/m]
  double a_m{0.0};
  double b_m{0.0};
  double c_m{0.0};
  double d{0.0};      //!< the axis's tilt against the path's line
  double rms_m{0.0};  //!< the fit's RMS residual across the axis [m]

  bool fitted() const { return axis.squaredNorm() > 0.0; }
  //! How far along the axis `p` lies [m].
  double along_m(const Position& p) const { return axis.dot(p - origin); }
  //! How far `p` lies to the left of the axis [m].
  double across_m(const Position& p) const { return Position(-axis.y(), axis.x()).dot(p - origin); }
  double lateral_m(double s) const { return c_m + d * s + a_m * std::sin(k_radpm * s) + b_m * std::cos(k_radpm * s); }
  //! d lateral_m / d s at s.
  double slope(double s) const { return d + k_radpm * (a_m * std::cos(k_radpm * s) - b_m * std::sin(k_radpm * s)); }
  //! The path's point at s along the axis.
  Position at(double s) const { return origin + s * axis + lateral_m(s) * Position(-axis.y(), axis.x()); }
  double amplitude_m() const { return std::sqrt(a_m * a_m + b_m * b_m); }
  //! At most how far the path over `length_m` along the axis strays from its chord [m]: its
  //! curvature's bound (a k^2) times length^2 / 8, and never more than twice the amplitude.
  double chord_deviation_m(double length_m) const {
    const double amp = amplitude_m();
    return std::min(2.0 * amp, amp * k_radpm * k_radpm * length_m * length_m / 8.0);
  }
};

//! Squared distance from `p` to the segment from `a` along `d`, whose squared length is `dd` [m^2].
inline double squared_distance_to_segment(const Position& p, const Position& a, const Position& d, double dd) {
  const double t = dd > 0.0 ? std::clamp((p - a).dot(d) / dd, 0.0, 1.0) : 0.0;
  return (p - (a + t * d)).squaredNorm();
}

/**
 * Where a moving obstacle may be at one instant, as the planner predicts it: within radius_m of the
 * segment from `a` to `b`. With a == b it is a disc (one predicted position); predict_regions()
 * makes segments that span its possible motions: from going on straight to going on along the arc
 * of its turn rate, and from going on to having turned back at once. radius_m includes the widening
 * for the track's uncertainty.
 */
struct PredictedObstacle {
  Position a{Position::Zero()};
  Position b{Position::Zero()};
  double radius_m{0.0};
  //! The margin to keep from the region [m] (SafetyParams::moving_margin_m, or less for a region
  //! that is only possible).
  double margin_m{0.0};

  //! Distance from `p` to the region (negative inside it) [m]. Inline: the safety filter's inner loop.
  double gap_m(const Position& p) const { return std::sqrt(squared_distance_to_segment(p)) - radius_m; }
  //! Squared distance from `p` to the segment from a to b [m^2].
  double squared_distance_to_segment(const Position& p) const {
    const Position d = b - a;
    return planning::squared_distance_to_segment(p, a, d, d.squaredNorm());
  }
};

//! Time and distance of the closest approach of two points moving at constant velocity.
struct ClosestApproach {
  double time_s{0.0};      //!< in [0, horizon]
  double distance_m{0.0};  //!< between the two points at that time
};

/**
 * Closest approach within [0, horizon_s] of two points whose relative position is `rel_position`
 * (other minus self) [m] and relative velocity `rel_velocity` [m/s].
 */
ClosestApproach closest_approach(const Position& rel_position, const Position& rel_velocity, double horizon_s);

}  // namespace ridgeline::planning
