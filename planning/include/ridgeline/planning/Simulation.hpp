#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "ridgeline/grid/CostGrid.hpp"
#include "ridgeline/grid/Expected.hpp"
#include "ridgeline/grid/LayeredGrid.hpp"
#include "ridgeline/planning/DynamicWindow.hpp"
#include "ridgeline/planning/MovingObstacle.hpp"
#include "ridgeline/planning/ObstacleTracker.hpp"
#include "ridgeline/planning/PotentialField.hpp"
#include "ridgeline/planning/RoutePlanner.hpp"
#include "ridgeline/planning/SearchParams.hpp"
#include "ridgeline/planning/Vehicle.hpp"

namespace ridgeline::planning {

/**
 * The A*-APF fusion of Chen et al. (Vehicles 2025, Sec. 3.3 and 4), run as a closed-loop simulation:
 * the improved A* plans on the cost grid inflated by the vehicle's footprint and static margin, its
 * pruned inflection points become the APF's sub-goals in order, the APF (static repulsion from the
 * distance field, moving repulsion from current and predicted obstacle positions, attraction to the
 * active sub-goal) gives the vehicle its command, a safety filter keeps the margins, and a local
 * minimum triggers the paper's secondary planning.
 *
 * The goal-distance factor |rho|^n of the improved APF (rho to the active sub-goal) applies to the
 * static obstacles; moving obstacles are repelled with the traditional form, since with the factor
 * their repulsion would vanish at every sub-goal, just where an obstacle may be crossing.
 */
enum class LocalMode {
  kFusion,   //!< A* sub-goals + APF + secondary planning (the paper's method)
  kApfOnly,  //!< the APF attracted by the goal alone: no global plan, no secondary planning
  //! A* sub-goals + the dynamic window approach (Fox et al. 1997) + secondary planning: a reference
  //! local planner on the same grid, obstacles and margins (no safety filter: DWA keeps them itself)
  kDwa,
};

//! "fusion", "apf", "dwa".
const char* to_string(LocalMode mode);
const EnumNames<LocalMode>& local_mode_names();
Expected<LocalMode> local_mode_from_string(const std::string& word);

/**
 * Which equations the local planner runs. kDefault: the paper's method with the decisions recorded
 * here (attraction towards a look-ahead point on the route and saturated, the goal factor
 * saturated and on static obstacles only, a stronger field and a threat term for moving
 * obstacles, the mark ahead of the vehicle, the normalised exp weight, the safety filter).
 * kPaper: the equations as printed (paper_profile()).
 */
enum class ApfProfile { kDefault, kPaper };

//! "default", "paper".
const char* to_string(ApfProfile profile);
const EnumNames<ApfProfile>& apf_profile_names();
Expected<ApfProfile> apf_profile_from_string(const std::string& word);

struct FusionParams {
  //! Distance at which the active sub-goal counts as reached and the next one becomes active [m].
  double subgoal_radius_m{1.0};
  //! Distance to the final goal at which the run has reached it [m].
  double goal_tolerance_m{0.3};
  //! The attraction pulls towards a point this far ahead on the route segment leading to the
  //! active sub-goal (never past it), so the vehicle returns to its route after an avoidance; 0
  //! pulls straight at the sub-goal as in the paper [m].
  double route_lookahead_m{2.5};
  //! The planning grid is inflated by footprint + static margin + this [m].
  double plan_clearance_extra_m{0.4};
  //! Local minimum: the distance to the active sub-goal has not improved by min_progress_m over
  //! stagnation_window_s, or over stagnation_window_avoiding_s while a moving obstacle is being
  //! avoided (waiting for one to pass is not a local minimum; one that blocks the way for long is).
  double stagnation_window_s{4.0};
  double stagnation_window_avoiding_s{12.0};
  double min_progress_m{0.5};
  //! Secondary planning: at most this many replans; 0 disables secondary planning.
  int max_replans{6};
  /**
   * The stagnation point is marked as a lethal disc of this radius in the planning grid. It is
   * centred mark_ahead_m ahead of the vehicle towards its active sub-goal: marking the cell the
   * vehicle stands on would also block the start of the new search (decision recorded here, the
   * paper says "mark its current position"). When a new mark closes every route to the goal it is
   * dropped again and the replan made without it (event status "found_without_mark") [m].
   */
  double mark_radius_m{1.0};
  double mark_ahead_m{1.5};
  //! A local minimum is reported as "oscillation" when the vehicle drove more than this many times
  //! min_progress_m over the window, else as "no_progress" [dimensionless, >= 1].
  double oscillation_factor{3.0};
  //! Towards the final goal the speed is capped so that braking at this fraction of
  //! vehicle.max_accel_mps2 stops at the goal: v <= sqrt(2 f a d) [dimensionless, (0, 1]].
  double goal_braking_fraction{0.5};
};

struct SafetyParams {
  //! Required gap between the footprint and any static obstacle / any moving obstacle's disc [m].
  double static_margin_m{0.5};
  double moving_margin_m{1.0};
  //! Threat detection: closest approach of the vehicle and an obstacle (both at their current
  //! velocities) within this horizon closer than radius + footprint + moving margin + threat_buffer_m.
  double threat_horizon_s{4.0};
  double threat_buffer_m{0.5};
  /**
   * Safety filter: the APF's command is rolled out over filter_horizon_s with the vehicle model,
   * three ways: holding the command, holding it for one step then braking, and turning on the spot
   * first then driving. If all break a margin (against the predicted obstacles), the closest of a
   * fan of alternative headings and speeds whose rollout keeps them is driven instead; if none does,
   * the one that first never
   * touches a static obstacle, then never touches a moving one, then keeps the static margin, then
   * keeps the most moving margin.
   */
  bool safety_filter{true};
  double filter_horizon_s{4.0};
  double filter_step_s{0.25};
  /**
   * How the safety filter predicts the moving obstacles over its horizon: by extrapolating their
   * current velocity (what a vehicle that only measures them can do; the default), or from their
   * true motion models (known, as in the paper's simulation: an oracle). The velocity is the
   * Kalman filter's estimate with sensing.observed (the default), else the true one.
   */
  bool predict_with_model{false};
  /**
   * Without the motion models: an obstacle may also turn back at any moment (reciprocal ones do, and
   * a vehicle that only measures them cannot tell when), so its prediction at time t ahead covers
   * the segment from going on at its velocity to having turned back at once. Off: the one position
   * its velocity gives.
   */
  bool predict_turn_back{true};
  /**
   * Without the motion models: an obstacle whose direction of motion has been turning (over the
   * last kTurnBaselineS, at most 1 rad/s counted) may keep turning, so where it goes on covers the
   * segment from straight on to along that arc.
   */
  bool predict_turn_rate{true};
  //! The margin kept from where such an obstacle may be had it turned back [m]; moving_margin_m is
  //! kept from where it goes on. At or above moving_margin_m: the moving margin from the whole segment.
  double turn_back_margin_m{1.0};
  /**
   * With sensing.observed and without the models: the prediction widens by this many standard
   * deviations of the track's position, plus as many of its velocity times the time ahead.
   */
  double prediction_sigmas{0.5};
  /**
   * Observed, without the models: an obstacle whose track has swayed across its main direction of
   * motion (over the last seconds) may be anywhere across that band when it gets there, so a third
   * region spans the band at the point its speed along that direction gives, kept weave_margin_m from.
   */
  bool predict_weave{true};
  double weave_margin_m{0.75};
  /**
   * Observed, without the models: where a track has been seen to turn back (its turning points,
   * ObstacleTracker::Track::turn_points), an obstacle heading for one is predicted to turn back
   * there again, and a fourth region at where that puts it is kept moving_margin_m from (the
   * turn-back region, kept only turn_back_margin_m from, covers turning back anywhere else).
   */
  bool predict_turn_points{true};
  /**
   * With predict_turn_points: a track seen to turn back at two places at least 2 m apart, lying
   * between them (within its sway and 1 m of their line) and moving along them, patrols between
   * them. It turns back at the end it heads for and nowhere else: the turn-back region is left
   * out, and the turning-point region follows their line, widened across it by the track's sway.
   */
  bool predict_patrol{true};
  /**
   * Observed, without the models: a track whose path fits a sinusoid across a line
   * (ObstacleTracker::Track::weave) is predicted along that path: going on along it at its speed
   * along the line (and at a patrol's ends, back along it), kept moving_margin_m from, in place of
   * going on straight and of the band of its sway.
   */
  bool predict_weave_path{true};
  //! The filter keeps the margins plus this much, for what happens between its rollout points [m].
  double filter_buffer_m{0.1};
  /**
   * Room from the moving obstacles the filter prefers beyond margin + buffer, when some command
   * keeps it: first the closest command (the desired one, else the fan's cheapest) that keeps
   * this much more from their predicted regions; only when none does, the closest that keeps
   * margin + buffer. Not a margin: where there is no such room, nothing changes. It keeps a
   * prediction's error short of the margin where there is room (0: the closest safe command,
   * hugging margin + buffer). The desired command is judged by the moving obstacles alone (static
   * ones are known exactly, and a passage narrower than the room must not stop the vehicle); an
   * alternative taken for the room must keep as much more from the static obstacles too [m].
   */
  double filter_comfort_m{0.3};
  //! A rollout's "turn on the spot first" continuation stands still while the heading is further
  //! than this from the command [rad, in (0, pi]] (scene key filter_turn_gate_deg, default 30 deg).
  double filter_turn_gate_rad{3.14159265358979323846 / 6.0};
  //! The fan of alternative commands: this many headings evenly around the desired one (an even
  //! number in [4, 64]), each at four speeds (the desired one, half and full speed, stop).
  int filter_fan_headings{16};
};

//! The longest simulation step validate() accepts [s]: beyond it a step jumps past obstacles.
inline constexpr double kMaxDtS = 10.0;

struct SimulationParams {
  //! Simulation step, in (0, kMaxDtS] [s].
  double dt_s{0.1};
  double max_time_s{300.0};
  LocalMode mode{LocalMode::kFusion};
  //! kPaper also repels moving obstacles with the static field's equation (variant, |rho|^n) and
  //! drops the threat term; set it through paper_profile(), which sets the parameters too.
  ApfProfile profile{ApfProfile::kDefault};
  //! The global planner; defaults to the paper's choice, the improved exponential-weighted A*.
  SearchParams search{[] {
    SearchParams p;
    p.algorithm = Algorithm::kImprovedExpWeighted;
    return p;
  }()};
  ApfParams apf{};
  FusionParams fusion{};
  SafetyParams safety{};
  //! How the planner knows the moving obstacles: observed by a sensor and tracked by a
  //! constant-velocity Kalman filter (sensing.observed, the default), or exactly. Clearances, margins and
  //! collisions are always judged on the true positions.
  SensingParams sensing{};
  //! mode dwa: the dynamic window's sampling and objective.
  DwaParams dwa{};
  VehicleParams vehicle{};
  /**
   * Plan direction-aware (TerrainCost on the scene's `elevation` layer, flat without one) with the
   * vehicle's climb, descent and roll limits, and drive by them on terrain with elevation: the
   * speed for a heading is speed_on_attitude_mps (the pitch along it sets the speed, as the time
   * objective assumes; beyond a limit the vehicle brakes), and the local planner steers to the
   * nearest heading within the limits. Also implied by an objective other than distance. The
   * vehicle's dynamics are not planned for: on a route that zigzags cell by cell up a slope it
   * cannot follow the zigzag and passes the climb limit while it weaves (docs/direction-aware-planning.md).
   */
  bool direction_aware{false};
};

/**
 * `params` with the paper's equations as printed (Chen et al. 2025, Sec. 2.2-3.3): profile kPaper,
 * attraction to the current sub-goal without saturation (fusion.route_lookahead_m = 0,
 * apf.attraction_saturation_m = 0), the literal |rho|^n (apf.goal_factor_saturation_m = 0) on
 * static and moving obstacles alike with one gain and radius (k_rep_moving = k_rep,
 * moving_influence_radius_m = influence_radius_m), no threat term, secondary planning marking the
 * current position (fusion.mark_ahead_m = 0), the literal exp(h) weight of the search, and the
 * margins kept by the repulsive field alone (no safety filter). F_rep2 is the gradient's form,
 * (n/2) k_rep (1/q - 1/lambda)^2 |rho|^(n-1), not the printed one that drops the square and n.
 */
SimulationParams paper_profile(SimulationParams params = {});

//! Checks every parameter's range; the Error names the parameter.
Status validate(const SimulationParams& params);
//! Whether a run with `params` drives through the safety filter: on, and not mode dwa (whose
//! dynamic window keeps the margins itself).
bool uses_safety_filter(const SimulationParams& params);

struct SimulationScene {
  grid::CostGrid grid;
  //! Optional `elevation` [m] / `slope` [deg] layers on the grid's geometry; empty for a flat map.
  grid::LayeredGrid layers;
  Position start{0.0, 0.0};
  Position goal{0.0, 0.0};
  //! Initial heading; NaN faces the first sub-goal (or the goal) [rad].
  double start_heading_rad{std::numeric_limits<double>::quiet_NaN()};
  std::vector<MovingObstacle> moving_obstacles;
};

enum class RunStatus { kRunning, kReached, kUnreachable, kCollision, kTimeout };
//! "running", "reached", "unreachable", "collision", "timeout".
const char* to_string(RunStatus status);

enum class DriveMode { kTracking, kAvoiding, kReplanning };
//! "tracking", "avoiding", "replanning".
const char* to_string(DriveMode mode);

//! One row of the trajectory: the state at time t and what the planner did from it.
struct TrajectorySample {
  double t_s{0.0};
  VehicleState state;
  int subgoal{0};                //!< index into the current plan's waypoints
  double clearance_static_m{0};  //!< footprint to the nearest static obstacle (cell square or map edge)
  double clearance_moving_m{0};  //!< footprint to the nearest moving disc (+inf with none)
  DriveMode mode{DriveMode::kTracking};
};

struct ObstacleSample {
  double t_s{0.0};
  int id{0};
  Position position{0.0, 0.0};
  double radius_m{0.0};
};

enum class EventType {
  kSubgoalReached,
  kLocalMinimum,
  kReplan,
  kMarginViolation,
  kCollision,
  kGoalReached,
  //! The run starts inside a margin: not a violation until the vehicle has left that margin once.
  kStartInMargin,
};
//! "subgoal_reached", "local_minimum", "replan", "margin_violation", "collision", "goal_reached",
//! "start_in_margin".
const char* to_string(EventType type);

struct Event {
  double t_s{0.0};
  EventType type{EventType::kSubgoalReached};
  Position position{0.0, 0.0};  //!< the vehicle's position
  //! subgoal_reached: its index; replan: the replan's number (1, 2, ...); moving margin/collision: obstacle id; else
  //! -1.
  int index{-1};
  //! margin_violation / start_in_margin / collision: "static" or "moving"; local_minimum: "no_progress" or
  //! "oscillation"; replan: "found" or the planner's status.
  std::string kind;
  //! margin_violation / start_in_margin / collision: the clearance [m]; local_minimum: progress over the window [m].
  double value{0.0};
  //! margin_violation and collision with the safety filter on: how long the filter had found no command keeping
  //! every margin over its horizon when the vehicle entered it (0: its last command was predicted to keep them,
  //! so the prediction erred); -1 without a filter [s].
  double filter_unsafe_s{-1.0};
};

struct RunMetrics {
  RunStatus status{RunStatus::kRunning};
  std::string reason;  //!< why the run ended, in words
  double time_s{0.0};
  double time_to_goal_s{-1.0};  //!< -1 when not reached
  double path_length_m{0.0};
  double path_length_3d_m{0.0};
  double min_clearance_static_m{std::numeric_limits<double>::infinity()};
  double min_clearance_moving_m{std::numeric_limits<double>::infinity()};
  int replans{0};
  int local_minima{0};
  int margin_violations{0};
  int steps{0};
  int filter_overrides{0};  //!< steps where the safety filter changed the APF's command
  //! Steps where the safety filter found no command keeping every margin and drove the least unsafe.
  int filter_unsafe_steps{0};
  //! Margin violations entered right after a command the safety filter predicted to keep every margin.
  int unforeseen_violations{0};
  //! Mean and worst wall time of one step (planning, not measuring or recording) [us].
  double step_compute_us{0.0};
  double step_compute_max_us{0.0};
};

struct SimulationResult {
  RunMetrics metrics;
  std::vector<TrajectorySample> trajectory;
  std::vector<ObstacleSample> obstacles;
  std::vector<Event> events;
  GlobalPlan plan;                  //!< the first plan (kApfOnly: the straight line start -> goal)
  std::vector<GlobalPlan> replans;  //!< the secondary plans, in order
};

/**
 * The closed loop. create() checks the parameters and the scene (start and goal inside the grid and
 * not in a lethal cell) and plans the first global path; step() advances one dt; run() steps until
 * the run ends (reached, unreachable, collision or timeout) and returns everything as data.
 * Deterministic: the same scene and parameters give the same trajectory bit for bit (only the
 * step_compute timings vary). Not thread-safe; one Simulation per thread.
 */
class Simulation {
 public:
  static Expected<Simulation> create(SimulationScene scene, const SimulationParams& params);
  ~Simulation();
  Simulation(Simulation&&) noexcept;
  Simulation& operator=(Simulation&&) noexcept;

  //! Advances one step; returns false once the run has ended.
  bool step();
  //! Steps to the end and returns the result (moved out of the simulation).
  SimulationResult run();

  const SimulationResult& result() const;
  const VehicleState& state() const;
  bool finished() const;

 private:
  struct Impl;
  explicit Simulation(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace ridgeline::planning
