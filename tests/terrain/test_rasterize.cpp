// Binning, mesh rasterisation, hole filling and the OcTree ground.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "../common/TestFiles.hpp"
#include "ridgeline/grid/Random.hpp"
#include "ridgeline/terrain/OctreeGround.hpp"
#include "ridgeline/terrain/Rasterize.hpp"

namespace rt = ridgeline::terrain;
namespace rg = ridgeline::grid;
namespace layers = rg::layers;
using ridgeline::ErrorCode;
using ridgeline::test::expect_error;
using ridgeline::test::temp_path;

namespace {

rg::GridGeometry square(double cell, int n, rg::Position origin = rg::Position(0, 0)) {
  rg::GridGeometry g;
  g.origin_m = origin;
  g.resolution_m = cell;
  g.width = n;
  g.height = n;
  return g;
}

}  // namespace

TEST(Geometry, FromBoundsSnapsTheOriginAndRefusesHugeGrids) {
  rt::Bounds3 b;
  b.min_m = Eigen::Vector3d(10.3, -4.6, 0);
  b.max_m = Eigen::Vector3d(19.9, 5.1, 1);
  auto g = rt::geometry_from_bounds(b, 0.5);
  ASSERT_TRUE(g) << g.error().message;
  EXPECT_DOUBLE_EQ(g->origin_m.x(), 10.0);
  EXPECT_DOUBLE_EQ(g->origin_m.y(), -5.0);
  EXPECT_EQ(g->width, 20);   // 10.0 .. 20.0 holds 19.9
  EXPECT_EQ(g->height, 21);  // -5.0 .. 5.5 holds 5.1
  expect_error(rt::geometry_from_bounds(b, 0.001, 1000000), ErrorCode::kLimitExceeded, {"limit", "cells"});
  expect_error(rt::geometry_from_bounds(b, 0.0), ErrorCode::kInvalidArgument, {"cell size"});
  expect_error(rt::geometry_from_bounds(rt::Bounds3{}, 1.0), ErrorCode::kParse, {"no extent"});
}

TEST(Rasterize, CloudCellsGetMinMaxCountGroundAndClutter) {
  rt::PointCloud c;
  c.offset_m = Eigen::Vector3d(1000, 2000, 500);
  // Cell (0, 0): ground 0.0 / 0.1 with a trunk up to 1.5 m and a canopy at 4-6 m.
  for (float z : {0.0F, 0.1F, 0.8F, 1.5F, 4.0F, 6.0F}) {
    c.points.emplace_back(0.2F, 0.3F, z);
  }
  // Cell (1, 0): plain ground.
  c.points.emplace_back(1.5F, 0.5F, 2.0F);
  c.points.emplace_back(1.6F, 0.4F, 2.2F);
  c.points.emplace_back(99.0F, 99.0F, 0.0F);  // outside: ignored
  const rg::GridGeometry g = square(1.0, 2, rg::Position(1000, 2000));
  auto grid = rt::rasterize(c, g);
  ASSERT_TRUE(grid) << grid.error().message;
  const auto at = [&](const char* layer, int x, int y) { return grid->at(layer, rg::Index(x, y)); };
  EXPECT_FLOAT_EQ(at(layers::kMin, 0, 0), 500.0F);
  EXPECT_FLOAT_EQ(at(layers::kMax, 0, 0), 506.0F);
  EXPECT_FLOAT_EQ(at(layers::kCount, 0, 0), 6.0F);
  EXPECT_NEAR(at(layers::kElevation, 0, 0), 500.05, 1e-4);
  EXPECT_NEAR(at(layers::kClutter, 0, 0), 1.45, 1e-4);     // trunk top above the ground mean; canopy ignored
  EXPECT_NEAR(at(layers::kElevation, 1, 0), 502.0, 1e-4);  // 2.2 is above the 0.2 m ground band: clutter
  EXPECT_NEAR(at(layers::kClutter, 1, 0), 0.2, 1e-4);
  EXPECT_TRUE(std::isnan(at(layers::kElevation, 0, 1)));
  EXPECT_FLOAT_EQ(at(layers::kCount, 0, 1), 0.0F);
}

