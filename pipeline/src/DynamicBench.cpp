// `ridgeline bench dynamic`: seeded random scenes with moving obstacles, every configuration on each.
#include "ridgeline/pipeline/DynamicBench.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <mutex>
#include <thread>

#include "ridgeline/grid/AtomicFile.hpp"
#include "ridgeline/grid/Random.hpp"
#include "ridgeline/grid/Units.hpp"
#include "ridgeline/planning/StaticField.hpp"
#include "ridgeline/terrain/OccupancyMap.hpp"

namespace ridgeline::pipeline {
namespace {

using planning::Position;
using planning::RunStatus;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kMaxDraws = 100;
constexpr int kObstacleAttempts = 100;

Error invalid(const std::string& message) { return Error{ErrorCode::kInvalidArgument, message}; }

// Marks lethal every cell whose centre `inside` accepts, within the box [lo, hi].
template <class Inside>
void paint(grid::CostGrid& grid, const Position& lo, const Position& hi, Inside inside) {
  const grid::GridGeometry& g = grid.geometry;
  const grid::Index a = g.cell_at(lo);
  const grid::Index b = g.cell_at(hi);
  for (int y = std::max(0, a.y()); y <= std::min(g.height - 1, b.y()); ++y) {
    for (int x = std::max(0, a.x()); x <= std::min(g.width - 1, b.x()); ++x) {
      if (inside(g.center(grid::Index(x, y)))) {
        grid.at(grid::Index(x, y)) = grid::CostGrid::kLethal;
      }
    }
  }
}

// A rock (a square of half-size 0.4-1.5 m) or a tree (a disc of radius 0.3-0.9 m) at `c`, unless
// it would come within `keep` of the start or the goal.
void place_rock(grid::CostGrid& grid, Random& rng, const Position& c, const Position& start, const Position& goal,
                double keep) {
  const bool tree = rng.uniform() < 0.5;
  const double r = tree ? rng.uniform(0.3, 0.9) : rng.uniform(0.4, 1.5);
  const double reach = tree ? r : r * std::sqrt(2.0);
  if ((c - start).norm() < reach + keep || (c - goal).norm() < reach + keep) {
    return;
  }
  const Position half(r, r);
  if (tree) {
    paint(grid, c - half, c + half, [&](const Position& p) { return (p - c).norm() <= r; });
  } else {
    paint(grid, c - half, c + half, [](const Position&) { return true; });
  }
}

// A gully: a lethal strip 0.5-1.0 m wide and 4-10 m long at a random angle in the map's middle.
void place_gully(grid::CostGrid& grid, Random& rng, const DynamicSceneParams& sp, const Position& start,
                 const Position& goal, double keep) {
  const Position c(rng.uniform(0.3, 0.7) * sp.width_m, rng.uniform(0.2, 0.8) * sp.height_m);
  const double angle = rng.uniform(0.0, kPi);
  const double half_length = 0.5 * rng.uniform(4.0, 10.0);
  const double half_width = 0.5 * rng.uniform(0.5, 1.0);
  const Position d(std::cos(angle), std::sin(angle));
  const Position a = c - half_length * d;
  auto distance = [&](const Position& p) {
    const double t = std::clamp((p - a).dot(d), 0.0, 2.0 * half_length);
    return (p - (a + t * d)).norm();
  };
  if (distance(start) < half_width + keep || distance(goal) < half_width + keep) {
    return;
  }
  const Position reach(half_length + half_width, half_length + half_width);
  paint(grid, c - reach, c + reach, [&](const Position& p) { return distance(p) <= half_width; });
}

// The point and unit tangent at arc length s along a polyline.
void along(const std::vector<Position>& path, double s, Position& point, Position& tangent) {
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Position seg = path[i] - path[i - 1];
    const double len = seg.norm();
    if (len > 0.0 && (s <= len || i + 1 == path.size())) {
      tangent = seg / len;
      point = path[i - 1] + std::min(s, len) * tangent;
      return;
    }
    s -= len;
  }
  point = path.back();
  tangent = Position(1.0, 0.0);
}

double path_length(const std::vector<Position>& path) {
  double length = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    length += (path[i] - path[i - 1]).norm();
  }
  return length;
}

