// `ridgeline movingai MAP SCEN`: solves every problem of a Moving AI scenario and compares lengths.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli/Checks.hpp"
#include "cli/Cli.hpp"
#include "cli/JsonText.hpp"
#include "cli/Limits.hpp"
#include "cli/SearchOptions.hpp"
#include "ridgeline/grid/AtomicFile.hpp"
#include "ridgeline/planning/GridPlanner.hpp"
#include "ridgeline/terrain/OccupancyMap.hpp"

namespace ridgeline::cli {
namespace {

struct MovingAiOptions {
  std::string map;
  std::string scenario;
  std::string json;
  double tolerance{1e-5};
  planning::SearchParams search;
  InputLimits limits;
};

// Why the scenario's optimal lengths do not bind these settings (empty: they do). The benchmark's
// optima are for 8-connected moves without corner cutting, each costing its length.
std::string not_checked_because(const planning::SearchParams& p) {
  if (p.algorithm != planning::Algorithm::kAStar) {
    return std::string("--algorithm ") + planning::to_string(p.algorithm) + " is not admissible";
  }
  if (p.connectivity != planning::Connectivity::kEight) {
    return "--connectivity other than 8 changes the moves the optima are for";
  }
  if (p.allow_corner_cutting) {
    return "--corner-cutting allows moves the benchmark forbids";
  }
  if (p.turn_cost_m_per_rad > 0.0) {
    return "--turn-cost prices turns the optima do not";
  }
  return "";
}

int run_movingai(const MovingAiOptions& o) {
  InterruptGuard interrupt_guard;
  const std::string json_path = data_output_path(o.json);
  check_file_size_or_exit(o.map, o.limits);
  check_file_size_or_exit(o.scenario, o.limits);
  const grid::CostGrid grid =
      value_or_exit(terrain::load_movingai_map(o.map, o.limits.max_cells, o.limits.max_file_bytes()));
  const auto problems = value_or_exit(terrain::load_movingai_scenario(o.scenario, o.limits.max_file_bytes()));
  const int height = grid.geometry.height;
  planning::GridPlanner planner(grid, o.search);

  std::size_t mismatches = 0;
  std::size_t failures = 0;
  std::size_t expansions = 0;
  double max_rel_error = 0.0;
  double search_seconds = 0.0;
  nlohmann::json worst;
  const auto t0 = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < problems.size(); ++i) {
    if (InterruptGuard::interrupted()) {
      std::fprintf(stderr, "movingai: interrupted after %zu of %zu problems; no summary written\n", i, problems.size());
      return kExitInterrupted;
    }
    const auto& p = problems[i];
    if (p.map_width != grid.geometry.width || p.map_height != height) {
      throw CliError(kExitBadInput, o.scenario + ": problem " + std::to_string(i + 1) + " is for a " +
                                        std::to_string(p.map_width) + "x" + std::to_string(p.map_height) +
                                        " map, but " + o.map + " is " + std::to_string(grid.geometry.width) + "x" +
                                        std::to_string(height));
    }
    const auto r = planner.plan(terrain::movingai_to_cell(p.start.x(), p.start.y(), height),
                                terrain::movingai_to_cell(p.goal.x(), p.goal.y(), height));
    if (r.found()) {
      check_path_cells_or_exit(r.cells.size(), o.limits, o.scenario + ": problem " + std::to_string(i + 1));
    }
    expansions += r.stats.expanded;
    search_seconds += r.stats.time_s;
    double rel = 0.0;
    if (!r.found()) {
      ++failures;
      rel = std::numeric_limits<double>::infinity();
    } else {
      rel = std::abs(r.stats.cost - p.optimal_length) / std::max(p.optimal_length, 1e-12);
    }
    if (rel > o.tolerance) {
      ++mismatches;
    }
    if (worst.is_null() || rel > max_rel_error) {
      max_rel_error = std::max(max_rel_error, rel);
      worst = {{"problem", i + 1},
               {"start", {p.start.x(), p.start.y()}},
               {"goal", {p.goal.x(), p.goal.y()}},
               {"optimal", p.optimal_length},
               {"found", r.found() ? r.stats.cost : -1.0},
               {"status", planning::to_string(r.status)}};
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double eps = search_seconds > 0.0 ? static_cast<double>(expansions) / search_seconds : 0.0;
  std::printf("map                 %s (%dx%d)\n", o.map.c_str(), grid.geometry.width, height);
  std::printf("algorithm           %s (%s)\n", planning::to_string(o.search.algorithm),
              planning::to_string(o.search.heuristic));
  std::printf("problems            %zu\n", problems.size());
  std::printf("optimal matches     %zu\n", problems.size() - mismatches);
  std::printf("mismatches          %zu (not found: %zu)\n", mismatches, failures);
  std::printf("max relative error  %.3g\n", max_rel_error);
  std::printf("total time          %.3f s\n", seconds);
  std::printf("expansions          %zu (%.3g per second)\n", expansions, eps);
  const std::string unchecked = not_checked_because(o.search);
  if (!unchecked.empty()) {
    std::printf("check               off: %s (mismatches are reported, not failed)\n", unchecked.c_str());
  }
  if (mismatches > 0 && worst.contains("problem")) {
    std::printf("worst               problem %d, optimal %.6f, found %.6f (%s)\n", worst["problem"].get<int>(),
                worst["optimal"].get<double>(), worst["found"].get<double>(),
                worst["status"].get<std::string>().c_str());
  }
  InterruptGuard::throw_if_interrupted("movingai");
  if (!o.json.empty()) {
    nlohmann::json j = {{"map", o.map},
                        {"scenario", o.scenario},
                        {"algorithm", planning::to_string(o.search.algorithm)},
                        {"heuristic", planning::to_string(o.search.heuristic)},
                        {"problems", problems.size()},
                        {"mismatches", mismatches},
                        {"not_found", failures},
                        {"max_rel_error", std::isfinite(max_rel_error) ? max_rel_error : -1.0},
                        {"seconds", seconds},
                        {"expansions", expansions},
                        {"expansions_per_second", eps},
                        {"checked", unchecked.empty()}};
    if (!unchecked.empty()) {
      j["not_checked_because"] = unchecked;
    }
    if (mismatches > 0) {
      j["worst"] = worst;
    }
    check_or_exit(write_file_atomically(json_path, json_text(j, 2) + "\n"));
  }
  // Mismatches are failures only where the optima bind: A* on the benchmark's own moves.
  return (unchecked.empty() && mismatches > 0) ? kExitCheckFailed : kExitOk;
}

}  // namespace

void register_movingai(CLI::App& app, Runner& run) {
  auto o = std::make_shared<MovingAiOptions>();
  CLI::App* sub = app.add_subcommand(
      "movingai", "Solve every problem of a Moving AI scenario file and compare with the optimal lengths");
  sub->add_option("map", o->map, "Moving AI .map file")->required()->check(CLI::ExistingFile);
  sub->add_option("scenario", o->scenario, "Moving AI .map.scen file")->required()->check(CLI::ExistingFile);
  sub->add_option("--json", o->json, "Write the summary as JSON here (`-`: stdout)");
  sub->add_option("--tolerance", o->tolerance, "Relative length tolerance for a match")
      ->check(finite_number(NumberRange::kNonNegative))
      ->capture_default_str();
  add_search_options(*sub, o->search);
  add_limit_options(*sub, o->limits, kLimitCells | kLimitFileSize | kLimitPathCells);
  sub->callback([o, &run] { run = [o] { return run_movingai(*o); }; });
}

}  // namespace ridgeline::cli
