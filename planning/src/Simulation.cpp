#include "ridgeline/planning/Simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "ridgeline/grid/DistanceTransform.hpp"
#include "ridgeline/grid/Units.hpp"
#include "ridgeline/planning/DynamicWindow.hpp"
#include "ridgeline/planning/PathPruning.hpp"
#include "ridgeline/planning/RoutePlanner.hpp"
#include "ridgeline/planning/RunMonitors.hpp"
#include "ridgeline/planning/SafetyFilter.hpp"
#include "ridgeline/planning/StaticField.hpp"

namespace ridgeline::planning {

const char* to_string(RunStatus status) {
  switch (status) {
    case RunStatus::kRunning:
      return "running";
    case RunStatus::kReached:
      return "reached";
    case RunStatus::kUnreachable:
      return "unreachable";
    case RunStatus::kCollision:
      return "collision";
    case RunStatus::kTimeout:
      return "timeout";
  }
  return "unknown";
}

const char* to_string(DriveMode mode) {
  switch (mode) {
    case DriveMode::kTracking:
      return "tracking";
    case DriveMode::kAvoiding:
      return "avoiding";
    case DriveMode::kReplanning:
      return "replanning";
  }
  return "unknown";
}

const char* to_string(EventType type) {
  switch (type) {
    case EventType::kSubgoalReached:
      return "subgoal_reached";
    case EventType::kLocalMinimum:
      return "local_minimum";
    case EventType::kReplan:
      return "replan";
    case EventType::kMarginViolation:
      return "margin_violation";
    case EventType::kStartInMargin:
      return "start_in_margin";
    case EventType::kCollision:
      return "collision";
    case EventType::kGoalReached:
      return "goal_reached";
  }
  return "unknown";
}

const char* to_string(LocalMode mode) {
  switch (mode) {
    case LocalMode::kApfOnly:
      return "apf";
    case LocalMode::kDwa:
      return "dwa";
    case LocalMode::kFusion:
      break;
  }
  return "fusion";
}

const EnumNames<LocalMode>& local_mode_names() {
  static const auto table = enum_names({LocalMode::kFusion, LocalMode::kApfOnly, LocalMode::kDwa});
  return table;
}

Expected<LocalMode> local_mode_from_string(const std::string& word) {
  return parse_enum(local_mode_names(), word, "mode");
}

const char* to_string(ApfProfile profile) { return profile == ApfProfile::kPaper ? "paper" : "default"; }

const EnumNames<ApfProfile>& apf_profile_names() {
  static const auto table = enum_names({ApfProfile::kDefault, ApfProfile::kPaper});
  return table;
}

Expected<ApfProfile> apf_profile_from_string(const std::string& word) {
  return parse_enum(apf_profile_names(), word, "profile");
}

SimulationParams paper_profile(SimulationParams p) {
  p.profile = ApfProfile::kPaper;
  p.fusion.route_lookahead_m = 0.0;      // attraction to the sub-goal itself
  p.apf.attraction_saturation_m = 0.0;   // F_att = k_att rho, unbounded
  p.apf.goal_factor_saturation_m = 0.0;  // the literal |rho|^n
  p.apf.k_rep_moving = p.apf.k_rep;      // one repulsive field for every obstacle
  p.apf.moving_influence_radius_m = p.apf.influence_radius_m;
  p.fusion.mark_ahead_m = 0.0;                // secondary planning marks the current position
  p.search.exp_weight = ExpWeight::kLiteral;  // exp(h), h in metres
  p.safety.safety_filter = false;             // the margins are the repulsive field's alone
  return p;
}

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

// A search radius in cells, clipped to the grid (equivalent: no cell lies farther away), so that
// plan_clearance_extra_m: 1e9 neither overflows the int nor makes the work grow with its square.
Error invalid(const std::string& what) { return Error{ErrorCode::kInvalidArgument, what}; }

bool positive(double v) { return std::isfinite(v) && v > 0.0; }
bool non_negative(double v) { return std::isfinite(v) && v >= 0.0; }

std::string fmt_position(const Position& p) {
  std::ostringstream s;
  s.precision(3);
  s << std::fixed << "(" << p.x() << ", " << p.y() << ")";
  return s.str();
}

}  // namespace