// One sample a cell on a plane, each cell's sample offset from its centre by a random amount per
// column along x and per row along y, with random holes and two empty rows: the grid is tall
// enough to be moved in several bands of rows at once. Along each axis the two one-sided slopes
// are then exactly the plane's, so a cell with two known neighbours along an axis (both sides, or
// two on one side at an edge or a hole) is moved to the plane's height at its centre along it; a
// cell without keeps its sample's offset along that axis.
namespace {
void expect_sparse_cells_move_to_their_centres(int kW, int kH) {
  constexpr double kCell = 0.5;
  constexpr double kA = 0.3;    // dz/dx
  constexpr double kB = -0.45;  // dz/dy
  ridgeline::Random rng(17);
  std::vector<double> ox(kW);
  std::vector<double> oy(kH);
  for (double& o : ox) {
    o = rng.uniform(-0.2, 0.2);
  }
  for (double& o : oy) {
    o = rng.uniform(-0.2, 0.2);
  }
  std::vector<bool> known(static_cast<std::size_t>(kW) * kH);
  rt::PointCloud c;
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      const bool hole = rng.uniform() < 0.15 || y == 53 || y == 130;
      known[static_cast<std::size_t>(y) * kW + x] = !hole;
      if (!hole) {
        const double px = (x + 0.5) * kCell + ox[x];
        const double py = (y + 0.5) * kCell + oy[y];
        c.points.emplace_back(static_cast<float>(px), static_cast<float>(py), static_cast<float>(kA * px + kB * py));
      }
    }
  }
  rg::GridGeometry g = square(kCell, kW);
  g.height = kH;
  auto grid = rt::rasterize(c, g);
  ASSERT_TRUE(grid) << grid.error().message;
  auto is_known = [&](int x, int y) {
    return x >= 0 && y >= 0 && x < kW && y < kH && known[static_cast<std::size_t>(y) * kW + x];
  };
  // Two known neighbours along (ux, uy): on both sides, or two on one side.
  auto has_pair = [&](int x, int y, int ux, int uy) {
    const bool l1 = is_known(x - ux, y - uy);
    const bool r1 = is_known(x + ux, y + uy);
    return (l1 && r1) || (r1 && is_known(x + 2 * ux, y + 2 * uy)) || (l1 && is_known(x - 2 * ux, y - 2 * uy));
  };
  int moved_both = 0;
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      const float z = grid->at(layers::kElevation, rg::Index(x, y));
      if (!is_known(x, y)) {
        EXPECT_TRUE(std::isnan(z)) << x << "," << y;
        continue;
      }
      const bool along_x = has_pair(x, y, 1, 0);
      const bool along_y = has_pair(x, y, 0, 1);
      moved_both += along_x && along_y ? 1 : 0;
      const double expected =
          kA * (x + 0.5) * kCell + kB * (y + 0.5) * kCell + (along_x ? 0.0 : kA * ox[x]) + (along_y ? 0.0 : kB * oy[y]);
      // A few roundings' worth: 2e-5 m where a float's step is 3.8e-6 m (about 50 m; the tall
      // grids reach 300 m), five steps higher up.
      const double step = std::abs(expected) * std::numeric_limits<float>::epsilon();
      ASSERT_NEAR(z, expected, std::max(2e-5, 5.0 * step))
          << "cell " << x << "," << y << (along_x ? "" : ", no pair along x") << (along_y ? "" : ", no pair along y");
    }
  }
  EXPECT_GT(moved_both, kW * kH / 2);
}
}  // namespace

TEST(Rasterize, SparseCellsMoveToTheirCentresInEveryBandOfRows) { expect_sparse_cells_move_to_their_centres(40, 211); }

// Tall enough that the binning moves the inner rows of its strips of rows as it goes (64 strips of
// 8 rows or more for every core), the strips' edge rows at the end. (On more than 8 cores the
// blocks of rows outgrow such strips and the whole grid is moved at the end instead.)
TEST(Rasterize, SparseCellsMoveToTheirCentresAsTheyAreBinned) {
  const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  expect_sparse_cells_move_to_their_centres(9, 8 * 64 * cores + 13);
  expect_sparse_cells_move_to_their_centres(9, 11 * 64 * cores + 5);
}

