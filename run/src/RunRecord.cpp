#include "ridgeline/run/RunRecord.hpp"

#include "ridgeline/run/RunJson.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "ridgeline/grid/Format.hpp"

namespace ridgeline::run {
namespace {

using nlohmann::json;

Error io_error(const std::string& message) { return Error{ErrorCode::kIo, message}; }
Error parse_error(const std::string& message) { return Error{ErrorCode::kParse, message}; }

bool file_exists(const std::string& path) {
  std::ifstream in(path);
  return static_cast<bool>(in);
}

// The 1-based line of a byte offset in `text`.
int line_of(const std::string& text, std::size_t byte) {
  const std::size_t end = std::min(byte, text.size());
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(end), '\n'));
}

// A JSON file; parse errors name the file and the line. (Json: nlohmann::json, or ordered_json to
// keep the file's key order.)
template <class Json = json>
Expected<Json> read_json(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return io_error(path + ": cannot open");
  }
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (in.bad()) {
    return io_error(path + ": " + std::strerror(errno));
  }
  const std::string text = bytes.str();
  try {
    return Json::parse(text);
  } catch (const typename Json::parse_error& e) {
    std::string what = e.what();
    const std::size_t colon = what.rfind(": ");
    if (colon != std::string::npos) {
      what = what.substr(colon + 2);
    }
    return parse_error(path + ": line " + std::to_string(line_of(text, e.byte > 0 ? e.byte - 1 : 0)) +
                       ": not valid JSON: " + what);
  } catch (const typename Json::exception& e) {
    return parse_error(path + ": not valid JSON: " + e.what());
  }
}

std::string trim(const std::string& s) {
  const auto space = [](char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; };
  std::size_t b = 0;
  std::size_t e = s.size();
  while (b < e && space(s[b])) {
    ++b;
  }
  while (e > b && space(s[e - 1])) {
    --e;
  }
  return s.substr(b, e - b);
}

// Splits one CSV line on commas, each field trimmed (the run files never quote fields).
std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) {
      return fields;
    }
    start = comma + 1;
  }
}

// A CSV file as a header-to-column map and rows of fields (each row as wide as the header).
struct Csv {
  std::vector<std::string> header;
  std::map<std::string, std::size_t> columns;
  std::vector<std::vector<std::string>> rows;
  std::vector<int> line_numbers;
};

Expected<Csv> read_csv(const std::string& path, const std::vector<std::string>& required) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return io_error(path + ": " + std::strerror(errno));
  }
  Csv csv;
  std::string line;
  if (!std::getline(in, line)) {
    return parse_error(path + ": line 1: empty file, expected a header line");
  }
  csv.header = split_csv(line);
  for (std::size_t i = 0; i < csv.header.size(); ++i) {
    csv.columns.emplace(csv.header[i], i);
  }
  for (const std::string& name : required) {
    if (csv.columns.count(name) == 0) {
      return parse_error(path + ": line 1: missing column '" + name + "'");
    }
  }
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (trim(line).empty()) {
      continue;
    }
    std::vector<std::string> fields = split_csv(line);
    if (fields.size() != csv.header.size()) {
      return parse_error(path + ": line " + std::to_string(line_number) + ": expected " +
                         std::to_string(csv.header.size()) + " fields, got " + std::to_string(fields.size()));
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
template <class Json>
double number_or(const Json& j, const char* key, double fallback) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->template get<double>() : fallback;
}

