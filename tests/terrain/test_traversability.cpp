// Feature costs, rise versus drop limits, inflation and the distance field.
#include <gtest/gtest.h>

#include <cmath>

#include "../common/TestFiles.hpp"
#include "ridgeline/terrain/Rasterize.hpp"
#include "ridgeline/terrain/Traversability.hpp"

namespace rt = ridgeline::terrain;
namespace rg = ridgeline::grid;
using ridgeline::ErrorCode;
using ridgeline::test::expect_error;

namespace {

rg::LayeredGrid grid_of(int n, double cell, const std::function<double(double, double)>& f) {
  rg::Raster r;
  r.geometry.resolution_m = cell;
  r.geometry.width = n;
  r.geometry.height = n;
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const rg::Position c = r.geometry.center(rg::Index(x, y));
      r.values.push_back(static_cast<float>(f(c.x(), c.y())));
    }
  }
  return rt::grid_from_raster(r);
}

rt::TraversabilityResult cost_of(rg::LayeredGrid grid, const rt::TraversabilityParams& p) {
  EXPECT_TRUE(rt::compute_features(grid, p));
  auto r = rt::compute_cost(grid, p);
  EXPECT_TRUE(r) << (r ? "" : r.error().message);
  return r ? *r : rt::TraversabilityResult{};
}

}  // namespace

TEST(Traversability, ValidateRejectsInconsistentParams) {
  rt::TraversabilityParams p;
  EXPECT_TRUE(rt::validate(p));
  p.safe_slope_deg = 40.0;
  EXPECT_FALSE(rt::validate(p));
  p = {};
  p.max_slope_deg = 95.0;
  EXPECT_FALSE(rt::validate(p));
  p = {};
  p.slope_weight = p.step_weight = p.roughness_weight = p.gully_weight = 0.0;
  EXPECT_FALSE(rt::validate(p));
  p = {};
  p.footprint_radius_m = -1.0;
  EXPECT_FALSE(rt::validate(p));
  p = {};
  p.unknown_cost = 2.0;
  EXPECT_FALSE(rt::validate(p));
  rg::LayeredGrid bare = grid_of(4, 1.0, [](double, double) { return 0.0; });
  expect_error(rt::compute_cost(bare, {}), ErrorCode::kInvalidArgument, {"slope", "compute_features"});
}

TEST(Traversability, FlatGroundIsFreeAndHasNoObstacles) {
  const auto r = cost_of(grid_of(20, 0.5, [](double, double) { return 7.0; }), {});
  for (float c : r.cost.cost) {
    EXPECT_FLOAT_EQ(c, 0.0F);
  }
  EXPECT_EQ(r.lethal_before_inflation, 0U);
  for (float d : r.obstacle_distance_m) {
    EXPECT_TRUE(std::isinf(d));
  }
}

TEST(Traversability, SlopeCostIsLinearBetweenSafeAndMaxAndLethalBeyond) {
  rt::TraversabilityParams p;
  p.step_weight = p.roughness_weight = p.gully_weight = 0.0;
  p.max_rise_m = p.max_drop_m = 100.0;  // a steep plane has big steps over the window: not tested here
  p.footprint_radius_m = p.safety_margin_m = 0.0;
  const double t20 = std::tan(20.0 * 0.017453292519943295);
  auto r = cost_of(grid_of(20, 0.5, [&](double x, double) { return t20 * x; }), p);
  for (float c : r.cost.cost) {
    EXPECT_NEAR(c, 0.5, 1e-4);  // 20 deg between 10 (safe) and 30 (max)
  }
  const double t35 = std::tan(35.0 * 0.017453292519943295);
  r = cost_of(grid_of(20, 0.5, [&](double x, double) { return t35 * x; }), p);
  for (float c : r.cost.cost) {
    EXPECT_TRUE(rg::CostGrid::is_lethal(c));
  }
}