// Cells of 1 to 7 samples at random heights (ground, clutter, canopy, now and then a low outlier),
// against each cell judged here from its own samples as Rasterize.hpp describes it: cells of up to
// 4 samples take a branch-free path of their own, the others the general one.
TEST(Rasterize, CellsOfFewSamplesMatchTheirDefinition) {
  constexpr int kN = 60;
  ridgeline::Random rng(2026);
  rt::PointCloud c;
  c.offset_m = Eigen::Vector3d(0, 0, 120);
  std::vector<std::vector<float>> cells(static_cast<std::size_t>(kN) * kN);
  for (int y = 0; y < kN; ++y) {
    for (int x = 0; x < kN; ++x) {
      const int m = rng.uniform_int(0, 7);
      const double ground = rng.uniform(-3.0, 3.0);
      for (int k = 0; k < m; ++k) {
        const double kind = rng.uniform();
        double z = ground + rng.uniform(0.0, 0.3);  // within the 0.2 m band or just above it
        if (kind < 0.2) {
          z = ground + rng.uniform(0.3, 2.5);  // clutter, or higher than the clearance
        } else if (kind < 0.3) {
          z = ground - rng.uniform(0.0, 1.0);  // lower: an outlier when it is alone in a cell of 4 or more
        }
        const auto zf = static_cast<float>(z);
        cells[static_cast<std::size_t>(y) * kN + x].push_back(zf);
        c.points.emplace_back(static_cast<float>(x + rng.uniform(0.01, 0.99)),
                              static_cast<float>(y + rng.uniform(0.01, 0.99)), zf);
      }
    }
  }
  rt::RasterizeParams params;
  params.fit_cell_planes = false;  // no in-cell planes, and the heights stay where the samples are
  auto grid = rt::rasterize(c, square(1.0, kN), params);
  ASSERT_TRUE(grid) << grid.error().message;
  int few = 0;
  int outliers = 0;
  int with_clutter = 0;
  for (int y = 0; y < kN; ++y) {
    for (int x = 0; x < kN; ++x) {
      std::vector<float> z = cells[static_cast<std::size_t>(y) * kN + x];
      const rg::Index at(x, y);
      ASSERT_FLOAT_EQ(grid->at(layers::kCount, at), static_cast<float>(z.size()));
      if (z.empty()) {
        EXPECT_TRUE(std::isnan(grid->at(layers::kElevation, at)));
        continue;
      }
      few += z.size() <= 4 ? 1 : 0;
      std::vector<float> sorted = z;
      std::sort(sorted.begin(), sorted.end());
      float ref = sorted[0];
      if (sorted.size() >= 4 && sorted[1] - sorted[0] > params.ground_band_m) {
        ref = sorted[1];
        ++outliers;
      }
      // Heights above the reference in float, against the band and the clearance in float, as the
      // binning measures them (a sample right at the band's edge falls on the same side).
      const auto band = static_cast<float>(params.ground_band_m);
      const auto clearance = static_cast<float>(params.clearance_height_m);
      double sum = 0.0;
      int n = 0;
      double top = -INFINITY;
      for (const float v : z) {
        const float above = v - ref;
        if (above >= 0.0F && above <= band) {
          sum += v;
          ++n;
        } else if (above > band && above <= clearance) {
          top = std::max(top, static_cast<double>(v));
        }
      }
      ASSERT_GT(n, 0);
      with_clutter += std::isfinite(top) ? 1 : 0;
      // Heights about 120 m, where a float's step is 7.6e-6 m: 2e-5 m is a few roundings.
      const std::string cell = std::to_string(x) + "," + std::to_string(y) + " of " + std::to_string(z.size());
      EXPECT_FLOAT_EQ(grid->at(layers::kMin, at), 120.0F + sorted.front()) << cell;
      EXPECT_FLOAT_EQ(grid->at(layers::kMax, at), 120.0F + sorted.back()) << cell;
      EXPECT_NEAR(grid->at(layers::kElevation, at), 120.0 + sum / n, 2e-5) << cell;
      EXPECT_NEAR(grid->at(layers::kClutter, at), std::isfinite(top) ? top - sum / n : 0.0, 2e-5) << cell;
    }
  }
  // Every path was taken, many times: 1-4 samples in about half the cells (m is uniform in 0-7);
  // with this seed 1810 cells of few samples, 659 lone low outliers, 1982 cells with clutter.
  EXPECT_GT(few, kN * kN / 3);
  EXPECT_GT(outliers, 20);
  EXPECT_GT(with_clutter, kN * kN / 4);
}

