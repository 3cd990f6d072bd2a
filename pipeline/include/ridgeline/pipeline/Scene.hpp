#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "ridgeline/grid/Expected.hpp"
#include "ridgeline/grid/Limits.hpp"
#include "ridgeline/planning/Simulation.hpp"
#include "ridgeline/render/ColorMap.hpp"
#include "ridgeline/render/ReplayRenderer.hpp"
#include "ridgeline/run/RunRecord.hpp"
#include "ridgeline/terrain/SyntheticTerrain.hpp"
#include "ridgeline/terrain/TerrainIo.hpp"
#include "ridgeline/terrain/Traversability.hpp"

namespace ridgeline::pipeline {

//! Default of SceneLimits::max_moving_obstacles.
inline constexpr std::size_t kMaxMovingObstacles = 1000;
//! Default of SceneLimits::max_obstacle_states.
inline constexpr std::size_t kMaxObstacleStates = std::size_t{25} * 1000 * 1000;

/**
 * Limits on what a scene or suite file may ask for (docs/limits.md). Going over one is
 * ErrorCode::kLimitExceeded with Error::limit naming the field.
 */
struct SceneLimits {
  //! Size of each YAML file read: scene, suite, vehicle file [bytes].
  std::size_t max_yaml_bytes{kDefaultMaxYamlBytes};
  //! Entries of `moving_obstacles` (each is simulated and logged every step).
  std::size_t max_moving_obstacles{kMaxMovingObstacles};
  //! Obstacle states the run may log: obstacles x (max_time_s / dt_s + 1), about 50 bytes each in
  //! memory and in obstacles.csv.
  std::size_t max_obstacle_states{kMaxObstacleStates};
};

//! Where a scene's ground comes from.
enum class TerrainSourceKind {
  kMap,        //!< a 2D map: map_server YAML, Moving AI .map or a `ridgeline grid` directory
  kFile,       //!< a terrain scan: cloud, mesh, OctoMap or elevation raster, through the terrain pipeline
  kGenerator,  //!< seeded synthetic mountains (terrain::SyntheticTerrain), through the terrain pipeline
};
//! "map", "file", "generator".
const char* to_string(TerrainSourceKind kind);

/**
 * The ground of a scene and how it becomes a cost grid. For kFile and kGenerator the terrain
 * pipeline grids the input, computes slope, roughness, step and gully layers and judges them
 * against `traversability`. The grid is not inflated by the footprint there: the simulation keeps
 * the vehicle's footprint plus its static margin away from lethal cells itself.
 */
struct TerrainSource {
  TerrainSourceKind kind{TerrainSourceKind::kMap};
  //! kMap: the map; kFile: the terrain file (absolute, or relative to the working directory).
  std::string path;
  //! kMap only: optional ESRI ASCII elevation [m] and slope [deg] on the map's geometry.
  std::string elevation_path;
  std::string slope_path;
  //! The vehicle file `terrain.vehicle` named (read into `traversability`; empty: none).
  std::string vehicle_path;
  //! kGenerator: the synthetic terrain; it is sampled as a point cloud (ground, rocks, trees, gaps).
  terrain::SyntheticTerrainParams generator;
  //! Grid cell size for clouds, meshes and generated terrain; 0 keeps a raster's or OcTree's own
  //! resolution [m].
  double cell_m{0.5};
  //! kFile clouds: grid through an OcTree of this voxel size (0: plain binning) [m].
  double octree_m{0.0};
  //! The vehicle's terrain limits (slope, step, roughness, gully, clearance height).
  terrain::TraversabilityParams traversability;
  //! Refuse inputs larger than these (see terrain::PipelineParams).
  std::size_t max_cells{std::size_t{1} << 28};
  std::size_t max_points{std::size_t{1} << 30};
  //! kFile meshes and PLY clouds: give up on the import after this long [s].
  double import_timeout_s{300.0};
  //! kFile LAS clouds: the classes to keep (empty: all but noise) and whether withheld points stay.
  std::vector<int> classes;
  bool keep_withheld{false};
  //! kFile meshes: the file's up axis (terrain::LoadOptions::up_axis).
  terrain::UpAxis up_axis{terrain::UpAxis::kAuto};
  //! kFile: the grid's CRS (`t_srs`; unknown: the input's if metric, else its UTM zone), the input's
  //! CRS when the file has none (`s_srs`), and the kernel that resamples rasters (`resample`).
  grid::Crs target_crs;
  grid::Crs source_crs;
  terrain::Resample resample{terrain::Resample::kBilinear};
};

//! The replay rendered after the simulation (`render:` in a scene file).
struct RenderSettings {
  bool enabled{true};
  //! One frame sequence per camera, in frames/<camera>/.
  std::vector<render::CameraMode> cameras{render::CameraMode::kChase};
  //! Render every K-th simulation step.
  int every{5};
  //! Refuse to render more frames than this per camera (raise `every` or this).
  int max_frames{2000};
  int width_px{960};
  int height_px{540};
  int msaa_samples{4};
  //! Anti-alias by edge smoothing instead of multisampling (render::RenderParams::fxaa).
  bool fxaa{false};
  render::ColorLayer layer{render::ColorLayer::kElevation};
  render::ColorMap colormap{render::ColorMap::kViridis};
  double z_scale{1.0};
  //! Vehicle model (absolute path); empty: the shipped rover.
  std::string vehicle_model;
  //! Also render summary.png: the whole run from above.
  bool summary{true};
};

/**
 * Everything one run needs: the ground, the start and goal, the moving obstacles, the vehicle,
 * planner, APF and safety parameters, and the replay. Build one in code or read it from a scene
 * file (load_scene); SceneRunner runs it.
 */
struct Scene {
  //! The scene file ("" when built in code); recorded in run.json.
  std::string path;
  //! Shown in reports and suite tables; defaults to the file's stem.
  std::string name{"scene"};
  TerrainSource terrain;
  //! Start, goal, heading and moving obstacles; the grid and layers are filled by SceneRunner.
  planning::SimulationScene setup;
  planning::SimulationParams params;
  //! The fixed camera (`camera:`), used by render::CameraMode::kFixed.
  std::optional<run::CameraPose> camera;
  RenderSettings render;
};

/**
 * Reads a scene file (docs/running.md, "Scene files"). Unknown keys, wrong types and missing required
 * keys are ErrorCode::kParse errors naming the file, the key and its line; paths in the file are
 * relative to the file's folder. Loads no terrain (SceneRunner does).
 */
Expected<Scene> load_scene(const std::string& path, const SceneLimits& limits = {});

/**
 * The same from text: `source_name` names it in errors and `base_dir` resolves its relative paths.
 */
Expected<Scene> parse_scene(const std::string& yaml_text, const std::string& source_name, const std::string& base_dir,
                            const SceneLimits& limits = {});

}  // namespace ridgeline::pipeline
