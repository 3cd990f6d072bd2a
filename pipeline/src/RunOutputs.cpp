// The run directory's files (private to the pipeline library); see docs/simulation.md, "Run directory".
#include "RunOutputs.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "ridgeline/render/Canvas.hpp"
#include "ridgeline/render/GridFigure.hpp"
#include "ridgeline/run/RunRecord.hpp"

namespace ridgeline::pipeline {

using planning::Position;

nlohmann::json point(const Position& p) { return nlohmann::json::array({p.x(), p.y()}); }

nlohmann::json points(const std::vector<Position>& ps) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& p : ps) {
    a.push_back(point(p));
  }
  return a;
}

// A JSON number, or null for +-inf/NaN (JSON has no infinity).
nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

std::string trajectory_csv(const planning::SimulationResult& r, const std::vector<double>& pitch_deg,
                           const std::vector<double>& roll_deg) {
  const bool attitude =
      pitch_deg.size() == r.trajectory.size() && roll_deg.size() == r.trajectory.size() && !r.trajectory.empty();
  std::vector<run::TrajectorySample> rows(r.trajectory.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& from = r.trajectory[i];
    run::TrajectorySample& row = rows[i];
    row.t_s = from.t_s;
    row.x_m = from.state.position.x();
    row.y_m = from.state.position.y();
    row.z_m = from.state.z_m;
    row.heading_rad = from.state.heading_rad;
    row.speed_mps = from.state.speed_mps;
    row.subgoal = from.subgoal;
    row.dist_static_m = from.clearance_static_m;
    row.dist_moving_m = from.clearance_moving_m;
    row.mode = planning::to_string(from.mode);
    if (attitude) {
      row.pitch_deg = pitch_deg[i];
      row.roll_deg = roll_deg[i];
    }
  }
  return run::trajectory_csv(rows, attitude);
}

std::string obstacles_csv(const planning::SimulationResult& r) {
  std::vector<run::ObstacleSample> rows;
  rows.reserve(r.obstacles.size());
  for (const auto& o : r.obstacles) {
    rows.push_back({o.t_s, o.id, o.position.x(), o.position.y(), o.radius_m});
  }
  return run::obstacles_csv(rows);
}

