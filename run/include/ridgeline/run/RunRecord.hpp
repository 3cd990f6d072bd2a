#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include <Eigen/Core>

#include "ridgeline/grid/CostGrid.hpp"
#include "ridgeline/grid/Expected.hpp"
#include "ridgeline/raster/EsriAsciiGrid.hpp"

namespace ridgeline::run {

//! One row of trajectory.csv: the vehicle's state at time t_s. A column the file lacks keeps the
//! default below (TrajectoryTable::has says which it had).
struct TrajectorySample {
  double t_s{0.0};
  double x_m{0.0};
  double y_m{0.0};
  double z_m{0.0};
  double heading_rad{0.0};  //!< counter-clockwise from +x [rad]
  double speed_mps{0.0};
  int subgoal{0};  //!< index into the active plan's waypoints
  double dist_static_m{0.0};
  double dist_moving_m{0.0};
  std::string mode;  //!< tracking | avoiding | replanning
  //! The vehicle's attitude on the elevation (climbing > 0) [deg]; runs on terrain only.
  double pitch_deg{std::numeric_limits<double>::quiet_NaN()};
  double roll_deg{std::numeric_limits<double>::quiet_NaN()};
};

//! trajectory.csv as read: its rows and its header.
struct TrajectoryTable {
  std::vector<TrajectorySample> rows;
  std::vector<int> lines;            //!< the file line of each row, for messages
  std::vector<std::string> columns;  //!< the header, in file order

  bool has(const std::string& column) const;
};

//! One row of obstacles.csv: a moving obstacle (a disc) at time t_s.
struct ObstacleSample {
  double t_s{0.0};
  int id{0};
  double x_m{0.0};
  double y_m{0.0};
  double radius_m{0.0};
};

/**
 * One field of an event: null, a flag, an integer, a number, a word or a list of numbers (a
 * position [x, y]). Any other JSON value a file holds is kept as its JSON text, a word.
 */
using EventValue = std::variant<std::nullptr_t, bool, std::int64_t, double, std::string, std::vector<double>>;

//! One entry of events.json.
struct RunEvent {
  double t_s{0.0};   //!< NaN when the entry has no number `t`
  std::string type;  //!< subgoal_reached | local_minimum | replan | margin_violation | collision | goal_reached ...
  //! Its other fields (position, subgoal, kind, clearance_m, ...: docs/simulation.md) in the file's
  //! order (events_json writes them in alphabetical order).
  std::vector<std::pair<std::string, EventValue>> fields;

