// `ridgeline bench paper`: the paper's Tables 1 and 2 and its Figure 2/3 images, reproduced.
// `ridgeline bench dynamic`: the local planner's configurations over seeded random dynamic scenes.
#include <CLI/CLI.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "cli/Checks.hpp"
#include "cli/Cli.hpp"
#include "cli/SearchOptions.hpp"
#include "ridgeline/grid/AtomicFile.hpp"
#include "ridgeline/pipeline/DynamicBench.hpp"
#include "ridgeline/pipeline/Scene.hpp"
#include "ridgeline/planning/GridPlanner.hpp"
#include "ridgeline/planning/PaperMaps.hpp"
#include "ridgeline/planning/PathPruning.hpp"
#include "ridgeline/render/GridFigure.hpp"

namespace ridgeline::cli {
namespace {

std::string fixed_text(double v, int decimals) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, v);
  return text;
}

struct BenchPaperOptions {
  std::string out{"paper"};
  std::uint64_t seed{7};
  int repeats{200};
};

const planning::Algorithm kAlgorithms[] = {planning::Algorithm::kAStar, planning::Algorithm::kImprovedHeuristic,
                                           planning::Algorithm::kExpWeighted,
                                           planning::Algorithm::kImprovedExpWeighted};

const char* paper_name(planning::Algorithm a) {
  switch (a) {
    case planning::Algorithm::kAStar:
      return "traditional A*";
    case planning::Algorithm::kImprovedHeuristic:
      return "improved heuristic";
    case planning::Algorithm::kExpWeighted:
      return "exponential weighted";
    case planning::Algorithm::kImprovedExpWeighted:
      return "improved exponential weighted";
  }
  return "";
}

struct Run {
  planning::PlanResult result;
  planning::PrunedPath pruned;
  double median_time_s{0.0};
};

Run run_algorithm(const planning::PaperMap& map, planning::Algorithm algorithm, int repeats) {
  planning::SearchParams params;
  params.algorithm = algorithm;
  params.record_expanded = true;
  planning::GridPlanner planner(map.grid, params);
  Run run;
  run.result = planner.plan(map.start, map.goal);
  if (!run.result.found()) {
    throw CliError(kExitInternalError, std::string("paper map: ") + paper_name(algorithm) + " found no path");
  }
  run.pruned = planning::prune_path(planner.cost_model(), run.result.cells);
  // The time column: median over repeated searches (a 36x36 search takes microseconds).
  std::vector<double> times;
  for (int i = 0; i < repeats; ++i) {
    times.push_back(planner.plan(map.start, map.goal).stats.time_s);
  }
  std::nth_element(times.begin(), times.begin() + times.size() / 2, times.end());
  run.median_time_s = times[times.size() / 2];
  return run;
}

void write_figure(const std::string& path, const planning::PaperMap& map, const Run& run, bool with_pruned) {
  render::GridFigureContent content;
  content.expanded = run.result.expanded;
  content.path = run.result.cells;
  if (with_pruned) {
    content.pruned = run.pruned.waypoints;
  }
  content.start = &map.start;
  content.goal = &map.goal;
  render::GridFigureStyle style;
  style.cell_px = 20;
  check_or_exit(raster::write_png(path, render::draw_grid_figure(map.grid, content, style)));
}

std::string gap_text(double gap_m) { return std::isfinite(gap_m) ? fixed_text(gap_m, 2) : std::string("-"); }

// Figs. 6 and 7 with the default profile and with the paper's equations as printed, side by side.
void local_planning_table(std::uint64_t seed) {
  std::printf(
      "\n## Figures 6 and 7: local planning, default profile and the paper's equations (apf.profile: paper)\n\n"
      "| scene | profile | outcome | time to goal (s) | min gap static / moving (m) | margin violations | replans |\n"
      "| --- | --- | --- | --- | --- | --- | --- |\n");
  for (const planning::PaperLocalScene& scene : planning::paper_local_scenes({}, seed)) {
    for (const bool paper : {false, true}) {
      InterruptGuard::throw_if_interrupted("bench paper");
      const planning::SimulationParams params = paper ? planning::paper_profile(scene.params) : scene.params;
      auto sim = planning::Simulation::create(scene.scene, params);
      if (!sim) {
        std::printf("| %s | %s | refused: %s | | | | |\n", scene.name.c_str(), paper ? "paper" : "default",
                    sim.error().message.c_str());
        continue;
      }
      const planning::RunMetrics m = sim->run().metrics;
      std::printf("| %s | %s | %s | %s | %s / %s | %d | %d |\n", scene.name.c_str(), paper ? "paper" : "default",
                  m.status == planning::RunStatus::kReached ? "reached" : m.reason.c_str(),
                  m.time_to_goal_s >= 0.0 ? fixed_text(m.time_to_goal_s, 1).c_str() : "-",
                  gap_text(m.min_clearance_static_m).c_str(), gap_text(m.min_clearance_moving_m).c_str(),
                  m.margin_violations, m.replans);
    }
  }
  std::printf(
      "\nMargins: 0.5 m static, 1.0 m moving. The paper profile has no safety filter: its margins are the "
      "repulsive field's alone.\n");
}

