// The library facade: scene files with terrain and render sections, SceneRunner's run directory
// (staged, cancellable), suites (expansion, overrides, shards, expectations, JUnit) and the
// `run`, `demo` and `check` commands.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "../common/RunCommand.hpp"
#include "ridgeline/pipeline/Scene.hpp"
#include "ridgeline/pipeline/SceneRunner.hpp"
#include "ridgeline/pipeline/Suite.hpp"
#include "ridgeline/pipeline/VehicleModel.hpp"

namespace fs = std::filesystem;
namespace pl = ridgeline::pipeline;

namespace {

const std::string kSource = RIDGELINE_SOURCE_DIR;

class TempDir {
 public:
  TempDir()
      : path_(fs::temp_directory_path() /
              ("ridgeline_pipeline_" + std::to_string(::getpid()) + "_" + std::to_string(counter_++))) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string file(const std::string& name, const std::string& text) const {
    const fs::path p = path_ / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p.string();
  }
  fs::path operator/(const std::string& name) const { return path_ / name; }
  const fs::path& path() const { return path_; }

 private:
  static inline int counter_ = 0;
  fs::path path_;
};

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

int run_cli(const std::string& args, std::string* output = nullptr) {
  const std::string log =
      (fs::temp_directory_path() / ("ridgeline_pipeline_cli_" + std::to_string(::getpid()))).string();
  const int rc = std::system(("'" + std::string(RIDGELINE_EXE) + "' " + args + " > '" + log + "' 2>&1").c_str());
  if (output != nullptr) {
    *output = read_all(log);
  }
  fs::remove(log);
  return WEXITSTATUS(rc);
}

// A small generated scene (24 m square) that runs in well under a second.
const char* kSmallScene = R"(name: small
terrain:
  generator: {seed: 3, size_m: 24, relief_m: 2, wavelength_m: 20, gullies: 0, rocks_per_ha: 0, trees_per_ha: 0}
  cell_m: 0.5
start: [3, 3]
goal: [20, 20]
moving_obstacles:
  - {model: reciprocal, from: [6, 16], to: [16, 6], speed_mps: 0.5, radius_m: 0.4}
render:
  cameras: [top]
  every: 20
  width_px: 160
  height_px: 120
)";

}  // namespace

// The vehicle model a replay draws: the repository's rover by default; a missing or unreadable
// model is an error that names the file (the renderer itself reads no file).
TEST(VehicleModel, TheDefaultIsTheRoverAndABadFileIsNamed) {
  auto rover = pl::load_vehicle_model("");
  ASSERT_TRUE(rover) << rover.error().message;
  ASSERT_NE(*rover, nullptr);
  EXPECT_GT((*rover)->triangles.size(), 100u);
  auto same = pl::load_vehicle_model(kSource + "/data/models/rover.obj");
  ASSERT_TRUE(same) << same.error().message;
  EXPECT_EQ((*same)->triangles.size(), (*rover)->triangles.size());

  auto missing = pl::load_vehicle_model("/nonexistent/rover.obj");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, ridgeline::ErrorCode::kIo);
  EXPECT_NE(missing.error().message.find("/nonexistent/rover.obj"), std::string::npos);

  TempDir dir;
  const std::string junk = dir.file("junk.obj", "this is not a mesh\n");
  auto bad = pl::load_vehicle_model(junk);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("cannot load the vehicle model"), std::string::npos);
  EXPECT_NE(bad.error().message.find(junk), std::string::npos) << bad.error().message;
}

TEST(SceneFormat, ReadsTerrainGeneratorAndRenderSections) {
  TempDir dir;
  const std::string path = dir.file("s/scene.yaml", R"(terrain:
  generator: {seed: 9, size_m: 50, relief_m: 4, wavelength_m: 30, gullies: 2, rocks_per_ha: 5, trees_per_ha: 1,
              points_per_m2: 2, noise_m: 0.01, gaps_per_ha: 0, gully_depth_m: 1, gully_width_m: 2}
  cell_m: 0.25
  import_timeout_s: 45
  traversability: {max_slope_deg: 20, max_rise_m: 0.2, unknown_policy: lethal}
start: [1, 2]
goal: [40, 41]
render:
  cameras: [chase, top, chase]
  every: 3
  width_px: 320
  height_px: 200
  layer: slope
  colormap: cividis
  fxaa: true
  vehicle_model: ../models/car.obj
)");
  auto s = pl::load_scene(path);
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_EQ(s->name, "scene");  // the file's stem
  EXPECT_EQ(s->terrain.kind, pl::TerrainSourceKind::kGenerator);
  EXPECT_EQ(s->terrain.generator.seed, 9U);
  EXPECT_EQ(s->terrain.generator.size_m, 50.0);
  EXPECT_EQ(s->terrain.generator.gullies, 2);
  EXPECT_EQ(s->terrain.cell_m, 0.25);
  EXPECT_EQ(s->terrain.import_timeout_s, 45.0);
  EXPECT_EQ(s->terrain.traversability.max_slope_deg, 20.0);
  EXPECT_EQ(s->terrain.traversability.unknown_policy, ridgeline::terrain::UnknownPolicy::kLethal);
  ASSERT_EQ(s->render.cameras.size(), 2U);  // duplicates dropped
  EXPECT_EQ(s->render.cameras[0], ridgeline::render::CameraMode::kChase);
  EXPECT_EQ(s->render.layer, ridgeline::render::ColorLayer::kSlope);
  EXPECT_TRUE(s->render.fxaa);
  EXPECT_EQ(s->render.vehicle_model, (dir / "models/car.obj").lexically_normal().string());
}

TEST(SceneFormat, TerrainFilesResolveAgainstTheSceneFile) {
  auto s = pl::load_scene(kSource + "/data/scenes/mountain_scan.yaml");
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_EQ(s->terrain.kind, pl::TerrainSourceKind::kFile);
  EXPECT_EQ(s->terrain.path, kSource + "/data/terrain/mountain_80m.las");
  EXPECT_EQ(s->terrain.traversability.max_slope_deg, 30.0);  // from the vehicle file
  // A `map:` that is a terrain file goes through the pipeline too.
  TempDir dir;
  auto t = pl::parse_scene("map: " + kSource + "/data/terrain/mountain_80m.asc\nstart: [1, 1]\ngoal: [5, 5]\n",
                           "inline", dir.path().string());
  ASSERT_TRUE(t) << t.error().message;
  EXPECT_EQ(t->terrain.kind, pl::TerrainSourceKind::kFile);
}