Status validate(const SimulationParams& p) {
  struct Check {
    bool ok;
    const char* what;
  };
  const Check checks[] = {
      {positive(p.dt_s) && p.dt_s <= kMaxDtS, "dt_s must be in (0, 10] s"},
      {positive(p.max_time_s), "max_time_s must be > 0"},
      {positive(p.apf.k_att), "apf.k_att must be > 0"},
      {non_negative(p.apf.k_rep), "apf.k_rep must be >= 0"},
      {positive(p.apf.influence_radius_m), "apf.influence_radius_m must be > 0"},
      {positive(p.apf.goal_exponent), "apf.goal_exponent must be > 0"},
      {non_negative(p.apf.attraction_saturation_m), "apf.attraction_saturation_m must be >= 0"},
      {non_negative(p.apf.goal_factor_saturation_m), "apf.goal_factor_saturation_m must be >= 0"},
      {non_negative(p.apf.k_rep_moving), "apf.k_rep_moving must be >= 0"},
      {positive(p.apf.moving_influence_radius_m), "apf.moving_influence_radius_m must be > 0"},
      {positive(p.fusion.subgoal_radius_m), "fusion.subgoal_radius_m must be > 0"},
      {positive(p.fusion.goal_tolerance_m), "fusion.goal_tolerance_m must be > 0"},
      {non_negative(p.fusion.route_lookahead_m), "fusion.route_lookahead_m must be >= 0"},
      {non_negative(p.fusion.plan_clearance_extra_m), "fusion.plan_clearance_extra_m must be >= 0"},
      {positive(p.fusion.stagnation_window_s), "fusion.stagnation_window_s must be > 0"},
      {p.fusion.stagnation_window_avoiding_s >= p.fusion.stagnation_window_s,
       "fusion.stagnation_window_avoiding_s must be >= fusion.stagnation_window_s"},
      {positive(p.fusion.min_progress_m), "fusion.min_progress_m must be > 0"},
      {p.fusion.max_replans >= 0 && p.fusion.max_replans <= 1000, "fusion.max_replans must be in [0, 1000]"},
      {positive(p.fusion.mark_radius_m), "fusion.mark_radius_m must be > 0"},
      {non_negative(p.fusion.mark_ahead_m), "fusion.mark_ahead_m must be >= 0"},
      {p.fusion.oscillation_factor >= 1.0 && std::isfinite(p.fusion.oscillation_factor),
       "fusion.oscillation_factor must be >= 1"},
      {p.fusion.goal_braking_fraction > 0.0 && p.fusion.goal_braking_fraction <= 1.0,
       "fusion.goal_braking_fraction must be in (0, 1]"},
      {non_negative(p.safety.static_margin_m), "safety.static_margin_m must be >= 0"},
      {non_negative(p.safety.moving_margin_m), "safety.moving_margin_m must be >= 0"},
      {non_negative(p.safety.threat_horizon_s), "safety.threat_horizon_s must be >= 0"},
      {non_negative(p.safety.threat_buffer_m), "safety.threat_buffer_m must be >= 0"},
      {positive(p.safety.filter_horizon_s), "safety.filter_horizon_s must be > 0"},
      {positive(p.safety.filter_step_s), "safety.filter_step_s must be > 0"},
      {non_negative(p.safety.filter_buffer_m), "safety.filter_buffer_m must be >= 0"},
      {non_negative(p.safety.filter_comfort_m), "safety.filter_comfort_m must be >= 0"},
      {non_negative(p.safety.prediction_sigmas), "safety.prediction_sigmas must be >= 0"},
      {non_negative(p.safety.turn_back_margin_m), "safety.turn_back_margin_m must be >= 0"},
      {non_negative(p.safety.weave_margin_m), "safety.weave_margin_m must be >= 0"},
      {p.safety.filter_turn_gate_rad > 0.0 && p.safety.filter_turn_gate_rad <= kPi,
       "safety.filter_turn_gate_rad must be in (0, pi]"},
      {p.safety.filter_fan_headings >= 4 && p.safety.filter_fan_headings <= 64 && p.safety.filter_fan_headings % 2 == 0,
       "safety.filter_fan_headings must be an even number in [4, 64]"},
      {p.dwa.speed_samples >= 2 && p.dwa.speed_samples <= 100, "dwa.speed_samples must be in [2, 100]"},
      {p.dwa.turn_samples >= 2 && p.dwa.turn_samples <= 200, "dwa.turn_samples must be in [2, 200]"},
      {non_negative(p.dwa.heading_weight) && non_negative(p.dwa.clearance_weight) &&
           non_negative(p.dwa.velocity_weight),
       "dwa weights must be >= 0"},
      {positive(p.dwa.clearance_cap_m), "dwa.clearance_cap_m must be > 0"},
      {positive(p.dwa.horizon_s), "dwa.horizon_s must be > 0"},
      {positive(p.sensing.range_m), "sensing.range_m must be > 0"},
      {positive(p.sensing.rate_hz) && p.sensing.rate_hz <= 1000.0, "sensing.rate_hz must be in (0, 1000]"},
      {non_negative(p.sensing.position_noise_m), "sensing.position_noise_m must be >= 0"},
      {positive(p.sensing.accel_noise_mps2), "sensing.accel_noise_mps2 must be > 0"},
      {positive(p.sensing.track_timeout_s), "sensing.track_timeout_s must be > 0"},
      {positive(p.vehicle.length_m), "vehicle.length_m must be > 0"},
      {positive(p.vehicle.width_m), "vehicle.width_m must be > 0"},
      {non_negative(p.vehicle.footprint_radius_m), "vehicle.footprint_radius_m must be >= 0"},
      {positive(p.vehicle.max_speed_mps), "vehicle.max_speed_mps must be > 0"},
      {positive(p.vehicle.max_accel_mps2), "vehicle.max_accel_mps2 must be > 0"},
      {positive(p.vehicle.max_turn_rate_radps), "vehicle.max_turn_rate_radps must be > 0"},
      {non_negative(p.vehicle.slope_slowdown_start_deg), "vehicle.slope_slowdown_start_deg must be >= 0"},
      {p.vehicle.max_slope_deg > p.vehicle.slope_slowdown_start_deg && p.vehicle.max_slope_deg <= 90.0,
       "vehicle.max_slope_deg must be in (vehicle.slope_slowdown_start_deg, 90]"},
      {p.vehicle.min_slope_speed_factor > 0.0 && p.vehicle.min_slope_speed_factor <= 1.0,
       "vehicle.min_slope_speed_factor must be in (0, 1]"},
  };
  for (const auto& c : checks) {
    if (!c.ok) {
      return invalid(c.what);
    }
  }
  if (Status s = validate(p.search); !s) {
    return invalid(s.error().message);
  }
  if (Status s = validate_terrain_limits(p.vehicle); !s) {
    return invalid(s.error().message);
  }
  if (p.max_time_s / p.dt_s > 1e7) {
    return Error{ErrorCode::kLimitExceeded, "max_time_s / dt_s exceeds 10^7 steps"};
  }
  return {};
}