Expected<CameraPose> camera_from_json(const nlohmann::ordered_json& j, const std::string& where) {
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

// The record's keys of run.json (run_json_record_keys writes them).
Status read_record_keys(const std::string& path, RunRecord& run) {
  Expected<RunJson> doc = read_run_json(path);
  if (!doc) {
    return doc.error();
  }
  const nlohmann::ordered_json& j = doc->document;
  if (doc->files) {
    run.files = *doc->files;
  }
  try {
    run.status = j.value("status", std::string("unknown"));
    run.time_to_goal_s = number_or(j, "time_to_goal_s", -1.0);
    run.path_length_m = number_or(j, "path_length_m", 0.0);
    run.replan_count = static_cast<int>(number_or(j, "replans", 0.0));
    run.dt_s = number_or(j, "dt_s", 0.1);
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
      run.vehicle.max_accel_mps2 = number_or(v, "max_accel_mps2", run.vehicle.max_accel_mps2);
      run.vehicle.max_turn_rate_degps = number_or(v, "max_turn_rate_degps", run.vehicle.max_turn_rate_degps);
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
  } catch (const nlohmann::ordered_json::exception& e) {
    return parse_error(path + ": " + e.what());
  }
  return {};
}

// The trajectory.csv columns that hold numbers, and where each goes.
struct NumberColumn {
  const char* name;
  double TrajectorySample::*field;
};
constexpr NumberColumn kNumberColumns[] = {
    {"t", &TrajectorySample::t_s},
    {"x", &TrajectorySample::x_m},
    {"y", &TrajectorySample::y_m},
    {"z", &TrajectorySample::z_m},
    {"heading", &TrajectorySample::heading_rad},
    {"speed", &TrajectorySample::speed_mps},
    {"dist_static", &TrajectorySample::dist_static_m},
    {"dist_moving", &TrajectorySample::dist_moving_m},
    {"pitch", &TrajectorySample::pitch_deg},
    {"roll", &TrajectorySample::roll_deg},
};

Status read_trajectory(const std::string& path, RunRecord& run) {
  Expected<TrajectoryTable> table =
      read_trajectory_csv(path, {"t", "x", "y", "z", "heading", "speed", "subgoal", "mode"});
  if (!table) {
    return table.error();
  }
  const std::vector<TrajectorySample>& rows = table->rows;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    if (rows[i].t_s < rows[i - 1].t_s) {
      return parse_error(path + ": line " + std::to_string(table->lines[i]) + ": time goes backwards (" +
                         compact_number(rows[i].t_s) + " after " + compact_number(rows[i - 1].t_s) + ")");
    }
  }
  run.trajectory = std::move(table->rows);
  if (run.trajectory.empty()) {
    return parse_error(path + ": no trajectory rows");
  }
  return {};
}