TEST(SceneFormat, ReadsLasClassesAndMeshUpAxis) {
  auto s = pl::parse_scene(
      "terrain: {file: a.las, classes: [2, 9], keep_withheld: true, up: y}\nstart: [0, 0]\n"
      "goal: [1, 1]\n",
      "x.yaml", ".");
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_EQ(s->terrain.classes, (std::vector<int>{2, 9}));
  EXPECT_TRUE(s->terrain.keep_withheld);
  EXPECT_EQ(s->terrain.up_axis, ridgeline::terrain::UpAxis::kY);
  for (const auto& [text, expected] :
       std::vector<std::pair<std::string, std::string>>{{"classes: [2, 256]", "x.yaml:1: `terrain.classes`: 256"},
                                                        {"classes: []", "non-empty list"},
                                                        {"up: w", "`terrain.up`: up axis must be auto, x, y or z"}}) {
    auto bad = pl::parse_scene("terrain: {file: a.las, " + text + "}\nstart: [0, 0]\ngoal: [1, 1]\n", "x.yaml", ".");
    ASSERT_FALSE(bad) << text;
    EXPECT_NE(bad.error().message.find(expected), std::string::npos) << bad.error().message;
  }
}

TEST(SceneFormat, ErrorsNameTheFileKeyAndLine) {
  const std::vector<std::pair<std::string, std::string>> cases{
      {"terrain:\n  generator: {seed: 1}\n  cellsize: 1\nstart: [0, 0]\ngoal: [1, 1]\n",
       "x.yaml:3: unknown key `terrain.cellsize`"},
      {"terrain:\n  generator:\n    seed: 1\n    hills: 3\nstart: [0, 0]\ngoal: [1, 1]\n",
       "x.yaml:4: unknown key `terrain.generator.hills`"},
      {"terrain:\n  file: a.las\n  generator: {seed: 1}\nstart: [0, 0]\ngoal: [1, 1]\n", "exactly one of `file`"},
      {"map: m.yaml\nterrain: {file: a.las}\nstart: [0, 0]\ngoal: [1, 1]\n", "exactly one of `map`"},
      {"terrain: {generator: {size_m: -4}}\nstart: [0, 0]\ngoal: [1, 1]\n", "`terrain.generator.size_m` must be > 0"},
      // Ranges planning checks come back in the scene's keys, not SimulationParams' fields.
      {"map: m.yaml\nstart: [0, 0]\ngoal: [1, 1]\nplanner: {subgoal_radius_m: -1}\n",
       "x.yaml: planner.subgoal_radius_m must be > 0"},
      {"map: m.yaml\nstart: [0, 0]\ngoal: [1, 1]\napf: {n: 0}\n", "x.yaml: apf.n must be > 0"},
      {"map: m.yaml\nstart: [0, 0]\ngoal: [1, 1]\nsafety: {filter_comfort_m: -0.1}\n",
       "x.yaml: safety.filter_comfort_m must be >= 0"},
      {"map: m.yaml\nstart: [0, 0]\ngoal: [1, 1]\nplanner: {cost_weight: -2}\n",
       "x.yaml: planner.cost_weight must be finite and >= 0"},
      {"terrain: {file: a.obj, import_timeout_s: 0}\nstart: [0, 0]\ngoal: [1, 1]\n",
       "x.yaml:1: `terrain.import_timeout_s` must be > 0"},
      {"map: m.yaml\nstart: [0, 0]\ngoal: [1, 1]\nrender:\n  cameras: [drone]\n",
       "x.yaml:5: `render.cameras`: unknown camera 'drone'"},
      {"map: m.yaml\nstart: [0, 0]\ngoal: [1, 1]\nrender:\n  every: 0\n", "x.yaml:5: `render.every` must lie in [1"},
      {"map: m.yaml\nstart: [0, 0]\ngoal: [1, 1]\nrender:\n  cameras: [fixed]\n", "needs a `camera: {eye, target}`"},
      {"terrain:\n  generator: {seed: 1}\n  traversability:\n    max_slope: 20\nstart: [0, 0]\ngoal: [1, 1]\n",
       "x.yaml:4: unknown key `terrain.traversability.max_slope`"},
      {"map: m.yaml\nstart: [0, 0]\ngoal: [1, 1]\nelevation: e.asc\nterrain: {generator: {}}\n", "exactly one of"},
      {"start: [0, 0\n", "x.yaml:2: not valid YAML"},
  };
  for (const auto& [text, expected] : cases) {
    auto s = pl::parse_scene(text, "x.yaml", ".");
    ASSERT_FALSE(s) << text;
    EXPECT_EQ(s.error().code, ridgeline::ErrorCode::kParse) << text;
    EXPECT_NE(s.error().message.find(expected), std::string::npos) << text << "\n -> " << s.error().message;
  }
}

TEST(SceneRunner, RunsAGeneratedSceneIntoACompleteRunDirectory) {
  TempDir dir;
  auto scene = pl::parse_scene(kSmallScene, "small.yaml", dir.path().string());
  ASSERT_TRUE(scene) << scene.error().message;
  pl::SceneRunner runner(std::move(*scene));
  pl::RunOptions options;
  options.out_dir = (dir / "run").string();
  auto outcome = runner.run(options);
  ASSERT_TRUE(outcome) << outcome.error().message;
  EXPECT_EQ(outcome->result.metrics.status, ridgeline::planning::RunStatus::kReached);
  EXPECT_GT(outcome->astar_length_m, 20.0);
  EXPECT_TRUE(std::isfinite(outcome->max_slope_deg));
  EXPECT_GT(outcome->frames, 0U);
  for (const char* f :
       {"run.json", "plan.json", "route.geojson", "trajectory.csv", "obstacles.csv", "events.json", "run.png",
        "summary.png", "grid/cost.asc", "grid/cost.png", "grid/elevation.asc", "grid/elevation.png", "grid/slope.asc",
        "grid/slope.png", "frames/top/frame_000000.png", "frames/top/frames.csv", "report.html"}) {
    EXPECT_TRUE(fs::exists(dir / "run" / f)) << f;
  }
  for (const auto& entry : fs::directory_iterator(dir / "run")) {
    EXPECT_NE(entry.path().filename().string().rfind(".ridgeline-partial", 0), 0U) << "staging left behind";
  }
  const auto run = nlohmann::json::parse(read_all(dir / "run" / "run.json"));
  EXPECT_EQ(run["status"], "reached");
  EXPECT_EQ(run["name"], "small");
  EXPECT_EQ(run["frames"], outcome->frames);
  EXPECT_DOUBLE_EQ(run["astar_length_m"].get<double>(), outcome->astar_length_m);
  EXPECT_EQ(run["parameters"]["terrain"]["generator"]["seed"], 3);
  EXPECT_TRUE(run["timings"].contains("simulate"));
  EXPECT_TRUE(run["timings"].contains("render"));
  const std::string report = read_all(dir / "run" / "report.html");
  EXPECT_NE(report.find("top camera, first frame"), std::string::npos);
  EXPECT_EQ(report.find("http://"), std::string::npos);
  // plan.json has plan --json's schema plus replans; route.geojson holds waypoints, path and the
  // driven line, as ogrinfo reads it (a generated scene has no CRS: map-frame coordinates).
  const auto plan = nlohmann::json::parse(read_all(dir / "run" / "plan.json"));
  for (const char* key : {"status", "algorithm", "grid", "stats", "path", "waypoints", "replans"}) {
    EXPECT_TRUE(plan.contains(key)) << key;
  }
  ASSERT_FALSE(plan["waypoints"].empty());
  EXPECT_TRUE(plan["waypoints"][0].contains("cell") && plan["waypoints"][0].contains("world") &&
              plan["waypoints"][0].contains("z"));
  const std::string info = ridgeline::test::shell("ogrinfo -al " + (dir / "run" / "route.geojson").string()).output;
  EXPECT_NE(info.find("Feature Count: " + std::to_string(plan["waypoints"].size() + 2 + plan["replans"].size())),
            std::string::npos)
      << info;
  EXPECT_NE(info.find("name (String) = driven"), std::string::npos) << info;
  EXPECT_NE(info.find("name (String) = path"), std::string::npos) << info;
  // Same scene, same bytes (the run is deterministic).
  pl::RunOptions again = options;
  again.out_dir = (dir / "run2").string();
  again.render = false;
  ASSERT_TRUE(runner.run(again));
  EXPECT_EQ(read_all(dir / "run" / "trajectory.csv"), read_all(dir / "run2" / "trajectory.csv"));
  EXPECT_EQ(read_all(dir / "run" / "route.geojson"), read_all(dir / "run2" / "route.geojson"));
  EXPECT_FALSE(fs::exists(dir / "run2" / "frames"));
}

