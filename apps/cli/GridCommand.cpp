// `ridgeline grid`: terrain file -> layers, cost grid, figures and a JSON summary.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <mutex>
#include <thread>

#include "cli/Checks.hpp"
#include "cli/Cli.hpp"
#include "cli/JsonText.hpp"
#include "cli/Limits.hpp"
#include "cli/TerrainProgress.hpp"
#include "cli/VehicleConfig.hpp"
#include "ridgeline/grid/AtomicFile.hpp"
#include "ridgeline/pipeline/CrsJson.hpp"
#include "ridgeline/render/TerrainFigures.hpp"
#include "ridgeline/terrain/EsriAscii.hpp"
#include "ridgeline/terrain/Georeference.hpp"
#include "ridgeline/terrain/OccupancyMap.hpp"
#include "ridgeline/terrain/TerrainIo.hpp"
#include "ridgeline/terrain/TerrainPipeline.hpp"

namespace ridgeline::cli {
namespace {

using render::draw_layer;
using render::draw_terrain_plan;
using render::LayerFigure;
using render::LayerStyle;

struct GridOptions {
  std::string input;
  double cell_m{0.0};
  std::string vehicle;
  std::string out;
  std::string format{"tif"};
  std::string ros_mode{"trinary"};
  bool no_png{false};
  bool quiet{false};
  bool skip_invalid{false};
  std::size_t max_cells{kDefaultMaxCells};
  InputLimits limits;
  std::string crop;
  double voxel_m{0.0};
  std::string outliers;
  bool ground{false};
  double octree_m{0.0};
  std::string extent;
  std::string t_srs;
  std::string s_srs;
  std::string resample{"bilinear"};
  std::string classes;
  bool keep_withheld{false};
  std::string up{"auto"};
};

grid::Crs crs_option(const std::string& text, const char* option) {
  auto crs = terrain::crs_from_user_input(text);
  if (!crs) {
    throw CliError(kExitUsage, std::string(option) + ": " + crs.error().message);
  }
  if (!crs->metric() && std::string(option) == "--t-srs") {
    throw CliError(kExitUsage, std::string(option) + ": the grid's CRS must be projected in metres, not " +
                                   crs->linear_unit + " (" + crs->label() + ")");
  }
  return *crs;
}

}  // namespace

static nlohmann::json resolution_json(const terrain::ResolutionReport& r) {
  auto one = [](const terrain::FeatureResolution& f) {
    return nlohmann::json{{"resolved", f.resolved}, {"source", f.source}, {"reason", f.reason}};
  };
  return {{"slope", one(r.slope)}, {"step", one(r.step)}, {"roughness", one(r.roughness)}, {"gully", one(r.gully)}};
}

namespace {

std::vector<double> parse_numbers(const std::string& text, const std::string& what, std::size_t min_count,
                                  std::size_t max_count) {
  std::vector<double> v;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t comma = text.find(',', pos);
    const std::string item = text.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !std::isfinite(x)) {
      throw CliError(kExitUsage, what + ": expected comma-separated numbers, got '" + text + "'");
    }
    v.push_back(x);
    if (comma == std::string::npos) {
      break;
    }
    pos = comma + 1;
  }
  if (v.size() < min_count || v.size() > max_count) {
    throw CliError(kExitUsage, what + ": expected " + std::to_string(min_count) +
                                   (min_count == max_count ? "" : "-" + std::to_string(max_count)) + " numbers, got '" +
                                   text + "'");
  }
  return v;
}

nlohmann::json vehicle_json(const terrain::TraversabilityParams& p) {
  return {{"safe_slope_deg", p.safe_slope_deg},
          {"max_slope_deg", p.max_slope_deg},
          {"safe_rise_m", p.safe_rise_m},
          {"max_rise_m", p.max_rise_m},
          {"safe_drop_m", p.safe_drop_m},
          {"max_drop_m", p.max_drop_m},
          {"safe_roughness_m", p.safe_roughness_m},
          {"max_roughness_m", p.max_roughness_m},
          {"safe_gully_depth_m", p.safe_gully_depth_m},
          {"max_gully_depth_m", p.max_gully_depth_m},
          {"weights",
           {{"slope", p.slope_weight},
            {"step", p.step_weight},
            {"roughness", p.roughness_weight},
            {"gully", p.gully_weight}}},
          {"footprint_radius_m", p.footprint_radius_m},
          {"clearance_height_m", p.clearance_height_m},
          {"safety_margin_m", p.safety_margin_m},
          {"roughness_radius_m", p.roughness_radius_m},
          {"step_radius_m", p.step_radius_m},
          {"gully_max_width_m", p.gully_max_width_m},
          {"gully_min_depth_m", p.gully_min_depth_m},
          {"hole_fill_radius_m", p.hole_fill_radius_m},
          {"unknown_policy", to_string(p.unknown_policy)},
          {"unknown_cost", p.unknown_cost}};
}

