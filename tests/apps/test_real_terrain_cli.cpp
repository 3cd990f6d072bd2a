// Issue 11's acceptance on real files nobody here made (tests/data/real): every file grids in
// metres with its CRS on every output layer (checked with gdalsrsinfo), the Autzen scan in degrees
// and in UTM give the same grid, and a route across the Luxembourg DEM leaves as GPX and GeoJSON
// whose lon/lat lie in Luxembourg.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "../common/RunCommand.hpp"

namespace fs = std::filesystem;
using ridgeline::test::run;

namespace {

const std::string kReal = std::string(RIDGELINE_SOURCE_DIR) + "/tests/data/real/";

fs::path temp_dir() { return ridgeline::test::fresh_test_dir("ridgeline_real_terrain_"); }

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \n\r\t");
  const auto e = s.find_last_not_of(" \n\r\t");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

// gdalsrsinfo's EPSG code of a layer ("EPSG:32610").
std::string epsg_of(const fs::path& layer) {
  return trim(ridgeline::test::shell("gdalsrsinfo -o epsg '" + layer.string() + "'").output);
}

}  // namespace

TEST(RealTerrain, EveryRealFileGridsInMetresWithItsCrsOnEveryLayer) {
  struct Case {
    const char* file;
    const char* extra;
    const char* epsg;     // of the grid
    double min_extent_m;  // the grid's larger side: metres, not degrees or feet
    double max_extent_m;
  };
  const Case cases[] = {
      {"luxembourg_elev_epsg4326.tif", "", "EPSG:32632", 80e3, 95e3},               // degrees -> UTM 32N
      {"autzen-dd.las", "--cell 20", "EPSG:32610", 1e3, 3e3},                       // degrees -> UTM 10N
      {"autzen-utm.las", "--cell 20", "EPSG:26910", 1e3, 3e3},                      // NAD83 / UTM 10N, kept
      {"epsg_4326.las", "--cell 20", "EPSG:32615", 1e3, 5e3},                       // Texas, degrees -> UTM 15N
      {"4_6_crop.las", "--cell 5", "EPSG:32613", 55.0, 80.0},                       // 200 US survey feet -> UTM 13N
      {"warsaw_small.las", "--cell 5 --s-srs EPSG:2180", "EPSG:2180", 20.0, 60.0},  // no readable CRS
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file);
    for (const char* format : {"tif", "asc"}) {
      const fs::path out = temp_dir() / (std::string(c.file) + "." + format);
      const auto r = run("grid --input " + kReal + c.file + " " + c.extra + " --format " + format +
                         " --no-png --quiet --out " + out.string());
      ASSERT_EQ(r.exit_code, 0) << r.output;
      const nlohmann::json s = read_json(out / "summary.json");
      ASSERT_TRUE(s["crs"].is_object()) << s.dump();
      EXPECT_EQ(s["crs"]["name"], c.epsg);
      EXPECT_EQ(s["crs"]["linear_unit_m"], 1.0);
      for (const char* layer : {"elevation", "slope", "cost"}) {
        EXPECT_EQ(epsg_of(out / (std::string(layer) + "." + format)), c.epsg) << layer << "." << format;
      }
      const double extent = std::max(s["geometry"]["width"].get<double>(), s["geometry"]["height"].get<double>()) *
                            s["geometry"]["resolution_m"].get<double>();
      EXPECT_GE(extent, c.min_extent_m);
      EXPECT_LE(extent, c.max_extent_m);
    }
  }
}

TEST(RealTerrain, AutzenInDegreesAndInUtmGiveTheSameGrid) {
  const fs::path dir = temp_dir();
  ASSERT_EQ(run("grid --input " + kReal + "autzen-dd.las --cell 10 --t-srs EPSG:26910 --no-png --quiet --out " +
                (dir / "dd").string())
                .exit_code,
            0);
  ASSERT_EQ(run("grid --input " + kReal + "autzen-utm.las --cell 10 --no-png --quiet --out " + (dir / "utm").string())
                .exit_code,
            0);
  const nlohmann::json dd = read_json(dir / "dd" / "summary.json");
  const nlohmann::json utm = read_json(dir / "utm" / "summary.json");
  EXPECT_EQ(dd["crs"]["name"], "EPSG:26910");
  for (int axis = 0; axis < 2; ++axis) {
    EXPECT_NEAR(dd["geometry"]["origin_m"][axis].get<double>(), utm["geometry"]["origin_m"][axis].get<double>(), 10.0);
  }
  EXPECT_NEAR(dd["geometry"]["width"].get<int>(), utm["geometry"]["width"].get<int>(), 1);
  EXPECT_NEAR(dd["geometry"]["height"].get<int>(), utm["geometry"]["height"].get<int>(), 1);
  EXPECT_NEAR(dd["cells"]["known"].get<double>(), utm["cells"]["known"].get<double>(),
              0.02 * utm["cells"]["known"].get<double>());
}

