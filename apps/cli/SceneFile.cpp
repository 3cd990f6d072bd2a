#include "cli/SceneFile.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <stdexcept>

#include "cli/Cli.hpp"
#include "cli/MapInput.hpp"
#include "cli/SearchOptions.hpp"
#include "ridgeline/terrain/EsriAscii.hpp"

namespace ridgeline::cli {
namespace {

namespace fs = std::filesystem;
constexpr double kDegToRad = 0.017453292519943295;

struct ParseFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Reads one YAML mapping, remembers which keys were used and refuses the others.
class Section {
 public:
  Section(const YAML::Node& node, std::string prefix, const std::string& file)
      : node_(node), prefix_(std::move(prefix)), file_(file) {
    if (!node_.IsMap()) {
      fail(node_, prefix_.empty() ? "the scene must be a mapping of keys" : "`" + prefix_ + "` must be a mapping");
    }
  }

  [[noreturn]] void fail(const YAML::Node& at, const std::string& what) const {
    throw ParseFailure(file_ + ":" + std::to_string(at.Mark().line + 1) + ": " + what);
  }
  std::string name(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }

  YAML::Node get(const std::string& key) {
    used_.insert(key);
    return node_[key];
  }
  const YAML::Node& node() const { return node_; }
  const std::string& file() const { return file_; }

  template <class T>
  T as(const YAML::Node& n, const std::string& key, const char* type) const {
    if (!n.IsScalar()) {
      fail(n, "`" + name(key) + "` must be " + type);
    }
    try {
      return n.as<T>();
    } catch (const YAML::Exception&) {
      fail(n, "`" + name(key) + "` must be " + type + ", got '" + n.Scalar() + "'");
    }
  }

  void number(const std::string& key, double& out) {
    const YAML::Node n = get(key);
    if (n) {
      out = as<double>(n, key, "a number");
      if (!std::isfinite(out)) {
        fail(n, "`" + name(key) + "` must be finite");
      }
    }
  }
  void angle_deg(const std::string& key, double& out_rad) {
    double deg = out_rad / kDegToRad;
    number(key, deg);
    out_rad = deg * kDegToRad;
  }
  void integer(const std::string& key, int& out) {
    const YAML::Node n = get(key);
    if (n) {
      out = as<int>(n, key, "an integer");
    }
  }
  void boolean(const std::string& key, bool& out) {
    const YAML::Node n = get(key);
    if (n) {
      out = as<bool>(n, key, "true or false");
    }
  }
  bool text(const std::string& key, std::string& out) {
    const YAML::Node n = get(key);
    if (n) {
      out = as<std::string>(n, key, "a string");
      return true;
    }
    return false;
  }
  template <class E>
  void choice(const std::string& key, E& out, const std::map<std::string, E>& names) {
    std::string s;
    if (!text(key, s)) {
      return;
    }
    const auto it = names.find(s);
    if (it == names.end()) {
      std::string all;
      for (const auto& [k, v] : names) {
        all += (all.empty() ? "" : ", ") + k;
      }
      fail(node_[key], "`" + name(key) + "` must be one of " + all + ", got '" + s + "'");
    }
    out = it->second;
  }
  bool point(const std::string& key, planning::Position& out) {
    const YAML::Node n = get(key);
    if (!n) {
      return false;
    }
    if (!n.IsSequence() || n.size() != 2) {
      fail(n, "`" + name(key) + "` must be a list of two numbers [x, y] (metres)");
    }
    const double x = as<double>(n[0], key, "a list of two numbers");
    const double y = as<double>(n[1], key, "a list of two numbers");
    if (!std::isfinite(x) || !std::isfinite(y)) {
      fail(n, "`" + name(key) + "` must be finite");
    }
    out = planning::Position(x, y);
    return true;
  }
  void require(const std::string& key) {
    if (!node_[key]) {
      fail(node_, "missing required key `" + name(key) + "`");
    }
  }
  //! Refuses every key that was not read.
  void finish() const {
    for (const auto& kv : node_) {
      const std::string key = kv.first.as<std::string>("");
      if (used_.count(key) == 0) {
        fail(kv.first, "unknown key `" + name(key) + "`");
      }
    }
  }