// A moving obstacle crossing the route at arc length s, timed to meet a vehicle driving the route
// at about 85 % of its top speed there (within 4 s either way), or nullopt when its path would come
// too close to the start, the goal or a static obstacle.
std::optional<planning::MovingObstacle> crossing_obstacle(Random& rng, int id, const std::vector<Position>& route,
                                                          const planning::StaticField& field,
                                                          const DynamicSceneParams& sp,
                                                          const planning::SimulationParams& params,
                                                          const Position& start, const Position& goal) {
  const double length = path_length(route);
  const double s = rng.uniform(0.15, 0.85) * length;
  Position p;
  Position tangent;
  along(route, s, p, tangent);
  planning::MovingObstacle o;
  o.id = id;
  o.speed_mps = rng.uniform(sp.min_speed_mps, sp.max_speed_mps);
  o.radius_m = rng.uniform(0.3, 0.6);
  Position dir;
  if (rng.uniform() < 0.15) {
    dir = -tangent;  // longitudinal: coming down the route towards the vehicle
  } else {
    const double angle = rng.uniform(-40.0, 40.0) * kPi / 180.0 + (rng.uniform() < 0.5 ? 0.5 * kPi : -0.5 * kPi);
    dir = Position(tangent.x() * std::cos(angle) - tangent.y() * std::sin(angle),
                   tangent.x() * std::sin(angle) + tangent.y() * std::cos(angle));
  }
  const double meet_s = std::max(0.0, s / (0.85 * params.vehicle.max_speed_mps) + rng.uniform(-4.0, 4.0));
  const int model = rng.uniform_int(0, 2);
  if (model == 0) {
    o.model = planning::MotionModel::kConstantVelocity;
    o.from = p - dir * o.speed_mps * meet_s;
    o.to = o.from + dir;
  } else {
    o.model = model == 1 ? planning::MotionModel::kReciprocal : planning::MotionModel::kSinusoidal;
    const double half = rng.uniform(3.0, 7.0);
    o.from = p - half * dir;
    o.to = p + half * dir;
    o.amplitude_m = rng.uniform(0.5, 1.5);
    o.wavelength_m = rng.uniform(4.0, 10.0);
    if (o.model == planning::MotionModel::kSinusoidal) {
      // The drawn speed is the fastest the obstacle moves along its path, where it crosses its
      // line: speed_mps is its progress along that line, sqrt(1 + (A k)^2) times slower. (Until
      // 2026-12-25 speed_mps was the drawn speed, so a weaving obstacle moved at up to 2.6 times
      // it: 2.6 m/s, faster than the vehicle, against the paper's 0.5-1.0 m/s.)
      const double ak = o.amplitude_m * 2.0 * kPi / o.wavelength_m;
      o.speed_mps /= std::sqrt(1.0 + ak * ak);
    }
    const double period = 4.0 * half / o.speed_mps;
    o.phase_s = std::fmod(std::fmod(half / o.speed_mps - meet_s, period) + period, period);
  }
  const double keep = o.radius_m + params.vehicle.footprint_radius_m + params.safety.moving_margin_m + 0.5;
  const double horizon = std::min(params.max_time_s, 200.0);
  for (double t = 0.0; t <= horizon; t += 0.25) {
    const Position q = o.position(t);
    if (q.x() < -2.0 || q.y() < -2.0 || q.x() > sp.width_m + 2.0 || q.y() > sp.height_m + 2.0) {
      if (o.model == planning::MotionModel::kConstantVelocity && t > meet_s) {
        break;  // gone for good
      }
      continue;
    }
    if ((q - start).norm() < keep || (q - goal).norm() < keep || field.clearance_m(q) < o.radius_m + 0.3) {
      return std::nullopt;
    }
  }
  return o;
}

Status validate(const DynamicSceneParams& sp) {
  if (!(sp.cell_m >= 0.05 && sp.cell_m <= 10.0)) {
    return invalid("cell_m must be in [0.05, 10] m");
  }
  if (!(sp.width_m >= 10.0 && sp.height_m >= 10.0 && sp.width_m / sp.cell_m * sp.height_m / sp.cell_m <= 4e6)) {
    return invalid("the map must be at least 10 x 10 m and at most 4 million cells");
  }
  if (sp.min_obstacles < 0 || sp.max_obstacles < sp.min_obstacles || sp.max_obstacles > 100) {
    return invalid("obstacles: need 0 <= min <= max <= 100");
  }
  if (!(sp.min_speed_mps > 0.0 && sp.max_speed_mps >= sp.min_speed_mps && sp.max_speed_mps <= 10.0)) {
    return invalid("obstacle speeds: need 0 < min <= max <= 10 m/s");
  }
  if (sp.rocks < 0 || sp.near_route < 0 || sp.rocks + sp.near_route > 1000 || !(sp.gully_probability >= 0.0) ||
      sp.gully_probability > 1.0) {
    return invalid("rocks and near_route must be in [0, 1000] together, gully_probability in [0, 1]");
  }
  return {};
}