std::vector<run::RunEvent> run_events(const planning::SimulationResult& r) {
  std::vector<run::RunEvent> events;
  events.reserve(r.events.size());
  for (const auto& e : r.events) {
    run::RunEvent out;
    out.t_s = e.t_s;
    out.type = planning::to_string(e.type);
    auto& f = out.fields;
    f.emplace_back("position", std::vector<double>{e.position.x(), e.position.y()});
    switch (e.type) {
      case planning::EventType::kSubgoalReached:
        f.emplace_back("subgoal", std::int64_t{e.index});
        break;
      case planning::EventType::kLocalMinimum:
        f.emplace_back("kind", e.kind);
        f.emplace_back("progress_m", e.value);
        break;
      case planning::EventType::kReplan:
        f.emplace_back("replan", std::int64_t{e.index});
        f.emplace_back("status", e.kind);
        f.emplace_back("waypoints", std::int64_t{static_cast<int>(e.value)});
        break;
      case planning::EventType::kMarginViolation:
      case planning::EventType::kStartInMargin:
      case planning::EventType::kCollision:
        f.emplace_back("kind", e.kind);
        if (e.kind == "moving") {
          f.emplace_back("obstacle", std::int64_t{e.index});
        }
        f.emplace_back("clearance_m", e.value);
        if (e.filter_unsafe_s >= 0.0) {
          f.emplace_back("filter_unsafe_s", e.filter_unsafe_s);
        }
        break;
      case planning::EventType::kGoalReached:
        f.emplace_back("distance_m", e.value);
        break;
    }
    std::sort(f.begin(), f.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    events.push_back(std::move(out));
  }
  return events;
}

Expected<PlanDocument> plan_document(const Scene& scene, const grid::CostGrid& grid, const grid::LayeredGrid& layers,
                                     const planning::SimulationResult& r) {
  const auto& geo = grid.geometry;
  const std::vector<float>* elevation = layers.has("elevation") ? &layers.layer("elevation") : nullptr;
  PlanDocument doc;
  doc.status = r.plan.path.empty() ? "no_path" : "found";
  doc.search = scene.params.search;
  doc.geometry = geo;
  std::vector<grid::Index> cells;
  for (const auto& p : r.plan.path) {
    cells.push_back(geo.cell_at(p));
  }
  doc.stats.length_m = planning::polyline_length(cells, geo.resolution_m);
  doc.stats.cost = doc.stats.length_m;
  doc.stats.inflection_points = cells.size() > 2 ? planning::inflection_indices(cells).size() - 2 : 0;
  auto path = terrain::route_points(geo, elevation, r.plan.path);
  auto waypoints = terrain::route_points(geo, elevation, r.plan.waypoints);
  if (!path || !waypoints) {
    return !path ? path.error() : waypoints.error();
  }
  doc.path = std::move(*path);
  doc.waypoints = std::move(*waypoints);
  doc.replans.emplace();
  for (const auto& p : r.replans) {
    auto rp = terrain::route_points(geo, elevation, p.path);
    auto rw = terrain::route_points(geo, elevation, p.waypoints);
    if (!rp || !rw) {
      return !rp ? rp.error() : rw.error();
    }
    doc.replans->push_back({p.t_s, std::move(*rp), std::move(*rw), p.mark});
  }
  return doc;
}

Expected<terrain::Route> run_route(const PlanDocument& doc, const grid::LayeredGrid& layers,
                                   const planning::SimulationResult& r) {
  std::vector<Position> driven;
  driven.reserve(r.trajectory.size());
  for (const auto& t : r.trajectory) {
    driven.push_back(t.state.position);
  }
  const std::vector<float>* elevation = layers.has("elevation") ? &layers.layer("elevation") : nullptr;
  auto points = terrain::route_points(doc.geometry, elevation, driven);
  if (!points) {
    return points.error();
  }
  return route_of_plan(doc, *points);
}

namespace {
bool is_camera_folder(const std::string& name) {
  const auto& cameras = render::camera_mode_names();
  return std::any_of(cameras.begin(), cameras.end(), [&](const auto& kv) { return name == kv.first; });
}

// frame_000123.png
bool is_frame_name(const std::string& name) {
  return name.size() > 10 && name.rfind("frame_", 0) == 0 && name.compare(name.size() - 4, 4, ".png") == 0 &&
         std::all_of(name.begin() + 6, name.end() - 4, [](unsigned char c) { return std::isdigit(c) != 0; });
}
}  // namespace

bool is_run_output_folder(const std::string& relative) {
  const std::filesystem::path p = std::filesystem::path(relative).lexically_normal();
  const std::string parent = p.parent_path().string();
  return p == "grid" || p == "frames" || (parent == "frames" && is_camera_folder(p.filename().string()));
}

bool is_run_output(const std::string& relative) {
  const std::filesystem::path p = std::filesystem::path(relative).lexically_normal();
  const std::string name = p.filename().string();
  const std::string parent = p.parent_path().string();
  if (parent.empty()) {
    for (const char* top : {"trajectory.csv", "obstacles.csv", "events.json", "plan.json", "run.json", "run.png",
                            "summary.png", "report.html"}) {
      if (name == top) {
        return true;
      }
    }
    return false;
  }
  if (parent == "grid") {
    const std::string stem = p.stem().string();
    const std::string ext = p.extension().string();
    return (ext == ".asc" || ext == ".png") && (stem == "cost" || stem == "elevation" || stem == "slope" ||
                                                stem == "roughness" || stem == "step" || stem == "gully");
  }
  return is_run_output_folder(parent) && parent != "grid" && parent != "frames" &&
         (name == "frames.csv" || is_frame_name(name));
}

grid::Raster cost_raster(const grid::CostGrid& grid) {
  grid::Raster r{grid.geometry, grid.cost};
  for (float& v : r.values) {
    if (grid::CostGrid::is_lethal(v)) {
      v = -1.0F;
    }
  }
  return r;  // NaN (unknown) is written as NODATA
}

raster::Image run_figure(const Scene& scene, const grid::CostGrid& grid, const planning::SimulationResult& r) {
  const auto& geo = grid.geometry;
  render::GridFigureStyle style;
  style.cell_px = std::clamp(900 / std::max({geo.width, geo.height, 1}), 1, 40);
  style.grid_lines = false;
  const int s = style.cell_px;
  render::GridFigureContent content;
  for (const auto& p : r.plan.path) {
    const grid::Index c = geo.cell_at(p);
    if (geo.contains(c) && (content.path.empty() || (content.path.back() != c).any())) {
      content.path.push_back(c);
    }
  }
  for (const auto& p : r.plan.waypoints) {
    const grid::Index c = geo.cell_at(p);
    if (geo.contains(c)) {
      content.pruned.push_back(c);  // the sub-goals, yellow
    }
  }
  const grid::Index start = geo.cell_at(scene.setup.start);
  const grid::Index goal = geo.cell_at(scene.setup.goal);
  content.start = &start;
  content.goal = &goal;
  const raster::Image base = render::draw_grid_figure(grid, content, style);
  render::Canvas canvas(base.width, base.height);
  canvas.image() = base;
  auto px = [&](const Position& p) {
    return Position((p.x() - geo.origin_m.x()) / geo.resolution_m * s,
                    (geo.height - (p.y() - geo.origin_m.y()) / geo.resolution_m) * s);
  };
  auto polyline = [&](const std::vector<Position>& ps, double w, render::Rgb c) {
    for (std::size_t i = 1; i < ps.size(); ++i) {
      const Position a = px(ps[i - 1]);
      const Position b = px(ps[i]);
      canvas.line(a.x(), a.y(), b.x(), b.y(), w, c);
    }
  };
  for (const auto& rp : r.replans) {
    polyline(rp.waypoints, std::max(1.5, s * 0.15), {240, 140, 0});
    if (std::isfinite(rp.mark.x())) {
      const Position c = px(rp.mark);
      canvas.ring(c.x(), c.y(), scene.params.fusion.mark_radius_m / geo.resolution_m * s, 2.0, {200, 0, 200});
    }
  }
  // Obstacle tracks (thin) and their final discs.
  const std::size_t n_obs = scene.setup.moving_obstacles.size();
  if (n_obs > 0) {
    std::vector<std::vector<Position>> tracks(n_obs);
    for (std::size_t i = 0; i < r.obstacles.size(); ++i) {
      tracks[i % n_obs].push_back(r.obstacles[i].position);
    }
    for (std::size_t k = 0; k < n_obs; ++k) {
      polyline(tracks[k], std::max(1.0, s * 0.08), {60, 150, 80});
      if (!tracks[k].empty()) {
        const Position c = px(tracks[k].back());
        canvas.disc(c.x(), c.y(), scene.setup.moving_obstacles[k].radius_m / geo.resolution_m * s, {20, 100, 40});
      }
    }
  }
  std::vector<Position> driven;
  driven.reserve(r.trajectory.size());
  for (const auto& t : r.trajectory) {
    driven.push_back(t.state.position);
  }
  polyline(driven, std::max(2.0, s * 0.2), {30, 70, 230});
  for (const auto& e : r.events) {
    const Position c = px(e.position);
    if (e.type == planning::EventType::kLocalMinimum) {
      canvas.ring(c.x(), c.y(), std::max(5.0, s * 0.8), 2.0, {200, 0, 200});
    } else if (e.type == planning::EventType::kCollision) {
      canvas.ring(c.x(), c.y(), std::max(6.0, s * 1.0), 3.0, {255, 0, 0});
    }
  }
  if (!driven.empty()) {
    const Position c = px(driven.back());
    canvas.disc(c.x(), c.y(), std::max(3.0, scene.params.vehicle.footprint_radius_m / geo.resolution_m * s),
                {30, 70, 230});
  }
  return std::move(canvas.image());
}

}  // namespace ridgeline::pipeline
