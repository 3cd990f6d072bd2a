// `ridgeline plan`: one global plan on a map, with optional pruning, JSON and a figure.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "cli/Checks.hpp"
#include "cli/Cli.hpp"
#include "cli/MapInput.hpp"
#include "cli/SearchOptions.hpp"
#include "ridgeline/grid/AtomicFile.hpp"
#include "ridgeline/grid/DistanceTransform.hpp"
#include "ridgeline/grid/Format.hpp"
#include "ridgeline/pipeline/PlanOutput.hpp"
#include "ridgeline/planning/PathPruning.hpp"
#include "ridgeline/planning/RoutePlanner.hpp"
#include "ridgeline/render/GridFigure.hpp"
#include "ridgeline/render/TerrainFigures.hpp"
#include "ridgeline/terrain/RouteIo.hpp"

namespace ridgeline::cli {
namespace {

using render::draw_layer;
using render::draw_terrain_plan;
using render::LayerFigure;
using render::LayerStyle;

struct PlanOptions {
  std::string map;
  std::string start;
  std::string goal;
  bool cells{false};
  bool prune{false};
  double robot_radius_m{0.0};
  std::string json;
  std::string route;
  std::string image;
  planning::SearchParams search;
  InputLimits limits;
  // Direction-aware planning: on when any of these is given.
  std::optional<double> max_climb_deg;
  std::optional<double> max_descent_deg;
  std::optional<double> max_roll_deg;
  std::optional<planning::Objective> objective;
};

bool direction_aware(const PlanOptions& o) {
  return o.max_climb_deg || o.max_descent_deg || o.max_roll_deg || o.objective;
}

// The default vehicle with the limits given on the command line.
planning::VehicleParams plan_vehicle(const PlanOptions& o) {
  planning::VehicleParams v;
  v.max_climb_deg = o.max_climb_deg.value_or(v.max_climb_deg);
  v.max_descent_deg = o.max_descent_deg.value_or(v.max_descent_deg);
  v.max_roll_deg = o.max_roll_deg.value_or(v.max_roll_deg);
  return v;
}

// Parses "X,Y" into two numbers; `what` names the option in the error.
Eigen::Vector2d parse_pair(const std::string& text, const std::string& what) {
  std::istringstream in(text);
  double x = 0.0;
  double y = 0.0;
  char comma = 0;
  std::string rest;
  if (!(in >> x >> comma >> y) || comma != ',' || (in >> rest) || !std::isfinite(x) || !std::isfinite(y)) {
    throw CliError(kExitUsage, what + ": expected X,Y (two numbers separated by a comma), got '" + text + "'");
  }
  return {x, y};
}

grid::Index to_cell(const std::string& text, const std::string& what, bool cells, const grid::GridGeometry& geometry) {
  const Eigen::Vector2d v = parse_pair(text, what);
  if (cells) {
    if (v.x() != std::floor(v.x()) || v.y() != std::floor(v.y())) {
      throw CliError(kExitUsage, what + ": cell indices must be whole numbers, got '" + text + "'");
    }
  } else {
    const Eigen::Vector2d far = geometry.origin_m + geometry.extent_m();
    if ((v.array() < geometry.origin_m.array() - 1e9).any() || (v.array() > far.array() + 1e9).any()) {
      throw CliError(kExitUsage, what + ": " + text + " lies far outside the map (" +
                                     compact_number(geometry.origin_m.x()) + " to " + compact_number(far.x()) +
                                     " m by " + compact_number(geometry.origin_m.y()) + " to " +
                                     compact_number(far.y()) + " m)");
    }
    return geometry.cell_at(v);
  }
  if (std::abs(v.x()) > 1e9 || std::abs(v.y()) > 1e9) {
    throw CliError(kExitUsage, what + ": " + text + " lies far outside the " + std::to_string(geometry.width) + "x" +
                                   std::to_string(geometry.height) + " grid");
  }
  return grid::Index(static_cast<int>(v.x()), static_cast<int>(v.y()));
}

// plan.json's content: the path and its waypoints (the pruned ones, else the path's start, turns and
// goal) with z from the elevation layer and lon/lat where the map has a CRS.
pipeline::PlanDocument plan_document(const planning::PlanResult& result, const planning::SearchParams& params,
                                     const grid::GridGeometry& geometry, const grid::LayeredGrid& layers,
                                     const planning::PrunedPath* pruned, const planning::TerrainCost* terrain,
                                     const std::optional<planning::SegmentTerms>& route_terms,
                                     const std::optional<planning::VehicleParams>& vehicle) {
  pipeline::PlanDocument doc;
  doc.status = planning::to_string(result.status);
  doc.message = result.message;
  doc.search = params;
  doc.geometry = geometry;
  doc.stats = result.stats;
  doc.vehicle = vehicle;
  if (route_terms) {
    doc.route = route_terms;
    if (pruned != nullptr) {
      doc.pruned_route = planning::measure_path(*terrain, pruned->waypoints);
    }
  }
  std::vector<grid::Index> waypoint_cells;
  if (pruned != nullptr) {
    doc.pruned = *pruned;
    waypoint_cells = pruned->waypoints;
  } else if (!result.cells.empty()) {
    for (std::size_t i : planning::inflection_indices(result.cells)) {
      waypoint_cells.push_back(result.cells[i]);
    }
  }
  auto centres = [&](const std::vector<grid::Index>& cells) {
    std::vector<grid::Position> xy;
    xy.reserve(cells.size());
    for (const auto& c : cells) {
      xy.push_back(geometry.center(c));
    }
    return xy;
  };
  const std::vector<float>* elevation = layers.has("elevation") ? &layers.layer("elevation") : nullptr;
  doc.path = value_or_exit(terrain::route_points(geometry, elevation, centres(result.cells)));
  doc.waypoints = value_or_exit(terrain::route_points(geometry, elevation, centres(waypoint_cells)));
  return doc;
}

int run_plan(const PlanOptions& o) {
  if (!o.route.empty() && !terrain::is_route_extension(o.route)) {
    throw CliError(kExitUsage, "--route " + o.route + ": unknown format (expected .geojson, .gpx, .kml or .csv)");
  }
  // SIGINT/SIGTERM stop the command between its steps (the search itself is bounded by
  // --max-expansions and --max-time); nothing is written once one arrived.
  InterruptGuard interrupt_guard;
  const std::string json_path = data_output_path(o.json);
  const MapInput input = load_map_input(o.map, o.limits);
  InterruptGuard::throw_if_interrupted("plan");
  const grid::CostGrid& original = input.cost;
  const grid::Index start = to_cell(o.start, "--start", o.cells, original.geometry);
  const grid::Index goal = to_cell(o.goal, "--goal", o.cells, original.geometry);
  planning::SearchParams params = o.search;
  params.record_expanded = !o.image.empty();
  params.objective = o.objective.value_or(planning::Objective::kDistance);
  const bool aware = direction_aware(o);
  const bool has_elevation = input.layers.has("elevation");
  if ((o.max_climb_deg || o.max_descent_deg || o.max_roll_deg) && !has_elevation) {
    throw CliError(kExitUsage,
                   "--max-climb-deg, --max-descent-deg and --max-roll-deg need a map with an elevation "
                   "layer (a terrain file or a `ridgeline grid` directory); " +
                       o.map + " has none");
  }
  const std::optional<planning::VehicleParams> vehicle =
      aware ? std::optional<planning::VehicleParams>(plan_vehicle(o)) : std::nullopt;
  if (vehicle) {
    if (Status s = planning::validate_terrain_limits(*vehicle); !s) {
      throw CliError(kExitUsage, s.error().message + " (--max-climb-deg, --max-descent-deg, --max-roll-deg)");
    }
  }
  // The terrain's costs price the search when direction-aware, and measure the route (pitch, roll,
  // time, energy) whenever there is an elevation layer.
  planning::RouteParams route_params;
  route_params.search = params;
  route_params.inflation_m = std::max(0.0, o.robot_radius_m);
  route_params.vehicle = vehicle;
  route_params.prune = o.prune;
  route_params.prune_max_cells = o.limits.max_path_cells;  // longer paths are refused below: no pruning first
  static const std::vector<float> kNoElevation;
  const planning::Route route =
      planning::plan_route(original, original.geometry.center(start), original.geometry.center(goal),
                           has_elevation ? input.layers.layer("elevation") : kNoElevation, route_params);
  const grid::CostGrid& grid = route.grid;  // inflated by --robot-radius
  const planning::PlanResult& result = route.result;
  const planning::TerrainCost* terrain = route.terrain ? &*route.terrain : nullptr;
  const planning::PrunedPath* pruned = route.pruned ? &*route.pruned : nullptr;
  InterruptGuard::throw_if_interrupted("plan");
  if (result.found()) {
    check_path_cells_or_exit(result.cells.size(), o.limits, "plan");
  }

  const auto& s = result.stats;
  std::printf("status      %s\n", planning::to_string(result.status));
  if (!result.message.empty()) {
    std::printf("message     %s\n", result.message.c_str());
  }
  std::printf("algorithm   %s (%s)\n", planning::to_string(params.algorithm), planning::to_string(params.heuristic));
  std::printf("expanded    %zu\n", s.expanded);
  if (result.found()) {
    std::printf("length      %.3f m\ncost        %.3f\ninflections %zu\n", s.length_m, s.cost, s.inflection_points);
  }
  std::printf("time        %.6f s\n", s.time_s);
  if (aware) {
    std::printf("objective   %s\n", planning::to_string(params.objective));
  }
  // The route's pitch, roll, time and energy, measured once for the printout and plan.json.
  std::optional<planning::SegmentTerms> route_terms;
  if (terrain && terrain->has_elevation() && result.found()) {
    route_terms = planning::measure_path(*terrain, result.cells);
    const planning::SegmentTerms& t = *route_terms;
    std::printf("pitch       %.2f deg max (climb %.2f, descent %.2f)\nroll        %.2f deg max\n", t.max_pitch_deg(),
                t.max_climb_deg, t.max_descent_deg, t.max_roll_deg);
    std::printf("drive time  %.3f s\nenergy      %.1f J\n", t.time_s, t.energy_j);
  }
  if (pruned) {
    std::printf("pruned      %zu -> %zu inflection points, %.3f -> %.3f m\n", pruned->inflections_before,
                pruned->inflections_after, pruned->length_before_m, pruned->length_after_m);
  }

  InterruptGuard::throw_if_interrupted("plan");
  if (!o.json.empty() || !o.route.empty()) {
    const pipeline::PlanDocument doc =
        plan_document(result, params, grid.geometry, input.layers, pruned, terrain, route_terms, vehicle);
    if (!o.json.empty()) {
      check_or_exit(write_file_atomically(json_path, pipeline::plan_json_text(doc)));
    }
    if (!o.route.empty() && result.found()) {
      check_or_exit(terrain::write_route(o.route, pipeline::route_of_plan(doc)));
    } else if (!o.route.empty()) {
      std::fprintf(stderr, "ridgeline: %s not written: no path\n", o.route.c_str());
    }
  }
  if (!o.image.empty()) {
    InterruptGuard::throw_if_interrupted("plan");
    render::GridFigureContent content;
    content.expanded = result.expanded;
    content.path = result.cells;
    if (pruned) {
      content.pruned = pruned->waypoints;
    }
    if (grid.geometry.contains(start)) {
      content.start = &start;
    }
    if (grid.geometry.contains(goal)) {
      content.goal = &goal;
    }
    if (input.layers.has("elevation")) {  // terrain: the path on the hillshade, its pitch and roll below
      render::AttitudeProfile profile;
      if (terrain && terrain->has_elevation() && result.found()) {
        double along = 0.0;
        for (std::size_t k = 1; k < result.cells.size(); ++k) {
          const planning::SegmentTerms t = terrain->measure(result.cells[k - 1], result.cells[k]);
          along += t.length_m;
          profile.distance_m.push_back(along);
          profile.pitch_deg.push_back(t.max_climb_deg >= t.max_descent_deg ? t.max_climb_deg : -t.max_descent_deg);
          profile.roll_deg.push_back(t.max_roll_deg);
        }
        if (vehicle) {
          profile.max_climb_deg = vehicle->max_climb_deg;
          profile.max_descent_deg = vehicle->max_descent_deg;
          profile.max_roll_deg = vehicle->max_roll_deg;
        }
      }
      check_or_exit(
          raster::write_png(o.image, draw_terrain_plan(grid, input.layers.layer("elevation"), content.path,
                                                       content.pruned, content.start, content.goal, &profile)));
    } else {
      if (o.robot_radius_m > 0.0) {
        content.inflated = &grid;
      }
      check_or_exit(raster::write_png(o.image, render::draw_grid_figure(original, content)));
    }
  }
  return result.found() ? kExitOk : kExitNoPath;
}

}  // namespace

void register_plan(CLI::App& app, Runner& run) {
  auto o = std::make_shared<PlanOptions>();
  CLI::App* sub = app.add_subcommand("plan", "Plan a global path on a map (A* family, optional pruning)");
  sub->add_option("--map", o->map,
                  "Map to plan on: map_server YAML (.yaml), Moving AI map (.map), a terrain file (cloud, mesh, "
                  "OcTree, raster: see `ridgeline grid`) or a directory written by `ridgeline grid`")
      ->required()
      ->check(CLI::ExistingPath);
  sub->add_option("--start", o->start, "Start X,Y in metres in the map frame (cell indices with --cells)")->required();
  sub->add_option("--goal", o->goal, "Goal X,Y in metres in the map frame (cell indices with --cells)")->required();
  sub->add_flag("--cells", o->cells, "Read --start and --goal as cell indices (column, row from the bottom)");
  sub->add_flag("--prune", o->prune, "Prune the path to its visible inflection points (the paper's Sec. 3.1(2))");
  sub->add_option("--robot-radius", o->robot_radius_m, "Inflate lethal cells by this radius first [m]")
      ->check(finite_number(NumberRange::kNonNegative));
  sub->add_option("--json", o->json, "Write status, statistics and waypoints as JSON here (`-`: stdout)");
  sub->add_option("--route", o->route,
                  "Write the route (waypoints and path, z, lon/lat) here: .geojson, .gpx, .kml or .csv (GPX and "
                  "KML need a map with a CRS)");
  sub->add_option("--image", o->image,
                  "Write a PNG figure (expanded cells, path, pruned path; on terrain, pitch and roll along the "
                  "route) here");
  add_search_options(*sub, o->search);
  const char* aware_note = " (direction-aware planning on the map's elevation layer; default ";
  sub->add_option("--max-climb-deg", o->max_climb_deg,
                  std::string("Forbid moves climbing steeper than this") + aware_note +
                      compact_number(planning::VehicleParams{}.max_climb_deg) + ") [deg]")
      ->check(finite_number(NumberRange::kPositive));
  sub->add_option("--max-descent-deg", o->max_descent_deg,
                  std::string("Forbid moves descending steeper than this") + aware_note +
                      compact_number(planning::VehicleParams{}.max_descent_deg) + ") [deg]")
      ->check(finite_number(NumberRange::kPositive));
  sub->add_option("--max-roll-deg", o->max_roll_deg,
                  std::string("Forbid moves tilting sideways more than this") + aware_note +
                      compact_number(planning::VehicleParams{}.max_roll_deg) + ") [deg]")
      ->check(finite_number(NumberRange::kPositive));
  word_choice(sub->add_option("--objective", o->objective,
                              "What the path minimises: distance [m], time (speed on slope) [s] or energy "
                              "(climb, rolling resistance) [J]; direction-aware"),
              planning::objective_names(), "distance");
  add_limit_options(*sub, o->limits,
                    kLimitPoints | kLimitCells | kLimitFileSize | kLimitPathCells | kLimitImportTime | kLimitYamlSize);
  sub->callback([o, &run] { run = [o] { return run_plan(*o); }; });
}

}  // namespace ridgeline::cli
