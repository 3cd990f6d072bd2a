// `ridgeline bench dynamic`: its scene generator, its summary, its scene files and a 50-scene smoke run.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "../common/RunCommand.hpp"
#include "ridgeline/pipeline/DynamicBench.hpp"
#include "ridgeline/pipeline/Scene.hpp"
#include "ridgeline/pipeline/SceneRunner.hpp"
#include "ridgeline/planning/StaticField.hpp"

namespace ridgeline::pipeline {
namespace {

using planning::Position;
using planning::RunStatus;

planning::SimulationParams bench_params() {
  planning::SimulationParams p;
  p.max_time_s = 120.0;
  return p;
}

double distance_to_path(const Position& p, const std::vector<Position>& path) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Position d = path[i] - path[i - 1];
    const double t = std::clamp((p - path[i - 1]).dot(d) / std::max(d.squaredNorm(), 1e-12), 0.0, 1.0);
    best = std::min(best, (p - (path[i - 1] + t * d)).norm());
  }
  return best;
}

// Every scene is well posed as documented: start and goal clear, a route, and every obstacle
// crossing that route while keeping away from the start, the goal and the rocks.
TEST(DynamicBench, ScenesAreWellPosedAndTheirObstaclesCrossTheRoute) {
  const planning::SimulationParams params = bench_params();
  const DynamicSceneParams sp;
  const double need = params.vehicle.footprint_radius_m + params.safety.static_margin_m + 0.25;
  int obstacles = 0;
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    const Expected<DynamicScene> d = generate_dynamic_scene(seed, sp, params);
    ASSERT_TRUE(d) << d.error().message;
    const planning::SimulationScene& s = d->scene;
    const planning::StaticField field(s.grid);
    EXPECT_GE(field.clearance_exact_m(s.start), need - 1e-9) << seed;
    EXPECT_GE(field.clearance_exact_m(s.goal), need - 1e-9) << seed;
    auto sim = planning::Simulation::create(s, params);
    ASSERT_TRUE(sim) << sim.error().message;
    ASSERT_FALSE(sim->finished()) << seed << ": " << sim->result().metrics.reason;
    const std::vector<Position>& route = sim->result().plan.path;
    EXPECT_GT(d->route_length_m, (s.goal - s.start).norm() - 1e-9);
    EXPECT_GE(static_cast<int>(s.moving_obstacles.size()), 1);
    EXPECT_LE(static_cast<int>(s.moving_obstacles.size()), sp.max_obstacles);
    for (const planning::MovingObstacle& o : s.moving_obstacles) {
      ++obstacles;
      const double keep = o.radius_m + params.vehicle.footprint_radius_m + params.safety.moving_margin_m + 0.5;
      double closest_to_route = std::numeric_limits<double>::infinity();
      // The speed along its path, as the sensor sees it move (not its parameter speed_mps, which
      // for a sinusoidal obstacle is its progress along its line): at most the top speed, and
      // reaching at least the lowest.
      double fastest = 0.0;
      for (double t = 0.0; t <= 120.0; t += 0.1) {
        const Position p = o.position(t);
        const double speed = o.velocity(t).norm();
        EXPECT_LE(speed, sp.max_speed_mps + 1e-9) << seed << " obstacle " << o.id << " t " << t;
        fastest = std::max(fastest, speed);
        EXPECT_GE((p - s.start).norm(), keep - 0.05) << seed << " obstacle " << o.id << " t " << t;
        EXPECT_GE((p - s.goal).norm(), keep - 0.05) << seed << " obstacle " << o.id << " t " << t;
        closest_to_route = std::min(closest_to_route, distance_to_path(p, route));
      }
      EXPECT_LT(closest_to_route, 0.5) << seed << " obstacle " << o.id << " never crosses the route";
      // Sampled every 0.1 s, a sinusoidal obstacle's fastest point may fall between samples, where
      // it is faster by at most a relative (k v dt / 2)^2 / 2 (k <= 2 pi / 4 m, the shortest
      // wavelength drawn).
      const double dip = 0.5 * std::pow(2.0 * std::acos(-1.0) / 4.0 * sp.max_speed_mps * 0.1 / 2.0, 2);
      EXPECT_GE(fastest, sp.min_speed_mps * (1.0 - dip)) << seed << " obstacle " << o.id;
    }
  }
  EXPECT_GT(obstacles, 60);  // 1-6 per scene
}

