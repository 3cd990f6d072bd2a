#pragma once
// `ridgeline bench dynamic`: the local planner over many seeded random scenes with moving obstacles,
// each planner configuration on the same scenes (docs/simulation.md, "Random-scene benchmark").

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "ridgeline/grid/Expected.hpp"
#include "ridgeline/planning/Simulation.hpp"

namespace ridgeline::pipeline {

/**
 * How the random scenes are drawn. A scene is an open map of width_m x height_m with rocks and trees
 * (lethal squares and discs), some of them beside the straight start-goal line so that the route
 * bends near them, and sometimes a gully (a thin lethal strip); start on the left, goal on the right.
 * Moving obstacles (discs, all three motion models) cross the global route at speeds in
 * [min_speed_mps, max_speed_mps], timed to meet the vehicle there.
 */
struct DynamicSceneParams {
  double width_m{40.0};
  double height_m{30.0};
  double cell_m{0.5};
  int rocks{6};       //!< anywhere on the map
  int near_route{3};  //!< beside the start-goal line, 1.5-3.5 m from it
  double gully_probability{0.5};
  int min_obstacles{1};
  int max_obstacles{6};
  double min_speed_mps{0.5};  //!< the paper's speeds: 0.5-1.0 m/s
  double max_speed_mps{1.0};
};

//! One scene of the benchmark: reproducible from its seed alone.
struct DynamicScene {
  std::uint64_t seed{0};
  planning::SimulationScene scene;
  //! The global route's length (the default planner, static obstacles only) [m].
  double route_length_m{0.0};
  //! The seed of the obstacle sensor's noise in this scene's runs (sensing.seed): drawn from the
  //! scene's seed and the base parameters' sensing seed, so that scenes do not share one noise
  //! sequence and the noise is not the scene's own random draws again.
  std::uint64_t sensing_seed{1};
};

/**
 * The well-posed scene of `seed`: start and goal at least footprint + static margin (+ 0.25 m) from
 * every lethal cell, connected by `params`' global planner with its inflation, and every moving
 * obstacle's path, for all time, at least its radius + footprint + moving margin + 0.5 m from the
 * start and the goal (an obstacle parked on the goal would make it unreachable by design) and
 * clear of the static obstacles (obstacles do not drive through rocks). Maps are redrawn until
 * these hold; an Error after 100 draws.
 */
Expected<DynamicScene> generate_dynamic_scene(std::uint64_t seed, const DynamicSceneParams& scene_params,
                                              const planning::SimulationParams& params);

//! A planner configuration compared on the same scenes.
struct BenchConfiguration {
  std::string name;
  std::string description;
  planning::SimulationParams params;
};

/**
 * The configurations compared by default, each derived from `base`: "default" (base itself: with
 * the defaults, the obstacles measured by the sensor and tracked by the Kalman filter, whose
 * estimates the safety filter extrapolates), "model-prediction" (the obstacles known exactly and
 * predicted by their motion models, an oracle: no sensing.observed, predict_with_model),
 * "velocity-prediction" (known exactly, their current velocity extrapolated: neither),
 * "traditional-apf" (the fusion with Khatib's repulsion), "paper"
 * (planning::paper_profile: the equations as printed, no safety filter), "dwa" (the A* sub-goals followed by the
 * dynamic window approach) and "apf-only" (the APF attracted by the goal alone, no global plan: the paper's baseline).
 */
std::vector<BenchConfiguration> dynamic_bench_configurations(const planning::SimulationParams& base);

//! How one configuration did on one scene.
struct SceneOutcome {
  std::uint64_t seed{0};
  planning::RunStatus status{planning::RunStatus::kRunning};
  bool stuck{false};  //!< unreachable because of a local minimum (not because no route exists)
  std::string reason;
  double time_to_goal_s{-1.0};
  //! time_to_goal_s over the A* route's length at the vehicle's full speed; NaN unless reached.
  double time_ratio{0.0};
  double min_clearance_static_m{0.0};
  double min_clearance_moving_m{0.0};
  int margin_violations{0};
  //! Of them, entered right after a command the safety filter predicted to keep every margin (the
  //! prediction erred); the others came after it had found no such command (a trap). -1 for a
  //! configuration without the filter.
  int unforeseen_violations{-1};
  int replans{0};
  int steps{0};
  double step_compute_us{0.0};
  double step_compute_max_us{0.0};
};

/**
 * One configuration on one scene, as run_dynamic_bench runs it: `config.params` with the scene's
 * sensing seed (DynamicScene::sensing_seed). The scene file write_dynamic_scene writes runs the
 * same.
 */
SceneOutcome run_dynamic_scene(const DynamicScene& scene, const BenchConfiguration& config);

//! The rates and figures of one configuration over all scenes.
struct ConfigurationSummary {
  int scenes{0};
  int reached{0};
  int stuck{0};
  int collisions{0};
  int timeouts{0};
  int unreachable{0};           //!< unreachable for another reason than a local minimum
  int runs_with_violations{0};  //!< runs that broke a margin after leaving the start zone
  //! Of them, runs with an unforeseen violation (SceneOutcome::unforeseen_violations); -1 without
  //! the safety filter.
  int runs_with_unforeseen_violations{0};
  double time_ratio_mean{0.0};    //!< over reached runs; NaN without any
  double time_ratio_median{0.0};  //!< over reached runs; NaN without any
  double min_clearance_static_m{0.0};
  double min_clearance_moving_m{0.0};
  double step_compute_mean_us{0.0};  //!< over all steps of all runs
  double step_compute_max_us{0.0};
};

struct DynamicBenchOptions {
  int scenes{500};
  //! Scene i has the seed seed + i: `--seed S+i --scenes 1` repeats it alone.
  std::uint64_t seed{1};
  int jobs{1};
  DynamicSceneParams scene;
  planning::SimulationParams base;
  //! Empty: dynamic_bench_configurations(base).
  std::vector<BenchConfiguration> configurations;
  //! Called after each scene (every configuration run) with the number done so far; may be empty.
  std::function<void(int done, int total)> progress;
  //! Set from another thread to stop between scenes (the result then holds the scenes done).
  const std::atomic<bool>* cancel{nullptr};
};

struct DynamicBenchResult {
  DynamicBenchOptions options;
  std::vector<BenchConfiguration> configurations;
  std::vector<DynamicScene> scenes;                 //!< in seed order
  std::vector<std::vector<SceneOutcome>> outcomes;  //!< [configuration][scene]
  std::vector<ConfigurationSummary> summaries;      //!< [configuration]
  bool cancelled{false};
};

//! Runs every configuration on every scene, `jobs` scenes at a time; deterministic but for timings.
Expected<DynamicBenchResult> run_dynamic_bench(DynamicBenchOptions options);

//! The summary of `outcomes` (one configuration).
ConfigurationSummary summarize(const std::vector<SceneOutcome>& outcomes);

//! The table as Markdown: one row per configuration, rates in percent.
std::string dynamic_bench_markdown(const DynamicBenchResult& result);
//! The table and every scene's outcome as JSON (docs/simulation.md).
std::string dynamic_bench_json(const DynamicBenchResult& result);
//! A bar chart of the outcome rates per configuration, as SVG.
std::string dynamic_bench_svg(const DynamicBenchResult& result);

/**
 * Writes `scene` as a scene file a user can run (`ridgeline run <dir>/scene.yaml`): `scene.yaml`
 * with its start, goal and moving obstacles, and the map as map_server YAML + PGM (`map.yaml`,
 * `map.pgm`), each atomically; `comment` heads the scene file.
 */
Status write_dynamic_scene(const DynamicScene& scene, const planning::SimulationParams& params, const std::string& dir,
                           const std::string& comment);

}  // namespace ridgeline::pipeline