// What the reader said about the input: LAS classes, point spacing and warnings.
struct InputNotes {
  bool cloud{false};
  terrain::ClassCounts classes;
  double spacing_m{NAN};
  std::vector<std::string> warnings;
};

// summary.json's "classes" (LAS clouds) and "point_spacing_m" (clouds), and the readers' warnings.
nlohmann::json input_notes_json(const InputNotes& n, const terrain::PipelineParams& params) {
  nlohmann::json j = nlohmann::json::object();
  if (!n.classes.counts.empty()) {
    nlohmann::json counts = nlohmann::json::object();
    nlohmann::json kept = nlohmann::json::array();
    for (const auto& [c, count] : n.classes.counts) {
      counts[std::to_string(c)] = count;
      const bool keep = params.classes.empty()
                            ? !terrain::is_noise_class(c)
                            : std::find(params.classes.begin(), params.classes.end(), c) != params.classes.end();
      if (keep) {
        kept.push_back(c);
      }
    }
    j["classes"] = {{"counts", counts},
                    {"kept", kept},
                    {"dropped",
                     {{"withheld", n.classes.dropped_withheld},
                      {"noise", n.classes.dropped_noise},
                      {"class", n.classes.dropped_class}}}};
  }
  if (n.cloud) {
    j["point_spacing_m"] = std::isfinite(n.spacing_m) ? nlohmann::json(n.spacing_m) : nlohmann::json(nullptr);
  }
  return j;
}

