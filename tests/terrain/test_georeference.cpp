// CRSs from input to output: GDAL rasters reprojected from degrees and feet to metres, resampled
// without holes, CRSs written into GeoTIFF and .prj, clouds reprojected; checked against GDAL's
// own command-line tools and the real SRTM DEM of Luxembourg.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "../common/TestFiles.hpp"
#include "ridgeline/terrain/EsriAscii.hpp"
#include "ridgeline/terrain/Georeference.hpp"
#include "ridgeline/terrain/TerrainIo.hpp"
#include "ridgeline/terrain/TerrainPipeline.hpp"

namespace rt = ridgeline::terrain;
namespace rg = ridgeline::grid;
using ridgeline::test::temp_path;

namespace {

const std::string kLuxembourg = std::string(RIDGELINE_SOURCE_DIR) + "/tests/data/real/luxembourg_elev_epsg4326.tif";

// The standard output of a shell command (GDAL's tools as the independent oracle).
std::string run(const std::string& command) {
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  std::string out;
  char buf[4096];
  while (pipe && std::fgets(buf, sizeof buf, pipe.get()) != nullptr) {
    out += buf;
  }
  return out;
}

std::string trim(std::string s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) {
    s.erase(s.begin());
  }
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) {
    s.pop_back();
  }
  return s;
}

rg::Crs epsg(int code) {
  auto crs = rt::crs_from_epsg(code);
  EXPECT_TRUE(crs) << code;
  return crs ? *crs : rg::Crs{};
}

// The bounding box of the known cells of a raster [m].
Eigen::Vector4d known_extent(const rg::Raster& r) {
  Eigen::Vector4d e(INFINITY, INFINITY, -INFINITY, -INFINITY);
  for (std::size_t i = 0; i < r.values.size(); ++i) {
    if (!std::isnan(r.values[i])) {
      const rg::Position c = r.geometry.center(r.geometry.cell_of_linear(i));
      e = Eigen::Vector4d(std::min(e[0], c.x()), std::min(e[1], c.y()), std::max(e[2], c.x()), std::max(e[3], c.y()));
    }
  }
  return e;
}

}  // namespace

TEST(Georeference, CrsFromUserInputAndEpsg) {
  auto utm = rt::crs_from_user_input("EPSG:32632");
  ASSERT_TRUE(utm) << utm.error().message;
  EXPECT_EQ(utm->epsg, 32632);
  EXPECT_TRUE(utm->metric());
  EXPECT_FALSE(utm->geographic);
  auto wgs = rt::crs_from_epsg(4326);
  ASSERT_TRUE(wgs);
  EXPECT_TRUE(wgs->geographic);
  EXPECT_FALSE(wgs->metric());
  auto feet = rt::crs_from_epsg(2992);  // NAD83 / Oregon GIC Lambert (ft)
  ASSERT_TRUE(feet);
  EXPECT_NEAR(feet->linear_unit_m, 0.3048, 1e-6);
  EXPECT_FALSE(feet->metric());
  EXPECT_FALSE(rt::crs_from_user_input("EPSG:999999"));
  EXPECT_FALSE(rt::crs_from_user_input("not a crs"));
  EXPECT_EQ(rt::utm_crs_for(6.13, 49.8).epsg, 32632);
  EXPECT_EQ(rt::utm_crs_for(-123.07, 44.05).epsg, 32610);
  EXPECT_EQ(rt::utm_crs_for(151.2, -33.9).epsg, 32756);
}

TEST(Georeference, LonLatAgreesWithGdaltransform) {
  const std::vector<Eigen::Vector2d> xy = {{500000.0, 5500000.0}, {291234.5, 5523456.7}};
  auto ll = rt::to_lon_lat(epsg(32632), xy);
  ASSERT_TRUE(ll) << ll.error().message;
  for (std::size_t i = 0; i < xy.size(); ++i) {
    char cmd[256];
    std::snprintf(cmd, sizeof cmd, "echo %.3f %.3f | gdaltransform -s_srs EPSG:32632 -t_srs EPSG:4326 -output_xy",
                  xy[i].x(), xy[i].y());
    double lon = NAN;
    double lat = NAN;
    ASSERT_EQ(std::sscanf(run(cmd).c_str(), "%lf %lf", &lon, &lat), 2);
    EXPECT_NEAR((*ll)[i].x(), lon, 1e-7);
    EXPECT_NEAR((*ll)[i].y(), lat, 1e-7);
  }
  EXPECT_FALSE(rt::to_lon_lat(rg::Crs{}, xy));  // no CRS, no longitude
}

