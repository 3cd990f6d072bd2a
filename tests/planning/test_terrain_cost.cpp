#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <queue>
#include <string>
#include <tuple>
#include <vector>

#include "TestGrids.hpp"
#include "ridgeline/planning/GridPlanner.hpp"
#include "ridgeline/planning/PathPruning.hpp"
#include "ridgeline/planning/TerrainCost.hpp"

namespace ridgeline::planning {
namespace {

using grid::CostGrid;
using grid::Index;

constexpr double kPi = 3.14159265358979323846;
double deg(double rad) { return rad * 180.0 / kPi; }

// ---- A reference written from the definitions, independently of TerrainCost. ----

struct Dem {
  int width{0};
  int height{0};
  double res{1.0};
  std::vector<float> z;
  double at(int x, int y) const { return z[static_cast<std::size_t>(y) * width + x]; }
  // Central differences, one-sided on the border.
  double dzdx(int x, int y) const {
    const int x0 = x > 0 ? x - 1 : x;
    const int x1 = x + 1 < width ? x + 1 : x;
    return (at(x1, y) - at(x0, y)) / ((x1 - x0) * res);
  }
  double dzdy(int x, int y) const {
    const int y0 = y > 0 ? y - 1 : y;
    const int y1 = y + 1 < height ? y + 1 : y;
    return (at(x, y1) - at(x, y0)) / ((y1 - y0) * res);
  }
  // The cell gradients interpolated bilinearly at (u, v) in cell units.
  void gradient(double u, double v, double& gx, double& gy) const {
    const int x0 = std::min(static_cast<int>(std::floor(u)), width - 1);
    const int y0 = std::min(static_cast<int>(std::floor(v)), height - 1);
    const double fx = u - x0;
    const double fy = v - y0;
    gx = 0.0;
    gy = 0.0;
    for (int j = 0; j <= 1; ++j) {
      for (int i = 0; i <= 1; ++i) {
        const double wgt = (i == 0 ? 1.0 - fx : fx) * (j == 0 ? 1.0 - fy : fy);
        if (wgt != 0.0) {
          gx += wgt * dzdx(x0 + i, y0 + j);
          gy += wgt * dzdy(x0 + i, y0 + j);
        }
      }
    }
  }
  // Pitch [deg] of the step a -> b and roll [deg] at its midpoint.
  void angles(const Index& a, const Index& b, double& pitch, double& roll) const {
    const double dx = b.x() - a.x();
    const double dy = b.y() - a.y();
    const double len = std::hypot(dx, dy) * res;
    pitch = deg(std::atan((at(b.x(), b.y()) - at(a.x(), a.y())) / len));
    double gx = 0.0;
    double gy = 0.0;
    gradient(a.x() + 0.5 * dx, a.y() + 0.5 * dy, gx, gy);
    const double nx = -dy * res / len;
    const double ny = dx * res / len;
    roll = deg(std::atan(std::abs(gx * nx + gy * ny)));
  }
};

double ramp_cost(double angle, double safe, double max) {
  const double s = std::min(safe, max);
  return angle <= s ? 0.0 : (angle - s) / (max - s);
}

double speed(double slope_deg, const VehicleParams& v) {
  double f = 1.0;
  if (slope_deg >= v.max_slope_deg) {
    f = v.min_slope_speed_factor;
  } else if (slope_deg > v.slope_slowdown_start_deg) {
    f = 1.0 - (slope_deg - v.slope_slowdown_start_deg) / (v.max_slope_deg - v.slope_slowdown_start_deg) *
                  (1.0 - v.min_slope_speed_factor);
  }
  return v.max_speed_mps * f;
}

struct Reference {
  const CostGrid& grid;
  const Dem& dem;
  VehicleParams v;
  SearchParams p;

  double mult(int x, int y) const {
    if (x < 0 || y < 0 || x >= dem.width || y >= dem.height) {
      return INFINITY;
    }
    const float c = grid.at(Index(x, y));
    // The model keeps its multipliers as floats: mirror that rounding.
    return std::isinf(c) ? INFINITY : static_cast<double>(1.0F + static_cast<float>(p.cost_weight) * c);
  }

