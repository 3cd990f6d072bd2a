#include "ridgeline/pipeline/SceneRunner.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <future>
#include <optional>
#include <set>
#include <sstream>
#include <system_error>

#include "RunOutputs.hpp"
#include "SceneYaml.hpp"
#include "ridgeline/grid/AtomicFile.hpp"
#include "ridgeline/grid/Units.hpp"
#include "ridgeline/pipeline/CrsJson.hpp"
#include "ridgeline/pipeline/VehicleModel.hpp"
#include "ridgeline/render/Replay.hpp"
#include "ridgeline/render/ReplayRenderer.hpp"
#include "ridgeline/render/TerrainFigures.hpp"
#include "ridgeline/report/RunReport.hpp"
#include "ridgeline/run/RunRecord.hpp"
#include "ridgeline/terrain/EsriAscii.hpp"
#include "ridgeline/terrain/GridDirectory.hpp"
#include "ridgeline/terrain/OccupancyMap.hpp"
#include "ridgeline/terrain/Rasterize.hpp"
#include "ridgeline/terrain/RouteIo.hpp"
#include "ridgeline/terrain/TerrainIo.hpp"

namespace ridgeline::pipeline {

using render::draw_layer;
using render::LayerFigure;
using render::LayerStyle;

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

}  // namespace

Expected<GroundMap> load_grid_directory(const std::string& dir, std::size_t max_cells,
                                        const std::vector<std::string>& layer_names) {
  Expected<terrain::GridDirectory> read = terrain::read_grid_directory(dir, max_cells, layer_names);
  if (!read) {
    return read.error();
  }
  GroundMap ground;
  ground.input_kind = "grid directory";
  ground.cost = std::move(read->cost);
  ground.layers = std::move(read->layers);
  ground.input_samples = ground.cost.cost.size();
  return ground;
}