const char* outcome_word(const SceneOutcome& o) {
  if (o.stuck) {
    return "stuck";
  }
  return planning::to_string(o.status);
}

}  // namespace

SceneOutcome run_dynamic_scene(const DynamicScene& scene, const BenchConfiguration& config) {
  SceneOutcome out;
  out.seed = scene.seed;
  planning::SimulationParams params = config.params;
  params.sensing.seed = scene.sensing_seed;
  auto sim = planning::Simulation::create(scene.scene, params);
  if (!sim) {
    out.status = RunStatus::kUnreachable;
    out.reason = sim.error().message;
    out.time_ratio = kNaN;
    return out;
  }
  const planning::SimulationResult r = sim->run();
  const planning::RunMetrics& m = r.metrics;
  out.status = m.status;
  out.reason = m.reason;
  out.stuck = m.status == RunStatus::kUnreachable && m.reason.find("local minimum") != std::string::npos;
  out.time_to_goal_s = m.time_to_goal_s;
  const double full_speed_s = scene.route_length_m / config.params.vehicle.max_speed_mps;
  out.time_ratio = m.status == RunStatus::kReached && full_speed_s > 0.0 ? m.time_to_goal_s / full_speed_s : kNaN;
  out.min_clearance_static_m = m.min_clearance_static_m;
  out.min_clearance_moving_m = m.min_clearance_moving_m;
  out.margin_violations = m.margin_violations;
  out.unforeseen_violations = planning::uses_safety_filter(params) ? m.unforeseen_violations : -1;
  out.replans = m.replans;
  out.steps = m.steps;
  out.step_compute_us = m.step_compute_us;
  out.step_compute_max_us = m.step_compute_max_us;
  return out;
}

namespace {

// JSON has no infinity: a clearance to no moving obstacle at all is written as null.
nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

std::string fixed(double v, int decimals) {
  if (!std::isfinite(v)) {
    return std::isnan(v) ? "-" : (v > 0 ? "inf" : "-inf");
  }
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, v);
  return text;
}

std::string percent(int count, int total) { return fixed(total > 0 ? 100.0 * count / total : 0.0, 1) + " %"; }

// The shortest text that reads back as the same double, so that a scene file gives back the very scene.
std::string exact(double v) {
  char text[64];
  const auto end = std::to_chars(text, text + sizeof text, v).ptr;
  return std::string(text, end);
}

std::string xy(const Position& p) { return "[" + exact(p.x()) + ", " + exact(p.y()) + "]"; }

// A scene's sensor noise seed: a hash of the scene's seed (salted, so that the noise is not the
// sequence the scene was drawn from) mixed with the base sensing seed; below 2^63, as a scene
// file's sensing.seed must be.
std::uint64_t sensing_seed_of(std::uint64_t scene_seed, std::uint64_t base_seed) {
  constexpr std::uint64_t kSalt = 0xD1B54A32D192ED03ULL;
  return Random(Random(scene_seed ^ kSalt).next() + base_seed).next() >> 1;
}

}  // namespace