  //! The field `key`, or null when the event has none.
  const EventValue* field(const std::string& key) const;
};

//! A global plan: the raw path and the pruned sub-goals, valid from t_s on [m, s].
struct PlanRecord {
  double t_s{0.0};
  std::vector<Eigen::Vector2d> path;
  std::vector<Eigen::Vector2d> waypoints;
};

struct VehicleInfo {
  double length_m{1.0};
  double width_m{0.6};
  double footprint_radius_m{0.6};
  double max_speed_mps{1.0};
  double max_accel_mps2{std::numeric_limits<double>::quiet_NaN()};       //!< NaN: not recorded
  double max_turn_rate_degps{std::numeric_limits<double>::quiet_NaN()};  //!< NaN: not recorded
};

//! A camera placed by the user (the scene file's `camera:`, kept in run.json `camera`) [m, deg].
struct CameraPose {
  Eigen::Vector3d eye_m{0.0, 0.0, 10.0};
  Eigen::Vector3d target_m{0.0, 0.0, 0.0};
  double fov_deg{45.0};
};

/**
 * Reads a trajectory.csv (docs/simulation.md, "Run directory"): a header, then one row per step.
 * The columns it knows are t, x, y, z, heading, speed, subgoal, dist_static, dist_moving, mode,
 * pitch and roll; others are ignored. Every column in `required` must be there and, but for mode,
 * hold a finite number on every row; the other known columns are read when present (numbers, nan
 * and inf allowed). Blank lines are skipped. Errors name the file, the line and the column
 * (kParse), or the file (kIo). The one reader of the format: read_run_record and the report's
 * route profile both use it.
 */
Expected<TrajectoryTable> read_trajectory_csv(const std::string& path, const std::vector<std::string>& required);

/**
 * trajectory.csv's text, the one writer of the format: t,x,y,z,heading,speed,subgoal,dist_static,
 * dist_moving,mode and, with `attitude`, pitch,roll. Numbers are written with 6 decimals (inf and
 * -inf as such: a clearance to no obstacle is +inf), so read_trajectory_csv gives them back to 5e-7.
 */
std::string trajectory_csv(const std::vector<TrajectorySample>& rows, bool attitude);

//! obstacles.csv's text: t,id,x,y,radius, one row per obstacle and step, 6 decimals.
std::string obstacles_csv(const std::vector<ObstacleSample>& rows);

/**
 * Reads events.json: a JSON array of objects, each with `t` [s], `type` and the type's own fields.
 * Errors name the file and the line (not JSON, not an array) or the entry (not an object).
 */
Expected<std::vector<RunEvent>> read_events_json(const std::string& path);

//! events.json's text, the one writer of the format: 2-space indent, keys in alphabetical order,
//! a final newline.
std::string events_json(const std::vector<RunEvent>& events);

/**
 * A saved simulation run (the run directory of `ridgeline simulate`, see docs/simulation.md): the vehicle's
 * trajectory, the moving obstacles per step, the plans, the cost grid and, when the map came from
 * terrain, the elevation. Obstacles are grouped per trajectory step (obstacles[i] holds the
 * obstacles at trajectory[i].t_s).
 */
struct RunRecord {
  std::string directory;
  std::string status;
  double time_to_goal_s{-1.0};  //!< -1 when the goal was not reached (null in run.json)
  double path_length_m{0.0};
  int replan_count{0};
  double dt_s{0.1};
  Eigen::Vector2d start_m{0.0, 0.0};
  Eigen::Vector2d goal_m{0.0, 0.0};
  VehicleInfo vehicle;
  std::string scene_path;
  //! run.json `files`: every file of the run, relative and sorted; empty for a run.json without
  //! the list (older runs), where every file present counts.
  std::vector<std::string> files;

  //! Whether `relative` is one of the run's files by `files` (true for every name when it is empty).
  bool lists(const std::string& relative) const;

  std::vector<TrajectorySample> trajectory;
  std::vector<std::vector<ObstacleSample>> obstacles;  //!< per trajectory step
  std::vector<RunEvent> events;
  //! The initial plan (t_s = 0) followed by each replan in time order.
  std::vector<PlanRecord> plans;

  grid::CostGrid cost;
  //! Ground elevation [m]; empty values when the run has no grid/elevation.asc (flat ground, z = 0).
  grid::Raster elevation;
  std::optional<CameraPose> fixed_camera;

  //! The plan in force at time t_s (the latest one that started at or before it).
  const PlanRecord& plan_at(double t_s) const;
};

/**
 * Reads plan.json's plans: the first plan (t_s = 0), then each of `replans` in time order. Points
 * are {"world": [x, y], ...} (pipeline::plan_json_text writes them, with cell, z, lon and lat) or,
 * in older runs, [x, y]. The one reader of the file's paths: read_run_record uses it.
 */
Expected<std::vector<PlanRecord>> read_plans_json(const std::string& path);

/**
 * Reads a run directory. Required: run.json, trajectory.csv (at least one row), plan.json and
 * grid/cost.asc; optional: obstacles.csv, events.json, grid/elevation.asc (must have the cost
 * grid's size; optional files count only when run.json `files` lists them, if it has the list), and
 * a fixed camera from run.json `camera` {eye, target, fov_deg}. The scene file is not read (render
 * parses no scene YAML): pipeline::read_run_for_replay adds the scene's camera for run directories
 * written before run.json recorded it. Errors name the file, the line and what is wrong.
 */
Expected<RunRecord> read_run_record(const std::string& directory);

/**
 * The keys of run.json that a RunRecord holds, as a JSON object's text: status, time_to_goal_s
 * (null unless reached), path_length_m, replans, dt_s, start, goal, vehicle, scene, camera (when
 * fixed) and files (when listed). The one writer of those keys (read_run_record is their one
 * reader); the pipeline adds the rest of run.json (its metrics, parameters, timings, terrain).
 */
std::string run_json_record_keys(const RunRecord& record);

}  // namespace ridgeline::run