namespace {

Status add_layer(GroundMap& ground, const std::string& path, const char* name, const std::string& map_path) {
  if (path.empty()) {
    return {};
  }
  Expected<grid::Raster> r = terrain::read_esri_ascii(path);
  if (!r) {
    return r.error();
  }
  const auto& geo = ground.cost.geometry;
  if (r->geometry.width != geo.width || r->geometry.height != geo.height ||
      std::abs(r->geometry.resolution_m - geo.resolution_m) > 1e-9 * geo.resolution_m ||
      (r->geometry.origin_m - geo.origin_m).norm() > 1e-6 * geo.resolution_m) {
    return Error{ErrorCode::kParse, path + ": the " + std::string(name) + " grid (" +
                                        std::to_string(r->geometry.width) + "x" + std::to_string(r->geometry.height) +
                                        ") does not match the map " + map_path + " (" + std::to_string(geo.width) +
                                        "x" + std::to_string(geo.height) + ", same cell size and origin required)"};
  }
  ground.layers.add(name, std::move(r->values));
  return {};
}

GroundMap from_terrain_map(terrain::TerrainMap map) {
  GroundMap ground;
  ground.cost = std::move(map.traversability.cost);
  ground.layers = std::move(map.grid);
  ground.input_kind = map.input_kind;
  ground.input_samples = map.input_samples;
  ground.timings = std::move(map.timings);
  return ground;
}

double polyline_length(const std::vector<planning::Position>& ps) {
  double length = 0.0;
  for (std::size_t i = 1; i < ps.size(); ++i) {
    length += (ps[i] - ps[i - 1]).norm();
  }
  return length;
}

// Largest |value| of a layer under the driven route (NaN when the layer is missing or unknown).
double max_along_route(const GroundMap& ground, const char* layer, const planning::SimulationResult& r) {
  if (!ground.layers.has(layer)) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  const auto& values = ground.layers.layer(layer);
  const auto& geo = ground.layers.geometry();
  double worst = std::numeric_limits<double>::quiet_NaN();
  for (const auto& row : r.trajectory) {
    const grid::Index c = geo.cell_at(row.state.position);
    if (!geo.contains(c)) {
      continue;
    }
    const double v = std::abs(values[geo.linear(c)]);
    if (std::isfinite(v) && !(v <= worst)) {
      worst = v;
    }
  }
  return worst;
}

// Pitch, roll and energy along the driven trajectory, sampled between consecutive states on the
// bilinear elevation; roll from the elevation half a cell either side of the direction of travel.
void driven_terms(const GroundMap& ground, const planning::VehicleParams& vehicle, const planning::SimulationResult& r,
                  RunOutcome& outcome) {
  if (!ground.layers.has("elevation")) {
    return;
  }
  constexpr double kDeg = kRadToDeg;
  const planning::TerrainSampler sampler(ground.layers);
  const double h = 0.5 * ground.layers.geometry().resolution_m;
  outcome.max_pitch_deg = 0.0;
  outcome.max_roll_deg = 0.0;
  outcome.energy_j = 0.0;
  outcome.pitch_deg.assign(r.trajectory.size(), 0.0);
  outcome.roll_deg.assign(r.trajectory.size(), 0.0);
  for (std::size_t i = 1; i < r.trajectory.size(); ++i) {
    const planning::Position a = r.trajectory[i - 1].state.position;
    const planning::Position b = r.trajectory[i].state.position;
    const double length = (b - a).norm();
    if (!(length > 1e-9)) {  // standing: the last move's attitude
      outcome.pitch_deg[i] = outcome.pitch_deg[i - 1];
      outcome.roll_deg[i] = outcome.roll_deg[i - 1];
      continue;
    }
    const double dz = sampler.elevation_m(b) - sampler.elevation_m(a);
    const planning::Position n = planning::Position(a.y() - b.y(), b.x() - a.x()) / length;
    const planning::Position mid = 0.5 * (a + b);
    const double across = (sampler.elevation_m(mid + h * n) - sampler.elevation_m(mid - h * n)) / (2.0 * h);
    outcome.pitch_deg[i] = std::atan(dz / length) * kDeg;
    outcome.roll_deg[i] = std::atan(std::abs(across)) * kDeg;
    outcome.max_pitch_deg = std::max(outcome.max_pitch_deg, std::abs(outcome.pitch_deg[i]));
    outcome.max_roll_deg = std::max(outcome.max_roll_deg, outcome.roll_deg[i]);
    outcome.energy_j += planning::move_energy_j(length, dz, vehicle);
  }
  if (outcome.pitch_deg.size() > 1) {
    outcome.pitch_deg[0] = outcome.pitch_deg[1];
    outcome.roll_deg[0] = outcome.roll_deg[1];
  }
}

constexpr const char* kStagingPrefix = ".ridgeline-partial-";

// The first 8 characters of the kernel's boot id ("" when unknown).
std::string boot_id() {
  std::ifstream in("/proc/sys/kernel/random/boot_id");
  std::string id;
  std::getline(in, id);
  return id.substr(0, std::min<std::size_t>(8, id.size()));
}

// The start time of process `pid` in clock ticks since boot (field 22 of /proc/PID/stat), or ""
// when there is no such process.
std::string start_time(long pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string stat;
  std::getline(in, stat);
  const std::size_t comm_end = stat.rfind(')');  // the command name may hold spaces
  if (comm_end == std::string::npos) {
    return "";
  }
  std::istringstream fields(stat.substr(comm_end + 2));
  std::string field;
  for (int i = 3; i <= 22 && fields >> field; ++i) {
  }
  return field;
}

// The staging folder names the process that owns it (boot, pid, start time) and that process holds
// flock() on it while alive. A folder is its owner's leftover when the lock is free and its owner is
// gone: another boot, no such pid, or a pid reused by a later process. Old names
// (.ridgeline-partial-PID-N) count as dead when their pid is gone.
bool owner_is_gone(const fs::path& folder) {
  const std::string name = folder.filename().string().substr(std::strlen(kStagingPrefix));
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) {
    return false;
  }
  const bool unlocked = ::flock(fd, LOCK_EX | LOCK_NB) == 0;
  ::close(fd);
  if (!unlocked) {
    return false;
  }
  std::vector<std::string> parts;
  std::istringstream in(name);
  for (std::string part; std::getline(in, part, '-');) {
    parts.push_back(part);
  }
  char* end = nullptr;
  if (parts.size() == 2) {
    const long pid = std::strtol(parts[0].c_str(), &end, 10);
    return *end == '\0' && pid > 0 && start_time(pid).empty();
  }
  if (parts.size() != 4) {
    return false;  // not a name ridgeline makes: leave it
  }
  const long pid = std::strtol(parts[1].c_str(), &end, 10);
  if (*end != '\0' || pid <= 0) {
    return false;
  }
  return parts[0] != boot_id() || start_time(pid) != parts[2];
}