namespace {

// Every cell of `c` binned without in-cell planes holds exactly its own samples: its count, its
// lowest and highest, NaN ground when it has none, else the mean of its samples (the callers keep
// every sample of a cell within the 0.2 m ground band of its lowest). The mean is added up in the
// cloud's order, as the binning adds it, in double: the binning's result is that mean rounded to
// float, within half a float step (1.2e-7 m for heights below 2.2 m) of it.
void expect_cells_hold_their_own_samples(const rt::PointCloud& c, const rg::GridGeometry& g) {
  rt::RasterizeParams params;
  params.fit_cell_planes = false;
  auto grid = rt::rasterize(c, g, params);
  ASSERT_TRUE(grid) << grid.error().message;
  const auto w = static_cast<std::size_t>(g.width);
  std::vector<std::vector<float>> cells(g.cell_count());
  for (const auto& p : c.points) {
    if (p.x() >= 0.0F && p.y() >= 0.0F && p.x() < static_cast<float>(g.width) && p.y() < static_cast<float>(g.height) &&
        std::isfinite(p.z())) {  // 1 m cells from the origin
      cells[static_cast<std::size_t>(p.y()) * w + static_cast<std::size_t>(p.x())].push_back(p.z());
    }
  }
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const std::vector<float>& z = cells[i];
    const rg::Index at(static_cast<int>(i % w), static_cast<int>(i / w));
    const std::string cell = std::to_string(at.x()) + "," + std::to_string(at.y());
    ASSERT_EQ(grid->at(layers::kCount, at), static_cast<float>(z.size())) << cell;
    if (z.empty()) {
      ASSERT_TRUE(std::isnan(grid->at(layers::kElevation, at))) << cell;
      continue;
    }
    double sum = 0.0;
    for (const float v : z) {
      sum += v;
    }
    ASSERT_EQ(grid->at(layers::kMin, at), *std::min_element(z.begin(), z.end())) << cell;
    ASSERT_EQ(grid->at(layers::kMax, at), *std::max_element(z.begin(), z.end())) << cell;
    ASSERT_NEAR(grid->at(layers::kElevation, at), sum / static_cast<double>(z.size()), 1e-6) << cell;
  }
}

void shuffle(rt::PointCloud& c, ridgeline::Random& rng) {  // Fisher-Yates
  for (std::size_t i = c.points.size() - 1; i > 0; --i) {
    std::swap(c.points[i], c.points[static_cast<std::size_t>(rng.uniform_int(0, static_cast<int>(i)))]);
  }
}

}  // namespace

// Many samples in shuffled order, some outside the grid or without a height: the binning's first
// pass lists each block's samples per chunk of the cloud in pages of 512 (8 chunks on 2 cores), and
// here every chunk has samples of every block (a block is one row of 3000 cells of 1.5 samples on
// average), about 560 of them (a chain of two pages, the last one partly filled; three on 1 core).
TEST(Rasterize, ShuffledSamplesOfEveryChunkLandInTheirCells) {
  constexpr int kW = 3000;
  constexpr int kH = 150;
  ridgeline::Random rng(11);
  rt::PointCloud c;
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      const int m = rng.uniform_int(0, 3);
      const double ground = rng.uniform(-2.0, 2.0);
      for (int k = 0; k < m; ++k) {
        c.points.emplace_back(static_cast<float>(x + rng.uniform(0.01, 0.99)),
                              static_cast<float>(y + rng.uniform(0.01, 0.99)),
                              static_cast<float>(ground + rng.uniform(0.0, 0.15)));  // all within the band
      }
    }
  }
  for (int k = 0; k < 5000; ++k) {  // beyond every edge, and in the grid without a height
    c.points.emplace_back(static_cast<float>(rng.uniform(-50.0, kW + 50.0)), -3.0F, 1.0F);
    c.points.emplace_back(-0.5F, static_cast<float>(rng.uniform(-50.0, kH + 50.0)), 1.0F);
    c.points.emplace_back(static_cast<float>(kW + 0.5), static_cast<float>(rng.uniform(0.0, kH)), 1.0F);
    c.points.emplace_back(static_cast<float>(rng.uniform(0.0, kW)), static_cast<float>(kH + 0.5), 1.0F);
    c.points.emplace_back(static_cast<float>(rng.uniform(0.0, kW)), static_cast<float>(rng.uniform(0.0, kH)), NAN);
  }
  shuffle(c, rng);
  ASSERT_GT(c.points.size(), 8U * 65536U);
  rg::GridGeometry g = square(1.0, kW);
  g.height = kH;
  expect_cells_hold_their_own_samples(c, g);
}

