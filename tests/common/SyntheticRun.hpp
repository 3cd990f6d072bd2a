#pragma once
// A synthetic run directory in the format of `ridgeline simulate` (see docs/simulation.md, "The run
// directory"), for the renderer's tests and benchmark: seeded hills, a slope cost with lethal rock
// fields and an unknown patch, a planned S-curve with pruned waypoints and one replan, a trajectory
// that follows it, and moving obstacles that cross it.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ridgeline/grid/AtomicFile.hpp"
#include "ridgeline/grid/Random.hpp"
#include "ridgeline/raster/EsriAsciiGrid.hpp"

namespace ridgeline::testing {

//! A fixture file that cannot be written leaves nothing to test: stop with the reason.
inline void must(const Status& s) {
  if (!s) {
    std::fprintf(stderr, "synthetic run: %s\n", s.error().message.c_str());
    std::abort();
  }
}

struct SyntheticRunSpec {
  int cells{128};            //!< grid is cells x cells
  double resolution_m{1.0};  //!< [m/cell]
  int steps{300};            //!< trajectory rows
  int moving_obstacles{2};
  bool elevation{true};   //!< write grid/elevation.asc (else a flat 2D map)
  double relief_m{30.0};  //!< height range of the hills [m]
  Eigen::Vector2d origin_m{1000.0, 2000.0};
  std::uint64_t seed{7};
  bool replan{true};
};

//! What the writer put where, for tests that check pixels.
struct SyntheticRun {
  std::vector<Eigen::Vector2d> path;        //!< initial plan [m]
  std::vector<Eigen::Vector2d> waypoints;   //!< initial plan's pruned waypoints
  std::vector<Eigen::Vector3d> trajectory;  //!< x, y, heading per step
  double dt_s{0.1};
  double replan_t_s{0.0};
};

inline Eigen::Vector2d synthetic_curve(const SyntheticRunSpec& spec, double u) {
  const double size = spec.cells * spec.resolution_m;
  const double x = spec.origin_m.x() + size * (0.12 + 0.76 * u);
  const double y = spec.origin_m.y() + size * (0.5 + 0.28 * std::sin(2.0 * M_PI * u) * (1.0 - 0.3 * u));
  return {x, y};
}

inline SyntheticRun write_synthetic_run(const std::string& dir, const SyntheticRunSpec& spec = {}) {
  namespace fs = std::filesystem;
  fs::create_directories(dir + "/grid");
  SyntheticRun out;
  const int n = spec.cells;
  const double res = spec.resolution_m;
  grid::GridGeometry g;
  g.origin_m = spec.origin_m;
  g.resolution_m = res;
  g.width = n;
  g.height = n;

  // Elevation: seeded Gaussian hills over a gentle tilt.
  Random rng(spec.seed);
  struct Hill {
    double x, y, sigma, height;
  };
  std::vector<Hill> hills;
  for (int i = 0; i < 9; ++i) {
    hills.push_back({rng.uniform(0.0, n * res), rng.uniform(0.0, n * res), rng.uniform(0.08, 0.2) * n * res,
                     rng.uniform(0.3, 1.0) * spec.relief_m});
  }
  grid::Raster elevation{g, std::vector<float>(g.cell_count(), 0.0F)};
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const double px = (x + 0.5) * res;
      const double py = (y + 0.5) * res;
      double z = 0.05 * spec.relief_m * px / (n * res);
      for (const Hill& h : hills) {
        z += h.height * std::exp(-((px - h.x) * (px - h.x) + (py - h.y) * (py - h.y)) / (2.0 * h.sigma * h.sigma));
      }
      elevation.values[static_cast<std::size_t>(y) * n + x] = static_cast<float>(z);
    }
  }

  // The planned path: an S-curve sampled about every cell.
  const int path_points = static_cast<int>(1.2 * n);
  for (int i = 0; i <= path_points; ++i) {
    out.path.push_back(synthetic_curve(spec, static_cast<double>(i) / path_points));
  }
  for (int i = 0; i <= 8; ++i) {
    out.waypoints.push_back(out.path[static_cast<std::size_t>(i * path_points / 8)]);
  }
  const auto distance_to_path = [&](const Eigen::Vector2d& p) {
    double best = 1e300;
    for (const Eigen::Vector2d& q : out.path) {
      best = std::min(best, (p - q).norm());
    }
    return best;
  };

  // Cost: slope in [0, 1], rock fields lethal (-1), an unknown corner (NODATA).
  grid::Raster cost{g, std::vector<float>(g.cell_count(), 0.0F)};
  std::vector<Eigen::Vector2d> rocks;
  while (rocks.size() < 6) {
    const double fy = rng.uniform(0.1, 0.9);  // y drawn first: the order gcc evaluated the arguments in
    const double fx = rng.uniform(0.1, 0.9);
    const Eigen::Vector2d c = g.origin_m + Eigen::Vector2d(fx, fy) * n * res;
    if (distance_to_path(c) > 0.12 * n * res) {
      rocks.push_back(c);
    }
  }
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * n + x;
      const auto z = [&](int xx, int yy) {
        xx = std::clamp(xx, 0, n - 1);
        yy = std::clamp(yy, 0, n - 1);
        return static_cast<double>(elevation.values[static_cast<std::size_t>(yy) * n + xx]);
      };
      const double slope = std::atan(std::hypot(z(x + 1, y) - z(x - 1, y), z(x, y + 1) - z(x, y - 1)) / (2.0 * res));
      float c = static_cast<float>(std::min(1.0, slope / (30.0 * M_PI / 180.0)));
      const Eigen::Vector2d p = g.center(grid::Index(x, y));
      for (const Eigen::Vector2d& r : rocks) {
        if ((p - r).cwiseAbs().maxCoeff() < 0.04 * n * res) {
          c = -1.0F;
        }
      }
      if (x < n / 8 && y > n - n / 8) {
        c = std::numeric_limits<float>::quiet_NaN();
      }
      cost.values[i] = c;
    }
  }
  must(raster::write_esri_ascii_grid(dir + "/grid/cost.asc", cost));
  if (spec.elevation) {
    must(raster::write_esri_ascii_grid(dir + "/grid/elevation.asc", elevation));
  } else {
    std::filesystem::remove(dir + "/grid/elevation.asc");
  }

  // Trajectory: along the curve with a small weave; obstacles cross the path.
  out.dt_s = 0.1;
  std::ostringstream traj;
  traj.precision(10);
  traj << "t,x,y,z,heading,speed,subgoal,dist_static,dist_moving,mode\n";
  std::ostringstream obs;
  obs.precision(10);
  obs << "t,id,x,y,radius\n";
  const double size = n * res;
  for (int k = 0; k < spec.steps; ++k) {
    const double u = 0.98 * k / std::max(spec.steps - 1, 1);
    const double t = k * out.dt_s;
    const Eigen::Vector2d a = synthetic_curve(spec, u);
    const Eigen::Vector2d b = synthetic_curve(spec, std::min(u + 1e-3, 1.0));
    const Eigen::Vector2d d = (b - a).normalized();
    const Eigen::Vector2d p = a + Eigen::Vector2d(-d.y(), d.x()) * (0.01 * size * std::sin(12.0 * u));
    const double heading = std::atan2(d.y(), d.x());
    const int subgoal = std::min(8, 1 + static_cast<int>(u * 8.0));
    const char* mode = (k / 40) % 3 == 1 ? "avoiding" : "tracking";
    traj << t << ',' << p.x() << ',' << p.y() << ",0," << heading << ",1.2," << subgoal << ",3.0,2.0," << mode << "\n";
    out.trajectory.emplace_back(p.x(), p.y(), heading);
    for (int o = 0; o < spec.moving_obstacles; ++o) {
      const double phase = static_cast<double>(k) / spec.steps;
      const Eigen::Vector2d start = spec.origin_m + Eigen::Vector2d((0.3 + 0.35 * o) * size, 0.15 * size);
      const Eigen::Vector2d q = start + Eigen::Vector2d(0.05 * size * std::sin(3.0 * phase), 0.7 * size * phase);
      obs << t << ',' << o << ',' << q.x() << ',' << q.y() << ',' << 0.015 * size << "\n";
    }
  }
  must(write_file_atomically(dir + "/trajectory.csv", traj.str()));
  must(write_file_atomically(dir + "/obstacles.csv", obs.str()));

  nlohmann::json plan;
  const auto points = [](const std::vector<Eigen::Vector2d>& v) {
    nlohmann::json a = nlohmann::json::array();
    for (const Eigen::Vector2d& p : v) {
      a.push_back({p.x(), p.y()});
    }
    return a;
  };
  plan["path"] = points(out.path);
  plan["waypoints"] = points(out.waypoints);
  plan["replans"] = nlohmann::json::array();
  nlohmann::json events = nlohmann::json::array();
  if (spec.replan) {
    out.replan_t_s = 0.6 * spec.steps * out.dt_s;
    std::vector<Eigen::Vector2d> path2;
    std::vector<Eigen::Vector2d> wp2;
    for (std::size_t i = out.path.size() / 2; i < out.path.size(); ++i) {
      const double f = static_cast<double>(i - out.path.size() / 2) / (out.path.size() / 2);
      path2.push_back(out.path[i] + Eigen::Vector2d(0.0, 0.04 * size * std::sin(M_PI * f)));
    }
    for (std::size_t i = 0; i < path2.size(); i += path2.size() / 4) {
      wp2.push_back(path2[i]);
    }
    plan["replans"].push_back({{"t", out.replan_t_s}, {"path", points(path2)}, {"waypoints", points(wp2)}});
    events.push_back({{"t", out.replan_t_s}, {"type", "replan"}});
  }
  events.push_back({{"t", (spec.steps - 1) * out.dt_s}, {"type", "goal_reached"}});
  must(write_file_atomically(dir + "/plan.json", plan.dump()));
  must(write_file_atomically(dir + "/events.json", events.dump()));

  nlohmann::json run = {{"status", "reached"},
                        {"time_to_goal_s", (spec.steps - 1) * out.dt_s},
                        {"path_length_m", 1.3 * size},
                        {"path_length_3d_m", 1.35 * size},
                        {"min_clearance_static_m", 2.0},
                        {"min_clearance_moving_m", 1.0},
                        {"replans", spec.replan ? 1 : 0},
                        {"step_compute_us", 100.0},
                        {"dt_s", out.dt_s},
                        {"start", {out.trajectory.front().x(), out.trajectory.front().y()}},
                        {"goal", {out.path.back().x(), out.path.back().y()}},
                        {"vehicle",
                         {{"length_m", 0.035 * size},
                          {"width_m", 0.022 * size},
                          {"footprint_radius_m", 0.021 * size},
                          {"max_speed_mps", 1.5}}},
                        {"scene", "scene.yaml"}};
  must(write_file_atomically(dir + "/run.json", run.dump(2)));
  return out;
}

}  // namespace ridgeline::testing
