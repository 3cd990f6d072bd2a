// Features on analytic terrains, and slope against gdaldem.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "../common/TestFiles.hpp"
#include "ridgeline/terrain/Features.hpp"
#include "ridgeline/terrain/SyntheticTerrain.hpp"
#include "ridgeline/terrain/TerrainIo.hpp"

namespace rt = ridgeline::terrain;
namespace rg = ridgeline::grid;
using ridgeline::test::temp_path;

namespace {

constexpr double kDegToRad = 0.017453292519943295;

rg::GridGeometry square(double cell, int n) {
  rg::GridGeometry g;
  g.resolution_m = cell;
  g.width = n;
  g.height = n;
  return g;
}

template <class F>
std::vector<float> sample(const rg::GridGeometry& g, F f) {
  std::vector<float> z(g.cell_count());
  for (std::size_t i = 0; i < z.size(); ++i) {
    const rg::Position c = g.center(g.cell_of_linear(i));
    z[i] = static_cast<float>(f(c.x(), c.y()));
  }
  return z;
}

}  // namespace

TEST(Slope, InclinedPlaneReadsItsAngleEverywhereIncludingEdges) {
  for (double angle : {0.0, 5.0, 20.0, 45.0, 70.0}) {
    const double t = std::tan(angle * kDegToRad);
    // Gradient of magnitude t pointing in the direction 30 degrees from +x.
    const double gx = t * std::cos(30.0 * kDegToRad);
    const double gy = t * std::sin(30.0 * kDegToRad);
    const rg::GridGeometry g = square(0.5, 16);
    const auto slope = rg::compute_slope_deg(g, sample(g, [&](double x, double y) { return 100.0 + gx * x + gy * y; }));
    for (std::size_t i = 0; i < slope.size(); ++i) {
      EXPECT_NEAR(slope[i], angle, 2e-3) << "angle " << angle << " cell " << i;
    }
  }
}

// The one gradient everybody reads (slope layer, planner, simulation, figures, report): a plane's
// own gradient at every cell, at the edges and beside holes too; the layer and the per-cell slope
// agree to the bit; the hillshade lights a plane by its facing.
TEST(Slope, OneGradientForTheLayerTheCellsAndTheHillshade) {
  const rg::GridGeometry g = square(2.0, 20);
  const double a = 0.3;
  const double b = -0.2;
  auto z = sample(g, [&](double x, double y) { return 50.0 + a * x + b * y; });
  for (const rg::Index& hole : {rg::Index(5, 5), rg::Index(6, 5), rg::Index(0, 10), rg::Index(19, 19)}) {
    z[g.linear(hole)] = NAN;
  }
  const auto layer = rg::compute_slope_deg(g, z);
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const std::size_t i = g.linear(rg::Index(x, y));
      const Eigen::Vector2d gradient = rg::horn_gradient(g, z, x, y);
      if (std::isnan(z[i])) {
        EXPECT_TRUE(std::isnan(gradient.x()) && std::isnan(layer[i]));
        continue;
      }
      EXPECT_NEAR(gradient.x(), a, 1e-5) << x << "," << y;
      EXPECT_NEAR(gradient.y(), b, 1e-5) << x << "," << y;
      EXPECT_EQ(static_cast<float>(rg::slope_deg_at(g, z, x, y)), layer[i]) << x << "," << y;
    }
  }
  // The sun is in the north-west, 45 degrees up: flat ground gets cos 45; a 45-degree face towards
  // it is lit fully, one facing away gets none.
  const rg::GridGeometry s = square(1.0, 5);
  const double c = 1.0 / std::sqrt(2.0);  // a unit gradient towards the north-west: 45 degrees
  EXPECT_NEAR(rg::hillshade_at(s, sample(s, [](double, double) { return 3.0; }), 2, 2), std::cos(45.0 * kDegToRad),
              1e-6);
  EXPECT_NEAR(rg::hillshade_at(s, sample(s, [&](double x, double y) { return c * x - c * y; }), 2, 2), 1.0, 1e-6);
  EXPECT_NEAR(rg::hillshade_at(s, sample(s, [&](double x, double y) { return -c * x + c * y; }), 2, 2), 0.0, 1e-6);
  EXPECT_TRUE(std::isnan(rg::hillshade(g, z)[g.linear(rg::Index(5, 5))]));
}