// Extremes of the counting sort within a block of rows: a cell of 6000 samples among cells of a
// few (its samples judged by the general path, far beyond the few-sample one's slots), and a
// block of 1.2 M cells (one row), most of them empty.
TEST(Rasterize, CellsOfThousandsOfSamplesAndBlocksOfMillionsOfCells) {
  ridgeline::Random rng(5);
  // 12 x 12 cells, one of them with 6000 samples, the others with 1-3; shuffled.
  rt::PointCloud dense;
  for (int k = 0; k < 6000; ++k) {
    dense.points.emplace_back(static_cast<float>(5 + rng.uniform(0.01, 0.99)),
                              static_cast<float>(7 + rng.uniform(0.01, 0.99)),
                              static_cast<float>(1.0 + rng.uniform(0.0, 0.15)));
  }
  for (int y = 0; y < 12; ++y) {
    for (int x = 0; x < 12; ++x) {
      for (int k = x == 5 && y == 7 ? 0 : rng.uniform_int(1, 3); k > 0; --k) {
        dense.points.emplace_back(static_cast<float>(x + rng.uniform(0.01, 0.99)),
                                  static_cast<float>(y + rng.uniform(0.01, 0.99)),
                                  static_cast<float>(rng.uniform(0.0, 0.15)));
      }
    }
  }
  shuffle(dense, rng);
  expect_cells_hold_their_own_samples(dense, square(1.0, 12));
  // One row of 1.2 M cells, 300 k samples at random along it.
  rg::GridGeometry row = square(1.0, 1);
  row.width = 1200000;
  rt::PointCloud wide;
  for (int k = 0; k < 300000; ++k) {
    wide.points.emplace_back(static_cast<float>(rng.uniform_int(0, row.width - 1) + 0.5), 0.5F,
                             static_cast<float>(rng.uniform(0.0, 0.15)));
  }
  expect_cells_hold_their_own_samples(wide, row);
}

// Cells of 1 to 4 ground samples on a gentle plane, spread around a point offset from the cell's
// centre by a random amount per column along x and per row along y (as in the test above, so that
// the one-sided slopes are the plane's), and in half of them a bush 1 m above the plane somewhere
// else in the cell: every cell moves to the plane's height at its centre, by where its ground samples
// lie on average (the bush's place does not count).
TEST(Rasterize, CellsOfFewSamplesMoveByWhereTheirGroundSamplesLie) {
  constexpr int kN = 48;
  constexpr double kCell = 0.5;
  constexpr double kA = 0.1;    // dz/dx
  constexpr double kB = -0.15;  // dz/dy: a cell spans 0.125 m of height, within the ground band
  ridgeline::Random rng(7);
  std::vector<double> ox(kN);
  std::vector<double> oy(kN);
  for (int k = 0; k < kN; ++k) {
    ox[k] = rng.uniform(-0.1, 0.1);
    oy[k] = rng.uniform(-0.1, 0.1);
  }
  rt::PointCloud c;
  auto plane = [&](double px, double py) { return kA * px + kB * py; };
  auto add = [&](double px, double py, double above) {
    c.points.emplace_back(static_cast<float>(px), static_cast<float>(py), static_cast<float>(plane(px, py) + above));
  };
  for (int y = 0; y < kN; ++y) {
    for (int x = 0; x < kN; ++x) {
      const double px = (x + 0.5) * kCell + ox[x];
      const double py = (y + 0.5) * kCell + oy[y];
      const int m = rng.uniform_int(1, 4);
      // Pairs symmetric about the point, and the point itself for an odd count.
      for (int pair = 0; pair < m / 2; ++pair) {
        const double ux = rng.uniform(-0.1, 0.1);
        const double uy = rng.uniform(-0.1, 0.1);
        add(px + ux, py + uy, 0.0);
        add(px - ux, py - uy, 0.0);
      }
      if (m % 2 == 1) {
        add(px, py, 0.0);
      }
      if (rng.uniform() < 0.5) {
        add((x + rng.uniform(0.02, 0.98)) * kCell, (y + rng.uniform(0.02, 0.98)) * kCell, 1.0);
      }
    }
  }
  auto grid = rt::rasterize(c, square(kCell, kN));
  ASSERT_TRUE(grid) << grid.error().message;
  for (int y = 0; y < kN; ++y) {
    for (int x = 0; x < kN; ++x) {
      const double expected = plane((x + 0.5) * kCell, (y + 0.5) * kCell);
      // Heights within 6 m of 0, a float's step there at most 4.8e-7 m: 1e-5 m is a few roundings.
      ASSERT_NEAR(grid->at(layers::kElevation, rg::Index(x, y)), expected, 1e-5) << "cell " << x << "," << y;
    }
  }
}

