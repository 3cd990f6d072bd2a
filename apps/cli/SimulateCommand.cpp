// `ridgeline simulate SCENE.yaml --out DIR`: the A*-APF fusion in closed loop, written as a run directory.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "cli/Cli.hpp"
#include "cli/SceneFile.hpp"
#include "cli/SearchOptions.hpp"
#include "ridgeline/planning/Simulation.hpp"
#include "ridgeline/render/Canvas.hpp"
#include "ridgeline/render/GridFigure.hpp"
#include "ridgeline/terrain/AtomicFile.hpp"
#include "ridgeline/terrain/EsriAscii.hpp"
#include "ridgeline/terrain/Image.hpp"

namespace ridgeline::cli {
namespace {

namespace fs = std::filesystem;
using planning::Position;

struct SimulateOptions {
  std::string scene;
  std::string out;
  bool quiet{false};
  bool no_image{false};
};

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

std::string csv_number(double v) {
  if (std::isinf(v)) {
    return v > 0 ? "inf" : "-inf";
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6f", v);
  return buf;
}

std::string trajectory_csv(const planning::SimulationResult& r) {
  std::string s = "t,x,y,z,heading,speed,subgoal,dist_static,dist_moving,mode\n";
  s.reserve(r.trajectory.size() * 90);
  for (const auto& row : r.trajectory) {
    s += csv_number(row.t_s) + "," + csv_number(row.state.position.x()) + "," + csv_number(row.state.position.y()) +
         "," + csv_number(row.state.z_m) + "," + csv_number(row.state.heading_rad) + "," +
         csv_number(row.state.speed_mps) + "," + std::to_string(row.subgoal) + "," +
         csv_number(row.clearance_static_m) + "," + csv_number(row.clearance_moving_m) + "," +
         planning::to_string(row.mode) + "\n";
  }
  return s;
}

std::string obstacles_csv(const planning::SimulationResult& r) {
  std::string s = "t,id,x,y,radius\n";
  s.reserve(r.obstacles.size() * 50);
  for (const auto& o : r.obstacles) {
    s += csv_number(o.t_s) + "," + std::to_string(o.id) + "," + csv_number(o.position.x()) + "," +
         csv_number(o.position.y()) + "," + csv_number(o.radius_m) + "\n";
  }
  return s;
}

nlohmann::json events_json(const planning::SimulationResult& r) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& e : r.events) {
    nlohmann::json j{{"t", e.t_s}, {"type", planning::to_string(e.type)}, {"position", point(e.position)}};
    switch (e.type) {
      case planning::EventType::kSubgoalReached:
        j["subgoal"] = e.index;
        break;
      case planning::EventType::kLocalMinimum:
        j["kind"] = e.kind;
        j["progress_m"] = e.value;
        break;
      case planning::EventType::kReplan:
        j["replan"] = e.index;
        j["status"] = e.kind;
        j["waypoints"] = static_cast<int>(e.value);
        break;
      case planning::EventType::kMarginViolation:
      case planning::EventType::kCollision:
        j["kind"] = e.kind;
        if (e.kind == "moving") {
          j["obstacle"] = e.index;
        }
        j["clearance_m"] = e.value;
        break;
      case planning::EventType::kGoalReached:
        j["distance_m"] = e.value;
        break;
    }
    a.push_back(j);
  }
  return a;
}

nlohmann::json plan_json(const planning::SimulationResult& r) {
  nlohmann::json j{{"path", points(r.plan.path)}, {"waypoints", points(r.plan.waypoints)}};
  nlohmann::json replans = nlohmann::json::array();
  for (const auto& p : r.replans) {
    nlohmann::json rp{{"t", p.t_s}, {"path", points(p.path)}, {"waypoints", points(p.waypoints)}};
    if (std::isfinite(p.mark.x())) {
      rp["mark"] = point(p.mark);  // the stagnation point marked as an obstacle for this plan
    }
    replans.push_back(rp);
  }
  j["replans"] = replans;
  return j;
}

nlohmann::json run_json(const SceneFile& file, const planning::SimulationResult& r) {
  const auto& m = r.metrics;
  const auto& p = file.params;
  nlohmann::json j;
  j["status"] = planning::to_string(m.status);
  j["reason"] = m.reason;
  j["time_to_goal_s"] = m.time_to_goal_s >= 0.0 ? nlohmann::json(m.time_to_goal_s) : nlohmann::json(nullptr);
  j["time_s"] = m.time_s;
  j["path_length_m"] = m.path_length_m;
  j["path_length_3d_m"] = m.path_length_3d_m;
  j["min_clearance_static_m"] = finite_or_null(m.min_clearance_static_m);
  j["min_clearance_moving_m"] = finite_or_null(m.min_clearance_moving_m);
  j["static_margin_m"] = p.safety.static_margin_m;
  j["moving_margin_m"] = p.safety.moving_margin_m;
  j["margin_violations"] = m.margin_violations;
  j["replans"] = m.replans;
  j["local_minima"] = m.local_minima;
  j["filter_overrides"] = m.filter_overrides;
  j["steps"] = m.steps;
  j["step_compute_us"] = m.step_compute_us;
  j["step_compute_max_us"] = m.step_compute_max_us;
  j["dt_s"] = p.dt_s;
  j["start"] = point(file.scene.start);
  j["goal"] = point(file.scene.goal);
  j["vehicle"] = {{"length_m", p.vehicle.length_m},
                  {"width_m", p.vehicle.width_m},
                  {"footprint_radius_m", p.vehicle.footprint_radius_m},
                  {"max_speed_mps", p.vehicle.max_speed_mps},
                  {"max_accel_mps2", p.vehicle.max_accel_mps2},
                  {"max_turn_rate_degps", p.vehicle.max_turn_rate_radps * 57.29577951308232}};
  j["mode"] = p.mode == planning::LocalMode::kFusion ? "fusion" : "apf";
  j["apf_variant"] = p.apf.variant == planning::ApfVariant::kImproved ? "improved" : "traditional";
  j["algorithm"] = algorithm_name(p.search.algorithm);
  j["moving_obstacles"] = static_cast<int>(file.scene.moving_obstacles.size());
  j["scene"] = file.path;
  j["map"] = file.map;
  if (file.camera) {
    j["camera"] = {{"eye", file.camera->eye_m}, {"target", file.camera->target_m}, {"fov_deg", file.camera->fov_deg}};
  }
  return j;
}

terrain::Raster cost_raster(const terrain::CostGrid& grid) {
  terrain::Raster r{grid.geometry, grid.cost};
  for (float& v : r.values) {
    if (terrain::CostGrid::is_lethal(v)) {
      v = -1.0F;
    }
  }
  return r;  // NaN (unknown) is written as NODATA
}

terrain::Image run_figure(const SceneFile& file, const planning::SimulationResult& r) {
  const auto& grid = file.scene.grid;
  const auto& geo = grid.geometry;
  render::GridFigureStyle style;
  style.cell_px = std::clamp(900 / std::max({geo.width, geo.height, 1}), 1, 40);
  style.grid_lines = false;
  const int s = style.cell_px;
  render::GridFigureContent content;
  for (const auto& p : r.plan.path) {
    const terrain::Index c = geo.cell_at(p);
    if (geo.contains(c) && (content.path.empty() || (content.path.back() != c).any())) {
      content.path.push_back(c);
    }
  }
  for (const auto& p : r.plan.waypoints) {
    const terrain::Index c = geo.cell_at(p);
    if (geo.contains(c)) {
      content.pruned.push_back(c);  // the sub-goals, yellow
    }
  }
  const terrain::Index start = geo.cell_at(file.scene.start);
  const terrain::Index goal = geo.cell_at(file.scene.goal);
  content.start = &start;
  content.goal = &goal;
  const terrain::Image base = render::draw_grid_figure(grid, content, style);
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
      canvas.ring(c.x(), c.y(), file.params.fusion.mark_radius_m / geo.resolution_m * s, 2.0, {200, 0, 200});
    }
  }
  // Obstacle tracks (thin) and their final discs.
  const std::size_t n_obs = file.scene.moving_obstacles.size();
  if (n_obs > 0) {
    std::vector<std::vector<Position>> tracks(n_obs);
    for (std::size_t i = 0; i < r.obstacles.size(); ++i) {
      tracks[i % n_obs].push_back(r.obstacles[i].position);
    }
    for (std::size_t k = 0; k < n_obs; ++k) {
      polyline(tracks[k], std::max(1.0, s * 0.08), {60, 150, 80});
      if (!tracks[k].empty()) {
        const Position c = px(tracks[k].back());
        canvas.disc(c.x(), c.y(), file.scene.moving_obstacles[k].radius_m / geo.resolution_m * s, {20, 100, 40});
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
    canvas.disc(c.x(), c.y(), std::max(3.0, file.params.vehicle.footprint_radius_m / geo.resolution_m * s),
                {30, 70, 230});
  }
  return std::move(canvas.image());
}

int run_simulate(const SimulateOptions& o) {
  SceneFile file = value_or_exit(read_scene_file(o.scene));
  load_scene_map(file);
  planning::SimulationScene scene = file.scene;
  auto created = planning::Simulation::create(std::move(scene), file.params);
  if (!created) {
    throw CliError(kExitBadInput, file.path + ": " + created.error().message);
  }
  planning::Simulation sim = std::move(*created);
  const planning::SimulationResult r = sim.run();

  ensure_directory((fs::path(o.out) / "grid").string());
  const fs::path out(o.out);
  check_or_exit(write_file_atomically((out / "trajectory.csv").string(), trajectory_csv(r)));
  check_or_exit(write_file_atomically((out / "obstacles.csv").string(), obstacles_csv(r)));
  check_or_exit(write_file_atomically((out / "events.json").string(), events_json(r).dump(2) + "\n"));
  check_or_exit(write_file_atomically((out / "plan.json").string(), plan_json(r).dump(1) + "\n"));
  check_or_exit(write_file_atomically((out / "run.json").string(), run_json(file, r).dump(2) + "\n"));
  check_or_exit(terrain::write_esri_ascii((out / "grid" / "cost.asc").string(), cost_raster(file.scene.grid)));
  if (file.scene.layers.has("elevation")) {
    const terrain::Raster elev{file.scene.grid.geometry, file.scene.layers.layer("elevation")};
    check_or_exit(terrain::write_esri_ascii((out / "grid" / "elevation.asc").string(), elev));
  }
  if (!o.no_image) {
    check_or_exit(terrain::write_png((out / "run.png").string(), run_figure(file, r)));
  }
  if (!o.quiet) {
    const auto& m = r.metrics;
    std::printf("status                 %s (%s)\n", planning::to_string(m.status), m.reason.c_str());
    if (m.time_to_goal_s >= 0.0) {
      std::printf("time_to_goal           %.2f s\n", m.time_to_goal_s);
    }
    std::printf("path_length            %.2f m (3D %.2f m)\n", m.path_length_m, m.path_length_3d_m);
    std::printf("min_clearance_static   %.3f m (margin %.2f)\n", m.min_clearance_static_m,
                file.params.safety.static_margin_m);
    if (std::isfinite(m.min_clearance_moving_m)) {
      std::printf("min_clearance_moving   %.3f m (margin %.2f)\n", m.min_clearance_moving_m,
                  file.params.safety.moving_margin_m);
    }
    std::printf("replans                %d (local minima %d)\n", m.replans, m.local_minima);
    std::printf("margin_violations      %d\n", m.margin_violations);
    std::printf("step_compute           %.2f us mean, %.1f us max over %d steps\n", m.step_compute_us,
                m.step_compute_max_us, m.steps);
    std::printf("run directory          %s\n", o.out.c_str());
  }
  switch (r.metrics.status) {
    case planning::RunStatus::kReached:
      return kExitOk;
    case planning::RunStatus::kCollision:
      return kExitCheckFailed;
    default:
      return kExitNoPath;
  }
}

}  // namespace

void register_simulate(CLI::App& app, Runner& run) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* sub =
      app.add_subcommand("simulate", "Run the A*-APF fusion (or APF alone) on a scene file, in closed loop");
  sub->add_option("scene", o->scene, "Scene YAML (map, start, goal, vehicle, planner, apf, safety, moving_obstacles)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--out", o->out, "Run directory to write (created if needed)")->required();
  sub->add_flag("--quiet", o->quiet, "Print nothing on success");
  sub->add_flag("--no-image", o->no_image, "Do not write run.png");
  sub->callback([o, &run] { run = [o] { return run_simulate(*o); }; });
}

}  // namespace ridgeline::cli
