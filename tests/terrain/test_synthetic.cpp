// The synthetic mountain generator: deterministic, mountainous, with gullies, rocks and trees.
#include <gtest/gtest.h>

#include <cmath>

#include "ridgeline/terrain/Features.hpp"
#include "ridgeline/terrain/Rasterize.hpp"
#include "ridgeline/terrain/SyntheticTerrain.hpp"

namespace rt = ridgeline::terrain;
namespace rg = ridgeline::grid;

namespace {
rt::SyntheticTerrainParams small(std::uint64_t seed) {
  rt::SyntheticTerrainParams p;
  p.seed = seed;
  p.size_m = 60.0;
  p.points_per_m2 = 2.0;
  p.gullies = 2;
  return p;
}
}  // namespace

TEST(Synthetic, SameSeedSameCloudAndOtherSeedOtherCloud) {
  const rt::PointCloud a = rt::SyntheticTerrain(small(3)).point_cloud();
  const rt::PointCloud b = rt::SyntheticTerrain(small(3)).point_cloud();
  const rt::PointCloud c = rt::SyntheticTerrain(small(4)).point_cloud();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.points[i], b.points[i]) << i;
  }
  EXPECT_TRUE(a.size() != c.size() || a.points[100] != c.points[100]);
  // About 2 points per m^2 minus the gaps, plus trees.
  EXPECT_GT(a.size(), 0.8 * 2.0 * 60 * 60);
  EXPECT_LT(a.size(), 1.3 * 2.0 * 60 * 60);
  const rt::SyntheticTerrain copy = rt::SyntheticTerrain(small(3));
  const rt::SyntheticTerrain copied = copy;  // copies share the lookup index
  EXPECT_EQ(copy.height(10, 20), copied.height(10, 20));
}

TEST(Synthetic, HasMountainReliefGulliesAndGaps) {
  const rt::SyntheticTerrain terrain(small(11));
  const rg::Raster r = terrain.raster(0.5);
  float lo = INFINITY;
  float hi = -INFINITY;
  for (float v : r.values) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  EXPECT_GT(hi - lo, 5.0F) << "relief";
  const auto gully = *rt::compute_gully_depth(r.geometry, r.values, 2.5, 0.5);
  const auto found = std::count_if(gully.begin(), gully.end(), [](float d) { return d > 0.5F; });
  EXPECT_GT(found, 50) << "carved gullies are negative obstacles";

  const rt::PointCloud cloud = terrain.point_cloud();
  auto g = rt::geometry_from_bounds(rt::bounds_of(cloud), 0.5);
  ASSERT_TRUE(g);
  auto grid = rt::rasterize(cloud, *g);
  ASSERT_TRUE(grid);
  const auto& count = grid->layer(rg::layers::kCount);
  const auto empty = std::count(count.begin(), count.end(), 0.0F);
  EXPECT_GT(empty, 0) << "gaps leave unknown cells";
  const auto& clutter = grid->layer(rg::layers::kClutter);
  EXPECT_GT(std::count_if(clutter.begin(), clutter.end(), [](float c) { return c > 0.5F; }), 0) << "trunks are clutter";
}

TEST(Synthetic, MeshFollowsTheHeightFunction) {
  const rt::SyntheticTerrain terrain(small(5));
  const ridgeline::TriangleMesh m = terrain.mesh(2.0);
  EXPECT_EQ(m.vertices.size(), 31U * 31U);
  EXPECT_EQ(m.triangles.size(), 2U * 30U * 30U);
  EXPECT_FLOAT_EQ(m.vertices[31 * 5 + 7].z(), static_cast<float>(terrain.height(14.0, 10.0)));
}