TEST(Georeference, LuxembourgDemBecomesAUtmGridOfAbout56By83Km) {
  std::vector<std::string> notes;
  auto r = rt::load_raster(kLuxembourg, {}, &notes);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->geometry.crs.epsg, 32632);
  EXPECT_TRUE(r->geometry.crs.metric());
  ASSERT_FALSE(notes.empty());
  EXPECT_NE(notes[0].find("reprojected"), std::string::npos) << notes[0];
  EXPECT_NE(notes[0].find("EPSG:4326"), std::string::npos) << notes[0];
  // The valid data (Luxembourg itself; nodata outside) spans about 56 km x 83 km.
  const Eigen::Vector4d e = known_extent(*r);
  EXPECT_NEAR((e[2] - e[0]) / 1000.0, 56.0, 4.0);
  EXPECT_NEAR((e[3] - e[1]) / 1000.0, 83.0, 4.0);
  // Elevations stay those of the file (141-547 m), not degrees or anything rescaled.
  float lo = INFINITY;
  float hi = -INFINITY;
  for (float v : r->values) {
    lo = std::isnan(v) ? lo : std::min(lo, v);
    hi = std::isnan(v) ? hi : std::max(hi, v);
  }
  EXPECT_NEAR(lo, 141.0, 15.0);
  EXPECT_NEAR(hi, 547.0, 15.0);
}

TEST(Georeference, ResamplingARasterLeavesNoUnknownCellInsideItsData) {
  // A fully valid 30 m raster in UTM, resampled to 10 m: every cell centre inside it gets a value.
  rg::Raster r;
  r.geometry.resolution_m = 30.0;
  r.geometry.width = 40;
  r.geometry.height = 30;
  r.geometry.origin_m = rg::Position(500010.0, 5500020.0);
  r.geometry.crs = epsg(32632);
  for (int y = 0; y < r.geometry.height; ++y) {
    for (int x = 0; x < r.geometry.width; ++x) {
      r.values.push_back(static_cast<float>(200.0 + 2.0 * x + 3.0 * y));
    }
  }
  const std::string path = temp_path("dem.tif");
  ASSERT_TRUE(rt::write_geotiff(path, r));
  for (rt::Resample kernel : {rt::Resample::kBilinear, rt::Resample::kCubic, rt::Resample::kNearest}) {
    rt::RasterLoadOptions o;
    o.cell_size_m = 10.0;
    o.resample = kernel;
    auto out = rt::load_raster(path, o);
    ASSERT_TRUE(out) << out.error().message;
    EXPECT_DOUBLE_EQ(out->geometry.resolution_m, 10.0);
    EXPECT_EQ(out->geometry.crs.epsg, 32632);
    std::size_t inside = 0;
    for (std::size_t i = 0; i < out->values.size(); ++i) {
      const rg::Position c = out->geometry.center(out->geometry.cell_of_linear(i));
      const rg::Position q = (c - r.geometry.origin_m) / 30.0;
      if (q.x() > 0.0 && q.y() > 0.0 && q.x() < 40.0 && q.y() < 30.0) {
        ++inside;
        ASSERT_FALSE(std::isnan(out->values[i])) << rt::to_string(kernel) << " cell " << i;
        if (kernel == rt::Resample::kBilinear && q.x() > 1.0 && q.y() > 1.0 && q.x() < 39.0 && q.y() < 29.0) {
          // Bilinear reproduces a plane exactly inside.
          EXPECT_NEAR(out->values[i], 200.0 + 2.0 * (q.x() - 0.5) + 3.0 * (q.y() - 0.5), 1e-3);
        }
      }
    }
    EXPECT_EQ(inside, 120u * 90u);
  }
}