TEST(SceneRunner, DirectionAwareKeysReachThePlannerAndRunJson) {
  TempDir dir;
  const std::string text = R"(name: aware
terrain:
  generator: {seed: 3, size_m: 24, relief_m: 2, wavelength_m: 20, gullies: 0, rocks_per_ha: 0, trees_per_ha: 0}
  cell_m: 0.5
start: [3, 3]
goal: [20, 20]
vehicle: {max_climb_deg: 12, max_descent_deg: 14, max_roll_deg: 15, mass_kg: 300, descent_recovery_fraction: 0.2}
planner: {direction_aware: true, objective: energy, connectivity: 16, algorithm: astar}
)";
  auto scene = pl::parse_scene(text, "aware.yaml", dir.path().string());
  ASSERT_TRUE(scene) << scene.error().message;
  EXPECT_TRUE(scene->params.direction_aware);
  EXPECT_EQ(scene->params.search.objective, ridgeline::planning::Objective::kEnergy);
  EXPECT_EQ(scene->params.search.connectivity, ridgeline::planning::Connectivity::kSixteen);
  EXPECT_EQ(scene->params.vehicle.max_climb_deg, 12.0);
  pl::SceneRunner runner(std::move(*scene));
  pl::RunOptions options;
  options.out_dir = (dir / "run").string();
  options.render = false;
  auto outcome = runner.run(options);
  ASSERT_TRUE(outcome) << outcome.error().message;
  const auto run = nlohmann::json::parse(read_all(dir / "run" / "run.json"));
  EXPECT_EQ(run["parameters"]["planner"]["objective"], "energy");
  EXPECT_EQ(run["parameters"]["planner"]["connectivity"], 16);
  EXPECT_EQ(run["parameters"]["vehicle"]["max_roll_deg"], 15.0);
  EXPECT_GT(run["energy_j"].get<double>(), 0.0);
  EXPECT_GE(run["max_pitch_deg"].get<double>(), 0.0);
  EXPECT_GE(run["max_roll_deg"].get<double>(), 0.0);
  // trajectory.csv carries the attitude per row; its extremes are run.json's.
  std::ifstream traj(dir / "run" / "trajectory.csv");
  std::string line;
  std::getline(traj, line);
  EXPECT_EQ(line, "t,x,y,z,heading,speed,subgoal,dist_static,dist_moving,mode,pitch,roll");
  double max_pitch = 0.0;
  double max_roll = 0.0;
  std::size_t rows = 0;
  while (std::getline(traj, line)) {
    const std::size_t roll_at = line.rfind(',');
    const std::size_t pitch_at = line.rfind(',', roll_at - 1);
    max_pitch = std::max(max_pitch, std::abs(std::stod(line.substr(pitch_at + 1, roll_at - pitch_at - 1))));
    max_roll = std::max(max_roll, std::stod(line.substr(roll_at + 1)));
    ++rows;
  }
  EXPECT_EQ(rows, outcome->result.trajectory.size());
  EXPECT_NEAR(max_pitch, run["max_pitch_deg"].get<double>(), 1e-6);
  EXPECT_NEAR(max_roll, run["max_roll_deg"].get<double>(), 1e-6);
  EXPECT_GT(max_pitch, 0.0);
  for (const std::string bad :
       {"planner: {connectivity: 12}", "planner: {objective: speed}", "vehicle: {max_climb_deg: 120}"}) {
    auto s = pl::parse_scene("start: [1, 1]\ngoal: [5, 5]\n" + bad + "\n", "x.yaml", ".");
    EXPECT_FALSE(s) << bad;
  }
}

TEST(SceneRunner, ACancelledRunLeavesThePreviousRunDirectoryUntouched) {
  TempDir dir;
  const std::string out = (dir / "run").string();
  fs::create_directories(out);
  std::ofstream(out + "/run.json") << "{\"status\": \"from an earlier run\"}\n";
  auto scene = pl::parse_scene(kSmallScene, "small.yaml", dir.path().string());
  ASSERT_TRUE(scene);
  pl::SceneRunner runner(std::move(*scene));
  std::atomic<bool> cancel{true};
  pl::RunOptions options;
  options.out_dir = out;
  options.cancel = &cancel;
  auto outcome = runner.run(options);
  ASSERT_FALSE(outcome);
  EXPECT_EQ(outcome.error().code, ridgeline::ErrorCode::kCancelled);
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(out)) {
    names.insert(entry.path().filename().string());
  }
  EXPECT_EQ(names, std::set<std::string>{"run.json"});
  EXPECT_EQ(read_all(out + "/run.json"), "{\"status\": \"from an earlier run\"}\n");
}

TEST(SceneRunner, AnEndpointInAnObstacleIsAnErrorNamingTheScene) {
  TempDir dir;
  // (70, 45) lies in one of pass.yaml's obstacles.
  const std::string path =
      dir.file("blocked.yaml", "map: " + kSource + "/data/maps/pass.yaml\nstart: [2, 2]\ngoal: [70, 45]\n");
  auto scene = pl::load_scene(path);
  ASSERT_TRUE(scene) << scene.error().message;
  pl::SceneRunner runner(std::move(*scene));
  pl::RunOptions options;
  options.out_dir = (dir / "out").string();
  auto outcome = runner.run(options);
  ASSERT_FALSE(outcome);
  EXPECT_NE(outcome.error().message.find(path), std::string::npos) << outcome.error().message;
  EXPECT_NE(outcome.error().message.find("obstacle"), std::string::npos) << outcome.error().message;
  EXPECT_EQ(outcome.error().code, ridgeline::ErrorCode::kParse);  // the scene file is bad input (exit 3)
  EXPECT_FALSE(fs::exists(dir / "out" / "run.json"));

  // The same scene built in code: the caller's argument was bad, and the library's code stays.
  auto in_code = pl::load_scene(path);
  ASSERT_TRUE(in_code);
  in_code->path.clear();
  pl::SceneRunner code_runner(std::move(*in_code));
  auto refused = code_runner.run(options);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().code, ridgeline::ErrorCode::kInvalidArgument) << refused.error().message;

  // A limit keeps its code too, and the message names the scene's keys.
  auto long_run = pl::load_scene(path);
  ASSERT_TRUE(long_run);
  long_run->params.max_time_s = 1e9;
  pl::SceneRunner limit_runner(std::move(*long_run));
  auto limited = limit_runner.run(options);
  ASSERT_FALSE(limited);
  EXPECT_EQ(limited.error().code, ridgeline::ErrorCode::kLimitExceeded) << limited.error().message;
}