  double edge(int x, int y, int dx, int dy) const {
    const double mb = mult(x + dx, y + dy);
    const double ma = mult(x, y);
    if (std::isinf(mb) || std::isinf(ma)) {
      return INFINITY;
    }
    const double len = std::hypot(dx, dy) * dem.res;
    double integral = 0.0;
    if (std::abs(dx) + std::abs(dy) == 3) {  // knight: a quarter in each of the four cells crossed
      const int sx = dx > 0 ? 1 : -1;
      const int sy = dy > 0 ? 1 : -1;
      const double m1 = std::abs(dx) == 2 ? mult(x + sx, y) : mult(x, y + sy);
      const double m2 = mult(x + sx, y + sy);
      if (std::isinf(m1) || std::isinf(m2)) {
        return INFINITY;
      }
      integral = len * (ma + m1 + m2 + mb) / 4.0;
    } else {
      if (dx != 0 && dy != 0 && !p.allow_corner_cutting &&
          (std::isinf(mult(x + dx, y)) || std::isinf(mult(x, y + dy)))) {
        return INFINITY;
      }
      integral = len * (ma + mb) / 2.0;
    }
    double pitch = 0.0;
    double roll = 0.0;
    dem.angles(Index(x, y), Index(x + dx, y + dy), pitch, roll);
    if (pitch > v.max_climb_deg || -pitch > v.max_descent_deg || roll > v.max_roll_deg) {
      return INFINITY;
    }
    const double ramps = (pitch >= 0 ? ramp_cost(pitch, v.safe_climb_deg, v.max_climb_deg)
                                     : ramp_cost(-pitch, v.safe_descent_deg, v.max_descent_deg)) +
                         ramp_cost(roll, v.safe_roll_deg, v.max_roll_deg);
    const double penalty = integral / len + p.cost_weight * ramps;
    const double dz = dem.at(x + dx, y + dy) - dem.at(x, y);
    switch (p.objective) {
      case Objective::kDistance:
        return penalty * len;
      case Objective::kTime:
        return penalty * std::sqrt(len * len + dz * dz) / speed(std::abs(pitch), v);
      case Objective::kEnergy: {
        const double work = v.rolling_resistance_coeff * len + (dz > 0 ? dz : v.descent_recovery_fraction * dz);
        return penalty * v.mass_kg * 9.80665 * std::max(0.0, work);
      }
    }
    return INFINITY;
  }