TEST(DynamicBench, TheSameSeedGivesTheSameSceneAndOthersDiffer) {
  const planning::SimulationParams params = bench_params();
  const Expected<DynamicScene> a = generate_dynamic_scene(42, {}, params);
  const Expected<DynamicScene> b = generate_dynamic_scene(42, {}, params);
  const Expected<DynamicScene> c = generate_dynamic_scene(43, {}, params);
  ASSERT_TRUE(a && b && c);
  EXPECT_EQ(a->scene.grid.cost, b->scene.grid.cost);
  EXPECT_EQ(a->scene.start, b->scene.start);
  ASSERT_EQ(a->scene.moving_obstacles.size(), b->scene.moving_obstacles.size());
  for (std::size_t i = 0; i < a->scene.moving_obstacles.size(); ++i) {
    EXPECT_EQ(a->scene.moving_obstacles[i].from, b->scene.moving_obstacles[i].from);
    EXPECT_EQ(a->scene.moving_obstacles[i].phase_s, b->scene.moving_obstacles[i].phase_s);
  }
  EXPECT_NE(a->scene.start, c->scene.start);
}

TEST(DynamicBench, ImpossibleSceneParametersAreRefused) {
  DynamicSceneParams sp;
  sp.rocks = 900;  // on 10 x 10 m: no room left for a route
  sp.width_m = 10.0;
  sp.height_m = 10.0;
  const Expected<DynamicScene> crowded = generate_dynamic_scene(1, sp, bench_params());
  ASSERT_FALSE(crowded);
  EXPECT_NE(crowded.error().message.find("no well-posed scene"), std::string::npos) << crowded.error().message;
  sp = DynamicSceneParams{};
  sp.max_obstacles = 0;
  EXPECT_FALSE(generate_dynamic_scene(1, sp, bench_params()));
  DynamicBenchOptions options;
  options.scenes = 0;
  EXPECT_FALSE(run_dynamic_bench(options));
}

TEST(DynamicBench, TheSummaryCountsRatesMediansAndComputeBySteps) {
  std::vector<SceneOutcome> outcomes(5);
  outcomes[0].status = RunStatus::kReached;
  outcomes[0].time_ratio = 1.0;
  outcomes[0].steps = 100;
  outcomes[0].step_compute_us = 10.0;
  outcomes[0].step_compute_max_us = 50.0;
  outcomes[0].min_clearance_static_m = 0.6;
  outcomes[0].min_clearance_moving_m = std::numeric_limits<double>::infinity();
  outcomes[1] = outcomes[0];
  outcomes[1].time_ratio = 2.0;
  outcomes[1].margin_violations = 2;
  outcomes[1].min_clearance_moving_m = 0.9;
  outcomes[2] = outcomes[0];
  outcomes[2].time_ratio = 4.0;
  outcomes[2].steps = 300;
  outcomes[2].step_compute_us = 30.0;
  outcomes[2].step_compute_max_us = 80.0;
  outcomes[3].status = RunStatus::kUnreachable;
  outcomes[3].stuck = true;
  outcomes[3].time_ratio = std::nan("");
  outcomes[3].steps = 100;
  outcomes[3].step_compute_us = 10.0;
  outcomes[3].min_clearance_static_m = 0.4;
  outcomes[3].min_clearance_moving_m = 1.2;
  outcomes[4].status = RunStatus::kCollision;
  outcomes[4].time_ratio = std::nan("");
  const ConfigurationSummary s = summarize(outcomes);
  EXPECT_EQ(s.scenes, 5);
  EXPECT_EQ(s.reached, 3);
  EXPECT_EQ(s.stuck, 1);
  EXPECT_EQ(s.unreachable, 0);  // the stuck run is not counted twice
  EXPECT_EQ(s.collisions, 1);
  EXPECT_EQ(s.runs_with_violations, 1);
  EXPECT_DOUBLE_EQ(s.time_ratio_mean, 7.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.time_ratio_median, 2.0);
  EXPECT_DOUBLE_EQ(s.step_compute_mean_us, (1000.0 + 1000.0 + 9000.0 + 1000.0) / 600.0);
  EXPECT_DOUBLE_EQ(s.step_compute_max_us, 80.0);
  EXPECT_DOUBLE_EQ(s.min_clearance_static_m, 0.4);  // the collision ran no step: not counted
  EXPECT_DOUBLE_EQ(s.min_clearance_moving_m, 0.9);
  outcomes.pop_back();
  outcomes[3].status = RunStatus::kReached;
  outcomes[3].stuck = false;
  outcomes[3].time_ratio = 3.0;
  EXPECT_DOUBLE_EQ(summarize(outcomes).time_ratio_median, 2.5);  // even count: the middle two
  // Unforeseen violations: runs with any, when every run had the safety filter; else none to tell.
  EXPECT_EQ(summarize(outcomes).runs_with_unforeseen_violations, -1);
  for (SceneOutcome& o : outcomes) {
    o.unforeseen_violations = 0;
  }
  outcomes[1].unforeseen_violations = 1;
  outcomes[2].unforeseen_violations = 3;
  EXPECT_EQ(summarize(outcomes).runs_with_unforeseen_violations, 2);
}

