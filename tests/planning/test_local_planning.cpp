// Tests of the local planner: potential fields, moving obstacles, vehicle model, the A*-APF fusion
// simulation (the paper's experiments from the shipped scenes), determinism, margins, and a seeded
// batch of random dynamic scenes.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "ridgeline/grid/Random.hpp"
#include "ridgeline/pipeline/Scene.hpp"
#include "ridgeline/pipeline/SceneRunner.hpp"
#include "ridgeline/planning/MovingObstacle.hpp"
#include "ridgeline/planning/PaperMaps.hpp"
#include "ridgeline/planning/PotentialField.hpp"
#include "ridgeline/planning/Simulation.hpp"
#include "ridgeline/planning/StaticField.hpp"
#include "ridgeline/planning/Vehicle.hpp"

namespace rp = ridgeline::planning;
namespace rg = ridgeline::grid;
using rp::Position;

namespace {

constexpr double kPi = 3.14159265358979323846;
// The random batch must reach the goal in at least this many of its 200 scenes: 98%. Measured on
// this code: 199 of 200 (99.5%); the one miss ends "unreachable" after its 3 replans in a dense
// swarm (no collision, no timeout).
constexpr int kRandomBatchMinReached = 196;

std::string scene_path(const std::string& name) {
  return std::string(RIDGELINE_SOURCE_DIR) + "/data/scenes/" + name + ".yaml";
}

struct LoadedScene {
  rp::SimulationScene scene;
  rp::SimulationParams params;
};

LoadedScene load(const std::string& name) {
  auto scene = ridgeline::pipeline::load_scene(scene_path(name));
  if (!scene) {
    ADD_FAILURE() << scene.error().message;
    return {};
  }
  ridgeline::pipeline::SceneRunner runner(*scene);
  if (auto s = runner.setup(); !s) {
    ADD_FAILURE() << s.error().message;
    return {};
  }
  LoadedScene loaded{scene->setup, scene->params};
  loaded.scene.grid = runner.ground().cost;
  loaded.scene.layers = runner.ground().layers;
  return loaded;
}

rp::SimulationResult run(const LoadedScene& s) {
  auto sim = rp::Simulation::create(s.scene, s.params);
  if (!sim) {
    ADD_FAILURE() << sim.error().message;
    return {};
  }
  return sim->run();
}

int count(const rp::SimulationResult& r, rp::EventType type) {
  int n = 0;
  for (const auto& e : r.events) {
    n += e.type == type ? 1 : 0;
  }
  return n;
}

// Distance from p to the polyline.
double distance_to_polyline(const Position& p, const std::vector<Position>& line) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < line.size(); ++i) {
    const Position a = line[i - 1];
    const Position ab = line[i] - a;
    const double len2 = ab.squaredNorm();
    const double s = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (a + s * ab - p).norm());
  }
  return best;
}

// `n` lethal cells at random places.
void scatter_lethal(rg::CostGrid& grid, ridgeline::Random& rng, int n) {
  for (int k = 0; k < n; ++k) {
    const int c_second = rng.uniform_int(0, grid.geometry.height - 1);  // drawn first, as gcc evaluated the arguments
    const int c_first = rng.uniform_int(0, grid.geometry.width - 1);
    grid.at(rg::Index(c_first, c_second)) = rg::CostGrid::kLethal;
  }
}

rg::CostGrid open_grid(int w, int h, double res) {
  rg::GridGeometry g;
  g.resolution_m = res;
  g.width = w;
  g.height = h;
  return rg::CostGrid(g);
}

// Layers on `g` with an `elevation` of height(x, y) [m] at each cell centre.
template <class Height>
rg::LayeredGrid elevation_layers(const rg::GridGeometry& g, Height height) {
  rg::LayeredGrid layers(g);
  auto& z = layers.add("elevation", 0.0F);
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const Position c = g.center(rg::Index(x, y));
      z[g.linear(rg::Index(x, y))] = static_cast<float>(height(c.x(), c.y()));
    }
  }
  return layers;
}

void block(rg::CostGrid& grid, double x0, double x1, double y0, double y1) {
  for (int y = 0; y < grid.geometry.height; ++y) {
    for (int x = 0; x < grid.geometry.width; ++x) {
      const Position c = grid.geometry.center(rg::Index(x, y));
      if (c.x() >= x0 && c.x() < x1 && c.y() >= y0 && c.y() < y1) {
        grid.at(rg::Index(x, y)) = rg::CostGrid::kLethal;
      }
    }
  }
}

}  // namespace

// ---- Potential fields ---------------------------------------------------------------------------

// Both variants: the force is the negative gradient of the potential of a point obstacle.
TEST(PotentialField, RepulsionIsTheNegativeGradientOfItsPotential) {
  const Position obstacle(0.0, 0.0);
  const Position goal(4.0, 1.0);
  for (const auto variant : {rp::ApfVariant::kTraditional, rp::ApfVariant::kImproved}) {
    for (const double n : {0.5, 1.0, 2.0, 3.0}) {
      // Without and with the goal-factor saturation (2.5 m: all points below lie beyond it).
      for (const double sat : {0.0, 2.5}) {
        for (const Position& p : {Position(0.7, 0.4), Position(-0.5, 1.1), Position(1.2, -0.3)}) {
          auto u = [&](const Position& x) {
            return rp::repulsive_potential((x - obstacle).norm(), goal - x, 0.8, 2.0, variant, n, sat);
          };
          const double h = 1e-6;
          const Position grad((u(p + Position(h, 0)) - u(p - Position(h, 0))) / (2 * h),
                              (u(p + Position(0, h)) - u(p - Position(0, h))) / (2 * h));
          const Position away = (p - obstacle).normalized();
          const rp::RepulsiveForce f =
              rp::repulsive_force((p - obstacle).norm(), away, goal - p, 0.8, 2.0, variant, n, sat);
          EXPECT_NEAR((f.total() + grad).norm(), 0.0, 1e-5 * std::max(1.0, grad.norm()));
          if (variant == rp::ApfVariant::kTraditional || sat > 0.0) {
            EXPECT_EQ(f.rep2.norm(), 0.0);
          } else {
            EXPECT_GT(f.rep1.dot(away), 0.0);                     // F_rep1 away from the obstacle
            EXPECT_GT(f.rep2.dot((goal - p).normalized()), 0.0);  // F_rep2 towards the goal
          }
        }
      }
    }
  }
}

TEST(PotentialField, ImprovedRepulsionVanishesAtTheGoalTraditionalDoesNot) {
  const Position away(1.0, 0.0);
  const double q = 0.7;
  const auto trad = rp::repulsive_force(q, away, Position(1e-9, 0), 2.0, 1.5, rp::ApfVariant::kTraditional, 2.0);
  const auto impr = rp::repulsive_force(q, away, Position(1e-9, 0), 2.0, 1.5, rp::ApfVariant::kImproved, 2.0);
  EXPECT_GT(trad.total().norm(), 1.0);
  EXPECT_LT(impr.total().norm(), 1e-6);
  // Outside the influence radius: nothing.
  EXPECT_EQ(rp::repulsive_force(1.6, away, Position(3, 0), 2.0, 1.5, rp::ApfVariant::kImproved, 2.0).total().norm(),
            0.0);
}