  std::vector<Index> moves() const {
    std::vector<Index> m{{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
    if (p.connectivity != Connectivity::kFour) {
      m.insert(m.end(), {{1, 1}, {-1, 1}, {-1, -1}, {1, -1}});
    }
    if (p.connectivity == Connectivity::kSixteen) {
      m.insert(m.end(), {{2, 1}, {1, 2}, {-1, 2}, {-2, 1}, {-2, -1}, {-1, -2}, {1, -2}, {2, -1}});
    }
    return m;
  }

  // Plain Dijkstra over these edges.
  double dijkstra(const Index& start, const Index& goal) const {
    return test::dijkstra(grid.geometry, start, goal, moves(),
                          [this](const Index& c, const Index& s) { return edge(c.x(), c.y(), s.x(), s.y()); });
  }
};

// Seeded hills: a sum of Gaussian bumps, slopes from flat to well past the limits.
Dem random_dem(std::uint64_t seed, int width, int height, double res) {
  Dem dem{width, height, res, std::vector<float>(static_cast<std::size_t>(width) * height, 0.0F)};
  Random rng(seed * 31 + 7);
  const int bumps = 2 + static_cast<int>(seed % 4);
  for (int k = 0; k < bumps; ++k) {
    const double cx = rng.uniform(0, width);
    const double cy = rng.uniform(0, height);
    const double sigma = rng.uniform(1.5, 5.0) * res;
    const double amp = rng.uniform(-1.0, 1.0) * sigma * 1.2;
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        const double r2 = ((x - cx) * (x - cx) + (y - cy) * (y - cy)) * res * res;
        dem.z[static_cast<std::size_t>(y) * width + x] += static_cast<float>(amp * std::exp(-r2 / (2 * sigma * sigma)));
      }
    }
  }
  return dem;
}

// A vehicle with these limits (climb, descent, roll, each max then safe) [deg].
VehicleParams limited(double climb, double safe_climb, double descent, double safe_descent, double roll,
                      double safe_roll) {
  VehicleParams v;
  v.max_climb_deg = climb;
  v.safe_climb_deg = safe_climb;
  v.max_descent_deg = descent;
  v.safe_descent_deg = safe_descent;
  v.max_roll_deg = roll;
  v.safe_roll_deg = safe_roll;
  return v;
}

VehicleParams test_vehicle() {
  VehicleParams v = limited(20.0, 8.0, 24.0, 10.0, 18.0, 6.0);
  v.mass_kg = 150.0;
  v.rolling_resistance_coeff = 0.08;
  v.descent_recovery_fraction = 0.3;
  return v;
}

using OptimalitySetting = std::tuple<Connectivity, Objective, Heuristic>;
class DirectionAwareAStar : public ::testing::TestWithParam<OptimalitySetting> {};

TEST_P(DirectionAwareAStar, MatchesBruteForceDijkstra) {
  const auto [connectivity, objective, heuristic] = GetParam();
  int found = 0;
  int unreachable = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const int w = 10 + static_cast<int>(seed % 17);
    const int h = 8 + static_cast<int>((seed * 5) % 13);
    const double res = 0.5 + 0.25 * (seed % 3);
    // Every fifth map is flat and cost-free: there the heuristic is tight, and an inadmissible one shows.
    const bool plain = seed % 5 == 0;
    const CostGrid grid = test::random_grid(seed, w, h, 0.05 + 0.02 * (seed % 5), !plain, res);
    Dem dem = random_dem(seed, w, h, res);
    if (plain) {
      std::fill(dem.z.begin(), dem.z.end(), 1.5F);
    }
    SearchParams p;
    p.connectivity = connectivity;
    p.objective = objective;
    p.heuristic = heuristic;
    p.cost_weight = 1.5;
    p.allow_corner_cutting = seed % 4 == 0;
    const VehicleParams v = test_vehicle();
    const TerrainCost cost(grid, dem.z, v, p);
    GridPlanner planner(cost);
    const Reference ref{grid, dem, v, p};
    Random rng(seed + 1000);
    for (int query = 0; query < (plain ? 12 : 4); ++query) {
      const Index a(rng.uniform_int(0, w - 1), rng.uniform_int(0, h - 1));
      const Index b(rng.uniform_int(0, w - 1), rng.uniform_int(0, h - 1));
      if (std::isinf(grid.at(a)) || std::isinf(grid.at(b))) {
        continue;
      }
      const double expected = ref.dijkstra(a, b);
      const PlanResult r = planner.plan(a, b);
      if (std::isinf(expected)) {
        EXPECT_EQ(r.status, PlanStatus::kNoPath) << "seed " << seed << " query " << query;
        ++unreachable;
        continue;
      }
      ASSERT_TRUE(r.found()) << "seed " << seed << " query " << query << ": " << r.message;
      EXPECT_NEAR(r.stats.cost, expected, 1e-9 * std::max(1.0, expected)) << "seed " << seed << " query " << query;
      // The path itself is made of allowed moves that add up to its cost.
      double along = 0.0;
      for (std::size_t i = 1; i < r.cells.size(); ++i) {
        const Index s = r.cells[i] - r.cells[i - 1];
        along += ref.edge(r.cells[i - 1].x(), r.cells[i - 1].y(), s.x(), s.y());
      }
      EXPECT_NEAR(along, expected, 1e-9 * std::max(1.0, expected)) << "seed " << seed << " query " << query;
      ++found;
    }
  }
  EXPECT_GT(found, 40);       // the comparison is not vacuous
  EXPECT_GT(unreachable, 0);  // and the limits do forbid something
}

std::string setting_name(const ::testing::TestParamInfo<OptimalitySetting>& info) {
  const auto [c, o, h] = info.param;
  return "n" + std::to_string(neighbour_count(c)) + "_" + to_string(o) + "_" +
         (h == Heuristic::kOctile ? "octile" : "euclidean");
}

INSTANTIATE_TEST_SUITE_P(
    AllObjectives, DirectionAwareAStar,
    ::testing::Combine(::testing::Values(Connectivity::kFour, Connectivity::kEight, Connectivity::kSixteen),
                       ::testing::Values(Objective::kDistance, Objective::kTime, Objective::kEnergy),
                       ::testing::Values(Heuristic::kEuclidean, Heuristic::kOctile)),
    setting_name);

// ---- The turning cost: a Dijkstra over (cell, heading) states. ----

// The least cost per metre of each objective, from its definition (flat, cost-free ground at top speed).
double least_per_m(Objective o, const VehicleParams& v) {
  switch (o) {
    case Objective::kDistance:
      return 1.0;
    case Objective::kTime:
      return 1.0 / v.max_speed_mps;
    case Objective::kEnergy:
      return v.mass_kg * 9.80665 * v.rolling_resistance_coeff;
  }
  return 1.0;
}

// The unsigned angle between two moves [rad], from their cross and dot products.
double angle_between(const Index& a, const Index& b) {
  const double cross = static_cast<double>(a.x()) * b.y() - static_cast<double>(a.y()) * b.x();
  const double dot = static_cast<double>(a.x()) * b.x() + static_cast<double>(a.y()) * b.y();
  return std::abs(std::atan2(cross, dot));
}

// The cheapest cost from start to goal when each change of heading between consecutive moves costs
// `per_rad` times its angle; the start's heading is free. Brute force: states are (cell, move index).
double dijkstra_turning(const Reference& ref, const Index& start, const Index& goal, double per_rad) {
  const std::vector<Index> moves = ref.moves();
  const std::size_t m = moves.size();
  const grid::GridGeometry& geo = ref.grid.geometry;
  if ((start == goal).all()) {
    return 0.0;
  }
  auto turn = [&](std::size_t a, std::size_t b) { return per_rad * angle_between(moves[a], moves[b]); };
  std::vector<double> dist(geo.cell_count() * m, INFINITY);
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
  for (std::size_t k = 0; k < m; ++k) {
    const Index b = start + moves[k];
    if (!geo.contains(b)) {
      continue;
    }
    const double e = ref.edge(start.x(), start.y(), moves[k].x(), moves[k].y());
    if (!std::isinf(e) && e < dist[geo.linear(b) * m + k]) {
      dist[geo.linear(b) * m + k] = e;
      q.push({e, geo.linear(b) * m + k});
    }
  }
  while (!q.empty()) {
    const auto [d, i] = q.top();
    q.pop();
    if (d > dist[i]) {
      continue;
    }
    const Index c = geo.cell_of_linear(i / m);
    if ((c == goal).all()) {
      return d;
    }
    for (std::size_t k = 0; k < m; ++k) {
      if (!geo.contains(c + moves[k])) {
        continue;
      }
      const double e = ref.edge(c.x(), c.y(), moves[k].x(), moves[k].y());
      if (std::isinf(e)) {
        continue;
      }
      const std::size_t j = geo.linear(c + moves[k]) * m + k;
      const double nd = d + e + turn(i % m, k);
      if (nd < dist[j]) {
        dist[j] = nd;
        q.push({nd, j});
      }
    }
  }
  return INFINITY;
}

// The cost of `path` by the same rule, to check that the planner's cells add up to its cost.
double turning_cost_along(const Reference& ref, const std::vector<Index>& path, double per_rad) {
  double total = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Index s = path[i] - path[i - 1];
    total += ref.edge(path[i - 1].x(), path[i - 1].y(), s.x(), s.y());
    if (i >= 2) {
      total += per_rad * angle_between(path[i - 1] - path[i - 2], s);
    }
  }
  return total;
}

