#include "ridgeline/report/RunReport.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "Base64.hpp"
#include "Html.hpp"
#include "ProfilePlot.hpp"
#include "ridgeline/grid/AtomicFile.hpp"
#include "ridgeline/report/RouteProfile.hpp"
#include "ridgeline/run/RunJson.hpp"
#include "ridgeline/run/RunRecord.hpp"

namespace ridgeline::report {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;  // keeps the files' key order (timings run in stage order)

constexpr char kCss[] = R"css(
body{font-family:system-ui,-apple-system,"Segoe UI",Roboto,sans-serif;margin:0 auto;max-width:1120px;padding:16px 24px;color:#1d1d1f;background:#fafafa}
h1{font-size:1.6em;margin:0.2em 0;display:flex;align-items:center;gap:12px;flex-wrap:wrap}
h2{font-size:1.2em;margin-top:1.6em;border-bottom:1px solid #d0d0d0;padding-bottom:4px}
h3{font-size:1em;margin:1em 0 0.4em}
.badge{display:inline-block;padding:3px 12px;border-radius:12px;color:#fff;font-size:0.7em;font-weight:600;letter-spacing:0.02em}
.badge.ok{background:#1e8e3e}
.badge.fail{background:#c5221f}
.reason{color:#c5221f;font-weight:600}
.meta{color:#555;margin:0.2em 0}
table{border-collapse:collapse;font-size:0.9em;background:#fff;margin:0.4em 0}
th,td{border:1px solid #d8d8d8;padding:3px 10px;text-align:left;vertical-align:top}
th{background:#f0f0f0}
td.num{text-align:right;font-variant-numeric:tabular-nums}
td.key{font-family:ui-monospace,Menlo,Consolas,monospace}
tr.bad td{background:#fdecea}
.figures{display:flex;flex-wrap:wrap;gap:12px}
figure{margin:0;background:#fff;border:1px solid #d8d8d8;padding:6px;max-width:100%}
figure img{max-width:100%;height:auto;display:block}
figure.wide{flex:1 1 100%}
figure.third{flex:1 1 30%}
figure.half{flex:1 1 45%}
figcaption{font-size:0.85em;color:#555;margin-top:4px}
svg.plot{max-width:100%;height:auto;background:#fff;border:1px solid #d8d8d8}
.notes{color:#555;font-size:0.9em}
.headline{display:flex;flex-wrap:wrap;gap:10px;margin:0.8em 0}
.card{background:#fff;border:1px solid #d8d8d8;border-radius:6px;padding:6px 14px;min-width:120px}
.card .label{color:#555;font-size:0.8em}
.card .value{font-size:1.3em;font-weight:600;font-variant-numeric:tabular-nums}
.card.bad{border-color:#c5221f;background:#fdecea}
.card.good{border-color:#1e8e3e}
footer{margin-top:2em;color:#888;font-size:0.8em}
)css";

struct Page {
  std::string body;
  std::vector<std::string> notes;  // parts left out, shown at the end
};

std::string read_bytes(const fs::path& path, bool& ok) {
  std::ifstream in(path, std::ios::binary);
  ok = static_cast<bool>(in);
  if (!ok) {
    return {};
  }
  std::ostringstream out;
  out << in.rdbuf();
  ok = !in.bad();
  return out.str();
}

bool file_exists(const fs::path& path) {
  std::error_code ec;
  return fs::exists(path, ec);
}

bool is_scalar(const Json& j) { return j.is_primitive(); }

// A scalar (or a compact array) as table-cell text, not yet escaped.
std::string value_text(const Json& j) {
  if (j.is_null()) {
    return "\u2014";
  }
  if (j.is_string()) {
    return j.get<std::string>();
  }
  if (j.is_boolean()) {
    return j.get<bool>() ? "true" : "false";
  }
  if (j.is_number_integer() || j.is_number_unsigned()) {
    return j.dump();
  }
  if (j.is_number()) {
    return format_number(j.get<double>());
  }
  if (j.is_array()) {
    std::string s = "[";
    for (std::size_t i = 0; i < j.size(); ++i) {
      s += (i ? ", " : "") + value_text(j[i]);
    }
    return s + "]";
  }
  return j.dump();
}

// A short array of scalars reads best on one line.
bool is_compact_array(const Json& j) {
  if (!j.is_array() || j.size() > 16) {
    return false;
  }
  return std::all_of(j.begin(), j.end(), [](const Json& e) {
    return is_scalar(e) || (e.is_array() && e.size() <= 4 && std::all_of(e.begin(), e.end(), is_scalar));
  });
}

void flatten(const Json& j, const std::string& prefix, std::vector<std::pair<std::string, const Json*>>& rows) {
  if (j.is_object() && !j.empty()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      flatten(it.value(), prefix.empty() ? it.key() : prefix + "." + it.key(), rows);
    }
  } else if (j.is_array() && !j.empty() && !is_compact_array(j)) {
    for (std::size_t i = 0; i < j.size(); ++i) {
      flatten(j[i], prefix + "." + std::to_string(i), rows);
    }
  } else {
    rows.emplace_back(prefix, &j);
  }
}

std::string cell_class(const Json& j) { return j.is_number() ? " class=\"num\"" : ""; }

// A key / value / unit table of an object flattened to dotted keys.
std::string nested_table(const Json& object) {
  std::vector<std::pair<std::string, const Json*>> rows;
  flatten(object, "", rows);
  std::string html = "<table>\n<tr><th>key</th><th>value</th><th>unit</th></tr>\n";
  for (const auto& [key, value] : rows) {
    const std::string leaf = key.substr(key.rfind('.') == std::string::npos ? 0 : key.rfind('.') + 1);
    html += "<tr><td class=\"key\">" + escape_markup(key) + "</td><td" + cell_class(*value) + ">" +
            escape_markup(value_text(*value)) + "</td><td>" + escape_markup(unit_of_key(leaf)) + "</td></tr>\n";
  }
  return html + "</table>\n";
}

// Width and height from a PNG's IHDR chunk; false when `bytes` is no PNG.
bool png_size(const std::string& bytes, int& width, int& height) {
  static const char kSignature[] = "\x89PNG\r\n\x1a\n";
  if (bytes.size() < 24 || bytes.compare(0, 8, kSignature, 8) != 0 || bytes.compare(12, 4, "IHDR") != 0) {
    return false;
  }
  const auto be32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (std::size_t i = 0; i < 4; ++i) {
      v = (v << 8) | static_cast<unsigned char>(bytes[at + i]);
    }
    return static_cast<int>(v);
  };
  width = be32(16);
  height = be32(20);
  return width > 0 && height > 0;
}

// A <figure> with the PNG at `path` as a data: URI, or "" (with a note) when it cannot be embedded.
std::string figure(const fs::path& path, const std::string& caption, const std::string& css_class,
                   const ReportParams& params, Page& page) {
  const std::string name = path.filename().string();
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) {
    page.notes.push_back(caption + ": cannot read " + path.string());
    return "";
  }
  if (size > params.max_image_bytes) {
    page.notes.push_back(caption + ": " + std::to_string(size) + " bytes, over the limit of " +
                         std::to_string(params.max_image_bytes) + " bytes, left out");
    return "";
  }
  bool ok = false;
  const std::string bytes = read_bytes(path, ok);
  int width = 0;
  int height = 0;
  if (!ok) {
    page.notes.push_back(caption + ": cannot read " + path.string());
    return "";
  }
  if (!png_size(bytes, width, height)) {
    page.notes.push_back(caption + ": " + path.string() + " is not a PNG, left out");
    return "";
  }
  return "<figure class=\"" + css_class + "\"><img alt=\"" + escape_markup(caption) + "\" width=\"" +
         std::to_string(width) + "\" height=\"" + std::to_string(height) + "\" src=\"data:image/png;base64," +
         base64_encode(bytes) + "\"><figcaption>" + escape_markup(caption) + "</figcaption></figure>\n";
}

// The files of the run by run.json `files`; without the list (older runs) every file present counts.
struct RunFiles {
  fs::path dir;
  std::optional<std::set<std::string>> listed;

  bool has(const fs::path& path) const {
    return (!listed || listed->count(path.lexically_relative(dir).generic_string()) > 0) && file_exists(path);
  }
};

RunFiles run_files(const fs::path& dir, const run::RunJson& run) {
  RunFiles files{dir, std::nullopt};
  if (run.files) {
    files.listed.emplace(run.files->begin(), run.files->end());
  }
  return files;
}

// frames/frame_*.png in frame order (by the number in the name, then by name).
std::vector<fs::path> frame_files(const fs::path& frames_dir, const RunFiles& files) {
  std::vector<std::pair<long long, fs::path>> frames;
  std::error_code ec;
  if (!fs::is_directory(frames_dir, ec)) {
    return {};
  }
  for (const auto& entry : fs::directory_iterator(frames_dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.size() > 10 && name.rfind("frame_", 0) == 0 && name.compare(name.size() - 4, 4, ".png") == 0) {
      const std::string digits = name.substr(6, name.size() - 10);
      long long number = -1;
      if (!digits.empty() &&
          std::all_of(digits.begin(), digits.end(), [](unsigned char c) { return std::isdigit(c); })) {
        number = std::stoll(digits.substr(0, 18));
      }
      if (files.has(entry.path())) {
        frames.emplace_back(number, entry.path());
      }
    }
  }
  std::sort(frames.begin(), frames.end());
  std::vector<fs::path> paths;
  for (auto& f : frames) {
    paths.push_back(std::move(f.second));
  }
  return paths;
}

std::vector<fs::path> grid_images(const fs::path& grid_dir, const RunFiles& files) {
  std::vector<fs::path> images;
  std::error_code ec;
  if (!fs::is_directory(grid_dir, ec)) {
    return images;
  }
  for (const auto& entry : fs::directory_iterator(grid_dir, ec)) {
    if (entry.path().extension() == ".png" && entry.is_regular_file(ec) && files.has(entry.path())) {
      images.push_back(entry.path());
    }
  }
  std::sort(images.begin(), images.end());
  return images;
}

void images_section(const fs::path& dir, const RunFiles& files, const ReportParams& params, Page& page) {
  std::string overview;
  for (const auto& [file, caption] : std::vector<std::pair<std::string, std::string>>{
           {"summary.png", "overview (summary.png)"},
           {"run.png", "route, obstacles and clearance (run.png)"},
           {"frames/summary.png", "rendered summary (frames/summary.png)"}}) {
    if (files.has(dir / file)) {
      overview += figure(dir / file, caption, "half", params, page);
    }
  }
  // frames/frame_*.png (a `ridgeline render` folder) and frames/<camera>/frame_*.png (`ridgeline run`).
  std::vector<fs::path> frame_dirs{dir / "frames"};
  std::error_code ec;
  if (fs::is_directory(dir / "frames", ec)) {
    std::vector<fs::path> cameras;
    for (const auto& entry : fs::directory_iterator(dir / "frames", ec)) {
      if (entry.is_directory(ec)) {
        cameras.push_back(entry.path());
      }
    }
    std::sort(cameras.begin(), cameras.end());
    frame_dirs.insert(frame_dirs.end(), cameras.begin(), cameras.end());
  }
  std::string frames;
  for (const fs::path& frame_dir : frame_dirs) {
    const std::vector<fs::path> all_frames = frame_files(frame_dir, files);
    if (all_frames.empty()) {
      continue;
    }
    const std::string camera = frame_dir == dir / "frames" ? "" : frame_dir.filename().string() + " camera, ";
    std::vector<std::pair<std::size_t, std::string>> picks = {{0, "first frame"}};
    if (all_frames.size() > 2) {
      picks.emplace_back(all_frames.size() / 2, "middle frame");
    }
    if (all_frames.size() > 1) {
      picks.emplace_back(all_frames.size() - 1, "last frame");
    }
    for (const auto& [index, label] : picks) {
      frames += figure(all_frames[index],
                       camera + label + " (" + all_frames[index].filename().string() + ", " +
                           std::to_string(index + 1) + " of " + std::to_string(all_frames.size()) + ")",
                       "third", params, page);
    }
  }
  std::string grids;
  for (const fs::path& image : grid_images(dir / "grid", files)) {
    grids += figure(image, "grid/" + image.filename().string(), "half", params, page);
  }
  if (overview.empty() && frames.empty() && grids.empty()) {
    page.notes.push_back("images: no summary.png, run.png, frames/frame_*.png or grid/*.png");
    return;
  }
  page.body += "<h2>Images</h2>\n";
  if (!overview.empty()) {
    page.body += "<div class=\"figures\">\n" + overview + "</div>\n";
  }
  if (!frames.empty()) {
    page.body += "<h3>Rendered frames</h3>\n<div class=\"figures\">\n" + frames + "</div>\n";
  }
  if (!grids.empty()) {
    page.body += "<h3>Traversability</h3>\n<div class=\"figures\">\n" + grids + "</div>\n";
  }
}

std::optional<double> number_of(const Json& run, const char* key) {
  if (run.contains(key) && run[key].is_number()) {
    return run[key].get<double>();
  }
  return std::nullopt;
}

// The few figures a reader looks for first, as cards above the images: how far and how long, the
// closest approaches against their margins, and what went wrong on the way.
void headline_section(const Json& run, Page& page) {
  std::string cards;
  auto card = [&cards](const std::string& label, const std::string& value, const char* state = "") {
    cards += std::string("<div class=\"card") + (*state ? " " : "") + state + "\"><div class=\"label\">" +
             escape_markup(label) + "</div><div class=\"value\">" + escape_markup(value) + "</div></div>\n";
  };
  if (auto t = number_of(run, "time_to_goal_s")) {
    card("time to goal", format_number(*t) + " s");
  } else if (auto t_run = number_of(run, "time_s")) {
    card("time driven", format_number(*t_run) + " s");
  }
  if (auto length = number_of(run, "path_length_m")) {
    std::string text = format_number(*length) + " m";
    if (auto planned = number_of(run, "astar_length_m")) {
      text += " (A* " + format_number(*planned) + " m)";
    }
    card("distance driven", text);
  }
  for (const auto& [clearance, margin, label] :
       {std::tuple<const char*, const char*, const char*>{"min_clearance_static_m", "static_margin_m",
                                                          "closest to a static obstacle"},
        {"min_clearance_moving_m", "moving_margin_m", "closest to a moving obstacle"}}) {
    const auto c = number_of(run, clearance);
    if (!c) {
      continue;
    }
    const auto m = number_of(run, margin);
    card(label, format_number(*c) + " m" + (m ? " (margin " + format_number(*m) + " m)" : ""),
         m ? (*c >= *m ? "good" : "bad") : "");
  }
  if (auto violations = number_of(run, "margin_violations")) {
    card("margin violations", format_number(*violations), *violations > 0 ? "bad" : "good");
  }
  if (auto replans = number_of(run, "replans")) {
    const auto minima = number_of(run, "local_minima");
    card("replans", format_number(*replans) + (minima ? " (" + format_number(*minima) + " local minima)" : ""));
  }
  if (auto compute = number_of(run, "step_compute_us")) {
    const auto worst = number_of(run, "step_compute_max_us");
    card("compute per step",
         format_number(*compute) + " \u00b5s" + (worst ? " (max " + format_number(*worst) + ")" : ""));
  }
  if (!cards.empty()) {
    page.body += "<div class=\"headline\">\n" + cards + "</div>\n";
  }
}

void metrics_section(const Json& run, Page& page) {
  std::string rows;
  for (auto it = run.begin(); it != run.end(); ++it) {
    const Json& v = it.value();
    if (it.key() == "files" ||
        (!is_scalar(v) && !(v.is_array() && v.size() <= 4 && std::all_of(v.begin(), v.end(), is_scalar)))) {
      continue;
    }
    rows += "<tr><td class=\"key\">" + escape_markup(it.key()) + "</td><td" + cell_class(v) + ">" +
            escape_markup(value_text(v)) + "</td><td>" + escape_markup(unit_of_key(it.key())) + "</td></tr>\n";
  }
  if (rows.empty()) {
    page.notes.push_back("metrics: run.json has no scalar values");
    return;
  }
  page.body += "<h2>Metrics</h2>\n<table class=\"metrics\">\n<tr><th>metric</th><th>value</th><th>unit</th></tr>\n" +
               rows + "</table>\n";
}

// The distance driven at time t, interpolated in the trajectory's times; NaN outside them.
double distance_at(const RouteProfile& profile, double t) {
  const std::vector<double>& times = profile.time_s;
  if (times.empty() || !(t >= times.front() && t <= times.back())) {
    return NAN;
  }
  const std::size_t hi = static_cast<std::size_t>(std::lower_bound(times.begin(), times.end(), t) - times.begin());
  if (hi == 0 || times[hi] == t) {
    return profile.distance_m[hi];
  }
  const double f = (t - times[hi - 1]) / (times[hi] - times[hi - 1]);
  return profile.distance_m[hi - 1] + f * (profile.distance_m[hi] - profile.distance_m[hi - 1]);
}

// Dashed lines in the profile plot where the notable events happened.
std::vector<PlotMarker> event_markers(const RouteProfile& profile, const std::vector<run::RunEvent>* events,
                                      std::size_t max_markers) {
  static const std::vector<std::pair<std::string, std::pair<const char*, const char*>>> kKinds = {
      {"collision", {"collision", "#c5221f"}},
      {"margin_violation", {"margin violation", "#e37400"}},
      {"start_in_margin", {"started inside a margin", "#f9ab00"}},
      {"local_minimum", {"local minimum", "#8e24aa"}},
      {"replan", {"replan", "#5f6368"}},
      {"goal_reached", {"goal reached", "#1e8e3e"}}};
  std::vector<PlotMarker> markers;
  if (events == nullptr || !std::is_sorted(profile.time_s.begin(), profile.time_s.end())) {
    return markers;
  }
  for (const run::RunEvent& e : *events) {
    if (markers.size() >= max_markers || !std::isfinite(e.t_s) || e.type.empty()) {
      continue;
    }
    const auto kind = std::find_if(kKinds.begin(), kKinds.end(), [&](const auto& k) { return k.first == e.type; });
    const double d = distance_at(profile, e.t_s);
    if (kind != kKinds.end() && std::isfinite(d)) {
      markers.push_back({d, kind->second.first, kind->second.second});
    }
  }
  return markers;
}

Status profile_section(const fs::path& dir, const std::vector<run::RunEvent>* events, const ReportParams& params,
                       Page& page) {
  Expected<RouteProfile> profile = read_route_profile(dir.string());
  if (!profile) {
    return profile.error();
  }
  if (profile->distance_m.empty()) {
    page.notes.push_back("route profile: no trajectory.csv (or no rows in it)");
    return Status();
  }
  const auto any_finite = [](const std::vector<double>& v) {
    return std::any_of(v.begin(), v.end(), [](double d) { return std::isfinite(d); });
  };
  std::vector<PlotSeries> series;
  if (any_finite(profile->elevation_m)) {
    series.push_back({"elevation", "m", "#1f6fb4", profile->elevation_m});
  } else {
    page.notes.push_back("route profile: no elevation (no z column and no grid/elevation.asc)");
  }
  if (any_finite(profile->slope_deg)) {
    series.push_back({"slope", "deg", "#d2691e", profile->slope_deg});
  } else {
    page.notes.push_back("route profile: no slope (no grid/slope.asc or grid/elevation.asc under the route)");
  }
  if (any_finite(profile->pitch_deg)) {
    series.push_back({"pitch", "deg", "#8e24aa", profile->pitch_deg});
    series.push_back({"roll", "deg", "#c2185b", profile->roll_deg});
  }
  if (any_finite(profile->speed_mps)) {
    series.push_back({"speed", "m/s", "#2a9d3a", profile->speed_mps});
  } else {
    page.notes.push_back("route profile: no speed column in trajectory.csv");
  }
  if (series.empty()) {
    return Status();
  }
  std::string caption = "Against the distance driven along the route (cumulative xy distance of trajectory.csv, " +
                        format_number(profile->distance_m.back()) + " m over " +
                        std::to_string(profile->distance_m.size()) + " rows).";
  if (any_finite(profile->pitch_deg)) {
    caption += " Pitch (climbing > 0) and roll are the vehicle's, from trajectory.csv.";
  }
  if (profile->slope_source == SlopeSource::kSlopeGrid) {
    caption += " Slope sampled from grid/slope.asc.";
  } else if (profile->slope_source == SlopeSource::kElevationGrid) {
    caption += " Slope from grid/elevation.asc by central differences.";
  }
  if (profile->distance_m.size() > params.max_plot_points) {
    caption += " Each curve is reduced to at most " + std::to_string(params.max_plot_points) +
               " points (the minimum and maximum of equal intervals).";
  }
  page.body += "<h2>Route profile</h2>\n<p class=\"meta\">" + escape_markup(caption) + "</p>\n";
  const std::vector<PlotMarker> markers = event_markers(*profile, events, params.max_event_rows);
  if (!markers.empty()) {
    caption += " Dashed lines mark events (see the events table).";
  }
  page.body += render_profile_plot(profile->distance_m, series, "distance driven along the route [m]",
                                   params.max_plot_points, markers);
  return Status();
}

// events.json (through ridgeline::run, its one reader), or nullopt when there is none.
Expected<std::optional<std::vector<run::RunEvent>>> read_events(const fs::path& dir) {
  const fs::path path = dir / "events.json";
  if (!file_exists(path)) {
    return std::optional<std::vector<run::RunEvent>>();
  }
  Expected<std::vector<run::RunEvent>> events = run::read_events_json(path.string());
  if (!events) {
    return events.error();
  }
  return std::optional<std::vector<run::RunEvent>>(std::move(*events));
}

// An event's field as table-cell text, not yet escaped (as value_text gives JSON values).
std::string event_value_text(const run::EventValue& value) {
  struct Text {
    std::string operator()(std::nullptr_t) const { return "\u2014"; }
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(std::int64_t i) const { return std::to_string(i); }
    std::string operator()(double d) const { return format_number(d); }
    std::string operator()(const std::string& s) const { return s; }
    std::string operator()(const std::vector<double>& v) const {
      std::string s = "[";
      for (std::size_t i = 0; i < v.size(); ++i) {
        s += (i ? ", " : "") + format_number(v[i]);
      }
      return s + "]";
    }
  };
  return std::visit(Text{}, value);
}

void events_section(const std::vector<run::RunEvent>* events, const ReportParams& params, Page& page) {
  if (events == nullptr) {
    page.notes.push_back("events: no events.json");
    return;
  }
  const std::vector<run::RunEvent>& list = *events;
  std::vector<std::pair<std::string, int>> counts;
  std::string rows;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const run::RunEvent& e = list[i];
    const std::string type = e.type.empty() ? "(no type)" : e.type;
    auto count = std::find_if(counts.begin(), counts.end(), [&](const auto& c) { return c.first == type; });
    if (count == counts.end()) {
      counts.emplace_back(type, 1);
    } else {
      ++count->second;
    }
    if (i >= params.max_event_rows) {
      continue;
    }
    std::string details;
    for (const auto& [key, value] : e.fields) {
      details += (details.empty() ? "" : ", ") + key + " = " + event_value_text(value);
      const std::string unit = unit_of_key(key);
      const bool number = std::holds_alternative<double>(value) || std::holds_alternative<std::int64_t>(value);
      if (!unit.empty() && number) {
        details += " " + unit;
      }
    }
    const bool bad = type == "collision" || type == "margin_violation" || type == "local_minimum";
    rows += std::string("<tr") + (bad ? " class=\"bad\"" : "") + "><td class=\"num\">" +
            (std::isfinite(e.t_s) ? escape_markup(format_number(e.t_s)) : "\u2014") + "</td><td>" +
            escape_markup(type) + "</td><td>" + escape_markup(details) + "</td></tr>\n";
  }
  if (list.size() > params.max_event_rows) {
    rows += "<tr><td></td><td colspan=\"2\">\u2026 " + std::to_string(list.size() - params.max_event_rows) +
            " more events not shown</td></tr>\n";
  }
  page.body += "<h2>Events</h2>\n";
  if (list.empty()) {
    page.body += "<p class=\"meta\">No events.</p>\n";
    return;
  }
  std::string summary;
  for (const auto& [type, n] : counts) {
    summary += (summary.empty() ? "" : ", ") + type + ": " + std::to_string(n);
  }
  page.body +=
      "<p class=\"meta\">" +
      escape_markup(std::to_string(list.size()) + (list.size() == 1 ? " event (" : " events (") + summary + ")") +
      "</p>\n<table class=\"events\">\n<tr><th>t [s]</th><th>type</th><th>details</th></tr>\n" + rows + "</table>\n";
}

void timings_section(const Json& run, Page& page) {
  if (!run.contains("timings") || !run["timings"].is_object() || run["timings"].empty()) {
    page.notes.push_back("timings: run.json has no timings");
    return;
  }
  const Json& timings = run["timings"];
  double total = 0.0;
  std::optional<double> stated_total;
  for (auto it = timings.begin(); it != timings.end(); ++it) {
    if (!it.value().is_number()) {
      continue;
    }
    if (it.key() == "total" || it.key() == "total_s") {
      stated_total = it.value().get<double>();
    } else {
      total += it.value().get<double>();
    }
  }
  const double denominator = stated_total.value_or(total);
  std::string rows;
  for (auto it = timings.begin(); it != timings.end(); ++it) {
    const Json& v = it.value();
    std::string share;
    if (v.is_number() && denominator > 0.0) {
      char buffer[32];
      std::snprintf(buffer, sizeof buffer, "%.1f %%", 100.0 * v.get<double>() / denominator);
      share = buffer;
    }
    rows += "<tr><td class=\"key\">" + escape_markup(it.key()) + "</td><td" + cell_class(v) + ">" +
            escape_markup(value_text(v)) + "</td><td class=\"num\">" + escape_markup(share) + "</td></tr>\n";
  }
  if (!stated_total) {
    rows += "<tr><th>total</th><td class=\"num\">" + escape_markup(format_number(total)) +
            "</td><td class=\"num\">100.0 %</td></tr>\n";
  }
  page.body += "<h2>Timings</h2>\n<table class=\"timings\">\n<tr><th>stage</th><th>time [s]</th><th>share</th></tr>\n" +
               rows + "</table>\n";
}

void objects_section(const Json& run, Page& page) {
  if (run.contains("parameters") && run["parameters"].is_object() && !run["parameters"].empty()) {
    page.body += "<h2>Parameters</h2>\n" + nested_table(run["parameters"]);
  } else {
    page.notes.push_back("parameters: run.json has no parameters");
  }
  std::string details;
  for (auto it = run.begin(); it != run.end(); ++it) {
    if (it.key() == "parameters" || it.key() == "timings") {
      continue;
    }
    const Json& v = it.value();
    if (v.is_object() || (v.is_array() && !(v.size() <= 4 && std::all_of(v.begin(), v.end(), is_scalar)))) {
      details += "<h3>" + escape_markup(it.key()) + "</h3>\n";
      Json wrapped = Json::object();
      wrapped[it.key()] = v;
      details += nested_table(wrapped);
    }
  }
  if (!details.empty()) {
    page.body += "<h2>Run details</h2>\n" + details;
  }
}

std::string string_or(const Json& run, const char* key, const std::string& fallback) {
  return run.contains(key) && run[key].is_string() && !run[key].get<std::string>().empty() ? run[key].get<std::string>()
                                                                                           : fallback;
}

std::string header(const fs::path& dir, const Json& run, std::string& title) {
  std::string dir_name = dir.lexically_normal().filename().string();
  if (dir_name.empty() || dir_name == ".") {
    dir_name = fs::absolute(dir).lexically_normal().parent_path().filename().string();
  }
  const std::string scene = string_or(run, "scene", "");
  title = string_or(run, "name", scene.empty() ? dir_name : fs::path(scene).stem().string());
  const std::string status = string_or(run, "status", "unknown");
  const bool reached = status == "reached";
  std::string html = "<header>\n<h1>" + escape_markup(title) + " <span class=\"badge " + (reached ? "ok" : "fail") +
                     "\">" + escape_markup(status) + "</span>";
  const std::string reason = string_or(run, "reason", "");
  if (!reached && !reason.empty()) {
    html += " <span class=\"reason\">" + escape_markup(reason) + "</span>";
  }
  html += "</h1>\n";
  if (!scene.empty()) {
    html += "<p class=\"meta\">scene: " + escape_markup(scene) + "</p>\n";
  }
  if (run.contains("terrain") && run["terrain"].is_object()) {
    std::string terrain;
    for (auto it = run["terrain"].begin(); it != run["terrain"].end(); ++it) {
      if (is_scalar(it.value())) {
        const std::string unit = unit_of_key(it.key());
        terrain += (terrain.empty() ? "" : ", ") + it.key() + " " + value_text(it.value()) +
                   (unit.empty() || !it.value().is_number() ? "" : " " + unit);
      }
    }
    if (!terrain.empty()) {
      html += "<p class=\"meta\">terrain: " + escape_markup(terrain) + "</p>\n";
    }
  }
  html += "<p class=\"meta\">run directory: " + escape_markup(dir_name) + "</p>\n</header>\n";
  return html;
}

}  // namespace

Expected<std::string> build_run_report(const std::string& run_dir, const ReportParams& params) {
  const fs::path dir(run_dir);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    return Error{ErrorCode::kIo, run_dir + ": not a run directory (no such directory)"};
  }
  const fs::path run_path = dir / "run.json";
  if (!file_exists(run_path)) {
    return Error{ErrorCode::kIo, run_path.string() + ": no such file"};
  }
  // run.json through ridgeline::run, its one reader; the report shows every key, so it takes the
  // document (a partial or failed run has no trajectory for read_run_record).
  Expected<run::RunJson> run_file = run::read_run_json(run_path.string());
  if (!run_file) {
    return run_file.error();
  }
  const Json& run = run_file->document;

  Page page;
  std::string title;
  page.body += header(params.run_dir_name.empty() ? dir : fs::path(params.run_dir_name), run, title);
  headline_section(run, page);
  images_section(dir, run_files(dir, *run_file), params, page);
  metrics_section(run, page);
  Expected<std::optional<std::vector<run::RunEvent>>> events = read_events(dir);
  if (!events) {
    return events.error();
  }
  const std::vector<run::RunEvent>* event_list = events->has_value() ? &**events : nullptr;
  if (Status s = profile_section(dir, event_list, params, page); !s) {
    return s.error();
  }
  events_section(event_list, params, page);
  timings_section(run, page);
  objects_section(run, page);
  if (!page.notes.empty()) {
    page.body += "<h2>Not in this report</h2>\n<ul class=\"notes\">\n";
    for (const std::string& note : page.notes) {
      page.body += "<li>" + escape_markup(note) + "</li>\n";
    }
    page.body += "</ul>\n";
  }

  std::string html =
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>" +
      escape_markup("ridgeline run: " + title) + "</title>\n<style>" + kCss + "</style>\n</head>\n<body>\n";
  html += page.body;
  html += "<footer>Written by ridgeline from the files of the run directory.</footer>\n</body>\n</html>\n";
  return html;
}

Status write_run_report(const std::string& run_dir, const ReportParams& params) {
  Expected<std::string> html = build_run_report(run_dir, params);
  if (!html) {
    return html.error();
  }
  return write_file_atomically((fs::path(run_dir) / "report.html").string(), *html);
}

}  // namespace ridgeline::report
