#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "ridgeline/pipeline/Scene.hpp"
#include "ridgeline/pipeline/SceneRunner.hpp"

namespace ridgeline::pipeline {

//! What a case must achieve (docs/running.md, "Test suites"). Unset expectations are not checked.
struct Expectations {
  //! The run reaches the goal (default: true).
  std::optional<bool> reaches_goal{true};
  std::optional<double> time_to_goal_max_s;      //!< simulated time to the goal [s]
  std::optional<double> min_clearance_static_m;  //!< the smallest static clearance is at least this [m]
  std::optional<double> min_clearance_moving_m;  //!< the smallest moving clearance is at least this [m]
  std::optional<double> max_slope_deg;           //!< the steepest ground under the driven route [deg]
  std::optional<double> max_step_m;              //!< the largest |step| under the driven route [m]
  std::optional<double> max_pitch_deg;           //!< the steepest climb or descent along the driven route [deg]
  std::optional<double> max_roll_deg;            //!< the largest sideways tilt along the driven route [deg]
  std::optional<double> energy_max_j;            //!< the driven route's energy (run.json energy_j) [J]
  std::optional<double> path_length_max_m;       //!< driven length at most this [m]
  //! Driven length at most (1 + P / 100) times the length of the first A* plan [%].
  std::optional<double> path_length_within_pct;
  std::optional<int> replans_max;
  std::optional<int> margin_violations_max;
  //! The case (its own terrain preparation, simulation, outputs) takes at most this wall-clock
  //! time; at the limit it is stopped and fails [s]. Not a judgement of the run: a guard for CI.
  std::optional<double> wall_time_max_s;
};

//! One expectation judged against a run.
struct ExpectationResult {
  std::string name;  //!< the suite key, e.g. "min_clearance_static_m"
  bool passed{false};
  double measured{0.0};
  double limit{0.0};
  std::string text;  //!< e.g. "min_clearance_static_m: measured 0.412 < 0.500"
};

//! One case after expansion of its seeds and routes.
struct SuiteCase {
  std::string name;    //!< e.g. "demo/seed=3/route=1"
  std::string origin;  //!< suite file and line of the case
  Scene scene;
  Expectations expect;
};

struct Suite {
  std::string path;
  std::string name;
  std::vector<SuiteCase> cases;
};

/**
 * Reads a suite file: `name`, optional `defaults` {overrides, expect} and `cases`, each with a
 * `scene` (relative to the suite file), optional `name`, `overrides` (a mapping merged into the
 * scene file key by key), `seeds` (terrain.generator.seed values, one case each), `routes`
 * ({start, goal} pairs, one case each) and `expect`. Every scene is parsed now, so a typo anywhere
 * is an error before anything runs; errors name the file, the line and the key. `limits` applies
 * to the suite file and to every scene.
 */
Expected<Suite> load_suite(const std::string& path, const SceneLimits& limits = {});

//! Judges a run against the expectations, in the order of the Expectations fields.
std::vector<ExpectationResult> evaluate(const Expectations& expect, const RunOutcome& outcome);

struct CaseResult {
  std::string name;
  bool passed{false};
  //! Set when the case could not run (bad terrain, start in an obstacle, ...): then it failed.
  std::string error;
  std::vector<ExpectationResult> checks;
  RunOutcome outcome;
  double seconds{0.0};  //!< wall time
  //! Stopped at its wall_time_max_s (then `checks` holds that one failed check, `outcome` is empty).
  bool timed_out{false};
};

struct SuiteOptions {
  //! Cases run at once (each on its own thread).
  int jobs{1};
  //! Run only the shard_index-th (1-based) of shard_count parts: cases i with i % count == index - 1.
  int shard_index{1};
  int shard_count{1};
  //! When set, each case writes its run directory to out_dir/<case name>.
  std::string out_dir;
  bool render{false};
  const std::atomic<bool>* cancel{nullptr};
  //! The wall-time limit of cases whose expectations set none [s]; 0 means none.
  double default_wall_time_max_s{0.0};
  //! Called (from the worker threads, serialised) after each case.
  std::function<void(const CaseResult&, std::size_t done, std::size_t total)> on_case;
};

//! The indices of the cases of one shard.
std::vector<std::size_t> shard_indices(std::size_t case_count, int shard_index, int shard_count);

/**
 * Runs the shard's cases, `jobs` at a time; cases on the same terrain share one ground map. The
 * results come in case order. A cancel stops the cases not yet started (they are left out).
 * A case's wall-time limit counts from when it starts its own work: the case that builds a shared
 * ground map spends its time on it, the cases waiting for that map start their clocks when it is
 * ready, so whether a case passes does not depend on `jobs`.
 */
std::vector<CaseResult> run_suite(const Suite& suite, const SuiteOptions& options);

//! JUnit XML of the results (one <testsuite>, one <testcase> per case, <failure> per failed case).
std::string junit_xml(const Suite& suite, const std::vector<CaseResult>& results);

}  // namespace ridgeline::pipeline
