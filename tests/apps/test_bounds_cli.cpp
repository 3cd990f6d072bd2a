// Issue 12: bad values, endless inputs and huge numbers end with the documented exit code and a
// clear message, never an internal error, a wrapped-around number or unbounded memory.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

#include "../common/RunCommand.hpp"

namespace fs = std::filesystem;

namespace {

using ridgeline::test::run;
using ridgeline::test::run_shell;

class BoundsCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ridgeline_bounds_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(path(name), std::ios::binary) << text;
    return path(name);
  }
  // A small fusion scene on the shipped strips map, plus `extra` YAML lines.
  std::string scene(const std::string& name, const std::string& extra) const {
    return write(name, "map: " + std::string(RIDGELINE_SOURCE_DIR) +
                           "/data/maps/strips.yaml\nstart: [3.0, 12.0]\ngoal: [33.0, 12.0]\nmode: fusion\n" + extra);
  }
  std::string plan_args() const {
    return "plan --map " + std::string(RIDGELINE_SOURCE_DIR) + "/data/maps/open_terrain.yaml --start 2,2 ";
  }

  fs::path dir_;
};

TEST_F(BoundsCli, HugeTimeoutsMeanNoLimitNotAnInstantTimeout) {
  const std::string s = scene("s.yaml", "");
  const std::string suite =
      write("suite.yaml", "name: t\ncases:\n  - scene: s.yaml\n    expect: {wall_time_max_s: 1e10}\n");
  auto r = run("check '" + suite + "' --jobs 1");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find("timed out"), std::string::npos) << r.output;
  r = run("check '" + suite + "' --jobs 1 --timeout 1e300");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  r = run(plan_args() + "--goal 10,10 --max-time 1e300");
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

TEST_F(BoundsCli, BadSearchSettingsAreUsageOrBadInputNotInternalErrors) {
  for (const char* option : {"--goal-tolerance nan", "--max-time nan", "--cost-weight inf", "--max-time -1"}) {
    const auto r = run(plan_args() + "--goal 10,10 " + option);
    EXPECT_EQ(r.exit_code, 2) << option << "\n" << r.output;
  }
  const auto r = run("simulate '" + scene("w.yaml", "planner: {cost_weight: -1}\n") + "' --out '" + path("o") + "'");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("cost_weight"), std::string::npos) << r.output;
}

TEST_F(BoundsCli, AFarAwayGoalIsRefusedWithoutAWrappedCell) {
  const auto r = run(plan_args() + "--goal 1e300,48");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(r.output.find("2147483"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("1e300,48"), std::string::npos) << r.output;
}

TEST_F(BoundsCli, DataWithNoExtentIsBadInput) {
  const std::string asc = write("nodata.asc",
                                "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\nNODATA_value -9999\n"
                                "-9999 -9999\n-9999 -9999\n");
  auto r = run("grid --input '" + asc + "' --cell 0.5 --out '" + path("g") + "'");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  const std::string xyz = write("far.xyz", "0 0 0\n1e300 1e300 0\n1 0 0\n");
  r = run("grid --input '" + xyz + "' --cell 1 --out '" + path("g2") + "'");
  EXPECT_EQ(r.exit_code, 3) << r.output;
}

TEST_F(BoundsCli, NonFiniteOrEmptyOptionsAreRefused) {
  EXPECT_EQ(run("terrain-gen --size nan --out '" + path("t.xyz") + "'").exit_code, 2);
  EXPECT_EQ(run("terrain-gen --size 20 --density inf --out '" + path("t.xyz") + "'").exit_code, 2);
  EXPECT_EQ(run("grid --input " + std::string(RIDGELINE_SOURCE_DIR) + "/data/maps/hill.asc --out ''").exit_code, 2);
  EXPECT_EQ(run("simulate '" + scene("s.yaml", "") + "' --out ''").exit_code, 2);
  const std::string suite = write("suite.yaml", "name: t\ncases:\n  - scene: s.yaml\n");
  EXPECT_EQ(run("check '" + suite + "' --timeout nan").exit_code, 2);
}

TEST_F(BoundsCli, MessagesPrintCompactNumbers) {
  const auto r = run("grid --input " + std::string(RIDGELINE_SOURCE_DIR) + "/data/maps/hill.asc --cell 1e-300 --out '" +
                     path("g") + "'");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_EQ(r.output.find("0.000000"), std::string::npos) << r.output;
  EXPECT_LT(r.output.size(), 1000U) << r.output;
}

TEST_F(BoundsCli, YamlWithRepeatedKeysOrASecondDocumentIsRefused) {
  auto r = run("simulate '" + scene("dup.yaml", "mode: apf\n") + "' --out '" + path("o") + "'");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("twice"), std::string::npos) << r.output;
  r = run("simulate '" + scene("two.yaml", "---\nmode: apf\n") + "' --out '" + path("o") + "'");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("second YAML document"), std::string::npos) << r.output;
}

