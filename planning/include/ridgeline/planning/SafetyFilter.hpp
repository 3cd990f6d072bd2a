#pragma once

#include <array>
#include <cstdint>
// The simulation's safety filter (SafetyParams::safety_filter) on its own: a command is kept only
// when rolling it out over a short horizon keeps the margins; else the closest command that does.

#include <vector>

#include "ridgeline/planning/Simulation.hpp"
#include "ridgeline/planning/StaticField.hpp"
#include "ridgeline/planning/Vehicle.hpp"

namespace ridgeline::planning {

//! How fast the vehicle may go on a step of `dt_s` from state `s` under command `c` [m/s]: the
//! terrain's speed rule, which the filter's rollouts drive by (the simulation's own).
class SpeedRule {
 public:
  virtual ~SpeedRule() = default;
  virtual double limit(const VehicleState& s, const VehicleCommand& c, double dt_s) const = 0;
};

//! What the planner knows of a moving obstacle now: the truth, or a track's estimate.
struct ObstacleEstimate {
  Position position{Position::Zero()};
  Position velocity{Position::Zero()};
  double turn_rate_rps{0.0};       //!< turn_rate() of its velocity
  double position_sigma_m{0.0};    //!< 0 when known exactly
  double velocity_sigma_mps{0.0};  //!< 0 when known exactly
  double radius_m{0.0};
  //! The track's sway (ObstacleTracker::Track::sway): its main direction of motion (zero: none)
  //! and the band across it, from the present position [m].
  Position sway_axis{Position::Zero()};
  double sway_low_m{0.0};
  double sway_high_m{0.0};
  //! Where the track has been seen to turn back (ObstacleTracker::Track::turn_points).
  std::array<Position, 2> turn_points{Position::Zero(), Position::Zero()};  // Eigen leaves {} uninitialised
  int turn_point_count{0};
  double turn_speed_mps{0.0};  //!< ObstacleTracker::Track::turn_speed_mps
  WeavePath weave{};           //!< ObstacleTracker::Track::weave
};

//! The regions predict_regions() writes per obstacle: 1, plus 1 with predict_turn_back, plus 1 with
//! predict_weave, plus 1 with predict_turn_points.
int regions_per_obstacle(const SafetyParams& params);

/**
 * Where an obstacle may be `tau_s` ahead without its motion model (SafetyParams::predict_turn_back,
 * turn_back_margin_m, predict_turn_rate, prediction_sigmas, predict_weave, weave_margin_m): out[0]
 * from going on straight to going on along the arc of its turn rate (at most 1 rad/s), kept
 * moving_margin_m from; with predict_turn_back, next, from going on to having turned back at once,
 * kept the smaller of turn_back_margin_m and moving_margin_m from; with predict_weave, last, across
 * the band of its sway where its speed along the sway's axis takes it, kept weave_margin_m from (an
 * empty region, radius -infinity, when the estimate has no sway); with predict_turn_points, last,
 * where turning back at the known turning point it heads for puts it, kept moving_margin_m from
 * (empty until it would have got there, or with no such point). All widened by prediction_sigmas
 * x (position sigma + tau_s x velocity sigma). With predict_weave_path and a fitted weave path
 * (ObstacleEstimate::weave), going on, turning back and the turning points follow that path instead
 * (chords of its stretches, widened by how far it strays from them and by the fit's residual) and
 * the weave region is empty. Writes regions_per_obstacle(params) regions.
 */
void predict_regions(const ObstacleEstimate& obstacle, double tau_s, const SafetyParams& params,
                     PredictedObstacle* out);
/**
 * How much farther than going on at its speed, kept moving_margin_m from, predict_regions() can
 * reach from the obstacle `tau_s` ahead [m]: the widening by the track's uncertainty, the band of
 * its sway with what its margin adds, a patrol's speed at its last turn beyond the estimate's, and
 * a weave path's amplitude both ways (0 with predict_with_model). For telling which obstacles a
 * rollout can meet.
 */
double prediction_widening_m(const ObstacleEstimate& obstacle, double tau_s, const SafetyParams& params);

//! The same at `count` times: the regions at taus_s[k] from out[k * stride] on (the obstacle's
//! heading and its sine and cosine computed once).
void predict_regions(const ObstacleEstimate& obstacle, const double* taus_s, std::size_t count, std::size_t stride,
                     const SafetyParams& params, PredictedObstacle* out);

/**
 * Rolls a command out over SafetyParams::filter_horizon_s (the first step of dt_s exactly as the
 * vehicle will take it, then steps of filter_step_s) against the static field and the moving
 * obstacles' predicted positions, and keeps it when every point keeps footprint + margin +
 * filter_buffer_m from both. A command that is not safe held may still be safe held for one step
 * and then braked, or turned on the spot first (until within filter_turn_gate_rad) and then driven;
 * else the fan (filter_fan_headings headings x 4 speeds) is tried, cheapest deviation first. The
 * desired command, then the fan, are tried first keeping filter_comfort_m more from the moving
 * obstacles' regions (the comfort pass, when some are near), then without (the closest safe
 * command); when none is safe, the least unsafe by a fixed order (never touch a static obstacle, then a moving one,
 * then keep the static margin, then the moving margin, then end as far out of the static buffer as
 * possible, then keep as much of the moving margin as possible).
 */
class SafetyFilter {
 public:
  //! `params` (its safety, vehicle and dt_s), `field` and `speed` must outlive the filter.
  SafetyFilter(const SimulationParams& params, const StaticField& field, const SpeedRule& speed);