// The hidden folder a run is staged in (`.ridgeline-partial-BOOT-PID-START-N`, locked while the
// run lives), removed unless committed. Creating one removes the folders of dead runs.
class Staging {
 public:
  explicit Staging(const std::string& out_dir) : out_(out_dir) {
    static std::atomic<int> counter{0};
    dir_ = out_ / (kStagingPrefix + boot_id() + "-" + std::to_string(::getpid()) + "-" + start_time(::getpid()) + "-" +
                   std::to_string(counter++));
  }
  ~Staging() {
    if (!committed_) {
      std::error_code ec;
      fs::remove_all(dir_, ec);
    }
    if (lock_fd_ >= 0) {
      ::close(lock_fd_);
    }
  }
  Staging(const Staging&) = delete;
  Staging& operator=(const Staging&) = delete;

  Status create() {
    std::error_code ec;
    fs::create_directories(out_, ec);
    if (ec || !fs::is_directory(out_)) {
      return Error{ErrorCode::kIo, out_.string() + ": cannot create the run directory" +
                                       (ec ? ": " + ec.message() : std::string(": not a directory"))};
    }
    remove_dead_stagings();
    fs::create_directories(dir_ / "grid", ec);
    if (ec) {
      return Error{ErrorCode::kIo, dir_.string() + ": cannot create: " + ec.message()};
    }
    lock_fd_ = ::open(dir_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (lock_fd_ < 0 || ::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
      return Error{ErrorCode::kIo, dir_.string() + ": cannot lock the staging folder: " + std::strerror(errno)};
    }
    return {};
  }
  std::string path(const std::string& relative) const { return (dir_ / relative).string(); }
  const fs::path& dir() const { return dir_; }

  //! The staged files, relative to the staging folder, sorted.
  std::vector<std::string> files() const {
    std::vector<std::string> files;
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(dir_, ec); !ec && it != fs::recursive_directory_iterator();
         it.increment(ec)) {
      if (it->is_regular_file(ec)) {
        files.push_back(it->path().lexically_relative(dir_).generic_string());
      }
    }
    std::sort(files.begin(), files.end());
    return files;
  }

  //! Moves every staged file into the run directory, replacing only the files of the same names,
  //! and removes the run files (is_run_output) of a previous run that this one did not write. The
  //! old run.json goes first and the new one comes last, so the directory never looks complete
  //! while it holds parts of two runs.
  Status commit() {
    const std::vector<std::string> staged = files();
    std::error_code ec;
    fs::remove(out_ / "run.json", ec);
    for (int pass = 0; pass < 2; ++pass) {
      for (const std::string& relative : staged) {
        if ((relative == "run.json") != (pass == 1)) {
          continue;
        }
        const fs::path target = out_ / relative;
        fs::create_directories(target.parent_path(), ec);
        fs::rename(dir_ / relative, target, ec);
        if (ec) {
          return Error{ErrorCode::kIo, target.string() + ": cannot move the run's output into place: " + ec.message()};
        }
      }
      if (pass == 0) {
        remove_stale(staged);
      }
    }
    committed_ = true;
    fs::remove_all(dir_, ec);
    return {};
  }

 private:
  void remove_dead_stagings() const {
    std::error_code ec;
    std::vector<fs::path> dead;
    for (const auto& entry : fs::directory_iterator(out_, ec)) {
      if (entry.path().filename().string().rfind(kStagingPrefix, 0) == 0 && entry.is_directory(ec) &&
          owner_is_gone(entry.path())) {
        dead.push_back(entry.path());
      }
    }
    for (const fs::path& folder : dead) {
      fs::remove_all(folder, ec);
    }
  }

  // Removes the run files of out_ not in `written` (and run folders left empty); nothing else.
  void remove_stale(const std::vector<std::string>& written) const {
    std::error_code ec;
    std::vector<fs::path> stale;
    std::vector<fs::path> folders;
    for (auto it = fs::recursive_directory_iterator(out_, ec); !ec && it != fs::recursive_directory_iterator();
         it.increment(ec)) {
      const std::string relative = it->path().lexically_relative(out_).generic_string();
      if (it->is_directory(ec) && !it->is_symlink(ec)) {
        if (is_run_output_folder(relative)) {
          folders.push_back(it->path());
        } else {
          it.disable_recursion_pending();  // the staging folders and the user's own
        }
      } else if (is_run_output(relative) && !std::binary_search(written.begin(), written.end(), relative)) {
        stale.push_back(it->path());
      }
    }
    for (const fs::path& file : stale) {
      fs::remove(file, ec);
    }
    for (auto it = folders.rbegin(); it != folders.rend(); ++it) {
      if (fs::is_empty(*it, ec)) {
        fs::remove(*it, ec);
      }
    }
  }

