#include "ridgeline/render/RunData.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

namespace ridgeline::render {
namespace {

using nlohmann::json;

Error io_error(const std::string& message) { return Error{ErrorCode::kIo, message}; }
Error parse_error(const std::string& message) { return Error{ErrorCode::kParse, message}; }

bool file_exists(const std::string& path) {
  std::ifstream in(path);
  return static_cast<bool>(in);
}

Expected<json> read_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    return io_error(path + ": cannot open");
  }
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    return parse_error(path + ": not valid JSON: " + e.what());
  }
}

// Splits one CSV line on commas (the run files never quote fields).
std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) {
    while (!field.empty() && (field.back() == '\r' || field.back() == ' ')) {
      field.pop_back();
    }
    fields.push_back(field);
  }
  if (!line.empty() && line.back() == ',') {
    fields.emplace_back();
  }
  return fields;
}

// A CSV file as a header-to-column map and rows of fields.
struct Csv {
  std::map<std::string, std::size_t> columns;
  std::vector<std::vector<std::string>> rows;
  std::vector<int> line_numbers;
};

Expected<Csv> read_csv(const std::string& path, const std::vector<std::string>& required) {
  std::ifstream in(path);
  if (!in) {
    return io_error(path + ": cannot open");
  }
  Csv csv;
  std::string line;
  if (!std::getline(in, line)) {
    return parse_error(path + ": empty file, expected a header line");
  }
  const std::vector<std::string> header = split_csv(line);
  for (std::size_t i = 0; i < header.size(); ++i) {
    csv.columns[header[i]] = i;
  }
  for (const std::string& name : required) {
    if (csv.columns.count(name) == 0) {
      return parse_error(path + ": line 1: missing column '" + name + "'");
    }
  }
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty() || line == "\r") {
      continue;
    }
    std::vector<std::string> fields = split_csv(line);
    if (fields.size() < header.size()) {
      return parse_error(path + ": line " + std::to_string(line_number) + ": expected " +
                         std::to_string(header.size()) + " fields, got " + std::to_string(fields.size()));
    }
    csv.rows.push_back(std::move(fields));
    csv.line_numbers.push_back(line_number);
  }
  return csv;
}

// Reads a number from a CSV field; `where` names the file and line in the error.
bool parse_number(const std::string& text, double& value) {
  if (text.empty()) {
    return false;
  }
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return end != nullptr && *end == '\0';
}
//! parse_number, and the value is finite (a NaN position would reach the renderer's casts).
bool parse_finite(const std::string& text, double& value) { return parse_number(text, value) && std::isfinite(value); }

Expected<std::vector<Eigen::Vector2d>> read_points(const json& j, const std::string& where) {
  std::vector<Eigen::Vector2d> points;
  if (!j.is_array()) {
    return parse_error(where + ": expected an array of [x, y]");
  }
  for (const json& item : j) {
    // plan.json's points are {"cell", "world": [x, y], ...}; older run directories hold [x, y].
    const json& p = item.is_object() && item.contains("world") ? item["world"] : item;
    if (!p.is_array() || p.size() < 2 || !p[0].is_number() || !p[1].is_number()) {
      return parse_error(where + ": expected [x, y] numbers or {\"world\": [x, y]}, got " + item.dump());
    }
    points.emplace_back(p[0].get<double>(), p[1].get<double>());
  }
  return points;
}

// A number from a JSON object, or `fallback` when the key is absent, null (e.g. no time to goal) or
// not a number.
double number_or(const json& j, const char* key, double fallback) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : fallback;
}

Expected<CameraPose> camera_from_json(const json& j, const std::string& where) {
  CameraPose pose;
  for (const char* key : {"eye", "target"}) {
    if (!j.contains(key) || !j[key].is_array() || j[key].size() != 3) {
      return parse_error(where + ": camera." + key + " must be [x, y, z]");
    }
  }
  pose.eye_m = {j["eye"][0].get<double>(), j["eye"][1].get<double>(), j["eye"][2].get<double>()};
  pose.target_m = {j["target"][0].get<double>(), j["target"][1].get<double>(), j["target"][2].get<double>()};
  pose.fov_deg = number_or(j, "fov_deg", 45.0);
  return pose;
}