using TurningSetting = std::tuple<Connectivity, Objective>;
std::string turning_name(const ::testing::TestParamInfo<TurningSetting>& info) {
  return "n" + std::to_string(neighbour_count(std::get<0>(info.param))) + "_" + to_string(std::get<1>(info.param));
}
class TurningAStar : public ::testing::TestWithParam<TurningSetting> {};

TEST_P(TurningAStar, MatchesBruteForceDijkstraOverHeadings) {
  const auto [connectivity, objective] = GetParam();
  int found = 0;
  int turned = 0;
  for (std::uint64_t seed = 1; seed <= 24; ++seed) {
    const int w = 9 + static_cast<int>(seed % 11);
    const int h = 8 + static_cast<int>((seed * 5) % 9);
    const double res = 0.5 + 0.25 * (seed % 3);
    const CostGrid grid = test::random_grid(seed, w, h, 0.05 + 0.02 * (seed % 5), seed % 3 != 0, res);
    const Dem dem = random_dem(seed, w, h, res);
    SearchParams p;
    p.connectivity = connectivity;
    p.objective = objective;
    p.cost_weight = 1.5;
    p.allow_corner_cutting = seed % 4 == 0;
    p.turn_cost_m_per_rad = 0.3 + 0.5 * static_cast<double>(seed % 4);
    const VehicleParams v = test_vehicle();
    const TerrainCost cost(grid, dem.z, v, p);
    GridPlanner planner(cost);
    SearchParams straight_p = p;
    straight_p.turn_cost_m_per_rad = 0.0;
    GridPlanner straight(TerrainCost(grid, dem.z, v, straight_p));
    const Reference ref{grid, dem, v, p};
    const double per_rad = p.turn_cost_m_per_rad * least_per_m(objective, v);
    Random rng(seed + 2000);
    for (int query = 0; query < 5; ++query) {
      const Index a(rng.uniform_int(0, w - 1), rng.uniform_int(0, h - 1));
      const Index b(rng.uniform_int(0, w - 1), rng.uniform_int(0, h - 1));
      if (std::isinf(grid.at(a)) || std::isinf(grid.at(b))) {
        continue;
      }
      const double expected = dijkstra_turning(ref, a, b, per_rad);
      const PlanResult r = planner.plan(a, b);
      if (std::isinf(expected)) {
        EXPECT_EQ(r.status, PlanStatus::kNoPath) << "seed " << seed << " query " << query;
        continue;
      }
      ASSERT_TRUE(r.found()) << "seed " << seed << " query " << query << ": " << r.message;
      const double tol = 1e-9 * std::max(1.0, expected);
      EXPECT_NEAR(r.stats.cost, expected, tol) << "seed " << seed << " query " << query;
      EXPECT_NEAR(turning_cost_along(ref, r.cells, per_rad), expected, tol) << "seed " << seed << " query " << query;
      // Turning costs only add: never cheaper than the plain search, and dearer once it turns.
      const PlanResult plain = straight.plan(a, b);
      ASSERT_TRUE(plain.found());
      EXPECT_GE(r.stats.cost, plain.stats.cost - tol);
      turned += r.stats.inflection_points > 0 ? 1 : 0;
      ++found;
    }
  }
  EXPECT_GT(found, 40);  // the comparison is not vacuous
  EXPECT_GT(turned, 10);
}