  fs::path out_;
  fs::path dir_;
  int lock_fd_{-1};
  bool committed_{false};
};

// An Error when writing the run directory `out_dir` would replace or remove one of the scene's
// inputs: a file of a run's own names there, or a grid directory the run writes into.
Status check_inputs_outside_outputs(const Scene& scene, const std::string& out_dir) {
  std::error_code ec;
  const fs::path out = fs::weakly_canonical(out_dir, ec);
  const std::vector<std::pair<std::string, const char*>> inputs = {{scene.path, "scene file"},
                                                                   {scene.terrain.path, "map or terrain file"},
                                                                   {scene.terrain.elevation_path, "elevation grid"},
                                                                   {scene.terrain.slope_path, "slope grid"},
                                                                   {scene.terrain.vehicle_path, "vehicle file"},
                                                                   {scene.render.vehicle_model, "vehicle model"}};
  for (const auto& [input, what] : inputs) {
    if (input.empty()) {
      continue;
    }
    const std::string relative = fs::weakly_canonical(input, ec).lexically_relative(out).generic_string();
    if (!relative.empty() && relative.rfind("..", 0) != 0 &&
        (is_run_output(relative) || is_run_output_folder(relative))) {
      return Error{ErrorCode::kParse, out_dir + ": the run directory would overwrite the scene's " + what + " " +
                                          input + "; choose another output directory"};
    }
  }
  return {};
}

// run.json: the record's keys (run::run_json_record_keys, read back by run::read_run_record) and
// what the pipeline adds: the rest of the metrics, the terrain, timings and every parameter.
nlohmann::json run_json(const Scene& scene, const GroundMap& ground, const RunOutcome& outcome,
                        const std::vector<std::string>& files = {}) {
  const auto& r = outcome.result;
  const auto& m = r.metrics;
  const auto& p = scene.params;
  run::RunRecord record;
  record.status = planning::to_string(m.status);
  record.time_to_goal_s = m.time_to_goal_s;  // < 0 unless reached: null in run.json
  record.path_length_m = m.path_length_m;
  record.replan_count = m.replans;
  record.dt_s = p.dt_s;
  record.start_m = scene.setup.start;
  record.goal_m = scene.setup.goal;
  record.vehicle.length_m = p.vehicle.length_m;
  record.vehicle.width_m = p.vehicle.width_m;
  record.vehicle.footprint_radius_m = p.vehicle.footprint_radius_m;
  record.vehicle.max_speed_mps = p.vehicle.max_speed_mps;
  record.vehicle.max_accel_mps2 = p.vehicle.max_accel_mps2;
  record.vehicle.max_turn_rate_degps = p.vehicle.max_turn_rate_radps * kRadToDeg;
  record.scene_path = scene.path;
  record.fixed_camera = scene.camera;
  record.files = files;
  nlohmann::json j = nlohmann::json::parse(run::run_json_record_keys(record));
  j["name"] = scene.name;
  j["reason"] = m.reason;
  j["time_s"] = m.time_s;
  j["path_length_3d_m"] = m.path_length_3d_m;
  j["astar_length_m"] = outcome.astar_length_m;
  j["min_clearance_static_m"] = finite_or_null(m.min_clearance_static_m);
  j["min_clearance_moving_m"] = finite_or_null(m.min_clearance_moving_m);
  j["static_margin_m"] = p.safety.static_margin_m;
  j["moving_margin_m"] = p.safety.moving_margin_m;
  j["max_slope_deg"] = finite_or_null(outcome.max_slope_deg);
  j["max_step_m"] = finite_or_null(outcome.max_step_m);
  j["max_pitch_deg"] = finite_or_null(outcome.max_pitch_deg);
  j["max_roll_deg"] = finite_or_null(outcome.max_roll_deg);
  j["energy_j"] = finite_or_null(outcome.energy_j);
  j["margin_violations"] = m.margin_violations;
  j["local_minima"] = m.local_minima;
  j["filter_overrides"] = m.filter_overrides;
  j["filter_unsafe_steps"] = m.filter_unsafe_steps;
  j["unforeseen_violations"] = m.unforeseen_violations;
  j["steps"] = m.steps;
  j["step_compute_us"] = m.step_compute_us;
  j["step_compute_max_us"] = m.step_compute_max_us;
  j["frames"] = outcome.frames;
  j["crs"] = crs_json(ground.cost.geometry.crs);
  j["mode"] = planning::to_string(p.mode);
  j["apf_variant"] = planning::to_string(p.apf.variant);
  j["algorithm"] = planning::to_string(p.search.algorithm);
  j["moving_obstacles"] = static_cast<int>(scene.setup.moving_obstacles.size());
  j["map"] = scene.terrain.path;
  const auto& geo = ground.cost.geometry;
  j["terrain"] = {{"source", to_string(scene.terrain.kind)},
                  {"input_kind", ground.input_kind},
                  {"input_samples", ground.input_samples},
                  {"cell_m", geo.resolution_m},
                  {"width", geo.width},
                  {"height", geo.height},
                  {"origin_m", {geo.origin_m.x(), geo.origin_m.y()}}};
  nlohmann::json timings = nlohmann::json::object();
  for (const auto& t : outcome.timings) {
    timings[t.stage] = t.seconds;
  }
  j["timings"] = timings;
  j["parameters"] = scene_parameters(scene);
  return j;
}