Status read_run_json(const std::string& path, RunData& run) {
  Expected<json> doc = read_json(path);
  if (!doc) {
    return doc.error();
  }
  const json& j = *doc;
  if (!j.is_object()) {
    return parse_error(path + ": expected a JSON object");
  }
  try {
    run.status = j.value("status", std::string("unknown"));
    run.time_to_goal_s = number_or(j, "time_to_goal_s", -1.0);
    run.path_length_m = number_or(j, "path_length_m", 0.0);
    run.replan_count = static_cast<int>(number_or(j, "replans", 0.0));
    run.dt_s = number_or(j, "dt_s", 0.1);
    if (j.contains("files")) {
      run.files = j["files"].get<std::vector<std::string>>();
      std::sort(run.files.begin(), run.files.end());
    }
    if (j.contains("start")) {
      run.start_m = {j["start"][0].get<double>(), j["start"][1].get<double>()};
    }
    if (j.contains("goal")) {
      run.goal_m = {j["goal"][0].get<double>(), j["goal"][1].get<double>()};
    }
    if (j.contains("vehicle")) {
      const json& v = j["vehicle"];
      run.vehicle.length_m = number_or(v, "length_m", run.vehicle.length_m);
      run.vehicle.width_m = number_or(v, "width_m", run.vehicle.width_m);
      run.vehicle.footprint_radius_m =
          number_or(v, "footprint_radius_m", 0.5 * std::hypot(run.vehicle.length_m, run.vehicle.width_m));
      run.vehicle.max_speed_mps = number_or(v, "max_speed_mps", run.vehicle.max_speed_mps);
    }
    if (run.vehicle.length_m <= 0.0 || run.vehicle.width_m <= 0.0) {
      return parse_error(path + ": vehicle length_m and width_m must be positive");
    }
    if (j.contains("scene") && j["scene"].is_string()) {
      run.scene_path = j["scene"].get<std::string>();
    }
    if (j.contains("camera")) {
      Expected<CameraPose> pose = camera_from_json(j["camera"], path);
      if (!pose) {
        return pose.error();
      }
      run.fixed_camera = *pose;
    }
  } catch (const json::exception& e) {
    return parse_error(path + ": " + e.what());
  }
  return {};
}

Status read_trajectory(const std::string& path, RunData& run) {
  const std::vector<std::string> cols = {"t", "x", "y", "z", "heading", "speed", "subgoal", "mode"};
  Expected<Csv> csv = read_csv(path, cols);
  if (!csv) {
    return csv.error();
  }
  const auto col = [&](const std::string& name) { return csv->columns.at(name); };
  const bool has_ds = csv->columns.count("dist_static") != 0;
  const bool has_dm = csv->columns.count("dist_moving") != 0;
  for (std::size_t r = 0; r < csv->rows.size(); ++r) {
    const std::vector<std::string>& f = csv->rows[r];
    const std::string where = path + ": line " + std::to_string(csv->line_numbers[r]);
    TrajectorySample s;
    double subgoal = 0.0;
    if (!parse_finite(f[col("t")], s.t_s) || !parse_finite(f[col("x")], s.x_m) || !parse_finite(f[col("y")], s.y_m) ||
        !parse_finite(f[col("z")], s.z_m) || !parse_finite(f[col("heading")], s.heading_rad) ||
        !parse_finite(f[col("speed")], s.speed_mps) || !parse_finite(f[col("subgoal")], subgoal) ||
        std::abs(subgoal) > 1e9) {
      return parse_error(where + ": t, x, y, z, heading, speed and subgoal must be finite numbers");
    }
    s.subgoal = static_cast<int>(subgoal);
    if (has_ds) {
      parse_number(f[col("dist_static")], s.dist_static_m);
    }
    if (has_dm) {
      parse_number(f[col("dist_moving")], s.dist_moving_m);
    }
    s.mode = f[col("mode")];
    if (!run.trajectory.empty() && s.t_s < run.trajectory.back().t_s) {
      return parse_error(where + ": time goes backwards (" + f[col("t")] + ")");
    }
    run.trajectory.push_back(std::move(s));
  }
  if (run.trajectory.empty()) {
    return parse_error(path + ": no trajectory rows");
  }
  return {};
}

Status read_obstacles(const std::string& path, RunData& run) {
  run.obstacles.assign(run.trajectory.size(), {});
  if (!file_exists(path)) {
    return {};
  }
  Expected<Csv> csv = read_csv(path, {"t", "id", "x", "y", "radius"});
  if (!csv) {
    return csv.error();
  }
  const auto& c = csv->columns;
  // Each row goes to the trajectory step with the nearest time (steps share the same t).
  const double tolerance = 0.5 * std::max(run.dt_s, 1e-6);
  for (std::size_t r = 0; r < csv->rows.size(); ++r) {
    const std::vector<std::string>& f = csv->rows[r];
    double t = 0.0;
    double id = 0.0;
    ObstacleSample o;
    if (!parse_finite(f[c.at("t")], t) || !parse_finite(f[c.at("id")], id) || !parse_finite(f[c.at("x")], o.x_m) ||
        !parse_finite(f[c.at("y")], o.y_m) || !parse_finite(f[c.at("radius")], o.radius_m) || std::abs(id) > 1e9) {
      return parse_error(path + ": line " + std::to_string(csv->line_numbers[r]) +
                         ": t, id, x, y, radius must be finite numbers");
    }
    o.id = static_cast<int>(id);
    const auto it = std::lower_bound(run.trajectory.begin(), run.trajectory.end(), t,
                                     [](const TrajectorySample& s, double v) { return s.t_s < v; });
    std::size_t best = static_cast<std::size_t>(it - run.trajectory.begin());
    if (best == run.trajectory.size() ||
        (best > 0 && t - run.trajectory[best - 1].t_s < run.trajectory[best].t_s - t)) {
      best = best == 0 ? 0 : best - 1;
    }
    if (std::abs(run.trajectory[best].t_s - t) <= tolerance) {
      run.obstacles[best].push_back(o);
    }
  }
  return {};
}