TEST(Georeference, GeotiffAndPrjCarryTheCrsForGdalsrsinfo) {
  rg::Raster r;
  r.geometry.resolution_m = 10.0;
  r.geometry.width = 4;
  r.geometry.height = 3;
  r.geometry.origin_m = rg::Position(500000.0, 5500000.0);
  r.geometry.crs = epsg(32632);
  r.values.assign(12, 1.0F);
  const std::string tif = temp_path("layer.tif");
  const std::string asc = temp_path("layer.asc");
  ASSERT_TRUE(rt::write_geotiff(tif, r));
  ASSERT_TRUE(rt::write_esri_ascii(asc, r));
  EXPECT_EQ(trim(run("gdalsrsinfo -o epsg " + tif + " 2>&1")), "EPSG:32632");
  EXPECT_EQ(trim(run("gdalsrsinfo -o epsg " + asc + " 2>&1")), "EPSG:32632");
  auto back = rt::read_raster(asc);
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(back->geometry.crs.epsg, 32632);
  auto back_tif = rt::read_raster(tif);
  ASSERT_TRUE(back_tif);
  EXPECT_EQ(back_tif->geometry.crs.epsg, 32632);
  // Written again without a CRS, the stale .prj goes.
  r.geometry.crs = {};
  ASSERT_TRUE(rt::write_esri_ascii(asc, r));
  EXPECT_FALSE(rt::read_raster(asc)->geometry.crs.known());
}

TEST(Georeference, RasterInFeetIsReprojectedToMetres) {
  // EPSG:2992 (Oregon Lambert, international feet), 100 ft cells.
  rg::Raster r;
  r.geometry.resolution_m = 100.0;
  r.geometry.width = 20;
  r.geometry.height = 20;
  r.geometry.origin_m = rg::Position(1250000.0, 850000.0);
  r.geometry.crs = epsg(2992);
  r.values.assign(400, 500.0F);
  const std::string path = temp_path("feet.tif");
  ASSERT_TRUE(rt::write_geotiff(path, r));
  std::vector<std::string> notes;
  auto out = rt::load_raster(path, {}, &notes);
  ASSERT_TRUE(out) << out.error().message;
  EXPECT_EQ(out->geometry.crs.epsg, 32610);  // Oregon lies in UTM zone 10
  // 2000 ft = 609.6 m across, give or take a cell of the reprojection.
  const Eigen::Vector4d e = known_extent(*out);
  EXPECT_NEAR(e[2] - e[0] + out->geometry.resolution_m, 609.6, 2.0 * out->geometry.resolution_m);
  EXPECT_NEAR(out->geometry.resolution_m, 30.48, 3.0);
}

TEST(Georeference, CloudsInDegreesBecomeUtmAndAgreeWithTheirUtmTwin) {
  // The same points in EPSG:4326 and in UTM 32N grid alike.
  const auto utm = epsg(32632);
  std::vector<Eigen::Vector3d> points;
  for (int j = 0; j < 40; ++j) {
    for (int i = 0; i < 40; ++i) {
      points.emplace_back(300001.25 + 2.5 * i, 5500001.25 + 2.5 * j, 100.0 + 0.1 * i);  // off cell edges
    }
  }
  rt::PointCloud metric;
  for (const auto& p : points) {
    metric.add_map_point(p);
  }
  metric.crs = utm;
  std::vector<Eigen::Vector3d> degrees = points;
  ASSERT_TRUE(rt::transform_points(utm, epsg(4326), degrees));
  // Stored as a LAS reader stores degrees: relative to an offset near the data (floats of whole
  // degrees would round to decimetres).
  rt::PointCloud geographic;
  geographic.offset_m = degrees.front();
  for (const auto& p : degrees) {
    geographic.points.push_back((p - geographic.offset_m).cast<float>());
  }
  geographic.crs = epsg(4326);
  std::vector<std::string> notes;
  ASSERT_TRUE(rt::georeference_cloud(geographic, {}, {}, &notes));
  EXPECT_EQ(geographic.crs.epsg, 32632);
  ASSERT_EQ(notes.size(), 1u);
  for (std::size_t i = 0; i < points.size(); ++i) {
    ASSERT_LT((geographic.position(i) - points[i]).norm(), 0.01) << i;
  }
  rt::PipelineParams p;
  p.cell_size_m = 5.0;
  auto a = rt::build_terrain_map(metric, p);
  auto b = rt::build_terrain_map(geographic, p);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->grid.geometry(), b->grid.geometry());
  EXPECT_EQ(b->grid.geometry().crs.epsg, 32632);
  // A cloud without a CRS cannot be reprojected to a target.
  rt::PointCloud local = metric;
  local.crs = {};
  EXPECT_FALSE(rt::georeference_cloud(local, {}, utm, nullptr));
}