// The layers written to grid/ and how their figures are drawn.
struct LayerOutput {
  const char* name;
  LayerFigure style;
};

}  // namespace

terrain::TraversabilityParams ground_traversability(const Scene& scene) {
  terrain::TraversabilityParams t = scene.terrain.traversability;
  t.footprint_radius_m = 0.0;
  t.safety_margin_m = 0.0;
  return t;
}

Expected<GroundMap> load_ground(const TerrainSource& source, const grid::ProgressCallback& progress) {
  const auto t0 = Clock::now();
  if (source.kind == TerrainSourceKind::kMap) {
    Expected<GroundMap> ground = Error{ErrorCode::kIo, ""};
    std::error_code ec;
    if (fs::is_directory(source.path, ec)) {
      ground = load_grid_directory(source.path);
    } else {
      Expected<grid::CostGrid> cost = terrain::load_planning_map(source.path);
      if (!cost) {
        return cost.error();
      }
      GroundMap g;
      g.cost = std::move(*cost);
      g.layers = grid::LayeredGrid(g.cost.geometry);
      g.input_kind = "occupancy map";
      g.input_samples = g.cost.cost.size();
      ground = std::move(g);
    }
    if (!ground) {
      return ground.error();
    }
    for (auto [path, name] : {std::pair<const std::string*, const char*>{&source.elevation_path, "elevation"},
                              std::pair<const std::string*, const char*>{&source.slope_path, "slope"}}) {
      if (Status s = add_layer(*ground, *path, name, source.path); !s) {
        return s.error();
      }
    }
    ground->timings.push_back({"read", seconds_since(t0)});
    return ground;
  }
  terrain::PipelineParams params;
  params.vehicle = source.traversability;
  params.max_cells = source.max_cells;
  params.max_points = source.max_points;
  params.import_timeout_s = source.import_timeout_s;
  params.classes = source.classes;
  params.keep_withheld = source.keep_withheld;
  params.up_axis = source.up_axis;
  params.target_crs = source.target_crs;
  params.source_crs = source.source_crs;
  params.resample = source.resample;
  params.octree_resolution_m = source.octree_m;
  params.progress = progress;
  if (source.kind == TerrainSourceKind::kGenerator) {
    params.cell_size_m = source.cell_m > 0.0 ? source.cell_m : 0.5;
    if (progress && !progress("generate", 0.0)) {
      return Error{ErrorCode::kCancelled, "terrain generation cancelled"};
    }
    const terrain::PointCloud cloud = terrain::SyntheticTerrain(source.generator).point_cloud();
    const double generate_s = seconds_since(t0);
    Expected<terrain::TerrainMap> map = terrain::build_terrain_map(cloud, params);
    if (!map) {
      return map.error();
    }
    GroundMap ground = from_terrain_map(std::move(*map));
    ground.input_kind = "generated point cloud";
    ground.timings.insert(ground.timings.begin(), {"generate", generate_s});
    return ground;
  }
  Expected<terrain::TerrainKind> kind = terrain::terrain_kind_of(source.path);
  if (!kind) {
    return kind.error();
  }
  params.cell_size_m = source.cell_m;
  if (!(params.cell_size_m > 0.0) &&
      (*kind == terrain::TerrainKind::kPointCloud || *kind == terrain::TerrainKind::kMesh)) {
    params.cell_size_m = 0.5;
  }
  Expected<terrain::TerrainMap> map = terrain::build_terrain_map(source.path, params);
  if (!map) {
    return map.error();
  }
  return from_terrain_map(std::move(*map));
}