TEST(Rasterize, ALoneLowOutlierIsNotTheGround) {
  rt::PointCloud c;
  for (float z : {0.0F, 0.05F, 0.1F, 0.08F, -1.0F}) {
    c.points.emplace_back(0.5F, 0.5F, z);
  }
  rg::GridGeometry g;
  g.width = g.height = 1;
  auto grid = rt::rasterize(c, g);
  ASSERT_TRUE(grid) << grid.error().message;
  EXPECT_NEAR(grid->at(layers::kElevation, rg::Index(0, 0)), 0.0575, 1e-4);
  EXPECT_FLOAT_EQ(grid->at(layers::kClutter, rg::Index(0, 0)), 0.0F);
  EXPECT_FLOAT_EQ(grid->at(layers::kMin, rg::Index(0, 0)), -1.0F);
}

TEST(Rasterize, ACoarseMeshFillsEveryCellWithItsPlane) {
  ridgeline::TriangleMesh m;
  m.vertices = {{0, 0, 0}, {10, 0, 5}, {10, 10, 7}, {0, 10, 2}};  // the plane z = 0.5 x + 0.2 y
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  auto grid = rt::rasterize(m, square(0.5, 20));
  ASSERT_TRUE(grid) << grid.error().message;
  const auto& g = grid->geometry();
  for (std::size_t i = 0; i < g.cell_count(); ++i) {
    const rg::Position c = g.center(g.cell_of_linear(i));
    ASSERT_FALSE(std::isnan(grid->layer(layers::kElevation)[i])) << "cell " << i;
    EXPECT_NEAR(grid->layer(layers::kElevation)[i], 0.5 * c.x() + 0.2 * c.y(), 0.2 + 1e-4);  // vertices add samples
    EXPECT_NEAR(grid->layer(layers::kMin)[i], 0.5 * c.x() + 0.2 * c.y(), 0.2 + 1e-4);
  }
}

TEST(Rasterize, MeshMatchesItsDenseSampling) {
  // A smooth surface meshed at 1 m, against 60 random samples per cell on the same triangles.
  auto f = [](double x, double y) { return 3.0 * std::sin(x / 5.0) * std::cos(y / 7.0) + 0.1 * x; };
  ridgeline::TriangleMesh m;
  const int n = 30;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      m.vertices.emplace_back(static_cast<float>(i), static_cast<float>(j), static_cast<float>(f(i, j)));
    }
  }
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const auto v = [n](int a, int b) { return static_cast<std::uint32_t>(b * (n + 1) + a); };
      m.triangles.push_back({v(i, j), v(i + 1, j), v(i + 1, j + 1)});
      m.triangles.push_back({v(i, j), v(i + 1, j + 1), v(i, j + 1)});
    }
  }
  rt::PointCloud dense;
  ridgeline::Random rng(7);
  for (const auto& t : m.triangles) {
    for (int k = 0; k < 120; ++k) {
      double a = rng.uniform();
      double b = rng.uniform();
      if (a + b > 1.0) {
        a = 1.0 - a;
        b = 1.0 - b;
      }
      dense.points.push_back(m.vertices[t[0]] + static_cast<float>(a) * (m.vertices[t[1]] - m.vertices[t[0]]) +
                             static_cast<float>(b) * (m.vertices[t[2]] - m.vertices[t[0]]));
    }
  }
  rt::RasterizeParams params;
  params.ground_band_m = 10.0;  // the mean of every sample, like the interpolated centre
  params.clearance_height_m = 10.0;
  const rg::GridGeometry g = square(0.5, 60);
  auto from_mesh = rt::rasterize(m, g, params);
  auto from_cloud = rt::rasterize(dense, g, params);
  ASSERT_TRUE(from_mesh && from_cloud);
  double max_diff = 0.0;
  double sum = 0.0;
  for (std::size_t i = 0; i < g.cell_count(); ++i) {
    const double d = std::abs(from_mesh->layer(layers::kElevation)[i] - from_cloud->layer(layers::kElevation)[i]);
    ASSERT_FALSE(std::isnan(d)) << "cell " << i;
    max_diff = std::max(max_diff, d);
    sum += d;
  }
  EXPECT_LT(sum / static_cast<double>(g.cell_count()), 0.03);
  EXPECT_LT(max_diff, 0.12);
}