struct Simulation::Impl : SpeedRule {
  SimulationScene scene;
  SimulationParams params;
  StaticField field;
  TerrainSampler terrain;
  // Plan and drive with the direction-aware limits (SimulationParams::direction_aware).
  bool aware_driving{false};
  std::vector<Position> marks;  // secondary-planning marks (virtual obstacles) [m]
  std::vector<Position> waypoints;
  int active{0};
  VehicleState state;
  long step_index{0};
  SimulationResult result;
  bool finished{false};
  // Progress towards the active sub-goal, for local-minimum detection.
  StagnationMonitor stagnation;
  // Entries into the static margin (zone 0) and each moving obstacle's (zone 1 + i).
  MarginMonitor margins;
  // Per-step buffers.
  std::vector<Position> obs_pos;
  std::vector<Position> obs_vel;
  // What the planner knows of them: the obstacles it sees (indices into scene.moving_obstacles)
  // and its estimate of each; all of them, exactly (sigmas 0), unless sensing.observed.
  std::vector<int> seen;
  std::vector<ObstacleEstimate> estimates;
  std::optional<ObstacleSensor> sensor;
  // mode dwa: the dynamic window, and its rollout times (the safety filter's).
  std::optional<DynamicWindow> dwa;
  std::vector<double> rollout_times;
  std::vector<int> relevant;
  std::vector<PredictedObstacle> predicted;
  // The safety filter (made in create, once the parameters and the field are set).
  std::optional<SafetyFilter> safety;
  double compute_total_us{0.0};
  int computed_steps{0};
  // Whether the safety filter has decided a command yet, and since when its decisions have found
  // no command keeping every margin (-1: the last one found one) [s].
  bool filter_used{false};
  double filter_unsafe_since_s{-1.0};

  // For how long the safety filter's commands have been the least unsafe rather than safe, as the
  // vehicle ends up where it is (0: the last was predicted to keep every margin; -1: no filter) [s].
  double filter_unsafe_for_s() const {
    if (!filter_used) {
      return -1.0;
    }
    // Whole steps, rounded so that 11 steps of 0.1 s read 1.1 s.
    return filter_unsafe_since_s < 0.0 ? 0.0 : std::round((time() - filter_unsafe_since_s) * 1e6) / 1e6;
  }

  double footprint() const { return params.vehicle.footprint_radius_m; }
  double time() const { return static_cast<double>(step_index) * params.dt_s; }

  void event(EventType type, int index, const std::string& kind, double value) {
    Event e;
    e.t_s = time();
    e.type = type;
    e.position = state.position;
    e.index = index;
    e.kind = kind;
    e.value = value;
    if (type == EventType::kMarginViolation || type == EventType::kCollision) {
      e.filter_unsafe_s = filter_unsafe_for_s();
    }
    result.events.push_back(std::move(e));
  }

  void finish(RunStatus status, const std::string& reason) {
    finished = true;
    result.metrics.status = status;
    result.metrics.reason = reason;
  }

  void reset_progress() { stagnation.reset(time(), result.metrics.path_length_m); }

  // The global plan from `from` to the goal on the grid with marks, inflated for clearance.
  bool plan_from(const Position& from, GlobalPlan& plan, std::string& status) {
    RouteParams route_params;
    route_params.search = params.search;
    route_params.inflation_m = footprint() + params.safety.static_margin_m + params.fusion.plan_clearance_extra_m;
    route_params.inflate_from_edge = true;  // clearances count the map's edge
    route_params.marks = marks;
    route_params.mark_radius_m = params.fusion.mark_radius_m;
    route_params.snap_to_free = true;
    static const std::vector<float> kNoElevation;
    const std::vector<float>* elevation = &kNoElevation;
    if (aware_driving) {
      route_params.vehicle = params.vehicle;
      if (scene.layers.has("elevation")) {
        elevation = &scene.layers.layer("elevation");
      }
    }
    const Route route = plan_route(scene.grid, from, scene.goal, *elevation, route_params);
    status = to_string(route.result.status);
    if (!route.result.found()) {
      return false;
    }
    plan = route.plan;
    plan.t_s = time();
    return true;
  }

  void compute_obstacles(double t) {
    const auto& obs = scene.moving_obstacles;
    obs_pos.resize(obs.size());
    obs_vel.resize(obs.size());
    for (std::size_t i = 0; i < obs.size(); ++i) {
      obs_pos[i] = obs[i].position(t);
      obs_vel[i] = obs[i].velocity(t);
    }
  }