int run_bench_paper(const BenchPaperOptions& o) {
  // SIGINT/SIGTERM stop the benchmark between algorithms with exit code 130 (each figure already
  // written is complete: write_png is atomic).
  InterruptGuard interrupt_guard;
  ensure_directory(o.out);
  const planning::PaperMap l_map = planning::paper_l_shape_map();
  const planning::PaperMap mountain = planning::paper_mountain_map(o.seed);

  std::printf("## Table 1: L-shaped obstacle (36x36, start (%d, %d), goal (%d, %d), 0-based cells)\n\n",
              l_map.start.x(), l_map.start.y(), l_map.goal.x(), l_map.goal.y());
  std::printf("| algorithm | nodes | length (m) | time (ms) | time saved |\n| --- | --- | --- | --- | --- |\n");
  double base_time = 0.0;
  for (const auto a : kAlgorithms) {
    InterruptGuard::throw_if_interrupted("bench paper");
    const Run run = run_algorithm(l_map, a, o.repeats);
    if (a == planning::Algorithm::kAStar) {
      base_time = run.median_time_s;
    }
    const double saved = base_time > 0.0 ? 100.0 * (1.0 - run.median_time_s / base_time) : 0.0;
    std::printf(
        "| %s | %zu | %.3f | %.4f | %s |\n", paper_name(a), run.result.stats.expanded, run.result.stats.length_m,
        run.median_time_s * 1e3,
        a == planning::Algorithm::kAStar ? "-" : (std::to_string(static_cast<int>(saved + 0.5)) + " %").c_str());
    write_figure(o.out + "/figure2_" + std::string(planning::to_string(a)) + ".png", l_map, run, false);
  }

  std::printf(
      "\n## Table 2: random mountain-like obstacles (36x36, seed %llu, start (1, 27), goal (36, 21), "
      "1-based)\n\n",
      static_cast<unsigned long long>(o.seed));
  std::printf(
      "| algorithm | nodes | inflections before | after | length before (m) | after (m) |\n"
      "| --- | --- | --- | --- | --- | --- |\n");
  for (const auto a : kAlgorithms) {
    InterruptGuard::throw_if_interrupted("bench paper");
    const Run run = run_algorithm(mountain, a, 1);
    std::printf("| %s | %zu | %zu | %zu | %.3f | %.3f |\n", paper_name(a), run.result.stats.expanded,
                run.pruned.inflections_before, run.pruned.inflections_after, run.pruned.length_before_m,
                run.pruned.length_after_m);
    write_figure(o.out + "/figure3_" + std::string(planning::to_string(a)) + ".png", mountain, run, true);
  }
  local_planning_table(o.seed);
  std::printf(
      "\nFigures written to %s/ (figure2_*.png: Table 1, figure3_*.png: Table 2 with the pruned path).\n"
      "The exponential variants use the normalised weight exp(h / h_start); all but traditional A* are "
      "inadmissible.\n",
      o.out.c_str());
  return kExitOk;
}

struct BenchDynamicOptions {
  int scenes{500};
  std::uint64_t seed{1};
  int jobs{2};
  std::string out;
  int max_failures{50};
  std::vector<std::string> configurations;
  std::string settings;  // a scene file whose settings are the base configuration; empty: the defaults
};

// The scenes where the default configuration failed or broke a margin, written as scene files under
// <out>/failures/seed_<S>/ (at most max_failures), each headed by every configuration's outcome.
int write_failures(const pipeline::DynamicBenchResult& r, const BenchDynamicOptions& o) {
  int written = 0;
  for (std::size_t i = 0; i < r.scenes.size() && written < o.max_failures; ++i) {
    const pipeline::SceneOutcome& first = r.outcomes[0][i];
    if (first.status == planning::RunStatus::kReached && first.margin_violations == 0) {
      continue;
    }
    std::string comment = "ridgeline bench dynamic --seed " + std::to_string(r.scenes[i].seed) +
                          " --scenes 1: a scene where " + r.configurations[0].name + " did not succeed.";
    for (std::size_t c = 0; c < r.configurations.size(); ++c) {
      const pipeline::SceneOutcome& oc = r.outcomes[c][i];
      comment += "\n" + r.configurations[c].name + ": " +
                 (oc.stuck ? std::string("stuck") : std::string(planning::to_string(oc.status))) +
                 (oc.margin_violations > 0 ? ", " + std::to_string(oc.margin_violations) + " margin violations" : "") +
                 (oc.status == planning::RunStatus::kReached || oc.reason.empty() ? "" : " (" + oc.reason + ")");
    }
    comment += "\nThe scene runs the " + r.configurations[0].name + " configuration.";
    check_or_exit(pipeline::write_dynamic_scene(r.scenes[i], r.configurations[0].params,
                                                o.out + "/failures/seed_" + std::to_string(r.scenes[i].seed), comment));
    ++written;
  }
  return written;
}

