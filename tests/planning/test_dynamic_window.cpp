// The dynamic window approach (DynamicWindow.hpp), the reference local planner of `mode: dwa`.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "ridgeline/planning/DynamicWindow.hpp"
#include "ridgeline/planning/StaticField.hpp"

namespace ridgeline::planning {
namespace {

grid::CostGrid open_map(int w, int h) {
  grid::GridGeometry g;
  g.width = w;
  g.height = h;
  g.resolution_m = 0.5;
  return grid::CostGrid(g);
}

// The planner on `grid` with the default vehicle and the paper's static margin (0.5 m; the moving
// one, 1.0 m, comes with each prediction).
struct Window {
  explicit Window(const grid::CostGrid& grid) : field(grid), dwa({}, vehicle, field, 0.5) {}
  StaticField field;
  VehicleParams vehicle;
  DynamicWindow dwa;
};

VehicleState at(double x, double y, double speed_mps) {
  VehicleState s;
  s.position = Position(x, y);
  s.speed_mps = speed_mps;
  return s;
}

std::vector<double> times() {
  std::vector<double> t{0.1};
  for (int k = 1; k <= 10; ++k) {
    t.push_back(0.1 + 0.25 * k);
  }
  return t;
}

TEST(DynamicWindow, DrivesTowardsAVisibleTargetWithinTheWindow) {
  const Window w(open_map(60, 60));
  const VehicleParams& vehicle = w.vehicle;
  const VehicleState s = at(10, 15, 0.5);
  const VehicleCommand c = w.dwa.plan(s, Position(20, 15), 0.1, times(), {}, 0, vehicle.max_speed_mps);
  EXPECT_NEAR(c.heading_rad, 0.0, 1e-9);  // straight at it
  EXPECT_GT(c.speed_mps, s.speed_mps);    // and faster, by at most one step of acceleration
  EXPECT_LE(c.speed_mps, s.speed_mps + vehicle.max_accel_mps2 * 0.1 + 1e-12);
  // A target to the left: it turns left, by no more than one step of the turn rate.
  const VehicleCommand left = w.dwa.plan(s, Position(10, 25), 0.1, times(), {}, 0, vehicle.max_speed_mps);
  EXPECT_GT(left.heading_rad, 0.0);
  EXPECT_LE(left.heading_rad, vehicle.max_turn_rate_radps * 0.1 + 1e-12);
}

// An obstacle disc coming straight at the vehicle: the chosen arc keeps the moving margin to its
// predicted positions, where driving on would not.
TEST(DynamicWindow, KeepsTheMovingMarginToPredictedObstacles) {
  const Window w(open_map(60, 60));
  const VehicleState s = at(10, 15, 1.0);
  const std::vector<double> t = times();
  std::vector<PredictedObstacle> predicted;
  for (double tk : t) {
    const Position at_k(16.0 - 1.0 * tk, 15.0);  // 6 m ahead, closing at 1 m/s
    predicted.push_back({at_k, at_k, 0.5, 1.0});
  }
  const VehicleCommand c = w.dwa.plan(s, Position(25, 15), 0.1, t, predicted, 1, w.vehicle.max_speed_mps);
  // Held, the straight arc at 1 m/s ends 6 - 2 * 2.6 = 0.8 m from the obstacle's centre: inside
  // the margin. The chosen arc (its turn rate spread over the step) keeps footprint + radius +
  // margin = 0.3 + 0.5 + 1.0 m from every predicted position.
  const double rate = wrap_angle(c.heading_rad - s.heading_rad) / 0.1;
  for (std::size_t k = 0; k < t.size(); ++k) {
    const double h = rate * t[k];
    const Position p = std::abs(rate) < 1e-9
                           ? s.position + c.speed_mps * t[k] * Position(1.0, 0.0)
                           : s.position + (c.speed_mps / rate) * Position(std::sin(h), 1.0 - std::cos(h));
    EXPECT_GE((p - predicted[k].a).norm(), 1.8 - 1e-9) << "t " << t[k];
  }
}

// A wall across the way: the arcs into it are not admissible once the vehicle could no longer stop
// before the margin, so it brakes rather than drives on.
TEST(DynamicWindow, BrakesBeforeAWallItCannotPass) {
  grid::CostGrid grid = open_map(60, 60);
  for (int y = 0; y < 60; ++y) {
    for (int x = 30; x < 32; ++x) {
      grid.at(grid::Index(x, y)) = grid::CostGrid::kLethal;  // a wall at x = 15-16 m
    }
  }
  const Window w(grid);
  const VehicleState s = at(13.0, 15, 1.5);  // 2 m from the wall: 1.2 m beyond footprint and margin
  const VehicleCommand c = w.dwa.plan(s, Position(25, 15), 0.1, times(), {}, 0, w.vehicle.max_speed_mps);
  EXPECT_LT(c.speed_mps, s.speed_mps);
}

}  // namespace
}  // namespace ridgeline::planning