  // The obstacles as the planner knows them at t: the truth, or the sensor's tracks.
  void perceive(double t) {
    const auto& obs = scene.moving_obstacles;
    seen.clear();
    estimates.clear();
    if (!sensor) {
      for (std::size_t i = 0; i < obs_pos.size(); ++i) {
        seen.push_back(static_cast<int>(i));
        estimates.push_back({obs_pos[i], obs_vel[i],
                             turn_rate(obs_vel[i], obs[i].velocity(t - kTurnBaselineS), kTurnBaselineS), 0.0, 0.0,
                             obs[i].radius_m});
      }
      return;
    }
    sensor->sense(t, state.position, obs, obs_pos);
    for (const ObstacleTracker::Track& track : sensor->tracker().tracks()) {
      seen.push_back(track.id);
      estimates.push_back({track.position(), track.velocity(), track.turn_rate_rps, track.position_sigma_m(),
                           track.velocity_sigma_mps(), obs[static_cast<std::size_t>(track.id)].radius_m});
      ObstacleEstimate& e = estimates.back();
      if (params.safety.predict_weave) {
        track.sway(e.sway_axis, e.sway_low_m, e.sway_high_m);
      }
      e.turn_points = track.turn_points;
      e.turn_point_count = track.turn_point_count;
      e.turn_speed_mps = track.turn_speed_mps;
      e.weave = track.weave;
    }
  }

  // The speed limit at `p` whatever the heading: the slope rule on the steepest slope [m/s].
  double speed_limit(const Position& p) const {
    return terrain.has_slope() ? speed_on_slope_mps(terrain.slope_deg(p), params.vehicle)
                               : params.vehicle.max_speed_mps;
  }

  // The speed limit of a step of `dt` from `s` under `c`, on the heading the vehicle will move on
  // (turned towards the command by at most max_turn_rate * dt). Direction-aware (as the planner
  // is), the attitude rule: the pitch along the heading sets the speed, as the time objective
  // assumes, and a heading beyond a limit gets 0 (the vehicle brakes, at max_accel).
  double speed_limit(const VehicleState& s, const VehicleCommand& c, double dt) const {
    if (!aware_driving || !terrain.has_elevation()) {
      return speed_limit(s.position);
    }
    return speed_on_attitude_mps(terrain.attitude(s.position, turned_heading(s, c, dt)), params.vehicle);
  }

  // The safety filter's rollouts drive by the same rule (SpeedRule).
  double limit(const VehicleState& s, const VehicleCommand& c, double dt) const override {
    return speed_limit(s, c, dt);
  }

  // The heading after a step of `dt` from `s` under `c`: turned towards the command by at most
  // max_turn_rate * dt (as step_vehicle turns).
  double turned_heading(const VehicleState& s, const VehicleCommand& c, double dt) const {
    const double max_turn = params.vehicle.max_turn_rate_radps * dt;
    return wrap_angle(s.heading_rad + std::clamp(wrap_angle(c.heading_rad - s.heading_rad), -max_turn, max_turn));
  }

  // Whether driving from `p` on heading `h` keeps the direction-aware limits.
  bool keeps_limits(const Position& p, double h) const {
    return speed_on_attitude_mps(terrain.attitude(p, h), params.vehicle) > 0.0;
  }

  // Direction-aware: `desired` when the attitude along it keeps the limits, else the nearest
  // heading (in steps of 1/64 turn, either side) that does, as a driver traverses a slope too steep
  // to take head-on; `desired` when none does.
  double admissible_heading(const Position& p, double desired) const {
    if (!aware_driving || !terrain.has_elevation()) {
      return desired;
    }
    for (int j = 0; j <= 32; ++j) {
      for (const int side : {1, -1}) {
        const double h = wrap_angle(desired + side * j * kPi / 32.0);
        if (keeps_limits(p, h)) {
          return h;
        }
        if (j == 0 || j == 32) {
          break;
        }
      }
    }
    return desired;
  }

  // Direction-aware: a vehicle in motion never turns onto a heading beyond its limits. When this
  // step's turn would reach one (a switchback's corner, where the turn sweeps past the fall line),
  // it brakes on its present heading, if that one keeps the limits, and turns once it stands: at
  // speed 0 the heading turns on the spot, and speed_limit keeps it standing until the heading
  // keeps the limits again.
  void hold_limits(VehicleCommand& c) const {
    if (!aware_driving || !terrain.has_elevation() || !(state.speed_mps > 0.0)) {
      return;
    }
    if (!keeps_limits(state.position, turned_heading(state, c, params.dt_s)) &&
        keeps_limits(state.position, state.heading_rad)) {
      c.heading_rad = state.heading_rad;
      c.speed_mps = 0.0;
    }
  }

  // Where the relevant moving obstacles may be at every rollout time (the first one step dt ahead,
  // where the vehicle really is next, then every filter step): by their motion models, or from
  // their velocity, going on and perhaps turning back, widened by the track's uncertainty.
  void predict_obstacles(double t) {
    const auto& sp = params.safety;
    const int steps = safety->steps();
    const std::size_t per = sp.predict_with_model ? 1 : static_cast<std::size_t>(regions_per_obstacle(sp));
    const std::size_t n = per * relevant.size();
    predicted.resize(static_cast<std::size_t>(steps) * n);
    const std::vector<double>& taus = safety->times();
    for (std::size_t j = 0; j < relevant.size(); ++j) {
      const auto r = static_cast<std::size_t>(relevant[j]);  // index into seen
      if (!sp.predict_with_model) {
        predict_regions(estimates[r], taus.data(), taus.size(), n, sp, &predicted[per * j]);
        continue;
      }
      const MovingObstacle& o = scene.moving_obstacles[static_cast<std::size_t>(seen[r])];
      for (std::size_t k = 0; k < taus.size(); ++k) {
        const Position at = o.position(t + taus[k]);
        predicted[k * n + j] = {at, at, o.radius_m, sp.moving_margin_m};
      }
    }
    safety->set_obstacles(predicted);
  }

