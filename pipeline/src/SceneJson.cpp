// run.json's `parameters`: every parameter of a scene under the key a scene file gives it.
#include "RunOutputs.hpp"
#include "VehicleLimitsJson.hpp"
#include "ridgeline/grid/Units.hpp"

namespace ridgeline::pipeline {

nlohmann::json scene_parameters(const Scene& scene) {
  using nlohmann::json;
  const auto& p = scene.params;
  const auto& v = p.vehicle;
  const auto& s = p.search;
  const auto& f = p.fusion;
  const auto& a = p.apf;
  const auto& sf = p.safety;
  const auto& t = scene.terrain;
  const auto& tr = t.traversability;
  json j;
  j["mode"] = planning::to_string(p.mode);
  j["dt_s"] = p.dt_s;
  j["max_time_s"] = p.max_time_s;
  j["start"] = point(scene.setup.start);
  j["goal"] = point(scene.setup.goal);
  j["start_heading_deg"] = finite_or_null(scene.setup.start_heading_rad * kRadToDeg);
  j["vehicle"] = {{"length_m", v.length_m},
                  {"width_m", v.width_m},
                  {"footprint_radius_m", v.footprint_radius_m},
                  {"max_speed_mps", v.max_speed_mps},
                  {"max_accel_mps2", v.max_accel_mps2},
                  {"max_turn_rate_degps", v.max_turn_rate_radps * kRadToDeg},
                  {"slope_slowdown_start_deg", v.slope_slowdown_start_deg},
                  {"max_slope_deg", v.max_slope_deg},
                  {"min_slope_speed_factor", v.min_slope_speed_factor},
                  {"mass_kg", v.mass_kg},
                  {"rolling_resistance_coeff", v.rolling_resistance_coeff},
                  {"descent_recovery_fraction", v.descent_recovery_fraction}};
  j["vehicle"].update(vehicle_limits_json(v));
  j["planner"] = {{"algorithm", planning::to_string(s.algorithm)},
                  {"heuristic", planning::to_string(s.heuristic)},
                  {"exp_weight", planning::to_string(s.exp_weight)},
                  {"connectivity", planning::neighbour_count(s.connectivity)},
                  {"objective", planning::to_string(s.objective)},
                  {"direction_aware", p.direction_aware},
                  {"corner_cutting", s.allow_corner_cutting},
                  {"turn_cost_m_per_rad", s.turn_cost_m_per_rad},
                  {"cost_weight", s.cost_weight},
                  {"unknown", planning::to_string(s.unknown_policy)},
                  {"subgoal_radius_m", f.subgoal_radius_m},
                  {"goal_tolerance_m", f.goal_tolerance_m},
                  {"route_lookahead_m", f.route_lookahead_m},
                  {"plan_clearance_extra_m", f.plan_clearance_extra_m},
                  {"stagnation_window_s", f.stagnation_window_s},
                  {"stagnation_window_avoiding_s", f.stagnation_window_avoiding_s},
                  {"min_progress_m", f.min_progress_m},
                  {"max_replans", f.max_replans},
                  {"mark_radius_m", f.mark_radius_m},
                  {"mark_ahead_m", f.mark_ahead_m},
                  {"oscillation_factor", f.oscillation_factor},
                  {"goal_braking_fraction", f.goal_braking_fraction}};
  j["apf"] = {{"profile", planning::to_string(p.profile)},
              {"variant", planning::to_string(a.variant)},
              {"k_att", a.k_att},
              {"k_rep", a.k_rep},
              {"influence_radius_m", a.influence_radius_m},
              {"n", a.goal_exponent},
              {"attraction_saturation_m", a.attraction_saturation_m},
              {"goal_factor_saturation_m", a.goal_factor_saturation_m},
              {"k_rep_moving", a.k_rep_moving},
              {"moving_influence_radius_m", a.moving_influence_radius_m}};
  j["safety"] = {{"static_margin_m", sf.static_margin_m},
                 {"moving_margin_m", sf.moving_margin_m},
                 {"threat_horizon_s", sf.threat_horizon_s},
                 {"threat_buffer_m", sf.threat_buffer_m},
                 {"filter", sf.safety_filter},
                 {"filter_horizon_s", sf.filter_horizon_s},
                 {"filter_step_s", sf.filter_step_s},
                 {"filter_buffer_m", sf.filter_buffer_m},
                 {"filter_comfort_m", sf.filter_comfort_m},
                 {"filter_turn_gate_deg", sf.filter_turn_gate_rad * kRadToDeg},
                 {"filter_fan_headings", sf.filter_fan_headings},
                 {"predict_with_model", sf.predict_with_model},
                 {"predict_turn_back", sf.predict_turn_back},
                 {"predict_turn_rate", sf.predict_turn_rate},
                 {"turn_back_margin_m", sf.turn_back_margin_m},
                 {"prediction_sigmas", sf.prediction_sigmas},
                 {"predict_weave", sf.predict_weave},
                 {"weave_margin_m", sf.weave_margin_m},
                 {"predict_turn_points", sf.predict_turn_points},
                 {"predict_patrol", sf.predict_patrol},
                 {"predict_weave_path", sf.predict_weave_path}};
  j["dwa"] = {{"speed_samples", p.dwa.speed_samples},
              {"turn_samples", p.dwa.turn_samples},
              {"heading_weight", p.dwa.heading_weight},
              {"clearance_weight", p.dwa.clearance_weight},
              {"velocity_weight", p.dwa.velocity_weight},
              {"clearance_cap_m", p.dwa.clearance_cap_m},
              {"horizon_s", p.dwa.horizon_s}};
  const planning::SensingParams& se = p.sensing;
  j["sensing"] = {{"observed", se.observed},
                  {"range_m", se.range_m},
                  {"rate_hz", se.rate_hz},
                  {"position_noise_m", se.position_noise_m},
                  {"accel_noise_mps2", se.accel_noise_mps2},
                  {"track_timeout_s", se.track_timeout_s},
                  {"seed", se.seed}};
  json terrain{{"source", to_string(t.kind)}};
  if (t.kind == TerrainSourceKind::kGenerator) {
    const auto& g = t.generator;
    terrain["generator"] = {{"seed", g.seed},
                            {"size_m", g.size_m},
                            {"relief_m", g.relief_m},
                            {"wavelength_m", g.feature_wavelength_m},
                            {"gullies", g.gullies},
                            {"gully_depth_m", g.gully_depth_m},
                            {"gully_width_m", g.gully_width_m},
                            {"rocks_per_ha", g.rocks_per_ha},
                            {"trees_per_ha", g.trees_per_ha},
                            {"points_per_m2", g.points_per_m2},
                            {"noise_m", g.noise_sigma_m},
                            {"gaps_per_ha", g.gaps_per_ha}};
  } else {
    terrain["file"] = t.path;
  }
  if (!t.elevation_path.empty()) {
    terrain["elevation"] = t.elevation_path;
  }
  if (!t.slope_path.empty()) {
    terrain["slope"] = t.slope_path;
  }
  if (t.kind != TerrainSourceKind::kMap) {
    terrain["cell_m"] = t.cell_m;
    terrain["octree_m"] = t.octree_m;
    terrain["max_cells"] = t.max_cells;
    terrain["max_points"] = t.max_points;
    terrain["import_timeout_s"] = t.import_timeout_s;
    if (!t.classes.empty()) {
      terrain["classes"] = t.classes;
    }
    terrain["keep_withheld"] = t.keep_withheld;
    terrain["up"] = terrain::to_string(t.up_axis);
    terrain["t_srs"] = t.target_crs.known() ? nlohmann::json(t.target_crs.label()) : nlohmann::json(nullptr);
    terrain["s_srs"] = t.source_crs.known() ? nlohmann::json(t.source_crs.label()) : nlohmann::json(nullptr);
    terrain["resample"] = terrain::to_string(t.resample);
    terrain["traversability"] = {{"safe_slope_deg", tr.safe_slope_deg},
                                 {"max_slope_deg", tr.max_slope_deg},
                                 {"slope_weight", tr.slope_weight},
                                 {"safe_rise_m", tr.safe_rise_m},
                                 {"max_rise_m", tr.max_rise_m},
                                 {"safe_drop_m", tr.safe_drop_m},
                                 {"max_drop_m", tr.max_drop_m},
                                 {"step_weight", tr.step_weight},
                                 {"safe_roughness_m", tr.safe_roughness_m},
                                 {"max_roughness_m", tr.max_roughness_m},
                                 {"roughness_weight", tr.roughness_weight},
                                 {"safe_gully_depth_m", tr.safe_gully_depth_m},
                                 {"max_gully_depth_m", tr.max_gully_depth_m},
                                 {"gully_weight", tr.gully_weight},
                                 {"clearance_height_m", tr.clearance_height_m},
                                 {"roughness_radius_m", tr.roughness_radius_m},
                                 {"step_radius_m", tr.step_radius_m},
                                 {"gully_max_width_m", tr.gully_max_width_m},
                                 {"gully_min_depth_m", tr.gully_min_depth_m},
                                 {"hole_fill_radius_m", tr.hole_fill_radius_m},
                                 {"unknown_policy", terrain::to_string(tr.unknown_policy)},
                                 {"unknown_cost", tr.unknown_cost}};
  }
  j["terrain"] = terrain;
  const auto& r = scene.render;
  json cameras = json::array();
  for (render::CameraMode m : r.cameras) {
    cameras.push_back(render::to_string(m));
  }
  j["render"] = {{"enabled", r.enabled},
                 {"cameras", cameras},
                 {"every", r.every},
                 {"max_frames", r.max_frames},
                 {"width_px", r.width_px},
                 {"height_px", r.height_px},
                 {"msaa", r.msaa_samples},
                 {"fxaa", r.fxaa},
                 {"layer", render::to_string(r.layer)},
                 {"colormap", render::to_string(r.colormap)},
                 {"z_scale", r.z_scale},
                 {"summary", r.summary}};
  if (!r.vehicle_model.empty()) {
    j["render"]["vehicle_model"] = r.vehicle_model;
  }
  json obstacles = json::array();
  for (const auto& o : scene.setup.moving_obstacles) {
    obstacles.push_back({{"id", o.id},
                         {"model", planning::to_string(o.model)},
                         {"from", point(o.from)},
                         {"to", point(o.to)},
                         {"speed_mps", o.speed_mps},
                         {"radius_m", o.radius_m},
                         {"amplitude_m", o.amplitude_m},
                         {"wavelength_m", o.wavelength_m},
                         {"phase_s", o.phase_s}});
  }
  j["moving_obstacles"] = obstacles;
  if (scene.camera) {
    const auto& c = *scene.camera;
    j["camera"] = {{"eye", {c.eye_m.x(), c.eye_m.y(), c.eye_m.z()}},
                   {"target", {c.target_m.x(), c.target_m.y(), c.target_m.z()}},
                   {"fov_deg", c.fov_deg}};
  }
  return j;
}

}  // namespace ridgeline::pipeline