Expected<DynamicScene> generate_dynamic_scene(std::uint64_t seed, const DynamicSceneParams& sp,
                                              const planning::SimulationParams& params) {
  if (Status s = validate(sp); !s) {
    return s.error();
  }
  if (Status s = planning::validate(params); !s) {
    return s.error();
  }
  Random rng(seed);
  grid::GridGeometry geometry;
  geometry.resolution_m = sp.cell_m;
  geometry.width = static_cast<int>(std::lround(sp.width_m / sp.cell_m));
  geometry.height = static_cast<int>(std::lround(sp.height_m / sp.cell_m));
  const double need = params.vehicle.footprint_radius_m + params.safety.static_margin_m + 0.25;
  for (int draw = 0; draw < kMaxDraws; ++draw) {
    DynamicScene out;
    out.seed = seed;
    out.sensing_seed = sensing_seed_of(seed, params.sensing.seed);
    planning::SimulationScene& s = out.scene;
    s.grid = grid::CostGrid(geometry);
    s.start = Position(2.5, rng.uniform(3.0, sp.height_m - 3.0));
    s.goal = Position(sp.width_m - 2.5, rng.uniform(3.0, sp.height_m - 3.0));
    for (int k = 0; k < sp.rocks; ++k) {
      const Position c(rng.uniform(4.0, sp.width_m - 4.0), rng.uniform(0.0, sp.height_m));
      place_rock(s.grid, rng, c, s.start, s.goal, need + 0.5);
    }
    const Position line = s.goal - s.start;
    const Position normal = Position(-line.y(), line.x()).normalized();
    for (int k = 0; k < sp.near_route; ++k) {
      const double side = rng.uniform() < 0.5 ? -1.0 : 1.0;
      const Position c = s.start + rng.uniform(0.2, 0.8) * line + side * rng.uniform(1.5, 3.5) * normal;
      place_rock(s.grid, rng, c, s.start, s.goal, need + 0.5);
    }
    if (rng.uniform() < sp.gully_probability) {
      place_gully(s.grid, rng, sp, s.start, s.goal, need + 0.5);
    }
    const planning::StaticField field(s.grid);
    if (field.clearance_m(s.start) < need || field.clearance_m(s.goal) < need) {
      continue;
    }
    auto sim = planning::Simulation::create(s, params);
    if (!sim || sim->finished() || sim->result().plan.path.size() < 2) {
      continue;  // no route with the planner's inflation: draw again
    }
    const std::vector<Position> route = sim->result().plan.path;
    out.route_length_m = path_length(route);
    const int n = rng.uniform_int(sp.min_obstacles, sp.max_obstacles);
    for (int k = 0; k < n; ++k) {
      for (int attempt = 0; attempt < kObstacleAttempts; ++attempt) {
        auto o = crossing_obstacle(rng, k + 1, route, field, sp, params, s.start, s.goal);
        if (o) {
          s.moving_obstacles.push_back(*o);
          break;
        }
      }
    }
    return out;
  }
  return Error{ErrorCode::kInvalidArgument, "seed " + std::to_string(seed) + ": no well-posed scene in " +
                                                std::to_string(kMaxDraws) + " draws (too many rocks for the map?)"};
}

std::vector<BenchConfiguration> dynamic_bench_configurations(const planning::SimulationParams& base) {
  std::vector<BenchConfiguration> out;
  out.push_back({"default",
                 "A*-APF fusion, improved APF, obstacles measured within 15 m at 10 Hz with 5 cm noise, velocities "
                 "from a constant-velocity Kalman filter, the safety filter predicting from the tracks",
                 base});
  BenchConfiguration model{"model-prediction",
                           "the default, the obstacles known exactly and predicted by their motion models (an oracle)",
                           base};
  model.params.sensing.observed = false;
  model.params.safety.predict_with_model = true;
  out.push_back(model);
  BenchConfiguration velocity{"velocity-prediction",
                              "the default, the obstacles' true velocity extrapolated instead of the tracks'", base};
  velocity.params.sensing.observed = false;
  velocity.params.safety.predict_with_model = false;
  out.push_back(velocity);
  BenchConfiguration traditional{"traditional-apf", "the fusion with Khatib's repulsion (no |rho|^n factor)", base};
  traditional.params.apf.variant = planning::ApfVariant::kTraditional;
  out.push_back(traditional);
  out.push_back({"paper", "the paper's equations as printed (apf.profile: paper): no safety filter",
                 planning::paper_profile(base)});
  BenchConfiguration dwa{"dwa", "the A* sub-goals followed by the dynamic window approach (Fox et al. 1997)", base};
  dwa.params.mode = planning::LocalMode::kDwa;
  out.push_back(dwa);
  BenchConfiguration apf_only{"apf-only", "the improved APF attracted by the goal alone: no global plan", base};
  apf_only.params.mode = planning::LocalMode::kApfOnly;
  out.push_back(apf_only);
  return out;
}