 private:
  YAML::Node node_;
  std::string prefix_;
  std::string file_;
  std::set<std::string> used_;
};

std::string resolve(const std::string& scene_path, const std::string& p) {
  const fs::path path(p);
  if (path.is_absolute()) {
    return p;
  }
  return (fs::path(scene_path).parent_path() / path).lexically_normal().string();
}

void parse_vehicle(Section s, planning::VehicleParams& v) {
  s.number("length_m", v.length_m);
  s.number("width_m", v.width_m);
  s.number("footprint_radius_m", v.footprint_radius_m);
  s.number("max_speed_mps", v.max_speed_mps);
  s.number("max_accel_mps2", v.max_accel_mps2);
  s.angle_deg("max_turn_rate_degps", v.max_turn_rate_radps);
  s.number("slope_slowdown_start_deg", v.slope_slowdown_start_deg);
  s.number("max_slope_deg", v.max_slope_deg);
  s.number("min_slope_speed_factor", v.min_slope_speed_factor);
  s.finish();
}

void parse_planner(Section s, planning::SimulationParams& p) {
  auto& search = p.search;
  s.choice("algorithm", search.algorithm, algorithm_names());
  s.choice("heuristic", search.heuristic,
           std::map<std::string, planning::Heuristic>{{"euclidean", planning::Heuristic::kEuclidean},
                                                      {"octile", planning::Heuristic::kOctile}});
  s.choice("exp_weight", search.exp_weight,
           std::map<std::string, planning::ExpWeight>{{"normalized", planning::ExpWeight::kNormalized},
                                                      {"literal", planning::ExpWeight::kLiteral}});
  int connectivity = search.connectivity == planning::Connectivity::kFour ? 4 : 8;
  const YAML::Node cn = s.node()["connectivity"];
  s.integer("connectivity", connectivity);
  if (connectivity != 4 && connectivity != 8) {
    s.fail(cn, "`planner.connectivity` must be 4 or 8");
  }
  search.connectivity = connectivity == 4 ? planning::Connectivity::kFour : planning::Connectivity::kEight;
  s.boolean("corner_cutting", search.allow_corner_cutting);
  s.number("cost_weight", search.cost_weight);
  s.choice("unknown", search.unknown_policy,
           std::map<std::string, planning::UnknownPolicy>{{"lethal", planning::UnknownPolicy::kLethal},
                                                          {"free", planning::UnknownPolicy::kFree},
                                                          {"cost", planning::UnknownPolicy::kCost}});
  auto& f = p.fusion;
  s.number("subgoal_radius_m", f.subgoal_radius_m);
  s.number("goal_tolerance_m", f.goal_tolerance_m);
  s.number("route_lookahead_m", f.route_lookahead_m);
  s.number("plan_clearance_extra_m", f.plan_clearance_extra_m);
  s.number("stagnation_window_s", f.stagnation_window_s);
  s.number("stagnation_window_avoiding_s", f.stagnation_window_avoiding_s);
  s.number("min_progress_m", f.min_progress_m);
  s.integer("max_replans", f.max_replans);
  s.number("mark_radius_m", f.mark_radius_m);
  s.number("mark_ahead_m", f.mark_ahead_m);
  s.finish();
}

void parse_apf(Section s, planning::ApfParams& a) {
  s.choice("variant", a.variant,
           std::map<std::string, planning::ApfVariant>{{"improved", planning::ApfVariant::kImproved},
                                                       {"traditional", planning::ApfVariant::kTraditional}});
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
  s.boolean("predict_with_model", p.predict_with_model);
  s.finish();
}

planning::MovingObstacle parse_obstacle(Section s, int index) {
  planning::MovingObstacle o;
  o.id = index;
  s.integer("id", o.id);
  s.require("model");
  s.choice("model", o.model,
           std::map<std::string, planning::MotionModel>{{"constant_velocity", planning::MotionModel::kConstantVelocity},
                                                        {"reciprocal", planning::MotionModel::kReciprocal},
                                                        {"sinusoidal", planning::MotionModel::kSinusoidal}});
  s.require("from");
  s.point("from", o.from);
  s.require("to");
  s.point("to", o.to);
  s.number("speed_mps", o.speed_mps);
  s.number("radius_m", o.radius_m);
  s.number("amplitude_m", o.amplitude_m);
  s.number("wavelength_m", o.wavelength_m);
  s.number("phase_s", o.phase_s);
  s.finish();
  return o;
}

}  // namespace

Expected<SceneFile> read_scene_file(const std::string& path) {
  SceneFile file;
  file.path = path;
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    return Error{ErrorCode::kIo, path + ": cannot open the scene file"};
  } catch (const YAML::ParserException& e) {
    return Error{ErrorCode::kParse, path + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg};
  }
  try {
    Section s(root, "", path);
    s.require("map");
    s.require("start");
    s.require("goal");
    std::string map;
    s.text("map", map);
    file.map = resolve(path, map);
    std::string layer;
    if (s.text("elevation", layer)) {
      file.elevation = resolve(path, layer);
    }
    if (s.text("slope", layer)) {
      file.slope = resolve(path, layer);
    }
    s.point("start", file.scene.start);
    s.point("goal", file.scene.goal);
    if (root["start_heading_deg"]) {
      double h = 0.0;
      s.angle_deg("start_heading_deg", h);
      file.scene.start_heading_rad = h;
    }
    auto& p = file.params;
    s.choice("mode", p.mode,
             std::map<std::string, planning::LocalMode>{{"fusion", planning::LocalMode::kFusion},
                                                        {"apf", planning::LocalMode::kApfOnly}});
    s.number("dt_s", p.dt_s);
    s.number("max_time_s", p.max_time_s);
    if (YAML::Node n = s.get("vehicle")) {
      parse_vehicle(Section(n, "vehicle", path), p.vehicle);
    }
    if (YAML::Node n = s.get("planner")) {
      parse_planner(Section(n, "planner", path), p);
    }
    if (YAML::Node n = s.get("apf")) {
      parse_apf(Section(n, "apf", path), p.apf);
    }
    if (YAML::Node n = s.get("safety")) {
      parse_safety(Section(n, "safety", path), p.safety);
    }
    if (YAML::Node n = s.get("camera")) {
      Section c(n, "camera", path);
      SceneFile::Camera cam;
      auto triple = [&c](const char* key, std::array<double, 3>& out) {
        c.require(key);
        const YAML::Node v = c.get(key);
        if (!v.IsSequence() || v.size() != 3) {
          c.fail(v, std::string("`camera.") + key + "` must be a list of three numbers [x, y, z] (metres)");
        }
        for (std::size_t i = 0; i < 3; ++i) {
          out[i] = c.as<double>(v[i], key, "a list of three numbers");
          if (!std::isfinite(out[i])) {
            c.fail(v, std::string("`camera.") + key + "` must be finite");
          }
        }
      };
      triple("eye", cam.eye_m);
      triple("target", cam.target_m);
      c.number("fov_deg", cam.fov_deg);
      if (!(cam.fov_deg > 0.0 && cam.fov_deg < 180.0)) {
        c.fail(n, "`camera.fov_deg` must lie between 0 and 180 degrees");
      }
      c.finish();
      file.camera = cam;
    }
    if (YAML::Node n = s.get("moving_obstacles")) {
      if (!n.IsSequence()) {
        s.fail(n, "`moving_obstacles` must be a list");
      }
      std::set<int> ids;
      for (std::size_t i = 0; i < n.size(); ++i) {
        const std::string prefix = "moving_obstacles[" + std::to_string(i) + "]";
        planning::MovingObstacle o = parse_obstacle(Section(n[i], prefix, path), static_cast<int>(i));
        if (!ids.insert(o.id).second) {
          s.fail(n[i], "`" + prefix + ".id` " + std::to_string(o.id) + " is used twice");
        }
        file.scene.moving_obstacles.push_back(o);
      }
    }
    s.finish();
  } catch (const ParseFailure& e) {
    return Error{ErrorCode::kParse, e.what()};
  } catch (const YAML::Exception& e) {
    return Error{ErrorCode::kParse, path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg};
  }
  if (Status st = planning::validate(file.params); !st) {
    return Error{ErrorCode::kParse, path + ": " + st.error().message};
  }
  return file;
}