int run_grid(const GridOptions& o) {
  using Clock = std::chrono::steady_clock;
  if (o.format != "tif" && o.format != "asc" && o.format != "ros") {
    throw CliError(kExitUsage, "--format must be tif, asc or ros, not '" + o.format + "'");
  }
  // ros: the cost grid as map_server's cost.pgm + cost.yaml, the other layers as GeoTIFF.
  const bool ros = o.format == "ros";
  const std::string layer_format = ros ? "tif" : o.format;
  terrain::PipelineParams params;
  params.cell_size_m = o.cell_m;
  params.max_cells = o.max_cells;
  params.max_points = o.limits.max_points;
  params.max_file_bytes = o.limits.max_file_bytes();
  params.import_timeout_s = o.limits.import_timeout_s;
  params.skip_invalid_points = o.skip_invalid;
  if (!o.classes.empty()) {
    for (double c : parse_numbers(o.classes, "--classes", 1, 256)) {
      if (c < 0 || c > 255 || c != std::floor(c)) {
        throw CliError(kExitUsage, "--classes: LAS classes are whole numbers 0-255, got '" + o.classes + "'");
      }
      params.classes.push_back(static_cast<int>(c));
    }
  }
  params.keep_withheld = o.keep_withheld;
  params.up_axis = value_or_exit(terrain::up_axis_from_string(o.up));
  InputNotes notes;
  params.on_cloud = [&notes](const terrain::PointCloud& cloud) {
    notes.cloud = true;
    notes.classes = cloud.classes;
    notes.spacing_m = terrain::median_point_spacing_m(cloud);
    notes.warnings.insert(notes.warnings.end(), cloud.warnings.begin(), cloud.warnings.end());
  };
  params.on_mesh = [&notes](const TriangleMesh& mesh) {
    notes.warnings.insert(notes.warnings.end(), mesh.warnings.begin(), mesh.warnings.end());
  };
  if (!o.vehicle.empty()) {
    params.vehicle = load_vehicle_config(o.vehicle, o.limits.max_yaml_bytes());
  }
  // SIGINT/SIGTERM: the pipeline stops at its next progress report (kCancelled, exit code 130),
  // and the writing below stops before summary.json, the file that marks a complete directory.
  InterruptGuard interrupt_guard;
  params.progress = stderr_progress(o.quiet);
  if (!o.crop.empty()) {
    const auto c = parse_numbers(o.crop, "--crop", 4, 4);
    params.filter.crop = true;
    params.filter.crop_min_m = Eigen::Vector3d(c[0], c[1], -1e300);
    params.filter.crop_max_m = Eigen::Vector3d(c[2], c[3], 1e300);
  }
  params.filter.voxel_size_m = o.voxel_m;
  if (!o.outliers.empty()) {
    const auto k = parse_numbers(o.outliers, "--outliers", 1, 2);
    if (k[0] < 1 || k[0] != std::floor(k[0])) {
      throw CliError(kExitUsage, "--outliers: the neighbour count must be a positive whole number");
    }
    params.filter.outlier_neighbours = static_cast<int>(k[0]);
    if (k.size() > 1) {
      params.filter.outlier_stddev = k[1];
    }
  }
  params.filter.extract_ground = o.ground;
  if (!o.t_srs.empty()) {
    params.target_crs = crs_option(o.t_srs, "--t-srs");
  }
  if (!o.s_srs.empty()) {
    params.source_crs = crs_option(o.s_srs, "--s-srs");
  }
  params.resample = value_or_exit(terrain::resample_from_string(o.resample));
  params.octree_resolution_m = o.octree_m;
  if (!o.extent.empty()) {
    const auto e = parse_numbers(o.extent, "--extent", 4, 4);
    if (!(o.cell_m > 0.0) || !(e[2] > e[0]) || !(e[3] > e[1])) {
      throw CliError(kExitUsage, "--extent X0,Y0,X1,Y1 needs X1 > X0, Y1 > Y0 and --cell");
    }
    params.use_geometry = true;
    params.geometry.origin_m = grid::Position(e[0], e[1]);
    params.geometry.resolution_m = o.cell_m;
    params.geometry.width = static_cast<int>(std::ceil((e[2] - e[0]) / o.cell_m - 1e-9));
    params.geometry.height = static_cast<int>(std::ceil((e[3] - e[1]) / o.cell_m - 1e-9));
  }
  terrain::TerrainMap map = value_or_exit(terrain::build_terrain_map(o.input, params));
  if (!params.classes.empty() && notes.classes.counts.empty()) {
    notes.warnings.push_back(o.input + ": --classes has no effect: the input has no LAS classes");
  }
  for (const std::string& w : notes.warnings) {
    std::fprintf(stderr, "warning: %s\n", w.c_str());
  }
  InterruptGuard::throw_if_interrupted("grid");
  if (!o.quiet) {
    for (const auto& note : map.notes) {
      std::fprintf(stderr, "grid: %s\n", note.c_str());
    }
  }
  for (const auto& warning : map.warnings) {
    std::fprintf(stderr, "grid: warning: %s\n", warning.c_str());
  }
  ensure_directory(o.out);
  // A summary.json from an earlier run would make a half-rewritten directory look complete.
  std::remove((o.out + "/summary.json").c_str());

  const auto t_write = Clock::now();
  const grid::GridGeometry& g = map.grid.geometry();
  // The cost raster follows the run-directory convention: lethal -1, unknown nodata; distances
  // are nodata where no obstacle exists. The writer maps the infinities as it goes: no copies.
  // The distance figure draws them as unknown (LayerFigure::infinite_unknown).
  const double max_step = std::max(params.vehicle.max_rise_m, params.vehicle.max_drop_m);
  struct Output {
    const char* name;
    const std::vector<float>* raster;
    float infinity_as;  // how the raster stores infinite values
    LayerFigure style;
  };
  const std::vector<Output> outputs = {
      {"elevation",
       &map.grid.layer(grid::layers::kElevation),
       INFINITY,
       {"elevation [m]", LayerStyle::kElevation, NAN, NAN}},
      {"slope",
       &map.grid.layer(grid::layers::kSlope),
       INFINITY,
       {"slope [deg]", LayerStyle::kSequential, 0.0, params.vehicle.max_slope_deg}},
      {"roughness",
       &map.grid.layer(grid::layers::kRoughness),
       INFINITY,
       {"roughness [m]", LayerStyle::kSequential, 0.0, params.vehicle.max_roughness_m}},
      {"step",
       &map.grid.layer(grid::layers::kStep),
       INFINITY,
       {"step [m] (+ rise, - drop)", LayerStyle::kDiverging, -max_step, max_step}},
      {"gully",
       &map.grid.layer(grid::layers::kGully),
       INFINITY,
       {"gully depth [m]", LayerStyle::kSequential, 0.0, params.vehicle.max_gully_depth_m}},
      {"cost", &map.traversability.cost.cost, -1.0F, {"cost (lethal black)", LayerStyle::kCost, 0.0, 1.0}},
      {"distance",
       &map.traversability.obstacle_distance_m,
       NAN,
       {"distance to obstacle [m]", LayerStyle::kSequential, NAN, NAN, true}},
  };
  nlohmann::json files = nlohmann::json::array();
  const auto& elevation = map.grid.layer(grid::layers::kElevation);
  // Each layer (raster and figure) is one task; the machine's cores take the tasks in turn (GDAL
  // also compresses each file's tiles on every core). Errors are thrown here, after the threads.
  struct Written {
    std::vector<std::string> files;
    Status status;
  };
  std::vector<Written> written(outputs.size());
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> finished{0};
  std::mutex progress_mutex;
  auto write_layers = [&] {
    for (std::size_t k = next++; k < outputs.size(); k = next++) {
      if (InterruptGuard::interrupted()) {
        return;
      }
      const Output& out = outputs[k];
      Written& w = written[k];
      const std::string base = o.out + "/" + out.name;
      if (ros && std::strcmp(out.name, "cost") == 0) {
        w.status = terrain::write_map_server(
            base + ".yaml", map.traversability.cost,
            o.ros_mode == "raw" ? terrain::MapServerMode::kRaw : terrain::MapServerMode::kTrinary);
        w.files = {base + ".pgm", base + ".yaml"};
      } else {
        const std::string raster_path = base + "." + layer_format;
        if (layer_format == "tif") {
          // The floating-point predictor pays off on the smooth layers only (on a noisy 10 m grid:
          // distance 12 MB with it, 25 MB without; cost 12 MB with it, 8 MB without).
          const bool smooth = std::strcmp(out.name, "elevation") == 0 || std::strcmp(out.name, "distance") == 0;
          w.status = terrain::write_geotiff(raster_path, g, out.raster->data(), -9999.0, out.infinity_as, smooth);
        } else {
          std::vector<float> values = *out.raster;
          for (float& v : values) {
            v = std::isinf(v) ? out.infinity_as : v;
          }
          w.status = terrain::write_esri_ascii(raster_path, grid::Raster{g, std::move(values)});
        }
        w.files = {raster_path};
      }
      if (w.status && !o.no_png) {
        w.status =
            raster::write_png(base + ".png", draw_layer(g, *out.raster, elevation, out.style), raster::PngSpeed::kFast);
        w.files.push_back(base + ".png");
      }
      const std::size_t done = ++finished;
      if (params.progress) {
        const std::lock_guard<std::mutex> lock(progress_mutex);
        (void)params.progress("write", static_cast<double>(done) / static_cast<double>(outputs.size()));
      }
    }
  };
  {
    std::vector<std::thread> pool;
    const unsigned threads = std::max(1U, std::min<unsigned>(std::thread::hardware_concurrency(), 4U));
    for (unsigned t = 1; t < threads; ++t) {
      pool.emplace_back(write_layers);
    }
    write_layers();
    for (auto& t : pool) {
      t.join();
    }
  }
  if (InterruptGuard::interrupted()) {
    throw CliError(kExitInterrupted, "grid: interrupted; " + o.out + " is incomplete (no summary.json)");
  }
  for (const Written& w : written) {
    check_or_exit(w.status);
    for (const std::string& f : w.files) {
      files.push_back(f);
    }
  }
  // The directory describes this run alone: the layers of an earlier run in another format or with
  // figures are removed (only the names written here; anything else stays).
  for (const Output& out : outputs) {
    for (const char* ext : {"tif", "asc", "png"}) {
      const std::string path = o.out + "/" + out.name + "." + ext;
      if (std::find(files.begin(), files.end(), path) == files.end()) {
        std::remove(path.c_str());
      }
    }
  }
  const double write_s = std::chrono::duration<double>(Clock::now() - t_write).count();

  std::size_t known = 0;
  std::size_t lethal = 0;
  std::size_t unknown_cost = 0;
  for (std::size_t i = 0; i < elevation.size(); ++i) {
    known += std::isnan(elevation[i]) ? 0 : 1;
    const float c = map.traversability.cost.cost[i];
    lethal += std::isinf(c) ? 1 : 0;
    unknown_cost += std::isnan(c) ? 1 : 0;
  }
  nlohmann::json timings = nlohmann::json::object();
  nlohmann::json peak_rss = nlohmann::json::object();  // MiB at the end of each stage
  double total = write_s;
  for (const auto& t : map.timings) {
    timings[t.stage + "_s"] = t.seconds;
    peak_rss[t.stage] = std::round(t.peak_rss_mib * 10.0) / 10.0;
    total += t.seconds;
  }
  timings["write_s"] = write_s;
  timings["total_s"] = total;
  peak_rss["write"] = std::round(terrain::peak_rss_mib() * 10.0) / 10.0;
  nlohmann::json summary = {
      {"input", o.input},
      {"input_kind", map.input_kind},
      {"input_samples", map.input_samples},
      {"geometry",
       {{"origin_m", {g.origin_m.x(), g.origin_m.y()}},
        {"resolution_m", g.resolution_m},
        {"width", g.width},
        {"height", g.height}}},
      {"crs", pipeline::crs_json(g.crs)},
      {"point_spacing_m", map.point_spacing_m > 0.0 ? nlohmann::json(map.point_spacing_m) : nlohmann::json(nullptr)},
      {"resolved", resolution_json(map.resolution)},
      {"notes", map.notes},
      {"warnings", map.warnings},
      {"cells",
       {{"total", g.cell_count()},
        {"known", known},
        {"unknown", g.cell_count() - known},
        {"filled", map.filled_cells},
        {"lethal", lethal},
        {"lethal_before_inflation", map.traversability.lethal_before_inflation},
        {"lethal_by_feature",
         {{"slope", map.traversability.lethal_slope},
          {"step", map.traversability.lethal_step},
          {"roughness", map.traversability.lethal_roughness},
          {"gully", map.traversability.lethal_gully}}},
        {"unknown_cost", unknown_cost}}},
      {"filter",
       {{"input_points", map.filter_stats.input},
        {"after_crop", map.filter_stats.after_crop},
        {"after_voxel", map.filter_stats.after_voxel},
        {"after_outliers", map.filter_stats.after_outliers},
        {"after_ground", map.filter_stats.after_ground}}},
      {"vehicle", vehicle_json(params.vehicle)},
      {"format", o.format},
      {"files", files},
      {"timings", timings},
      {"peak_rss_mib", peak_rss}};
  summary.update(input_notes_json(notes, params));
  for (const std::string& w : notes.warnings) {
    summary["warnings"].push_back(w);
  }
  InterruptGuard::throw_if_interrupted("grid: " + o.out + " is incomplete (no summary.json)");
  check_or_exit(write_file_atomically(o.out + "/summary.json", json_text(summary, 2) + "\n"));
  std::printf("grid        %d x %d cells of %.3f m, origin (%.3f, %.3f), CRS %s\n", g.width, g.height, g.resolution_m,
              g.origin_m.x(), g.origin_m.y(), g.crs.known() ? g.crs.label().c_str() : "none (local frame)");
  std::printf("input       %s, %zu samples\n", map.input_kind.c_str(), map.input_samples);
  if (!notes.classes.counts.empty()) {
    std::printf("dropped     %zu noise, %zu withheld, %zu of other classes\n", notes.classes.dropped_noise,
                notes.classes.dropped_withheld, notes.classes.dropped_class);
  }
  if (std::isfinite(notes.spacing_m)) {
    std::printf("spacing     %.3f m (median nearest neighbour)\n", notes.spacing_m);
  }
  std::printf("cells       %zu known, %zu unknown (%zu filled), %zu lethal\n", known, g.cell_count() - known,
              map.filled_cells, lethal);
  for (const auto& t : map.timings) {
    std::printf("time        %-9s %.3f s  (peak memory %.0f MiB)\n", t.stage.c_str(), t.seconds, t.peak_rss_mib);
  }
  std::printf("time        %-9s %.3f s  (peak memory %.0f MiB)\n", "write", write_s, terrain::peak_rss_mib());
  std::printf("wrote       %s/summary.json and %zu files\n", o.out.c_str(), files.size());
  return kExitOk;
}

}  // namespace