ConfigurationSummary summarize(const std::vector<SceneOutcome>& outcomes) {
  ConfigurationSummary s;
  s.min_clearance_static_m = std::numeric_limits<double>::infinity();
  s.min_clearance_moving_m = std::numeric_limits<double>::infinity();
  std::vector<double> ratios;
  double compute_sum = 0.0;
  long long steps = 0;
  for (const SceneOutcome& o : outcomes) {
    ++s.scenes;
    s.reached += o.status == RunStatus::kReached;
    s.stuck += o.stuck;
    s.collisions += o.status == RunStatus::kCollision;
    s.timeouts += o.status == RunStatus::kTimeout;
    s.unreachable += o.status == RunStatus::kUnreachable && !o.stuck;
    s.runs_with_violations += o.margin_violations > 0;
    if (o.unforeseen_violations < 0) {
      s.runs_with_unforeseen_violations = -1;
    } else if (s.runs_with_unforeseen_violations >= 0) {
      s.runs_with_unforeseen_violations += o.unforeseen_violations > 0;
    }
    if (std::isfinite(o.time_ratio)) {
      ratios.push_back(o.time_ratio);
    }
    if (o.steps > 0) {
      s.min_clearance_static_m = std::min(s.min_clearance_static_m, o.min_clearance_static_m);
      s.min_clearance_moving_m = std::min(s.min_clearance_moving_m, o.min_clearance_moving_m);
    }
    compute_sum += o.step_compute_us * o.steps;
    steps += o.steps;
    s.step_compute_max_us = std::max(s.step_compute_max_us, o.step_compute_max_us);
  }
  s.step_compute_mean_us = steps > 0 ? compute_sum / static_cast<double>(steps) : 0.0;
  if (ratios.empty()) {
    s.time_ratio_mean = kNaN;
    s.time_ratio_median = kNaN;
  } else {
    double sum = 0.0;
    for (double r : ratios) {
      sum += r;
    }
    s.time_ratio_mean = sum / static_cast<double>(ratios.size());
    std::sort(ratios.begin(), ratios.end());
    const std::size_t m = ratios.size() / 2;
    s.time_ratio_median = ratios.size() % 2 == 1 ? ratios[m] : 0.5 * (ratios[m - 1] + ratios[m]);
  }
  return s;
}

Expected<DynamicBenchResult> run_dynamic_bench(DynamicBenchOptions options) {
  if (options.scenes < 1 || options.scenes > 1000000) {
    return invalid("scenes must be in [1, 1000000]");
  }
  if (options.jobs < 1 || options.jobs > 256) {
    return invalid("jobs must be in [1, 256]");
  }
  if (Status s = validate(options.scene); !s) {
    return s.error();
  }
  DynamicBenchResult result;
  result.configurations =
      options.configurations.empty() ? dynamic_bench_configurations(options.base) : options.configurations;
  for (const BenchConfiguration& c : result.configurations) {
    if (Status s = planning::validate(c.params); !s) {
      return Error{s.error().code, "configuration " + c.name + ": " + s.error().message};
    }
  }
  const auto n = static_cast<std::size_t>(options.scenes);
  std::vector<std::optional<DynamicScene>> scenes(n);
  std::vector<std::vector<SceneOutcome>> per_scene(n);
  std::vector<std::optional<Error>> errors(n);
  std::atomic<std::size_t> next{0};
  std::mutex progress_mutex;
  int done = 0;
  auto worker = [&] {
    while (true) {
      if (options.cancel != nullptr && options.cancel->load()) {
        return;
      }
      const std::size_t i = next.fetch_add(1);
      if (i >= n) {
        return;
      }
      Expected<DynamicScene> scene = generate_dynamic_scene(options.seed + i, options.scene, options.base);
      if (!scene) {
        errors[i] = scene.error();
        continue;
      }
      for (const BenchConfiguration& c : result.configurations) {
        per_scene[i].push_back(run_dynamic_scene(*scene, c));
      }
      scenes[i] = std::move(*scene);
      if (options.progress) {
        const std::lock_guard<std::mutex> lock(progress_mutex);
        options.progress(++done, options.scenes);
      }
    }
  };
  const int threads = std::min(options.jobs, options.scenes);
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) {
    pool.emplace_back(worker);
  }
  worker();
  for (std::thread& t : pool) {
    t.join();
  }
  for (const auto& e : errors) {
    if (e) {
      return *e;
    }
  }
  result.outcomes.assign(result.configurations.size(), {});
  for (std::size_t i = 0; i < n; ++i) {
    if (!scenes[i]) {
      result.cancelled = true;  // not reached before the cancel
      continue;
    }
    for (std::size_t c = 0; c < result.configurations.size(); ++c) {
      result.outcomes[c].push_back(per_scene[i][c]);
    }
    result.scenes.push_back(std::move(*scenes[i]));
  }
  for (const auto& outcomes : result.outcomes) {
    result.summaries.push_back(summarize(outcomes));
  }
  result.options = std::move(options);
  result.options.progress = nullptr;
  result.options.cancel = nullptr;
  return result;
}