  //! The number of rollout points, and the time of point k after now: dt_s + k filter_step_s [s].
  int steps() const { return steps_; }
  double time_of(int k) const;
  //! time_of(k) for every k < steps() [s].
  const std::vector<double>& times() const { return times_; }

  /**
   * The moving obstacles the next filter() must keep clear of: predicted[k * n + j] is where
   * obstacle j may be at time_of(k), for n = predicted.size() / steps() obstacles. Copied; no
   * allocation once the vector has grown.
   */
  void set_obstacles(const std::vector<PredictedObstacle>& predicted);

  /**
   * The command to drive from `state`: `desired` (perhaps braked or turned first) when safe, else
   * the closest safe one, else the least unsafe. `vmax` is the speed limit at the vehicle's
   * position whatever the heading (the fan's top speed) [m/s]. `overridden` tells whether the
   * result differs from `desired`.
   */
  VehicleCommand filter(const VehicleState& state, const VehicleCommand& desired, double vmax, bool& overridden);

  //! Whether the last filter() found the desired command unsafe because of a moving obstacle, or
  //! left it, safe, for the comfort room from one (the vehicle is yielding to one, which is
  //! waiting, not a local minimum).
  bool yielded_to_moving() const { return yielded_to_moving_; }

  //! Whether the last filter() found a command that keeps every margin (with the buffer) over the
  //! horizon; false when it fell back to the least unsafe one.
  bool found_safe() const { return found_safe_; }

  //! Margin slacks over a rollout (negative: a margin, with the filter's buffer, would be broken) [m].
  struct Slack {
    double static_m;
    double moving_m;
    //! The static slack at the rollout's last point: where it leaves the vehicle.
    double static_end_m{0.0};
    bool safe() const { return static_m >= 0.0 && moving_m >= 0.0; }
  };
  //! The slacks of holding `command` from `state` over the whole horizon (for tests and reports).
  Slack hold_slack(const VehicleState& state, const VehicleCommand& command) const;
  //! hold_slack(state, command).safe(), by the decision alone (how the fan's first pass tests its
  //! candidates: only the regions and cells that can break a margin are measured).
  bool hold_is_safe(const VehicleState& state, const VehicleCommand& command) const;