TEST(Rasterize, HoleFillingIsBoundedByItsRadius) {
  const rg::GridGeometry g = square(0.5, 40);
  rg::Raster r{g, std::vector<float>(g.cell_count(), 0.0F)};
  // A plane z = 0.1 x with a small hole (radius 1 m) and a big one (radius 5 m).
  for (std::size_t i = 0; i < g.cell_count(); ++i) {
    const rg::Position c = g.center(g.cell_of_linear(i));
    r.values[i] = static_cast<float>(0.1 * c.x());
    if ((c - rg::Position(4, 4)).norm() < 1.0 || (c - rg::Position(13, 13)).norm() < 5.0) {
      r.values[i] = NAN;
    }
  }
  rg::LayeredGrid grid = rt::grid_from_raster(r);
  const std::size_t filled = *rt::fill_holes(grid, 1.5);
  EXPECT_GT(filled, 0U);
  for (std::size_t i = 0; i < g.cell_count(); ++i) {
    const rg::Position c = g.center(g.cell_of_linear(i));
    const float z = grid.layer(layers::kElevation)[i];
    if ((c - rg::Position(4, 4)).norm() < 1.0) {
      EXPECT_NEAR(z, 0.1 * c.x(), 0.06) << "small hole cell " << c.transpose();
    }
    if ((c - rg::Position(13, 13)).norm() < 3.4) {
      EXPECT_TRUE(std::isnan(z)) << "the middle of the big hole stays unknown " << c.transpose();
    }
  }
}

TEST(Rasterize, HoleFillingCanBeCancelledAndThenLeavesTheGrid) {
  const rg::GridGeometry g = square(0.5, 200);
  rg::Raster r{g, std::vector<float>(g.cell_count(), 1.0F)};
  for (std::size_t i = 0; i < g.cell_count(); i += 3) {
    r.values[i] = NAN;
  }
  rg::LayeredGrid grid = rt::grid_from_raster(r);
  const ridgeline::Expected<std::size_t> filled = rt::fill_holes(grid, 2.0, [](const char* stage, double) {
    EXPECT_STREQ(stage, "fill");
    return false;
  });
  ASSERT_FALSE(filled);
  EXPECT_EQ(filled.error().code, ridgeline::ErrorCode::kCancelled);
  EXPECT_TRUE(std::isnan(grid.layer(layers::kElevation)[0]));
  EXPECT_EQ(*rt::fill_holes(grid, 2.0, [](const char*, double) { return true; }), (g.cell_count() + 2) / 3);
}

namespace {

// Ground z = 0 over 12 x 4 m; a bridge deck at 3 m over x in [4, 6); a low overhang at 1 m over
// x in [8, 10).
rt::PointCloud bridge_scene() {
  rt::PointCloud c;
  for (double y = 0.05; y < 4.0; y += 0.1) {
    for (double x = 0.05; x < 12.0; x += 0.1) {
      c.points.emplace_back(static_cast<float>(x), static_cast<float>(y), 0.05F);
      if (x >= 4.0 && x < 6.0) {
        c.points.emplace_back(static_cast<float>(x), static_cast<float>(y), 3.05F);
      }
      if (x >= 8.0 && x < 10.0) {
        c.points.emplace_back(static_cast<float>(x), static_cast<float>(y), 1.05F);
      }
    }
  }
  return c;
}

void expect_bridge_ground(const rg::LayeredGrid& grid) {
  const auto& g = grid.geometry();
  int checked = 0;
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const rg::Position c = g.center(rg::Index(x, y));
      const float z = grid.at(layers::kElevation, rg::Index(x, y));
      if (c.x() > 4.2 && c.x() < 5.8) {
        EXPECT_NEAR(z, 0.05, 0.06) << "under the bridge at " << c.transpose();
        EXPECT_NEAR(grid.at(layers::kMax, rg::Index(x, y)), 3.1, 0.06);
        ++checked;
      } else if (c.x() > 8.2 && c.x() < 9.8) {
        EXPECT_NEAR(z, 1.05, 0.06) << "the overhang lower than the clearance is the surface at " << c.transpose();
        ++checked;
      } else if (c.x() < 3.8 || (c.x() > 6.2 && c.x() < 7.8) || c.x() > 10.2) {
        EXPECT_NEAR(z, 0.05, 0.06) << c.transpose();
      }
    }
  }
  EXPECT_GT(checked, 20);
}

}  // namespace