// yaml-cpp 0.7's LoadAll never gets past a stray top-level `,` and fills the memory with empty
// documents (found by fuzz_scene); the scene reader must stop at once with the line.
TEST_F(BoundsCli, AStrayCommaIsAnErrorNotAHang) {
  for (const std::string text : {",", "# a comment\n\n,\n", ", 8.0]\ngoal: [28.0, 8.0]\n"}) {
    const auto r = run("simulate '" + write("comma.yaml", text) + "' --out '" + path("o") + "'");
    EXPECT_EQ(r.exit_code, 3) << text << "\n" << r.output;
    EXPECT_NE(r.output.find("comma.yaml:"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("`,`"), std::string::npos) << r.output;
  }
}

TEST_F(BoundsCli, SimulationStepsLongerThanTenSecondsAreRefused) {
  const auto r = run("simulate '" + scene("dt.yaml", "dt_s: 1e300\n") + "' --out '" + path("o") + "'");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("dt_s"), std::string::npos) << r.output;
}

TEST_F(BoundsCli, VehicleFilesRefuseUnknownKeys) {
  const std::string hill = std::string(RIDGELINE_SOURCE_DIR) + "/data/maps/hill.asc";
  auto r = run("grid --input " + hill + " --out '" + path("g") + "' --vehicle '" +
               write("v.yaml", "footprint_radius_mm: 1.0\n") + "'");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("footprint_radius_mm"), std::string::npos) << r.output;
  r = run("grid --input " + hill + " --out '" + path("g") + "' --vehicle " + RIDGELINE_SOURCE_DIR +
          "/data/maps/strips.yaml");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  r = run("grid --input " + hill + " --out '" + path("g") + "' --vehicle " + RIDGELINE_SOURCE_DIR +
          "/data/terrain/vehicle.yaml");
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

TEST_F(BoundsCli, EndlessSettingsFilesAreReadWithABound) {
  // /dev/zero is only read; without the bound the scene reader grows to gigabytes, and the address
  // space limit turns that into a failure that is not exit code 3.
  for (const std::string& command : {std::string("simulate /dev/zero --out '") + path("o") + "'",
                                     std::string("grid --input ") + RIDGELINE_SOURCE_DIR +
                                         "/data/maps/hill.asc --out '" + path("g") + "' --vehicle /dev/zero",
                                     std::string("plan --map /dev/zero --start 2,2 --goal 10,10")}) {
    const auto r = ridgeline::test::run_limited(command, std::size_t{2} << 30);
    EXPECT_EQ(r.exit_code, 3) << command << "\n" << r.output;
  }
}

// Moving AI maps and scenarios were read with std::getline: /dev/zero (no line break) grew without
// bound. Lines are now bounded, and so is the whole input (--max-file-mb), which a FIFO of empty
// lines reaches.
TEST_F(BoundsCli, EndlessMovingAiInputsAreReadWithABound) {
  const std::string data = std::string(RIDGELINE_SOURCE_DIR) + "/tests/data/movingai/";
  fs::create_symlink("/dev/zero", path("zero.map"));
  fs::create_symlink("/dev/zero", path("zero.scen"));
  for (const std::string& command : {"movingai '" + path("zero.map") + "' " + data + "arena.map.scen",
                                     "movingai " + data + "arena.map '" + path("zero.scen") + "'",
                                     "plan --map '" + path("zero.map") + "' --start 2,2 --goal 10,10"}) {
    const auto r = ridgeline::test::run_limited(command, std::size_t{2} << 30);
    EXPECT_EQ(r.exit_code, 3) << command << "\n" << r.output;
    EXPECT_NE(r.output.find("line 1: longer than 4096 characters"), std::string::npos) << r.output;
  }
  ASSERT_EQ(::mkfifo(path("blank.scen").c_str(), 0600), 0);
  // The writer has no descriptor of ours and ends with the reader (or after 60 s if it never opens).
  const auto r = run_shell("timeout 60 sh -c '{ echo version 1; exec yes \"\"; } > \"" + path("blank.scen") +
                           "\"' </dev/null >/dev/null 2>&1 & timeout 60 " + std::string(RIDGELINE_EXE) + " movingai " +
                           data + "arena.map '" + path("blank.scen") + "' --max-file-mb 1 2>&1");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("--max-file-mb"), std::string::npos) << r.output;
}

