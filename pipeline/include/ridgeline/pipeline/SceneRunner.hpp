#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "ridgeline/grid/CostGrid.hpp"
#include "ridgeline/grid/LayeredGrid.hpp"
#include "ridgeline/grid/Progress.hpp"
#include "ridgeline/pipeline/Scene.hpp"
#include "ridgeline/terrain/TerrainPipeline.hpp"

namespace ridgeline::pipeline {

//! The ground a scene runs on: the cost grid and, from terrain, its layers.
struct GroundMap {
  grid::CostGrid cost;
  //! elevation [m], slope [deg], roughness [m], step [m], gully [m], ... on cost.geometry; only
  //! the given ones (or none) for a 2D map.
  grid::LayeredGrid layers;
  //! "occupancy map", "point cloud", "mesh", "octree", "raster", "generated point cloud", ...
  std::string input_kind;
  std::size_t input_samples{0};
  std::vector<terrain::StageTiming> timings;
};

/**
 * Loads or generates the ground of `source`. Terrain goes through the terrain pipeline with
 * source.traversability as given (including its footprint inflation: SceneRunner zeroes it, since
 * the simulation keeps its own clearances). `progress` may cancel (ErrorCode::kCancelled).
 */
//! terrain::read_grid_directory as a scene's ground (input_kind "grid directory").
Expected<GroundMap> load_grid_directory(const std::string& dir, std::size_t max_cells = std::size_t{1} << 28,
                                        const std::vector<std::string>& layers = {"elevation", "slope", "roughness",
                                                                                  "step", "gully"});

Expected<GroundMap> load_ground(const TerrainSource& source, const grid::ProgressCallback& progress = {});

//! What SceneRunner::run does besides simulating.
struct RunOptions {
  //! The run directory; empty writes nothing (the outcome is still returned).
  std::string out_dir;
  //! Render the replay (when the scene's render.enabled is also true).
  bool render{true};
  //! Write report.html.
  bool report{true};
  //! Checked between steps, stages and frames; when it becomes true the run stops with
  //! ErrorCode::kCancelled and leaves the run directory as it was.
  const std::atomic<bool>* cancel{nullptr};
  //! Checked at the same points as `cancel`: past it, the run stops with ErrorCode::kLimitExceeded
  //! (limit "wall_time") and leaves the run directory as it was. The default never comes.
  std::chrono::steady_clock::time_point deadline{std::chrono::steady_clock::time_point::max()};
  //! Called with one line of progress per stage ("terrain: generated 80 x 80 m ...").
  std::function<void(const std::string&)> log;
};

//! What a run measured.
struct RunOutcome {
  planning::SimulationResult result;
  //! Length of the first global plan (the A* path before pruning) [m].
  double astar_length_m{0.0};
  //! Largest ground slope [deg] and |step| [m] under the driven route; NaN without terrain layers.
  double max_slope_deg{std::numeric_limits<double>::quiet_NaN()};
  double max_step_m{std::numeric_limits<double>::quiet_NaN()};
  //! Along the driven route, from the elevation layer (NaN without one): the steepest pitch along
  //! and roll across the direction of travel [deg], and the energy (planning::move_energy_j) [J].
  double max_pitch_deg{std::numeric_limits<double>::quiet_NaN()};
  double max_roll_deg{std::numeric_limits<double>::quiet_NaN()};
  double energy_j{std::numeric_limits<double>::quiet_NaN()};
  //! Per trajectory row, the pitch (climbing > 0) and roll of the move into that row (row 0: the
  //! move out of it) [deg]; empty without an elevation layer. trajectory.csv `pitch`, `roll`.
  std::vector<double> pitch_deg;
  std::vector<double> roll_deg;
  //! Wall time of each stage: terrain stages, simulate, write, render, report [s].
  std::vector<terrain::StageTiming> timings;
  //! Frames rendered, over all cameras.
  std::size_t frames{0};
  //! Files written, relative to the run directory.
  std::vector<std::string> files;
};

/**
 * Runs a scene from code in a few lines, the way OMPL's SimpleSetup does:
 *
 *     auto scene = ridgeline::pipeline::load_scene("data/scenes/demo.yaml");
 *     ridgeline::pipeline::SceneRunner runner(std::move(*scene));
 *     ridgeline::pipeline::RunOptions options;
 *     options.out_dir = "out/demo";
 *     auto outcome = runner.run(options);   // terrain -> grid -> plan -> simulation -> frames
 *
 * setup() loads the ground (run() calls it when needed); change scene() before it. The run
 * directory is staged in a hidden folder inside out_dir and its files are moved into place only
 * when everything succeeded, so a failed or interrupted run leaves nothing that looks complete.
 */
class SceneRunner {
 public:
  explicit SceneRunner(Scene scene);

  Scene& scene() { return scene_; }
  const Scene& scene() const { return scene_; }

  //! Loads or generates the ground (once; later calls return at once).
  Status setup(const grid::ProgressCallback& progress = {});
  //! Uses a ground already loaded (suites share one between cases on the same terrain).
  void set_ground(std::shared_ptr<const GroundMap> ground);
  //! The ground; valid after setup() succeeded.
  const GroundMap& ground() const { return *ground_; }
  //! The same ground, to share with other runners (set_ground); null before setup().
  std::shared_ptr<const GroundMap> shared_ground() const { return ground_; }
  bool has_ground() const { return ground_ != nullptr; }

  //! Simulates and, with options.out_dir, writes the run directory (and renders, reports).
  Expected<RunOutcome> run(const RunOptions& options = {});

 private:
  Scene scene_;
  std::shared_ptr<const GroundMap> ground_;
};

/**
 * The traversability the pipeline uses for a scene: the scene's terrain limits with the footprint
 * and safety margin set to 0 (the simulation inflates by vehicle.footprint_radius_m +
 * safety.static_margin_m itself).
 */
terrain::TraversabilityParams ground_traversability(const Scene& scene);

}  // namespace ridgeline::pipeline
