// The terrain commands end to end (`ridgeline terrain-gen`, `ridgeline grid`) and the CLI helpers
// that read terrain for `ridgeline plan` and vehicle files.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "cli/Cli.hpp"
#include "cli/MapInput.hpp"
#include "cli/VehicleConfig.hpp"
#include "ridgeline/pipeline/SceneRunner.hpp"
#include "ridgeline/raster/Image.hpp"
#include "ridgeline/terrain/EsriAscii.hpp"
#include "ridgeline/terrain/TerrainIo.hpp"

namespace rc = ridgeline::cli;
namespace rt = ridgeline::terrain;
namespace rg = ridgeline::grid;

namespace {

std::string temp(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return ::testing::TempDir() + "ridgeline_cli_" + info->name() + "_" + name;
}

int run(const std::string& args, std::string* stderr_text = nullptr) {
  const std::string err = temp("stderr.txt");
  const std::string cmd = std::string(RIDGELINE_EXE) + " " + args + " > /dev/null 2> '" + err + "'";
  const int status = std::system(cmd.c_str());
  if (stderr_text != nullptr) {
    std::ifstream in(err);
    *stderr_text = std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

bool exists(const std::string& path) { return std::ifstream(path).good(); }

}  // namespace

TEST(TerrainCli, GenerateThenGridWritesLayersFiguresAndSummary) {
  const std::string cloud = temp("m.las");
  const std::string out = temp("grid");
  ASSERT_EQ(run("terrain-gen --seed 3 --size 40 --density 4 --out " + cloud), 0);
  std::string err;
  ASSERT_EQ(run("grid --input " + cloud + " --cell 0.5 --out " + out, &err), 0) << err;
  EXPECT_NE(err.find("rasterize"), std::string::npos) << "progress goes to stderr";
  for (const char* name : {"elevation", "slope", "roughness", "step", "gully", "cost"}) {
    EXPECT_TRUE(exists(out + "/" + name + ".tif")) << name;
    EXPECT_TRUE(exists(out + "/" + name + ".png")) << name;
  }
  std::ifstream in(out + "/summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["input_kind"], "point cloud");
  EXPECT_DOUBLE_EQ(j["geometry"]["resolution_m"].get<double>(), 0.5);
  const auto cells = j["cells"];
  EXPECT_EQ(cells["known"].get<std::size_t>() + cells["unknown"].get<std::size_t>(), cells["total"].get<std::size_t>());
  EXPECT_TRUE(j["timings"].contains("read_s") && j["timings"].contains("features_s") &&
              j["timings"].contains("cost_s"));
  // The peak memory after each stage, in stage order: a peak never shrinks.
  double peak = 0.0;
  for (const char* stage : {"read", "grid", "fill", "features", "cost", "write"}) {
    ASSERT_TRUE(j["peak_rss_mib"].contains(stage)) << stage;
    EXPECT_GE(j["peak_rss_mib"][stage].get<double>(), peak) << stage;
    peak = j["peak_rss_mib"][stage].get<double>();
  }
  EXPECT_GT(peak, 1.0);
  // The cost raster: lethal -1, costs in [0, 1], nodata for unknown; and plan can read the directory.
  auto cost = rt::read_geotiff(out + "/cost.tif");
  ASSERT_TRUE(cost) << cost.error().message;
  std::size_t lethal = 0;
  for (float c : cost->values) {
    if (!std::isnan(c)) {
      EXPECT_TRUE(c == -1.0F || (c >= 0.0F && c <= 1.0F)) << c;
      lethal += c == -1.0F ? 1 : 0;
    }
  }
  EXPECT_EQ(lethal, cells["lethal"].get<std::size_t>());
  const rc::MapInput input = rc::load_map_input(out);
  EXPECT_EQ(input.cost.geometry, cost->geometry);
  EXPECT_TRUE(input.layers.has("elevation"));  // all that `plan` uses of a grid directory
  std::size_t lethal_in = 0;
  for (float c : input.cost.cost) {
    lethal_in += std::isinf(c) ? 1 : 0;
  }
  EXPECT_EQ(lethal_in, lethal);
}

TEST(TerrainCli, AscFormatAndATerrainFileAsPlanMap) {
  const std::string dem = temp("dem.asc");
  ASSERT_EQ(run("terrain-gen --seed 5 --size 30 --cell 1 --out " + dem), 0);
  const std::string out = temp("grid");
  ASSERT_EQ(run("grid --input " + dem + " --out " + out + " --format asc --no-png --quiet"), 0);
  EXPECT_TRUE(exists(out + "/cost.asc"));
  EXPECT_FALSE(exists(out + "/cost.png"));
  auto elevation = rt::read_esri_ascii(out + "/elevation.asc");
  ASSERT_TRUE(elevation) << elevation.error().message;
  EXPECT_EQ(elevation->geometry.width, 30);
  const rc::MapInput input = rc::load_map_input(dem);
  EXPECT_EQ(input.cost.geometry, elevation->geometry);
  EXPECT_TRUE(input.layers.has("slope"));
  EXPECT_TRUE(input.layers.has("obstacle_distance"));
}

TEST(TerrainCli, AGivenExtentFixesTheGeometry) {
  const std::string cloud = temp("m.xyz");
  ASSERT_EQ(run("terrain-gen --seed 3 --size 30 --density 2 --out " + cloud), 0);
  const std::string out = temp("grid");
  ASSERT_EQ(run("grid --input " + cloud + " --cell 0.5 --extent 10,5,20,25 --format asc --no-png --quiet --out " + out),
            0);
  auto z = rt::read_esri_ascii(out + "/elevation.asc");
  ASSERT_TRUE(z) << z.error().message;
  EXPECT_EQ(z->geometry.width, 20);
  EXPECT_EQ(z->geometry.height, 40);
  EXPECT_DOUBLE_EQ(z->geometry.origin_m.x(), 10.0);
  EXPECT_DOUBLE_EQ(z->geometry.origin_m.y(), 5.0);
}

TEST(TerrainCli, BadInputsGiveExitCodesAndMessages) {
  const std::string bad = temp("bad.xyz");
  std::ofstream(bad) << "1 2\n";
  std::string err;
  EXPECT_EQ(run("grid --input " + bad + " --cell 1 --out " + temp("o"), &err), rc::kExitBadInput);
  EXPECT_NE(err.find("bad.xyz"), std::string::npos) << err;
  EXPECT_NE(err.find("line 1"), std::string::npos) << err;
  const std::string cloud = temp("c.xyz");
  std::ofstream(cloud) << "0 0 0\n1 1 1\n";
  EXPECT_EQ(run("grid --input " + cloud + " --out " + temp("o2"), &err), rc::kExitUsage) << err;  // no --cell
  EXPECT_NE(err.find("cell"), std::string::npos) << err;
  EXPECT_EQ(run("grid --input " + cloud + " --cell 0.000001 --max-cells 1000 --out " + temp("o3"), &err),
            rc::kExitBadInput);
  EXPECT_NE(err.find("limit"), std::string::npos) << err;
  EXPECT_EQ(run("terrain-gen --out " + temp("x.doc")), rc::kExitUsage);
}

// PCD and PLY keep float32 coordinates: a cloud reaching past 8192 m is written with a warning
// that says by how much they round and that LAS keeps them exact; LAS and small clouds get none.
TEST(TerrainCli, AFloat32CloudFarFromTheOriginIsWrittenWithAWarning) {
  std::string err;
  ASSERT_EQ(run("terrain-gen --size 8500 --density 0.01 --out " + temp("far.pcd"), &err), 0) << err;
  EXPECT_NE(err.find("float32"), std::string::npos) << err;
  EXPECT_NE(err.find(".las"), std::string::npos) << err;
  ASSERT_EQ(run("terrain-gen --size 8500 --density 0.01 --out " + temp("far.las"), &err), 0) << err;
  EXPECT_EQ(err.find("warning"), std::string::npos) << err;
  ASSERT_EQ(run("terrain-gen --size 500 --density 0.01 --out " + temp("near.ply"), &err), 0) << err;
  EXPECT_EQ(err.find("warning"), std::string::npos) << err;
}

TEST(VehicleConfig, ReadsKnownKeysAndRejectsTypos) {
  const std::string good = temp("v.yaml");
  std::ofstream(good) << "name: rover\nlength_m: 2.0\nfootprint_radius_m: 1.3\nsafety_margin_m: 0.7\n"
                         "traversability:\n  max_slope_deg: 25\n  max_drop_m: 0.8\n  unknown_policy: lethal\n";
  const rt::TraversabilityParams p = rc::load_vehicle_config(good);
  EXPECT_DOUBLE_EQ(p.footprint_radius_m, 1.3);
  EXPECT_DOUBLE_EQ(p.safety_margin_m, 0.7);
  EXPECT_DOUBLE_EQ(p.max_slope_deg, 25.0);
  EXPECT_DOUBLE_EQ(p.max_drop_m, 0.8);
  EXPECT_EQ(p.unknown_policy, rt::UnknownPolicy::kLethal);
  const std::string typo = temp("typo.yaml");
  std::ofstream(typo) << "traversability:\n  max_slop_deg: 25\n";
  try {
    rc::load_vehicle_config(typo);
    FAIL() << "a typo must be an error";
  } catch (const rc::CliError& e) {
    EXPECT_NE(std::string(e.what()).find("max_slop_deg"), std::string::npos) << e.what();
  }
  const std::string inconsistent = temp("bad.yaml");
  std::ofstream(inconsistent) << "traversability:\n  safe_slope_deg: 40\n";
  EXPECT_THROW(rc::load_vehicle_config(inconsistent), rc::CliError);
}

TEST(TerrainCli, OctreeRouteKeepsTheGroundUnderABridge) {
  // Ground at z = 0 over 12 x 4 m and a bridge deck 3 m up over x in [4, 6).
  const std::string cloud = temp("bridge.xyz");
  {
    std::ofstream out(cloud);
    for (double y = 0.05; y < 4.0; y += 0.1) {
      for (double x = 0.05; x < 12.0; x += 0.1) {
        out << x << " " << y << " 0.05\n";
        if (x >= 4.0 && x < 6.0) {
          out << x << " " << y << " 3.05\n";
        }
      }
    }
  }
  const std::string plain = temp("plain");
  const std::string octree = temp("octree");
  ASSERT_EQ(run("grid --input " + cloud + " --cell 0.5 --format asc --no-png --quiet --out " + plain), 0);
  ASSERT_EQ(run("grid --input " + cloud + " --cell 0.5 --octree 0.1 --format asc --no-png --quiet --out " + octree), 0);
  auto zp = rt::read_esri_ascii(plain + "/elevation.asc");
  auto zo = rt::read_esri_ascii(octree + "/elevation.asc");
  ASSERT_TRUE(zp && zo);
  const rg::Index under = zo->geometry.cell_at(rg::Position(5.0, 2.0));
  EXPECT_NEAR(zo->values[zo->geometry.linear(under)], 0.05, 0.06);
  // Plain binning also takes the lowest band as the ground (the deck is clutter above the
  // clearance), so both agree here; the OcTree route matters for overhangs the cloud samples only.
  const rg::Index under_p = zp->geometry.cell_at(rg::Position(5.0, 2.0));
  EXPECT_NEAR(zp->values[zp->geometry.linear(under_p)], 0.05, 0.06);
}

// A grid directory describes one run: `grid --format asc` over an earlier .tif grid removes the
// .tif layers and figures it does not rewrite (the user's files stay), and `plan --map DIR`
// reads only the files summary.json lists, even when an old cost.tif is put back.
TEST(TerrainCli, ARegridLeavesNoStaleLayersAndReadersTakeTheListedFiles) {
  const std::string dem = temp("dem.asc");
  ASSERT_EQ(run("terrain-gen --seed 5 --size 30 --cell 1 --out " + dem), 0);
  const std::string out = temp("grid");
  const std::string fine = temp("fine");
  std::filesystem::remove_all(out);
  ASSERT_EQ(run("grid --input " + dem + " --out " + fine + " --format tif --no-png --quiet --cell 0.5"), 0);
  ASSERT_EQ(run("grid --input " + dem + " --out " + out + " --format tif --quiet --cell 0.5"), 0);
  std::ofstream(out + "/notes.txt") << "mine";
  ASSERT_EQ(run("grid --input " + dem + " --out " + out + " --format asc --no-png --quiet"), 0);
  for (const char* name : {"elevation", "slope", "roughness", "step", "gully", "cost"}) {
    EXPECT_TRUE(exists(out + "/" + name + ".asc")) << name;
    EXPECT_FALSE(exists(out + "/" + name + ".tif")) << name;
    EXPECT_FALSE(exists(out + "/" + name + ".png")) << name;
  }
  EXPECT_TRUE(exists(out + "/notes.txt"));
  std::filesystem::copy_file(fine + "/cost.tif", out + "/cost.tif");  // 59x59, not this run's 30x30
  const rc::MapInput input = rc::load_map_input(out);
  EXPECT_EQ(input.cost.geometry.width, 30);
  EXPECT_TRUE(input.layers.has("elevation"));
  // `plan` needs the elevation alone (route z, figure): the other layers are not read.
  EXPECT_FALSE(input.layers.has("slope"));
  const auto ground = ridgeline::pipeline::load_grid_directory(out);
  ASSERT_TRUE(ground) << ground.error().message;
  for (const char* name : {"elevation", "slope", "roughness", "step", "gully"}) {
    EXPECT_TRUE(ground->layers.has(name)) << name;
  }
  EXPECT_EQ(ground->layers.layer("elevation"), input.layers.layer("elevation"));
  // Without a list (a directory from an older ridgeline), what is there counts, .tif first.
  std::filesystem::remove(out + "/summary.json");
  EXPECT_GT(rc::load_map_input(out).cost.geometry.width, 30);
}

namespace {

nlohmann::json read_summary(const std::string& dir) {
  std::ifstream in(dir + "/summary.json");
  return nlohmann::json::parse(in);
}

}  // namespace

TEST(TerrainCli, GridLasClassesAndSpacingInTheSummary) {
  // warsaw_small.las (PDAL test data): classes 0, 2, 3, 4, 5; a WKT record without WKT.
  const std::string las = std::string(RIDGELINE_SOURCE_DIR) + "/tests/data/real/warsaw_small.las";
  std::ifstream raw(las, std::ios::binary);
  std::string head(227, '\0');
  raw.read(head.data(), 227);
  std::uint32_t header_count = 0;
  std::memcpy(&header_count, head.data() + 107, 4);
  const std::string out = temp("ground");
  std::string err;
  ASSERT_EQ(run("grid --input " + las + " --cell 2 --classes 2 --no-png --quiet --out " + out, &err), 0) << err;
  EXPECT_NE(err.find("warning: "), std::string::npos) << "the unknown CRS is reported";
  const nlohmann::json j = read_summary(out);
  std::size_t total = 0;
  for (const auto& [cls, n] : j["classes"]["counts"].items()) {
    total += n.get<std::size_t>();
  }
  EXPECT_EQ(total, header_count);
  EXPECT_EQ(j["classes"]["kept"], nlohmann::json::array({2}));
  EXPECT_EQ(j["input_samples"].get<std::size_t>(), j["classes"]["counts"]["2"].get<std::size_t>());
  EXPECT_EQ(j["classes"]["dropped"]["class"].get<std::size_t>(), total - j["input_samples"].get<std::size_t>());
  EXPECT_GT(j["point_spacing_m"].get<double>(), 0.0);
  ASSERT_TRUE(j["warnings"].is_array());
  EXPECT_NE(j["warnings"].dump().find("2112"), std::string::npos) << j["warnings"].dump();
  EXPECT_EQ(run("grid --input " + las + " --cell 2 --classes 2,x --out " + temp("bad")), 2);
  EXPECT_EQ(run("grid --input " + las + " --cell 2 --classes 300 --out " + temp("bad")), 2);
}

TEST(TerrainCli, GridYUpObjWithUpY) {
  // A 40 x 30 m patch with 2 m hills, written y-up as Blender exports OBJ: (east, up, -north).
  const std::string obj = temp("patch.obj");
  {
    std::ofstream f(obj);
    for (int j = 0; j <= 30; ++j) {
      for (int i = 0; i <= 40; ++i) {
        f << "v " << i << " " << 1.0 + std::sin(i / 5.0) * std::cos(j / 6.0) << " " << -j << "\n";
      }
    }
    for (int j = 0; j < 30; ++j) {
      for (int i = 0; i < 40; ++i) {
        const int a = j * 41 + i + 1;
        f << "f " << a << " " << a + 1 << " " << a + 42 << "\nf " << a << " " << a + 42 << " " << a + 41 << "\n";
      }
    }
  }
  const std::string right = temp("right");
  std::string err;
  ASSERT_EQ(run("grid --input " + obj + " --cell 1 --up y --no-png --quiet --out " + right, &err), 0) << err;
  EXPECT_EQ(err.find("warning"), std::string::npos) << err;
  const nlohmann::json j = read_summary(right);
  EXPECT_NEAR(j["geometry"]["width"].get<int>(), 40, 1);
  EXPECT_NEAR(j["geometry"]["height"].get<int>(), 30, 1);
  EXPECT_TRUE(j["warnings"].empty()) << j["warnings"].dump();
  const std::string guessed = temp("guessed");
  ASSERT_EQ(run("grid --input " + obj + " --cell 1 --no-png --quiet --out " + guessed, &err), 0) << err;
  EXPECT_NE(err.find("--up y"), std::string::npos) << err;
  const nlohmann::json g = read_summary(guessed);
  EXPECT_LE(g["geometry"]["height"].get<int>(), 3);  // the strip: the hills' height taken as north
  EXPECT_NE(g["warnings"].dump().find("--up y"), std::string::npos) << g["warnings"].dump();
}

// --turn-cost up a ramp steeper than the climb limit: the same length in two switchback legs
// instead of a zigzag that turns at every cell.
TEST(TerrainCli, PlanTurnCostClimbsARampInSwitchbacks) {
  const std::string dem = temp("ramp.asc");
  {
    std::ofstream out(dem);
    out << "ncols 40\nnrows 50\nxllcorner 0\nyllcorner 0\ncellsize 1\nNODATA_value -9999\n";
    for (int row = 0; row < 50; ++row) {
      for (int col = 0; col < 40; ++col) {
        out << std::tan(18.0 * 3.14159265358979323846 / 180.0) * (49 - row + 0.5) << (col + 1 < 40 ? " " : "\n");
      }
    }
  }
  auto plan_json = [&](const std::string& turn) {
    const std::string json = temp("turn" + turn + ".json");
    EXPECT_EQ(run("plan --map " + dem + " --start 20.5,3.5 --goal 20.5,45.5 --max-climb-deg 14 --turn-cost " + turn +
                  " --json " + json),
              0);
    std::ifstream in(json);
    return nlohmann::json::parse(in);
  };
  const auto zigzag = plan_json("0");
  const auto switchback = plan_json("1");
  EXPECT_EQ(switchback["turn_cost_m_per_rad"], 1.0);
  EXPECT_NEAR(switchback["stats"]["length_m"].get<double>(), zigzag["stats"]["length_m"].get<double>(), 1e-9);
  EXPECT_GT(zigzag["stats"]["inflection_points"].get<int>(), 20);
  EXPECT_LE(switchback["stats"]["inflection_points"].get<int>(), 3);
  for (const auto& j : {zigzag, switchback}) {
    EXPECT_TRUE(j["route"]["within_limits"].get<bool>());
    EXPECT_LE(j["route"]["max_climb_deg"].get<double>(), 14.0);
  }
  std::string err;
  EXPECT_EQ(run("plan --map " + dem + " --start 20.5,3.5 --goal 20.5,45.5 --turn-cost -1", &err), rc::kExitUsage);
  EXPECT_NE(err.find("--turn-cost"), std::string::npos) << err;
}

TEST(TerrainCli, PlanDirectionAwareKeepsToTheLimitsAndReportsTheRoute) {
  const std::string dem = temp("dem.asc");
  ASSERT_EQ(run("terrain-gen --seed 5 --size 60 --cell 1 --out " + dem), 0);
  const std::string grid = temp("grid");
  ASSERT_EQ(run("grid --input " + dem + " --out " + grid + " --format asc --no-png --quiet"), 0);
  auto read_json = [](const std::string& path) {
    std::ifstream in(path);
    return nlohmann::json::parse(in);
  };
  const std::string plain = temp("plain.json");
  ASSERT_EQ(run("plan --map " + grid + " --start 2,2 --goal 55,55 --json " + plain), 0);
  const auto p = read_json(plain);
  EXPECT_FALSE(p.contains("objective"));  // isotropic: the route is measured, not priced by direction
  ASSERT_TRUE(p.contains("route"));
  EXPECT_GT(p["route"]["max_climb_deg"].get<double>(), 10.0);  // so the limit below has work to do

  const std::string aware = temp("aware.json");
  ASSERT_EQ(run("plan --map " + grid +
                " --start 2,2 --goal 55,55 --max-climb-deg 10 --max-descent-deg 12 "
                "--max-roll-deg 15 --connectivity 16 --objective time --prune --json " +
                aware),
            0);
  const auto a = read_json(aware);
  EXPECT_EQ(a["objective"], "time");
  EXPECT_EQ(a["connectivity"], 16);
  EXPECT_EQ(a["vehicle_limits"]["max_climb_deg"], 10.0);
  for (const auto& r : {a["route"], a["pruned"]["route"]}) {
    EXPECT_TRUE(r["within_limits"].get<bool>());
    EXPECT_LE(r["max_climb_deg"].get<double>(), 10.0);
    EXPECT_LE(r["max_descent_deg"].get<double>(), 12.0);
    EXPECT_LE(r["max_roll_deg"].get<double>(), 15.0);
    EXPECT_GT(r["time_s"].get<double>(), 0.0);
    EXPECT_GT(r["energy_j"].get<double>(), 0.0);
  }
  // The cost is the time in seconds times penalties of at least 1.
  EXPECT_GE(a["stats"]["cost"].get<double>(), a["route"]["time_s"].get<double>() - 1e-9);

  // --image on terrain: the map (60 cells at 8 px) and below it the pitch (red) and roll (blue)
  // profile strip.
  const std::string figure = temp("aware.png");
  ASSERT_EQ(
      run("plan --map " + grid + " --start 2,2 --goal 55,55 --max-climb-deg 10 --connectivity 16 --image " + figure),
      0);
  const auto image = ridgeline::raster::read_image(figure);
  ASSERT_TRUE(image) << image.error().message;
  EXPECT_EQ(image->height, 480 + 180);
  int pitch_ink = 0;
  int roll_ink = 0;
  for (int y = 480; y < image->height; ++y) {
    for (int x = 0; x < image->width; ++x) {
      const std::uint8_t* px = image->at(x, y);
      pitch_ink += px[0] == 200 && px[1] == 40 && px[2] == 40 ? 1 : 0;
      roll_ink += px[0] == 40 && px[1] == 80 && px[2] == 200 ? 1 : 0;
    }
  }
  EXPECT_GT(pitch_ink, 100);
  EXPECT_GT(roll_ink, 100);

  // Limits need elevation; objectives and 16 neighbours work on any map.
  const std::string map = temp("flat.map");
  std::ofstream(map) << "type octile\nheight 3\nwidth 5\nmap\n.....\n.....\n.....\n";
  std::string err;
  EXPECT_EQ(run("plan --map " + map + " --cells --start 0,0 --goal 4,2 --max-roll-deg 10", &err), rc::kExitUsage);
  EXPECT_NE(err.find("elevation"), std::string::npos) << err;
  EXPECT_EQ(run("plan --map " + map + " --cells --start 0,0 --goal 4,2 --objective energy --connectivity 16"), 0);
  EXPECT_EQ(run("plan --map " + map + " --cells --start 0,0 --goal 4,2 --objective speed", &err), rc::kExitUsage);
  EXPECT_NE(err.find("distance|energy|time"), std::string::npos) << err;
  EXPECT_EQ(run("plan --map " + map + " --cells --start 0,0 --goal 4,2 --connectivity 12"), rc::kExitUsage);
}
