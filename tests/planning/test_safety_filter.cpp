// The safety filter on its own: what it keeps, what it changes, against a wall and a moving obstacle.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "TestGrids.hpp"
#include "ridgeline/grid/Random.hpp"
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

// n regions around (x, y), within `spread` m, some capsules, each moving on its own, at the
// filter's rollout times; those from `live` on are empty (radius -infinity).
std::vector<rp::PredictedObstacle> random_regions(ridgeline::Random& rng, const rp::SafetyFilter& filter, double x,
                                                  double y, int n, double spread, int live) {
  const auto steps = static_cast<std::size_t>(filter.steps());
  std::vector<rp::PredictedObstacle> predicted(steps * n);
  for (int j = 0; j < n; ++j) {
    const double dy = rng.uniform(-spread, spread);  // drawn first, as gcc evaluated the arguments
    const double dx = rng.uniform(-spread, spread);
    const double vy = rng.uniform(-1.0, 1.0);
    const double vx = rng.uniform(-1.0, 1.0);
    const double drawn_r = rng.uniform(0.2, 0.8);  // drawn for every region: the same draws whatever `live`
    const double r = j < live ? drawn_r : -std::numeric_limits<double>::infinity();
    const double margin = rng.uniform(0.5, 1.0);
    const bool capsule = rng.uniform(0.0, 1.0) < 0.5;
    for (std::size_t k = 0; k < steps; ++k) {
      const double t = filter.time_of(static_cast<int>(k));
      const rp::Position on(x + dx + t * vx, y + dy + t * vy);
      predicted[k * n + j] = {on, capsule ? rp::Position(x + dx - t * vx, y + dy - t * vy) : on, r, margin};
    }
  }
  return predicted;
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

// The comfort pass: a desired command that keeps margin + buffer from a moving obstacle's region,
// but not the comfort room beyond, is left for the closest command that keeps that room too (and
// that is yielding to the obstacle); without comfort, or when no command has that much room, the
// desired command stands.
TEST(SafetyFilter, PrefersCommandsWithComfortRoomWhenThereAreAny) {
  rp::SimulationParams params;
  ASSERT_GT(params.safety.filter_comfort_m, 0.0);
  const FlatSpeed speed(params.vehicle.max_speed_mps);
  const double v = params.vehicle.max_speed_mps;
  const rp::StaticField open(field_grid(false));
  const rp::VehicleState s = at(5.0, 10.0, 0.0, v);
  const rp::VehicleCommand east{0.0, v};
  // A standing obstacle of 0.5 m (margin 1 m) beside the line just ahead: driving east, held or
  // braked, passes it with half the comfort room to spare beyond margin + buffer.
  const double spare = 0.5 * params.safety.filter_comfort_m;
  const double beside = 0.5 + 1.0 + params.vehicle.footprint_radius_m + params.safety.filter_buffer_m + spare;
  auto standing = [&](const rp::SafetyFilter& f) {
    const rp::Position at(6.5, 10.0 + beside);
    return std::vector<rp::PredictedObstacle>(static_cast<std::size_t>(f.steps()), {at, at, 0.5, 1.0});
  };
  auto run = [&](const rp::SimulationParams& p, bool& overridden, bool& yielded) {
    rp::SafetyFilter filter(p, open, speed);
    filter.set_obstacles(standing(filter));
    EXPECT_TRUE(filter.hold_slack(s, east).safe());
    // The rollout point nearest x = 6.5 is within half a step of it (0.19 m at 1.5 m/s over
    // 0.25 s), so at most 0.19^2 / (2 beside) = 0.009 m farther than `spare`.
    EXPECT_NEAR(filter.hold_slack(s, east).moving_m, spare, 0.01);
    const rp::VehicleCommand c = filter.filter(s, east, v, overridden);
    yielded = filter.yielded_to_moving();
    return c;
  };
  bool overridden = false;
  bool yielded = false;
  const rp::VehicleCommand roomy = run(params, overridden, yielded);
  EXPECT_TRUE(overridden);
  EXPECT_TRUE(yielded);
  // Away from the obstacle (a heading to the right, or slower).
  EXPECT_TRUE(roomy.heading_rad < 0.0 || roomy.speed_mps < v) << roomy.heading_rad << " rad, " << roomy.speed_mps;
  // The room it keeps: safe for a filter whose buffer holds the comfort too.
  rp::SimulationParams wide = params;
  wide.safety.filter_buffer_m += params.safety.filter_comfort_m;
  wide.safety.filter_comfort_m = 0.0;
  {
    rp::SafetyFilter check(wide, open, speed);
    check.set_obstacles(standing(check));
    bool o = false;
    const rp::VehicleCommand again = check.filter(s, east, v, o);
    EXPECT_EQ(again.heading_rad, roomy.heading_rad);
    EXPECT_EQ(again.speed_mps, roomy.speed_mps);
  }
  // Without comfort: the closest safe command, the desired one.
  rp::SimulationParams none = params;
  none.safety.filter_comfort_m = 0.0;
  rp::VehicleCommand kept = run(none, overridden, yielded);
  EXPECT_FALSE(overridden);
  EXPECT_FALSE(yielded);
  EXPECT_EQ(kept.heading_rad, east.heading_rad);
  // More comfort than any command can keep (the obstacle is 3 m away): the desired one too.
  rp::SimulationParams huge = params;
  huge.safety.filter_comfort_m = 50.0;
  kept = run(huge, overridden, yielded);
  EXPECT_FALSE(overridden);
  EXPECT_EQ(kept.heading_rad, east.heading_rad);
  EXPECT_EQ(kept.speed_mps, east.speed_mps);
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

// The filter only looks at the regions that can be nearest to a rollout. The oracle: a held
// rollout does not depend on the obstacles, so its slack against many regions is the least of its
// slacks against each alone (which no pruning can drop), to the bit.
TEST(SafetyFilter, SlackAgainstManyObstaclesIsTheLeastAgainstEachAlone) {
  rp::SimulationParams params;
  const FlatSpeed speed(params.vehicle.max_speed_mps);
  const rp::StaticField walled(field_grid(true));
  rp::SafetyFilter all(params, walled, speed);
  rp::SafetyFilter one(params, walled, speed);
  ridgeline::Random rng(8);
  const int n = 60;
  const auto steps = static_cast<std::size_t>(all.steps());
  int nearest_changed = 0;  // trials where the nearest region along the rollout is not the nearest now
  for (int trial = 0; trial < 200; ++trial) {
    const double y = rng.uniform(5.0, 15.0);  // drawn first, as gcc evaluated the arguments
    const double x = rng.uniform(3.0, 10.0);
    const double heading = rng.uniform(-M_PI, M_PI);
    // Up to above the top speed (a vehicle that still has to slow down).
    const rp::VehicleState s = at(x, y, heading, rng.uniform(0.5, 1.3) * params.vehicle.max_speed_mps);
    const rp::VehicleCommand c{heading + rng.uniform(-0.5, 0.5), params.vehicle.max_speed_mps};
    // Regions within 12 m, some capsules, each moving on its own.
    const std::vector<rp::PredictedObstacle> predicted = random_regions(rng, all, x, y, n, 12.0, n);
    all.set_obstacles(predicted);
    const rp::SafetyFilter::Slack together = all.hold_slack(s, c);
    double least = std::numeric_limits<double>::infinity();
    int least_j = -1;
    int nearest_now = -1;
    std::vector<rp::PredictedObstacle> single(steps);
    for (int j = 0; j < n; ++j) {
      for (std::size_t k = 0; k < steps; ++k) {
        single[k] = predicted[k * n + j];
      }
      one.set_obstacles(single);
      const rp::SafetyFilter::Slack alone = one.hold_slack(s, c);
      if (alone.moving_m < least) {
        least = alone.moving_m;
        least_j = j;
      }
      const auto gap_now = [&](int i) { return predicted[i].gap_m(s.position) - predicted[i].margin_m; };
      if (nearest_now < 0 || gap_now(j) < gap_now(nearest_now)) {
        nearest_now = j;
      }
      ASSERT_EQ(alone.static_m, together.static_m);
      ASSERT_EQ(alone.static_end_m, together.static_end_m);
    }
    ASSERT_EQ(together.moving_m, least) << trial;
    nearest_changed += least_j != nearest_now;
  }
  EXPECT_GT(nearest_changed, 40);
}

// The tight case of that pruning: at the last rollout point a region behind the vehicle is the
// nearest from where it stands, and one ahead, 2 x the distance driven - 0.1 m farther, is the
// nearest from where it will be. The filter must keep the second.
TEST(SafetyFilter, KeepsTheRegionOnlyTheRolloutComesNearest) {
  rp::SimulationParams params;
  const double v = params.vehicle.max_speed_mps;
  const FlatSpeed speed(v);
  const rp::StaticField open(field_grid(false));
  rp::SafetyFilter all(params, open, speed);
  const auto steps = static_cast<std::size_t>(all.steps());
  const std::size_t last = steps - 1;
  const double driven = v * all.time_of(static_cast<int>(last));
  const rp::VehicleState s = at(5.0, 10.0, 0.0, v);
  const rp::Position far(28.0, 19.0);
  std::vector<rp::PredictedObstacle> predicted(steps * 2, rp::PredictedObstacle{far, far, 0.3, 0.5});
  const rp::Position behind(5.0 - 1.5, 10.0);
  const rp::Position ahead(5.0 + 1.5 + 2.0 * driven - 0.1, 10.0);
  predicted[last * 2] = {behind, behind, 0.3, 0.5};
  predicted[last * 2 + 1] = {ahead, ahead, 0.3, 0.5};
  all.set_obstacles(predicted);
  const double need = params.vehicle.footprint_radius_m + params.safety.filter_buffer_m;
  // Driven to (5 + driven, 10): the region ahead is 1.5 + driven - 0.1 m away, the one behind 1.5 + driven.
  EXPECT_NEAR(all.hold_slack(s, rp::VehicleCommand{0.0, v}).moving_m, 1.5 + driven - 0.1 - 0.3 - 0.5 - need, 1e-9);
}

// Predicting at many times at once gives what one time at a time gives, to the bit.
TEST(PredictRegions, ManyTimesAtOnceAsOneAtATime) {
  rp::SimulationParams params;
  rp::ObstacleEstimate e;
  e.position = rp::Position(3, 4);
  e.velocity = rp::Position(0.6, -0.7);
  e.turn_rate_rps = -0.4;
  e.position_sigma_m = 0.05;
  e.velocity_sigma_mps = 0.1;
  e.radius_m = 0.4;
  const std::vector<double> taus = {0.1, 0.3, 0.7, 1.5, 3.9};
  e.sway_axis = rp::Position(0.6, -0.8);
  e.sway_low_m = -0.7;
  e.sway_high_m = 0.4;
  e.turn_points[0] = e.position + 1.5 * e.velocity;  // reached within the times below
  e.turn_points[1] = e.position - 2.0 * e.velocity;  // with it, a patrol
  const auto per = static_cast<std::size_t>(rp::regions_per_obstacle(params.safety));
  ASSERT_EQ(per, 4U);
  const std::size_t stride = per + 1;  // room for another obstacle's regions in between
  rp::WeavePath path;                  // and on a weave path
  path.origin = rp::Position(1, 6);
  path.axis = e.velocity.normalized();
  path.k_radpm = 1.1;
  path.a_m = 0.7;
  path.b_m = -0.3;
  path.c_m = 0.2;
  path.d = 0.05;
  path.rms_m = 0.04;
  for (const int points : {1, 2, -1, -2}) {
    e.turn_point_count = std::abs(points);
    e.weave = points < 0 ? path : rp::WeavePath{};
    std::vector<rp::PredictedObstacle> batch(taus.size() * stride);
    rp::predict_regions(e, taus.data(), taus.size(), stride, params.safety, batch.data());
    for (std::size_t k = 0; k < taus.size(); ++k) {
      rp::PredictedObstacle q[4];
      rp::predict_regions(e, taus[k], params.safety, q);
      for (std::size_t i = 0; i < per; ++i) {
        EXPECT_EQ(batch[k * stride + i].a, q[i].a) << k;
        EXPECT_EQ(batch[k * stride + i].b, q[i].b) << k;
        EXPECT_EQ(batch[k * stride + i].radius_m, q[i].radius_m) << k;
        EXPECT_EQ(batch[k * stride + i].margin_m, q[i].margin_m) << k;
      }
    }
  }
}

// Without the motion models: where an obstacle may be 2 s ahead, checked against positions an
// obstacle that behaves so would really reach.
TEST(PredictRegions, CoverTurningBackTurningAndTheTracksUncertainty) {
  rp::SimulationParams params;
  const rp::SafetyParams& sp = params.safety;
  ASSERT_EQ(rp::regions_per_obstacle(sp), 4);
  rp::ObstacleEstimate e;
  e.position = rp::Position(10, 0);
  e.velocity = rp::Position(1, 0);
  e.radius_m = 0.5;
  rp::PredictedObstacle q[4];
  rp::predict_regions(e, 2.0, sp, q);
  // Going on: at (12, 0), the moving margin; not turning, so a disc.
  EXPECT_NEAR(q[0].gap_m(rp::Position(12, 0)), -0.5, 1e-12);
  EXPECT_NEAR(q[0].gap_m(rp::Position(10, 0)), 1.5, 1e-12);
  EXPECT_EQ(q[0].margin_m, sp.moving_margin_m);
  // Turning back at any moment in the next 2 s puts it anywhere from (8, 0) to (12, 0).
  for (double turned_at : {0.0, 0.5, 1.0, 2.0}) {
    const rp::Position there(10.0 + turned_at - (2.0 - turned_at), 0.0);
    EXPECT_LE(q[1].gap_m(there), -0.5 + 1e-12) << turned_at;
  }
  EXPECT_EQ(q[1].margin_m, sp.turn_back_margin_m);
  // Turning left at 0.5 rad/s: the arc's end, (10 + 2 sin 1, 2 (1 - cos 1)), is in the region; a
  // straight prediction misses it by more than the obstacle's radius.
  e.turn_rate_rps = 0.5;
  rp::predict_regions(e, 2.0, sp, q);
  const rp::Position arc(10.0 + 2.0 * std::sin(1.0), 2.0 * (1.0 - std::cos(1.0)));
  EXPECT_LE(q[0].gap_m(arc), -0.5 + 1e-9);
  rp::SafetyParams straight = sp;
  straight.predict_turn_rate = false;
  rp::predict_regions(e, 2.0, straight, q);
  EXPECT_GT(q[0].gap_m(arc), 0.0);
  // A track's uncertainty widens both: 0.5 x (0.1 + 2 x 0.2) = 0.25 m.
  e.turn_rate_rps = 0.0;
  e.position_sigma_m = 0.1;
  e.velocity_sigma_mps = 0.2;
  rp::predict_regions(e, 2.0, sp, q);
  EXPECT_NEAR(q[0].radius_m, 0.75, 1e-12);
  EXPECT_NEAR(q[1].radius_m, 0.75, 1e-12);
  // Without the turn-back, one region.
  // No sway seen: the weave region is empty (never near anything).
  EXPECT_EQ(q[2].gap_m(rp::Position(12, 0)), std::numeric_limits<double>::infinity());
  // A sway 1.2 m to the left and 0.8 m to the right of a track heading along +x: 2 s ahead, the
  // weave region spans that band where it gets to along x, (12, -0.8) to (12, 1.2), kept
  // weave_margin_m from; a position 1 m to the left there is inside it (the straight prediction's
  // disc of 0.75 m misses it).
  e.sway_axis = rp::Position(-1, 0);  // either sense of the axis
  e.sway_low_m = -1.2;                // across (-y, x) of (-1, 0) is (0, -1): low is to the left
  e.sway_high_m = 0.8;
  rp::predict_regions(e, 2.0, sp, q);
  EXPECT_LE(q[2].gap_m(rp::Position(12, 1.0)), -0.75 + 1e-12);
  EXPECT_LE(q[2].gap_m(rp::Position(12, -0.8)), -0.75 + 1e-12);
  EXPECT_NEAR(q[2].gap_m(rp::Position(12, 2.0)), 0.8 - 0.75, 1e-12);
  EXPECT_GT(q[0].gap_m(rp::Position(12, 1.0)), 0.0);
  EXPECT_EQ(q[2].margin_m, sp.weave_margin_m);
  // (Two turning points make a patrol, below: here the one ahead on its line alone counts.)
  rp::SafetyParams line = sp;
  line.predict_patrol = false;
  // A turning point seen before, 1.2 m ahead on its line: 2 s ahead, turned back there, it is at
  // 1.2 - (2 - 1.2) = 0.4 m ahead, (10.4, 0), kept the whole moving margin from (the turn-back
  // region keeps only half); none ahead, or one off its line, or not reached yet: empty.
  e.sway_axis = rp::Position::Zero();
  e.turn_points[0] = rp::Position(11.2, 0.3);
  e.turn_points[1] = rp::Position(7.0, 0.0);  // behind it
  e.turn_point_count = 2;
  rp::predict_regions(e, 2.0, line, q);
  EXPECT_NEAR(q[3].gap_m(rp::Position(10.4, 0.0)), -0.75, 1e-12);
  EXPECT_EQ(q[3].margin_m, sp.moving_margin_m);
  rp::predict_regions(e, 1.0, line, q);  // 1 m on: not there yet
  EXPECT_EQ(q[3].gap_m(rp::Position(11.0, 0.0)), std::numeric_limits<double>::infinity());
  e.turn_points[0] = rp::Position(11.2, 1.5);  // off its line
  rp::predict_regions(e, 2.0, line, q);
  EXPECT_EQ(q[3].gap_m(rp::Position(10.4, 0.0)), std::numeric_limits<double>::infinity());
  // Each prediction off, one region fewer.
  rp::SafetyParams one = sp;
  one.predict_turn_back = false;
  EXPECT_EQ(rp::regions_per_obstacle(one), 3);
  one.predict_weave = false;
  EXPECT_EQ(rp::regions_per_obstacle(one), 2);
  one.predict_turn_points = false;
  EXPECT_EQ(rp::regions_per_obstacle(one), 1);
}

// A track seen to turn back at both ends of its line patrols between them: it is predicted to turn
// back at the end it heads for (measured along their line, at speeds from the estimate's to the
// one it last came to a turn at, widened by its sway), and no longer anywhere. Off the line,
// across it, with one end known or with predict_patrol off: as before.
TEST(PredictRegions, APatrolTurnsBackAtItsEndsOnly) {
  rp::SimulationParams params;
  const rp::SafetyParams& sp = params.safety;
  rp::ObstacleEstimate e;
  e.position = rp::Position(10, 0);
  e.velocity = rp::Position(1, 0);
  e.radius_m = 0.5;
  e.turn_points[0] = rp::Position(4, 0);
  e.turn_points[1] = rp::Position(12, 0);  // 2 m ahead
  e.turn_point_count = 2;
  e.turn_speed_mps = 1.0;
  const double inf = std::numeric_limits<double>::infinity();
  rp::PredictedObstacle q[4];
  rp::predict_regions(e, 1.0, sp, q);
  EXPECT_EQ(q[1].gap_m(rp::Position(9, 0)), inf);  // no turning back anywhere
  EXPECT_NEAR(q[3].gap_m(rp::Position(11, 0)), -0.5, 1e-12);
  EXPECT_NEAR(q[0].gap_m(rp::Position(11, 0)), -0.5, 1e-12);
  // 3 s ahead: 2 m to the end and 1 m back, at (11, 0), the whole moving margin kept.
  rp::predict_regions(e, 3.0, sp, q);
  EXPECT_NEAR(q[3].gap_m(rp::Position(11, 0)), -0.5, 1e-12);
  EXPECT_EQ(q[3].margin_m, sp.moving_margin_m);
  EXPECT_EQ(q[1].gap_m(rp::Position(9, 0)), inf);
  // Just turned at (12, 0), the estimate still slow (0.1 m/s outwards): it heads back for (4, 0) at
  // up to the 1 m/s it came at, so 2 s ahead anywhere from (11.8, 0) to (9.8, 0). Its velocity
  // alone (going on, or turned back at 0.1 m/s) puts it within 0.4 m of where it is.
  rp::ObstacleEstimate turned = e;
  turned.position = rp::Position(11.8, 0);
  turned.velocity = rp::Position(0.1, 0);
  rp::predict_regions(turned, 2.0, sp, q);
  EXPECT_NEAR(q[3].gap_m(rp::Position(9.8, 0)), -0.5, 1e-12);
  EXPECT_NEAR(q[3].gap_m(rp::Position(10.8, 0)), -0.5, 1e-12);
  // Which obstacles the filter must look at knows it: 2 m along the line against 0.2 m going on.
  const double reach = std::max((q[3].a - turned.position).norm(), (q[3].b - turned.position).norm());
  EXPECT_NEAR(reach, 2.0, 1e-12);
  EXPECT_GE(0.1 * 2.0 + rp::prediction_widening_m(turned, 2.0, sp), reach - 1e-12);
  rp::SafetyParams off = sp;
  off.predict_patrol = false;
  rp::predict_regions(turned, 2.0, off, q);
  EXPECT_GT(q[0].gap_m(rp::Position(9.8, 0)), 1.0);
  EXPECT_GT(q[1].gap_m(rp::Position(9.8, 0)), 1.0);
  // 1 m from its end at 0.25 m/s (a lagging estimate) to 1 m/s: 2 s ahead, anywhere from short of
  // the end, through the end and back: from (11, 0) to (12, 0).
  rp::ObstacleEstimate lagging = e;
  lagging.position = rp::Position(11, 0);
  lagging.velocity = rp::Position(0.25, 0);
  rp::predict_regions(lagging, 2.0, sp, q);
  EXPECT_NEAR(q[3].gap_m(rp::Position(12, 0)), -0.5, 1e-12);
  EXPECT_NEAR(q[3].gap_m(rp::Position(11, 0)), -0.5, 1e-12);
  EXPECT_NEAR(q[3].gap_m(rp::Position(10, 0)), 0.5, 1e-12);
  // Weaving along the line (a sinusoid's velocity swings across it): its speed along the line
  // counts, 0.6 m/s, and the region widens by the sway, 0.8 m: 4 s ahead it is 2 m to the end and
  // 0.4 m back, at (11.6, 0), within 0.5 + 0.8 m.
  e.velocity = rp::Position(0.6, 0.8);
  e.turn_speed_mps = 0.6;
  e.sway_axis = rp::Position(1, 0);
  e.sway_low_m = -0.8;
  e.sway_high_m = 0.3;
  rp::predict_regions(e, 4.0, sp, q);
  EXPECT_NEAR(q[3].gap_m(rp::Position(11.6, 0)), -1.3, 1e-12);
  EXPECT_EQ(q[1].gap_m(rp::Position(9, 0)), inf);
  // Not a patrol: the turn-back segment from going on to turned back at once is back.
  auto turns_back_anywhere = [&](const rp::ObstacleEstimate& x, const rp::SafetyParams& p) {
    rp::PredictedObstacle r[4];
    rp::predict_regions(x, 1.0, p, r);
    return r[1].gap_m(x.position - x.velocity) < 0.0;
  };
  e.velocity = rp::Position(1, 0);
  e.sway_axis = rp::Position::Zero();
  EXPECT_FALSE(turns_back_anywhere(e, sp));
  EXPECT_TRUE(turns_back_anywhere(e, off));
  rp::ObstacleEstimate one = e;
  one.turn_point_count = 1;
  EXPECT_TRUE(turns_back_anywhere(one, sp));
  rp::ObstacleEstimate away = e;
  away.position = rp::Position(10, 1.2);  // 1.2 m off their line, no sway
  EXPECT_TRUE(turns_back_anywhere(away, sp));
  rp::ObstacleEstimate across = e;
  across.velocity = rp::Position(0.1, 1);  // 0.1 m/s along it
  EXPECT_TRUE(turns_back_anywhere(across, sp));
  rp::ObstacleEstimate beyond = e;
  beyond.position = rp::Position(13, 0);  // past an end by more than 0.5 m
  EXPECT_TRUE(turns_back_anywhere(beyond, sp));
}

// A track on a fitted weave path is predicted along it. Over the filter's horizon, where a
// sinusoidal obstacle really gets to lies in the going-on region (extrapolating its velocity misses
// it by more than its radius), the band of its sway is no longer kept from, and turning back at once
// lies in the turn-back region. On patrol, past the end it heads for, it is in the turning-point
// region, back along the path. Every region stays within what prediction_widening_m() reaches, and
// with predict_weave_path off the regions are those without the fit.
TEST(PredictRegions, AWeavingTrackGoesOnAlongItsPath) {
  rp::SimulationParams params;
  const rp::SafetyParams& sp = params.safety;
  rp::MovingObstacle o;
  o.model = rp::MotionModel::kSinusoidal;
  o.from = rp::Position(0, 0);
  o.to = rp::Position(20, 0);
  o.speed_mps = 0.8;
  o.amplitude_m = 1.2;
  o.wavelength_m = 6.0;
  o.radius_m = 0.4;
  const auto estimate = [&](double t) {
    rp::ObstacleEstimate e;
    e.position = o.position(t);
    e.velocity = o.velocity(t);
    e.position_sigma_m = 0.03;
    e.velocity_sigma_mps = 0.1;
    e.radius_m = o.radius_m;
    e.sway_axis = rp::Position(1, 0);
    e.sway_low_m = -1.2 - e.position.y();  // across (-y, x) of (1, 0) is (0, 1)
    e.sway_high_m = 1.2 - e.position.y();
    e.weave.origin = rp::Position(0, 0);
    e.weave.axis = rp::Position(1, 0);
    e.weave.k_radpm = 2.0 * 3.14159265358979323846 / 6.0;
    e.weave.a_m = 1.2;
    e.weave.rms_m = 0.03;
    return e;
  };
  rp::SafetyParams off = sp;
  off.predict_weave_path = false;
  const double inf = std::numeric_limits<double>::infinity();
  // Every region reaches no farther from the estimate than the relevance test covers.
  const auto expect_within_reach = [&](const rp::ObstacleEstimate& x, double tau, const rp::PredictedObstacle* q) {
    for (int i = 0; i < 4; ++i) {
      if (q[i].radius_m > -inf) {
        const double reach = std::max((q[i].a - x.position).norm(), (q[i].b - x.position).norm()) + q[i].radius_m;
        EXPECT_LE(reach - x.radius_m, x.velocity.norm() * tau + rp::prediction_widening_m(x, tau, sp) + 1e-9)
            << tau << " region " << i;
      }
    }
  };
  const rp::ObstacleEstimate e = estimate(4.0);  // at x = 3.2, heading for (20, 0)
  for (double tau = 0.1; tau <= 4.1; tau += 0.5) {
    rp::PredictedObstacle q[4];
    rp::predict_regions(e, tau, sp, q);
    const rp::Position truth = o.position(4.0 + tau);
    EXPECT_LE(q[0].gap_m(truth), -o.radius_m) << tau;
    EXPECT_EQ(q[0].margin_m, sp.moving_margin_m);
    EXPECT_EQ(q[2].gap_m(truth), inf) << tau;  // no band
    // Turned back at once: back along the path at its speed along the line.
    EXPECT_LE(q[1].gap_m(o.position(4.0 - tau)), -o.radius_m) << tau;
    expect_within_reach(e, tau, q);
    rp::PredictedObstacle without[4];
    rp::ObstacleEstimate unfitted = e;
    unfitted.weave = rp::WeavePath{};
    rp::predict_regions(unfitted, tau, sp, without);
    rp::predict_regions(e, tau, off, q);
    for (int i = 0; i < 4; ++i) {
      EXPECT_EQ(q[i].a, without[i].a);
      EXPECT_EQ(q[i].b, without[i].b);
      EXPECT_EQ(q[i].radius_m, without[i].radius_m);
    }
    // Its velocity's straight line leaves the path: 1.1 s ahead already 0.25 m across it, against
    // a widening of 0.5 x (0.03 + 1.1 x 0.1) = 0.07 m.
    if (tau > 1.0) {
      EXPECT_GT(without[0].gap_m(truth), -o.radius_m) << tau;
    }
  }
  // On patrol between its ends (where it turned back, at x = 0 and x = 20), 1 m from the end: after
  // the turn, back along the path within the turning-point region.
  rp::ObstacleEstimate p = estimate(23.75);  // x = 19
  p.turn_points[0] = o.position(0.0);
  p.turn_points[1] = o.position(25.0);  // x = 20
  p.turn_point_count = 2;
  p.turn_speed_mps = o.velocity(24.9).norm();
  for (double tau = 1.6; tau <= 4.1; tau += 0.5) {
    rp::PredictedObstacle q[4];
    rp::predict_regions(p, tau, sp, q);
    const rp::Position truth = o.position(23.75 + tau);
    ASSERT_LT(truth.x(), 20.0 - 0.5 * (tau - 1.25));  // turned back
    EXPECT_LE(q[3].gap_m(truth), -o.radius_m) << tau;
    EXPECT_EQ(q[1].gap_m(truth), inf) << tau;  // a patroller turns back at its ends only
    expect_within_reach(p, tau, q);
  }
}

// The fan's first pass decides by the regions and cells that can break a margin alone: the same
// verdict as the whole rollout, near a wall and among regions close enough to break margins.
TEST(SafetyFilter, DecidingAloneGivesTheWholeRolloutsVerdict) {
  rp::SimulationParams params;
  const FlatSpeed speed(params.vehicle.max_speed_mps);
  const rp::StaticField walled(field_grid(true));
  rp::SafetyFilter filter(params, walled, speed);
  ridgeline::Random rng(21);
  const int n = 30;
  int safe = 0;
  int unsafe_static = 0;
  int unsafe_moving = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const double y = rng.uniform(3.0, 17.0);  // drawn first, as gcc evaluated the arguments
    double x = rng.uniform(3.0, 13.0);
    double heading = rng.uniform(-M_PI, M_PI);
    double turn = rng.uniform(-2.0, 2.0);
    if (trial % 2 == 1) {
      // Along the wall (x = 15 m), about where its margin ends: the verdicts hang on single cells.
      x = 15.0 - (params.vehicle.footprint_radius_m + params.safety.static_margin_m + params.safety.filter_buffer_m) +
          0.25 * std::sin(heading);
      heading = 0.5 * M_PI + 0.05 * std::cos(heading);
      turn = 0.02 * turn;
    }
    const rp::VehicleState s = at(x, y, heading, rng.uniform(0.0, 1.2) * params.vehicle.max_speed_mps);
    const rp::VehicleCommand c{heading + turn, rng.uniform(0.0, 1.0) * params.vehicle.max_speed_mps};
    const int live = rng.uniform_int(0, n);
    const std::vector<rp::PredictedObstacle> predicted = random_regions(rng, filter, x, y, n, 15.0, live);
    filter.set_obstacles(predicted);
    const rp::SafetyFilter::Slack whole = filter.hold_slack(s, c);
    ASSERT_EQ(filter.hold_is_safe(s, c), whole.safe()) << trial;
    safe += whole.safe();
    unsafe_static += whole.static_m < 0.0;
    unsafe_moving += whole.moving_m < 0.0;
  }
  // Both verdicts, for both reasons, often (coverage bounds, not derived: measured 232 safe, 221
  // unsafe by a cell and 224 by a region of the 600, so each bound has a 2x margin or more).
  EXPECT_GT(safe, 100);
  EXPECT_GT(unsafe_static, 50);
  EXPECT_GT(unsafe_moving, 100);
}