INSTANTIATE_TEST_SUITE_P(
    AllObjectives, TurningAStar,
    ::testing::Combine(::testing::Values(Connectivity::kFour, Connectivity::kEight, Connectivity::kSixteen),
                       ::testing::Values(Objective::kDistance, Objective::kTime, Objective::kEnergy)),
    turning_name);

// ---- A mesa steeper than the vehicle may climb. ----

// A truncated cone: flat top of radius 5 cells, flanks at 25 degrees out to radius 25.
Dem mesa(int size, double res) {
  Dem dem{size, size, res, std::vector<float>(static_cast<std::size_t>(size) * size, 0.0F)};
  const double c = (size - 1) / 2.0;
  const double tan_flank = std::tan(25.0 * kPi / 180.0);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const double r = std::hypot(x - c, y - c) * res;
      dem.z[static_cast<std::size_t>(y) * size + x] =
          static_cast<float>(tan_flank * std::clamp(25.0 * res - r, 0.0, 20.0 * res));
    }
  }
  return dem;
}

VehicleParams mesa_vehicle() { return limited(15.0, 5.0, 15.0, 5.0, 27.0, 10.0); }

// Checks each step of `path` against the limits, from the DEM alone.
void expect_within_limits(const Dem& dem, const VehicleParams& v, const std::vector<Index>& path) {
  for (std::size_t i = 1; i < path.size(); ++i) {
    double pitch = 0.0;
    double roll = 0.0;
    dem.angles(path[i - 1], path[i], pitch, roll);
    EXPECT_LE(pitch, v.max_climb_deg + 1e-9) << "step " << i;
    EXPECT_LE(-pitch, v.max_descent_deg + 1e-9) << "step " << i;
    EXPECT_LE(roll, v.max_roll_deg + 1e-9) << "step " << i;
  }
}