  // The number of predicted regions at each rollout time (per relevant obstacle, one or two).
  std::size_t relevant_regions() const { return predicted.size() / static_cast<std::size_t>(safety->steps()); }

  void record(double clear_static, double clear_moving, DriveMode mode) {
    TrajectorySample s;
    s.t_s = time();
    s.state = state;
    s.subgoal = active;
    s.clearance_static_m = clear_static;
    s.clearance_moving_m = clear_moving;
    s.mode = mode;
    result.trajectory.push_back(s);
  }

  bool step();
};

bool uses_safety_filter(const SimulationParams& params) {
  return params.safety.safety_filter && params.mode != LocalMode::kDwa;
}

Expected<Simulation> Simulation::create(SimulationScene scene, const SimulationParams& params) {
  if (Status s = validate(params); !s) {
    return s.error();
  }
  const auto& geo = scene.grid.geometry;
  if (geo.empty() || scene.grid.cost.size() != geo.cell_count()) {
    return invalid("the map is empty or its cost layer does not match its geometry");
  }
  if (!scene.layers.names().empty() && scene.layers.geometry() != geo) {
    return invalid("the terrain layers do not have the cost grid's geometry");
  }
  auto check_point = [&](const Position& p, const char* what) -> Status {
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !geo.contains(geo.cell_at(p))) {
      return invalid(std::string(what) + " " + fmt_position(p) + " lies outside the map");
    }
    const float c = scene.grid.at(geo.cell_at(p));
    if (grid::CostGrid::is_lethal(c)) {
      return invalid(std::string(what) + " " + fmt_position(p) + " lies in an obstacle cell");
    }
    return {};
  };
  if (Status s = check_point(scene.start, "start"); !s) {
    return s.error();
  }
  if (Status s = check_point(scene.goal, "goal"); !s) {
    return s.error();
  }
  for (const auto& o : scene.moving_obstacles) {
    if (!(o.radius_m > 0.0) || !std::isfinite(o.radius_m) || !non_negative(o.speed_mps) || !std::isfinite(o.phase_s) ||
        !(o.wavelength_m > 0.0) || !std::isfinite(o.amplitude_m) || !std::isfinite(o.from.x()) ||
        !std::isfinite(o.from.y()) || !std::isfinite(o.to.x()) || !std::isfinite(o.to.y())) {
      return invalid("moving obstacle " + std::to_string(o.id) +
                     ": radius_m and wavelength_m must be > 0, speed_mps >= 0, all values finite");
    }
    if (o.model == MotionModel::kConstantVelocity && (o.to - o.from).norm() == 0.0) {
      return invalid("moving obstacle " + std::to_string(o.id) +
                     ": `to` must differ from `from` (it sets the direction)");
    }
  }

  auto impl = std::make_unique<Impl>();
  impl->params = params;
  impl->aware_driving = params.direction_aware || params.search.objective != Objective::kDistance;
  impl->scene = std::move(scene);
  Impl& m = *impl;
  const bool unknown_blocks = params.search.unknown_policy == UnknownPolicy::kLethal;
  m.field = StaticField(m.scene.grid, unknown_blocks,
                        params.vehicle.footprint_radius_m + params.safety.static_margin_m +
                            2.0 * m.scene.grid.geometry.resolution_m + 1.0);
  m.terrain = TerrainSampler(m.scene.layers);
  m.safety.emplace(m.params, m.field, m);
  if (m.params.sensing.observed) {
    m.sensor.emplace(m.params.sensing);
  }
  if (m.params.mode == LocalMode::kDwa) {
    m.dwa.emplace(m.params.dwa, m.params.vehicle, m.field, m.params.safety.static_margin_m);
    const std::vector<double>& times = m.safety->times();
    m.rollout_times.push_back(times.front());
    for (std::size_t k = 1; k < times.size() && times[k] <= m.params.dwa.horizon_s + 1e-9; ++k) {
      m.rollout_times.push_back(times[k]);
    }
  }
  if (m.field.clearance_m(m.scene.start) < params.vehicle.footprint_radius_m) {
    return invalid("start " + fmt_position(m.scene.start) + ": the vehicle's footprint overlaps a static obstacle");
  }
  // The gap between the footprint at the goal and the nearest static obstacle.
  const double goal_gap = m.field.clearance_m(m.scene.goal) - params.vehicle.footprint_radius_m;
  if (goal_gap < 0.0) {
    return invalid("goal " + fmt_position(m.scene.goal) + ": the vehicle's footprint would overlap a static obstacle");
  }
  // The safety filter keeps the static margin plus its buffer, so a goal deep inside them can never
  // be reached: the gap grows at most as fast as the vehicle moves, so when even the goal's gap
  // plus the goal tolerance is short of them, no stop within the tolerance keeps them. Refused up
  // front rather than left to end, much later, as a local minimum.
  const double kept = params.safety.static_margin_m + params.safety.filter_buffer_m;
  if (params.safety.safety_filter && goal_gap + params.fusion.goal_tolerance_m < kept) {
    char text[400];
    std::snprintf(text, sizeof text,
                  ": the footprint there is %.2f m from a static obstacle, and no stop within the %.2f m goal "
                  "tolerance keeps the %.2f m static margin plus the safety filter's %.2f m buffer, so the filter "
                  "cannot reach it (move the goal, or lower safety.static_margin_m, or raise "
                  "fusion.goal_tolerance_m, or turn safety.safety_filter off)",
                  goal_gap, params.fusion.goal_tolerance_m, params.safety.static_margin_m,
                  params.safety.filter_buffer_m);
    return invalid("goal " + fmt_position(m.scene.goal) + text);
  }
  m.margins = MarginMonitor(m.scene.moving_obstacles.size());
  // Recording must not reallocate in the loop: reserve for the whole run (up to 20000 steps).
  const auto max_steps = static_cast<std::size_t>(std::min(20000.0, params.max_time_s / params.dt_s + 2.0));
  m.result.trajectory.reserve(max_steps);
  m.result.obstacles.reserve(max_steps * m.scene.moving_obstacles.size());
  m.state.position = m.scene.start;
  m.state.z_m = m.terrain.elevation_m(m.scene.start);
  m.state.speed_mps = 0.0;
  if (params.mode != LocalMode::kApfOnly) {
    std::string status;
    if (m.plan_from(m.scene.start, m.result.plan, status)) {
      m.waypoints = m.result.plan.waypoints;
      m.active = 1;
    } else {
      m.finish(RunStatus::kUnreachable, "the global planner found no path (" + status + ")");
    }
  } else {
    // APF only: the "plan" is the straight line to the goal, its one sub-goal the goal itself.
    m.waypoints = {m.scene.start, m.scene.goal};
    m.result.plan.path = m.waypoints;
    m.result.plan.waypoints = m.waypoints;
    m.active = 1;
  }
  double heading = m.scene.start_heading_rad;
  if (!std::isfinite(heading)) {
    const Position d = (m.waypoints.size() > 1 ? m.waypoints[1] : m.scene.goal) - m.scene.start;
    heading = d.squaredNorm() > 0.0 ? std::atan2(d.y(), d.x()) : 0.0;
  }
  m.state.heading_rad = wrap_angle(heading);
  m.reset_progress();
  return Simulation(std::move(impl));
}

