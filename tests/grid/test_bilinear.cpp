// The grid core's bilinear stencil and central-difference gradient, against planes (which both must
// reproduce exactly) and hand-worked cells.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "ridgeline/grid/Bilinear.hpp"
#include "ridgeline/grid/Slope.hpp"

namespace ridgeline::grid {
namespace {

GridGeometry geometry_of(int w, int h, double res) {
  GridGeometry g;
  g.width = w;
  g.height = h;
  g.resolution_m = res;
  g.origin_m = Position(100.0, -50.0);
  return g;
}

// z = a + b x + c y at the cell centres [m].
std::vector<float> plane(const GridGeometry& g, double a, double b, double c) {
  std::vector<float> z(g.cell_count());
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const Position p = g.center(Index(x, y));
      z[g.linear(Index(x, y))] = static_cast<float>(a + b * (p.x() - 100.0) + c * (p.y() + 50.0));
    }
  }
  return z;
}

TEST(Bilinear, ReproducesAPlaneInsideAndClampsOntoTheEdgeCentres) {
  const GridGeometry g = geometry_of(7, 5, 2.0);
  const std::vector<float> z = plane(g, 10.0, 0.25, -0.5);
  const auto value = [&](std::size_t i) { return static_cast<double>(z[i]); };
  for (const Position& p : {Position(101.0, -49.0), Position(105.3, -44.1), Position(112.9, -41.0)}) {
    const BilinearStencil s = bilinear_stencil_at(g, p);
    EXPECT_NEAR(s.weight[0] + s.weight[1] + s.weight[2] + s.weight[3], 1.0, 1e-15);
    // The plane is stored as floats of about 10 m: one float step there is 1e-6 m, so 1e-5 m is
    // rounding, not interpolation error.
    EXPECT_NEAR(s.apply(value), 10.0 + 0.25 * (p.x() - 100.0) - 0.5 * (p.y() + 50.0), 1e-5) << p.transpose();
  }
  // Beyond the outermost centres (the first is at 101, -49; the last at 113, -41): clamped.
  const BilinearStencil below = bilinear_stencil_at(g, Position(90.0, -80.0));
  EXPECT_EQ(below.cell[0], 0u);
  EXPECT_DOUBLE_EQ(below.weight[0], 1.0);
  const BilinearStencil above = bilinear_stencil_at(g, Position(200.0, 10.0));
  EXPECT_NEAR(above.apply(value), z[g.linear(Index(6, 4))], 1e-6);
}

TEST(Bilinear, HandWorkedWeightsAndAGridOneCellWide) {
  const GridGeometry g = geometry_of(3, 3, 1.0);
  // u = 0.25, v = 1.5: between cells (0, 1), (1, 1), (0, 2), (1, 2).
  const BilinearStencil s = bilinear_stencil(g, 0.25, 1.5);
  EXPECT_EQ(s.cell[0], 3u);
  EXPECT_EQ(s.cell[1], 4u);
  EXPECT_EQ(s.cell[2], 6u);
  EXPECT_EQ(s.cell[3], 7u);
  EXPECT_DOUBLE_EQ(s.weight[0], 0.75 * 0.5);
  EXPECT_DOUBLE_EQ(s.weight[1], 0.25 * 0.5);
  EXPECT_DOUBLE_EQ(s.weight[2], 0.75 * 0.5);
  EXPECT_DOUBLE_EQ(s.weight[3], 0.25 * 0.5);
  // One column: every index stays inside the grid, the missing column gets no weight.
  const GridGeometry column = geometry_of(1, 4, 1.0);
  const BilinearStencil c = bilinear_stencil(column, 3.0, 2.5);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_LT(c.cell[k], column.cell_count());
  }
  EXPECT_DOUBLE_EQ(c.weight[1] + c.weight[3], 0.0);
  EXPECT_DOUBLE_EQ(c.weight[0], 0.5);
}

TEST(CentralGradient, ExactOnAPlaneOneSidedBesideUnknownCellsFlatWhenAlone) {
  const GridGeometry g = geometry_of(6, 4, 0.5);
  std::vector<float> z = plane(g, 3.0, 0.2, -0.1);
  GradientLayers d = central_gradient(g, z);
  for (std::size_t i = 0; i < z.size(); ++i) {  // edges one-sided, inside central: all exact
    EXPECT_NEAR(d.x[i], 0.2, 1e-5) << i;
    EXPECT_NEAR(d.y[i], -0.1, 1e-5) << i;
  }
  // A bump at (2, 1): its row neighbours see (z(3) - z(1)) / 2r, central, not the bump.
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<float> bumpy(g.cell_count(), 0.0F);
  bumpy[g.linear(Index(2, 1))] = 1.0F;
  bumpy[g.linear(Index(4, 1))] = nan;
  d = central_gradient(g, bumpy);
  EXPECT_DOUBLE_EQ(d.x[g.linear(Index(1, 1))], 1.0 / (2 * 0.5));
  EXPECT_DOUBLE_EQ(d.x[g.linear(Index(3, 1))], (0.0 - 1.0) / 0.5);  // one-sided: (4, 1) is unknown
  EXPECT_DOUBLE_EQ(d.x[g.linear(Index(2, 1))], 0.0);
  EXPECT_TRUE(std::isnan(d.x[g.linear(Index(4, 1))]));
  EXPECT_TRUE(std::isnan(d.y[g.linear(Index(4, 1))]));
  // A known cell whose row neighbours are both unknown or off the grid is flat along the row.
  const GridGeometry row = geometry_of(2, 1, 1.0);
  d = central_gradient(row, {5.0F, nan});
  EXPECT_DOUBLE_EQ(d.x[0], 0.0);
  EXPECT_DOUBLE_EQ(d.y[0], 0.0);
}

}  // namespace
}  // namespace ridgeline::grid