TEST_F(BoundsCli, HugeRadiiAreRefusedOrClippedToTheGrid) {
  // Both loops once grew with the radius squared (hours for 1e9 m); `timeout` ends a hang. The
  // hole-filling window is bounded in cells like the roughness and step windows.
  const std::string asc = write("hole.asc",
                                "ncols 3\nnrows 3\nxllcorner 0\nyllcorner 0\ncellsize 1\nNODATA_value -9999\n"
                                "0 0 0\n0 -9999 0\n0 0 0\n");
  const std::string vehicle = write("v.yaml", "traversability: {hole_fill_radius_m: 1e9}\n");
  auto r = run_shell("timeout 60 " + std::string(RIDGELINE_EXE) + " grid --input '" + asc + "' --out '" + path("g") +
                     "' --vehicle '" + vehicle + "' 2>&1");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("hole_fill_radius_m of 1e+09 m spans"), std::string::npos) << r.output;
  r = run_shell("timeout 60 " + std::string(RIDGELINE_EXE) + " grid --input '" + asc + "' --out '" + path("g") +
                "' --vehicle '" + write("v2.yaml", "traversability: {hole_fill_radius_m: 100}\n") + "' 2>&1");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  r = run_shell("timeout 60 " + std::string(RIDGELINE_EXE) + " simulate '" +
                scene("c.yaml", "planner: {plan_clearance_extra_m: 1e9}\n") + "' --out '" + path("o") + "' 2>&1");
  EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 4) << r.output;
}

// Hole filling and the feature windows poll the interrupt between rows: a SIGINT three seconds
// into a minute of plane fits (1000 x 1000 cells, a 120-cell roughness window) ends the command
// with exit 130 at once and leaves no output. They once ran to the end first.
TEST_F(BoundsCli, SigintStopsTheFeatureWindowsAtOnce) {
  std::string asc = "ncols 1000\nnrows 1000\nxllcorner 0\nyllcorner 0\ncellsize 1\nNODATA_value -9999\n";
  for (int y = 0; y < 1000; ++y) {
    for (int x = 0; x < 1000; ++x) {
      asc += std::to_string((x * 7 + y * 3) % 11) + (x + 1 < 1000 ? " " : "\n");
    }
  }
  const std::string input = write("big.asc", asc);
  const std::string vehicle = write("v.yaml", "traversability: {roughness_radius_m: 120}\n");
  const auto start = std::chrono::steady_clock::now();
  const auto r =
      run_shell("timeout 120 timeout --preserve-status -s INT 3 " + std::string(RIDGELINE_EXE) + " grid --input '" +
                input + "' --out '" + path("g") + "' --vehicle '" + vehicle + "' --no-png 2>&1");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(r.exit_code, 130) << r.output;
  EXPECT_LT(seconds, 20.0) << r.output;
  EXPECT_FALSE(fs::exists(path("g"))) << r.output;
}

TEST_F(BoundsCli, ObjectDensitiesHaveALimit) {
  const std::string s = write("trees.yaml",
                              "terrain:\n  generator: {size_m: 40, trees_per_ha: 1e9}\n  cell_m: 1.0\n"
                              "start: [5, 5]\ngoal: [30, 30]\n");
  auto r = ridgeline::test::run_limited("simulate '" + s + "' --out '" + path("o") + "'", std::size_t{2} << 30);
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("trees_per_ha"), std::string::npos) << r.output;
  r = ridgeline::test::run_limited("terrain-gen --size 40 --trees 1e9 --out '" + path("t.xyz") + "'",
                                   std::size_t{2} << 30);
  EXPECT_EQ(r.exit_code, 2) << r.output;
}