TEST(DirectionAwarePlanning, ClimbsAMesaTooSteepForTheIsotropicPlanner) {
  constexpr int kSize = 61;
  const Dem dem = mesa(kSize, 1.0);
  const VehicleParams v = mesa_vehicle();
  const Index start(2, 2);
  const Index goal(30, 30);
  // Isotropic: cells steeper than the climb limit are lethal, whichever way they are crossed.
  CostGrid slope_lethal = test::empty_grid(kSize, kSize, 1.0);
  int lethal = 0;
  for (int y = 0; y < kSize; ++y) {
    for (int x = 0; x < kSize; ++x) {
      if (deg(std::atan(std::hypot(dem.dzdx(x, y), dem.dzdy(x, y)))) > v.max_climb_deg) {
        slope_lethal.at(Index(x, y)) = CostGrid::kLethal;
        ++lethal;
      }
    }
  }
  ASSERT_GT(lethal, 0);
  ASSERT_FALSE(std::isinf(slope_lethal.at(goal)));
  EXPECT_EQ(plan(slope_lethal, start, goal).status, PlanStatus::kNoPath);

  const CostGrid free_grid = test::empty_grid(kSize, kSize, 1.0);
  double cost8 = 0.0;
  for (Connectivity c : {Connectivity::kEight, Connectivity::kSixteen}) {
    SearchParams p;
    p.connectivity = c;
    const TerrainCost cost(free_grid, dem.z, v, p);
    GridPlanner planner(cost);
    const PlanResult r = planner.plan(start, goal);
    ASSERT_TRUE(r.found()) << r.message;
    expect_within_limits(dem, v, r.cells);
    EXPECT_LE(r.stats.max_pitch_deg, v.max_climb_deg + 1e-9);
    EXPECT_LE(r.stats.max_roll_deg, v.max_roll_deg + 1e-9);
    // It had to wind up: longer than the straight line to the top.
    EXPECT_GT(r.stats.length_m, 1.2 * std::hypot(28.0, 28.0));
    if (c == Connectivity::kEight) {
      cost8 = r.stats.cost;
    } else {
      EXPECT_LE(r.stats.cost, cost8 + 1e-9);  // more moves never cost more
      bool knight = false;
      for (std::size_t i = 1; i < r.cells.size(); ++i) {
        knight = knight || (r.cells[i] - r.cells[i - 1]).abs().sum() == 3;
      }
      EXPECT_TRUE(knight);
    }
    // The pruned route keeps to the limits too (sampled along each shortcut).
    const PrunedPath pruned = prune_path(cost, r.cells);
    EXPECT_LE(pruned.cost_after, pruned.cost_before + 1e-9);
    for (std::size_t i = 1; i < pruned.waypoints.size(); ++i) {
      const SegmentTerms t = cost.measure(pruned.waypoints[i - 1], pruned.waypoints[i]);
      EXPECT_TRUE(t.allowed());
      EXPECT_LE(t.max_climb_deg, v.max_climb_deg);
      EXPECT_LE(t.max_roll_deg, v.max_roll_deg);
    }
  }
}

// Up a plane steeper than the climb limit the cheapest routes are all zigzags of equal length: with
// no turning cost the search may turn at every cell, with one it climbs in long switchback legs.
TEST(DirectionAwarePlanning, ATurningCostClimbsARampInLongLegs) {
  constexpr int kW = 30;
  constexpr int kH = 40;
  Dem dem{kW, kH, 1.0, std::vector<float>(kW * kH, 0.0F)};
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      dem.z[static_cast<std::size_t>(y) * kW + x] = static_cast<float>(std::tan(18.0 * kPi / 180.0) * y);
    }
  }
  const VehicleParams v = limited(14.0, 5.0, 14.0, 5.0, 30.0, 10.0);
  const CostGrid free_grid = test::empty_grid(kW, kH, 1.0);
  const Index start(15, 2);
  const Index goal(15, 37);
  std::size_t turns_without = 0;
  double length_without = 0.0;
  for (const double turn : {0.0, 1.0}) {
    SearchParams p;
    p.cost_weight = 0.0;
    p.turn_cost_m_per_rad = turn;
    const TerrainCost cost(free_grid, dem.z, v, p);
    GridPlanner planner(cost);
    const PlanResult r = planner.plan(start, goal);
    ASSERT_TRUE(r.found()) << r.message;
    expect_within_limits(dem, v, r.cells);
    const double length = r.stats.length_m;
    if (turn == 0.0) {
      turns_without = r.stats.inflection_points;
      length_without = length;
      continue;
    }
    // The same length (every allowed route up is made of the 45 degree diagonals), far fewer turns.
    EXPECT_NEAR(length, length_without, 1e-9);
    EXPECT_LE(r.stats.inflection_points, 4U) << "without a turning cost: " << turns_without;
    EXPECT_LT(r.stats.inflection_points, turns_without);
    // Long legs (here 14 and 18 moves, then 3 and 1 to end on the goal's column): at least 85 % of
    // the moves lie in legs of 10 moves or more.
    const auto corners = inflection_indices(r.cells);
    std::size_t in_long_legs = 0;
    for (std::size_t i = 1; i < corners.size(); ++i) {
      in_long_legs += corners[i] - corners[i - 1] >= 10 ? corners[i] - corners[i - 1] : 0;
    }
    EXPECT_GE(static_cast<double>(in_long_legs), 0.85 * static_cast<double>(r.cells.size() - 1));
  }
  EXPECT_GT(turns_without, 4U);  // the test is not vacuous: the plain search does zigzag
}

