// Plans across a small grid with a wall using the installed ridgeline::planning, asks the installed
// ridgeline::report and ridgeline::run for the report and run.json of a missing run directory (an
// Error, not a crash), runs a small generated scene end to end with the installed
// ridgeline::pipeline, and imports a mesh through the installed import helper
// (libexec/ridgeline/ridgeline-import).
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include <ridgeline/pipeline/SceneRunner.hpp>
#include <ridgeline/planning/GridPlanner.hpp>
#include <ridgeline/planning/PathPruning.hpp>
#include <ridgeline/report/RunReport.hpp>
#include <ridgeline/run/RunJson.hpp>
#include <ridgeline/terrain/TerrainIo.hpp>

int main() {
  ridgeline::grid::GridGeometry geometry;
  geometry.width = 10;
  geometry.height = 10;
  ridgeline::grid::CostGrid grid(geometry);
  for (int y = 0; y < 8; ++y) {
    grid.at({5, y}) = ridgeline::grid::CostGrid::kLethal;
  }
  ridgeline::planning::GridPlanner planner(grid, ridgeline::planning::SearchParams{});
  const auto result = planner.plan(ridgeline::grid::Index(0, 0), ridgeline::grid::Index(9, 0));
  if (!result.found()) {
    std::printf("no path: %s\n", result.message.c_str());
    return 1;
  }
  const auto report = ridgeline::report::build_run_report("no/such/run");
  if (report.has_value() || report.error().code != ridgeline::ErrorCode::kIo) {
    std::printf("report of a missing run directory did not fail with an I/O error\n");
    return 1;
  }
  // RunJson.hpp hands out an nlohmann document: the installed package finds nlohmann_json.
  const auto run_json = ridgeline::run::read_run_json("no/such/run/run.json");
  if (run_json.has_value() || run_json.error().code != ridgeline::ErrorCode::kIo) {
    std::printf("run.json of a missing run directory did not fail with an I/O error\n");
    return 1;
  }
  auto scene = ridgeline::pipeline::parse_scene(
      "terrain: {generator: {seed: 2, size_m: 20, relief_m: 1, gullies: 0, rocks_per_ha: 0, trees_per_ha: 0}}\n"
      "start: [3, 3]\ngoal: [16, 16]\n",
      "consumer.yaml", ".");
  if (!scene) {
    std::printf("scene: %s\n", scene.error().message.c_str());
    return 1;
  }
  ridgeline::pipeline::SceneRunner runner(std::move(*scene));
  const auto outcome = runner.run();  // no run directory: nothing written
  if (!outcome || outcome->result.metrics.status != ridgeline::planning::RunStatus::kReached) {
    std::printf("the generated scene was not reached\n");
    return 1;
  }
  std::printf("scene: reached in %.1f s over %.1f m\n", outcome->result.metrics.time_to_goal_s,
              outcome->result.metrics.path_length_m);
  // Forced through the helper: an installed library that cannot find it fails here instead of
  // forking quietly.
  const std::string obj = "consumer_cube.obj";
  std::ofstream(obj) << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";
  ::setenv("RIDGELINE_IMPORT_CHILD", "helper", 1);
  const auto mesh = ridgeline::terrain::read_mesh(obj);
  if (!mesh || mesh->triangles.size() != 2) {
    std::printf("mesh through the import helper: %s\n", mesh ? "wrong triangle count" : mesh.error().message.c_str());
    return 1;
  }
  const auto pruned = ridgeline::planning::prune_path(planner.cost_model(), result.cells);
  std::printf("found: %.3f m, %zu waypoints after pruning\n", result.stats.length_m, pruned.waypoints.size());
  return pruned.waypoints.size() >= 3 ? 0 : 1;
}