TEST(RealTerrain, ARouteAcrossLuxembourgLeavesAsGpxAndGeojsonInsideLuxembourg) {
  const fs::path dir = temp_dir();
  const fs::path grid = dir / "lux";
  auto r =
      run("grid --input " + kReal + "luxembourg_elev_epsg4326.tif --cell 200 --no-png --quiet --out " + grid.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json s = read_json(grid / "summary.json");
  // The UTM 32N box around the file's 0.79 deg x 0.75 deg: 57 km x 83 km of data, widened by the
  // ~2.3 deg grid convergence 3 deg west of zone 32's meridian (83 km x sin 2.3 deg = 3.3 km, and
  // 57 km x sin 2.3 deg = 2.3 km): about 60 km x 86 km.
  const double w_km = s["geometry"]["width"].get<double>() * 0.2;
  const double h_km = s["geometry"]["height"].get<double>() * 0.2;
  EXPECT_NEAR(w_km, 60.0, 8.0);
  EXPECT_NEAR(h_km, 86.0, 8.0);
  // SRTM's relief judged at 200 m: a few valley sides at most, not the 99.8 % of vehicle-scale limits.
  EXPECT_LT(s["cells"]["lethal_before_inflation"].get<double>(), 0.001 * s["cells"]["known"].get<double>());
  // From the south (6.05 E, 49.55 N) to the north (6.05 E, 50.05 N) of the country, in UTM 32N.
  const std::string start = "286630,5492781";
  const std::string goal = "288818,5548359";
  for (const char* ext : {"gpx", "geojson"}) {
    const fs::path route = dir / (std::string("route.") + ext);
    r = run("plan --map " + grid.string() + " --start " + start + " --goal " + goal + " --prune --route " +
            route.string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    // ogrinfo's extent of the route layers, in lon/lat.
    const std::string info = ridgeline::test::shell("ogrinfo -al -so '" + route.string() + "'").output;
    std::size_t at = 0;
    int extents = 0;
    while ((at = info.find("Extent: (", at)) != std::string::npos) {
      double x0 = 0;
      double y0 = 0;
      double x1 = 0;
      double y1 = 0;
      ASSERT_EQ(std::sscanf(info.c_str() + at, "Extent: (%lf, %lf) - (%lf, %lf)", &x0, &y0, &x1, &y1), 4) << info;
      // Luxembourg: 5.73-6.53 E, 49.44-50.19 N.
      EXPECT_GE(x0, 5.73) << info;
      EXPECT_LE(x1, 6.53) << info;
      EXPECT_GE(y0, 49.44) << info;
      EXPECT_LE(y1, 50.19) << info;
      ++extents;
      ++at;
    }
    EXPECT_GT(extents, 0) << info;
  }
}

TEST(RealTerrain, SceneTerrainKeysNameTheCrsAndRunJsonCarriesIt) {
  const fs::path dir = temp_dir();
  auto scene = [&](const std::string& name, const std::string& terrain_keys) {
    const fs::path p = dir / name;
    std::ofstream(p) << "terrain:\n  file: " << kReal << "luxembourg_elev_epsg4326.tif\n  cell_m: 100\n"
                     << terrain_keys << "start: [719473, 5520858]\ngoal: [720192, 5520887]\nmax_time_s: 3000\n";
    return p.string();
  };
  // UTM 31N instead of the default 32N, and its name in run.json.
  const auto ok = run("simulate " + scene("ok.yaml", "  t_srs: EPSG:32631\n  resample: cubic\n") + " --out " +
                      (dir / "run").string());
  ASSERT_TRUE(ok.exit_code == 0 || ok.exit_code == 4) << ok.output;
  const nlohmann::json j = read_json(dir / "run" / "run.json");
  EXPECT_EQ(j["crs"]["name"], "EPSG:32631");
  EXPECT_EQ(j["parameters"]["terrain"]["t_srs"], "EPSG:32631");
  EXPECT_EQ(j["parameters"]["terrain"]["resample"], "cubic");
  EXPECT_EQ(epsg_of(dir / "run" / "grid" / "cost.asc"), "EPSG:32631");
  // A grid in degrees, or a CRS nobody knows, is a bad scene naming the key.
  auto bad = run("simulate " + scene("deg.yaml", "  t_srs: EPSG:4326\n") + " --out " + (dir / "bad").string());
  EXPECT_EQ(bad.exit_code, 3) << bad.output;
  EXPECT_NE(bad.output.find("t_srs"), std::string::npos) << bad.output;
  bad = run("simulate " + scene("unknown.yaml", "  s_srs: EPSG:999999\n") + " --out " + (dir / "bad").string());
  EXPECT_EQ(bad.exit_code, 3) << bad.output;
  EXPECT_NE(bad.output.find("s_srs"), std::string::npos) << bad.output;
}