std::string dynamic_bench_markdown(const DynamicBenchResult& r) {
  const DynamicBenchOptions& o = r.options;
  const DynamicSceneParams& sp = o.scene;
  std::string md = "Random dynamic scenes: " + std::to_string(r.scenes.size()) + " scenes, seeds " +
                   std::to_string(o.seed) + "-" + std::to_string(o.seed + r.scenes.size() - 1) + "; " +
                   fixed(sp.width_m, 0) + " x " + fixed(sp.height_m, 0) + " m maps, " +
                   std::to_string(sp.min_obstacles) + "-" + std::to_string(sp.max_obstacles) + " moving obstacles at " +
                   fixed(sp.min_speed_mps, 1) + "-" + fixed(sp.max_speed_mps, 1) + " m/s crossing the route; margins " +
                   fixed(o.base.safety.static_margin_m, 2) + " m static, " + fixed(o.base.safety.moving_margin_m, 2) +
                   " m moving.\n\n";
  md +=
      "| configuration | reached | stuck | collision | timeout | unreachable | margin broken | of which unforeseen | "
      "time / A* at full speed (mean, median) | min clearance static, moving [m] | compute per step mean, max [us] "
      "|\n"
      "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (std::size_t c = 0; c < r.configurations.size(); ++c) {
    const ConfigurationSummary& s = r.summaries[c];
    md += "| " + r.configurations[c].name + " | " + percent(s.reached, s.scenes) + " | " + percent(s.stuck, s.scenes) +
          " | " + percent(s.collisions, s.scenes) + " | " + percent(s.timeouts, s.scenes) + " | " +
          percent(s.unreachable, s.scenes) + " | " + percent(s.runs_with_violations, s.scenes) + " | " +
          (s.runs_with_unforeseen_violations >= 0 ? percent(s.runs_with_unforeseen_violations, s.scenes) : "-") +
          " | " + fixed(s.time_ratio_mean, 2) + ", " + fixed(s.time_ratio_median, 2) + " | " +
          fixed(s.min_clearance_static_m, 3) + ", " + fixed(s.min_clearance_moving_m, 3) + " | " +
          fixed(s.step_compute_mean_us, 1) + ", " + fixed(s.step_compute_max_us, 0) + " |\n";
  }
  if (r.cancelled) {
    md += "\nInterrupted: the table holds the scenes finished before the interrupt.\n";
  }
  return md;
}