TEST(DirectionAwarePlanning, PruningRefusesAShortcutStraightUpARamp) {
  // A plane rising at 25 degrees in y; a zigzag of knight moves climbs it at 11.8 degrees.
  constexpr int kSize = 12;
  Dem dem{kSize, kSize, 1.0, std::vector<float>(kSize * kSize, 0.0F)};
  for (int y = 0; y < kSize; ++y) {
    for (int x = 0; x < kSize; ++x) {
      dem.z[static_cast<std::size_t>(y) * kSize + x] = static_cast<float>(std::tan(25.0 * kPi / 180.0) * y);
    }
  }
  VehicleParams v = mesa_vehicle();
  v.max_roll_deg = 30.0;
  SearchParams p;
  p.connectivity = Connectivity::kSixteen;
  const CostGrid free_grid = test::empty_grid(kSize, kSize, 1.0);
  const TerrainCost cost(free_grid, dem.z, v, p);
  const std::vector<Index> zigzag{{2, 0}, {4, 1}, {6, 2}, {8, 3}, {6, 4}, {4, 5}, {2, 6}};
  expect_within_limits(dem, v, zigzag);
  const PrunedPath isotropic = prune_path(cost.cell_model(), zigzag);
  EXPECT_EQ(isotropic.waypoints.size(), 2U);  // straight up: shorter, and free
  const PrunedPath aware = prune_path(cost, zigzag);
  ASSERT_EQ(aware.waypoints.size(), 3U);
  EXPECT_TRUE((aware.waypoints[1] == Index(8, 3)).all());
  EXPECT_FALSE(cost.measure(Index(2, 0), Index(2, 6)).allowed());
  EXPECT_NEAR(cost.measure(Index(2, 0), Index(2, 6)).max_climb_deg, 25.0, 1e-4);
}

TEST(DirectionAwarePlanning, TimeObjectiveDrivesAroundASteepHill) {
  // A hill up to 20 degrees steep between start and goal: passable, but slow.
  constexpr int kW = 90;
  constexpr int kH = 60;
  Dem dem{kW, kH, 1.0, std::vector<float>(kW * kH, 0.0F)};
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      const double r2 = (x - 45.0) * (x - 45.0) + (y - 30.0) * (y - 30.0);
      dem.z[static_cast<std::size_t>(y) * kW + x] = static_cast<float>(6.0 * std::exp(-r2 / (2 * 10.0 * 10.0)));
    }
  }
  VehicleParams v;
  v.max_climb_deg = 30.0;
  v.max_descent_deg = 30.0;
  v.max_roll_deg = 30.0;
  const CostGrid free_grid = test::empty_grid(kW, kH, 1.0);
  SearchParams p;
  p.connectivity = Connectivity::kSixteen;
  p.cost_weight = 0.0;  // the plain quantities: metres and seconds
  const Index start(10, 30);
  const Index goal(80, 30);
  const PlanResult shortest = GridPlanner(TerrainCost(free_grid, dem.z, v, p)).plan(start, goal);
  p.objective = Objective::kTime;
  const PlanResult fastest = GridPlanner(TerrainCost(free_grid, dem.z, v, p)).plan(start, goal);
  ASSERT_TRUE(shortest.found());
  ASSERT_TRUE(fastest.found());
  EXPECT_NEAR(shortest.stats.length_m, 70.0, 1e-9);  // straight over the top
  EXPECT_GT(fastest.stats.length_m, shortest.stats.length_m + 1.0);
  EXPECT_LT(fastest.stats.travel_time_s, shortest.stats.travel_time_s - 1.0);
  EXPECT_NEAR(fastest.stats.cost, fastest.stats.travel_time_s, 1e-9 * fastest.stats.cost);
  // The times, recomputed from the DEM alone.
  auto time_of = [&](const std::vector<Index>& path) {
    double t = 0.0;
    for (std::size_t i = 1; i < path.size(); ++i) {
      double pitch = 0.0;
      double roll = 0.0;
      dem.angles(path[i - 1], path[i], pitch, roll);
      const Index s = path[i] - path[i - 1];
      const double dz = dem.at(path[i].x(), path[i].y()) - dem.at(path[i - 1].x(), path[i - 1].y());
      t += std::sqrt(s.x() * s.x() + s.y() * s.y() + dz * dz) / speed(std::abs(pitch), v);
    }
    return t;
  };
  EXPECT_NEAR(time_of(fastest.cells), fastest.stats.travel_time_s, 1e-9 * fastest.stats.travel_time_s);
  EXPECT_LT(time_of(fastest.cells), time_of(shortest.cells));
}