void load_scene_map(SceneFile& file) {
  MapInput input = load_map_input(file.map);
  file.scene.grid = std::move(input.cost);
  file.scene.layers = std::move(input.layers);
  const auto& geo = file.scene.grid.geometry;
  auto add_layer = [&](const std::string& path, const char* name) {
    if (path.empty()) {
      return;
    }
    terrain::Raster r = value_or_exit(terrain::read_esri_ascii(path));
    if (r.geometry.width != geo.width || r.geometry.height != geo.height ||
        std::abs(r.geometry.resolution_m - geo.resolution_m) > 1e-9 * geo.resolution_m ||
        (r.geometry.origin_m - geo.origin_m).norm() > 1e-6 * geo.resolution_m) {
      throw CliError(kExitBadInput, path + ": the " + std::string(name) + " grid (" + std::to_string(r.geometry.width) +
                                        "x" + std::to_string(r.geometry.height) + ") does not match the map " +
                                        file.map + " (" + std::to_string(geo.width) + "x" + std::to_string(geo.height) +
                                        ", same cell size and origin required)");
    }
    file.scene.layers.add(name, 0.0F) = std::move(r.values);
  };
  if (file.scene.layers.geometry() != geo) {
    file.scene.layers = terrain::LayeredGrid(geo);
  }
  add_layer(file.elevation, "elevation");
  add_layer(file.slope, "slope");
}

}  // namespace ridgeline::cli