std::string dynamic_bench_json(const DynamicBenchResult& r) {
  const DynamicSceneParams& sp = r.options.scene;
  nlohmann::ordered_json j;
  j["scenes"] = r.scenes.size();
  j["seed"] = r.options.seed;
  j["cancelled"] = r.cancelled;
  j["scene_params"] = {{"width_m", sp.width_m},
                       {"height_m", sp.height_m},
                       {"cell_m", sp.cell_m},
                       {"rocks", sp.rocks},
                       {"near_route", sp.near_route},
                       {"gully_probability", sp.gully_probability},
                       {"min_obstacles", sp.min_obstacles},
                       {"max_obstacles", sp.max_obstacles},
                       {"min_speed_mps", sp.min_speed_mps},
                       {"max_speed_mps", sp.max_speed_mps}};
  nlohmann::ordered_json configs = nlohmann::ordered_json::array();
  for (std::size_t c = 0; c < r.configurations.size(); ++c) {
    const ConfigurationSummary& s = r.summaries[c];
    nlohmann::ordered_json cj;
    cj["name"] = r.configurations[c].name;
    cj["description"] = r.configurations[c].description;
    cj["summary"] = {{"scenes", s.scenes},
                     {"reached", s.reached},
                     {"stuck", s.stuck},
                     {"collisions", s.collisions},
                     {"timeouts", s.timeouts},
                     {"unreachable", s.unreachable},
                     {"runs_with_margin_violations", s.runs_with_violations},
                     {"runs_with_unforeseen_violations", s.runs_with_unforeseen_violations >= 0
                                                             ? nlohmann::json(s.runs_with_unforeseen_violations)
                                                             : nlohmann::json(nullptr)},
                     {"time_ratio_mean", number(s.time_ratio_mean)},
                     {"time_ratio_median", number(s.time_ratio_median)},
                     {"min_clearance_static_m", number(s.min_clearance_static_m)},
                     {"min_clearance_moving_m", number(s.min_clearance_moving_m)},
                     {"step_compute_mean_us", s.step_compute_mean_us},
                     {"step_compute_max_us", s.step_compute_max_us}};
    nlohmann::ordered_json runs = nlohmann::ordered_json::array();
    for (const SceneOutcome& o : r.outcomes[c]) {
      runs.push_back({{"seed", o.seed},
                      {"outcome", outcome_word(o)},
                      {"reason", o.reason},
                      {"time_to_goal_s", o.time_to_goal_s >= 0.0 ? number(o.time_to_goal_s) : nullptr},
                      {"time_ratio", number(o.time_ratio)},
                      {"min_clearance_static_m", number(o.min_clearance_static_m)},
                      {"min_clearance_moving_m", number(o.min_clearance_moving_m)},
                      {"margin_violations", o.margin_violations},
                      {"unforeseen_violations", o.unforeseen_violations >= 0 ? nlohmann::json(o.unforeseen_violations)
                                                                             : nlohmann::json(nullptr)},
                      {"replans", o.replans},
                      {"steps", o.steps},
                      {"step_compute_us", o.step_compute_us},
                      {"step_compute_max_us", o.step_compute_max_us}});
    }
    cj["runs"] = std::move(runs);
    configs.push_back(std::move(cj));
  }
  j["configurations"] = std::move(configs);
  return j.dump(1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

std::string dynamic_bench_svg(const DynamicBenchResult& r) {
  struct Part {
    const char* label;
    const char* colour;
    int ConfigurationSummary::*count;
  };
  const Part parts[] = {{"reached", "#2e7d32", &ConfigurationSummary::reached},
                        {"stuck", "#f9a825", &ConfigurationSummary::stuck},
                        {"timeout", "#9e9e9e", &ConfigurationSummary::timeouts},
                        {"unreachable", "#6a1b9a", &ConfigurationSummary::unreachable},
                        {"collision", "#c62828", &ConfigurationSummary::collisions}};
  const int left = 170;
  const int bar_w = 480;
  const int row_h = 34;
  const int top = 50;
  const int height = top + row_h * static_cast<int>(r.configurations.size()) + 50;
  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"800\" height=\"" + std::to_string(height) +
                    "\" font-family=\"sans-serif\" font-size=\"13\">\n<rect width=\"800\" height=\"" +
                    std::to_string(height) + "\" fill=\"white\"/>\n<text x=\"10\" y=\"22\" font-size=\"15\">" +
                    std::to_string(r.scenes.size()) + " random dynamic scenes (seed " + std::to_string(r.options.seed) +
                    "): outcome per configuration</text>\n";
  for (std::size_t c = 0; c < r.configurations.size(); ++c) {
    const ConfigurationSummary& s = r.summaries[c];
    const int y = top + row_h * static_cast<int>(c);
    svg += "<text x=\"10\" y=\"" + std::to_string(y + 17) + "\">" + r.configurations[c].name + "</text>\n";
    double x = left;
    for (const Part& p : parts) {
      const double w = s.scenes > 0 ? bar_w * static_cast<double>(s.*(p.count)) / s.scenes : 0.0;
      if (w > 0.0) {
        svg += "<rect x=\"" + fixed(x, 1) + "\" y=\"" + std::to_string(y) + "\" width=\"" + fixed(w, 1) +
               "\" height=\"24\" fill=\"" + p.colour + "\"><title>" + p.label + " " + percent(s.*(p.count), s.scenes) +
               "</title></rect>\n";
      }
      x += w;
    }
    svg += "<text x=\"" + std::to_string(left + bar_w + 8) + "\" y=\"" + std::to_string(y + 17) + "\">" +
           percent(s.reached, s.scenes) + " reached, " + percent(s.runs_with_violations, s.scenes) +
           " margin broken</text>\n";
  }
  double x = left;
  const int legend_y = height - 28;
  for (const Part& p : parts) {
    svg += "<rect x=\"" + fixed(x, 0) + "\" y=\"" + std::to_string(legend_y) + "\" width=\"12\" height=\"12\" fill=\"" +
           p.colour + "\"/><text x=\"" + fixed(x + 16, 0) + "\" y=\"" + std::to_string(legend_y + 11) + "\">" +
           p.label + "</text>\n";
    x += 95;
  }
  svg += "</svg>\n";
  return svg;
}

Status write_dynamic_scene(const DynamicScene& scene, const planning::SimulationParams& params, const std::string& dir,
                           const std::string& comment) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    return Error{ErrorCode::kIo, dir + ": cannot create the directory: " + ec.message()};
  }
  if (Status s = terrain::write_map_server(dir + "/map.yaml", scene.scene.grid); !s) {
    return s;
  }
  const planning::SimulationScene& s = scene.scene;
  std::string y;
  for (std::size_t b = 0, e = 0; b < comment.size(); b = e + 1) {
    e = comment.find('\n', b);
    e = e == std::string::npos ? comment.size() : e;
    y += "# " + comment.substr(b, e - b) + "\n";
  }
  y += "map: map.yaml\nstart: " + xy(s.start) + "\ngoal: " + xy(s.goal) + "\n";
  y += std::string("mode: ") + planning::to_string(params.mode) + "\n";
  y += "planner:\n  max_replans: " + std::to_string(params.fusion.max_replans) + "\n";
  y += "dt_s: " + exact(params.dt_s) + "\nmax_time_s: " + exact(params.max_time_s) + "\n";
  y += std::string("apf:\n  profile: ") + planning::to_string(params.profile) +
       "\n  variant: " + planning::to_string(params.apf.variant) + "\n";
  y += "safety:\n  static_margin_m: " + exact(params.safety.static_margin_m) +
       "\n  moving_margin_m: " + exact(params.safety.moving_margin_m) +
       "\n  filter_buffer_m: " + exact(params.safety.filter_buffer_m) +
       "\n  filter_comfort_m: " + exact(params.safety.filter_comfort_m) +
       "\n  predict_with_model: " + (params.safety.predict_with_model ? "true" : "false") +
       "\n  predict_turn_back: " + (params.safety.predict_turn_back ? "true" : "false") +
       "\n  turn_back_margin_m: " + exact(params.safety.turn_back_margin_m) +
       "\n  predict_turn_rate: " + (params.safety.predict_turn_rate ? "true" : "false") +
       "\n  prediction_sigmas: " + exact(params.safety.prediction_sigmas) +
       "\n  predict_weave: " + (params.safety.predict_weave ? "true" : "false") +
       "\n  weave_margin_m: " + exact(params.safety.weave_margin_m) +
       "\n  predict_turn_points: " + (params.safety.predict_turn_points ? "true" : "false") +
       "\n  predict_patrol: " + (params.safety.predict_patrol ? "true" : "false") +
       "\n  predict_weave_path: " + (params.safety.predict_weave_path ? "true" : "false") + "\n";
  const planning::SensingParams& se = params.sensing;
  y += std::string("sensing:\n  observed: ") + (se.observed ? "true" : "false") + "\n  range_m: " + exact(se.range_m) +
       "\n  rate_hz: " + exact(se.rate_hz) + "\n  position_noise_m: " + exact(se.position_noise_m) +
       "\n  accel_noise_mps2: " + exact(se.accel_noise_mps2) + "\n  track_timeout_s: " + exact(se.track_timeout_s) +
       "\n  seed: " + std::to_string(scene.sensing_seed) + "\n";
  if (!s.moving_obstacles.empty()) {
    y += "moving_obstacles:\n";
    for (const planning::MovingObstacle& o : s.moving_obstacles) {
      y += "  - {id: " + std::to_string(o.id) + ", model: " + planning::to_string(o.model) + ", from: " + xy(o.from) +
           ", to: " + xy(o.to) + ", speed_mps: " + exact(o.speed_mps) + ", radius_m: " + exact(o.radius_m) +
           ", amplitude_m: " + exact(o.amplitude_m) + ", wavelength_m: " + exact(o.wavelength_m) +
           ", phase_s: " + exact(o.phase_s) + "}\n";
    }
  }
  return write_file_atomically(dir + "/scene.yaml", y);
}

}  // namespace ridgeline::pipeline