// A scene written out as a scene file runs the same, to the last bit, as the scene in memory.
TEST(DynamicBench, AWrittenSceneFileRunsLikeTheSceneInMemory) {
  const planning::SimulationParams params = bench_params();
  const Expected<DynamicScene> d = generate_dynamic_scene(109, {}, params);
  ASSERT_TRUE(d) << d.error().message;
  const std::filesystem::path dir = test::fresh_test_dir("ridgeline_dynamic_scene_");
  ASSERT_TRUE(write_dynamic_scene(*d, params, (dir / "seed_109").string(), "a test\nof two lines"));
  Expected<Scene> scene = load_scene((dir / "seed_109" / "scene.yaml").string());
  ASSERT_TRUE(scene) << scene.error().message;
  Expected<GroundMap> ground = load_ground(scene->terrain);
  ASSERT_TRUE(ground) << ground.error().message;
  EXPECT_EQ(ground->cost.cost, d->scene.grid.cost);
  planning::SimulationScene loaded = scene->setup;
  loaded.grid = ground->cost;
  EXPECT_EQ(scene->params.sensing.seed, d->sensing_seed);
  auto from_file = planning::Simulation::create(loaded, scene->params);
  ASSERT_TRUE(from_file);
  const planning::RunMetrics a = from_file->run().metrics;
  // The run the benchmark made of it (with the scene's own sensor noise).
  const SceneOutcome b = run_dynamic_scene(*d, {"default", "", params});
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.min_clearance_static_m, b.min_clearance_static_m);
  EXPECT_EQ(a.min_clearance_moving_m, b.min_clearance_moving_m);
  EXPECT_EQ(a.margin_violations, b.margin_violations);
}

// Every scene's sensor has noise of its own: seeded from the scene's seed and the base sensing
// seed, not one sequence for all scenes (nor the scene's own draws), and the same for the same seeds.
TEST(DynamicBench, EachSceneHasItsOwnSensorNoise) {
  planning::SimulationParams params = bench_params();
  const Expected<DynamicScene> a = generate_dynamic_scene(42, {}, params);
  const Expected<DynamicScene> again = generate_dynamic_scene(42, {}, params);
  const Expected<DynamicScene> b = generate_dynamic_scene(43, {}, params);
  params.sensing.seed = 2;
  const Expected<DynamicScene> other_base = generate_dynamic_scene(42, {}, params);
  ASSERT_TRUE(a && again && b && other_base);
  EXPECT_EQ(a->sensing_seed, again->sensing_seed);
  EXPECT_NE(a->sensing_seed, b->sensing_seed);
  EXPECT_NE(a->sensing_seed, other_base->sensing_seed);
  EXPECT_NE(a->sensing_seed, 42U);                     // Random(42) is the scene's own draws
  EXPECT_LT(a->sensing_seed, std::uint64_t{1} << 63);  // a scene file's sensing.seed
  // Over a few scenes, the seeds differ pairwise and the runs' noise with them: the same scene
  // run with two sensing seeds measures its obstacles differently.
  std::set<std::uint64_t> seeds;
  for (std::uint64_t s = 1; s <= 20; ++s) {
    const Expected<DynamicScene> d = generate_dynamic_scene(s, {}, bench_params());
    ASSERT_TRUE(d);
    seeds.insert(d->sensing_seed);
  }
  EXPECT_EQ(seeds.size(), 20U);
  DynamicScene twin = *a;
  twin.sensing_seed = a->sensing_seed + 1;
  const BenchConfiguration config{"default", "", bench_params()};
  const SceneOutcome x = run_dynamic_scene(*a, config);
  const SceneOutcome y = run_dynamic_scene(twin, config);
  EXPECT_NE(x.min_clearance_moving_m, y.min_clearance_moving_m);
}