SceneRunner::SceneRunner(Scene scene) : scene_(std::move(scene)) {}

Status SceneRunner::setup(const grid::ProgressCallback& progress) {
  if (ground_) {
    return {};
  }
  TerrainSource source = scene_.terrain;
  source.traversability = ground_traversability(scene_);
  Expected<GroundMap> ground = load_ground(source, progress);
  if (!ground) {
    return ground.error();
  }
  ground_ = std::make_shared<const GroundMap>(std::move(*ground));
  return {};
}

void SceneRunner::set_ground(std::shared_ptr<const GroundMap> ground) { ground_ = std::move(ground); }

Expected<RunOutcome> SceneRunner::run(const RunOptions& options) {
  const std::string who = scene_.path.empty() ? scene_.name : scene_.path;
  bool past_deadline = false;
  auto cancelled = [&options, &past_deadline] {
    if (options.deadline != Clock::time_point::max() && Clock::now() > options.deadline) {
      past_deadline = true;
    }
    return past_deadline || (options.cancel != nullptr && options.cancel->load());
  };
  auto log = [&options](const std::string& line) {
    if (options.log) {
      options.log(line);
    }
  };
  const Error cancelled_error{ErrorCode::kCancelled, who + ": interrupted"};
  const Error deadline_error{ErrorCode::kLimitExceeded, who + ": stopped at its wall-time limit", "wall_time"};
  auto stop_error = [&] { return past_deadline ? deadline_error : cancelled_error; };
  if (!options.out_dir.empty()) {
    if (Status s = check_inputs_outside_outputs(scene_, options.out_dir); !s) {
      return s.error();
    }
  }
  RunOutcome outcome;
  if (!ground_) {
    const auto t0 = Clock::now();
    Status s = setup([&cancelled](const char*, double) { return !cancelled(); });
    if (!s) {
      return past_deadline ? deadline_error : s.error();  // setup's own kCancelled otherwise
    }
    const auto& geo = ground_->cost.geometry;
    char line[200];
    std::snprintf(line, sizeof line, "terrain: %s, %zu samples -> %d x %d cells of %.2f m in %.2f s",
                  ground_->input_kind.c_str(), ground_->input_samples, geo.width, geo.height, geo.resolution_m,
                  seconds_since(t0));
    log(line);
  }
  for (const auto& t : ground_->timings) {
    outcome.timings.push_back({"terrain." + t.stage, t.seconds});
  }
  if (cancelled()) {
    return stop_error();
  }

  // Simulate.
  auto t0 = Clock::now();
  planning::SimulationScene setup = scene_.setup;
  setup.grid = ground_->cost;
  setup.layers = ground_->layers;
  auto created = planning::Simulation::create(std::move(setup), scene_.params);
  if (!created) {
    // What Simulation::create refuses in a scene read from a file (a start in an obstacle) is that
    // file's content: bad input (kParse), named by its keys. A scene built in code keeps the
    // library's kInvalidArgument, and any other code (a limit) is kept as it is.
    Error error = created.error();
    if (!scene_.path.empty() && error.code == ErrorCode::kInvalidArgument) {
      error.code = ErrorCode::kParse;
    }
    error.message = (scene_.path.empty() ? scene_.name : scene_.path) + ": " + in_scene_keys(error.message);
    return error;
  }
  planning::Simulation sim = std::move(*created);
  while (sim.step()) {
    if (cancelled()) {
      return stop_error();
    }
  }
  outcome.result = sim.run();
  outcome.timings.push_back({"simulate", seconds_since(t0)});
  const auto& r = outcome.result;
  outcome.astar_length_m = polyline_length(r.plan.path);
  outcome.max_slope_deg = max_along_route(*ground_, grid::layers::kSlope, r);
  outcome.max_step_m = max_along_route(*ground_, grid::layers::kStep, r);
  driven_terms(*ground_, scene_.params.vehicle, r, outcome);
  {
    char line[200];
    std::snprintf(line, sizeof line, "simulate: %s after %.1f s simulated (%d steps, %d replans) in %.2f s",
                  planning::to_string(r.metrics.status), r.metrics.time_s, r.metrics.steps, r.metrics.replans,
                  seconds_since(t0));
    log(line);
  }
  if (options.out_dir.empty()) {
    return outcome;
  }

  // Write the run directory, staged.
  t0 = Clock::now();
  Staging stage(options.out_dir);
  if (Status s = stage.create(); !s) {
    return s.error();
  }
  auto write = [&](const std::string& relative, const std::string& text) -> Status {
    outcome.files.push_back(relative);
    return write_file_atomically(stage.path(relative), text);
  };
  auto write_png = [&](const std::string& relative, const raster::Image& image) -> Status {
    outcome.files.push_back(relative);
    return raster::write_png(stage.path(relative), image);
  };
  auto write_asc = [&](const std::string& relative, const grid::Raster& raster) -> Status {
    outcome.files.push_back(relative);
    return terrain::write_esri_ascii(stage.path(relative), raster);
  };
  const auto& geo = ground_->cost.geometry;
  Expected<PlanDocument> plan = plan_document(scene_, ground_->cost, ground_->layers, r);
  if (!plan) {
    return plan.error();
  }
  Expected<terrain::Route> route = run_route(*plan, ground_->layers, r);
  if (!route) {
    return route.error();
  }
  outcome.files.push_back("route.geojson");
  // One at a time, with the interrupt polled between them: obstacles.csv alone can be a gigabyte.
  const std::function<Status()> writes[] = {
      [&] { return write("trajectory.csv", trajectory_csv(r, outcome.pitch_deg, outcome.roll_deg)); },
      [&] { return write("obstacles.csv", obstacles_csv(r)); },
      [&] { return write("events.json", run::events_json(run_events(r))); },
      [&] { return write("plan.json", plan_json_text(*plan)); },
      [&] { return terrain::write_route(stage.path("route.geojson"), *route); },
      [&] { return write_asc("grid/cost.asc", cost_raster(ground_->cost)); },
      [&] { return write_png("run.png", run_figure(scene_, ground_->cost, r)); }};
  for (const auto& write_one : writes) {
    if (cancelled()) {
      return stop_error();
    }
    if (Status s = write_one(); !s) {
      return s.error();
    }
  }
  const auto& tr = scene_.terrain.traversability;
  const double max_step = std::max(tr.max_rise_m, tr.max_drop_m);
  const std::vector<LayerOutput> layers = {
      {"elevation", {"elevation [m]", LayerStyle::kElevation, NAN, NAN}},
      {"slope", {"slope [deg]", LayerStyle::kSequential, 0.0, tr.max_slope_deg}},
      {"roughness", {"roughness [m]", LayerStyle::kSequential, 0.0, tr.max_roughness_m}},
      {"step", {"step [m] (+ rise, - drop)", LayerStyle::kDiverging, -max_step, max_step}},
      {"gully", {"gully depth [m]", LayerStyle::kSequential, 0.0, tr.max_gully_depth_m}},
  };
  const std::vector<float> no_elevation;
  const std::vector<float>& elevation =
      ground_->layers.has("elevation") ? ground_->layers.layer("elevation") : no_elevation;
  for (const LayerOutput& layer : layers) {
    if (!ground_->layers.has(layer.name)) {
      continue;
    }
    if (cancelled()) {
      return stop_error();
    }
    const auto& values = ground_->layers.layer(layer.name);
    const std::string base = std::string("grid/") + layer.name;
    if (Status s = write_asc(base + ".asc", grid::Raster{geo, values}); !s) {
      return s.error();
    }
    if (Status s = write_png(base + ".png", draw_layer(geo, values, elevation, layer.style)); !s) {
      return s.error();
    }
  }
  if (Status s = write_png("grid/cost.png", draw_layer(geo, ground_->cost.cost, elevation,
                                                       {"cost (lethal black)", LayerStyle::kCost, 0.0, 1.0}));
      !s) {
    return s.error();
  }
  outcome.timings.push_back({"write", seconds_since(t0)});
  // run.json now (the renderer reads the run back from the staged directory), again at the end.
  if (Status s = write("run.json", json_text(run_json(scene_, *ground_, outcome), 2) + "\n"); !s) {
    return s.error();
  }
  if (cancelled()) {
    return stop_error();
  }

  // Render the replay.
  if (options.render && scene_.render.enabled) {
    t0 = Clock::now();
    const RenderSettings& rs = scene_.render;
    Expected<run::RunRecord> run = run::read_run_record(stage.dir().string());
    if (!run) {
      return run.error();
    }
    render::RenderParams params;
    params.width_px = rs.width_px;
    params.height_px = rs.height_px;
    params.msaa_samples = rs.msaa_samples;
    params.fxaa = rs.fxaa;
    params.layer = rs.layer;
    params.colormap = rs.colormap;
    params.z_scale = rs.z_scale;
    Expected<std::shared_ptr<const TriangleMesh>> model = load_vehicle_model(rs.vehicle_model);
    if (!model) {
      return model.error();
    }
    params.vehicle_model = std::move(*model);
    Expected<std::unique_ptr<render::ReplayRenderer>> renderer = render::ReplayRenderer::create(*run, params);
    if (!renderer) {
      return renderer.error();
    }
    const std::size_t every = static_cast<std::size_t>(rs.every);
    const std::size_t per_camera = render::replay_frame_count((*renderer)->step_count(), every);
    if (per_camera > static_cast<std::size_t>(rs.max_frames)) {
      return Error{ErrorCode::kLimitExceeded,
                   (scene_.path.empty() ? scene_.name : scene_.path) + ": the replay needs " +
                       std::to_string(per_camera) + " frames per camera, over render.max_frames " +
                       std::to_string(rs.max_frames) + " (raise render.every or render.max_frames)"};
    }
    for (render::CameraMode mode : rs.cameras) {
      render::CameraParams camera;
      camera.mode = mode;
      camera.fixed = scene_.camera;
      const std::string name = render::to_string(mode);
      const std::string dir = "frames/" + name;
      std::error_code ec;
      fs::create_directories(stage.path(dir), ec);
      if (ec) {
        return Error{ErrorCode::kIo, stage.path(dir) + ": cannot create: " + ec.message()};
      }
      render::ReplayFramesParams frames_params;
      frames_params.dir = stage.path(dir);
      frames_params.every = every;
      Expected<render::ReplayFrames> frames = render::render_replay_frames(
          **renderer, *run, camera, frames_params, [&](std::size_t, std::size_t) { return !cancelled(); });
      if (!frames) {
        return frames.error();
      }
      if (frames->stopped) {
        return stop_error();
      }
      outcome.frames += frames->frames;
      outcome.files.push_back(dir + "/frames.csv");
      char line[160];
      std::snprintf(line, sizeof line, "render: %zu frames from the %s camera in %s/", frames->frames, name.c_str(),
                    dir.c_str());
      log(line);
    }
    if (rs.summary) {
      render::CameraParams top;
      top.mode = render::CameraMode::kTop;
      Expected<raster::Image> summary = (*renderer)->render_summary(top);
      if (!summary) {
        return summary.error();
      }
      if (Status s = write_png("summary.png", *summary); !s) {
        return s.error();
      }
    }
    outcome.timings.push_back({"render", seconds_since(t0)});
  }
  if (cancelled()) {
    return stop_error();
  }
  // The final run.json lists every file of the run: readers take those and ignore anything else.
  std::vector<std::string> files = stage.files();
  files.push_back("run.json");
  if (options.report) {
    files.push_back("report.html");
  }
  std::sort(files.begin(), files.end());
  files.erase(std::unique(files.begin(), files.end()), files.end());
  const nlohmann::json final_json = run_json(scene_, *ground_, outcome, files);
  if (Status s = write_file_atomically(stage.path("run.json"), json_text(final_json, 2) + "\n"); !s) {
    return s.error();
  }
  if (options.report) {
    t0 = Clock::now();
    report::ReportParams report_params;
    report_params.run_dir_name = options.out_dir;  // not the staging folder it is written in
    if (Status s = report::write_run_report(stage.dir().string(), report_params); !s) {
      return s.error();
    }
    outcome.files.push_back("report.html");
    outcome.timings.push_back({"report", seconds_since(t0)});  // after run.json, which the report shows
    log("report: report.html");
  }
  if (Status s = stage.commit(); !s) {
    return s.error();
  }
  return outcome;
}

}  // namespace ridgeline::pipeline