void register_grid(CLI::App& app, Runner& run) {
  auto o = std::make_shared<GridOptions>();
  CLI::App* sub = app.add_subcommand("grid", "Turn a terrain file into layers, a cost grid, figures and a summary");
  sub->add_option("--input", o->input,
                  "Terrain: cloud (.xyz .las .pcd .ply), mesh (.obj .stl .gltf .glb .dae ...), OcTree (.bt .ot) or "
                  "raster (.tif .asc .hgt .img .vrt ... any GDAL raster)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--cell", o->cell_m, "Cell size [m] (needed for clouds and meshes; rasters are resampled)")
      ->check(finite_number(NumberRange::kPositive));
  sub->add_option("--resample", o->resample, "Rasters: resampling for --cell and reprojection (as gdalwarp -r)")
      ->check(CLI::IsMember({"bilinear", "cubic", "nearest"}))
      ->default_str("bilinear");
  sub->add_option("--t-srs", o->t_srs,
                  "CRS of the grid, e.g. EPSG:32632 (default: the input's if in metres, else its UTM zone)");
  sub->add_option("--s-srs", o->s_srs, "CRS of the input, for files without one (or to override it), e.g. EPSG:2992");
  sub->add_option("--vehicle", o->vehicle, "Vehicle and traversability YAML")->check(CLI::ExistingFile);
  sub->add_option("--out", o->out, "Output directory (created)")->check(non_empty_path())->required();
  sub->add_option("--format", o->format,
                  "Raster format: tif (GeoTIFF), asc (ESRI ASCII grid) or ros (cost as map_server cost.pgm + "
                  "cost.yaml, the other layers GeoTIFF)")
      ->check(CLI::IsMember({"tif", "asc", "ros"}));
  sub->add_option("--ros-mode", o->ros_mode,
                  "With --format ros: trinary (lethal black, free white, unknown 205) or raw (cost x 100, lethal "
                  "100, unknown 255)")
      ->check(CLI::IsMember({"trinary", "raw"}));
  sub->add_option("--max-cells", o->max_cells,
                  "Refuse grids with more cells than this (the pipeline needs about 60 bytes a cell)")
      ->capture_default_str();
  sub->add_option(
      "--extent", o->extent,
      "Clouds and meshes: grid exactly X0,Y0,X1,Y1 (map frame, with --cell) instead of the data's extent [m]");
  sub->add_option("--crop", o->crop, "Clouds: keep only X0,Y0,X1,Y1 (map frame) [m]");
  sub->add_option("--voxel", o->voxel_m, "Clouds: voxel-grid downsampling first (PCL VoxelGrid) [m]")
      ->check(finite_number(NumberRange::kNonNegative));
  sub->add_option("--outliers", o->outliers, "Clouds: statistical outlier removal K[,STDDEV] (PCL; e.g. 8,2)");
  sub->add_flag("--ground", o->ground, "Clouds: keep the ground only (PCL progressive morphological filter)");
  sub->add_option("--octree", o->octree_m,
                  "Clouds: find the ground through an OcTree of this voxel size (bridges, overhangs) [m]")
      ->check(finite_number(NumberRange::kNonNegative));
  sub->add_option("--classes", o->classes,
                  "LAS: keep only these classes, e.g. 2 (ground) or 2,3,4,5 (default: all but noise, 7 and 18)");
  sub->add_flag("--keep-withheld", o->keep_withheld, "LAS: keep the points flagged withheld (dropped by default)");
  sub->add_option("--up", o->up,
                  "Meshes: the file's up axis; auto: the format's metadata, else z, with a warning "
                  "when the mesh is taller than wide (a Y-up OBJ from Blender needs --up y)")
      ->check(CLI::IsMember({"auto", "x", "y", "z"}));
  sub->add_flag("--skip-invalid", o->skip_invalid, "Drop NaN/inf points instead of failing");
  sub->add_flag("--no-png", o->no_png, "Do not draw the PNG figures");
  sub->add_flag("--quiet", o->quiet, "No progress on stderr");
  add_limit_options(*sub, o->limits, kLimitPoints | kLimitFileSize | kLimitImportTime | kLimitYamlSize);
  sub->callback([o, &run] { run = [o] { return run_grid(*o); }; });
}

}  // namespace ridgeline::cli
