// Benchmark of the local planner's step: wall time of Simulation::step() (APF forces, threat
// detection, safety filter, vehicle model and recording) with 0 to 100 moving obstacles on a
// 60 m x 60 m map, against the obstacle-free run as its peer. Targets (issue 14): a mean planning
// compute per step under 20 us with 10 moving obstacles and under 50 us with 50, observed. Prints a table; exits 0
// (timings are machine-dependent, never asserted).
// `--observed-only`: the peer and the observed row with 50 obstacles alone (for profiling).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "ridgeline/grid/Random.hpp"
#include "ridgeline/planning/Simulation.hpp"

namespace rp = ridgeline::planning;
namespace rg = ridgeline::grid;
using rp::Position;

namespace {

rp::SimulationScene scene_with(int obstacles, std::uint64_t seed) {
  ridgeline::Random rng(seed);
  rg::GridGeometry g;
  g.resolution_m = 0.5;
  g.width = 120;
  g.height = 120;
  rp::SimulationScene s;
  s.grid = rg::CostGrid(g);
  // A dozen blocks away from the start and goal.
  for (int k = 0; k < 12; ++k) {
    const int cx = rng.uniform_int(20, 100);
    const int cy = rng.uniform_int(5, 115);
    const int hw = rng.uniform_int(1, 4);
    const int hh = rng.uniform_int(1, 6);
    for (int y = std::max(0, cy - hh); y < std::min(g.height, cy + hh); ++y) {
      for (int x = std::max(0, cx - hw); x < std::min(g.width, cx + hw); ++x) {
        s.grid.at(rg::Index(x, y)) = rg::CostGrid::kLethal;
      }
    }
  }
  s.start = Position(3.0, 30.0);
  s.goal = Position(57.0, 30.0);
  for (int k = 0; k < obstacles; ++k) {
    rp::MovingObstacle o;
    o.id = k;
    const int m = k % 4;
    o.model = m == 0 ? rp::MotionModel::kConstantVelocity
                     : (m == 3 ? rp::MotionModel::kSinusoidal : rp::MotionModel::kReciprocal);
    const double o_from_second = rng.uniform(2.0, 58.0);  // drawn first, as gcc evaluated the arguments
    const double o_from_first = rng.uniform(10.0, 55.0);
    o.from = Position(o_from_first, o_from_second);
    const double o_to_second = rng.uniform(2.0, 58.0);  // drawn first, as gcc evaluated the arguments
    const double o_to_first = rng.uniform(10.0, 55.0);
    o.to = Position(o_to_first, o_to_second);
    if ((o.to - o.from).norm() < 3.0) {
      o.to = o.from + Position(3.0, 1.0);
    }
    o.speed_mps = rng.uniform(0.5, 1.0);
    o.radius_m = rng.uniform(0.3, 0.6);
    o.phase_s = rng.uniform(0.0, 30.0);
    s.moving_obstacles.push_back(o);
  }
  return s;
}

struct Row {
  std::string name;
  int obstacles{0};
  std::size_t steps{0};
  double mean_us{0};
  double median_us{0};
  double p95_us{0};
  double internal_us{0};
  int reached{0};
  int collisions{0};
  int runs{0};
};

Row measure(const std::string& name, int obstacles, const rp::SimulationParams& params, int runs) {
  Row row;
  row.name = name;
  row.obstacles = obstacles;
  std::vector<double> times;
  double internal = 0.0;
  for (int r = 0; r < runs; ++r) {
    auto sim = rp::Simulation::create(scene_with(obstacles, 100 + static_cast<std::uint64_t>(r)), params);
    if (!sim) {
      std::fprintf(stderr, "scene: %s\n", sim.error().message.c_str());
      continue;
    }
    for (;;) {
      const auto t0 = std::chrono::steady_clock::now();
      const bool more = sim->step();
      const auto t1 = std::chrono::steady_clock::now();
      if (!more) {
        break;
      }
      times.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    }
    const auto& m = sim->result().metrics;
    internal += m.step_compute_us;
    row.reached += m.status == rp::RunStatus::kReached;
    row.collisions += m.status == rp::RunStatus::kCollision;
    ++row.runs;
  }
  row.steps = times.size();
  if (!times.empty()) {
    double sum = 0.0;
    for (double t : times) {
      sum += t;
    }
    row.mean_us = sum / static_cast<double>(times.size());
    std::sort(times.begin(), times.end());
    row.median_us = times[times.size() / 2];
    row.p95_us = times[times.size() * 95 / 100];
  }
  row.internal_us = internal / std::max(row.runs, 1);
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  const bool observed_only = argc > 1 && std::strcmp(argv[1], "--observed-only") == 0;
  if (argc > 1 && !observed_only) {
    std::fprintf(stderr, "usage: %s [--observed-only]\n", argv[0]);
    return 2;
  }
  const int runs = 6;
  // The rows' reference: obstacles known exactly and predicted by their motion models (the oracle
  // configuration; observed obstacles, the default, are the rows below that say so).
  rp::SimulationParams base;
  base.max_time_s = 120.0;
  base.sensing.observed = false;
  base.safety.predict_with_model = true;
  rp::SimulationParams traditional = base;
  traditional.apf.variant = rp::ApfVariant::kTraditional;
  rp::SimulationParams no_filter = base;
  no_filter.safety.safety_filter = false;
  rp::SimulationParams cv_prediction = base;
  cv_prediction.safety.predict_with_model = false;
  rp::SimulationParams observed = cv_prediction;
  observed.sensing.observed = true;
  observed.sensing.range_m = 1000.0;  // every obstacle tracked: the most work

  std::vector<Row> rows;
  if (observed_only) {
    rows.push_back(measure("fusion, model prediction", 0, base, runs));
    rows.push_back(measure("fusion, observed (default)", 50, observed, runs));
  }
  for (const int n : {0, 10, 50, 100}) {
    if (observed_only) {
      break;
    }
    rows.push_back(measure("fusion, model prediction", n, base, runs));
  }
  if (!observed_only) {
    rows.push_back(measure("fusion, traditional APF", 50, traditional, runs));
    rows.push_back(measure("fusion, no safety filter", 50, no_filter, runs));
    rows.push_back(measure("fusion, constant-velocity prediction", 50, cv_prediction, runs));
    rp::SimulationParams observed_no_weave = observed;
    observed_no_weave.safety.predict_weave = false;
    rows.push_back(measure("fusion, observed, no weave prediction", 50, observed_no_weave, runs));
    rows.push_back(measure("fusion, observed (default)", 10, observed, runs));
    rows.push_back(measure("fusion, observed (default)", 50, observed, runs));
  }

  const double peer = rows.front().median_us;
  std::printf(
      "Local planner step cost: Simulation::step() wall time, 60 m x 60 m map (0.5 m cells), dt 0.1 s, %d runs "
      "each\n\n",
      runs);
  std::printf("%-38s %9s %7s %9s %11s %9s %11s %8s %9s %10s\n", "configuration", "obstacles", "steps", "mean[us]",
              "median[us]", "p95[us]", "compute[us]", "x peer", "reached", "collisions");
  for (const Row& r : rows) {
    std::printf("%-38s %9d %7zu %9.2f %11.2f %9.2f %11.2f %8.2f %6d/%-2d %10d\n", r.name.c_str(), r.obstacles, r.steps,
                r.mean_us, r.median_us, r.p95_us, r.internal_us, peer > 0 ? r.median_us / peer : 0.0, r.reached, r.runs,
                r.collisions);
  }
  if (observed_only) {
    std::printf("\nissue 14 target, mean planning compute per step with 50 obstacles < 50 us: observed %.2f us (%s)\n",
                rows.back().internal_us, rows.back().internal_us < 50.0 ? "met" : "NOT met");
    return 0;
  }
  const Row& ten = rows[1];
  const Row& fifty = rows[2];
  const Row& observed_ten = rows[rows.size() - 2];
  const Row& observed_fifty = rows.back();
  const Row& no_weave_fifty = rows[rows.size() - 3];
  auto verdict = [](double us, double target) { return us < target ? "met" : "NOT met"; };
  std::printf(
      "\nissue 14 targets, mean planning compute per step: 10 obstacles < 20 us: model prediction %.2f us (%s), "
      "observed (the default) %.2f us (%s); 50 obstacles < 50 us: model prediction %.2f us (%s), observed %.2f us "
      "(%s; without the weave prediction %.2f us, %s)\n",
      ten.internal_us, verdict(ten.internal_us, 20.0), observed_ten.internal_us,
      verdict(observed_ten.internal_us, 20.0), fifty.internal_us, verdict(fifty.internal_us, 50.0),
      observed_fifty.internal_us, verdict(observed_fifty.internal_us, 50.0), no_weave_fifty.internal_us,
      verdict(no_weave_fifty.internal_us, 50.0));
  std::printf(
      "\npeer: the obstacle-free run (median %.2f us). compute = the run's own step_compute_us (planning only, no "
      "recording).\n",
      peer);
  std::printf(
      "earlier target, model prediction, step with 50 moving obstacles under 20 us: median %.2f us (%s), mean planning "
      "compute %.2f us (%s),"
      " mean wall %.2f us (%s)\n",
      fifty.median_us, fifty.median_us < 20.0 ? "met" : "NOT met", fifty.internal_us,
      fifty.internal_us < 20.0 ? "met" : "NOT met", fifty.mean_us, fifty.mean_us < 20.0 ? "met" : "NOT met");
  return 0;
}