Status read_plan(const std::string& path, RunData& run) {
  Expected<json> doc = read_json(path);
  if (!doc) {
    return doc.error();
  }
  const json& j = *doc;
  PlanRecord first;
  if (!j.is_object() || !j.contains("path")) {
    return parse_error(path + ": expected an object with 'path'");
  }
  Expected<std::vector<Eigen::Vector2d>> p = read_points(j["path"], path + ": path");
  if (!p) {
    return p.error();
  }
  first.path = std::move(*p);
  if (j.contains("waypoints")) {
    Expected<std::vector<Eigen::Vector2d>> w = read_points(j["waypoints"], path + ": waypoints");
    if (!w) {
      return w.error();
    }
    first.waypoints = std::move(*w);
  }
  run.plans.push_back(std::move(first));
  if (j.contains("replans") && j["replans"].is_array()) {
    for (const json& r : j["replans"]) {
      PlanRecord rec;
      rec.t_s = number_or(r, "t", 0.0);
      Expected<std::vector<Eigen::Vector2d>> rp = read_points(r.value("path", json::array()), path + ": replans.path");
      Expected<std::vector<Eigen::Vector2d>> rw =
          read_points(r.value("waypoints", json::array()), path + ": replans.waypoints");
      if (!rp || !rw) {
        return !rp ? rp.error() : rw.error();
      }
      rec.path = std::move(*rp);
      rec.waypoints = std::move(*rw);
      run.plans.push_back(std::move(rec));
    }
  }
  std::stable_sort(run.plans.begin() + 1, run.plans.end(),
                   [](const PlanRecord& a, const PlanRecord& b) { return a.t_s < b.t_s; });
  return {};
}

Status read_events(const std::string& path, RunData& run) {
  if (!file_exists(path)) {
    return {};
  }
  Expected<json> doc = read_json(path);
  if (!doc) {
    return doc.error();
  }
  if (!doc->is_array()) {
    return parse_error(path + ": expected a JSON array of events");
  }
  for (const json& e : *doc) {
    if (e.is_object()) {
      const auto type = e.find("type");
      run.events.push_back(
          {number_or(e, "t", 0.0), type != e.end() && type->is_string() ? type->get<std::string>() : ""});
    }
  }
  return {};
}

Status read_grids(const std::string& dir, RunData& run) {
  Expected<grid::Raster> cost = raster::read_esri_ascii_grid(dir + "/grid/cost.asc");
  if (!cost) {
    return cost.error();
  }
  run.cost = grid::CostGrid(cost->geometry);
  for (std::size_t i = 0; i < cost->values.size(); ++i) {
    const float v = cost->values[i];
    run.cost.cost[i] = std::isnan(v) ? grid::CostGrid::kUnknown : (v < 0.0F ? grid::CostGrid::kLethal : v);
  }
  const std::string elevation_path = dir + "/grid/elevation.asc";
  if (run.lists("grid/elevation.asc") && file_exists(elevation_path)) {
    Expected<grid::Raster> elevation = raster::read_esri_ascii_grid(elevation_path);
    if (!elevation) {
      return elevation.error();
    }
    if (elevation->geometry.width != run.cost.geometry.width ||
        elevation->geometry.height != run.cost.geometry.height) {
      return parse_error(elevation_path + ": size " + std::to_string(elevation->geometry.width) + "x" +
                         std::to_string(elevation->geometry.height) + " differs from grid/cost.asc (" +
                         std::to_string(run.cost.geometry.width) + "x" + std::to_string(run.cost.geometry.height) +
                         ")");
    }
    run.elevation = std::move(*elevation);
  }
  return {};
}

}  // namespace

bool RunData::lists(const std::string& relative) const {
  return files.empty() || std::binary_search(files.begin(), files.end(), relative);
}

const PlanRecord& RunData::plan_at(double t_s) const {
  std::size_t best = 0;
  for (std::size_t i = 1; i < plans.size(); ++i) {
    if (plans[i].t_s <= t_s) {
      best = i;
    }
  }
  return plans.at(best);
}

Expected<RunData> read_run(const std::string& directory) {
  RunData run;
  run.directory = directory;
  for (const Status& s :
       {read_run_json(directory + "/run.json", run), read_trajectory(directory + "/trajectory.csv", run)}) {
    if (!s) {
      return s.error();
    }
  }
  for (const Status& s : {read_obstacles(directory + "/obstacles.csv", run), read_plan(directory + "/plan.json", run),
                          read_events(directory + "/events.json", run), read_grids(directory, run)}) {
    if (!s) {
      return s.error();
    }
  }
  return run;
}

}  // namespace ridgeline::render