TEST(PotentialField, AttractionIsLinearThenSaturated) {
  rp::ApfParams p;
  p.k_att = 2.0;
  p.attraction_saturation_m = 3.0;
  EXPECT_NEAR((rp::attractive_force(Position(1.0, 1.0), p) - Position(2.0, 2.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(rp::attractive_force(Position(30.0, 40.0), p).norm(), 6.0, 1e-12);
  p.attraction_saturation_m = 0.0;  // Khatib's unbounded form
  EXPECT_NEAR(rp::attractive_force(Position(30.0, 40.0), p).norm(), 100.0, 1e-9);
}

// ---- Static field -------------------------------------------------------------------------------

TEST(StaticField, ClearanceMatchesBruteForceAndGradientPointsAway) {
  ridgeline::Random rng(11);
  rg::CostGrid grid = open_grid(40, 30, 0.5);
  scatter_lethal(grid, rng, 25);
  const rp::StaticField field(grid, true, 3.0);
  int checked = 0;
  for (int k = 0; k < 3000; ++k) {
    const double p_second = rng.uniform(0.0, 15.0);  // drawn first, as gcc evaluated the arguments
    const double p_first = rng.uniform(0.0, 20.0);
    const Position p(p_first, p_second);
    const double exact = field.clearance_exact_m(p);
    const double fast = field.clearance_m(p);
    if (exact <= 3.0) {
      EXPECT_NEAR(fast, exact, 0.02 * 0.5) << p.transpose();
      ++checked;
    } else {
      EXPECT_LE(fast, exact + 1e-9);  // a lower bound far from obstacles
    }
    EXPECT_GE(field.sample(p).distance_m, exact - 1e-9);  // the centre distance is never below the square distance
  }
  EXPECT_GT(checked, 500);
  // One obstacle: the gradient points away from it.
  rg::CostGrid one = open_grid(40, 40, 0.5);
  one.at(rg::Index(20, 20)) = rg::CostGrid::kLethal;
  const rp::StaticField f1(one);
  const Position o = one.geometry.center(rg::Index(20, 20));
  for (const Position& d : {Position(2.0, 0.3), Position(-1.5, 1.5), Position(0.2, -3.0)}) {
    const auto s = f1.sample(o + d);
    EXPECT_GT(s.gradient.normalized().dot(d.normalized()), 0.95);
    EXPECT_NEAR(s.distance_m, d.norm(), 0.15);
  }
  // The map edge counts as an obstacle.
  EXPECT_NEAR(f1.clearance_m(Position(0.3, 10.0)), 0.3, 1e-9);
}

// The floor the safety filter skips clearance_m with is never above it, near obstacles, far from
// them (clearance_m's interpolated branch), on the border and off the map, and never far below.
TEST(StaticField, ClearanceFloorIsALowerBoundWithinThreeCells) {
  ridgeline::Random rng(12);
  rg::CostGrid grid = open_grid(80, 60, 0.5);
  scatter_lethal(grid, rng, 12);
  const rp::StaticField field(grid, true, 1.0);  // exact within 1 m only: the far branch is common
  int far = 0;
  for (int k = 0; k < 20000; ++k) {
    const double p_second = rng.uniform(-1.0, 31.0);  // drawn first, as gcc evaluated the arguments
    const double p_first = rng.uniform(-1.0, 41.0);
    const Position p(p_first, p_second);
    const double floor = field.clearance_floor_m(p);
    const double clearance = field.clearance_m(p);
    ASSERT_LE(floor, clearance) << p.transpose();
    if (grid.geometry.contains(grid.geometry.cell_at(p))) {
      EXPECT_GE(floor, clearance - 3.0 * 0.5) << p.transpose();
      far += field.clearance_exact_m(p) > 1.0 + 1.5;
    }
  }
  EXPECT_GT(far, 2000);
  EXPECT_EQ(field.clearance_floor_m(Position(-5.0, 3.0)), -std::numeric_limits<double>::infinity());
}

// ---- Moving obstacles ---------------------------------------------------------------------------

TEST(MovingObstacle, ModelsMoveAsSpecifiedAndVelocityIsTheDerivative) {
  rp::MovingObstacle rec;
  rec.model = rp::MotionModel::kReciprocal;
  rec.from = Position(0, 0);
  rec.to = Position(6, 8);  // 10 m
  rec.speed_mps = 1.0;
  EXPECT_NEAR((rec.position(5.0) - Position(3, 4)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((rec.position(10.0) - rec.to).norm(), 0.0, 1e-12);
  EXPECT_NEAR((rec.position(15.0) - Position(3, 4)).norm(), 0.0, 1e-12);  // on its way back
  EXPECT_NEAR((rec.position(20.0) - rec.from).norm(), 0.0, 1e-9);         // period 2L / v
  rp::MovingObstacle sine = rec;
  sine.model = rp::MotionModel::kSinusoidal;
  sine.amplitude_m = 1.5;
  sine.wavelength_m = 4.0;
  rp::MovingObstacle cv = rec;
  cv.model = rp::MotionModel::kConstantVelocity;
  EXPECT_NEAR((cv.position(25.0) - Position(15, 20)).norm(), 0.0, 1e-9);
  for (const auto* o : {&rec, &sine, &cv}) {
    for (double t = 0.3; t < 40.0; t += 1.7) {
      const double h = 1e-6;
      const Position fd = (o->position(t + h) - o->position(t - h)) / (2 * h);
      EXPECT_NEAR((fd - o->velocity(t)).norm(), 0.0, 1e-4) << rp::to_string(o->model) << " t=" << t;
    }
  }
  // Along the base line the speed is speed_mps; the sinusoid stays within its amplitude.
  EXPECT_NEAR(rec.velocity(3.0).norm(), 1.0, 1e-12);
  for (double t = 0.0; t < 30.0; t += 0.37) {
    const Position d = sine.position(t) - sine.from;
    const Position n(-0.8, 0.6);
    EXPECT_LE(std::abs(d.dot(n)), 1.5 + 1e-9);
  }
}

TEST(MovingObstacle, ClosestApproach) {
  // Head-on at 2 m/s closing speed from 10 m: meet at t = 5 s.
  auto ca = rp::closest_approach(Position(10, 0), Position(-2, 0), 20.0);
  EXPECT_NEAR(ca.time_s, 5.0, 1e-12);
  EXPECT_NEAR(ca.distance_m, 0.0, 1e-12);
  // A crossing that misses by 3 m.
  ca = rp::closest_approach(Position(4, 3), Position(-1, 0), 20.0);
  EXPECT_NEAR(ca.time_s, 4.0, 1e-12);
  EXPECT_NEAR(ca.distance_m, 3.0, 1e-12);
  // Beyond the horizon the approach is clamped to it; receding gives t = 0.
  ca = rp::closest_approach(Position(10, 0), Position(-1, 0), 4.0);
  EXPECT_NEAR(ca.time_s, 4.0, 1e-12);
  EXPECT_NEAR(ca.distance_m, 6.0, 1e-12);
  ca = rp::closest_approach(Position(10, 0), Position(1, 0), 4.0);
  EXPECT_EQ(ca.time_s, 0.0);
}

// A predicted region: a disc, or the capsule of an obstacle that may turn back.
TEST(MovingObstacle, PredictedRegionGap) {
  const rp::PredictedObstacle disc{Position(1, 1), Position(1, 1), 0.5, 1.0};
  EXPECT_NEAR(disc.gap_m(Position(4, 5)), 5.0 - 0.5, 1e-12);
  EXPECT_NEAR(disc.gap_m(Position(1, 1.2)), -0.3, 1e-12);  // inside
  // From going on at (4, 0) to having turned back at (-2, 0), radius 0.5.
  const rp::PredictedObstacle capsule{Position(4, 0), Position(-2, 0), 0.5, 0.5};
  EXPECT_NEAR(capsule.gap_m(Position(1, 3)), 2.5, 1e-12);   // beside the segment
  EXPECT_NEAR(capsule.gap_m(Position(7, 4)), 4.5, 1e-12);   // beyond the far end (3-4-5)
  EXPECT_NEAR(capsule.gap_m(Position(-5, 0)), 2.5, 1e-12);  // beyond the near end
  EXPECT_NEAR(capsule.gap_m(Position(0, 0.25)), -0.25, 1e-12);
}

// ---- Vehicle ------------------------------------------------------------------------------------

// wrap_angle skips fmod within one turn: the same result to the bit as fmod everywhere.
TEST(Vehicle, WrapAngleIsFmodsResultToTheBit) {
  auto by_fmod = [](double a) {
    a = std::fmod(a + kPi, 2.0 * kPi);
    if (a <= 0.0) {
      a += 2.0 * kPi;
    }
    return a - kPi;
  };
  ridgeline::Random rng(5);
  std::vector<double> angles = {0.0,
                                kPi,
                                -kPi,
                                2.0 * kPi,
                                -2.0 * kPi,
                                std::nextafter(kPi, 0.0),
                                std::nextafter(-kPi, 0.0),
                                std::nextafter(-kPi, -4.0),
                                1e-300,
                                -1e-300,
                                7.5,
                                -7.5};
  for (int k = 0; k < 100000; ++k) {
    angles.push_back(rng.uniform(-12.0, 12.0));
  }
  for (const double a : angles) {
    const double w = rp::wrap_angle(a);
    ASSERT_EQ(w, by_fmod(a)) << a;
    ASSERT_TRUE(w > -kPi - 1e-15 && w <= kPi) << a;
  }
}

TEST(Vehicle, RespectsSpeedAccelerationAndTurnRate) {
  rp::VehicleParams p;
  p.max_speed_mps = 2.0;
  p.max_accel_mps2 = 1.0;
  p.max_turn_rate_radps = 0.5;
  rp::VehicleState s;
  for (int k = 0; k < 100; ++k) {
    const rp::VehicleState n = rp::step_vehicle(s, {kPi, 5.0}, 10.0, p, 0.1);
    EXPECT_LE(std::abs(rp::wrap_angle(n.heading_rad - s.heading_rad)), 0.05 + 1e-12);
    EXPECT_LE(std::abs(n.speed_mps - s.speed_mps), 0.1 + 1e-12);
    EXPECT_LE(n.speed_mps, 2.0);
    EXPECT_NEAR((n.position - s.position).norm(), n.speed_mps * 0.1, 1e-12);
    s = n;
  }
  EXPECT_NEAR(s.speed_mps, 2.0, 1e-12);
  EXPECT_NEAR(std::abs(s.heading_rad), kPi, 1e-9);
  // A lower limit (a slope) brakes at max_accel.
  const rp::VehicleState b = rp::step_vehicle(s, {s.heading_rad, 2.0}, 0.5, p, 0.1);
  EXPECT_NEAR(b.speed_mps, 1.9, 1e-12);
}

TEST(Vehicle, SlopeSpeedFactorAndTerrainSampling) {
  rp::VehicleParams p;
  p.slope_slowdown_start_deg = 10;
  p.max_slope_deg = 30;
  p.min_slope_speed_factor = 0.2;
  EXPECT_EQ(rp::slope_speed_factor(5, p), 1.0);
  EXPECT_NEAR(rp::slope_speed_factor(20, p), 0.6, 1e-12);
  EXPECT_EQ(rp::slope_speed_factor(45, p), 0.2);
  for (double a = 0; a < 40; a += 1) {
    EXPECT_GE(rp::slope_speed_factor(a, p), rp::slope_speed_factor(a + 1, p));
  }
  // A plane tilted 20 degrees along x: the derived slope reads 20 degrees, z is the plane.
  rg::GridGeometry g;
  g.resolution_m = 0.5;
  g.width = 20;
  g.height = 10;
  const double t20 = std::tan(20.0 * kPi / 180.0);
  const rp::TerrainSampler ts(elevation_layers(g, [t20](double x, double) { return t20 * x; }));
  EXPECT_NEAR(ts.slope_deg(Position(5.1, 2.3)), 20.0, 1e-3);
  EXPECT_NEAR(ts.elevation_m(Position(5.1, 2.3)), t20 * 5.1, 1e-5);
  const rp::TerrainSampler flat;
  EXPECT_EQ(flat.elevation_m(Position(1, 1)), 0.0);
}

// The direction-aware speed rule: the pitch along the heading sets the speed, a heading beyond a
// limit gets 0. On a plane z = a x + b y, pitch = atan(a cos h + b sin h) and roll =
// atan(|-a sin h + b cos h|).
TEST(Vehicle, AttitudeAndItsSpeedRule) {
  rg::GridGeometry g;
  g.resolution_m = 0.5;
  g.width = 40;
  g.height = 40;
  const double a = 0.30;
  const double b = -0.12;
  const rp::TerrainSampler ts(elevation_layers(g, [a, b](double x, double y) { return a * x + b * y; }));
  constexpr double kDeg = 180.0 / kPi;
  for (double h = -3.0; h < 3.2; h += 0.37) {
    const rp::Attitude at = ts.attitude(Position(9.7, 10.2), h);
    EXPECT_NEAR(at.pitch_deg, std::atan(a * std::cos(h) + b * std::sin(h)) * kDeg, 1e-3) << h;
    EXPECT_NEAR(at.roll_deg, std::atan(std::abs(-a * std::sin(h) + b * std::cos(h))) * kDeg, 1e-3) << h;
  }
  EXPECT_EQ(rp::TerrainSampler().attitude(Position(1, 1), 0.3).pitch_deg, 0.0);

  rp::VehicleParams v;
  v.max_climb_deg = 15.0;
  v.max_descent_deg = 10.0;
  v.max_roll_deg = 12.0;
  EXPECT_EQ(rp::speed_on_attitude_mps({16.0, 0.0}, v), 0.0);
  EXPECT_EQ(rp::speed_on_attitude_mps({-11.0, 0.0}, v), 0.0);
  EXPECT_EQ(rp::speed_on_attitude_mps({0.0, 12.5}, v), 0.0);
  EXPECT_EQ(rp::speed_on_attitude_mps({14.0, 11.0}, v), rp::speed_on_slope_mps(14.0, v));
  EXPECT_EQ(rp::speed_on_attitude_mps({-9.0, 0.0}, v), rp::speed_on_slope_mps(9.0, v));
  EXPECT_LT(rp::speed_on_slope_mps(14.0, v), v.max_speed_mps);
}

namespace {

// A scene on a DEM: `height(x, y)` [m] on a free grid of `w` x `h` cells of 1 m.
template <class Height>
rp::SimulationScene dem_scene(int w, int h, Height height) {
  rp::SimulationScene scene;
  scene.grid = open_grid(w, h, 1.0);
  scene.layers = elevation_layers(scene.grid.geometry, height);
  return scene;
}

// Direction-aware planning and driving with these climb (= descent) and roll limits [deg], on the
// terrain alone (no cell cost). A*: under the paper's exp(h) * h heuristic (the scene default), h
// in seconds outweighs g and the search runs straight at the goal.
rp::SimulationParams aware_params(double climb_deg, double roll_deg) {
  rp::SimulationParams params;
  params.direction_aware = true;
  params.vehicle.max_climb_deg = climb_deg;
  params.vehicle.max_descent_deg = climb_deg;
  params.vehicle.max_roll_deg = roll_deg;
  params.search.algorithm = rp::Algorithm::kAStar;
  params.search.cost_weight = 0.0;
  return params;
}

}  // namespace

// --objective time: around a hill rather than over it, and the drive confirms it is faster (69.7 m
// in 57.1 s over the top, 73.8 m in 50.6 s around). The drive sets its speed by the pitch along
// its heading, as the planner does: with the speed of the steepest slope instead, the route around
// the hill's flank drove slower (61.3 s) than the one over it.
TEST(Simulation, TheTimeObjectiveDrivesFasterAroundAHill) {
  rp::SimulationScene scene = dem_scene(90, 60, [](double x, double y) {
    return 6.0 * std::exp(-((x - 45.0) * (x - 45.0) + (y - 30.0) * (y - 30.0)) / (2.0 * 10.0 * 10.0));
  });
  scene.start = Position(10.5, 30.5);
  scene.goal = Position(80.5, 30.5);
  rp::SimulationParams params = aware_params(30.0, 30.0);
  params.search.connectivity = rp::Connectivity::kSixteen;
  const auto shortest = rp::Simulation::create(scene, params)->run();
  params.search.objective = rp::Objective::kTime;
  const auto fastest = rp::Simulation::create(scene, params)->run();
  ASSERT_EQ(shortest.metrics.status, rp::RunStatus::kReached) << shortest.metrics.reason;
  ASSERT_EQ(fastest.metrics.status, rp::RunStatus::kReached) << fastest.metrics.reason;
  EXPECT_GT(fastest.metrics.path_length_m, shortest.metrics.path_length_m + 1.0);
  EXPECT_LT(fastest.metrics.time_to_goal_s, shortest.metrics.time_to_goal_s);
}

// Up an 18 degree ramp with a 14 degree climb limit: the route climbs in switchbacks, and the
// vehicle drives them without ever moving at a pitch beyond the limit (it stops and turns on the
// spot at each corner, where its turn sweeps through headings too steep to drive).
TEST(Simulation, TheVehicleHoldsItsClimbLimitUpASwitchback) {
  const double tan_ramp = std::tan(18.0 * kPi / 180.0);
  rp::SimulationScene scene = dem_scene(40, 50, [tan_ramp](double, double y) { return tan_ramp * y; });
  scene.start = Position(20.5, 3.5);
  scene.goal = Position(20.5, 45.5);
  rp::SimulationParams params = aware_params(14.0, 30.0);
  rp::SimulationResult zigzag;
  for (const double turn : {0.0, 1.0}) {
    params.search.turn_cost_m_per_rad = turn;
    const auto r = rp::Simulation::create(scene, params)->run();
    double above_s = 0.0;
    double max_pitch = 0.0;
    for (std::size_t i = 1; i < r.trajectory.size(); ++i) {
      const Position a = r.trajectory[i - 1].state.position;
      const Position b = r.trajectory[i].state.position;
      const double len = (b - a).norm();
      if (len < 1e-9) {
        continue;
      }
      const double pitch = std::atan(tan_ramp * (b.y() - a.y()) / len) * 180.0 / kPi;
      max_pitch = std::max(max_pitch, std::abs(pitch));
      above_s += std::abs(pitch) > 14.0 + 0.05 ? r.trajectory[i].t_s - r.trajectory[i - 1].t_s : 0.0;
    }
    ASSERT_EQ(r.metrics.status, rp::RunStatus::kReached) << "turn cost " << turn << ": " << r.metrics.reason;
    EXPECT_LE(max_pitch, 14.05) << "turn cost " << turn;
    EXPECT_EQ(above_s, 0.0) << "turn cost " << turn;
    EXPECT_EQ(r.metrics.margin_violations, 0) << "turn cost " << turn;
    if (turn == 0.0) {
      zigzag = r;
      continue;
    }
    // Measured: the zigzag has 43 waypoints and takes 148 s (a stop and a turn at each), the
    // switchback 3 and 52 s.
    EXPECT_LE(r.plan.waypoints.size(), 5U);
    EXPECT_GT(zigzag.plan.waypoints.size(), 20U);
    EXPECT_LT(r.metrics.time_to_goal_s, 0.5 * zigzag.metrics.time_to_goal_s);
  }
}

// The local planner's former hidden constants are parameters: checked, and they act.
TEST(Simulation, TuningParametersAreCheckedAndAct) {
  rp::SimulationParams bad;
  bad.safety.filter_fan_headings = 15;
  EXPECT_FALSE(rp::validate(bad));
  bad = {};
  bad.safety.filter_turn_gate_rad = 0.0;
  EXPECT_FALSE(rp::validate(bad));
  bad = {};
  bad.fusion.oscillation_factor = 0.5;
  EXPECT_FALSE(rp::validate(bad));
  for (const double comfort : {-0.1, std::nan(""), std::numeric_limits<double>::infinity()}) {
    bad = {};
    bad.safety.filter_comfort_m = comfort;
    ASSERT_FALSE(rp::validate(bad)) << comfort;
    EXPECT_NE(rp::validate(bad).error().message.find("safety.filter_comfort_m must be >= 0"), std::string::npos);
  }
  bad = {};
  bad.fusion.goal_braking_fraction = 1.5;
  const auto status = rp::validate(bad);
  ASSERT_FALSE(status);
  EXPECT_NE(status.error().message.find("fusion.goal_braking_fraction"), std::string::npos);

  // Braking harder at the goal gets there sooner on an open straight run; the fan's size does not
  // matter where nothing is in the way. From 1.5 m/s at 1 m/s^2, braking at half of it takes 3 s
  // over the last 2.25 m; at all of it, 1.5 s over 1.125 m plus 0.75 s at full speed before: 0.75 s
  // sooner, less the goal tolerance's share, so at least 0.3 s.
  rp::SimulationScene scene;
  scene.grid = open_grid(30, 10, 1.0);
  scene.start = Position(2.5, 5.5);
  scene.goal = Position(27.5, 5.5);
  rp::SimulationParams params;
  const auto gentle = rp::Simulation::create(scene, params)->run();
  params.fusion.goal_braking_fraction = 1.0;
  params.safety.filter_fan_headings = 32;
  const auto firm = rp::Simulation::create(scene, params)->run();
  ASSERT_EQ(gentle.metrics.status, rp::RunStatus::kReached) << gentle.metrics.reason;
  ASSERT_EQ(firm.metrics.status, rp::RunStatus::kReached) << firm.metrics.reason;
  EXPECT_LT(firm.metrics.time_to_goal_s, gentle.metrics.time_to_goal_s - 0.3);
}

// A goal so deep in a wall's static margin that no stop within the goal tolerance keeps it: the
// safety filter could never reach it, so the run is refused up front (it used to end, 49 s later,
// as a "local minimum with no replans left"). Without the filter, or with the goal just reachable,
// the run goes ahead.
TEST(Simulation, AGoalTheMarginMakesUnreachableIsRefusedUpFront) {
  rp::SimulationScene scene;
  scene.grid = open_grid(40, 20, 1.0);
  for (int y = 3; y <= 16; ++y) {
    scene.grid.at(rg::Index(30, y)) = rg::CostGrid::kLethal;  // a wall from x = 30 m
  }
  scene.start = Position(3.0, 10.0);
  scene.goal = Position(29.45, 10.0);  // footprint gap 0.25 m; + tolerance 0.3 m < margin 0.5 + buffer 0.1 m
  rp::SimulationParams params;
  const auto refused = rp::Simulation::create(scene, params);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().code, ridgeline::ErrorCode::kInvalidArgument);
  EXPECT_NE(refused.error().message.find("keeps the 0.50 m static margin plus"), std::string::npos)
      << refused.error().message;
  params.safety.safety_filter = false;
  EXPECT_TRUE(rp::Simulation::create(scene, params));
  params.safety.safety_filter = true;
  scene.goal = Position(29.35, 10.0);  // gap 0.35 m + 0.3 m tolerance: a stop 0.25 m back keeps both
  const auto r = rp::Simulation::create(scene, params)->run();
  EXPECT_EQ(r.metrics.status, rp::RunStatus::kReached) << r.metrics.reason;
  EXPECT_EQ(r.metrics.margin_violations, 0);
}

// ---- The paper's experiments, from the shipped scenes -------------------------------------------

TEST(PaperExperiments, Fig6TraditionalApfAloneFailsOnStripBarriers) {
  const auto r = run(load("fig6_apf_only"));
  EXPECT_EQ(r.metrics.status, rp::RunStatus::kUnreachable) << r.metrics.reason;
  EXPECT_GE(count(r, rp::EventType::kLocalMinimum), 1);
  EXPECT_EQ(count(r, rp::EventType::kCollision), 0);
  // It stalled in front of the first barrier (x = 12 m), far from the goal.
  EXPECT_LT(r.trajectory.back().state.position.x(), 12.0);
}

TEST(PaperExperiments, Fig6FusionReachesOnStripBarriers) {
  const auto s = load("fig6_fusion");
  const auto r = run(s);
  EXPECT_EQ(r.metrics.status, rp::RunStatus::kReached) << r.metrics.reason;
  EXPECT_EQ(r.metrics.replans, 0);
  EXPECT_GE(r.plan.waypoints.size(), 4U);  // start, the sub-goals round the strips, goal
  EXPECT_GE(count(r, rp::EventType::kSubgoalReached), 2);
  EXPECT_GE(r.metrics.min_clearance_static_m, s.params.safety.static_margin_m);
  EXPECT_EQ(r.metrics.margin_violations, 0);
}

TEST(PaperExperiments, Fig6SecondaryPlanningEscapesALocalMinimum) {
  auto s = load("fig6_secondary_planning");
  const auto r = run(s);
  EXPECT_EQ(r.metrics.status, rp::RunStatus::kReached) << r.metrics.reason;
  EXPECT_GE(count(r, rp::EventType::kLocalMinimum), 1);
  EXPECT_GE(r.metrics.replans, 1);
  ASSERT_FALSE(r.replans.empty());
  // The first plan goes through the gap (y about 12 at the wall x = 17.5), the replan over the top.
  EXPECT_LT(distance_to_polyline(Position(17.5, 12.0), r.plan.waypoints), 1.0);
  EXPECT_GT(distance_to_polyline(Position(17.5, 12.0), r.replans.front().waypoints), 1.5);
  double top = 0.0;
  for (const auto& w : r.replans.front().waypoints) {
    top = std::max(top, w.y());
  }
  EXPECT_GT(top, 19.0);  // over the wall's top end
  // The mark lies at the gap's mouth, ahead of where the vehicle stalled.
  const Position mark = r.replans.front().mark;
  ASSERT_TRUE(std::isfinite(mark.x()));
  EXPECT_LT((mark - Position(17.0, 12.0)).norm(), 2.0) << mark.transpose();
  EXPECT_GE(r.metrics.min_clearance_static_m, s.params.safety.static_margin_m);
  // Without secondary planning the same scene ends in the local minimum, with a clear status.
  s.params.fusion.max_replans = 0;
  const auto stuck = run(s);
  EXPECT_EQ(stuck.metrics.status, rp::RunStatus::kUnreachable);
  EXPECT_NE(stuck.metrics.reason.find("local minimum"), std::string::npos) << stuck.metrics.reason;
}

TEST(PaperExperiments, Fig7ThreeMovingObstaclesAvoidedInAdvanceWithMargins) {
  const auto s = load("fig7_dynamic");
  ASSERT_EQ(s.scene.moving_obstacles.size(), 3U);
  const auto r = run(s);
  EXPECT_EQ(r.metrics.status, rp::RunStatus::kReached) << r.metrics.reason;
  EXPECT_GE(r.metrics.min_clearance_moving_m, s.params.safety.moving_margin_m);
  EXPECT_GE(r.metrics.min_clearance_static_m, s.params.safety.static_margin_m);
  EXPECT_EQ(r.metrics.margin_violations, 0);
  EXPECT_EQ(count(r, rp::EventType::kCollision), 0);
  // Each obstacle: at its closest approach the vehicle had been avoiding for a while, and began
  // while that obstacle was still well beyond the margin (avoidance in advance).
  const std::size_t n = s.scene.moving_obstacles.size();
  for (std::size_t k = 0; k < n; ++k) {
    std::size_t closest = 0;
    double gap_min = std::numeric_limits<double>::infinity();
    std::vector<double> gaps(r.trajectory.size());
    for (std::size_t i = 0; i < r.trajectory.size(); ++i) {
      const auto& o = r.obstacles[i * n + k];
      gaps[i] = (r.trajectory[i].state.position - o.position).norm() - o.radius_m - s.params.vehicle.footprint_radius_m;
      if (gaps[i] < gap_min) {
        gap_min = gaps[i];
        closest = i;
      }
    }
    EXPECT_LT(gap_min, 3.0) << "obstacle " << k << " never came near: the scene does not test avoidance";
    std::size_t first = closest;
    while (first > 0 && r.trajectory[first - 1].mode == rp::DriveMode::kAvoiding) {
      --first;
    }
    EXPECT_EQ(r.trajectory[closest].mode == rp::DriveMode::kAvoiding || gap_min > 2.0, true);
    EXPECT_GT(gaps[first], s.params.safety.moving_margin_m + 1.0) << "obstacle " << k;
  }
  // Back on the global route at the end: the last 3 m of driving lie close to it.
  for (const auto& t : r.trajectory) {
    if ((t.state.position - s.scene.goal).norm() < 3.0) {
      EXPECT_LT(distance_to_polyline(t.state.position, r.plan.waypoints), 0.5);
    }
  }
  // It did deviate from the route on the way (avoidance), by more than a metre.
  double deviation = 0.0;
  for (const auto& t : r.trajectory) {
    deviation = std::max(deviation, distance_to_polyline(t.state.position, r.plan.waypoints));
  }
  EXPECT_GT(deviation, 1.0);
}

// The margins are parameters: wider ones are kept as well (and the run still reaches its goal).
TEST(PaperExperiments, Fig7WiderConfiguredMarginsAreKept) {
  auto s = load("fig7_dynamic");
  s.params.safety.static_margin_m = 0.8;
  s.params.safety.moving_margin_m = 1.6;
  const auto r = run(s);
  EXPECT_EQ(r.metrics.status, rp::RunStatus::kReached) << r.metrics.reason;
  EXPECT_GE(r.metrics.min_clearance_static_m, 0.8);
  EXPECT_GE(r.metrics.min_clearance_moving_m, 1.6);
  EXPECT_EQ(r.metrics.margin_violations, 0);
}

TEST(PaperExperiments, GoalNextToObstacleStopsTraditionalApfNotImproved) {
  const auto trad = run(load("goal_unreachable_traditional"));
  EXPECT_EQ(trad.metrics.status, rp::RunStatus::kUnreachable) << trad.metrics.reason;
  const Position goal(15.0, 6.0);
  EXPECT_GT((trad.trajectory.back().state.position - goal).norm(), 0.2);
  EXPECT_LT((trad.trajectory.back().state.position - goal).norm(), 2.0);  // it got close, then stalled
  const auto impr = run(load("goal_unreachable_improved"));
  EXPECT_EQ(impr.metrics.status, rp::RunStatus::kReached) << impr.metrics.reason;
  // The same holds when the goal is reached through the fusion's last sub-goal.
  auto s = load("goal_unreachable_traditional");
  s.params.mode = rp::LocalMode::kFusion;
  s.params.fusion.max_replans = 0;
  EXPECT_EQ(run(s).metrics.status, rp::RunStatus::kUnreachable);
  s.params.apf.variant = rp::ApfVariant::kImproved;
  EXPECT_EQ(run(s).metrics.status, rp::RunStatus::kReached);
}

// `bench paper` builds the Fig. 6 and 7 scenes in code: they are the shipped scene files, cell for
// cell, with the same obstacles and settings.
TEST(PaperExperiments, TheScenesInCodeAreTheSceneFiles) {
  const std::vector<rp::PaperLocalScene> scenes = rp::paper_local_scenes();
  ASSERT_EQ(scenes.size(), 5U);
  for (const rp::PaperLocalScene& code : scenes) {
    if (code.name == "fig7_mountain") {
      continue;  // no file: checked below
    }
    const LoadedScene file = load(code.name);
    EXPECT_EQ(code.scene.grid.geometry.width, file.scene.grid.geometry.width) << code.name;
    EXPECT_EQ(code.scene.grid.cost, file.scene.grid.cost) << code.name;
    EXPECT_EQ(code.scene.start, file.scene.start) << code.name;
    EXPECT_EQ(code.scene.goal, file.scene.goal) << code.name;
    ASSERT_EQ(code.scene.moving_obstacles.size(), file.scene.moving_obstacles.size()) << code.name;
    for (std::size_t i = 0; i < code.scene.moving_obstacles.size(); ++i) {
      EXPECT_EQ(code.scene.moving_obstacles[i].from, file.scene.moving_obstacles[i].from) << code.name;
      EXPECT_EQ(code.scene.moving_obstacles[i].to, file.scene.moving_obstacles[i].to) << code.name;
      EXPECT_EQ(code.scene.moving_obstacles[i].speed_mps, file.scene.moving_obstacles[i].speed_mps) << code.name;
    }
    EXPECT_EQ(code.params.mode, file.params.mode) << code.name;
    EXPECT_EQ(code.params.apf.variant, file.params.apf.variant) << code.name;
    EXPECT_EQ(code.params.apf.k_rep, file.params.apf.k_rep) << code.name;
    EXPECT_EQ(code.params.apf.influence_radius_m, file.params.apf.influence_radius_m) << code.name;
    EXPECT_EQ(code.params.search.algorithm, file.params.search.algorithm) << code.name;
  }
  // The mountain scene: the paper's start and goal cells, a route with turns, three obstacles
  // crossing it within 6 m of a turn.
  const rp::PaperLocalScene& m = scenes.back();
  ASSERT_EQ(m.name, "fig7_mountain");
  EXPECT_TRUE((m.scene.grid.geometry.cell_at(m.scene.start) == rg::Index(0, 26)).all());
  EXPECT_TRUE((m.scene.grid.geometry.cell_at(m.scene.goal) == rg::Index(35, 20)).all());
  auto sim = rp::Simulation::create(m.scene, m.params);
  ASSERT_TRUE(sim);
  const std::vector<Position> waypoints = sim->result().plan.waypoints;
  EXPECT_GE(waypoints.size(), 4U);
  ASSERT_EQ(m.scene.moving_obstacles.size(), 3U);
  for (const rp::MovingObstacle& o : m.scene.moving_obstacles) {
    const Position centre = 0.5 * (o.from + o.to);
    double nearest_turn = 1e9;
    for (std::size_t w = 1; w + 1 < waypoints.size(); ++w) {
      nearest_turn = std::min(nearest_turn, (centre - waypoints[w]).norm());
    }
    EXPECT_LE(nearest_turn, 6.0 + 1e-9) << "obstacle " << o.id;
  }
}

// The paper's equations as printed: the profile sets every parameter it names, and a scene's own
// keys still override it.
TEST(PaperProfile, SetsTheParametersAndSceneKeysOverrideThem) {
  const rp::SimulationParams d;
  const rp::SimulationParams p = rp::paper_profile();
  EXPECT_EQ(p.profile, rp::ApfProfile::kPaper);
  EXPECT_EQ(p.fusion.route_lookahead_m, 0.0);
  EXPECT_EQ(p.apf.attraction_saturation_m, 0.0);
  EXPECT_EQ(p.apf.goal_factor_saturation_m, 0.0);
  EXPECT_EQ(p.apf.k_rep_moving, d.apf.k_rep);
  EXPECT_EQ(p.apf.moving_influence_radius_m, d.apf.influence_radius_m);
  EXPECT_EQ(p.fusion.mark_ahead_m, 0.0);
  EXPECT_EQ(p.search.exp_weight, rp::ExpWeight::kLiteral);
  EXPECT_FALSE(p.safety.safety_filter);
  EXPECT_TRUE(rp::validate(p));
  auto scene = ridgeline::pipeline::parse_scene(
      "map: m.yaml\nstart: [1, 1]\ngoal: [5, 5]\napf:\n  profile: paper\n  k_rep: 2.0\nsafety:\n  filter: true\n",
      "paper.yaml", ".");
  ASSERT_TRUE(scene) << scene.error().message;
  EXPECT_EQ(scene->params.profile, rp::ApfProfile::kPaper);
  EXPECT_EQ(scene->params.apf.attraction_saturation_m, 0.0);
  EXPECT_EQ(scene->params.apf.k_rep, 2.0);
  EXPECT_TRUE(scene->params.safety.safety_filter);
  auto bad = ridgeline::pipeline::parse_scene("map: m.yaml\nstart: [1, 1]\ngoal: [5, 5]\napf:\n  profile: papr\n",
                                              "bad.yaml", ".");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("bad.yaml:5"), std::string::npos) << bad.error().message;
}

// As the issue measured: with the printed equations and no safety filter, the APF alone collides on
// Fig. 6(a) (the default stops in a local minimum) and Fig. 7 breaks the moving margin.
TEST(PaperProfile, ThePrintedEquationsCollideOnFig6aAndBreakTheMarginOnFig7) {
  for (const rp::PaperLocalScene& s : rp::paper_local_scenes()) {
    if (s.name != "fig6_apf_only" && s.name != "fig7_dynamic") {
      continue;
    }
    auto sim = rp::Simulation::create(s.scene, rp::paper_profile(s.params));
    ASSERT_TRUE(sim) << sim.error().message;
    const rp::SimulationResult r = sim->run();
    EXPECT_EQ(r.metrics.filter_overrides, 0) << s.name;  // no safety filter
    if (s.name == "fig6_apf_only") {
      EXPECT_EQ(r.metrics.status, rp::RunStatus::kCollision) << r.metrics.reason;
    } else {
      EXPECT_EQ(r.metrics.status, rp::RunStatus::kReached) << r.metrics.reason;
      EXPECT_LT(r.metrics.min_clearance_moving_m, 1.0);
      EXPECT_GT(r.metrics.margin_violations, 0);
    }
  }
}

// mode dwa: the A* sub-goals followed by the dynamic window on Fig. 6(b)'s strips: reached, slower
// than the fusion, without touching a strip.
TEST(PaperExperiments, DwaFollowsTheSubgoalsAroundTheStrips) {
  LoadedScene s = load("fig6_fusion");
  const double fusion_time = run(s).metrics.time_to_goal_s;
  s.params.mode = rp::LocalMode::kDwa;
  const auto r = run(s);
  EXPECT_EQ(r.metrics.status, rp::RunStatus::kReached) << r.metrics.reason;
  EXPECT_GT(r.metrics.min_clearance_static_m, 0.0);
  EXPECT_EQ(r.metrics.filter_overrides, 0);  // DWA keeps the margins itself: no safety filter
  EXPECT_GT(r.metrics.time_to_goal_s, fusion_time);
}

TEST(PaperExperiments, OtherMotionModelsAvoidedWithMargins) {
  const auto s = load("sinusoidal_and_constant");
  const auto r = run(s);
  EXPECT_EQ(r.metrics.status, rp::RunStatus::kReached) << r.metrics.reason;
  EXPECT_GE(r.metrics.min_clearance_moving_m, s.params.safety.moving_margin_m);
  EXPECT_GE(r.metrics.min_clearance_static_m, s.params.safety.static_margin_m);
}

TEST(Simulation, TerrainGivesHeightAndSlowsOnSlopes) {
  const auto s = load("terrain_ridge");
  ASSERT_TRUE(s.scene.layers.has("elevation"));
  const rp::TerrainSampler ts(s.scene.layers);
  const auto r = run(s);
  EXPECT_EQ(r.metrics.status, rp::RunStatus::kReached) << r.metrics.reason;
  double max_slope = 0.0;
  for (const auto& t : r.trajectory) {
    EXPECT_NEAR(t.state.z_m, ts.elevation_m(t.state.position), 1e-9);
    const double limit =
        s.params.vehicle.max_speed_mps * rp::slope_speed_factor(ts.slope_deg(t.state.position), s.params.vehicle);
    // The speed may lag a falling limit by what braking at max_accel allows in one step.
    EXPECT_LE(t.state.speed_mps, limit + s.params.vehicle.max_accel_mps2 * s.params.dt_s + 0.05);
    max_slope = std::max(max_slope, ts.slope_deg(t.state.position));
  }
  EXPECT_GT(max_slope, 15.0);
  EXPECT_GT(r.metrics.path_length_3d_m, r.metrics.path_length_m + 0.1);
  // Slower than on the same map without terrain.
  auto flat = s;
  flat.scene.layers = rg::LayeredGrid(flat.scene.grid.geometry);
  EXPECT_GT(r.metrics.time_to_goal_s, run(flat).metrics.time_to_goal_s + 1.0);
}

// ---- Contract, determinism, failures ------------------------------------------------------------

TEST(Simulation, DeterministicBitForBit) {
  const auto s = load("fig7_dynamic");
  const auto a = run(s);
  const auto b = run(s);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (std::size_t i = 0; i < a.trajectory.size(); ++i) {
    const auto& x = a.trajectory[i];
    const auto& y = b.trajectory[i];
    const double xa[] = {x.t_s,
                         x.state.position.x(),
                         x.state.position.y(),
                         x.state.z_m,
                         x.state.heading_rad,
                         x.state.speed_mps,
                         x.clearance_static_m,
                         x.clearance_moving_m};
    const double ya[] = {y.t_s,
                         y.state.position.x(),
                         y.state.position.y(),
                         y.state.z_m,
                         y.state.heading_rad,
                         y.state.speed_mps,
                         y.clearance_static_m,
                         y.clearance_moving_m};
    ASSERT_EQ(std::memcmp(xa, ya, sizeof xa), 0) << "step " << i;
    ASSERT_EQ(x.subgoal, y.subgoal);
    ASSERT_EQ(x.mode, y.mode);
  }
  ASSERT_EQ(a.events.size(), b.events.size());
  for (std::size_t i = 0; i < a.events.size(); ++i) {
    EXPECT_EQ(std::memcmp(&a.events[i].t_s, &b.events[i].t_s, sizeof(double)), 0);
    EXPECT_EQ(a.events[i].type, b.events[i].type);
  }
  ASSERT_EQ(a.obstacles.size(), b.obstacles.size());
  EXPECT_EQ(a.obstacles.size(), a.trajectory.size() * s.scene.moving_obstacles.size());
}

TEST(Simulation, UnreachableGoalAndBadInputsHaveClearStatuses) {
  rp::SimulationScene scene;
  scene.grid = open_grid(40, 20, 0.5);
  block(scene.grid, 14.0, 15.0, 0.0, 10.0);  // a wall across the whole map
  scene.start = Position(3, 5);
  scene.goal = Position(17, 5);
  rp::SimulationParams params;
  auto sim = rp::Simulation::create(scene, params);
  ASSERT_TRUE(sim);
  const auto r = sim->run();
  EXPECT_EQ(r.metrics.status, rp::RunStatus::kUnreachable);
  EXPECT_NE(r.metrics.reason.find("no path"), std::string::npos) << r.metrics.reason;
  // Start in an obstacle, goal outside, bad parameter: errors, not runs.
  scene.start = Position(14.5, 5);
  EXPECT_FALSE(rp::Simulation::create(scene, params));
  scene.start = Position(3, 5);
  scene.goal = Position(50, 5);
  EXPECT_FALSE(rp::Simulation::create(scene, params));
  scene.goal = Position(10, 5);
  params.dt_s = 0.0;
  const auto bad = rp::Simulation::create(scene, params);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("dt_s"), std::string::npos);
  // The errors name SimulationParams' fields (a scene file's reader maps them to its keys).
  rp::SimulationParams fields;
  fields.fusion.subgoal_radius_m = -1.0;
  EXPECT_NE(rp::validate(fields).error().message.find("fusion.subgoal_radius_m must be > 0"), std::string::npos);
  fields = rp::SimulationParams{};
  fields.apf.goal_exponent = 0.0;
  EXPECT_NE(rp::validate(fields).error().message.find("apf.goal_exponent must be > 0"), std::string::npos);
  fields = rp::SimulationParams{};
  fields.search.cost_weight = -1.0;
  EXPECT_NE(rp::validate(fields).error().message.find("search.cost_weight"), std::string::npos);
  // A timeout is its own status.
  params = {};
  params.max_time_s = 2.0;
  EXPECT_EQ(rp::Simulation::create(scene, params)->run().metrics.status, rp::RunStatus::kTimeout);
}

// A head-on obstacle at 1 m/s on a straight route across open ground.
rp::SimulationScene head_on_scene() {
  rp::SimulationScene scene;
  scene.grid = open_grid(60, 30, 0.5);
  scene.start = Position(2, 7.5);
  scene.goal = Position(28, 7.5);
  rp::MovingObstacle o;
  o.model = rp::MotionModel::kConstantVelocity;
  o.from = Position(24, 7.5);
  o.to = Position(0, 7.5);
  o.speed_mps = 1.0;
  o.radius_m = 0.6;
  scene.moving_obstacles.push_back(o);
  return scene;
}

TEST(Simulation, MovingObstacleOnTheRouteIsAvoidedNotHit) {
  // A head-on obstacle on a straight corridor-free route: no collision, margin kept, goal reached.
  const rp::SimulationScene scene = head_on_scene();
  rp::SimulationParams params;
  const auto r = rp::Simulation::create(scene, params)->run();
  EXPECT_EQ(r.metrics.status, rp::RunStatus::kReached) << r.metrics.reason;
  EXPECT_GE(r.metrics.min_clearance_moving_m, params.safety.moving_margin_m);
  // With the safety filter off and no moving repulsion, the same run collides: the test can fail.
  params.safety.safety_filter = false;
  params.apf.k_rep_moving = 0.0;
  const auto blind = rp::Simulation::create(scene, params)->run();
  EXPECT_EQ(blind.metrics.status, rp::RunStatus::kCollision);
}

// The same head-on obstacle seen by the sensor and tracked by the Kalman filter: avoided as well;
// with a sensor range too short to see it in time, it is not (so the sensor is what avoids it).
TEST(Simulation, AnObservedObstacleIsAvoidedOnceInSensorRange) {
  const rp::SimulationScene scene = head_on_scene();
  rp::SimulationParams params;
  params.sensing.observed = true;
  params.safety.predict_with_model = false;
  const auto seen = rp::Simulation::create(scene, params)->run();
  EXPECT_EQ(seen.metrics.status, rp::RunStatus::kReached) << seen.metrics.reason;
  EXPECT_GE(seen.metrics.min_clearance_moving_m, params.safety.moving_margin_m - 0.1);
  const auto again = rp::Simulation::create(scene, params)->run();
  ASSERT_EQ(again.trajectory.size(), seen.trajectory.size());  // seeded noise: repeatable
  EXPECT_EQ(again.trajectory.back().state.position, seen.trajectory.back().state.position);
  params.sensing.range_m = 1.0;  // seen only when its centre is within 1 m: too late
  const auto short_sighted = rp::Simulation::create(scene, params)->run();
  EXPECT_LT(short_sighted.metrics.min_clearance_moving_m, 0.3);
  // The margin broke while the filter, not seeing the obstacle, predicted its command safe.
  EXPECT_GE(short_sighted.metrics.margin_violations, 1);
  EXPECT_GE(short_sighted.metrics.unforeseen_violations, 1);
  const auto first = std::find_if(short_sighted.events.begin(), short_sighted.events.end(),
                                  [](const rp::Event& e) { return e.type == rp::EventType::kMarginViolation; });
  ASSERT_NE(first, short_sighted.events.end());
  EXPECT_EQ(first->filter_unsafe_s, 0.0);
  EXPECT_EQ(seen.metrics.unforeseen_violations, 0);
  params.sensing.rate_hz = 0.0;
  EXPECT_FALSE(rp::validate(params));
}

// A margin that breaks where the filter had seen it coming (no command kept every margin over its
// horizon) says for how long; one it did not foresee counts as unforeseen (above).
TEST(Simulation, MarginViolationsSayWhetherTheFilterForesawThem) {
  // A corridor 3 m wide, the head-on obstacle in it: no way past with a 1 m moving margin, and the
  // vehicle, near the corridor's closed end, cannot back away for long. The models known.
  rp::SimulationScene scene = head_on_scene();
  block(scene.grid, 0.0, 30.0, 0.0, 6.0);
  block(scene.grid, 0.0, 30.0, 9.0, 15.0);
  block(scene.grid, 0.0, 0.5, 6.0, 9.0);
  rp::SimulationParams params;
  params.max_time_s = 30.0;
  const auto r = rp::Simulation::create(scene, params)->run();
  ASSERT_GE(r.metrics.margin_violations, 1) << r.metrics.reason;
  EXPECT_EQ(r.metrics.unforeseen_violations, 0);
  // Foreseen: at least one step's command was the least unsafe before the vehicle entered; and
  // every step of the longest such streak counts among the unsafe steps.
  int checked = 0;
  double longest_s = 0.0;
  for (const rp::Event& e : r.events) {
    if (e.type == rp::EventType::kMarginViolation || e.type == rp::EventType::kCollision) {
      EXPECT_GE(e.filter_unsafe_s, params.dt_s) << to_string(e.type) << " at " << e.t_s;
      longest_s = std::max(longest_s, e.filter_unsafe_s);
      ++checked;
    }
  }
  EXPECT_GE(checked, 1);
  EXPECT_GE(r.metrics.filter_unsafe_steps, static_cast<int>(std::lround(longest_s / params.dt_s)));
  // Without a filter there is nothing to have foreseen: -1.
  params.safety.safety_filter = false;
  const auto bare = rp::Simulation::create(scene, params)->run();
  for (const rp::Event& e : bare.events) {
    if (e.type == rp::EventType::kMarginViolation || e.type == rp::EventType::kCollision) {
      EXPECT_EQ(e.filter_unsafe_s, -1.0);
    }
  }
  EXPECT_EQ(bare.metrics.filter_unsafe_steps, 0);
}

TEST(Simulation, AStartInsideTheMarginIsNotAViolationUntilLeft) {
  // A wall 0.6 m above the start: 0.3 m of clearance after the 0.3 m footprint, inside the 0.5 m
  // static margin from t = 0. The goal lies away from the wall.
  rp::SimulationScene scene;
  scene.grid = open_grid(60, 30, 0.5);
  block(scene.grid, 0.0, 6.0, 8.5, 10.0);
  scene.start = Position(2, 7.9);
  scene.goal = Position(26, 4);
  rp::SimulationParams params;
  const auto r = rp::Simulation::create(scene, params)->run();
  EXPECT_EQ(r.metrics.status, rp::RunStatus::kReached) << r.metrics.reason;
  ASSERT_FALSE(r.trajectory.empty());
  ASSERT_GT(r.metrics.min_clearance_static_m, 0.0);
  ASSERT_LT(r.metrics.min_clearance_static_m, params.safety.static_margin_m) << "the start must be inside the margin";
  EXPECT_EQ(count(r, rp::EventType::kStartInMargin), 1);
  EXPECT_EQ(count(r, rp::EventType::kMarginViolation), 0);
  EXPECT_EQ(r.metrics.margin_violations, 0);
  for (const auto& e : r.events) {
    if (e.type == rp::EventType::kStartInMargin) {
      EXPECT_EQ(e.t_s, 0.0);
      EXPECT_EQ(e.kind, "static");
      EXPECT_NEAR(e.value, r.metrics.min_clearance_static_m, 0.05);
    }
  }
  // The vehicle did leave the margin on its way (so "until left" was exercised).
  EXPECT_TRUE(std::any_of(r.trajectory.begin(), r.trajectory.end(), [&](const auto& sample) {
    return sample.clearance_static_m >= params.safety.static_margin_m;
  }));
  // A goal inside the margin of another wall: arriving there enters a margin after the start zone
  // was left, which counts as it always has. Driven by the attraction alone (no repulsion, no
  // safety filter), so the vehicle goes straight there.
  block(scene.grid, 27.0, 28.0, 0.0, 15.0);
  scene.goal = Position(26.6, 4.0);  // 0.4 m left of the wall: clearance 0.1 m, so within the
                                     // 0.3 m goal tolerance the clearance is at most 0.4 m
  params.mode = rp::LocalMode::kApfOnly;
  params.apf.k_rep = 0.0;
  params.safety.safety_filter = false;
  const auto into = rp::Simulation::create(scene, params)->run();
  EXPECT_EQ(into.metrics.status, rp::RunStatus::kReached) << into.metrics.reason;
  EXPECT_EQ(count(into, rp::EventType::kStartInMargin), 1);
  EXPECT_GE(count(into, rp::EventType::kMarginViolation), 1);
  EXPECT_EQ(into.metrics.margin_violations, count(into, rp::EventType::kMarginViolation));
}

// ---- Scene files --------------------------------------------------------------------------------

namespace {
std::string write_temp(const std::string& name, const std::string& text) {
  // Unique per process: several checkouts may run their suites at once.
  const auto dir = std::filesystem::temp_directory_path() / ("ridgeline_scene_test_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  std::ofstream(path) << text;
  return path.string();
}
}  // namespace

TEST(SceneFile, ParsesEveryKeyAndResolvesPaths) {
  const std::string path = write_temp("full.yaml", R"(map: maps/m.yaml
elevation: /abs/elev.asc
start: [1, 2]
goal: [3.5, 4]
start_heading_deg: 90
mode: apf
dt_s: 0.05
max_time_s: 60
vehicle: {length_m: 2, width_m: 1, footprint_radius_m: 0.6, max_speed_mps: 3, max_accel_mps2: 2,
          max_turn_rate_degps: 45, slope_slowdown_start_deg: 5, max_slope_deg: 25, min_slope_speed_factor: 0.5}
planner: {algorithm: astar, heuristic: octile, exp_weight: literal, connectivity: 4, corner_cutting: true,
          turn_cost_m_per_rad: 0.5, cost_weight: 2, unknown: free, subgoal_radius_m: 1.5, goal_tolerance_m: 0.4, route_lookahead_m: 0,
          plan_clearance_extra_m: 0.2, stagnation_window_s: 6, min_progress_m: 0.3, max_replans: 5,
          mark_radius_m: 1.2, mark_ahead_m: 1}
apf: {variant: traditional, k_att: 2, k_rep: 0.7, influence_radius_m: 2.5, n: 2, attraction_saturation_m: 4,
      k_rep_moving: 3, moving_influence_radius_m: 2}
safety: {static_margin_m: 0.6, moving_margin_m: 1.2, threat_horizon_s: 5, threat_buffer_m: 0.3, filter: false,
         filter_horizon_s: 2, filter_step_s: 0.2}
moving_obstacles:
  - {model: reciprocal, from: [0, 0], to: [1, 1], speed_mps: 0.5, radius_m: 0.4}
  - {id: 7, model: sinusoidal, from: [0, 0], to: [5, 0], amplitude_m: 2, wavelength_m: 3, phase_s: 1.5}
camera: {eye: [-5, -5, 12], target: [2, 2, 0], fov_deg: 50}
)");
  auto f = ridgeline::pipeline::load_scene(path);
  ASSERT_TRUE(f) << f.error().message;
  EXPECT_EQ(f->terrain.path, (std::filesystem::path(path).parent_path() / "maps/m.yaml").string());
  EXPECT_EQ(f->terrain.elevation_path, "/abs/elev.asc");
  EXPECT_NEAR(f->setup.start_heading_rad, kPi / 2, 1e-12);
  EXPECT_EQ(f->params.mode, rp::LocalMode::kApfOnly);
  EXPECT_NEAR(f->params.vehicle.max_turn_rate_radps, kPi / 4, 1e-12);
  EXPECT_EQ(f->params.search.connectivity, rp::Connectivity::kFour);
  EXPECT_EQ(f->params.search.heuristic, rp::Heuristic::kOctile);
  EXPECT_EQ(f->params.search.turn_cost_m_per_rad, 0.5);
  EXPECT_EQ(f->params.fusion.max_replans, 5);
  EXPECT_EQ(f->params.apf.variant, rp::ApfVariant::kTraditional);
  EXPECT_EQ(f->params.apf.goal_exponent, 2.0);
  EXPECT_FALSE(f->params.safety.safety_filter);
  ASSERT_EQ(f->setup.moving_obstacles.size(), 2U);
  EXPECT_EQ(f->setup.moving_obstacles[0].id, 0);
  EXPECT_EQ(f->setup.moving_obstacles[1].id, 7);
  EXPECT_EQ(f->setup.moving_obstacles[1].model, rp::MotionModel::kSinusoidal);
  ASSERT_TRUE(f->camera.has_value());
  EXPECT_EQ(f->camera->eye_m[2], 12.0);
  EXPECT_EQ(f->camera->target_m[0], 2.0);
  EXPECT_EQ(f->camera->fov_deg, 50.0);
  std::filesystem::remove_all(std::filesystem::path(path).parent_path());
}

// The shipped reference scene lists every key with the library's default: it must stay true.
TEST(SceneFile, ReferenceSceneStatesTheDefaults) {
  auto f = ridgeline::pipeline::load_scene(scene_path("reference_all_keys"));
  ASSERT_TRUE(f) << f.error().message;
  const rp::SimulationParams d;
  const rp::SimulationParams& p = f->params;
  EXPECT_EQ(p.mode, d.mode);
  EXPECT_EQ(p.dt_s, d.dt_s);
  EXPECT_EQ(p.max_time_s, d.max_time_s);
  const auto vehicle_values = [](const rp::VehicleParams& x) {
    return std::vector<double>{x.length_m,
                               x.width_m,
                               x.footprint_radius_m,
                               x.max_speed_mps,
                               x.max_accel_mps2,
                               x.slope_slowdown_start_deg,
                               x.max_slope_deg,
                               x.min_slope_speed_factor,
                               x.max_climb_deg,
                               x.safe_climb_deg,
                               x.max_descent_deg,
                               x.safe_descent_deg,
                               x.max_roll_deg,
                               x.safe_roll_deg,
                               x.mass_kg,
                               x.rolling_resistance_coeff,
                               x.descent_recovery_fraction};
  };
  const std::vector<double> v = vehicle_values(p.vehicle);
  const std::vector<double> dv = vehicle_values(d.vehicle);
  for (std::size_t i = 0; i < std::size(v); ++i) {
    EXPECT_EQ(v[i], dv[i]) << "vehicle value " << i;
  }
  EXPECT_NEAR(p.vehicle.max_turn_rate_radps, d.vehicle.max_turn_rate_radps, 1e-12);
  EXPECT_EQ(p.search.algorithm, d.search.algorithm);
  EXPECT_EQ(p.search.heuristic, d.search.heuristic);
  EXPECT_EQ(p.search.exp_weight, d.search.exp_weight);
  EXPECT_EQ(p.search.connectivity, d.search.connectivity);
  EXPECT_EQ(p.search.allow_corner_cutting, d.search.allow_corner_cutting);
  EXPECT_EQ(p.search.objective, d.search.objective);
  EXPECT_EQ(p.direction_aware, d.direction_aware);
  EXPECT_EQ(p.search.turn_cost_m_per_rad, d.search.turn_cost_m_per_rad);
  EXPECT_EQ(p.search.cost_weight, d.search.cost_weight);
  EXPECT_EQ(p.search.unknown_policy, d.search.unknown_policy);
  const double fz[] = {
      p.fusion.subgoal_radius_m,       p.fusion.goal_tolerance_m,     p.fusion.route_lookahead_m,
      p.fusion.plan_clearance_extra_m, p.fusion.stagnation_window_s,  p.fusion.stagnation_window_avoiding_s,
      p.fusion.min_progress_m,         p.fusion.mark_radius_m,        p.fusion.mark_ahead_m,
      p.fusion.oscillation_factor,     p.fusion.goal_braking_fraction};
  const double dfz[] = {
      d.fusion.subgoal_radius_m,       d.fusion.goal_tolerance_m,     d.fusion.route_lookahead_m,
      d.fusion.plan_clearance_extra_m, d.fusion.stagnation_window_s,  d.fusion.stagnation_window_avoiding_s,
      d.fusion.min_progress_m,         d.fusion.mark_radius_m,        d.fusion.mark_ahead_m,
      d.fusion.oscillation_factor,     d.fusion.goal_braking_fraction};
  for (std::size_t i = 0; i < std::size(fz); ++i) {
    EXPECT_EQ(fz[i], dfz[i]) << "planner value " << i;
  }
  EXPECT_EQ(p.fusion.max_replans, d.fusion.max_replans);
  EXPECT_EQ(p.apf.variant, d.apf.variant);
  EXPECT_EQ(p.profile, d.profile);
  const double a[] = {p.apf.k_att,
                      p.apf.k_rep,
                      p.apf.influence_radius_m,
                      p.apf.goal_exponent,
                      p.apf.attraction_saturation_m,
                      p.apf.goal_factor_saturation_m,
                      p.apf.k_rep_moving,
                      p.apf.moving_influence_radius_m};
  const double da[] = {d.apf.k_att,
                       d.apf.k_rep,
                       d.apf.influence_radius_m,
                       d.apf.goal_exponent,
                       d.apf.attraction_saturation_m,
                       d.apf.goal_factor_saturation_m,
                       d.apf.k_rep_moving,
                       d.apf.moving_influence_radius_m};
  for (std::size_t i = 0; i < std::size(a); ++i) {
    EXPECT_EQ(a[i], da[i]) << "apf value " << i;
  }
  const double sf[] = {p.safety.static_margin_m, p.safety.moving_margin_m,    p.safety.threat_horizon_s,
                       p.safety.threat_buffer_m, p.safety.filter_horizon_s,   p.safety.filter_step_s,
                       p.safety.filter_buffer_m, p.safety.turn_back_margin_m, p.safety.prediction_sigmas};
  const double dsf[] = {d.safety.static_margin_m, d.safety.moving_margin_m,    d.safety.threat_horizon_s,
                        d.safety.threat_buffer_m, d.safety.filter_horizon_s,   d.safety.filter_step_s,
                        d.safety.filter_buffer_m, d.safety.turn_back_margin_m, d.safety.prediction_sigmas};
  for (std::size_t i = 0; i < std::size(sf); ++i) {
    EXPECT_EQ(sf[i], dsf[i]) << "safety value " << i;
  }
  EXPECT_EQ(p.safety.safety_filter, d.safety.safety_filter);
  EXPECT_EQ(p.safety.predict_with_model, d.safety.predict_with_model);
  EXPECT_EQ(p.safety.predict_turn_back, d.safety.predict_turn_back);
  EXPECT_EQ(p.safety.predict_turn_rate, d.safety.predict_turn_rate);
  EXPECT_EQ(p.safety.predict_weave, d.safety.predict_weave);
  EXPECT_EQ(p.safety.weave_margin_m, d.safety.weave_margin_m);
  EXPECT_EQ(p.safety.predict_turn_points, d.safety.predict_turn_points);
  EXPECT_EQ(p.safety.predict_patrol, d.safety.predict_patrol);
  EXPECT_EQ(p.safety.predict_weave_path, d.safety.predict_weave_path);
  EXPECT_EQ(p.safety.filter_comfort_m, d.safety.filter_comfort_m);
  EXPECT_NEAR(p.safety.filter_turn_gate_rad, d.safety.filter_turn_gate_rad, 1e-12);
  EXPECT_EQ(p.safety.filter_fan_headings, d.safety.filter_fan_headings);
  EXPECT_EQ(p.sensing.observed, d.sensing.observed);
  const double se[] = {p.sensing.range_m, p.sensing.rate_hz, p.sensing.position_noise_m, p.sensing.accel_noise_mps2,
                       p.sensing.track_timeout_s};
  const double dse[] = {d.sensing.range_m, d.sensing.rate_hz, d.sensing.position_noise_m, d.sensing.accel_noise_mps2,
                        d.sensing.track_timeout_s};
  for (std::size_t i = 0; i < std::size(se); ++i) {
    EXPECT_EQ(se[i], dse[i]) << "sensing value " << i;
  }
  EXPECT_EQ(p.sensing.seed, d.sensing.seed);
  EXPECT_EQ(p.dwa.speed_samples, d.dwa.speed_samples);
  EXPECT_EQ(p.dwa.turn_samples, d.dwa.turn_samples);
  const double dw[] = {p.dwa.heading_weight, p.dwa.clearance_weight, p.dwa.velocity_weight, p.dwa.clearance_cap_m,
                       p.dwa.horizon_s};
  const double ddw[] = {d.dwa.heading_weight, d.dwa.clearance_weight, d.dwa.velocity_weight, d.dwa.clearance_cap_m,
                        d.dwa.horizon_s};
  for (std::size_t i = 0; i < std::size(dw); ++i) {
    EXPECT_EQ(dw[i], ddw[i]) << "dwa value " << i;
  }
  ASSERT_EQ(f->setup.moving_obstacles.size(), 1U);
  const rp::MovingObstacle o = f->setup.moving_obstacles[0];
  const rp::MovingObstacle od;
  EXPECT_EQ(o.model, od.model);
  EXPECT_EQ(o.speed_mps, od.speed_mps);
  EXPECT_EQ(o.radius_m, od.radius_m);
  EXPECT_EQ(o.amplitude_m, od.amplitude_m);
  EXPECT_EQ(o.wavelength_m, od.wavelength_m);
  EXPECT_EQ(o.phase_s, od.phase_s);
  // And it runs.
  EXPECT_EQ(run(load("reference_all_keys")).metrics.status, rp::RunStatus::kReached);
}

TEST(SceneFile, ErrorsNameTheKeyAndLine) {
  const std::map<std::string, std::pair<std::string, std::string>> cases{
      {"unknown_top.yaml", {"map: m.yaml\nstart: [0, 0]\ngoal: [1, 1]\nspeed: 3\n", ":4: unknown key `speed`"}},
      {"unknown_nested.yaml",
       {"map: m.yaml\nstart: [0, 0]\ngoal: [1, 1]\napf:\n  k_att: 1\n  kreps: 2\n", ":6: unknown key `apf.kreps`"}},
      {"wrong_type.yaml",
       {"map: m.yaml\nstart: [0, 0]\ngoal: [1, 1]\nvehicle:\n  max_speed_mps: fast\n",
        ":5: `vehicle.max_speed_mps` must be a number"}},
      {"bad_point.yaml", {"map: m.yaml\nstart: [0]\ngoal: [1, 1]\n", ":2: `start` must be a list of two numbers"}},
      {"missing.yaml", {"map: m.yaml\nstart: [0, 0]\n", "missing required key `goal`"}},
      {"bad_model.yaml",
       {"map: m.yaml\nstart: [0, 0]\ngoal: [1, 1]\nmoving_obstacles:\n  - {model: teleport, from: [0, 0], to: [1, "
        "0]}\n",
        ":5: `moving_obstacles[0].model` must be one of"}},
      {"bad_range.yaml", {"map: m.yaml\nstart: [0, 0]\ngoal: [1, 1]\ndt_s: -1\n", ":4: `dt_s` must be > 0"}},
      {"bad_camera.yaml",
       {"map: m.yaml\nstart: [0, 0]\ngoal: [1, 1]\ncamera:\n  eye: [0, 1]\n  target: [0, 0, 0]\n",
        ":5: `camera.eye` must be a list of three numbers"}},
      {"camera_key.yaml",
       {"map: m.yaml\nstart: [0, 0]\ngoal: [1, 1]\ncamera:\n  eye: [0, 1, 2]\n  target: [0, 0, 0]\n  zoom: 2\n",
        ":7: unknown key `camera.zoom`"}},
  };
  for (const auto& [name, c] : cases) {
    const std::string path = write_temp(name, c.first);
    auto f = ridgeline::pipeline::load_scene(path);
    ASSERT_FALSE(f) << name;
    EXPECT_NE(f.error().message.find(c.second), std::string::npos) << name << ": " << f.error().message;
    EXPECT_NE(f.error().message.find(path), std::string::npos) << name;
  }
  std::filesystem::remove_all(std::filesystem::path(write_temp("last.yaml", "")).parent_path());
}

// ---- A seeded batch of random dynamic scenes ----------------------------------------------------

namespace {

struct BatchStats {
  int runs{0};
  int reached{0};
  int collisions{0};
  int timeouts{0};
  int unreachable{0};
  int margin_violations{0};
  int runs_with_violations{0};
  double min_moving{std::numeric_limits<double>::infinity()};
  double min_static{std::numeric_limits<double>::infinity()};
};

// A 30 m x 20 m map (0.5 m cells) with 5 random blocks, a start on the left and a goal on the
// right, and 3 to 6 moving obstacles of all three models whose paths keep clear of the blocks, of
// the start and of the goal (an obstacle parked on the goal would make it unreachable by design).
rp::SimulationScene random_scene(std::uint64_t seed, const rp::SimulationParams& params) {
  ridgeline::Random rng(seed);
  rp::SimulationScene s;
  s.grid = open_grid(60, 40, 0.5);
  s.start = Position(2.0, rng.uniform(3.0, 17.0));
  s.goal = Position(28.0, rng.uniform(3.0, 17.0));
  for (int k = 0; k < 5; ++k) {
    for (int attempt = 0; attempt < 50; ++attempt) {
      const double cx = rng.uniform(6.0, 24.0);
      const double cy = rng.uniform(1.0, 19.0);
      const double hw = rng.uniform(0.5, 1.5);
      const double hh = rng.uniform(0.5, 2.0);
      auto far = [&](const Position& p) { return std::abs(p.x() - cx) > hw + 2.5 || std::abs(p.y() - cy) > hh + 2.5; };
      if (far(s.start) && far(s.goal)) {
        block(s.grid, cx - hw, cx + hw, cy - hh, cy + hh);
        break;
      }
    }
  }
  const rp::StaticField field(s.grid);
  const double keep = params.vehicle.footprint_radius_m + params.safety.moving_margin_m + 1.5;
  const int n = rng.uniform_int(3, 6);
  for (int k = 0; k < n; ++k) {
    for (int attempt = 0; attempt < 200; ++attempt) {
      rp::MovingObstacle o;
      o.id = k;
      const int m = rng.uniform_int(0, 3);
      o.model = m == 0 ? rp::MotionModel::kConstantVelocity
                       : (m == 3 ? rp::MotionModel::kSinusoidal : rp::MotionModel::kReciprocal);
      o.speed_mps = rng.uniform(0.5, 1.0);
      o.radius_m = rng.uniform(0.3, 0.6);
      const double o_from_second = rng.uniform(1.0, 19.0);  // drawn first, as gcc evaluated the arguments
      const double o_from_first = rng.uniform(6.0, 24.0);
      o.from = Position(o_from_first, o_from_second);
      const double o_to_second = rng.uniform(1.0, 19.0);  // drawn first, as gcc evaluated the arguments
      const double o_to_first = rng.uniform(6.0, 24.0);
      o.to = Position(o_to_first, o_to_second);
      o.phase_s = rng.uniform(0.0, 20.0);
      o.amplitude_m = rng.uniform(0.5, 2.0);
      o.wavelength_m = rng.uniform(4.0, 10.0);
      if ((o.to - o.from).norm() < 4.0) {
        continue;
      }
      // Keep every obstacle's whole path clear of blocks, start and goal; constant-velocity ones
      // are checked until they leave the map.
      bool ok = true;
      for (double t = 0.0; t < 120.0 && ok; t += 0.25) {
        const Position p = o.position(t);
        if (p.x() < -2 || p.y() < -2 || p.x() > 32 || p.y() > 22) {
          break;
        }
        ok = field.clearance_m(p) > o.radius_m + 0.3 && (p - s.start).norm() > o.radius_m + keep &&
             (p - s.goal).norm() > o.radius_m + keep;
      }
      if (ok) {
        s.moving_obstacles.push_back(o);
        break;
      }
    }
  }
  return s;
}

BatchStats run_batch(int count, std::uint64_t seed0, rp::SimulationParams params) {
  BatchStats b;
  params.max_time_s = 120.0;
  for (int i = 0; i < count; ++i) {
    const rp::SimulationScene scene = random_scene(seed0 + static_cast<std::uint64_t>(i), params);
    params.sensing.seed = seed0 + static_cast<std::uint64_t>(i);  // each scene's sensor noise its own
    auto sim = rp::Simulation::create(scene, params);
    if (!sim) {
      ADD_FAILURE() << "scene " << i << ": " << sim.error().message;
      continue;
    }
    const auto r = sim->run();
    if (const char* dump = std::getenv("RIDGELINE_BATCH_DUMP"); dump != nullptr && std::stoull(dump) == seed0 + i) {
      const std::size_t n = scene.moving_obstacles.size();
      for (std::size_t k = 0; k < r.trajectory.size(); ++k) {
        const auto& t = r.trajectory[k];
        std::printf("%.1f %.3f %.3f h %.3f v %.3f sub %d cs %.3f cm %.3f %s", t.t_s, t.state.position.x(),
                    t.state.position.y(), t.state.heading_rad, t.state.speed_mps, t.subgoal, t.clearance_static_m,
                    t.clearance_moving_m, rp::to_string(t.mode));
        for (std::size_t j = 0; j < n; ++j) {
          std::printf(" | %.2f %.2f", r.obstacles[k * n + j].position.x(), r.obstacles[k * n + j].position.y());
        }
        std::printf("\n");
      }
    }
    ++b.runs;
    b.reached += r.metrics.status == rp::RunStatus::kReached;
    b.collisions += r.metrics.status == rp::RunStatus::kCollision;
    b.timeouts += r.metrics.status == rp::RunStatus::kTimeout;
    b.unreachable += r.metrics.status == rp::RunStatus::kUnreachable;
    b.margin_violations += r.metrics.margin_violations;
    EXPECT_LE(r.metrics.replans, params.fusion.max_replans);
    EXPECT_NE(r.metrics.status, rp::RunStatus::kRunning);
    b.runs_with_violations += r.metrics.margin_violations > 0;
    b.min_moving = std::min(b.min_moving, r.metrics.min_clearance_moving_m);
    if (std::getenv("RIDGELINE_BATCH_VERBOSE") != nullptr) {
      std::printf("seed %llu %s min static %.3f moving %.3f replans %d (%s)\n",
                  static_cast<unsigned long long>(seed0 + i), rp::to_string(r.metrics.status),
                  r.metrics.min_clearance_static_m, r.metrics.min_clearance_moving_m, r.metrics.replans,
                  r.metrics.reason.c_str());
    }
    b.min_static = std::min(b.min_static, r.metrics.min_clearance_static_m);
    if (std::getenv("RIDGELINE_BATCH_VERBOSE") != nullptr && r.metrics.margin_violations > 0) {
      for (const auto& e : r.events) {
        if (e.type == rp::EventType::kMarginViolation) {
          std::printf("seed %llu t %.1f %s id %d clearance %.3f at (%.2f, %.2f)\n",
                      static_cast<unsigned long long>(seed0 + i), e.t_s, e.kind.c_str(), e.index, e.value,
                      e.position.x(), e.position.y());
        }
      }
    }
    if (r.metrics.status == rp::RunStatus::kCollision) {
      ADD_FAILURE() << "seed " << seed0 + i << ": " << r.metrics.reason;
    }
  }
  return b;
}

void print_batch(const char* what, const BatchStats& b) {
  std::printf("random dynamic scenes, %s: %d runs, %d reached (%.1f%%), %d unreachable, %d timeouts, %d collisions\n",
              what, b.runs, b.reached, 100.0 * b.reached / std::max(b.runs, 1), b.unreachable, b.timeouts,
              b.collisions);
  std::printf("margin violations: %d in %d runs; min clearance static %.3f m, moving %.3f m\n", b.margin_violations,
              b.runs_with_violations, b.min_static, b.min_moving);
}

}  // namespace

// 200 seeded random dynamic scenes with the obstacles known and predicted by their motion models
// (the oracle): no collision and no margin broken at all, and the success rate held below.
TEST(RandomDynamicScenes, TwoHundredSeededScenesNoCollisionsWithModelPrediction) {
  rp::SimulationParams params;
  params.sensing.observed = false;
  params.safety.predict_with_model = true;
  const BatchStats b = run_batch(200, 1000, params);
  print_batch("model prediction", b);
  EXPECT_EQ(b.runs, 200);
  EXPECT_EQ(b.collisions, 0);
  EXPECT_GE(b.reached, kRandomBatchMinReached);
  EXPECT_EQ(b.runs_with_violations, 0);  // measured: 0 since the 4 s filter horizon (6 runs before)
}

// The same scenes with the defaults: the obstacles observed (sensor and Kalman filter). No
// collision, and the success rate held; the margins are broken in some runs (issue 14's target is
// none), so their count is held where it was measured, to catch a regression, not as the target.
TEST(RandomDynamicScenes, TwoHundredSeededScenesNoCollisionsObserved) {
  const rp::SimulationParams params;
  ASSERT_TRUE(params.sensing.observed);
  const BatchStats b = run_batch(200, 1000, params);
  print_batch("observed (the default)", b);
  EXPECT_EQ(b.runs, 200);
  EXPECT_EQ(b.collisions, 0);
  // Measured: 192 reached (6 local minima and 2 time-outs in crowded scenes, up to six obstacles
  // on a 30 x 20 m map, where the filter's comfort room keeps the vehicle back), 3 runs breaking a
  // margin, since the comfort room; before it, 198 and 6 (each scene with its own sensor noise).
  // With one noise seed for all scenes: 196 and 5; before the weave paths, 194 (and 2 time-outs)
  // and 7; before the patrol prediction, 196 and 21.
  EXPECT_GE(b.reached, 192);
  EXPECT_LE(b.runs_with_violations, 3);
}

// ---- The `ridgeline simulate` run directory (the contract with the renderer) --------------------

namespace {
std::string read_all(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}
std::size_t lines(const std::string& s) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')); }
}  // namespace

TEST(SimulateCommand, WritesTheRunDirectoryDeterministically) {
  const auto dir = std::filesystem::temp_directory_path() / ("ridgeline_simulate_test_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  const std::string exe = RIDGELINE_CLI_EXE;
  auto run_cli = [&](const std::string& out) {
    const std::string cmd = "'" + exe + "' simulate '" + scene_path("fig7_dynamic") + "' --out '" + out + "' --quiet";
    return std::system(cmd.c_str());
  };
  ASSERT_EQ(run_cli((dir / "a").string()), 0);
  ASSERT_EQ(run_cli((dir / "b").string()), 0);
  const auto a = dir / "a";
  for (const char* f :
       {"trajectory.csv", "obstacles.csv", "events.json", "run.json", "plan.json", "grid/cost.asc", "run.png"}) {
    EXPECT_TRUE(std::filesystem::exists(a / f)) << f;
  }
  EXPECT_FALSE(std::filesystem::exists(a / "grid/elevation.asc"));  // a flat 2D map
  const std::string traj = read_all(a / "trajectory.csv");
  const std::string obs = read_all(a / "obstacles.csv");
  EXPECT_EQ(traj.substr(0, traj.find('\n')), "t,x,y,z,heading,speed,subgoal,dist_static,dist_moving,mode");
  EXPECT_EQ(obs.substr(0, obs.find('\n')), "t,id,x,y,radius");
  EXPECT_EQ(lines(obs) - 1, 3 * (lines(traj) - 1));
  EXPECT_EQ(traj, read_all(dir / "b" / "trajectory.csv"));  // bit for bit
  EXPECT_EQ(obs, read_all(dir / "b" / "obstacles.csv"));
  EXPECT_EQ(read_all(a / "events.json"), read_all(dir / "b" / "events.json"));
  const auto run = nlohmann::json::parse(read_all(a / "run.json"));
  for (const char* k :
       {"status", "time_to_goal_s", "path_length_m", "path_length_3d_m", "min_clearance_static_m",
        "min_clearance_moving_m", "replans", "step_compute_us", "dt_s", "start", "goal", "vehicle", "scene"}) {
    EXPECT_TRUE(run.contains(k)) << k;
  }
  EXPECT_EQ(run["status"], "reached");
  for (const char* k : {"length_m", "width_m", "footprint_radius_m", "max_speed_mps"}) {
    EXPECT_TRUE(run["vehicle"].contains(k)) << k;
  }
  const auto events = nlohmann::json::parse(read_all(a / "events.json"));
  ASSERT_TRUE(events.is_array());
  EXPECT_EQ(events.back()["type"], "goal_reached");
  const auto plan = nlohmann::json::parse(read_all(a / "plan.json"));
  EXPECT_GE(plan["path"].size(), 2U);
  EXPECT_GE(plan["waypoints"].size(), 2U);
  EXPECT_TRUE(plan["replans"].is_array());
  // The terrain scene also writes the elevation grid.
  const std::string cmd =
      "'" + exe + "' simulate '" + scene_path("terrain_ridge") + "' --out '" + (dir / "t").string() + "' --quiet";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_TRUE(std::filesystem::exists(dir / "t" / "grid/elevation.asc"));
  // A scene that cannot reach its goal exits with the no-path code (4).
  const std::string stuck =
      "'" + exe + "' simulate '" + scene_path("fig6_apf_only") + "' --out '" + (dir / "s").string() + "' --quiet";
  const int rc = std::system(stuck.c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 4);
  std::filesystem::remove_all(dir);
}