namespace {
std::string suite_text(const std::string& extra_case = "") {
  return R"(name: t
defaults:
  overrides: {max_time_s: 120}
  expect: {reaches_goal: true, min_clearance_static_m: 0.0}
cases:
  - name: small
    scene: small.yaml
    seeds: [3, 4]
    routes:
      - {start: [3, 3], goal: [20, 20]}
      - {start: [20, 3], goal: [3, 20]}
  - scene: small.yaml
    overrides: {vehicle: {max_speed_mps: 1.0}, render: {enabled: false}}
    expect: {time_to_goal_max_s: 1.0, max_slope_deg: null, max_pitch_deg: 12, max_roll_deg: 9.5,
             energy_max_j: 1e5}
)" + extra_case;
}
}  // namespace

TEST(Suite, ExpandsSeedsAndRoutesAndMergesOverrides) {
  TempDir dir;
  dir.file("small.yaml", kSmallScene);
  auto suite = pl::load_suite(dir.file("suite.yaml", suite_text()));
  ASSERT_TRUE(suite) << suite.error().message;
  ASSERT_EQ(suite->cases.size(), 5U);
  EXPECT_EQ(suite->cases[0].name, "small/seed=3/route=0");
  EXPECT_EQ(suite->cases[3].name, "small/seed=4/route=1");
  EXPECT_EQ(suite->cases[4].name, "small");
  EXPECT_EQ(suite->cases[3].scene.terrain.generator.seed, 4U);
  EXPECT_EQ(suite->cases[3].scene.setup.start.x(), 20.0);
  EXPECT_EQ(suite->cases[1].scene.params.max_time_s, 120.0);  // defaults.overrides
  EXPECT_EQ(suite->cases[4].scene.params.vehicle.max_speed_mps, 1.0);
  EXPECT_FALSE(suite->cases[4].scene.render.enabled);
  EXPECT_EQ(suite->cases[4].scene.render.cameras.size(), 1U);        // the rest of `render` stays
  EXPECT_TRUE(suite->cases[4].expect.reaches_goal.value_or(false));  // from defaults
  EXPECT_FALSE(suite->cases[4].expect.max_slope_deg.has_value());
  EXPECT_EQ(suite->cases[4].expect.time_to_goal_max_s.value_or(0), 1.0);
  EXPECT_EQ(suite->cases[4].expect.max_pitch_deg.value_or(0), 12.0);
  EXPECT_EQ(suite->cases[4].expect.max_roll_deg.value_or(0), 9.5);
  EXPECT_EQ(suite->cases[4].expect.energy_max_j.value_or(0), 1e5);
  EXPECT_FALSE(suite->cases[0].expect.max_pitch_deg.has_value());
}

TEST(Suite, ErrorsNameTheFileKeyAndLine) {
  TempDir dir;
  dir.file("small.yaml", kSmallScene);
  dir.file("flat.yaml", "map: " + kSource + "/data/maps/dynamic.yaml\nstart: [2, 10]\ngoal: [38, 10]\n");
  const std::vector<std::pair<std::string, std::string>> cases{
      {"cases:\n  - scene: small.yaml\n    expect: {clearance: 1}\n",
       "suite.yaml:3: unknown key `cases[0].expect.clearance`"},
      {"cases:\n  - scene: small.yaml\n    overrides: {vehicle: {speed: 1}}\n", "unknown key `vehicle.speed`"},
      {"cases:\n  - scene: flat.yaml\n    seeds: [1]\n", "needs a scene with `terrain: generator:`"},
      {"cases:\n  - scene: missing.yaml\n", "missing.yaml: cannot open the scene file"},
      {"cases:\n  - scene: small.yaml\n  - scene: small.yaml\n", "case name 'small' is used twice"},
      // Names that differ but map to one output folder would overwrite each other's results.
      {"cases:\n  - {name: x/y, scene: small.yaml}\n  - {name: x_y, scene: small.yaml}\n  - {name: 'x:y', scene: "
       "small.yaml}\n",
       "suite.yaml:2) and 'x_y' share the output folder 'x_y'"},
      {"cases: []\n", "`cases` must be a non-empty list"},
      {"cases:\n  - scene: small.yaml\n    routes: [{start: [1, 1]}]\n",
       "missing required key `cases[0].routes[0].goal`"},
  };
  for (const auto& [text, expected] : cases) {
    auto s = pl::load_suite(dir.file("suite.yaml", text));
    ASSERT_FALSE(s) << text;
    EXPECT_NE(s.error().message.find(expected), std::string::npos) << text << "\n -> " << s.error().message;
  }
}

TEST(Suite, ShardsPartitionTheCases) {
  for (std::size_t count : {0U, 1U, 7U, 20U}) {
    for (int n = 1; n <= 5; ++n) {
      std::multiset<std::size_t> all;
      std::size_t smallest = count;
      std::size_t largest = 0;
      for (int k = 1; k <= n; ++k) {
        const auto part = pl::shard_indices(count, k, n);
        all.insert(part.begin(), part.end());
        smallest = std::min(smallest, part.size());
        largest = std::max(largest, part.size());
      }
      EXPECT_EQ(all.size(), count);
      EXPECT_EQ(std::set<std::size_t>(all.begin(), all.end()).size(), count) << "a case in two shards";
      EXPECT_LE(largest - std::min(smallest, largest), 1U) << "shards are equal parts";
    }
  }
  EXPECT_TRUE(pl::shard_indices(5, 3, 2).empty());
}

