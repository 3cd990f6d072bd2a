#pragma once

#include <nlohmann/json.hpp>

#include "ridgeline/planning/PathPruning.hpp"
#include "ridgeline/planning/PlanResult.hpp"
#include "ridgeline/planning/SearchParams.hpp"
#include "ridgeline/terrain/GridGeometry.hpp"

namespace ridgeline::cli {

//! A list of cells as [{"cell": [x, y], "world": [x_m, y_m]}, ...].
nlohmann::json cells_to_json(const std::vector<terrain::Index>& cells, const terrain::GridGeometry& geometry);

//! The plan's status, statistics and waypoints; `pruned` may be null.
nlohmann::json plan_to_json(const planning::PlanResult& result, const planning::SearchParams& params,
                            const terrain::GridGeometry& geometry, const planning::PrunedPath* pruned);

}  // namespace ridgeline::cli
