// Routes and grids out, end to end: `grid --format ros` read back by `plan --map`, and
// `plan --route` on a georeferenced map checked with ogrinfo and gdaltransform.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "../common/RunCommand.hpp"
#include "ridgeline/terrain/Georeference.hpp"
#include "ridgeline/terrain/OccupancyMap.hpp"
#include "ridgeline/terrain/TerrainIo.hpp"

namespace rt = ridgeline::terrain;
namespace rg = ridgeline::grid;
namespace fs = std::filesystem;
using ridgeline::test::run;

namespace {

fs::path temp_dir() { return ridgeline::test::fresh_test_dir("ridgeline_routes_cli_"); }

std::string shell(const std::string& cmd) { return ridgeline::test::shell(cmd).output; }

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

// A 60 x 40 m DEM in UTM 32N (1 m cells) near 9 E, 47 N: a gentle ramp, a 6 m wall across most of
// it (lethal) and a hole of nodata (unknown).
fs::path write_utm_dem(const fs::path& dir) {
  rg::Raster dem;
  dem.geometry.origin_m = rg::Position(500000.0, 5200000.0);
  dem.geometry.resolution_m = 1.0;
  dem.geometry.width = 60;
  dem.geometry.height = 40;
  dem.geometry.crs = *rt::crs_from_epsg(32632);
  dem.values.resize(dem.geometry.cell_count());
  for (int y = 0; y < 40; ++y) {
    for (int x = 0; x < 60; ++x) {
      float z = 300.0F + 0.05F * static_cast<float>(x);
      if (x >= 30 && x < 33 && y < 30) {
        z += 6.0F;
      }
      if (x >= 10 && x < 22 && y >= 25 && y < 37) {
        z = NAN;
      }
      dem.values[dem.geometry.linear(rg::Index(x, y))] = z;
    }
  }
  const fs::path path = dir / "dem.tif";
  EXPECT_TRUE(rt::write_geotiff(path.string(), dem));
  return path;
}

// lon, lat of UTM 32N positions by gdaltransform.
Eigen::Vector2d lon_lat(double x, double y) {
  char cmd[200];
  std::snprintf(cmd, sizeof cmd, "echo %.6f %.6f | gdaltransform -s_srs EPSG:32632 -t_srs EPSG:4326 -output_xy", x, y);
  std::istringstream in(shell(cmd));
  double lon = NAN;
  double lat = NAN;
  in >> lon >> lat;
  return {lon, lat};
}

const char* kStartGoal = " --start 500002.5,5200002.5 --goal 500057.5,5200002.5";

}  // namespace

TEST(RoutesCli, GridRosReadsBackToTheSameCells) {
  const fs::path dir = temp_dir();
  const fs::path dem = write_utm_dem(dir);
  const std::string tif = (dir / "tif").string();
  const std::string ros = (dir / "ros").string();
  const std::string raw = (dir / "raw").string();
  for (const std::string& args :
       {"--out " + tif, "--format ros --out " + ros, "--format ros --ros-mode raw --out " + raw}) {
    const auto r = run("grid --quiet --no-png --input " + dem.string() + " " + args);
    ASSERT_EQ(r.exit_code, 0) << args << "\n" << r.output;
  }
  EXPECT_TRUE(fs::exists(ros + "/cost.pgm") && fs::exists(ros + "/cost.yaml"));
  EXPECT_FALSE(fs::exists(ros + "/cost.tif")) << "ros: the cost grid is the map_server pair only";
  EXPECT_TRUE(fs::exists(ros + "/elevation.tif"));
  const auto reference = rt::read_raster(tif + "/cost.tif");
  ASSERT_TRUE(reference) << reference.error().message;
  const auto trinary = rt::load_map_server(ros + "/cost.yaml");
  const auto costs = rt::load_map_server(raw + "/cost.yaml");
  ASSERT_TRUE(trinary) << trinary.error().message;
  ASSERT_TRUE(costs) << costs.error().message;
  EXPECT_EQ(trinary->geometry, reference->geometry) << "resolution and origin from the grid geometry";
  EXPECT_EQ(costs->geometry, reference->geometry);
  std::size_t lethal = 0;
  std::size_t unknown = 0;
  std::size_t free = 0;
  for (std::size_t i = 0; i < reference->values.size(); ++i) {
    const float c = reference->values[i];  // lethal -1, unknown NaN
    const bool is_lethal = c < 0.0F;
    const bool is_unknown = std::isnan(c);
    lethal += is_lethal ? 1 : 0;
    unknown += is_unknown ? 1 : 0;
    free += !is_lethal && !is_unknown ? 1 : 0;
    for (const rg::CostGrid* g : {&*trinary, &*costs}) {
      EXPECT_EQ(rg::CostGrid::is_lethal(g->cost[i]), is_lethal) << i;
      EXPECT_EQ(rg::CostGrid::is_unknown(g->cost[i]), is_unknown) << i;
    }
    if (!is_lethal && !is_unknown) {
      EXPECT_EQ(trinary->cost[i], 0.0F) << i;
      EXPECT_NEAR(costs->cost[i], c, 0.01) << i;
    }
  }
  ASSERT_GT(lethal, 0U) << "the wall must be lethal for the test to mean anything";
  ASSERT_GT(unknown, 0U);
  ASSERT_GT(free, 0U);

  // plan reads the directory and the YAML alike; the directory takes the CRS from its GeoTIFF layers.
  const fs::path from_dir = dir / "dir.json";
  const fs::path from_yaml = dir / "yaml.json";
  ASSERT_EQ(run("plan --map " + ros + kStartGoal + " --json " + from_dir.string()).exit_code, 0);
  ASSERT_EQ(run("plan --map " + ros + "/cost.yaml" + kStartGoal + " --json " + from_yaml.string()).exit_code, 0);
  const auto a = read_json(from_dir);
  const auto b = read_json(from_yaml);
  ASSERT_EQ(a["path"].size(), b["path"].size());
  for (std::size_t i = 0; i < a["path"].size(); ++i) {
    EXPECT_EQ(a["path"][i]["cell"], b["path"][i]["cell"]) << i;
  }
  EXPECT_EQ(a["grid"]["crs"]["epsg"], 32632);
  EXPECT_FALSE(b["grid"].contains("crs"));
  EXPECT_TRUE(a["path"][0].contains("lon") && a["path"][0].contains("z"));
  EXPECT_FALSE(b["path"][0].contains("lon"));
}

