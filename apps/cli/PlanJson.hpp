#pragma once

#include <nlohmann/json.hpp>

#include <string>

#include "ridgeline/planning/PathPruning.hpp"
#include "ridgeline/planning/PlanResult.hpp"
#include "ridgeline/planning/SearchParams.hpp"
#include "ridgeline/terrain/GridGeometry.hpp"

namespace ridgeline::cli {

//! `j` as JSON text; bytes that are not UTF-8 (legal in Linux paths and in a scene's `name`)
//! become U+FFFD instead of making nlohmann::json throw. `indent` < 0: one line.
inline std::string json_text(const nlohmann::json& j, int indent = -1) {
  return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

//! A list of cells as [{"cell": [x, y], "world": [x_m, y_m]}, ...].
nlohmann::json cells_to_json(const std::vector<terrain::Index>& cells, const terrain::GridGeometry& geometry);

//! The plan's status, statistics and waypoints; `pruned` may be null.
nlohmann::json plan_to_json(const planning::PlanResult& result, const planning::SearchParams& params,
                            const terrain::GridGeometry& geometry, const planning::PrunedPath* pruned);

}  // namespace ridgeline::cli
