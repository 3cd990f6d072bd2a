#include "cli/PlanJson.hpp"

#include "cli/SearchOptions.hpp"

namespace ridgeline::cli {

nlohmann::json cells_to_json(const std::vector<terrain::Index>& cells, const terrain::GridGeometry& geometry) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& c : cells) {
    const terrain::Position p = geometry.center(c);
    out.push_back({{"cell", {c.x(), c.y()}}, {"world", {p.x(), p.y()}}});
  }
  return out;
}

nlohmann::json plan_to_json(const planning::PlanResult& result, const planning::SearchParams& params,
                            const terrain::GridGeometry& geometry, const planning::PrunedPath* pruned) {
  nlohmann::json j;
  j["status"] = planning::to_string(result.status);
  if (!result.message.empty()) {
    j["message"] = result.message;
  }
  j["algorithm"] = algorithm_name(params.algorithm);
  j["heuristic"] = heuristic_name(params.heuristic);
  j["connectivity"] = params.connectivity == planning::Connectivity::kFour ? 4 : 8;
  j["corner_cutting"] = params.allow_corner_cutting;
  j["grid"] = {{"width", geometry.width},
               {"height", geometry.height},
               {"resolution_m", geometry.resolution_m},
               {"origin_m", {geometry.origin_m.x(), geometry.origin_m.y()}}};
  const auto& s = result.stats;
  j["stats"] = {{"expanded", s.expanded},   {"generated", s.generated}, {"length_m", s.length_m},
                {"cost", s.cost},           {"time_s", s.time_s},       {"inflection_points", s.inflection_points},
                {"path_cells", result.cells.size()}};
  j["path"] = cells_to_json(result.cells, geometry);
  if (pruned != nullptr) {
    j["pruned"] = {{"waypoints", cells_to_json(pruned->waypoints, geometry)},
                   {"inflections_before", pruned->inflections_before},
                   {"inflections_after", pruned->inflections_after},
                   {"length_before_m", pruned->length_before_m},
                   {"length_after_m", pruned->length_after_m},
                   {"cost_before", pruned->cost_before},
                   {"cost_after", pruned->cost_after}};
  }
  return j;
}

}  // namespace ridgeline::cli