TEST(RoutesCli, PlanRouteGpxGeoJsonOnAUtmMapMatchGdaltransform) {
  const fs::path dir = temp_dir();
  const fs::path dem = write_utm_dem(dir);
  const std::string grid = (dir / "grid").string();
  ASSERT_EQ(run("grid --quiet --no-png --input " + dem.string() + " --out " + grid).exit_code, 0);
  const fs::path json = dir / "plan.json";
  const fs::path gpx = dir / "route.gpx";
  const fs::path geojson = dir / "route.geojson";
  for (const fs::path& route : {gpx, geojson}) {
    const auto r =
        run("plan --prune --map " + grid + kStartGoal + " --json " + json.string() + " --route " + route.string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  const auto plan = read_json(json);
  ASSERT_GE(plan["waypoints"].size(), 3U) << "the wall makes the route turn";
  EXPECT_EQ(plan["waypoints"], plan["pruned"]["waypoints"]);
  const auto elevation = rt::read_raster(grid + "/elevation.tif");
  ASSERT_TRUE(elevation);
  for (const auto& w : plan["waypoints"]) {
    const double x = w["world"][0].get<double>();
    const double y = w["world"][1].get<double>();
    const Eigen::Vector2d ll = lon_lat(x, y);
    EXPECT_NEAR(w["lon"].get<double>(), ll.x(), 1e-8);
    EXPECT_NEAR(w["lat"].get<double>(), ll.y(), 1e-8);
    const rg::Index c(w["cell"][0].get<int>(), w["cell"][1].get<int>());
    EXPECT_NEAR(w["z"].get<double>(), elevation->values[elevation->geometry.linear(c)], 1e-4);
  }
  // The GPX as ogrinfo reads it: the waypoints at the JSON's lon/lat, a route and no track.
  const std::string info = shell("ogrinfo -al " + gpx.string());
  EXPECT_NE(info.find("Layer name: waypoints"), std::string::npos) << info;
  EXPECT_NE(info.find("Layer name: routes"), std::string::npos) << info;
  std::istringstream lines(info);
  std::string line;
  std::size_t k = 0;
  while (std::getline(lines, line)) {
    const auto at = line.find("POINT (");
    if (at == std::string::npos || k >= plan["waypoints"].size()) {
      continue;
    }
    std::istringstream p(line.substr(at + 7));
    double lon = NAN;
    double lat = NAN;
    p >> lon >> lat;
    EXPECT_NEAR(lon, plan["waypoints"][k]["lon"].get<double>(), 1e-9) << line;
    EXPECT_NEAR(lat, plan["waypoints"][k]["lat"].get<double>(), 1e-9) << line;
    ++k;
  }
  EXPECT_EQ(k, plan["waypoints"].size());
  const std::string gj = shell("ogrinfo -al -so " + geojson.string());
  EXPECT_NE(gj.find("Feature Count: " + std::to_string(plan["waypoints"].size() + 1)), std::string::npos) << gj;
}

TEST(RoutesCli, GpxOnAMapWithoutCrsIsBadInputNamingTheFile) {
  const fs::path dir = temp_dir();
  const fs::path dem = write_utm_dem(dir);
  const std::string ros = (dir / "ros").string();
  ASSERT_EQ(run("grid --quiet --no-png --format ros --input " + dem.string() + " --out " + ros).exit_code, 0);
  const fs::path gpx = dir / "route.gpx";
  const auto r = run("plan --map " + ros + "/cost.yaml" + kStartGoal + " --route " + gpx.string());
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find(gpx.string()), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("CRS"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(gpx));
  const fs::path csv = dir / "route.csv";
  EXPECT_EQ(run("plan --map " + ros + "/cost.yaml" + kStartGoal + " --route " + csv.string()).exit_code, 0)
      << "CSV stays in the map frame";
  EXPECT_TRUE(fs::exists(csv));
  EXPECT_EQ(run("plan --map " + ros + "/cost.yaml" + kStartGoal + " --route " + (dir / "r.txt").string()).exit_code, 2);
  const fs::path none = dir / "none.csv";
  const auto no_path =
      run("plan --map " + ros + "/cost.yaml --start 400000,0 --goal 500057.5,5200002.5 --route " + none.string());
  EXPECT_EQ(no_path.exit_code, 4) << no_path.output;
  EXPECT_NE(no_path.output.find("not written"), std::string::npos) << no_path.output;
  EXPECT_FALSE(fs::exists(none));
}
