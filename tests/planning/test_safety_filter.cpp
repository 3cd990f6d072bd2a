// The safety filter on its own: what it keeps, what it changes, against a wall and a moving obstacle.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "TestGrids.hpp"
#include "ridgeline/planning/SafetyFilter.hpp"

namespace rp = ridgeline::planning;
namespace rg = ridgeline::grid;

namespace {

// Full speed everywhere (flat ground).
class FlatSpeed : public rp::SpeedRule {
 public:
  explicit FlatSpeed(double vmax) : vmax_(vmax) {}
  double limit(const rp::VehicleState&, const rp::VehicleCommand&, double) const override { return vmax_; }

 private:
  double vmax_;
};

// A 30 x 20 m field of 0.5 m cells, with a wall of lethal cells from x = 15 m on when `wall`.
rg::CostGrid field_grid(bool wall) {
  rg::CostGrid grid = ridgeline::test::empty_grid(60, 40, 0.5);
  for (int y = 0; wall && y < 40; ++y) {
    for (int x = 30; x < 60; ++x) {
      grid.at(rg::Index(x, y)) = rg::CostGrid::kLethal;
    }
  }
  return grid;
}

rp::VehicleState at(double x, double y, double heading, double speed) {
  rp::VehicleState s;
  s.position = rp::Position(x, y);
  s.heading_rad = heading;
  s.speed_mps = speed;
  return s;
}

}  // namespace

TEST(SafetyFilter, KeepsASafeCommandAndTurnsAwayFromAWall) {
  rp::SimulationParams params;
  const FlatSpeed speed(params.vehicle.max_speed_mps);
  const double v = params.vehicle.max_speed_mps;
  // Open ground: the command stands.
  const rp::StaticField open(field_grid(false));
  rp::SafetyFilter free_filter(params, open, speed);
  EXPECT_GE(free_filter.steps(), 2);
  EXPECT_DOUBLE_EQ(free_filter.time_of(0), params.dt_s);
  bool overridden = true;
  const rp::VehicleCommand east{0.0, v};
  const rp::VehicleCommand kept = free_filter.filter(at(5.0, 10.0, 0.0, v), east, v, overridden);
  EXPECT_FALSE(overridden);
  EXPECT_EQ(kept.heading_rad, east.heading_rad);
  EXPECT_EQ(kept.speed_mps, east.speed_mps);
  // A wall 1.2 m ahead at full speed: held, the rollout breaks the margin; the filter changes it
  // to a command that keeps it (turning along the wall or braking).
  const rp::StaticField walled(field_grid(true));
  rp::SafetyFilter filter(params, walled, speed);
  const rp::VehicleState near_wall =
      at(15.0 - params.vehicle.footprint_radius_m - params.safety.static_margin_m - 0.7, 10.0, 0.0, v);
  EXPECT_FALSE(filter.hold_slack(near_wall, east).safe());
  const rp::VehicleCommand changed = filter.filter(near_wall, east, v, overridden);
  EXPECT_TRUE(overridden);
  // Turned: the fan's headings are multiples of pi / (filter_fan_headings / 2) = 0.39 rad apart.
  EXPECT_TRUE(changed.speed_mps < east.speed_mps || std::abs(changed.heading_rad) > 0.3)
      << changed.heading_rad << " rad, " << changed.speed_mps << " m/s";
  // Heading away from the wall is safe held, and kept.
  const rp::VehicleCommand west{M_PI, v};
  EXPECT_TRUE(filter.hold_slack(at(13.0, 10.0, M_PI, v), west).safe());
}

TEST(SafetyFilter, YieldsToAMovingObstacleOnlyWhenItsPredictionComesClose) {
  rp::SimulationParams params;
  const FlatSpeed speed(params.vehicle.max_speed_mps);
  const double v = params.vehicle.max_speed_mps;
  const rp::StaticField open(field_grid(false));
  rp::SafetyFilter filter(params, open, speed);
  const rp::VehicleState s = at(5.0, 10.0, 0.0, v);
  const rp::VehicleCommand east{0.0, v};
  // An obstacle of 0.5 m coming head-on at 1 m/s from 4 m ahead, predicted at every rollout time.
  std::vector<rp::PredictedObstacle> predicted;
  for (int k = 0; k < filter.steps(); ++k) {
    const rp::Position at_k(9.0 - filter.time_of(k), 10.0);
    predicted.push_back({at_k, at_k, 0.5, 1.0});
  }
  filter.set_obstacles(predicted);
  EXPECT_FALSE(filter.hold_slack(s, east).safe());
  bool overridden = false;
  (void)filter.filter(s, east, v, overridden);
  EXPECT_TRUE(overridden);
  EXPECT_TRUE(filter.yielded_to_moving());  // waiting for it: not a local minimum
  // The same obstacle predicted to stay 15 m away: nothing to yield to.
  for (auto& p : predicted) {
    p.a = p.b = rp::Position(20.0, 10.0);
  }
  filter.set_obstacles(predicted);
  EXPECT_TRUE(filter.hold_slack(s, east).safe());
  (void)filter.filter(s, east, v, overridden);
  EXPECT_FALSE(overridden);
  EXPECT_FALSE(filter.yielded_to_moving());
}

// Standing inside the filter's buffer beside a wall (pushed there while avoiding), no rollout can
// be safe: its first point is in the buffer too. The fallback must still drive out of the buffer,
// not stand there for good (a stall the random-scene benchmark found).
TEST(SafetyFilter, AVehicleInsideTheBufferDrivesOutOfIt) {
  rp::SimulationParams params;
  const FlatSpeed speed(params.vehicle.max_speed_mps);
  const rp::StaticField walled(field_grid(true));  // wall from x = 15 m
  rp::SafetyFilter filter(params, walled, speed);
  // Footprint gap 0.52 m: within margin + buffer (0.6 m), outside the margin (0.5 m).
  const double x = 15.0 - params.vehicle.footprint_radius_m - 0.52;
  const rp::VehicleState s = at(x, 10.0, (0.5 * M_PI), 0.0);  // facing along the wall (north)
  ASSERT_FALSE(filter.hold_slack(s, rp::VehicleCommand{(0.5 * M_PI), 0.0}).safe());
  bool overridden = false;
  // The planner wants to go on along the wall: nothing is safe, and what is driven leaves the buffer.
  const rp::VehicleCommand c = filter.filter(s, rp::VehicleCommand{(0.5 * M_PI), 1.0}, 1.5, overridden);
  const rp::SafetyFilter::Slack end = filter.hold_slack(s, c);
  EXPECT_GT(end.static_end_m, filter.hold_slack(s, rp::VehicleCommand{(0.5 * M_PI), 0.0}).static_end_m);
  EXPECT_GE(end.static_m + params.safety.filter_buffer_m, 0.0);  // and keeps the margin itself
}
