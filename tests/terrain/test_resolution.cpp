// Resolution-aware traversability: each feature judged at the scale it describes, so smooth
// terrain under the vehicle's limits has no lethal cell at any cell size, dense points still show
// rocks in coarse cells, and what a grid cannot resolve is said, not invented.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "ridgeline/terrain/Rasterize.hpp"
#include "ridgeline/terrain/TerrainPipeline.hpp"

namespace rt = ridgeline::terrain;
namespace rg = ridgeline::grid;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
constexpr int kMinCells = 64;  // cells along each side of a test surface, at least

using Surface = std::function<double(double, double)>;

// A plane rising at `slope_deg` towards the north-east.
Surface plane(double slope_deg) {
  const double g = std::tan(slope_deg * kDegToRad) / std::sqrt(2.0);
  return [g](double x, double y) { return 300.0 + g * (x + y); };
}

// The wavelength of the test hills: 32 cells, and at least 40 m, so that they are smooth at the
// vehicle's scale (a 3 m hill of 0.3 m cells is a field of 0.5 m gullies to a 2 m vehicle).
double wavelength_m(double cell_m) { return std::max(32.0 * cell_m, 40.0); }

// Cells along each side of a test surface: a whole wavelength of hills.
int cells_for(double cell_m) {
  return std::max(kMinCells, static_cast<int>(std::ceil(wavelength_m(cell_m) / cell_m - 1e-9)));
}

// Hills z = A sin(kx) sin(ky), whose steepest slope is `slope_deg` (the gradient's largest
// magnitude is A k).
Surface hills(double cell_m, double slope_deg) {
  const double k = 2.0 * kPi / wavelength_m(cell_m);
  const double a = std::tan(slope_deg * kDegToRad) / k;
  return [a, k](double x, double y) { return 500.0 + a * std::sin(k * x) * std::sin(k * y); };
}

rg::LayeredGrid raster_of(double cell_m, const Surface& f) {
  rg::Raster r;
  r.geometry.resolution_m = cell_m;
  r.geometry.width = cells_for(cell_m);
  r.geometry.height = cells_for(cell_m);
  for (int y = 0; y < r.geometry.height; ++y) {
    for (int x = 0; x < r.geometry.width; ++x) {
      const rg::Position c = r.geometry.center(rg::Index(x, y));
      r.values.push_back(static_cast<float>(f(c.x(), c.y())));
    }
  }
  return rt::grid_from_raster(r);
}

// `per_side` x `per_side` points per cell on a lattice, jittered (deterministically) by up to a
// quarter of its spacing when there are several per cell.
rt::PointCloud cloud_of(double cell_m, int per_side, const Surface& f) {
  rt::PointCloud cloud;
  const int n = cells_for(cell_m) * per_side;
  const double step = cell_m / per_side;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const double amount = per_side > 1 ? 0.25 : 0.0;
      const double jx = amount * std::sin(12.9898 * i + 78.233 * j);
      const double jy = amount * std::cos(39.3468 * i + 11.135 * j);
      const double x = (i + 0.5 + jx) * step;
      const double y = (j + 0.5 + jy) * step;
      cloud.add_map_point(Eigen::Vector3d(x, y, f(x, y)));
    }
  }
  return cloud;
}

rt::PipelineParams params_at(double cell_m) {
  rt::PipelineParams p;
  p.cell_size_m = cell_m;
  p.use_geometry = true;
  p.geometry.resolution_m = cell_m;
  p.geometry.width = cells_for(cell_m);
  p.geometry.height = cells_for(cell_m);
  return p;
}

float max_of(const std::vector<float>& v) {
  float m = -INFINITY;
  for (float x : v) {
    m = std::isnan(x) ? m : std::max(m, x);
  }
  return m;
}

double mean_of(const std::vector<float>& v) {
  double sum = 0.0;
  std::size_t n = 0;
  for (float x : v) {
    if (!std::isnan(x)) {
      sum += x;
      ++n;
    }
  }
  return n > 0 ? sum / static_cast<double>(n) : NAN;
}

// The surface is seen: a plane's slope reads true on average, hills reach most of their steepest.
void expect_slope_seen(const rt::TerrainMap& map, const std::string& name, double slope, const std::string& what) {
  const auto& s = map.grid.layer(rg::layers::kSlope);
  if (name == "plane") {
    EXPECT_NEAR(mean_of(s), slope, 1.0) << what;
  } else {
    EXPECT_GT(max_of(s), 0.8 * slope) << what;
  }
}

