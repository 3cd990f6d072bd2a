// plan.json and the route of a plan; see docs/outputs.md.
#include "ridgeline/pipeline/PlanOutput.hpp"

#include <nlohmann/json.hpp>

#include <cmath>

#include "VehicleLimitsJson.hpp"
#include "ridgeline/pipeline/CrsJson.hpp"

namespace ridgeline::pipeline {
namespace {

nlohmann::json point_json(const terrain::RoutePoint& p, const grid::GridGeometry& g) {
  const grid::Index c = g.cell_at(p.xy_m);
  nlohmann::json j{{"cell", {c.x(), c.y()}}, {"world", {p.xy_m.x(), p.xy_m.y()}}};
  if (p.has_z()) {
    j["z"] = p.z_m;
  }
  if (p.has_lon_lat()) {
    j["lon"] = p.lon_deg;
    j["lat"] = p.lat_deg;
  }
  return j;
}

nlohmann::json points_json(const std::vector<terrain::RoutePoint>& ps, const grid::GridGeometry& g) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& p : ps) {
    a.push_back(point_json(p, g));
  }
  return a;
}

nlohmann::json grid_json(const grid::GridGeometry& g) {
  nlohmann::json j{{"width", g.width},
                   {"height", g.height},
                   {"resolution_m", g.resolution_m},
                   {"origin_m", {g.origin_m.x(), g.origin_m.y()}}};
  if (g.crs.known()) {
    j["crs"] = crs_json(g.crs);
  }
  return j;
}

nlohmann::json terms_json(const planning::SegmentTerms& t) {
  return {{"length_m", t.length_m},           {"max_pitch_deg", t.max_pitch_deg()},
          {"max_climb_deg", t.max_climb_deg}, {"max_descent_deg", t.max_descent_deg},
          {"max_roll_deg", t.max_roll_deg},   {"time_s", t.time_s},
          {"energy_j", t.energy_j},           {"within_limits", t.allowed()}};
}

}  // namespace

std::string plan_json_text(const PlanDocument& doc) {
  const grid::GridGeometry& g = doc.geometry;
  nlohmann::json j;
  j["status"] = doc.status;
  if (!doc.message.empty()) {
    j["message"] = doc.message;
  }
  j["algorithm"] = planning::to_string(doc.search.algorithm);
  j["heuristic"] = planning::to_string(doc.search.heuristic);
  j["connectivity"] = planning::neighbour_count(doc.search.connectivity);
  if (doc.vehicle) {
    j["objective"] = planning::to_string(doc.search.objective);
    j["vehicle_limits"] = vehicle_limits_json(*doc.vehicle);
  }
  j["corner_cutting"] = doc.search.allow_corner_cutting;
  j["turn_cost_m_per_rad"] = doc.search.turn_cost_m_per_rad;
  j["grid"] = grid_json(g);
  const auto& s = doc.stats;
  j["stats"] = {{"expanded", s.expanded},       {"generated", s.generated},
                {"length_m", s.length_m},       {"cost", s.cost},
                {"time_s", s.time_s},           {"inflection_points", s.inflection_points},
                {"path_cells", doc.path.size()}};
  if (doc.route) {
    j["route"] = terms_json(*doc.route);
  }
  j["path"] = points_json(doc.path, g);
  j["waypoints"] = points_json(doc.waypoints, g);
  if (doc.pruned) {
    const planning::PrunedPath& p = *doc.pruned;
    j["pruned"] = {{"waypoints", j["waypoints"]},
                   {"inflections_before", p.inflections_before},
                   {"inflections_after", p.inflections_after},
                   {"length_before_m", p.length_before_m},
                   {"length_after_m", p.length_after_m},
                   {"cost_before", p.cost_before},
                   {"cost_after", p.cost_after}};
    if (doc.pruned_route) {
      j["pruned"]["route"] = terms_json(*doc.pruned_route);
    }
  }
  if (doc.replans) {
    nlohmann::json replans = nlohmann::json::array();
    for (const ReplanRecord& r : *doc.replans) {
      nlohmann::json rp{{"t", r.t_s}, {"path", points_json(r.path, g)}, {"waypoints", points_json(r.waypoints, g)}};
      if (std::isfinite(r.mark.x())) {
        rp["mark"] = {r.mark.x(), r.mark.y()};  // the stagnation point marked as an obstacle for this plan
      }
      replans.push_back(rp);
    }
    j["replans"] = replans;
  }
  return j.dump(1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

terrain::Route route_of_plan(const PlanDocument& doc, const std::vector<terrain::RoutePoint>& driven) {
  using Kind = terrain::RouteLine::Kind;
  terrain::Route route;
  route.crs = doc.geometry.crs;
  route.waypoints = doc.waypoints;
  route.lines.push_back({Kind::kPlanned, "path", doc.path});
  if (doc.replans) {
    for (std::size_t k = 0; k < doc.replans->size(); ++k) {
      route.lines.push_back({Kind::kPlanned, "replan_" + std::to_string(k + 1), (*doc.replans)[k].path});
    }
  }
  if (!driven.empty()) {
    route.lines.push_back({Kind::kDriven, "driven", driven});
  }
  return route;
}

}  // namespace ridgeline::pipeline
