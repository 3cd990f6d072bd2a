#pragma once
// One plan.json schema and one route export for `ridgeline plan` and a run directory.

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "ridgeline/grid/GridGeometry.hpp"
#include "ridgeline/planning/PathPruning.hpp"
#include "ridgeline/planning/PlanResult.hpp"
#include "ridgeline/planning/SearchParams.hpp"
#include "ridgeline/planning/TerrainCost.hpp"
#include "ridgeline/terrain/RouteIo.hpp"

namespace ridgeline::pipeline {

//! A secondary plan of a run (after a local minimum).
struct ReplanRecord {
  double t_s{0.0};
  std::vector<terrain::RoutePoint> path;
  std::vector<terrain::RoutePoint> waypoints;
  //! The stagnation mark this plan avoids; NaN when none.
  planning::Position mark{std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
};

/**
 * Everything plan.json holds, for `plan --json` and a run's plan.json alike (docs/outputs.md):
 * status, search settings, grid (with `crs` when known), stats, path and waypoints as points
 * {cell, world, z, lon, lat}, `pruned` after `plan --prune`, `replans` for runs; `objective` and
 * `vehicle_limits` when direction-aware, `route` (pitch, roll, time, energy) with elevation.
 */
struct PlanDocument {
  std::string status{"found"};
  std::string message;
  planning::SearchParams search;
  grid::GridGeometry geometry;
  planning::PlanStats stats;
  std::vector<terrain::RoutePoint> path;
  //! The route's sub-goals: the pruned waypoints, else the path's start, turns and goal.
  std::vector<terrain::RoutePoint> waypoints;
  std::optional<planning::PrunedPath> pruned;
  //! Direction-aware planning: the vehicle whose limits and objective priced the moves.
  std::optional<planning::VehicleParams> vehicle;
  //! With an elevation layer: the path's and the pruned waypoints' terms (measure_path), written as
  //! `route` and `pruned.route` {length_m, max_pitch_deg, max_climb_deg, max_descent_deg,
  //! max_roll_deg, time_s, energy_j, within_limits}.
  std::optional<planning::SegmentTerms> route;
  std::optional<planning::SegmentTerms> pruned_route;
  //! Runs only (an empty list is written for a run, nothing for `plan`).
  std::optional<std::vector<ReplanRecord>> replans;
};

//! plan.json's text (indented).
std::string plan_json_text(const PlanDocument& doc);

//! The route of a plan: its waypoints, the planned path ("path"), every replan ("replan_K") and,
//! when given, the driven trajectory ("driven"), in the plan's CRS.
terrain::Route route_of_plan(const PlanDocument& doc, const std::vector<terrain::RoutePoint>& driven = {});

}  // namespace ridgeline::pipeline