void expect_no_lethal_cell(const rt::TerrainMap& map, const std::string& what) {
  const auto& t = map.traversability;
  EXPECT_EQ(t.lethal_before_inflation, 0u) << what << ": slope " << t.lethal_slope << ", step " << t.lethal_step
                                           << ", roughness " << t.lethal_roughness << ", gully " << t.lethal_gully;
}

const double kCellSizes[] = {0.1, 0.25, 1.0, 10.0, 30.0, 80.0, 100.0};

}  // namespace

TEST(Resolution, SmoothRastersUnderTheSlopeLimitHaveNoLethalCellAtAnyCellSize) {
  for (double cell : kCellSizes) {
    for (double slope : {5.0, 20.0, 28.0}) {
      const std::string what = "cell " + std::to_string(cell) + " m, slope " + std::to_string(slope) + " deg";
      for (const auto& [name, surface] : {std::pair<const char*, Surface>{"plane", plane(slope)},
                                          std::pair<const char*, Surface>{"hills", hills(cell, slope)}}) {
        auto map = rt::finish_terrain_map(raster_of(cell, surface), params_at(cell), {});
        ASSERT_TRUE(map) << map.error().message;
        expect_no_lethal_cell(*map, what + ", " + name);
        expect_slope_seen(*map, name, slope, what + ", " + name);
      }
    }
  }
}

TEST(Resolution, SmoothCloudsUnderTheSlopeLimitHaveNoLethalCellAtAnyCellSize) {
  for (double cell : kCellSizes) {
    for (int per_side : {1, 3}) {  // sparse (1 point per cell, at its centre) and dense (9, jittered)
      for (double slope : {20.0, 25.0}) {
        const std::string what = "cell " + std::to_string(cell) + " m, " + std::to_string(per_side * per_side) +
                                 " points per cell, slope " + std::to_string(slope) + " deg";
        for (const auto& [name, surface] : {std::pair<const char*, Surface>{"plane", plane(slope)},
                                            std::pair<const char*, Surface>{"hills", hills(cell, slope)}}) {
          auto map = rt::build_terrain_map(cloud_of(cell, per_side, surface), params_at(cell));
          ASSERT_TRUE(map) << map.error().message;
          expect_no_lethal_cell(*map, what + ", " + name);
          expect_slope_seen(*map, name, slope, what + ", " + name);
        }
      }
    }
  }
}

TEST(Resolution, TooSteepStaysLethalAtEveryCellSize) {
  for (double cell : kCellSizes) {
    auto map = rt::finish_terrain_map(raster_of(cell, plane(40.0)), params_at(cell), {});
    ASSERT_TRUE(map);
    EXPECT_EQ(map->traversability.lethal_slope, map->grid.geometry().cell_count()) << cell;
  }
}

TEST(Resolution, CoarseCellsOverDensePointsStillSeeABoulder) {
  // 2 m cells, 100 points per cell, a 15-degree slope with a 0.6 m boulder (1 m across) on it.
  const double cell = 2.0;
  const Surface ground = plane(15.0);
  const rg::Position boulder(30.5 * cell, 20.5 * cell);  // the centre of cell (30, 20)
  auto f = [&](double x, double y) {
    const bool on = std::abs(x - boulder.x()) < 0.5 && std::abs(y - boulder.y()) < 0.5;
    return ground(x, y) + (on ? 0.6 : 0.0);
  };
  auto map = rt::build_terrain_map(cloud_of(cell, 10, f), params_at(cell));
  ASSERT_TRUE(map) << map.error().message;
  EXPECT_EQ(map->resolution.step.source, "points");
  EXPECT_EQ(map->resolution.roughness.source, "points");
  const rg::GridGeometry& g = map->grid.geometry();
  const auto& clutter = map->grid.layer(rg::layers::kClutter);
  std::size_t lethal_cells = 0;
  for (std::size_t i = 0; i < clutter.size(); ++i) {
    const rg::Position c = g.center(g.cell_of_linear(i));
    const bool boulder_cell = (c - boulder).norm() < 1e-9;
    if (boulder_cell) {
      EXPECT_NEAR(clutter[i], 0.6, 0.1) << "cell " << i << " at " << c.transpose();
    } else {
      EXPECT_LT(clutter[i], 0.05) << "the slope inside cell " << i << " is not clutter";
    }
  }
  lethal_cells = map->traversability.lethal_step;
  EXPECT_EQ(lethal_cells, 1u);
  EXPECT_EQ(map->traversability.lethal_slope, 0u);
}

