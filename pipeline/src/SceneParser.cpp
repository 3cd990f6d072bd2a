// Scene files: the YAML format documented in docs/running.md, "Scene files".
#include <sys/stat.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <vector>

#include <yaml-cpp/eventhandler.h>

#include "SceneYaml.hpp"
#include "YamlSection.hpp"
#include "ridgeline/grid/Format.hpp"
#include "ridgeline/grid/Limits.hpp"
#include "ridgeline/pipeline/Scene.hpp"
#include "ridgeline/pipeline/VehicleFile.hpp"
#include "ridgeline/terrain/Georeference.hpp"

namespace ridgeline::pipeline {

const char* to_string(TerrainSourceKind kind) {
  switch (kind) {
    case TerrainSourceKind::kMap:
      return "map";
    case TerrainSourceKind::kFile:
      return "file";
    case TerrainSourceKind::kGenerator:
      return "generator";
  }
  return "?";
}

namespace yaml {
std::string resolve_path(const std::string& base_dir, const std::string& p) {
  namespace fs = std::filesystem;
  if (p.empty() || fs::path(p).is_absolute()) {
    return p;
  }
  return (fs::path(base_dir.empty() ? "." : base_dir) / p).lexically_normal().string();
}
}  // namespace yaml

// planning::validate names SimulationParams' fields (fusion.subgoal_radius_m); a scene file's
// reader knows them by their keys (planner.subgoal_radius_m). The fields whose key differs.
std::string in_scene_keys(std::string message) {
  static const std::pair<const char*, const char*> kKeys[] = {
      {"fusion.", "planner."},
      {"search.", "planner."},
      {"apf.goal_exponent", "apf.n"},
      {"vehicle.max_turn_rate_radps", "vehicle.max_turn_rate_degps"},
      {"safety.filter_turn_gate_rad must be in (0, pi]", "safety.filter_turn_gate_deg must be in (0, 180]"},
      {"safety.safety_filter", "safety.filter"},
  };
  for (const auto& [field, key] : kKeys) {
    for (std::size_t at = message.find(field); at != std::string::npos; at = message.find(field, at)) {
      message.replace(at, std::strlen(field), key);
      at += std::strlen(key);
    }
  }
  return message;
}

namespace {

using yaml::Section;

bool is_directory(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) {
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return ext.empty() ? ext : ext.substr(1);
}

void parse_vehicle(Section s, planning::VehicleParams& v) {
  s.positive("length_m", v.length_m);
  s.positive("width_m", v.width_m);
  s.positive("footprint_radius_m", v.footprint_radius_m);
  s.positive("max_speed_mps", v.max_speed_mps);
  s.positive("max_accel_mps2", v.max_accel_mps2);
  s.angle_deg("max_turn_rate_degps", v.max_turn_rate_radps);
  s.number("slope_slowdown_start_deg", v.slope_slowdown_start_deg);
  s.number("max_slope_deg", v.max_slope_deg);
  s.number("min_slope_speed_factor", v.min_slope_speed_factor);
  s.number("max_climb_deg", v.max_climb_deg);
  s.number("safe_climb_deg", v.safe_climb_deg);
  s.number("max_descent_deg", v.max_descent_deg);
  s.number("safe_descent_deg", v.safe_descent_deg);
  s.number("max_roll_deg", v.max_roll_deg);
  s.number("safe_roll_deg", v.safe_roll_deg);
  s.number("mass_kg", v.mass_kg);
  s.number("rolling_resistance_coeff", v.rolling_resistance_coeff);
  s.number("descent_recovery_fraction", v.descent_recovery_fraction);
  s.finish();
}

void parse_planner(Section s, planning::SimulationParams& p) {
  auto& search = p.search;
  s.choice("algorithm", search.algorithm, planning::algorithm_names());
  s.choice("heuristic", search.heuristic, planning::heuristic_names());
  s.choice("exp_weight", search.exp_weight, planning::exp_weight_names());
  int connectivity = planning::neighbour_count(search.connectivity);
  if (s.integer("connectivity", connectivity, 4, 16)) {
    if (const auto c = planning::connectivity_from_count(connectivity)) {
      search.connectivity = *c;
    } else {
      s.fail(s.node()["connectivity"], "`" + s.name("connectivity") + "` must be 4, 8 or 16");
    }
  }
  s.choice("objective", search.objective, planning::objective_names());
  s.boolean("direction_aware", p.direction_aware);
  s.boolean("corner_cutting", search.allow_corner_cutting);
  s.number("turn_cost_m_per_rad", search.turn_cost_m_per_rad);
  s.number("cost_weight", search.cost_weight);
  s.choice("unknown", search.unknown_policy, planning::unknown_policy_names());
  auto& f = p.fusion;
  s.number("subgoal_radius_m", f.subgoal_radius_m);
  s.number("goal_tolerance_m", f.goal_tolerance_m);
  s.number("route_lookahead_m", f.route_lookahead_m);
  s.number("plan_clearance_extra_m", f.plan_clearance_extra_m);
  s.number("stagnation_window_s", f.stagnation_window_s);
  s.number("stagnation_window_avoiding_s", f.stagnation_window_avoiding_s);
  s.number("min_progress_m", f.min_progress_m);
  s.integer("max_replans", f.max_replans, 0, 1000);
  s.number("mark_radius_m", f.mark_radius_m);
  s.number("mark_ahead_m", f.mark_ahead_m);
  s.number("oscillation_factor", f.oscillation_factor);
  s.number("goal_braking_fraction", f.goal_braking_fraction);
  s.finish();
}

void parse_apf(Section s, planning::ApfParams& a) {
  s.get("profile");  // read first, by parse_scene: it sets the defaults of the other keys
  s.choice("variant", a.variant, planning::apf_variant_names());
  s.number("k_att", a.k_att);
  s.number("k_rep", a.k_rep);
  s.number("influence_radius_m", a.influence_radius_m);
  s.number("n", a.goal_exponent);
  s.number("attraction_saturation_m", a.attraction_saturation_m);
  s.number("goal_factor_saturation_m", a.goal_factor_saturation_m);
  s.number("k_rep_moving", a.k_rep_moving);
  s.number("moving_influence_radius_m", a.moving_influence_radius_m);
  s.finish();
}

void parse_safety(Section s, planning::SafetyParams& p) {
  s.number("static_margin_m", p.static_margin_m);
  s.number("moving_margin_m", p.moving_margin_m);
  s.number("threat_horizon_s", p.threat_horizon_s);
  s.number("threat_buffer_m", p.threat_buffer_m);
  s.boolean("filter", p.safety_filter);
  s.number("filter_horizon_s", p.filter_horizon_s);
  s.number("filter_step_s", p.filter_step_s);
  s.number("filter_buffer_m", p.filter_buffer_m);
  s.number("filter_comfort_m", p.filter_comfort_m);
  s.angle_deg("filter_turn_gate_deg", p.filter_turn_gate_rad);
  s.integer("filter_fan_headings", p.filter_fan_headings, 4, 64);
  s.boolean("predict_with_model", p.predict_with_model);
  s.boolean("predict_turn_back", p.predict_turn_back);
  s.boolean("predict_turn_rate", p.predict_turn_rate);
  s.number("turn_back_margin_m", p.turn_back_margin_m);
  s.number("prediction_sigmas", p.prediction_sigmas);
  s.boolean("predict_weave", p.predict_weave);
  s.number("weave_margin_m", p.weave_margin_m);
  s.boolean("predict_turn_points", p.predict_turn_points);
  s.boolean("predict_patrol", p.predict_patrol);
  s.boolean("predict_weave_path", p.predict_weave_path);
  s.finish();
}

void parse_dwa(Section s, planning::DwaParams& p) {
  s.integer("speed_samples", p.speed_samples, 2, 100);
  s.integer("turn_samples", p.turn_samples, 2, 200);
  s.number("heading_weight", p.heading_weight);
  s.number("clearance_weight", p.clearance_weight);
  s.number("velocity_weight", p.velocity_weight);
  s.positive("clearance_cap_m", p.clearance_cap_m);
  s.positive("horizon_s", p.horizon_s);
  s.finish();
}

void parse_sensing(Section s, planning::SensingParams& p) {
  s.boolean("observed", p.observed);
  s.positive("range_m", p.range_m);
  s.positive("rate_hz", p.rate_hz);
  s.number("position_noise_m", p.position_noise_m);
  s.positive("accel_noise_mps2", p.accel_noise_mps2);
  s.positive("track_timeout_s", p.track_timeout_s);
  s.integer("seed", p.seed, 0, std::numeric_limits<long long>::max());
  s.finish();
}

planning::MovingObstacle parse_obstacle(Section s, int index) {
  planning::MovingObstacle o;
  o.id = index;
  s.integer("id", o.id, -1000000, 1000000);
  s.require("model");
  s.choice("model", o.model, planning::motion_model_names());
  s.require("from");
  s.vector("from", o.from, 2, "a list of two numbers [x, y] (metres)");
  s.require("to");
  s.vector("to", o.to, 2, "a list of two numbers [x, y] (metres)");
  s.number("speed_mps", o.speed_mps);
  s.positive("radius_m", o.radius_m);
  s.number("amplitude_m", o.amplitude_m);
  s.number("wavelength_m", o.wavelength_m);
  s.number("phase_s", o.phase_s);
  s.finish();
  return o;
}

void parse_generator(Section s, terrain::SyntheticTerrainParams& g) {
  s.integer("seed", g.seed, 0, std::numeric_limits<long long>::max());
  s.positive("size_m", g.size_m);
  if (g.size_m > 100000.0) {
    s.fail(s.node()["size_m"], "`" + s.name("size_m") + "` must be at most 100000 m");
  }
  s.number("relief_m", g.relief_m);
  s.positive("wavelength_m", g.feature_wavelength_m);
  s.integer("gullies", g.gullies, 0, 1000);
  s.number("gully_depth_m", g.gully_depth_m);
  s.positive("gully_width_m", g.gully_width_m);
  s.number("rocks_per_ha", g.rocks_per_ha);
  s.number("trees_per_ha", g.trees_per_ha);
  s.positive("points_per_m2", g.points_per_m2);
  s.number("noise_m", g.noise_sigma_m);
  s.number("gaps_per_ha", g.gaps_per_ha);
  for (const char* key : {"relief_m", "gully_depth_m", "rocks_per_ha", "trees_per_ha", "noise_m", "gaps_per_ha"}) {
    if (s.has(key) && s.node()[key].as<double>(0.0) < 0.0) {
      s.fail(s.node()[key], "`" + s.name(key) + "` must be >= 0");
    }
  }
  // Each rock, tree and gap is an object in memory: 1e9 per hectare took 8 GB.
  for (const char* key : {"rocks_per_ha", "trees_per_ha", "gaps_per_ha"}) {
    if (s.has(key) && s.node()[key].as<double>(0.0) > terrain::kMaxObjectsPerHa) {
      s.fail(s.node()[key],
             "`" + s.name(key) + "` must be at most " + std::to_string(static_cast<int>(terrain::kMaxObjectsPerHa)));
    }
  }
  s.finish();
}

void parse_terrain(Section s, TerrainSource& t, const std::string& base_dir, const SceneLimits& limits) {
  std::string file;
  const bool has_file = s.text("file", file);
  const bool has_generator = s.has("generator");
  if (has_file == has_generator) {
    s.fail(s.node(), "`terrain` needs exactly one of `file` (a terrain scan) and `generator` (synthetic terrain)");
  }
  if (has_file) {
    t.kind = TerrainSourceKind::kFile;
    t.path = yaml::resolve_path(base_dir, file);
  } else {
    t.kind = TerrainSourceKind::kGenerator;
    parse_generator(s.section("generator"), t.generator);
  }
  if (s.has("cell_m")) {
    s.number("cell_m", t.cell_m);
    if (!(t.cell_m >= 0.0) || (t.kind == TerrainSourceKind::kGenerator && !(t.cell_m > 0.0))) {
      s.fail(s.node()["cell_m"], "`" + s.name("cell_m") + "` must be > 0 (0 keeps a raster's own cells, files only)");
    }
  }
  s.number("octree_m", t.octree_m);
  s.integer("max_cells", t.max_cells, 1, std::numeric_limits<long long>::max());
  s.integer("max_points", t.max_points, 1, std::numeric_limits<long long>::max());
  s.number("import_timeout_s", t.import_timeout_s);
  if (!(t.import_timeout_s > 0.0)) {
    s.fail(s.node()["import_timeout_s"], "`" + s.name("import_timeout_s") + "` must be > 0 [s]");
  }
  if (const YAML::Node n = s.get("classes")) {
    if (!n.IsSequence() || n.size() == 0) {
      s.fail(n, "`" + s.name("classes") + "` must be a non-empty list of LAS classes (0-255), e.g. [2, 3]");
    }
    for (const auto& c : n) {
      const auto code = s.as<int>(c, "classes", "a list of LAS classes (0-255)");
      if (code < 0 || code > 255) {
        s.fail(c, "`" + s.name("classes") + "`: " + std::to_string(code) + " is not a LAS class (0-255)");
      }
      t.classes.push_back(code);
    }
  }
  s.boolean("keep_withheld", t.keep_withheld);
  std::string up;
  if (s.text("up", up)) {
    Expected<terrain::UpAxis> axis = terrain::up_axis_from_string(up);
    if (!axis) {
      s.fail(s.node()["up"], "`" + s.name("up") + "`: " + axis.error().message);
    }
    t.up_axis = *axis;
  }
  // CRSs and raster resampling, as grid's --t-srs, --s-srs and --resample.
  for (const auto& [key, crs] : {std::pair<const char*, grid::Crs*>{"t_srs", &t.target_crs},
                                 std::pair<const char*, grid::Crs*>{"s_srs", &t.source_crs}}) {
    std::string text;
    if (s.text(key, text)) {
      Expected<grid::Crs> parsed = terrain::crs_from_user_input(text);
      if (!parsed) {
        s.fail(s.node()[key], "`" + s.name(key) + "`: " + parsed.error().message);
      }
      if (std::string(key) == "t_srs" && !parsed->metric()) {
        s.fail(s.node()[key],
               "`" + s.name(key) + "`: the grid's CRS must be projected in metres, not " + parsed->linear_unit);
      }
      *crs = *parsed;
    }
  }
  std::string resample;
  if (s.text("resample", resample)) {
    Expected<terrain::Resample> r = terrain::resample_from_string(resample);
    if (!r) {
      s.fail(s.node()["resample"], "`" + s.name("resample") + "`: " + r.error().message);
    }
    t.resample = *r;
  }
  std::string vehicle_file;
  if (s.text("vehicle", vehicle_file)) {
    t.vehicle_path = yaml::resolve_path(base_dir, vehicle_file);
    Expected<terrain::TraversabilityParams> v = load_vehicle_file(t.vehicle_path, limits.max_yaml_bytes);
    if (!v) {
      s.fail(s.node()["vehicle"], v.error().message, v.error().limit);
    }
    t.traversability = *v;
  }
  if (s.has("traversability")) {
    parse_traversability(s.section("traversability"), t.traversability);
  }
  s.finish();
}

void parse_render(Section s, RenderSettings& r, const std::string& base_dir) {
  s.boolean("enabled", r.enabled);
  if (const YAML::Node n = s.get("cameras")) {
    if (!n.IsSequence() || n.size() == 0) {
      s.fail(n, "`" + s.name("cameras") + "` must be a non-empty list of " + enum_choices(render::camera_mode_names()));
    }
    r.cameras.clear();
    std::set<render::CameraMode> seen;
    for (const auto& c : n) {
      const std::string name = s.as<std::string>(c, "cameras", "a camera name");
      const auto mode = render::camera_mode_from_string(name);
      if (!mode) {
        s.fail(c, "`" + s.name("cameras") + "`: unknown camera '" + name + "' (" +
                      enum_choices(render::camera_mode_names()) + ")");
      }
      if (seen.insert(*mode).second) {
        r.cameras.push_back(*mode);
      }
    }
  }
  s.integer("every", r.every, 1, 1000000);
  s.integer("max_frames", r.max_frames, 1, 1000000);
  s.integer("width_px", r.width_px, 16, 8192);
  s.integer("height_px", r.height_px, 16, 8192);
  s.integer("msaa", r.msaa_samples, 1, 4);
  if (r.msaa_samples == 3) {
    s.fail(s.node()["msaa"], "`" + s.name("msaa") + "` must be 1, 2 or 4");
  }
  s.boolean("fxaa", r.fxaa);
  s.choice("layer", r.layer, render::color_layer_names());
  s.choice("colormap", r.colormap, render::color_map_names());
  s.positive("z_scale", r.z_scale);
  std::string model;
  if (s.text("vehicle_model", model)) {
    r.vehicle_model = yaml::resolve_path(base_dir, model);
  }
  s.boolean("summary", r.summary);
  s.finish();
}

}  // namespace

void parse_traversability(yaml::Section s, terrain::TraversabilityParams& p) {
  const std::pair<const char*, double*> fields[] = {{"safe_slope_deg", &p.safe_slope_deg},
                                                    {"max_slope_deg", &p.max_slope_deg},
                                                    {"slope_weight", &p.slope_weight},
                                                    {"safe_rise_m", &p.safe_rise_m},
                                                    {"max_rise_m", &p.max_rise_m},
                                                    {"safe_drop_m", &p.safe_drop_m},
                                                    {"max_drop_m", &p.max_drop_m},
                                                    {"step_weight", &p.step_weight},
                                                    {"safe_roughness_m", &p.safe_roughness_m},
                                                    {"max_roughness_m", &p.max_roughness_m},
                                                    {"roughness_weight", &p.roughness_weight},
                                                    {"safe_gully_depth_m", &p.safe_gully_depth_m},
                                                    {"max_gully_depth_m", &p.max_gully_depth_m},
                                                    {"gully_weight", &p.gully_weight},
                                                    {"footprint_radius_m", &p.footprint_radius_m},
                                                    {"clearance_height_m", &p.clearance_height_m},
                                                    {"safety_margin_m", &p.safety_margin_m},
                                                    {"roughness_radius_m", &p.roughness_radius_m},
                                                    {"step_radius_m", &p.step_radius_m},
                                                    {"gully_max_width_m", &p.gully_max_width_m},
                                                    {"gully_min_depth_m", &p.gully_min_depth_m},
                                                    {"hole_fill_radius_m", &p.hole_fill_radius_m},
                                                    {"unknown_cost", &p.unknown_cost}};
  for (const auto& [key, field] : fields) {
    s.number(key, *field);
  }
  s.choice("unknown_policy", p.unknown_policy, terrain::unknown_policy_names());
  s.finish();
  if (Status st = terrain::validate(p); !st) {
    s.fail(s.node(), "`" + s.prefix() + "`: " + st.error().message);
  }
}

Scene scene_from_yaml(const YAML::Node& root, const std::string& file, const std::string& base_dir,
                      const SceneLimits& limits) {
  Scene scene;
  scene.path = file;
  scene.name = std::filesystem::path(file).stem().string();
  Section s(root, "", file);
  s.text("name", scene.name);
  if (s.has("map") == s.has("terrain")) {
    s.fail(root, "a scene needs exactly one of `map` (a 2D map or terrain file) and `terrain` (file or generator)");
  }
  TerrainSource& t = scene.terrain;
  std::string map;
  if (s.text("map", map)) {
    t.path = yaml::resolve_path(base_dir, map);
    const std::string ext = lower_extension(t.path);
    t.kind = (ext == "yaml" || ext == "yml" || ext == "map" || is_directory(t.path)) ? TerrainSourceKind::kMap
                                                                                     : TerrainSourceKind::kFile;
  } else {
    parse_terrain(s.section("terrain"), t, base_dir, limits);
  }
  std::string layer;
  for (auto [key, out] : {std::pair<const char*, std::string*>{"elevation", &t.elevation_path},
                          std::pair<const char*, std::string*>{"slope", &t.slope_path}}) {
    if (s.text(key, layer)) {
      if (t.kind != TerrainSourceKind::kMap) {
        s.fail(root[key], std::string("`") + key + "` goes with a 2D `map` only (terrain computes its own layers)");
      }
      *out = yaml::resolve_path(base_dir, layer);
    }
  }
  s.require("start");
  s.require("goal");
  s.vector("start", scene.setup.start, 2, "a list of two numbers [x, y] (metres)");
  s.vector("goal", scene.setup.goal, 2, "a list of two numbers [x, y] (metres)");
  if (s.has("start_heading_deg")) {
    double h = 0.0;
    s.angle_deg("start_heading_deg", h);
    scene.setup.start_heading_rad = h;
  }
  auto& p = scene.params;
  if (s.has("apf")) {
    // apf.profile: paper gives every other key the paper's value as its default (keys given override).
    planning::ApfProfile profile = planning::ApfProfile::kDefault;
    s.section("apf").choice("profile", profile, planning::apf_profile_names());
    if (profile == planning::ApfProfile::kPaper) {
      p = planning::paper_profile(p);
    }
  }
  s.choice("mode", p.mode, planning::local_mode_names());
  s.positive("dt_s", p.dt_s);
  s.positive("max_time_s", p.max_time_s);
  if (s.has("vehicle")) {
    parse_vehicle(s.section("vehicle"), p.vehicle);
  }
  if (s.has("planner")) {
    parse_planner(s.section("planner"), p);
  }
  if (s.has("apf")) {
    parse_apf(s.section("apf"), p.apf);
  }
  if (s.has("safety")) {
    parse_safety(s.section("safety"), p.safety);
  }
  if (s.has("sensing")) {
    parse_sensing(s.section("sensing"), p.sensing);
  }
  if (s.has("dwa")) {
    parse_dwa(s.section("dwa"), p.dwa);
  }
  if (s.has("camera")) {
    Section c = s.section("camera");
    run::CameraPose cam;
    c.require("eye");
    c.require("target");
    c.vector("eye", cam.eye_m, 3, "a list of three numbers [x, y, z] (metres)");
    c.vector("target", cam.target_m, 3, "a list of three numbers [x, y, z] (metres)");
    c.number("fov_deg", cam.fov_deg);
    if (!(cam.fov_deg > 0.0 && cam.fov_deg < 180.0)) {
      c.fail(c.node(), "`camera.fov_deg` must lie between 0 and 180 degrees");
    }
    c.finish();
    scene.camera = cam;
  }
  if (s.has("render")) {
    parse_render(s.section("render"), scene.render, base_dir);
  }
  for (render::CameraMode m : scene.render.cameras) {
    if (m == render::CameraMode::kFixed && !scene.camera) {
      s.fail(root["render"], "`render.cameras` lists fixed, which needs a `camera: {eye, target}` section");
    }
  }
  if (const YAML::Node n = s.get("moving_obstacles")) {
    if (!n.IsSequence()) {
      s.fail(n, "`moving_obstacles` must be a list");
    }
    // Every obstacle is simulated and written at every step: 10^5 of them took 3.5 GB and wrote a
    // 1.1 GB obstacles.csv.
    if (n.size() > limits.max_moving_obstacles) {
      s.fail(n,
             "`moving_obstacles` has " + std::to_string(n.size()) + " entries, over the limit of " +
                 std::to_string(limits.max_moving_obstacles),
             "max_moving_obstacles");
    }
    const double steps = std::floor(p.max_time_s / p.dt_s) + 1.0;
    if (static_cast<double>(n.size()) * steps > static_cast<double>(limits.max_obstacle_states)) {
      s.fail(n,
             std::to_string(n.size()) + " moving obstacles over " + compact_number(steps) +
                 " steps (max_time_s / dt_s) would log " + compact_number(static_cast<double>(n.size()) * steps) +
                 " obstacle states, over the limit of " + std::to_string(limits.max_obstacle_states) +
                 " (a shorter max_time_s, a longer dt_s or fewer obstacles)",
             "max_obstacle_states");
    }
    std::set<int> ids;
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string prefix = "moving_obstacles[" + std::to_string(i) + "]";
      planning::MovingObstacle o = parse_obstacle(Section(n[i], prefix, file), static_cast<int>(i));
      if (!ids.insert(o.id).second) {
        s.fail(n[i], "`" + prefix + ".id` " + std::to_string(o.id) + " is used twice");
      }
      scene.setup.moving_obstacles.push_back(o);
    }
  }
  s.finish();
  if (Status st = planning::validate(p); !st) {
    throw yaml::ParseFailure(file + ": " + in_scene_keys(st.error().message));
  }
  return scene;
}