Status read_obstacles(const std::string& path, RunRecord& run) {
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
    o.t_s = t;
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

Status read_plan(const std::string& path, RunRecord& run) {
  Expected<std::vector<PlanRecord>> plans = read_plans_json(path);
  if (!plans) {
    return plans.error();
  }
  run.plans = std::move(*plans);
  return {};
}

Status read_events(const std::string& path, RunRecord& run) {
  if (!file_exists(path)) {
    return {};
  }
  Expected<std::vector<RunEvent>> events = read_events_json(path);
  if (!events) {
    return events.error();
  }
  run.events = std::move(*events);
  return {};
}

EventValue event_value(const nlohmann::ordered_json& j) {
  if (j.is_null()) {
    return nullptr;
  }
  if (j.is_boolean()) {
    return j.get<bool>();
  }
  if (j.is_number_integer()) {
    return j.get<std::int64_t>();
  }
  if (j.is_number()) {
    return j.get<double>();
  }
  if (j.is_string()) {
    return j.get<std::string>();
  }
  if (j.is_array() && std::all_of(j.begin(), j.end(), [](const auto& e) { return e.is_number(); })) {
    return j.get<std::vector<double>>();
  }
  return j.dump();
}

json event_json(const EventValue& v) {
  return std::visit([](const auto& x) { return json(x); }, v);
}

Status read_grids(const std::string& dir, RunRecord& run) {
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

const EventValue* RunEvent::field(const std::string& key) const {
  for (const auto& [name, value] : fields) {
    if (name == key) {
      return &value;
    }
  }
  return nullptr;
}

Expected<std::vector<RunEvent>> read_events_json(const std::string& path) {
  Expected<nlohmann::ordered_json> doc = read_json<nlohmann::ordered_json>(path);
  if (!doc) {
    return doc.error();
  }
  if (!doc->is_array()) {
    return parse_error(path + ": line 1: expected a JSON array of events");
  }
  std::vector<RunEvent> events;
  events.reserve(doc->size());
  for (std::size_t i = 0; i < doc->size(); ++i) {
    const nlohmann::ordered_json& e = (*doc)[i];
    if (!e.is_object()) {
      return parse_error(path + ": event " + std::to_string(i) + " is not a JSON object");
    }
    RunEvent event;
    event.t_s = std::numeric_limits<double>::quiet_NaN();
    for (auto it = e.begin(); it != e.end(); ++it) {
      if (it.key() == "t") {
        event.t_s = it->is_number() ? it->get<double>() : event.t_s;
      } else if (it.key() == "type") {
        event.type = it->is_string() ? it->get<std::string>() : "";
      } else {
        event.fields.emplace_back(it.key(), event_value(*it));
      }
    }
    events.push_back(std::move(event));
  }
  return events;
}

std::string events_json(const std::vector<RunEvent>& events) {
  json list = json::array();
  for (const RunEvent& e : events) {
    json j = json::object();
    j["t"] = std::isfinite(e.t_s) ? json(e.t_s) : json(nullptr);
    j["type"] = e.type;
    for (const auto& [key, value] : e.fields) {
      j[key] = event_json(value);
    }
    list.push_back(std::move(j));
  }
  return list.dump(2, ' ', false, json::error_handler_t::replace) + "\n";
}

std::string run_json_record_keys(const RunRecord& r) {
  json j = json::object();
  j["status"] = r.status;
  j["time_to_goal_s"] = r.time_to_goal_s >= 0.0 ? json(r.time_to_goal_s) : json(nullptr);
  j["path_length_m"] = r.path_length_m;
  j["replans"] = r.replan_count;
  j["dt_s"] = r.dt_s;
  j["start"] = json::array({r.start_m.x(), r.start_m.y()});
  j["goal"] = json::array({r.goal_m.x(), r.goal_m.y()});
  json vehicle = {{"length_m", r.vehicle.length_m},
                  {"width_m", r.vehicle.width_m},
                  {"footprint_radius_m", r.vehicle.footprint_radius_m},
                  {"max_speed_mps", r.vehicle.max_speed_mps}};
  if (std::isfinite(r.vehicle.max_accel_mps2)) {
    vehicle["max_accel_mps2"] = r.vehicle.max_accel_mps2;
  }
  if (std::isfinite(r.vehicle.max_turn_rate_degps)) {
    vehicle["max_turn_rate_degps"] = r.vehicle.max_turn_rate_degps;
  }
  j["vehicle"] = std::move(vehicle);
  j["scene"] = r.scene_path;
  if (r.fixed_camera) {
    const CameraPose& c = *r.fixed_camera;
    j["camera"] = {{"eye", {c.eye_m.x(), c.eye_m.y(), c.eye_m.z()}},
                   {"target", {c.target_m.x(), c.target_m.y(), c.target_m.z()}},
                   {"fov_deg", c.fov_deg}};
  }
  if (!r.files.empty()) {
    j["files"] = r.files;
  }
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

bool TrajectoryTable::has(const std::string& column) const {
  return std::find(columns.begin(), columns.end(), column) != columns.end();
}

Expected<TrajectoryTable> read_trajectory_csv(const std::string& path, const std::vector<std::string>& required) {
  Expected<Csv> csv = read_csv(path, required);
  if (!csv) {
    return csv.error();
  }
  const auto find = [&](const char* name) {
    const auto it = csv->columns.find(name);
    return it == csv->columns.end() ? std::string::npos : it->second;
  };
  const auto is_required = [&](const char* name) {
    return std::find(required.begin(), required.end(), name) != required.end();
  };
  // The file's number columns, found once: where each is, where it goes, whether it must be finite.
  struct Present {
    const NumberColumn* column;
    std::size_t index;
    bool finite;
  };
  std::vector<Present> present;
  for (const NumberColumn& c : kNumberColumns) {
    if (const std::size_t col = find(c.name); col != std::string::npos) {
      present.push_back({&c, col, is_required(c.name)});
    }
  }
  const std::size_t subgoal_col = find("subgoal");
  const bool subgoal_finite = is_required("subgoal");
  const std::size_t mode_col = find("mode");
  TrajectoryTable table;
  table.columns = csv->header;
  table.rows.reserve(csv->rows.size());
  table.lines.reserve(csv->rows.size());
  for (std::size_t r = 0; r < csv->rows.size(); ++r) {
    const std::vector<std::string>& f = csv->rows[r];
    TrajectorySample s;
    const auto number = [&](const char* name, std::size_t col, bool finite, double& out) -> Status {
      const bool parsed = parse_number(f[col], out);
      if (parsed && (!finite || std::isfinite(out))) {
        return {};
      }
      const std::string where = path + ": line " + std::to_string(csv->line_numbers[r]);
      return parse_error(where + ": column '" + name + "': '" + f[col] + "' is not a " +
                         (parsed ? "finite number" : "number"));
    };
    for (const Present& c : present) {
      if (Status st = number(c.column->name, c.index, c.finite, s.*(c.column->field)); !st) {
        return st.error();
      }
    }
    if (subgoal_col != std::string::npos) {
      double subgoal = 0.0;
      if (Status st = number("subgoal", subgoal_col, subgoal_finite, subgoal); !st) {
        return st.error();
      }
      if (!(std::abs(subgoal) <= 1e9)) {
        return parse_error(path + ": line " + std::to_string(csv->line_numbers[r]) + ": column 'subgoal': '" +
                           f[subgoal_col] + "' is not a waypoint index");
      }
      s.subgoal = static_cast<int>(subgoal);
    }
    if (mode_col != std::string::npos) {
      s.mode = f[mode_col];
    }
    table.rows.push_back(std::move(s));
    table.lines.push_back(csv->line_numbers[r]);
  }
  return table;
}

namespace {

std::string csv_number(double v) {
  if (std::isinf(v)) {
    return v > 0 ? "inf" : "-inf";
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6f", v);
  return buf;
}

}  // namespace

std::string trajectory_csv(const std::vector<TrajectorySample>& rows, bool attitude) {
  std::string s = attitude ? "t,x,y,z,heading,speed,subgoal,dist_static,dist_moving,mode,pitch,roll\n"
                           : "t,x,y,z,heading,speed,subgoal,dist_static,dist_moving,mode\n";
  s.reserve(rows.size() * (attitude ? 110 : 90));
  for (const TrajectorySample& row : rows) {
    s += csv_number(row.t_s) + "," + csv_number(row.x_m) + "," + csv_number(row.y_m) + "," + csv_number(row.z_m) + "," +
         csv_number(row.heading_rad) + "," + csv_number(row.speed_mps) + "," + std::to_string(row.subgoal) + "," +
         csv_number(row.dist_static_m) + "," + csv_number(row.dist_moving_m) + "," + row.mode;
    if (attitude) {
      s += "," + csv_number(row.pitch_deg) + "," + csv_number(row.roll_deg);
    }
    s += "\n";
  }
  return s;
}

std::string obstacles_csv(const std::vector<ObstacleSample>& rows) {
  std::string s = "t,id,x,y,radius\n";
  s.reserve(rows.size() * 50);
  for (const ObstacleSample& o : rows) {
    s += csv_number(o.t_s) + "," + std::to_string(o.id) + "," + csv_number(o.x_m) + "," + csv_number(o.y_m) + "," +
         csv_number(o.radius_m) + "\n";
  }
  return s;
}

bool RunRecord::lists(const std::string& relative) const {
  return files.empty() || std::binary_search(files.begin(), files.end(), relative);
}

const PlanRecord& RunRecord::plan_at(double t_s) const {
  std::size_t best = 0;
  for (std::size_t i = 1; i < plans.size(); ++i) {
    if (plans[i].t_s <= t_s) {
      best = i;
    }
  }
  return plans.at(best);
}

Expected<std::vector<PlanRecord>> read_plans_json(const std::string& path) {
  Expected<json> doc = read_json(path);
  if (!doc) {
    return doc.error();
  }
  const json& j = *doc;
  if (!j.is_object() || !j.contains("path")) {
    return parse_error(path + ": expected an object with 'path'");
  }
  std::vector<PlanRecord> plans(1);
  Expected<std::vector<Eigen::Vector2d>> p = read_points(j["path"], path + ": path");
  if (!p) {
    return p.error();
  }
  plans[0].path = std::move(*p);
  if (j.contains("waypoints")) {
    Expected<std::vector<Eigen::Vector2d>> w = read_points(j["waypoints"], path + ": waypoints");
    if (!w) {
      return w.error();
    }
    plans[0].waypoints = std::move(*w);
  }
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
      plans.push_back(std::move(rec));
    }
  }
  std::stable_sort(plans.begin() + 1, plans.end(),
                   [](const PlanRecord& a, const PlanRecord& b) { return a.t_s < b.t_s; });
  return plans;
}

Expected<RunJson> read_run_json(const std::string& path) {
  Expected<nlohmann::ordered_json> doc = read_json<nlohmann::ordered_json>(path);
  if (!doc) {
    return doc.error();
  }
  if (!doc->is_object()) {
    return parse_error(path + ": line 1: expected a JSON object");
  }
  RunJson run;
  run.document = std::move(*doc);
  const auto files = run.document.find("files");
  if (files != run.document.end()) {
    if (!files->is_array() || !std::all_of(files->begin(), files->end(), [](const auto& f) { return f.is_string(); })) {
      return parse_error(path + ": files must be a list of file names");
    }
    run.files = files->get<std::vector<std::string>>();
    std::sort(run.files->begin(), run.files->end());
  }
  return run;
}

Expected<RunRecord> read_run_record(const std::string& directory) {
  RunRecord run;
  run.directory = directory;
  for (const Status& s :
       {read_record_keys(directory + "/run.json", run), read_trajectory(directory + "/trajectory.csv", run)}) {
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

}  // namespace ridgeline::run