int run_bench_dynamic(const BenchDynamicOptions& o) {
  InterruptGuard interrupt_guard;
  if (!o.out.empty()) {
    ensure_directory(o.out);
  }
  pipeline::DynamicBenchOptions options;
  options.scenes = o.scenes;
  options.seed = o.seed;
  options.jobs = o.jobs;
  options.base.max_time_s = 120.0;
  if (!o.settings.empty()) {
    // Its settings, max_time_s included; its map, start, goal and obstacles are not used.
    options.base = value_or_exit(pipeline::load_scene(o.settings)).params;
  }
  if (!o.configurations.empty()) {
    const std::vector<pipeline::BenchConfiguration> all = pipeline::dynamic_bench_configurations(options.base);
    for (const std::string& name : o.configurations) {  // the names are checked by the option
      const auto it =
          std::find_if(all.begin(), all.end(), [&](const pipeline::BenchConfiguration& c) { return c.name == name; });
      options.configurations.push_back(*it);
    }
  }
  options.cancel = &InterruptGuard::flag();
  const bool tty = isatty(2) != 0;
  options.progress = [tty](int done, int total) {
    if (tty || done == total || done % 50 == 0) {
      std::fprintf(stderr, "%sbench dynamic: %d/%d scenes%s", tty ? "\r" : "", done, total,
                   tty && done < total ? "" : "\n");
    }
  };
  const auto result = value_or_exit(pipeline::run_dynamic_bench(options));
  InterruptGuard::throw_if_interrupted("bench dynamic");
  const std::string md = pipeline::dynamic_bench_markdown(result);
  std::printf("%s", md.c_str());
  if (!o.out.empty()) {
    check_or_exit(write_file_atomically(o.out + "/bench_dynamic.md", md));
    check_or_exit(write_file_atomically(o.out + "/bench_dynamic.json", pipeline::dynamic_bench_json(result)));
    check_or_exit(write_file_atomically(o.out + "/bench_dynamic.svg", pipeline::dynamic_bench_svg(result)));
    const int failures = write_failures(result, o);
    std::printf("\nWritten to %s/: bench_dynamic.md, .json, .svg and %d failing scene(s) under failures/.\n",
                o.out.c_str(), failures);
  }
  return kExitOk;
}

std::vector<std::string> configuration_names() {
  std::vector<std::string> names;
  for (const pipeline::BenchConfiguration& c : pipeline::dynamic_bench_configurations({})) {
    names.push_back(c.name);
  }
  return names;
}

}  // namespace

void register_bench(CLI::App& app, Runner& run) {
  CLI::App* bench = app.add_subcommand("bench", "Reproduce the paper's experiments and print their tables");
  bench->require_subcommand(1);
  auto o = std::make_shared<BenchPaperOptions>();
  CLI::App* paper = bench->add_subcommand("paper", "Tables 1 and 2 and the Figure 2/3 images of Chen et al. 2025");
  paper->add_option("--out", o->out, "Directory for the figures")->check(non_empty_path())->capture_default_str();
  paper->add_option("--seed", o->seed, "Seed of the random mountain map")->capture_default_str();
  paper->add_option("--repeats", o->repeats, "Searches timed per algorithm (median)")
      ->check(finite_number(NumberRange::kPositive))
      ->capture_default_str();
  paper->callback([o, &run] { run = [o] { return run_bench_paper(*o); }; });

  auto d = std::make_shared<BenchDynamicOptions>();
  CLI::App* dynamic =
      bench->add_subcommand("dynamic", "The local planner's configurations over seeded random dynamic scenes");
  dynamic->add_option("--scenes", d->scenes, "Number of scenes (scene i has the seed seed + i)")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  dynamic->add_option("--seed", d->seed, "Seed of the first scene")->capture_default_str();
  dynamic->add_option("--jobs", d->jobs, "Scenes run at once")->check(CLI::Range(1, 256))->capture_default_str();
  dynamic
      ->add_option("--out", d->out,
                   "Directory for bench_dynamic.md, .json, .svg and the failing scenes (failures/seed_S/scene.yaml)")
      ->check(non_empty_path());
  dynamic->add_option("--max-failures", d->max_failures, "Failing scenes written out at most")
      ->check(CLI::Range(0, 100000))
      ->capture_default_str();
  dynamic
      ->add_option("--configurations", d->configurations,
                   "Configurations to run, in this order (default: all); failing scenes are the first one's")
      ->delimiter(',')
      ->check(CLI::IsMember(configuration_names()));
  dynamic
      ->add_option("--settings", d->settings,
                   "A scene file whose settings (mode, dt_s, max_time_s, vehicle, planner, apf, safety, sensing) are "
                   "the base of every configuration; its map, start, goal and obstacles are not used")
      ->check(non_empty_path());
  dynamic->callback([d, &run] { run = [d] { return run_bench_dynamic(*d); }; });
}

}  // namespace ridgeline::cli