TEST(Slope, UnknownCellsStayUnknownAndDoNotPoisonNeighbours) {
  const rg::GridGeometry g = square(1.0, 8);
  auto z = sample(g, [](double x, double) { return 0.5 * x; });
  z[g.linear(rg::Index(4, 4))] = NAN;
  const auto slope = rg::compute_slope_deg(g, z);
  EXPECT_TRUE(std::isnan(slope[g.linear(rg::Index(4, 4))]));
  EXPECT_NEAR(slope[g.linear(rg::Index(3, 4))], std::atan(0.5) / kDegToRad, 1e-3);
}

TEST(Slope, MatchesGdaldemOnTheInterior) {
  if (std::system("command -v gdaldem > /dev/null 2>&1") != 0) {
    GTEST_SKIP() << "gdaldem (gdal-bin) is not installed";
  }
  rt::SyntheticTerrainParams params;
  params.seed = 42;
  params.size_m = 60.0;
  params.relief_m = 25.0;
  params.feature_wavelength_m = 30.0;
  const rg::Raster dem = rt::SyntheticTerrain(params).raster(0.5);
  const std::string in = temp_path("dem.tif");
  const std::string out = temp_path("slope.tif");
  ASSERT_TRUE(rt::write_geotiff(in, dem));
  const std::string cmd = "gdaldem slope -q '" + in + "' '" + out + "'";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  auto reference = rt::read_geotiff(out);
  ASSERT_TRUE(reference) << reference.error().message;
  ASSERT_EQ(reference->geometry, dem.geometry);
  const auto slope = rg::compute_slope_deg(dem.geometry, dem.values);
  const auto& g = dem.geometry;
  double max_diff = 0.0;
  double max_slope = 0.0;
  for (int y = 1; y + 1 < g.height; ++y) {
    for (int x = 1; x + 1 < g.width; ++x) {
      const std::size_t i = g.linear(rg::Index(x, y));
      ASSERT_FALSE(std::isnan(reference->values[i]));
      max_diff = std::max(max_diff, std::abs(static_cast<double>(slope[i]) - reference->values[i]));
      max_slope = std::max(max_slope, static_cast<double>(slope[i]));
    }
  }
  EXPECT_LT(max_diff, 0.01);
  EXPECT_GT(max_slope, 20.0) << "the test terrain should be steep somewhere";
}

TEST(Roughness, ZeroOnAPlaneAndTheAmplitudeOnACheckerboard) {
  const rg::GridGeometry g = square(0.25, 20);
  const auto plane =
      *rt::compute_roughness(g, sample(g, [](double x, double y) { return 3.0 + 0.4 * x - 0.7 * y; }), 0.6);
  for (float r : plane) {
    EXPECT_NEAR(r, 0.0, 1e-4);
  }
  // +-h on a checkerboard: the residual of the best plane is h (on the interior, where the window
  // is symmetric).
  const double h = 0.05;
  auto z = sample(g, [](double x, double) { return 0.3 * x; });
  for (std::size_t i = 0; i < z.size(); ++i) {
    const rg::Index c = g.cell_of_linear(i);
    z[i] += static_cast<float>(((c.x() + c.y()) % 2 == 0 ? h : -h));
  }
  const auto rough = *rt::compute_roughness(g, z, 0.6);
  for (int y = 4; y < 16; ++y) {
    for (int x = 4; x < 16; ++x) {
      EXPECT_NEAR(rough[g.linear(rg::Index(x, y))], h, 0.01);
    }
  }
}

TEST(Step, RiseBelowTheLedgeAndDropAboveIt) {
  const rg::GridGeometry g = square(0.25, 40);  // 10 m; the ledge at x = 5 m
  const auto z = sample(g, [](double x, double) { return x < 5.0 ? 0.0 : 0.4; });
  const rt::StepLayers s = *rt::compute_step(g, z, 0.5);
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const std::size_t i = g.linear(rg::Index(x, y));
      const double cx = g.center(rg::Index(x, y)).x();
      const double to_ledge = std::abs(cx - 5.0) + 0.125;  // centre to the nearest centre across [m]
      if (cx < 5.0) {
        EXPECT_FLOAT_EQ(s.drop[i], 0.0F);
        EXPECT_NEAR(s.rise[i], to_ledge <= 0.5 ? 0.4 : 0.0, 1e-6) << cx;
        EXPECT_NEAR(s.step[i], to_ledge <= 0.5 ? 0.4 : 0.0, 1e-6);
      } else {
        EXPECT_FLOAT_EQ(s.rise[i], 0.0F);
        EXPECT_NEAR(s.drop[i], to_ledge <= 0.5 ? 0.4 : 0.0, 1e-6) << cx;
        EXPECT_NEAR(s.step[i], to_ledge <= 0.5 ? -0.4 : 0.0, 1e-6);
      }
    }
  }
}