Expected<YAML::Node> load_yaml_file(const std::string& path, const char* what, std::size_t max_bytes) {
  Expected<std::string> text = read_text_file(path, max_bytes, "max_yaml_bytes");
  if (!text) {
    return text.error().code == ErrorCode::kIo
               ? Error{ErrorCode::kIo, path + ": cannot open the " + std::string(what) + " file"}
               : text.error();
  }
  return parse_yaml_text(*text, path);
}

namespace {

// yaml-cpp keeps every pair of a mapping but a lookup finds the first: a repeated key would be
// silently ignored, so refuse it (with both lines). `budget` caps the nodes visited: aliases can
// make a small file a tree of exponential size.
void refuse_duplicate_keys(const YAML::Node& node, const std::string& source_name, std::size_t& budget) {
  if (budget == 0) {
    return;
  }
  --budget;
  if (node.IsMap()) {
    std::map<std::string, int> lines;
    for (const auto& kv : node) {
      if (kv.first.IsScalar()) {
        const auto [it, fresh] = lines.emplace(kv.first.Scalar(), kv.first.Mark().line + 1);
        if (!fresh) {
          throw yaml::ParseFailure(source_name + ":" + std::to_string(kv.first.Mark().line + 1) + ": the key `" +
                                   kv.first.Scalar() + "` appears twice (first on line " + std::to_string(it->second) +
                                   ")");
        }
      }
      refuse_duplicate_keys(kv.second, source_name, budget);
    }
  } else if (node.IsSequence()) {
    for (const auto& item : node) {
      refuse_duplicate_keys(item, source_name, budget);
    }
  }
}

// Records where each document starts and nothing else: enough to tell a second document from the
// first without building either.
class DocumentStarts : public YAML::EventHandler {
 public:
  std::vector<YAML::Mark> starts;
  void OnDocumentStart(const YAML::Mark& mark) override { starts.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

// Looks at the first two documents only. YAML::LoadAll is not used: yaml-cpp 0.7 never consumes a
// stray top-level `,`, so LoadAll(",") returns empty documents forever and fills the memory.
std::optional<Error> refuse_second_document(const std::string& text, const std::string& source_name) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentStarts starts;
  if (!parser.HandleNextDocument(starts) || !parser.HandleNextDocument(starts) || starts.starts.size() < 2) {
    return std::nullopt;
  }
  const YAML::Mark second = starts.starts[1];
  const std::string where = source_name + ":" + std::to_string(second.line + 1);
  if (second.pos == starts.starts[0].pos) {  // The parser made no progress: a token no value starts with.
    const char c = second.pos >= 0 && static_cast<std::size_t>(second.pos) < text.size() ? text[second.pos] : '?';
    return Error{ErrorCode::kParse, where + ": not valid YAML: `" + std::string(1, c) + "` at column " +
                                        std::to_string(second.column + 1) + " cannot start a value"};
  }
  return Error{ErrorCode::kParse, where + ": a second YAML document (after `---`): one file holds one document"};
}

}  // namespace

Expected<YAML::Node> parse_yaml_text(const std::string& text, const std::string& source_name) {
  try {
    if (std::optional<Error> refused = refuse_second_document(text, source_name)) {
      return *refused;
    }
    YAML::Node root = YAML::Load(text);
    std::size_t budget = 1000000;
    refuse_duplicate_keys(root, source_name, budget);
    return root;
  } catch (const yaml::ParseFailure& e) {
    return e.error();
  } catch (const YAML::ParserException& e) {
    return Error{ErrorCode::kParse, source_name + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg};
  } catch (const YAML::Exception& e) {
    return Error{ErrorCode::kParse, source_name + ": not valid YAML: " + e.msg};
  }
}

Expected<Scene> parse_scene_node(const YAML::Node& root, const std::string& file, const std::string& base_dir,
                                 const SceneLimits& limits) {
  try {
    return scene_from_yaml(root, file, base_dir, limits);
  } catch (const yaml::ParseFailure& e) {
    return e.error();
  } catch (const YAML::Exception& e) {
    return Error{ErrorCode::kParse, file + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg};
  }
}

Expected<Scene> parse_scene(const std::string& yaml_text, const std::string& source_name, const std::string& base_dir,
                            const SceneLimits& limits) {
  Expected<YAML::Node> root = parse_yaml_text(yaml_text, source_name);
  if (!root) {
    return root.error();
  }
  return parse_scene_node(*root, source_name, base_dir, limits);
}

Expected<Scene> load_scene(const std::string& path, const SceneLimits& limits) {
  Expected<YAML::Node> root = load_yaml_file(path, "scene", limits.max_yaml_bytes);
  if (!root) {
    return root.error();
  }
  return parse_scene_node(*root, path, std::filesystem::path(path).parent_path().string(), limits);
}

}  // namespace ridgeline::pipeline