TEST(Suite, EvaluateReportsMeasuredValues) {
  pl::RunOutcome o;
  auto& m = o.result.metrics;
  m.status = ridgeline::planning::RunStatus::kReached;
  m.time_to_goal_s = 30.0;
  m.path_length_m = 110.0;
  m.min_clearance_static_m = 0.4;
  m.min_clearance_moving_m = 1.5;
  m.replans = 2;
  o.astar_length_m = 100.0;
  o.max_slope_deg = 12.0;
  o.max_step_m = 0.1;
  pl::Expectations e;
  e.time_to_goal_max_s = 25.0;
  e.min_clearance_static_m = 0.5;
  e.min_clearance_moving_m = 1.0;
  e.max_slope_deg = 15.0;
  e.path_length_within_pct = 5.0;
  e.replans_max = 2;
  const auto checks = pl::evaluate(e, o);
  ASSERT_EQ(checks.size(), 7U);
  std::map<std::string, pl::ExpectationResult> by_name;
  for (const auto& c : checks) {
    by_name[c.name] = c;
  }
  EXPECT_TRUE(by_name["reaches_goal"].passed);
  EXPECT_FALSE(by_name["time_to_goal_max_s"].passed);
  EXPECT_EQ(by_name["time_to_goal_max_s"].text, "time_to_goal_max_s: measured 30.00 > 25.00");
  EXPECT_FALSE(by_name["min_clearance_static_m"].passed);
  EXPECT_TRUE(by_name["min_clearance_moving_m"].passed);
  EXPECT_TRUE(by_name["max_slope_deg"].passed);
  EXPECT_FALSE(by_name["path_length_within_pct"].passed);
  EXPECT_NEAR(by_name["path_length_within_pct"].measured, 10.0, 1e-9);
  EXPECT_TRUE(by_name["replans_max"].passed);
  // A slope expectation on a run without terrain layers fails (n/a) rather than passing silently.
  o.max_slope_deg = std::numeric_limits<double>::quiet_NaN();
  pl::Expectations slope_only;
  slope_only.reaches_goal.reset();
  slope_only.max_slope_deg = 15.0;
  EXPECT_FALSE(pl::evaluate(slope_only, o).at(0).passed);
}

TEST(Suite, PitchRollAndEnergyExpectations) {
  pl::RunOutcome o;
  o.result.metrics.status = ridgeline::planning::RunStatus::kReached;
  o.max_pitch_deg = 14.2;
  o.max_roll_deg = 9.5;
  o.energy_j = 52000.0;
  pl::Expectations e;
  e.reaches_goal.reset();
  e.max_pitch_deg = 15.0;
  e.max_roll_deg = 8.0;
  e.energy_max_j = 50000.0;
  std::map<std::string, pl::ExpectationResult> by_name;
  for (const auto& c : pl::evaluate(e, o)) {
    by_name[c.name] = c;
  }
  ASSERT_EQ(by_name.size(), 3U);
  EXPECT_TRUE(by_name["max_pitch_deg"].passed);
  EXPECT_EQ(by_name["max_pitch_deg"].text, "max_pitch_deg: measured 14.2 <= 15.0");
  EXPECT_FALSE(by_name["max_roll_deg"].passed);
  EXPECT_EQ(by_name["max_roll_deg"].text, "max_roll_deg: measured 9.5 > 8.0");
  EXPECT_FALSE(by_name["energy_max_j"].passed);
  // Without elevation the run has no pitch: the expectation fails rather than passing silently.
  o.max_pitch_deg = std::numeric_limits<double>::quiet_NaN();
  pl::Expectations pitch_only;
  pitch_only.reaches_goal.reset();
  pitch_only.max_pitch_deg = 15.0;
  EXPECT_FALSE(pl::evaluate(pitch_only, o).at(0).passed);
}

TEST(Suite, RunsInParallelAndWritesJUnit) {
  TempDir dir;
  dir.file("small.yaml", kSmallScene);
  auto suite = pl::load_suite(dir.file("suite.yaml", suite_text()));
  ASSERT_TRUE(suite) << suite.error().message;
  pl::SuiteOptions one;
  const auto serial = pl::run_suite(*suite, one);
  pl::SuiteOptions two;
  two.jobs = 2;
  const auto parallel = pl::run_suite(*suite, two);
  ASSERT_EQ(serial.size(), 5U);
  ASSERT_EQ(parallel.size(), 5U);
  for (std::size_t i = 0; i < serial.size(); ++i) {
    EXPECT_EQ(serial[i].name, suite->cases[i].name);
    EXPECT_EQ(parallel[i].name, serial[i].name);
    EXPECT_EQ(parallel[i].passed, serial[i].passed);
    EXPECT_EQ(parallel[i].outcome.result.metrics.path_length_m, serial[i].outcome.result.metrics.path_length_m);
  }
  EXPECT_FALSE(serial[4].passed);  // time_to_goal_max_s: 1.0 cannot be met
  const std::string xml = pl::junit_xml(*suite, serial);
  EXPECT_NE(xml.find("<testsuite name=\"t\" tests=\"5\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("<failure message=\"time_to_goal_max_s: measured"), std::string::npos) << xml;
  pl::SuiteOptions shard;
  shard.shard_index = 2;
  shard.shard_count = 2;
  const auto half = pl::run_suite(*suite, shard);
  ASSERT_EQ(half.size(), 2U);
  EXPECT_EQ(half[0].name, suite->cases[1].name);
}

// A case past its wall_time_max_s is stopped and fails with that check; its neighbour on other
// terrain (another seed, so no shared ground) with a generous limit passes.
TEST(Suite, AWallTimeLimitStopsTheCaseAndFailsIt) {
  TempDir dir;
  dir.file("small.yaml", kSmallScene);
  auto suite = pl::load_suite(dir.file("suite.yaml", R"(cases:
  - {name: quick, scene: small.yaml, expect: {wall_time_max_s: 0.000001}}
  - name: roomy
    scene: small.yaml
    overrides: {terrain: {generator: {seed: 9}}}
    expect: {wall_time_max_s: 600}
)"));
  ASSERT_TRUE(suite) << suite.error().message;
  EXPECT_EQ(suite->cases[0].expect.wall_time_max_s.value_or(0), 0.000001);
  pl::SuiteOptions options;
  options.jobs = 2;
  const auto results = pl::run_suite(*suite, options);
  ASSERT_EQ(results.size(), 2U);
  EXPECT_TRUE(results[0].timed_out);
  EXPECT_FALSE(results[0].passed);
  EXPECT_TRUE(results[0].error.empty()) << results[0].error;
  ASSERT_EQ(results[0].checks.size(), 1U);
  EXPECT_EQ(results[0].checks[0].name, "wall_time_max_s");
  EXPECT_NE(results[0].checks[0].text.find("wall_time_max_s: stopped after"), std::string::npos);
  EXPECT_FALSE(results[1].timed_out);
  EXPECT_TRUE(results[1].passed) << results[1].error;
  const std::string xml = pl::junit_xml(*suite, results);
  EXPECT_NE(xml.find("<failure message=\"wall_time_max_s: stopped after"), std::string::npos) << xml;

  auto bad = pl::load_suite(dir.file("bad.yaml", "cases:\n  - scene: small.yaml\n    expect: {wall_time_max_s: 0}\n"));
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("`wall_time_max_s` must be positive"), std::string::npos) << bad.error().message;
}