// A written scene file carries the configuration it ran with, not the defaults: every setting it
// writes, each away from its default, reads back the same.
TEST(DynamicBench, AWrittenSceneFileKeepsItsConfiguration) {
  planning::SimulationParams params = bench_params();
  params.mode = planning::LocalMode::kDwa;
  params.fusion.max_replans = 4;
  params.dt_s = 0.05;
  params.max_time_s = 90.0;
  params.profile = planning::ApfProfile::kPaper;
  params.apf.variant = planning::ApfVariant::kTraditional;
  planning::SafetyParams& sf = params.safety;
  sf.static_margin_m = 0.45;
  sf.moving_margin_m = 1.2;
  sf.filter_buffer_m = 0.23;
  sf.filter_comfort_m = 0.45;
  sf.predict_with_model = !sf.predict_with_model;
  sf.predict_turn_back = !sf.predict_turn_back;
  sf.turn_back_margin_m = 0.7;
  sf.predict_turn_rate = !sf.predict_turn_rate;
  sf.prediction_sigmas = 0.9;
  sf.predict_weave = !sf.predict_weave;
  sf.weave_margin_m = 0.6;
  sf.predict_turn_points = !sf.predict_turn_points;
  sf.predict_patrol = !sf.predict_patrol;
  sf.predict_weave_path = !sf.predict_weave_path;
  params.sensing.observed = !params.sensing.observed;
  planning::SensingParams& se = params.sensing;
  se.range_m = 12.5;
  se.rate_hz = 20.0;
  se.position_noise_m = 0.08;
  se.accel_noise_mps2 = 1.5;
  se.track_timeout_s = 0.7;
  const Expected<DynamicScene> d = generate_dynamic_scene(109, {}, bench_params());
  ASSERT_TRUE(d) << d.error().message;
  const std::filesystem::path dir = test::fresh_test_dir("ridgeline_dynamic_config_");
  ASSERT_TRUE(write_dynamic_scene(*d, params, (dir / "seed_109").string(), "settings"));
  Expected<Scene> scene = load_scene((dir / "seed_109" / "scene.yaml").string());
  ASSERT_TRUE(scene) << scene.error().message;
  const planning::SimulationParams& p = scene->params;
  EXPECT_EQ(p.mode, params.mode);
  EXPECT_EQ(p.fusion.max_replans, 4);
  EXPECT_EQ(p.dt_s, 0.05);
  EXPECT_EQ(p.max_time_s, 90.0);
  EXPECT_EQ(p.profile, params.profile);
  EXPECT_EQ(p.apf.variant, params.apf.variant);
  const planning::SafetyParams& q = p.safety;
  EXPECT_EQ(q.static_margin_m, 0.45);
  EXPECT_EQ(q.moving_margin_m, 1.2);
  EXPECT_EQ(q.filter_buffer_m, 0.23);
  EXPECT_EQ(q.filter_comfort_m, 0.45);
  EXPECT_EQ(q.predict_with_model, sf.predict_with_model);
  EXPECT_EQ(q.predict_turn_back, sf.predict_turn_back);
  EXPECT_EQ(q.turn_back_margin_m, 0.7);
  EXPECT_EQ(q.predict_turn_rate, sf.predict_turn_rate);
  EXPECT_EQ(q.prediction_sigmas, 0.9);
  EXPECT_EQ(q.predict_weave, sf.predict_weave);
  EXPECT_EQ(q.weave_margin_m, 0.6);
  EXPECT_EQ(q.predict_turn_points, sf.predict_turn_points);
  EXPECT_EQ(q.predict_patrol, sf.predict_patrol);
  EXPECT_EQ(q.predict_weave_path, sf.predict_weave_path);
  EXPECT_EQ(p.sensing.observed, params.sensing.observed);
  EXPECT_EQ(p.sensing.range_m, 12.5);
  EXPECT_EQ(p.sensing.rate_hz, 20.0);
  EXPECT_EQ(p.sensing.position_noise_m, 0.08);
  EXPECT_EQ(p.sensing.accel_noise_mps2, 1.5);
  EXPECT_EQ(p.sensing.track_timeout_s, 0.7);
  EXPECT_EQ(p.sensing.seed, d->sensing_seed);
}