TEST_F(BoundsCli, MovingObstacleCountHasALimit) {
  std::string obstacles = "moving_obstacles:\n";
  for (int i = 0; i < 1001; ++i) {
    obstacles += "  - {model: reciprocal, from: [10, 2], to: [10, 4], speed_mps: 0.1, radius_m: 0.1}\n";
  }
  const std::string many = scene("many.yaml", "max_time_s: 0.5\n" + obstacles);
  auto r = run("simulate '" + many + "' --out '" + path("o") + "'");
  EXPECT_EQ(r.exit_code, 3) << r.output.substr(0, 2000);
  EXPECT_NE(r.output.find("moving_obstacles"), std::string::npos) << r.output.substr(0, 2000);
  EXPECT_NE(r.output.find("(raise it with --max-obstacles)"), std::string::npos) << r.output.substr(0, 2000);
  r = run("simulate '" + many + "' --max-obstacles 1001 --out '" + path("o") + "' --quiet");
  EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 4) << r.output.substr(0, 2000);
  // Few obstacles over many steps log as many states: 100 x 10^6 steps would be 5 GB.
  obstacles = "moving_obstacles:\n";
  for (int i = 0; i < 100; ++i) {
    obstacles += "  - {model: reciprocal, from: [10, 2], to: [10, 4], speed_mps: 0.1, radius_m: 0.1}\n";
  }
  r = run("simulate '" + scene("long.yaml", "max_time_s: 100000\ndt_s: 0.1\n" + obstacles) + "' --out '" + path("o2") +
          "'");
  EXPECT_EQ(r.exit_code, 3) << r.output.substr(0, 2000);
  EXPECT_NE(r.output.find("(raise it with --max-obstacle-states)"), std::string::npos) << r.output.substr(0, 2000);
  EXPECT_FALSE(fs::exists(path("o2")));
}

TEST_F(BoundsCli, YamlSizeLimitHasAnOption) {
  const std::string padding = "# " + std::string(1 << 20, 'x') + "\n";
  const std::string big = scene("big.yaml", padding);
  auto r = run("simulate '" + big + "' --max-yaml-mb 1 --out '" + path("o") + "'");
  EXPECT_EQ(r.exit_code, 3) << r.output.substr(0, 2000);
  EXPECT_NE(r.output.find("(raise it with --max-yaml-mb)"), std::string::npos) << r.output.substr(0, 2000);
  r = run("simulate '" + big + "' --max-yaml-mb 2 --quiet --out '" + path("o") + "'");
  EXPECT_EQ(r.exit_code, 0) << r.output.substr(0, 2000);
  const std::string vehicle = write("v.yaml", padding + "footprint_radius_m: 0.5\n");
  r = run("grid --input " + std::string(RIDGELINE_SOURCE_DIR) + "/data/maps/hill.asc --out '" + path("g") +
          "' --vehicle '" + vehicle + "' --max-yaml-mb 1");
  EXPECT_EQ(r.exit_code, 3) << r.output.substr(0, 2000);
  EXPECT_NE(r.output.find("(raise it with --max-yaml-mb)"), std::string::npos) << r.output.substr(0, 2000);
  const std::string suite = write("suite.yaml", padding + "name: t\ncases:\n  - scene: s.yaml\n");
  scene("s.yaml", "");
  r = run("check '" + suite + "' --max-yaml-mb 1");
  EXPECT_EQ(r.exit_code, 3) << r.output.substr(0, 2000);
  EXPECT_NE(r.output.find("(raise it with --max-yaml-mb)"), std::string::npos) << r.output.substr(0, 2000);
}

TEST_F(BoundsCli, NonUtf8NamesAndPathsWork) {
  const std::string s = scene("n\xff.yaml", "name: \"bad \\xFF name\"\n");
  const std::string out = path("out\xfe");
  const auto r = run("simulate '" + s + "' --out '" + out + "'");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(fs::path(out) / "run.json")) << r.output;
}

TEST_F(BoundsCli, TrajectoriesWithNonFinitePositionsAreBadInput) {
  const std::string out = path("run");
  ASSERT_EQ(run("simulate '" + scene("s.yaml", "") + "' --out '" + out + "'").exit_code, 0);
  std::ifstream in(out + "/trajectory.csv");
  std::string header;
  std::string first;
  std::getline(in, header);
  std::getline(in, first);
  in.close();
  const auto comma = first.find(',');
  const auto second = first.find(',', comma + 1);
  std::ofstream(out + "/trajectory.csv") << header << "\n"
                                         << first.substr(0, comma + 1) << "nan" << first.substr(second) << "\n";
  const auto r = run("render '" + out + "' --out '" + path("frames") + "' --camera top --width 64 --height 64");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("finite"), std::string::npos) << r.output;
}

}  // namespace

// --help shows the words an option takes and its default, not CLI11's enum mapping, and a wrong
// word is a usage error that lists them.
TEST_F(BoundsCli, ChoicesAreWordsInHelpAndErrors) {
  auto r = run("plan --help");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("--algorithm astar|exp-weighted|improved-exp-weighted|improved-heuristic=astar"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("->0"), std::string::npos) << r.output;
  r = run(plan_args() + "--goal 10,10 --algorithm foo");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("must be one of astar|"), std::string::npos) << r.output;
  r = run(plan_args() + "--goal 10,10 --algorithm IMPROVED-HEURISTIC");
  EXPECT_EQ(r.exit_code, 0) << r.output;
}
