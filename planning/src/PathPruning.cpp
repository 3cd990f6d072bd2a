#include "ridgeline/planning/PathPruning.hpp"

#include <cmath>

#include "ridgeline/planning/PlanResult.hpp"

namespace ridgeline::planning {
namespace {

// The pruning for any model with geometry() and segment_cost(a, b) (+infinity when not allowed).
template <class Model>
PrunedPath prune_with(const Model& model, const std::vector<Index>& path) {
  PrunedPath out;
  if (path.empty()) {
    return out;
  }
  const double res = model.geometry().resolution_m;
  // Cost from the start to each cell along the path, priced by the same model as the shortcuts.
  std::vector<double> prefix(path.size(), 0.0);
  for (std::size_t i = 1; i < path.size(); ++i) {
    prefix[i] = prefix[i - 1] + model.segment_cost(path[i - 1], path[i]);
  }
  const std::vector<std::size_t> corners = inflection_indices(path);
  out.inflections_before = corners.size() >= 2 ? corners.size() - 2 : 0;
  out.length_before_m = polyline_length(path, res);
  out.cost_before = prefix.back();

  // A shortcut between path[i] and path[j] must be free and no costlier than the path between them.
  auto acceptable = [&](std::size_t i, std::size_t j) {
    const double shortcut = model.segment_cost(path[i], path[j]);
    const double along = prefix[j] - prefix[i];
    return std::isfinite(shortcut) && shortcut <= along + 1e-9 * std::max(1.0, along);
  };

  out.waypoints.push_back(path[corners.front()]);
  std::size_t anchor = 0;
  double cost_after = 0.0;
  while (anchor + 1 < corners.size()) {
    // The next inflection point is always kept if nothing further is reachable: the path between
    // two consecutive inflection points is one straight run of the path itself.
    std::size_t keep = anchor + 1;
    for (std::size_t j = anchor + 2; j < corners.size(); ++j) {
      if (!acceptable(corners[anchor], corners[j])) {
        break;
      }
      keep = j;
    }
    const double piece = model.segment_cost(path[corners[anchor]], path[corners[keep]]);
    cost_after += std::isfinite(piece) ? piece : prefix[corners[keep]] - prefix[corners[anchor]];
    out.waypoints.push_back(path[corners[keep]]);
    anchor = keep;
  }
  out.inflections_after = out.waypoints.size() >= 2 ? out.waypoints.size() - 2 : 0;
  out.length_after_m = polyline_length(out.waypoints, res);
  out.cost_after = cost_after;
  return out;
}

}  // namespace

PrunedPath prune_path(const CostModel& model, const std::vector<Index>& path) { return prune_with(model, path); }

PrunedPath prune_path(const TerrainCost& cost, const std::vector<Index>& path) { return prune_with(cost, path); }

}  // namespace ridgeline::planning