// CI's smoke version of the benchmark: 50 scenes, the default configuration (observed obstacles)
// without a collision and nearly always reaching the goal, the model-prediction oracle keeping both
// margins all but once; the table, the JSON, the plot and the failing scenes written.
TEST(DynamicBench, FiftySceneSmokeRun) {
  const std::filesystem::path dir = test::fresh_test_dir("ridgeline_bench_dynamic_");
  std::ofstream(dir / "keep.txt") << "the user's file\n";
  const auto r = test::run("bench dynamic --scenes 50 --seed 1 --jobs 2 --out '" + dir.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("| default |"), std::string::npos) << r.output;
  std::ifstream in(dir / "bench_dynamic.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["scenes"], 50);
  ASSERT_EQ(j["configurations"][0]["name"], "default");
  const nlohmann::json& s = j["configurations"][0]["summary"];
  EXPECT_EQ(s["collisions"], 0);
  EXPECT_GE(s["reached"].get<int>(), 49);
  // Observed, a margin is broken in about one scene of a hundred (issue 14's target is none): held
  // where measured, 0 of these 50 since the filter's comfort room (1 before it with each scene's own
  // sensor noise; 0 with one noise seed for all scenes since the patrol prediction, 2 before it).
  EXPECT_EQ(s["runs_with_margin_violations"], 0);
  EXPECT_EQ(s["runs_with_unforeseen_violations"], 0);
  ASSERT_EQ(j["configurations"][1]["name"], "model-prediction");
  const nlohmann::json& oracle = j["configurations"][1]["summary"];
  EXPECT_EQ(oracle["collisions"], 0);
  EXPECT_GE(oracle["reached"].get<int>(), 49);
  // Knowing the motion models keeps both margins in all but seed 34, where four obstacles close in
  // on the vehicle beside a rock and no command keeps both over the filter's horizon for 4 s before
  // the first breach (the filter's fallback then passes 358 mm inside the moving margin, without a
  // collision).
  EXPECT_LE(oracle["runs_with_margin_violations"], 1);
  EXPECT_EQ(oracle["runs_with_unforeseen_violations"], 0);  // the filter saw it coming
  // A run's unforeseen violations are some of its violations; the configurations without the
  // safety filter (paper, dwa) have none to tell.
  for (const auto& c : j["configurations"]) {
    const bool filtered = c["name"] != "paper" && c["name"] != "dwa";
    EXPECT_EQ(c["summary"]["runs_with_unforeseen_violations"].is_null(), !filtered) << c["name"];
    for (const auto& run : c["runs"]) {
      if (filtered) {
        EXPECT_LE(run["unforeseen_violations"].get<int>(), run["margin_violations"].get<int>());
      } else {
        EXPECT_TRUE(run["unforeseen_violations"].is_null());
      }
    }
  }
  EXPECT_EQ(j["configurations"][0]["runs"].size(), 50U);
  std::ifstream svg(dir / "bench_dynamic.svg");
  const std::string svg_text((std::istreambuf_iterator<char>(svg)), std::istreambuf_iterator<char>());
  EXPECT_EQ(svg_text.rfind("<svg", 0), 0U);
  EXPECT_NE(svg_text.find("</svg>"), std::string::npos);
  // The plot shows the table: each configuration's bars, one per outcome it had, laid end to end
  // on its row, each as wide as its share of the 480-pixel bar, and titled with that share.
  const std::regex bar(
      R"re(<rect x="([0-9.]+)" y="([0-9]+)" width="([0-9.]+)" height="24" fill="#[0-9a-f]{6}"><title>([a-z]+) ([0-9.]+) %</title></rect>)re");
  std::map<int, std::vector<std::smatch>> rows;
  for (auto it = std::sregex_iterator(svg_text.begin(), svg_text.end(), bar); it != std::sregex_iterator(); ++it) {
    rows[std::stoi((*it)[2].str())].push_back(*it);
  }
  ASSERT_EQ(rows.size(), j["configurations"].size());
  std::size_t c = 0;
  for (const auto& [y, bars] : rows) {
    const nlohmann::json& sc = j["configurations"][c++]["summary"];
    const std::map<std::string, std::string> key = {{"reached", "reached"},
                                                    {"stuck", "stuck"},
                                                    {"timeout", "timeouts"},
                                                    {"unreachable", "unreachable"},
                                                    {"collision", "collisions"}};
    double x = 170.0;
    int counted = 0;
    for (const std::smatch& m : bars) {
      const int n = sc[key.at(m[4].str())].get<int>();
      counted += n;
      EXPECT_NEAR(std::stod(m[1].str()), x, 0.11) << y;
      EXPECT_NEAR(std::stod(m[3].str()), 480.0 * n / 50.0, 0.051) << m[4].str();
      EXPECT_NEAR(std::stod(m[5].str()), 100.0 * n / 50.0, 0.051) << m[4].str();
      x += 480.0 * n / 50.0;
    }
    EXPECT_EQ(counted, 50) << y;  // every scene ends in one of the outcomes drawn
  }
  // Every failing scene written is a scene file that loads.
  if (std::filesystem::exists(dir / "failures")) {
    for (const auto& entry : std::filesystem::directory_iterator(dir / "failures")) {
      const Expected<Scene> scene = load_scene((entry.path() / "scene.yaml").string());
      EXPECT_TRUE(scene) << entry.path() << ": " << scene.error().message;
    }
  }
  std::ifstream keep(dir / "keep.txt");
  std::string line;
  std::getline(keep, line);
  EXPECT_EQ(line, "the user's file");
}

// --configurations runs those configurations in that order; a name not in the list is a usage error.
TEST(DynamicBench, ConfigurationsCanBeChosen) {
  const auto r = test::run("bench dynamic --scenes 2 --configurations model-prediction,default");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::size_t model = r.output.find("| model-prediction |");
  const std::size_t def = r.output.find("| default |");
  ASSERT_NE(model, std::string::npos) << r.output;
  ASSERT_NE(def, std::string::npos) << r.output;
  EXPECT_LT(model, def);
  EXPECT_EQ(r.output.find("| dwa |"), std::string::npos);
  const auto bad = test::run("bench dynamic --scenes 2 --configurations default,bogus");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("bogus"), std::string::npos) << bad.output;
}

// --settings: a scene file's settings are the base of every configuration. A file that makes the
// default the oracle (obstacles known, predicted by their models) gives the model-prediction row,
// run by run; a missing or malformed file is bad input, named.
TEST(DynamicBench, SettingsFromASceneFileAreTheBase) {
  const std::filesystem::path dir = test::fresh_test_dir("ridgeline_dynamic_settings_");
  const std::string settings = (dir / "oracle.yaml").string();
  std::ofstream(settings) << "map: m.yaml\nstart: [0, 0]\ngoal: [1, 1]\nmax_time_s: 120\n"
                             "sensing: {observed: false}\nsafety: {predict_with_model: true}\n";
  auto runs = [&](const std::string& extra, const std::string& out) {
    const auto r = test::run(
        "bench dynamic --scenes 4 --seed 1 --jobs 2 --configurations default,model-prediction"
        " --out '" +
        (dir / out).string() + "'" + extra);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    std::ifstream in(dir / out / "bench_dynamic.json");
    const nlohmann::json j = nlohmann::json::parse(in);
    return std::make_pair(j["configurations"][0]["runs"], j["configurations"][1]["runs"]);
  };
  auto same = [](const nlohmann::json& a, const nlohmann::json& b) {
    for (std::size_t i = 0; i < a.size(); ++i) {
      for (const char* key : {"outcome", "steps", "min_clearance_static_m", "min_clearance_moving_m"}) {
        if (a[i][key] != b[i][key]) {
          return false;
        }
      }
    }
    return a.size() == b.size();
  };
  const auto [observed, oracle] = runs("", "plain");
  ASSERT_EQ(observed.size(), 4U);
  EXPECT_FALSE(same(observed, oracle));  // the default observes its obstacles
  const auto [as_oracle, oracle_again] = runs(" --settings '" + settings + "'", "oracle");
  EXPECT_TRUE(same(as_oracle, oracle_again));
  EXPECT_TRUE(same(as_oracle, oracle));
  for (const std::string& bad : {(dir / "missing.yaml").string(), (dir / "broken.yaml").string()}) {
    std::ofstream(dir / "broken.yaml") << "start: [0, 0\n";
    const auto r = test::run("bench dynamic --scenes 1 --settings '" + bad + "'");
    EXPECT_EQ(r.exit_code, 3) << r.output;
    EXPECT_NE(r.output.find(std::filesystem::path(bad).filename().string()), std::string::npos) << r.output;
  }
}

TEST(DynamicBench, BadOptionsAreUsageErrors) {
  for (const char* args : {"--scenes 0", "--jobs 0", "--scenes abc", "--out ''"}) {
    const auto r = test::run(std::string("bench dynamic ") + args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.output;
  }
}

}  // namespace
}  // namespace ridgeline::pipeline