TEST(Octree, BridgeKeepsTheGroundUnderItAndALowOverhangDoesNot) {
  const rt::PointCloud c = bridge_scene();
  const std::string p = temp_path("bridge.bt");
  ASSERT_TRUE(rt::write_octree(p, c, 0.1));
  rt::OctreeGroundParams params;
  params.clearance_height_m = 2.0;
  params.cell_size_m = 0.5;
  auto grid = rt::read_octree_ground(p, params);
  ASSERT_TRUE(grid) << grid.error().message;
  expect_bridge_ground(*grid);
  auto direct = rt::octree_ground_from_cloud(c, 0.1, params);
  ASSERT_TRUE(direct) << direct.error().message;
  expect_bridge_ground(*direct);
}

// ---- PCL preprocessing ----------------------------------------------------------------------------
#include "ridgeline/terrain/CloudFilter.hpp"

TEST(CloudFilter, CropVoxelOutliersAndGround) {
  // Flat ground at z = 0 on 20 x 20 m (0.25 m spacing), a 4 m "tree" block at (10, 10), one
  // outlier 30 m up.
  rt::PointCloud c;
  c.offset_m = Eigen::Vector3d(1000, 0, 0);
  for (int j = 0; j < 80; ++j) {
    for (int i = 0; i < 80; ++i) {
      c.points.emplace_back(0.25F * i, 0.25F * j, 0.0F);
    }
  }
  for (int k = 0; k < 200; ++k) {
    c.points.emplace_back(9.5F + 0.005F * k, 10.0F + 0.002F * k, 1.0F + 0.015F * k);
  }
  c.points.emplace_back(5.0F, 5.0F, 30.0F);
  rt::CloudFilterParams p;
  p.crop = true;
  p.crop_min_m = Eigen::Vector3d(1000, 0, -1e9);
  p.crop_max_m = Eigen::Vector3d(1010, 20, 1e9);  // the western half
  auto cropped = rt::filter_cloud(c, p);
  ASSERT_TRUE(cropped) << cropped.error().message;
  for (std::size_t i = 0; i < cropped->cloud.size(); ++i) {
    EXPECT_LE(cropped->cloud.position(i).x(), 1010.0 + 1e-6);
  }
  EXPECT_LT(cropped->stats.after_crop, c.size());
  p = {};
  p.voxel_size_m = 1.0;
  auto voxels = rt::filter_cloud(c, p);
  ASSERT_TRUE(voxels);
  EXPECT_LT(voxels->cloud.size(), c.size() / 10);
  p = {};
  p.outlier_neighbours = 8;
  p.outlier_stddev = 2.0;
  auto sor = rt::filter_cloud(c, p);
  ASSERT_TRUE(sor);
  for (const auto& q : sor->cloud.points) {
    EXPECT_LT(q.z(), 29.0F) << "the outlier is removed";
  }
  p = {};
  p.extract_ground = true;
  auto ground = rt::filter_cloud(c, p);
  ASSERT_TRUE(ground) << ground.error().message;
  std::size_t high = 0;
  for (const auto& q : ground->cloud.points) {
    high += q.z() > 0.5F ? 1 : 0;
  }
  EXPECT_EQ(high, 0U) << "the tree and the outlier are not ground";
  EXPECT_GT(ground->cloud.size(), 80U * 80U * 9 / 10) << "the ground stays";
  p = {};
  p.crop = true;
  p.crop_min_m = Eigen::Vector3d(5, 5, 5);
  p.crop_max_m = Eigen::Vector3d(1, 1, 1);
  expect_error(rt::filter_cloud(c, p), ErrorCode::kInvalidArgument, {"crop"});
}