TEST(DirectionAwarePlanning, FlatGroundIsTheIsotropicCost) {
  const CostGrid grid = test::random_grid(5, 30, 20, 0.15, true, 0.5);
  SearchParams p;
  p.cost_weight = 2.0;
  const TerrainCost flat(grid, p);
  GridPlanner aware(flat);
  GridPlanner isotropic(grid, p);
  for (int k = 0; k < 10; ++k) {
    const Index a(k, 1 + k);
    const Index b(29 - k, 18 - k);
    if (std::isinf(grid.at(a)) || std::isinf(grid.at(b))) {
      continue;
    }
    const PlanResult r1 = aware.plan(a, b);
    const PlanResult r2 = isotropic.plan(a, b);
    ASSERT_EQ(r1.status, r2.status);
    if (r1.found()) {
      EXPECT_NEAR(r1.stats.cost, r2.stats.cost, 1e-9 * r2.stats.cost);
    }
  }
}

TEST(DirectionAwarePlanning, UnknownElevationIsBlocked) {
  CostGrid grid = test::empty_grid(5, 3, 1.0);
  std::vector<float> z(15, 0.0F);
  for (int y = 0; y < 3; ++y) {
    z[static_cast<std::size_t>(y) * 5 + 2] = NAN;
  }
  const TerrainCost cost(grid, z, VehicleParams{}, SearchParams{});
  EXPECT_TRUE(cost.cell_model().blocked(Index(2, 1)));
  EXPECT_EQ(GridPlanner(cost).plan(Index(0, 1), Index(4, 1)).status, PlanStatus::kNoPath);
}

TEST(DirectionAwarePlanning, InadmissibleVariantsFindAllowedPaths) {
  const Dem dem = mesa(41, 1.0);
  const VehicleParams v = mesa_vehicle();
  for (Algorithm a : {Algorithm::kImprovedHeuristic, Algorithm::kExpWeighted, Algorithm::kImprovedExpWeighted}) {
    for (Objective o : {Objective::kDistance, Objective::kTime, Objective::kEnergy}) {
      SearchParams p;
      p.algorithm = a;
      p.objective = o;
      p.connectivity = Connectivity::kSixteen;
      const TerrainCost cost(test::empty_grid(41, 41, 1.0), dem.z, v, p);
      const PlanResult r = GridPlanner(cost).plan(Index(1, 1), Index(20, 20));
      ASSERT_TRUE(r.found()) << r.message;
      expect_within_limits(dem, v, r.cells);
    }
  }
}

TEST(DirectionAwarePlanning, EnumNamesRoundTrip) {
  for (Objective o : {Objective::kDistance, Objective::kTime, Objective::kEnergy}) {
    const auto back = objective_from_string(to_string(o));
    ASSERT_TRUE(back.has_value());
    EXPECT_EQ(*back, o);
  }
  EXPECT_FALSE(objective_from_string("speed").has_value());
  for (int n : {4, 8, 16}) {
    const auto c = connectivity_from_count(n);
    ASSERT_TRUE(c.has_value());
    EXPECT_EQ(neighbour_count(*c), n);
  }
  EXPECT_FALSE(connectivity_from_count(6).has_value());
}

}  // namespace
}  // namespace ridgeline::planning