bool Simulation::Impl::step() {
  if (finished) {
    return false;
  }
  const double t = time();
  const auto& obs = scene.moving_obstacles;
  const auto& sp = params.safety;
  compute_obstacles(t);
  for (std::size_t i = 0; i < obs.size(); ++i) {
    ObstacleSample s;
    s.t_s = t;
    s.id = obs[i].id;
    s.position = obs_pos[i];
    s.radius_m = obs[i].radius_m;
    result.obstacles.push_back(s);
  }

  // Measure where the vehicle is now.
  const Position p = state.position;
  const double clear_static = field.clearance_m(p) - footprint();
  double clear_moving = kInf;
  int nearest_moving = -1;
  for (std::size_t i = 0; i < obs.size(); ++i) {
    const double gap = (p - obs_pos[i]).norm() - obs[i].radius_m - footprint();
    if (gap < clear_moving) {
      clear_moving = gap;
      nearest_moving = static_cast<int>(i);
    }
  }
  auto& mt = result.metrics;
  mt.min_clearance_static_m = std::min(mt.min_clearance_static_m, clear_static);
  mt.min_clearance_moving_m = std::min(mt.min_clearance_moving_m, clear_moving);
  mt.steps = static_cast<int>(step_index);
  mt.time_s = t;
  if (clear_static < 0.0 || clear_moving < 0.0) {
    const bool stat = clear_static < 0.0;
    event(EventType::kCollision, stat ? -1 : obs[nearest_moving].id, stat ? "static" : "moving",
          stat ? clear_static : clear_moving);
    record(clear_static, clear_moving, DriveMode::kTracking);
    finish(RunStatus::kCollision, stat ? "collided with a static obstacle at " + fmt_position(p)
                                       : "collided with moving obstacle " + std::to_string(obs[nearest_moving].id));
    return false;
  }
  // A run that starts inside a margin (the scene's doing) is not in violation until it has left
  // that margin once: a start_in_margin event says so, and a later entry counts.
  const bool first_step = step_index == 0;
  auto margin_entry = [&](std::size_t zone, bool inside, int id, const char* kind, double clearance) {
    const MarginMonitor::Entry entry = margins.update(zone, inside, first_step);
    if (entry != MarginMonitor::Entry::kNone) {
      const bool violation = entry == MarginMonitor::Entry::kViolation;
      event(violation ? EventType::kMarginViolation : EventType::kStartInMargin, id, kind, clearance);
      mt.margin_violations += violation ? 1 : 0;
      mt.unforeseen_violations += violation && filter_unsafe_for_s() == 0.0 ? 1 : 0;
    }
  };
  margin_entry(0, clear_static < sp.static_margin_m, -1, "static", clear_static);
  for (std::size_t i = 0; i < obs.size(); ++i) {
    const double gap = (p - obs_pos[i]).norm() - obs[i].radius_m - footprint();
    margin_entry(1 + i, gap < sp.moving_margin_m, obs[i].id, "moving", gap);
  }
  if ((p - scene.goal).norm() <= params.fusion.goal_tolerance_m) {
    event(EventType::kGoalReached, -1, "", (p - scene.goal).norm());
    record(clear_static, clear_moving, DriveMode::kTracking);
    mt.time_to_goal_s = t;
    finish(RunStatus::kReached, "reached the goal");
    return false;
  }
  if (t >= params.max_time_s) {
    record(clear_static, clear_moving, DriveMode::kTracking);
    finish(RunStatus::kTimeout, "max_time_s ran out");
    return false;
  }

  const auto start_clock = std::chrono::steady_clock::now();
  DriveMode mode = DriveMode::kTracking;

  // Sub-goal switching.
  const int last = static_cast<int>(waypoints.size()) - 1;
  while (active < last && (p - waypoints[active]).norm() < params.fusion.subgoal_radius_m) {
    event(EventType::kSubgoalReached, active, "", (p - waypoints[active]).norm());
    ++active;
    reset_progress();
  }
  const Position subgoal = waypoints[active];
  const Position rho = subgoal - p;

  // Attraction: to the sub-goal, or to a point ahead on the route segment leading to it.
  Position target = subgoal;
  if (params.fusion.route_lookahead_m > 0.0 && active > 0 && params.mode != LocalMode::kApfOnly) {
    const Position a = waypoints[active - 1];
    const Position ab = subgoal - a;
    const double len = ab.norm();
    if (len > 1e-9) {
      const double s = std::clamp((p - a).dot(ab) / len, 0.0, len);
      const double ahead = std::min(len, s + params.fusion.route_lookahead_m);
      target = a + (ahead / len) * ab;
    }
  }
  const ApfParams& apf = params.apf;
  Position force = attractive_force(target - p, apf);

  // Static repulsion from the distance field (O(1)).
  const StaticField::Sample fs = field.sample(p);
  const double q_static = fs.distance_m - 0.5 * scene.grid.geometry.resolution_m - footprint();
  const double gn = fs.gradient.norm();
  if (gn > 1e-9) {
    force += repulsive_force(q_static, fs.gradient / gn, rho, apf.k_rep, apf.influence_radius_m, apf.variant,
                             apf.goal_exponent, apf.goal_factor_saturation_m)
                 .total();
  }

  // Moving obstacles: repulsion from the current position, and threat avoidance from the
  // predicted positions at closest approach. No goal-distance factor here: near a sub-goal it would
  // switch off the repulsion just where an obstacle may be crossing.
  const Position v_self = state.speed_mps * Position(std::cos(state.heading_rad), std::sin(state.heading_rad));
  const double vmax = params.vehicle.max_speed_mps;
  relevant.clear();
  bool avoiding = false;
  const double lambda_m = apf.moving_influence_radius_m;
  const bool paper = params.profile == ApfProfile::kPaper;
  perceive(t);
  for (std::size_t j = 0; j < seen.size(); ++j) {
    const auto i = static_cast<std::size_t>(seen[j]);
    const ObstacleEstimate& e = estimates[j];
    const Position rel = e.position - p;
    const double dist = rel.norm();
    const double gap = dist - obs[i].radius_m - footprint();
    const double closing = vmax + e.velocity.norm();
    if (gap > closing * std::max(sp.filter_horizon_s, sp.threat_horizon_s) + sp.moving_margin_m + lambda_m) {
      continue;
    }
    // The safety filter only needs the obstacles it could meet within its own horizon (their
    // predictions widened by the track's uncertainty and the band of its sway, when those count).
    const double horizon = sp.filter_horizon_s + params.dt_s;
    if (gap <= closing * horizon + sp.moving_margin_m + sp.filter_buffer_m + sp.filter_comfort_m +
                   prediction_widening_m(e, horizon, sp)) {
      relevant.push_back(static_cast<int>(j));
    }
    if (gap < lambda_m && dist > 1e-9) {
      // The paper's profile repels moving obstacles with the static field's equation (|rho|^n too).
      force +=
          (paper ? repulsive_force(gap, -rel / dist, rho, apf.k_rep_moving, lambda_m, apf.variant, apf.goal_exponent,
                                   apf.goal_factor_saturation_m)
                 : repulsive_force(gap, -rel / dist, rho, apf.k_rep_moving, lambda_m, ApfVariant::kTraditional, 1.0))
              .total();
      avoiding = true;
    }
    if (paper) {
      continue;  // no threat term: the paper's field reacts to where obstacles are, not where they go
    }
    const Position w = e.velocity - v_self;
    const ClosestApproach ca = closest_approach(rel, w, sp.threat_horizon_s);
    const double safe = obs[i].radius_m + footprint() + sp.moving_margin_m + sp.threat_buffer_m;
    if (ca.distance_m < safe && ca.time_s > 0.0) {
      // Push along the predicted miss vector (vehicle minus obstacle at closest approach); head-on,
      // to the right of the relative motion.
      Position miss = -(rel + ca.time_s * w);
      double mn = miss.norm();
      if (mn < 1e-6) {
        const double wn = w.norm();
        miss = wn > 1e-9 ? Position(w.y() / wn, -w.x() / wn) : Position(1.0, 0.0);
        mn = 1.0;
      }
      const double q_pred = ca.distance_m - obs[i].radius_m - footprint();
      const double lambda_t = std::max(lambda_m, safe - obs[i].radius_m - footprint() + 0.5);
      const double urgency = 1.0 - ca.time_s / std::max(sp.threat_horizon_s, 1e-9);
      force +=
          urgency *
          repulsive_force(q_pred, miss / mn, rho, apf.k_rep_moving, lambda_t, ApfVariant::kTraditional, 1.0).total();
      avoiding = true;
    }
  }
  if (avoiding) {
    mode = DriveMode::kAvoiding;
  }

  // Local minimum: no progress towards the active sub-goal over the window (a longer one while
  // avoiding a moving obstacle, which may legitimately mean waiting for it to pass).
  // The safety filter yielding to a moving obstacle on the last step is waiting for it, too.
  const bool yielding = safety && safety->yielded_to_moving();
  const double window =
      avoiding || yielding ? params.fusion.stagnation_window_avoiding_s : params.fusion.stagnation_window_s;
  if (const std::optional<StagnationMonitor::Stagnation> stalled =
          stagnation.update(t, rho.norm(), mt.path_length_m, window, params.fusion.min_progress_m)) {
    event(EventType::kLocalMinimum, -1,
          stalled->travelled_m > params.fusion.oscillation_factor * params.fusion.min_progress_m ? "oscillation"
                                                                                                 : "no_progress",
          stalled->progress_m);
    ++mt.local_minima;
    if (params.mode != LocalMode::kApfOnly && mt.replans < params.fusion.max_replans) {
      // Secondary planning: mark the stagnation point and plan again from here.
      const double rn = rho.norm();
      marks.push_back(rn > 1e-9 ? Position(p + std::min(params.fusion.mark_ahead_m, rn) * rho / rn) : p);
      ++mt.replans;
      GlobalPlan plan;
      std::string status;
      bool ok = plan_from(p, plan, status);
      if (!ok && !marks.empty()) {
        // The new mark closed every route (the stagnation was not at the only way through): drop it
        // and plan again without it, so the vehicle retries rather than gives up.
        marks.pop_back();
        ok = plan_from(p, plan, status);
        if (ok) {
          status = "found_without_mark";
        }
      }
      event(EventType::kReplan, mt.replans, status, static_cast<double>(plan.waypoints.size()));
      if (!ok) {
        record(clear_static, clear_moving, DriveMode::kReplanning);
        finish(RunStatus::kUnreachable,
               "secondary planning found no path (" + status + ") after a local minimum at " + fmt_position(p));
        return false;
      }
      if (status != "found_without_mark") {
        plan.mark = marks.back();
      }
      result.replans.push_back(plan);
      waypoints = plan.waypoints;
      active = std::min(1, static_cast<int>(waypoints.size()) - 1);
      reset_progress();
      mode = DriveMode::kReplanning;
    } else {
      record(clear_static, clear_moving, DriveMode::kTracking);
      finish(RunStatus::kUnreachable,
             params.mode != LocalMode::kApfOnly
                 ? "local minimum at " + fmt_position(p) + " with no replans left (max_replans " +
                       std::to_string(params.fusion.max_replans) + ")"
                 : "local minimum at " + fmt_position(p) + " (APF only: no secondary planning)");
      return false;
    }
  }

  // The command: turn to the force, go as fast as the heading error, the slope and the stop at the
  // goal allow; then the safety filter.
  VehicleCommand cmd;
  const double fnorm = force.norm();
  cmd.heading_rad = admissible_heading(p, fnorm > 1e-12 ? std::atan2(force.y(), force.x()) : state.heading_rad);
  double v = speed_limit(state, cmd, params.dt_s);
  const double err = std::abs(wrap_angle(cmd.heading_rad - state.heading_rad));
  v *= std::max(0.0, std::cos(err));
  if (active == last) {
    v = std::min(v, std::sqrt(2.0 * params.fusion.goal_braking_fraction * params.vehicle.max_accel_mps2 *
                              (p - scene.goal).norm()));
  }
  cmd.speed_mps = fnorm > 1e-12 ? v : 0.0;
  if (dwa) {
    // The dynamic window instead of the field, heading for the sub-goal (in sight: the pruning
    // keeps sub-goals visible from each other) with the same margins and obstacle predictions.
    predict_obstacles(t);
    // The dynamic window's own (shorter) horizon uses the first rollout times' predictions.
    cmd = dwa->plan(state, subgoal, params.dt_s, rollout_times, predicted, relevant_regions(),
                    speed_limit(state.position));
  } else if (uses_safety_filter(params)) {
    predict_obstacles(t);
    bool overridden = false;
    cmd = safety->filter(state, cmd, speed_limit(state.position), overridden);
    if (overridden) {
      ++mt.filter_overrides;
    }
    filter_used = true;
    if (safety->found_safe()) {
      filter_unsafe_since_s = -1.0;
    } else {
      ++mt.filter_unsafe_steps;
      filter_unsafe_since_s = filter_unsafe_since_s < 0.0 ? t : filter_unsafe_since_s;
    }
  }
  hold_limits(cmd);
  const auto end_clock = std::chrono::steady_clock::now();
  const double us = std::chrono::duration<double, std::micro>(end_clock - start_clock).count();
  compute_total_us += us;
  ++computed_steps;
  mt.step_compute_us = compute_total_us / computed_steps;
  mt.step_compute_max_us = std::max(mt.step_compute_max_us, us);

  record(clear_static, clear_moving, mode);
  VehicleState next = step_vehicle(state, cmd, speed_limit(state, cmd, params.dt_s), params.vehicle, params.dt_s);
  next.z_m = terrain.elevation_m(next.position);
  const double dxy = (next.position - state.position).norm();
  mt.path_length_m += dxy;
  mt.path_length_3d_m += std::hypot(dxy, next.z_m - state.z_m);
  state = next;
  ++step_index;
  return true;
}

Simulation::Simulation(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

bool Simulation::step() { return impl_->step(); }

SimulationResult Simulation::run() {
  while (impl_->step()) {
  }
  return std::move(impl_->result);
}

const SimulationResult& Simulation::result() const { return impl_->result; }
const VehicleState& Simulation::state() const { return impl_->state; }
bool Simulation::finished() const { return impl_->finished; }

}  // namespace ridgeline::planning