TEST(Traversability, RiseAndDropHaveSeparateLimits) {
  // A 0.4 m ledge: more than the 0.3 m the vehicle can climb, less than the 0.5 m it can descend.
  rt::TraversabilityParams p;
  p.footprint_radius_m = p.safety_margin_m = 0.0;
  p.max_slope_deg = 89.0;
  p.safe_slope_deg = 88.0;
  p.max_gully_depth_m = 10.0;
  p.max_roughness_m = 10.0;
  p.safe_roughness_m = 9.0;
  p.slope_weight = p.roughness_weight = p.gully_weight = 0.0;
  const auto r = cost_of(grid_of(40, 0.25, [](double x, double) { return x < 5.0 ? 0.0 : 0.4; }), p);
  const auto& g = r.cost.geometry;
  int lethal_low = 0;
  int lethal_high = 0;
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const float c = r.cost.at(rg::Index(x, y));
      const double cx = g.center(rg::Index(x, y)).x();
      if (cx < 5.0) {
        lethal_low += rg::CostGrid::is_lethal(c) ? 1 : 0;
      } else {
        lethal_high += rg::CostGrid::is_lethal(c) ? 1 : 0;
        EXPECT_FALSE(rg::CostGrid::is_lethal(c));
        if (cx < 5.5) {
          EXPECT_NEAR(c, (0.4 - 0.1) / (0.5 - 0.1), 1e-4);  // drop cost, the only non-zero feature
        }
      }
    }
  }
  EXPECT_GT(lethal_low, 0);
  EXPECT_EQ(lethal_high, 0);
}

TEST(Traversability, InflationMakesEveryCellWithinFootprintPlusMarginLethal) {
  rt::TraversabilityParams p;
  p.footprint_radius_m = 1.0;
  p.safety_margin_m = 0.5;
  // A 2 m high block at the centre of a flat 12 m square.
  const auto r = cost_of(
      grid_of(48, 0.25,
              [](double x, double y) { return (std::abs(x - 6.0) < 0.6 && std::abs(y - 6.0) < 0.6) ? 2.0 : 0.0; }),
      p);
  const auto& g = r.cost.geometry;
  ASSERT_GT(r.lethal_before_inflation, 0U);
  // Brute force: distance from each cell to the nearest cell that is lethal before inflation,
  // i.e. whose obstacle distance is 0.
  std::vector<rg::Index> obstacles;
  for (std::size_t i = 0; i < g.cell_count(); ++i) {
    if (r.obstacle_distance_m[i] == 0.0F) {
      obstacles.push_back(g.cell_of_linear(i));
    }
  }
  ASSERT_EQ(obstacles.size(), r.lethal_before_inflation);
  for (std::size_t i = 0; i < g.cell_count(); ++i) {
    const rg::Index c = g.cell_of_linear(i);
    double best = INFINITY;
    for (const auto& o : obstacles) {
      best = std::min(best, g.resolution_m * std::hypot(c.x() - o.x(), c.y() - o.y()));
    }
    EXPECT_NEAR(r.obstacle_distance_m[i], best, 1e-4);
    EXPECT_EQ(rg::CostGrid::is_lethal(r.cost.cost[i]), best <= 1.5 + 1e-9) << "cell " << c.transpose();
  }
}

TEST(Traversability, UnknownPolicies) {
  rg::LayeredGrid grid = grid_of(10, 1.0, [](double, double) { return 0.0; });
  grid.layer(rg::layers::kElevation)[55] = NAN;
  rt::TraversabilityParams p;
  p.footprint_radius_m = p.safety_margin_m = 0.0;
  p.unknown_policy = rt::UnknownPolicy::kUnknown;
  EXPECT_TRUE(rg::CostGrid::is_unknown(cost_of(grid, p).cost.cost[55]));
  p.unknown_policy = rt::UnknownPolicy::kLethal;
  const auto lethal = cost_of(grid, p);
  EXPECT_TRUE(rg::CostGrid::is_lethal(lethal.cost.cost[55]));
  EXPECT_EQ(lethal.lethal_before_inflation, 1U);
  p.unknown_policy = rt::UnknownPolicy::kCost;
  p.unknown_cost = 0.7;
  EXPECT_FLOAT_EQ(cost_of(grid, p).cost.cost[55], 0.7F);
}

TEST(Traversability, ClutterBelowTheClearanceIsAnObstacle) {
  rg::LayeredGrid grid = grid_of(10, 1.0, [](double, double) { return 0.0; });
  grid.layer(rg::layers::kClutter)[44] = 1.2F;  // a trunk
  rt::TraversabilityParams p;
  p.footprint_radius_m = p.safety_margin_m = 0.0;
  const auto r = cost_of(grid, p);
  EXPECT_TRUE(rg::CostGrid::is_lethal(r.cost.cost[44]));
  EXPECT_EQ(r.lethal_before_inflation, 1U);
}