 private:
  enum class Continuation { kHold, kBrake, kTurnThenGo };
  struct FanCandidate {
    double cost;
    VehicleCommand command;
  };
  //! The order's keys, compared one after the other (better()); the first four never rise as a
  //! rollout goes on.
  std::array<double, 6> order_keys(const Slack& s) const;
  bool better(const Slack& a, const Slack& b) const;
  //! Whether a rollout whose slacks so far are `partial` cannot end better() than `bound`.
  bool cannot_beat(const Slack& partial, const Slack& bound) const;
  //! The rollout's slacks over the whole horizon; with kDecide, only whether it is safe
  //! (Slack::safe() as without; the values are not the minima): it looks only at the regions and
  //! cells that can break a margin, and stops at the first breach. With a `bound`, a whole rollout
  //! that cannot_beat() it stops, and gives slacks of -infinity.
  template <bool kDecide>
  Slack rollout(const VehicleState& state, const VehicleCommand& command, Continuation how,
                const Slack* bound = nullptr) const;
  //! The best of the command's continuations by better(), rolled out whole (`command` becomes the
  //! chosen one's first step).
  Slack best_continuation(const VehicleState& state, VehicleCommand& command, const Slack* bound = nullptr) const;
  //! Whether some continuation of `command` is safe (the first safe of hold, brake, turn first;
  //! `command` becomes its first step): best_continuation(state, command).safe(), for less work.
  //! `held_breaks_moving`, when given, tells whether holding the command breaks a moving margin at
  //! the first point where it breaks any.
  bool safe(const VehicleState& state, VehicleCommand& command, bool* held_breaks_moving = nullptr) const;
  //! Fills fan_ for `desired`, cheapest deviation first; returns its size.
  std::size_t build_fan(const VehicleCommand& desired, double vmax);
  //! Selects, for every rollout point, the regions that can be the nearest to a rollout from `state`
  //! (for whole rollouts).
  void select_near(const VehicleState& state) const;
  //! Selects, for every rollout point, the regions that can break a margin there (for deciding).
  void select_danger(const VehicleState& state) const;

  const SimulationParams& params_;
  const StaticField& field_;
  const SpeedRule& speed_;
  int steps_{1};
  std::vector<double> times_;
  std::size_t obstacles_{0};
  std::vector<PredictedObstacle> predicted_;
  // A region as the rollout's inner loop reads it: the segment from a along d (dd = |d|^2, as
  // PredictedObstacle::squared_distance_to_segment computes them) and its bounding circle.
  struct NearRegion {
    Position a;
    Position d;
    double dd;
    Position mid;
    double half_m;  // half the segment's length, rounded up [m]
    double radius_m;
    double margin_m;
    //! Beyond this distance the region leaves a point's moving slack non-negative [m].
    double breaks_within_m;
    //! Whether `p` is certainly farther than `reach_m` from the segment (outside its bounding circle).
    bool beyond(const Position& p, double reach_m) const {
      const double circle_m = reach_m + half_m + 1e-9;
      return (p - mid).squaredNorm() > circle_m * circle_m;
    }
    //! PredictedObstacle::squared_distance_to_segment, to the bit [m^2].
    double squared_distance(const Position& p) const { return squared_distance_to_segment(p, a, d, dd); }
  };
  NearRegion near_region(const PredictedObstacle& o) const;
  // The regions a rollout from `origin` must look at, per point: regions[begin[k] .. begin[k + 1])
  // at point k, which is at most reach_m[k] from the origin. A cache, rebuilt when the state or the
  // obstacles change.
  struct RegionLists {
    std::vector<NearRegion> regions;
    std::vector<std::size_t> begin;
    std::vector<double> reach_m;
    VehicleState origin{};
    bool valid{false};
  };
  //! Whether `lists` must be rebuilt for `state`; if so, empties them and sets their reach.
  bool restart(RegionLists& lists, const VehicleState& state) const;
  // The regions that can be the nearest (select_near): a region whose gap from the origin exceeds
  // another's by more than twice the distance the vehicle can drive by then is never the nearest,
  // so skipping it changes no slack.
  mutable RegionLists near_;
  // The regions that can break the moving margin (select_danger).
  mutable RegionLists danger_;
  mutable std::vector<double> near_gap_;  // scratch: each region's gap less its margin at the origin
  //! (cos, sin) of `heading_rad`, from a small cache: the rollouts from one state turn through the
  //! same headings, to the bit.
  Position direction(double heading_rad) const;
  struct Direction {
    std::uint64_t heading_bits;
    Position dir;
  };
  mutable std::array<Direction, 64> directions_;
  std::vector<FanCandidate> fan_;  // kept between calls: no allocation per step
  bool yielded_to_moving_{false};
  bool found_safe_{true};
  // The comfort room (SafetyParams::filter_comfort_m) the rollouts at hand keep too: none, from the
  // moving obstacles, or from the static ones as well.
  enum class Room { kNone, kMoving, kMovingAndStatic };
  mutable Room room_{Room::kNone};
  //! Footprint + buffer + comfort room: what the region lists select by (a superset of what any
  //! pass needs) [m].
  double listed_moving_need_m() const;
  VehicleCommand last_{};  // the last command filter() returned
  bool has_last_{false};
};

}  // namespace ridgeline::planning