// A run past its deadline stops like a cancelled one (nothing written) but says why.
TEST(SceneRunner, ADeadlineStopsTheRunAndLeavesNoOutput) {
  TempDir dir;
  auto scene = pl::load_scene(dir.file("small.yaml", kSmallScene));
  ASSERT_TRUE(scene) << scene.error().message;
  pl::SceneRunner runner(std::move(*scene));
  pl::RunOptions options;
  options.out_dir = (dir / "out").string();
  options.deadline = std::chrono::steady_clock::now();
  auto outcome = runner.run(options);
  ASSERT_FALSE(outcome);
  EXPECT_EQ(outcome.error().code, ridgeline::ErrorCode::kLimitExceeded);
  EXPECT_EQ(outcome.error().limit, "wall_time");
  EXPECT_NE(outcome.error().message.find("wall-time limit"), std::string::npos) << outcome.error().message;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(CheckCommand, ExitCodesTableAndJUnit) {
  TempDir dir;
  dir.file("small.yaml", kSmallScene);
  const std::string suite = dir.file("suite.yaml", suite_text());
  std::string out;
  EXPECT_EQ(run_cli("check '" + suite + "' --jobs 2 --junit '" + (dir / "j.xml").string() + "'", &out), 5) << out;
  EXPECT_NE(out.find("time_to_goal_max_s: measured"), std::string::npos) << out;
  EXPECT_NE(out.find("5 cases: 4 passed, 1 failed"), std::string::npos) << out;
  EXPECT_NE(read_all(dir / "j.xml").find("<testsuites"), std::string::npos);
  const std::string passing = dir.file("pass.yaml", "cases:\n  - scene: small.yaml\n");
  EXPECT_EQ(run_cli("check '" + passing + "' --quiet", &out), 0) << out;
  EXPECT_EQ(run_cli("check '" + passing + "' --timeout 0.000001", &out), 5) << out;
  EXPECT_NE(out.find("timed out"), std::string::npos) << out;
  EXPECT_NE(out.find("wall_time_max_s: stopped after"), std::string::npos) << out;
  EXPECT_EQ(run_cli("check '" + passing + "' --timeout 600 --quiet", &out), 0) << out;
  EXPECT_EQ(run_cli("check '" + passing + "' --timeout -1", &out), 2) << out;
  EXPECT_EQ(run_cli("check '" + suite + "' --shard 3/2", &out), 2) << out;
  EXPECT_EQ(run_cli("check '" + suite + "' --shard 2/2 --list", &out), 0) << out;
  EXPECT_NE(out.find("small/seed=3/route=1"), std::string::npos) << out;
  EXPECT_EQ(out.find("small/seed=3/route=0"), std::string::npos) << out;
  // --out --render: each case's run directory with its replay, two cases rendering at once.
  const std::string rendered =
      dir.file("rendered.yaml",
               "defaults:\n  overrides: {render: {every: 50, width_px: 160, height_px: 120, cameras: [top]}}\n"
               "cases:\n  - scene: small.yaml\n  - scene: " +
                   kSource + "/data/scenes/fig7_dynamic.yaml\n    expect: {max_slope_deg: null}\n");
  EXPECT_EQ(run_cli("check '" + rendered + "' --jobs 2 --render --out '" + (dir / "cases").string() + "'", &out), 0)
      << out;
  EXPECT_TRUE(fs::exists(dir / "cases" / "small" / "frames/top/frame_000000.png"));
  EXPECT_TRUE(fs::exists(dir / "cases" / "fig7_dynamic" / "frames/top/frame_000000.png"));
  EXPECT_TRUE(fs::exists(dir / "cases" / "fig7_dynamic" / "report.html"));
  const std::string bad = dir.file("bad.yaml", "cases:\n  - scene: small.yaml\n    expect: {speed: 1}\n");
  EXPECT_EQ(run_cli("check '" + bad + "'", &out), 3) << out;
  EXPECT_NE(out.find("bad.yaml:3: unknown key"), std::string::npos) << out;
  const std::string clash =
      dir.file("clash.yaml", "cases:\n  - {name: x/y, scene: small.yaml}\n  - {name: 'x:y', scene: small.yaml}\n");
  EXPECT_EQ(run_cli("check '" + clash + "' --out '" + (dir / "clash").string() + "'", &out), 3) << out;
  EXPECT_NE(out.find("share the output folder 'x_y'"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir / "clash"));
}

TEST(RunCommand, WritesTheRunDirectoryAndRefusesBadScenes) {
  TempDir dir;
  const std::string scene = dir.file("small.yaml", kSmallScene);
  std::string out;
  EXPECT_EQ(run_cli("run '" + scene + "' --out '" + (dir / "r").string() + "' --quiet", &out), 0) << out;
  EXPECT_TRUE(fs::exists(dir / "r" / "frames/top/frame_000000.png"));
  // The report names the run directory, not the staging folder it was written in.
  std::ifstream report_html(dir / "r" / "report.html");
  const std::string report((std::istreambuf_iterator<char>(report_html)), std::istreambuf_iterator<char>());
  EXPECT_NE(report.find("run directory: r</p>"), std::string::npos);
  EXPECT_EQ(report.find(".ridgeline-partial"), std::string::npos);
  // --fxaa renders with edge smoothing and says so in run.json's parameters.
  EXPECT_EQ(run_cli("run '" + scene + "' --fxaa --out '" + (dir / "f").string() + "' --quiet", &out), 0) << out;
  EXPECT_TRUE(fs::exists(dir / "f" / "frames/top/frame_000000.png"));
  std::ifstream run_json(dir / "f" / "run.json");
  EXPECT_TRUE(nlohmann::json::parse(run_json)["parameters"]["render"]["fxaa"].get<bool>());
  const std::string bad = dir.file("bad.yaml", "map: nowhere.yaml\nstart: [0, 0]\ngoal: [1, 1]\nspeed: 2\n");
  EXPECT_EQ(run_cli("run '" + bad + "' --out '" + (dir / "b").string() + "'", &out), 3) << out;
  EXPECT_NE(out.find("bad.yaml:4: unknown key `speed`"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir / "b" / "run.json"));
  const std::string missing = dir.file("missing.yaml", "map: nowhere.yaml\nstart: [0, 0]\ngoal: [1, 1]\n");
  EXPECT_EQ(run_cli("run '" + missing + "' --out '" + (dir / "m").string() + "'", &out), 3) << out;
  EXPECT_NE(out.find("nowhere.yaml"), std::string::npos) << out;
}

TEST(DemoCommand, RunsTheBuiltInSceneWithoutAnyFiles) {
  TempDir dir;
  std::string out;
  // From a directory without data/: the demo scene is compiled in.
  const std::string cmd = "cd '" + dir.path().string() + "' && '" + std::string(RIDGELINE_EXE) +
                          "' demo --out d --no-render --quiet > log 2>&1";
  EXPECT_EQ(WEXITSTATUS(std::system(cmd.c_str())), 0) << read_all(dir / "log");
  const auto run = nlohmann::json::parse(read_all(dir / "d" / "run.json"));
  EXPECT_EQ(run["status"], "reached");
  EXPECT_EQ(run["moving_obstacles"], 3);
  EXPECT_EQ(run["parameters"]["render"]["cameras"][0], "chase");
  // The compiled-in scene is data/scenes/demo.yaml.
  auto shipped = pl::load_scene(kSource + "/data/scenes/demo.yaml");
  ASSERT_TRUE(shipped) << shipped.error().message;
  EXPECT_EQ(run["parameters"]["terrain"]["generator"]["seed"], shipped->terrain.generator.seed);
}

TEST(RunCommand, SigintStopsTheRunAndLeavesNothingThatLooksComplete) {
  TempDir dir;
  const std::string out = (dir / "run").string();
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    // Every step rendered: about 500 frames, far longer than the wait below.
    const int null_fd = ::open("/dev/null", O_WRONLY);
    ::dup2(null_fd, 1);
    ::dup2(null_fd, 2);
    ::execl(RIDGELINE_EXE, RIDGELINE_EXE, "demo", "--out", out.c_str(), "--every", "1", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Wait until it is rendering (its staging folder exists), then interrupt it.
  bool staged = false;
  for (int i = 0; i < 600 && !staged; ++i) {
    ::usleep(50000);
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(out, ec)) {
      staged = staged || fs::exists(entry.path() / "frames", ec);
    }
  }
  EXPECT_TRUE(staged) << "the run never started rendering";
  ::kill(pid, SIGINT);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  std::error_code ec;
  std::size_t entries = 0;
  for (const auto& entry : fs::directory_iterator(out, ec)) {
    ADD_FAILURE() << "left behind: " << entry.path();
    ++entries;
  }
  EXPECT_EQ(entries, 0U);
}

namespace {

// The first 8 characters of the boot id and this process's start time (/proc/self/stat field 22),
// as a staging folder's name holds them.
std::string boot_id8() { return read_all("/proc/sys/kernel/random/boot_id").substr(0, 8); }
std::string own_start_time() {
  const std::string stat = read_all("/proc/self/stat");
  std::istringstream fields(stat.substr(stat.rfind(')') + 2));
  std::string field;
  for (int i = 3; i <= 22; ++i) {
    fields >> field;
  }
  return field;
}

// A SceneRunner of kSmallScene with its paths relative to `dir`.
pl::SceneRunner small_runner(const TempDir& dir) {
  auto scene = pl::parse_scene(kSmallScene, "small.yaml", dir.path().string());
  EXPECT_TRUE(scene) << scene.error().message;
  return pl::SceneRunner(std::move(*scene));
}

}  // namespace

// A rerun replaces only the files a run writes and removes the ones it no longer writes (a
// --no-render rerun: summary.png, frames/); the user's files in grid/ and frames/ stay, and
// run.json lists exactly the run's files, which is what the report shows.
TEST(SceneRunner, ARerunReplacesOnlyItsOwnFilesAndRemovesItsStaleOnes) {
  TempDir dir;
  pl::SceneRunner runner = small_runner(dir);
  pl::RunOptions options;
  options.out_dir = (dir / "run").string();
  ASSERT_TRUE(runner.run(options));
  ASSERT_TRUE(fs::exists(dir / "run/summary.png"));
  ASSERT_TRUE(fs::exists(dir / "run/frames/top/frame_000000.png"));
  for (const char* mine : {"notes.txt", "grid/notes.txt", "frames/notes.txt", "frames/top/notes.txt"}) {
    dir.file("run/" + std::string(mine), "mine");
  }
  options.render = false;
  ASSERT_TRUE(runner.run(options));
  for (const char* mine : {"notes.txt", "grid/notes.txt", "frames/notes.txt", "frames/top/notes.txt"}) {
    EXPECT_EQ(read_all(dir / "run" / mine), "mine") << mine;
  }
  EXPECT_FALSE(fs::exists(dir / "run/summary.png"));
  EXPECT_FALSE(fs::exists(dir / "run/frames/top/frame_000000.png"));
  EXPECT_FALSE(fs::exists(dir / "run/frames/top/frames.csv"));
  EXPECT_TRUE(fs::exists(dir / "run/grid/cost.asc"));
  const auto run = nlohmann::json::parse(read_all(dir / "run/run.json"));
  ASSERT_TRUE(run.contains("files"));
  const auto files = run["files"].get<std::vector<std::string>>();
  for (const char* f : {"run.json", "trajectory.csv", "grid/cost.asc", "run.png", "report.html"}) {
    EXPECT_NE(std::find(files.begin(), files.end(), f), files.end()) << f;
  }
  for (const std::string& f : files) {
    EXPECT_TRUE(fs::exists(dir / "run" / f)) << f;
    EXPECT_EQ(f.find("summary.png"), std::string::npos);
    EXPECT_EQ(f.find("frames/"), std::string::npos);
  }
  // A summary.png put back by hand is not the run's: the report leaves it out.
  fs::copy_file(dir / "run/run.png", dir / "run/summary.png");
  ASSERT_EQ(run_cli("report '" + (dir / "run").string() + "'"), 0);
  EXPECT_EQ(read_all(dir / "run/report.html").find("summary.png"), std::string::npos);
}

// A margin broken where the safety filter had no command left that kept every margin: `run` says
// none was unforeseen, events.json how long the filter had seen it coming, run.json the counts.
TEST(RunCommand, SaysWhetherTheSafetyFilterForesawAMarginViolation) {
  TempDir dir;
  // A corridor 3 m wide (1 m cells), closed behind the start, and an obstacle coming down it.
  std::string map = "type octile\nheight 9\nwidth 30\nmap\n";
  for (int row = 0; row < 9; ++row) {
    const bool free_row = row >= 3 && row <= 5;
    map += free_row ? "@" + std::string(29, '.') + "\n" : std::string(30, '@') + "\n";
  }
  dir.file("corridor.map", map);
  const std::string scene = dir.file("corridor.yaml", R"(map: corridor.map
start: [2, 4.5]
goal: [28, 4.5]
max_time_s: 30
moving_obstacles:
  - {model: constant_velocity, from: [24, 4.5], to: [0, 4.5], speed_mps: 1.0, radius_m: 0.6}
)");
  std::string out;
  // It ends in a collision too (exit code 5: a run ended in a collision), as foreseen as the margin.
  ASSERT_EQ(run_cli("run '" + scene + "' --out '" + (dir / "r").string() + "' --no-render", &out), 5) << out;
  EXPECT_NE(out.find("(0 unforeseen by the safety filter)"), std::string::npos) << out;
  const nlohmann::json run = nlohmann::json::parse(read_all(dir / "r/run.json"));
  EXPECT_GE(run["margin_violations"].get<int>(), 1);
  EXPECT_EQ(run["unforeseen_violations"], 0);
  const nlohmann::json events = nlohmann::json::parse(read_all(dir / "r/events.json"));
  // Foreseen: at least one step (dt_s, 0.1 s by default) of least-unsafe commands before the entry,
  // each counted in filter_unsafe_steps.
  const double dt_s = run["dt_s"].get<double>();
  int violations = 0;
  double longest_s = 0.0;
  for (const auto& e : events) {
    if (e["type"] == "margin_violation" || e["type"] == "collision") {
      violations += e["type"] == "margin_violation" ? 1 : 0;
      EXPECT_GE(e["filter_unsafe_s"].get<double>(), dt_s) << e.dump();
      longest_s = std::max(longest_s, e["filter_unsafe_s"].get<double>());
    } else {
      EXPECT_FALSE(e.contains("filter_unsafe_s")) << e.dump();
    }
  }
  EXPECT_EQ(violations, run["margin_violations"].get<int>());
  EXPECT_GE(run["filter_unsafe_steps"].get<int>(), std::lround(longest_s / dt_s));
}

// A run directory over the scene's own inputs (its map is that directory's grid/) is refused
// before anything is written, naming the input.
TEST(RunCommand, RefusesAnOutThatWouldOverwriteTheScenesInputs) {
  TempDir dir;
  const std::string small = dir.file("small.yaml", kSmallScene);
  std::string out;
  ASSERT_EQ(run_cli("run '" + small + "' --out '" + (dir / "r").string() + "' --no-render --quiet", &out), 0) << out;
  dir.file("r/grid/notes.txt", "mine");
  const std::string cost_before = read_all(dir / "r/grid/cost.asc");
  const std::string on_grid = dir.file("on_grid.yaml", "map: r/grid\nstart: [3, 3]\ngoal: [20, 20]\n");
  EXPECT_EQ(run_cli("run '" + on_grid + "' --out '" + (dir / "r").string() + "' --quiet", &out), 3) << out;
  EXPECT_NE(out.find("would overwrite the scene's map or terrain file " + (dir / "r/grid").string()), std::string::npos)
      << out;
  EXPECT_EQ(read_all(dir / "r/grid/cost.asc"), cost_before);
  EXPECT_EQ(read_all(dir / "r/grid/notes.txt"), "mine");
  // The same map into another directory runs; so does an elevation grid the run does not write.
  EXPECT_EQ(run_cli("run '" + on_grid + "' --out '" + (dir / "other").string() + "' --no-render --quiet", &out), 0)
      << out;
  const std::string on_file = dir.file("on_file.yaml", "map: other/grid/cost.asc\nstart: [3, 3]\ngoal: [20, 20]\n");
  EXPECT_EQ(run_cli("run '" + on_file + "' --out '" + (dir / "other").string() + "' --quiet", &out), 3) << out;
}

// Staging folders of dead runs (SIGKILL, OOM) are removed by the next run into the directory;
// those of live processes stay.
TEST(SceneRunner, ANewRunRemovesTheStagingFoldersOfDeadRuns) {
  TempDir dir;
  const std::string prefix = "run/.ridgeline-partial-";
  const std::string boot = boot_id8();
  const std::vector<std::string> dead = {
      prefix + boot + "-999999999-123-0",                         // no such pid
      prefix + boot + "-" + std::to_string(::getpid()) + "-1-0",  // this pid, another start time
      prefix + "zzzzzzzz-" + std::to_string(::getpid()) + "-" + own_start_time() + "-0",  // another boot
      prefix + "999999999-4",                                                             // old name, no such pid
  };
  const std::vector<std::string> alive = {
      prefix + boot + "-" + std::to_string(::getpid()) + "-" + own_start_time() + "-99",  // this process
      prefix + boot + "-999999999-123-1",  // locked: its owner lives (in another pid namespace, say)
      prefix + "something-else",
  };
  for (const auto& d : dead) {
    dir.file(d + "/trajectory.csv", "t\n");
  }
  for (const auto& a : alive) {
    dir.file(a + "/trajectory.csv", "t\n");
  }
  const int lock = ::open((dir / alive[1]).c_str(), O_RDONLY | O_DIRECTORY);
  ASSERT_GE(lock, 0);
  ASSERT_EQ(::flock(lock, LOCK_EX | LOCK_NB), 0);
  pl::SceneRunner runner = small_runner(dir);
  pl::RunOptions options;
  options.out_dir = (dir / "run").string();
  options.render = false;
  ASSERT_TRUE(runner.run(options));
  ::close(lock);
  for (const auto& d : dead) {
    EXPECT_FALSE(fs::exists(dir / d)) << d;
  }
  for (const auto& a : alive) {
    EXPECT_TRUE(fs::exists(dir / a)) << a;
  }
}

// A vehicle model on which assimp crashes (a fuzz_mesh find) is an error naming the file, not a
// SIGSEGV: `render` exits 3, `run` exits 3 and leaves no staging folder, and in `check --render`
// only its case fails: the other case runs, and the JUnit file is written with both.
TEST(CheckCommand, AVehicleModelThatCrashesAssimpFailsOnlyItsCase) {
  TempDir dir;
  const std::string model = (dir / "model.dae").string();
  fs::copy_file(kSource + "/tests/fuzz/regressions/fuzz_mesh/assimp_collada_accessor_stride_segv", model);
  const std::string scene = dir.file("small.yaml", kSmallScene);
  dir.file("crashing.yaml", std::string(kSmallScene) + "  vehicle_model: model.dae\n");
  std::string out;
  ASSERT_EQ(run_cli("run '" + scene + "' --out '" + (dir / "r").string() + "' --no-render --quiet", &out), 0) << out;
  EXPECT_EQ(run_cli("render '" + (dir / "r").string() + "' --out '" + (dir / "f").string() +
                        "' --camera top --width 64 --height 48 --model '" + model + "'",
                    &out),
            3)
      << out;
  EXPECT_NE(out.find("vehicle model: " + model + ": "), std::string::npos) << out;

  const std::string crashing = (dir / "crashing.yaml").string();
  EXPECT_EQ(run_cli("run '" + crashing + "' --out '" + (dir / "c").string() + "' --quiet", &out), 3) << out;
  EXPECT_NE(out.find(model), std::string::npos) << out;
  EXPECT_TRUE(fs::is_empty(dir / "c")) << "the staging folder must go";

  const std::string suite =
      dir.file("suite.yaml", "cases:\n  - scene: small.yaml\n  - scene: crashing.yaml\n    name: crashing\n");
  const std::string junit = (dir / "j.xml").string();
  const int rc = run_cli(
      "check '" + suite + "' --jobs 2 --render --out '" + (dir / "cases").string() + "' --junit '" + junit + "'", &out);
  EXPECT_EQ(rc, 5) << out;  // one case failed (it could not run: an <error> in the JUnit file)
  EXPECT_TRUE(fs::exists(dir / "cases" / "small" / "frames/top/frame_000000.png")) << out;
  EXPECT_FALSE(fs::exists(dir / "cases" / "crashing" / "run.json")) << out;
  const std::string xml = read_all(junit);
  EXPECT_NE(xml.find("name=\"small\" time="), std::string::npos) << xml;
  EXPECT_NE(xml.find("name=\"crashing\" time="), std::string::npos) << xml;
  EXPECT_NE(xml.find("<error message=\"cannot load the vehicle model: " + model + ": "), std::string::npos) << xml;
  for (const fs::path& d : {dir / "cases", dir / "cases" / "crashing"}) {
    if (!fs::exists(d)) {
      continue;
    }
    for (const auto& entry : fs::directory_iterator(d)) {
      EXPECT_EQ(entry.path().filename().string().rfind(".ridgeline-partial-", 0), std::string::npos) << entry.path();
    }
  }
}
