#pragma once
// Writers of the run directory's files (private to the pipeline library).
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "ridgeline/pipeline/PlanOutput.hpp"
#include "ridgeline/pipeline/Scene.hpp"
#include "ridgeline/raster/Image.hpp"
#include "ridgeline/run/RunRecord.hpp"
#include "ridgeline/terrain/EsriAscii.hpp"

namespace ridgeline::pipeline {

//! `j` as JSON text; bytes that are not UTF-8 (legal in Linux paths and in a scene's `name`)
//! become U+FFFD instead of making nlohmann::json throw. `indent` < 0: one line.
inline std::string json_text(const nlohmann::json& j, int indent = -1) {
  return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

nlohmann::json point(const planning::Position& p);
nlohmann::json points(const std::vector<planning::Position>& ps);
//! A JSON number, or null for +-inf and NaN (JSON has neither).
nlohmann::json finite_or_null(double v);
//! trajectory.csv: t,x,y,z,heading,speed,subgoal,dist_static,dist_moving,mode, and pitch,roll [deg]
//! when they are given (one per row: a run on terrain with elevation).
std::string trajectory_csv(const planning::SimulationResult& r, const std::vector<double>& pitch_deg = {},
                           const std::vector<double>& roll_deg = {});
//! obstacles.csv: t,id,x,y,radius.
std::string obstacles_csv(const planning::SimulationResult& r);
//! The run's events as events.json records them (run::events_json writes them).
std::vector<run::RunEvent> run_events(const planning::SimulationResult& r);
//! plan.json of a run: the first plan, its replans, points with z (elevation layer) and lon/lat.
Expected<PlanDocument> plan_document(const Scene& scene, const grid::CostGrid& grid, const grid::LayeredGrid& layers,
                                     const planning::SimulationResult& r);
//! route.geojson of a run: the plan's route and the driven trajectory.
Expected<terrain::Route> run_route(const PlanDocument& doc, const grid::LayeredGrid& layers,
                                   const planning::SimulationResult& r);
//! The cost grid as written to grid/cost.asc: lethal -1, unknown NaN (NODATA).
grid::Raster cost_raster(const grid::CostGrid& grid);
//! run.png: the run from above on the cost grid (plans, driven path, obstacle tracks, events).
raster::Image run_figure(const Scene& scene, const grid::CostGrid& grid, const planning::SimulationResult& r);
//! True for the paths (relative to the run directory) of the files a run writes, whatever the run:
//! trajectory.csv, run.json, summary.png, grid/<layer>.{asc,png}, frames/<camera>/frame_N.png ...
//! Only these are replaced or removed in a run directory; anything else there is the user's.
bool is_run_output(const std::string& relative);
//! True for the folders a run writes into: grid, frames, frames/<camera>.
bool is_run_output_folder(const std::string& relative);
//! Every parameter of the scene, nested by section, with the names a scene file uses.
nlohmann::json scene_parameters(const Scene& scene);

}  // namespace ridgeline::pipeline