TEST(Step, ASlopeIsNotAStepButALedgeOnASlopeIs) {
  const rg::GridGeometry g = square(0.5, 30);
  const double t = std::tan(25.0 * kDegToRad);
  const auto plane = *rt::compute_step(g, sample(g, [&](double x, double y) { return t * x + 0.2 * y; }), 1.0);
  for (float v : plane.step) {
    EXPECT_NEAR(v, 0.0, 1e-4);
  }
  // A 0.3 m ledge across a 25 degree slope: the cells next to it see exactly 0.3 m.
  const auto ledge =
      *rt::compute_step(g, sample(g, [&](double x, double) { return t * x + (x < 7.0 ? 0.0 : 0.3); }), 0.5);
  const rg::Index below(13, 10);  // centre 6.75 m
  const rg::Index above(14, 10);  // centre 7.25 m
  EXPECT_NEAR(ledge.rise[g.linear(below)], 0.3, 1e-4);
  EXPECT_NEAR(ledge.drop[g.linear(above)], 0.3, 1e-4);
  EXPECT_NEAR(ledge.step[g.linear(rg::Index(5, 10))], 0.0, 1e-4);
}

TEST(Gully, TrenchIsFoundWithItsWidthAndDepth) {
  const rg::GridGeometry g = square(0.25, 48);  // 12 m
  // A 1 m wide, 0.6 m deep trench along y at x in [4, 5), on ground that climbs 5 % along x; and a
  // 4 m wide ditch at x in [7, 11) that is wider than the gully width and so is terrain, not a gully.
  const auto z = sample(g, [](double x, double) {
    const double ground = 0.05 * x;
    if (x >= 4.0 && x < 5.0) {
      return ground - 0.6;
    }
    if (x >= 7.0 && x < 11.0) {
      return ground - 0.6;
    }
    return ground;
  });
  const auto depth = *rt::compute_gully_depth(g, z, 2.0, 0.2);
  for (int y = 0; y < g.height; ++y) {
    int width_cells = 0;
    for (int x = 0; x < g.width; ++x) {
      const double cx = g.center(rg::Index(x, y)).x();
      const float d = depth[g.linear(rg::Index(x, y))];
      if (cx > 4.0 && cx < 5.0) {
        ++width_cells;
        EXPECT_NEAR(d, 0.6, 0.06) << cx;  // banks 0.6 m above, within the 5 % climb
        EXPECT_GE(d, 0.54);
      } else if (cx > 8.1 && cx < 9.9) {
        EXPECT_FLOAT_EQ(d, 0.0F) << "the middle of the wide ditch is not a gully at " << cx;
      } else if (cx < 3.9 || (cx > 5.1 && cx < 6.9)) {
        EXPECT_FLOAT_EQ(d, 0.0F) << cx;
      }
    }
    EXPECT_EQ(width_cells, 4);  // 1 m
  }
}

// The windows poll their progress callback between rows; false stops them with kCancelled, and the
// rows are independent, so the layers do not depend on the number of threads or their order.
TEST(Features, ProgressCanCancelTheWindowsAndDoesNotChangeTheResult) {
  const rg::GridGeometry g = square(0.5, 300);
  const auto z = sample(g, [](double x, double y) { return std::sin(0.3 * x) * std::cos(0.2 * y) + 0.01 * x * y; });
  int calls = 0;
  const rg::ProgressCallback stop_at_once = [&calls](const char* stage, double) {
    EXPECT_STREQ(stage, "features");
    ++calls;
    return false;
  };
  const auto expect_cancelled = [](const auto& result) {
    ASSERT_FALSE(result);
    EXPECT_EQ(result.error().code, ridgeline::ErrorCode::kCancelled);
  };
  expect_cancelled(rt::compute_roughness(g, z, 2.0, stop_at_once));
  expect_cancelled(rt::compute_step(g, z, 2.0, stop_at_once));
  expect_cancelled(rt::compute_gully_depth(g, z, 3.0, 0.1, stop_at_once));
  EXPECT_EQ(calls, 3);
  double last = 0.0;
  const rg::ProgressCallback go_on = [&last](const char*, double f) {
    EXPECT_GE(f, last);
    last = f;
    return true;
  };
  EXPECT_EQ(*rt::compute_roughness(g, z, 2.0, go_on), *rt::compute_roughness(g, z, 2.0));
  EXPECT_GT(last, 0.9);
}
