#pragma once
// The dynamic window approach (Fox, Burgard and Thrun 1997) as a reference local planner: the
// simulation's `mode: dwa` follows the A* sub-goals with it instead of the potential field.

#include <vector>

#include "ridgeline/planning/MovingObstacle.hpp"
#include "ridgeline/planning/StaticField.hpp"
#include "ridgeline/planning/Vehicle.hpp"

namespace ridgeline::planning {

struct DwaParams {
  //! Speeds and turn rates sampled across the dynamic window (each at least 2).
  int speed_samples{7};
  int turn_samples{15};
  //! Weights of the objective G = a heading + b clearance + c velocity (each term in [0, 1]).
  double heading_weight{0.8};
  double clearance_weight{0.4};
  double velocity_weight{0.3};
  //! The clearance term saturates at this distance along the arc [m].
  double clearance_cap_m{1.5};
  //! Arcs are held this long: the safety filter's rollout times up to it (Fox et al.'s short
  //! horizon; a longer one finds every arc inadmissible among crossing obstacles) [s].
  double horizon_s{2.5};
};

/**
 * Chooses a speed and a turn rate in the dynamic window (the speeds and turn rates reachable
 * within one step by the vehicle's acceleration and its limits), each held as an arc over the
 * rollout times, scored by Fox et al.'s objective: heading (how straight the arc's end faces the
 * target and how close its end comes to it), clearance (how far the arc runs before it would break
 * the static margin, capped: Fox et al.'s dist(v, w)) and velocity. An arc is admissible when the vehicle can stop,
 * braking at max_accel, before it would break the static margin (Fox et al.'s rule), and it keeps the moving margin to
 * the obstacles' predicted positions over the whole horizon; inside a margin already (the start), an arc that goes no
 * deeper counts. With no admissible arc, the one keeping the most of both margins is driven. Obstacles are given as
 * predicted positions at the rollout times, as for the safety filter.
 */
class DynamicWindow {
 public:
  DynamicWindow(const DwaParams& params, const VehicleParams& vehicle, const StaticField& field,
                double static_margin_m);

  /**
   * The command from `state` towards `target`: `times_s` are the rollout times after now (the
   * first one step dt_s), `predicted[k * regions + j]` where moving obstacle region j may be at
   * times_s[k] (`predicted` holds at least times_s.size() * regions; the rest, predictions beyond
   * the window's horizon, is ignored); `vmax` the speed limit here [m/s].
   */
  VehicleCommand plan(const VehicleState& state, const Position& target, double dt_s,
                      const std::vector<double>& times_s, const std::vector<PredictedObstacle>& predicted,
                      std::size_t regions, double vmax) const;

 private:
  DwaParams params_;
  VehicleParams vehicle_;
  const StaticField& field_;
  double static_margin_m_;
};

}  // namespace ridgeline::planning