TEST(Resolution, SummaryOfWhatACellSizeResolves) {
  auto fine = rt::finish_terrain_map(raster_of(0.5, plane(5.0)), params_at(0.5), {});
  ASSERT_TRUE(fine);
  for (const auto* f :
       {&fine->resolution.slope, &fine->resolution.step, &fine->resolution.roughness, &fine->resolution.gully}) {
    EXPECT_TRUE(f->resolved);
    EXPECT_EQ(f->source, "grid");
  }
  auto coarse = rt::finish_terrain_map(raster_of(80.0, plane(5.0)), params_at(80.0), {});
  ASSERT_TRUE(coarse);
  EXPECT_TRUE(coarse->resolution.slope.resolved);
  EXPECT_FALSE(coarse->resolution.step.resolved);
  EXPECT_NE(coarse->resolution.step.reason.find("footprint_radius_m"), std::string::npos);
  EXPECT_FALSE(coarse->resolution.roughness.resolved);
  EXPECT_NE(coarse->resolution.roughness.reason.find("roughness_radius_m"), std::string::npos);
  EXPECT_FALSE(coarse->resolution.gully.resolved);
  EXPECT_NE(coarse->resolution.gully.reason.find("gully_max_width_m"), std::string::npos);
  // Unresolved layers are unknown (NaN), not zero and not invented.
  for (const char* layer : {rg::layers::kRoughness, rg::layers::kRise, rg::layers::kGully}) {
    for (float v : coarse->grid.layer(layer)) {
      ASSERT_TRUE(std::isnan(v)) << layer;
    }
  }
}

TEST(Resolution, WarnsWhenMostCellsAreLethalNamingTheLimit) {
  auto steep = rt::finish_terrain_map(raster_of(10.0, plane(45.0)), params_at(10.0), {});
  ASSERT_TRUE(steep);
  ASSERT_EQ(steep->warnings.size(), 1u);
  EXPECT_NE(steep->warnings[0].find("100% of the cells are lethal"), std::string::npos) << steep->warnings[0];
  EXPECT_NE(steep->warnings[0].find("max_slope_deg (30 deg)"), std::string::npos) << steep->warnings[0];
  EXPECT_NE(steep->warnings[0].find("10 m"), std::string::npos) << steep->warnings[0];
  auto gentle = rt::finish_terrain_map(raster_of(10.0, plane(5.0)), params_at(10.0), {});
  ASSERT_TRUE(gentle);
  EXPECT_TRUE(gentle->warnings.empty());
}

TEST(Resolution, WarnsWhenSparsePointsLeaveMostCellsUnknownAndSuggestsACell) {
  // One point every 4 cells along each axis: 1/16 of the cells get a sample.
  rt::PointCloud cloud;
  for (int j = 0; j < 16; ++j) {
    for (int i = 0; i < 16; ++i) {
      cloud.add_map_point(Eigen::Vector3d(4.0 * i + 0.5, 4.0 * j + 0.5, 10.0));
    }
  }
  rt::PipelineParams p;
  p.cell_size_m = 0.25;
  p.vehicle.hole_fill_radius_m = 0.0;
  auto map = rt::build_terrain_map(cloud, p);
  ASSERT_TRUE(map) << map.error().message;
  ASSERT_FALSE(map->warnings.empty());
  const std::string& w = map->warnings.back();
  EXPECT_NE(w.find("of the cells are unknown"), std::string::npos) << w;
  EXPECT_NE(w.find("apart"), std::string::npos) << w;
  EXPECT_NE(w.find("--cell"), std::string::npos) << w;
}

TEST(Resolution, HugeFeatureWindowsAreRefusedNotComputed) {
  // Issue 12: roughness_radius_m / step_radius_m of 1e6 m took 8 GB; now a limit names the key.
  for (const char* key : {"roughness_radius_m", "step_radius_m"}) {
    rt::PipelineParams p = params_at(1.0);
    (std::string(key) == "step_radius_m" ? p.vehicle.step_radius_m : p.vehicle.roughness_radius_m) = 1e6;
    auto map = rt::finish_terrain_map(raster_of(1.0, plane(5.0)), p, {});
    ASSERT_FALSE(map) << key;
    EXPECT_EQ(map.error().code, ridgeline::ErrorCode::kLimitExceeded);
    EXPECT_EQ(map.error().limit, key);
    EXPECT_NE(map.error().message.find("1e+06 m"), std::string::npos) << map.error().message;
  }
}
