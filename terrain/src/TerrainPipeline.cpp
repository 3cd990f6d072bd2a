#include "ridgeline/terrain/TerrainPipeline.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "IoUtil.hpp"
#include "ridgeline/terrain/Georeference.hpp"
#include "ridgeline/terrain/OctreeGround.hpp"

namespace ridgeline::terrain {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

StageTiming stage_done(const char* stage, Clock::time_point t0) { return {stage, seconds_since(t0), peak_rss_mib()}; }

Error with_path(const std::string& path, const Error& e) {
  if (e.message.rfind(path, 0) == 0) {
    return e;
  }
  return Error{e.code, path + ": " + e.message};
}

RasterizeParams raster_params(const PipelineParams& p) {
  RasterizeParams r;
  r.ground_band_m = p.ground_band_m;
  r.clearance_height_m = p.vehicle.clearance_height_m;
  r.progress = p.progress;
  return r;
}

LoadOptions load_options(const PipelineParams& p) {
  LoadOptions o;
  o.max_points = p.max_points;
  o.max_file_bytes = p.max_file_bytes;
  o.import_timeout_s = p.import_timeout_s;
  o.skip_invalid_points = p.skip_invalid_points;
  o.classes = p.classes;
  o.keep_withheld = p.keep_withheld;
  o.up_axis = p.up_axis;
  o.on_cloud = p.on_cloud;
  o.on_mesh = p.on_mesh;
  o.progress = p.progress;
  return o;
}

Expected<grid::LayeredGrid> grid_of_cloud(const PointCloud& cloud, const PipelineParams& p);

// The median nearest-neighbour spacing of a cloud in metres, 0 when there is none.
double point_spacing_of(const PointCloud& cloud) {
  const double s = median_point_spacing_m(cloud);
  return std::isfinite(s) ? s : 0.0;
}

// The given geometry, or one from the data's extent.
Expected<grid::GridGeometry> geometry_for(const Bounds3& bounds, const PipelineParams& p) {
  if (p.use_geometry) {
    if (p.geometry.empty() || !(p.geometry.resolution_m > 0.0)) {
      return Error{ErrorCode::kInvalidArgument, "the given grid geometry is empty"};
    }
    if (p.geometry.cell_count() > p.max_cells) {
      return Error{ErrorCode::kLimitExceeded,
                   "the given grid of " + std::to_string(p.geometry.cell_count()) + " cells exceeds the limit of " +
                       std::to_string(p.max_cells) + " cells",
                   "max_cells"};
    }
    return p.geometry;
  }
  return geometry_from_bounds(bounds, p.cell_size_m, p.max_cells);
}

// Filters (when asked) and grids a cloud, timing both.
Expected<grid::LayeredGrid> filter_and_grid(const PointCloud& cloud, const PipelineParams& p,
                                            std::vector<StageTiming>& timings, CloudFilterStats& stats) {
  stats.input = cloud.size();
  auto t0 = Clock::now();
  if (any_filter(p.filter)) {
    auto filtered = filter_cloud(cloud, p.filter);
    if (!filtered) {
      return filtered.error();
    }
    stats = filtered->stats;
    timings.push_back(stage_done("filter", t0));
    t0 = Clock::now();
    auto grid = grid_of_cloud(filtered->cloud, p);
    timings.push_back(stage_done("grid", t0));
    return grid;
  }
  auto grid = grid_of_cloud(cloud, p);
  timings.push_back(stage_done("grid", t0));
  return grid;
}

Expected<grid::LayeredGrid> grid_of_cloud(const PointCloud& cloud, const PipelineParams& p) {
  if (!(p.cell_size_m > 0.0) && !p.use_geometry) {
    return Error{ErrorCode::kInvalidArgument, "a point cloud needs a cell size (--cell)"};
  }
  if (p.octree_resolution_m > 0.0) {
    OctreeGroundParams o;
    o.clearance_height_m = p.vehicle.clearance_height_m;
    o.cell_size_m = p.cell_size_m;
    o.max_cells = p.max_cells;
    o.progress = p.progress;
    auto grid = octree_ground_from_cloud(cloud, p.octree_resolution_m, o);
    if (grid) {
      grid->set_crs(cloud.crs);
    }
    return grid;
  }
  auto geometry = geometry_for(bounds_of(cloud), p);
  if (!geometry) {
    return geometry.error();
  }
  if (!geometry->crs.known()) {
    geometry->crs = cloud.crs;
  }
  return rasterize(cloud, *geometry, raster_params(p));
}

std::string percent(std::size_t part, std::size_t whole) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%.0f%%",
                whole > 0 ? 100.0 * static_cast<double>(part) / static_cast<double>(whole) : 0.0);
  return buf;
}

std::string metres(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g m", v);
  return buf;
}

// Warnings for a grid that is mostly lethal or unknown: the dominant cause, the limit key that
// decides it, the data's resolution and the option that would change it.
std::vector<std::string> diagnose(const TerrainMap& map, const TraversabilityParams& v) {
  std::vector<std::string> out;
  const grid::GridGeometry& g = map.grid.geometry();
  const auto& cost = map.traversability.cost.cost;
  const std::size_t total = cost.size();
  std::size_t lethal = 0;
  std::size_t unknown = 0;
  for (float c : cost) {
    lethal += std::isinf(c) ? 1 : 0;
    unknown += std::isnan(c) ? 1 : 0;
  }
  const std::string cell = metres(g.resolution_m);
  const std::string data = map.point_spacing_m > 0.0
                               ? "the points are about " + metres(map.point_spacing_m) + " apart and the cells " + cell
                               : "the cells are " + cell;
  if (2 * lethal > total) {
    const TraversabilityResult& t = map.traversability;
    struct Cause {
      std::size_t cells;
      std::string what;
    };
    const Cause causes[] = {
        {t.lethal_slope, "slope beyond max_slope_deg (" + compact_number(v.max_slope_deg) + " deg)"},
        {t.lethal_step, "steps beyond max_rise_m / max_drop_m (" + compact_number(v.max_rise_m) + " / " +
                            compact_number(v.max_drop_m) + " m)"},
        {t.lethal_roughness, "roughness beyond max_roughness_m (" + compact_number(v.max_roughness_m) + " m)"},
        {t.lethal_gully, "gullies deeper than max_gully_depth_m (" + compact_number(v.max_gully_depth_m) + " m)"}};
    const Cause* top = &causes[0];
    for (const Cause& c : causes) {
      top = c.cells > top->cells ? &c : top;
    }
    std::string why;
    if (2 * t.lethal_before_inflation <= total) {
      why = "mostly through the inflation of " + percent(t.lethal_before_inflation, total) +
            " lethal cells by footprint_radius_m + safety_margin_m (" +
            metres(v.footprint_radius_m + v.safety_margin_m) + ")";
    } else {
      why = "dominated by " + top->what + " in " + percent(top->cells, total) + " of the cells";
    }
    out.push_back(percent(lethal, total) + " of the cells are lethal, " + why + "; " + data +
                  " (change the limit in a --vehicle file, or grid at another --cell)");
  }
  if (2 * unknown > total) {
    std::string hint;
    if (map.point_spacing_m > 0.0) {
      const double suggested = std::ceil(2.0 * map.point_spacing_m * 10.0) / 10.0;
      hint = "; try --cell " + compact_number(std::max(suggested, g.resolution_m * 2.0)) +
             " or a larger hole_fill_radius_m (" + metres(v.hole_fill_radius_m) + " now)";
    } else if (map.input_kind == "raster") {
      hint = ": the raster has nodata there";
    }
    out.push_back(percent(unknown, total) + " of the cells are unknown; " + data + hint);
  }
  return out;
}

}  // namespace

double peak_rss_mib() {
  struct rusage usage {};
  return ::getrusage(RUSAGE_SELF, &usage) == 0 ? static_cast<double>(usage.ru_maxrss) / 1024.0 : 0.0;
}

Expected<TerrainMap> finish_terrain_map(grid::LayeredGrid grid, const PipelineParams& p,
                                        std::vector<StageTiming> timings) {
  if (Status s = validate(p.vehicle); !s) {
    return s.error();
  }
  // The plane-fit, step and hole-filling windows cost their area in cells for every cell: a radius
  // of 1e6 m would take terabytes and years. Windows that the grid resolves are bounded in cells.
  // (The gully search is linear in its width, clipped to the grid, and so is not limited.)
  const double c = grid.geometry().resolution_m;
  const struct {
    const char* key;
    double radius_m;
    bool used;
  } windows[] = {{"roughness_radius_m", p.vehicle.roughness_radius_m, c <= p.vehicle.roughness_radius_m},
                 {"step_radius_m", p.vehicle.step_radius_m, c <= step_scale_m(p.vehicle)},
                 {"hole_fill_radius_m", p.vehicle.hole_fill_radius_m, c <= p.vehicle.hole_fill_radius_m}};
  for (const auto& w : windows) {
    if (w.used && w.radius_m / c > kMaxWindowCells) {
      return Error{ErrorCode::kLimitExceeded,
                   std::string(w.key) + " of " + compact_number(w.radius_m) + " m spans " +
                       compact_number(w.radius_m / c) + " cells of " + compact_number(c) +
                       " m, more than the limit of " + compact_number(kMaxWindowCells) +
                       " cells (use a smaller window or larger cells)",
                   w.key};
    }
  }
  TerrainMap map;
  auto t0 = Clock::now();
  Expected<std::size_t> filled = fill_holes(grid, p.vehicle.hole_fill_radius_m, p.progress);
  if (!filled) {
    return filled.error();
  }
  map.filled_cells = *filled;
  timings.push_back(stage_done("fill", t0));
  t0 = Clock::now();
  Expected<ResolutionReport> resolution = compute_features(grid, p.vehicle, p.progress);
  if (!resolution) {
    return resolution.error();
  }
  map.resolution = *resolution;
  timings.push_back(stage_done("features", t0));
  if (p.progress && !p.progress("features", 1.0)) {
    return Error{ErrorCode::kCancelled, "cancelled"};
  }
  t0 = Clock::now();
  auto cost = compute_cost(grid, p.vehicle);
  if (!cost) {
    return cost.error();
  }
  timings.push_back(stage_done("cost", t0));
  map.grid = std::move(grid);
  map.traversability = std::move(*cost);
  map.timings = std::move(timings);
  map.warnings = diagnose(map, p.vehicle);
  return map;
}

Expected<TerrainMap> build_terrain_map(const PointCloud& cloud, const PipelineParams& p) {
  std::vector<StageTiming> timings;
  CloudFilterStats stats;
  auto grid = filter_and_grid(cloud, p, timings, stats);
  if (!grid) {
    return grid.error();
  }
  auto map = finish_terrain_map(std::move(*grid), p, std::move(timings));
  if (map) {
    map->input_kind = "point cloud";
    map->input_samples = cloud.size();
    map->filter_stats = stats;
    map->point_spacing_m = point_spacing_of(cloud);
    map->warnings = diagnose(*map, p.vehicle);
  }
  return map;
}

Expected<TerrainMap> build_terrain_map(const std::string& path, const PipelineParams& p) {
  if (Status s = validate(p.vehicle); !s) {
    return s.error();
  }
  auto kind = terrain_kind_of(path);
  if (!kind) {
    return kind.error();
  }
  if ((*kind == TerrainKind::kPointCloud || *kind == TerrainKind::kMesh) && !(p.cell_size_m > 0.0) && !p.use_geometry) {
    return Error{ErrorCode::kInvalidArgument, path + ": a " + (*kind == TerrainKind::kMesh ? "mesh" : "point cloud") +
                                                  " needs a cell size (--cell)"};
  }
  std::vector<StageTiming> timings;
  auto t0 = Clock::now();
  Expected<grid::LayeredGrid> grid = Error{};
  std::string kind_name;
  std::size_t samples = 0;
  CloudFilterStats filter_stats;
  std::vector<std::string> notes;
  switch (*kind) {
    case TerrainKind::kPointCloud: {
      auto cloud = read_point_cloud(path, load_options(p));
      if (!cloud) {
        return cloud.error();
      }
      if (Status s = georeference_cloud(*cloud, p.source_crs, p.target_crs, &notes); !s) {
        return with_path(path, s.error());
      }
      const double point_spacing_m = point_spacing_of(*cloud);
      timings.push_back(stage_done("read", t0));
      kind_name = "point cloud";
      samples = cloud->size();
      grid = filter_and_grid(*cloud, p, timings, filter_stats);
      if (!grid) {
        return with_path(path, grid.error());
      }
      auto map = finish_terrain_map(std::move(*grid), p, std::move(timings));
      if (!map) {
        return with_path(path, map.error());
      }
      map->input_kind = kind_name;
      map->input_samples = samples;
      map->filter_stats = filter_stats;
      map->point_spacing_m = point_spacing_m;
      map->warnings = diagnose(*map, p.vehicle);
      map->notes.insert(map->notes.begin(), notes.begin(), notes.end());
      return map;
    }
    case TerrainKind::kMesh: {
      auto mesh = read_mesh(path, load_options(p));
      if (!mesh) {
        return mesh.error();
      }
      timings.push_back(stage_done("read", t0));
      t0 = Clock::now();
      kind_name = "mesh";
      samples = mesh->vertices.size();
      if (!(p.cell_size_m > 0.0) && !p.use_geometry) {
        return Error{ErrorCode::kInvalidArgument, path + ": a mesh needs a cell size (--cell)"};
      }
      auto geometry = geometry_for(bounds_of(*mesh), p);
      if (!geometry) {
        return with_path(path, geometry.error());
      }
      grid = rasterize(*mesh, *geometry, raster_params(p));
      break;
    }
    case TerrainKind::kOctree: {
      OctreeGroundParams o;
      o.clearance_height_m = p.vehicle.clearance_height_m;
      o.cell_size_m = p.cell_size_m;
      o.max_cells = p.max_cells;
      o.progress = p.progress;
      kind_name = "octree";
      grid = read_octree_ground(path, o);
      if (grid) {
        const auto& count = grid->layer(grid::layers::kCount);
        for (float c : count) {
          samples += static_cast<std::size_t>(c);
        }
      }
      timings.push_back(stage_done("read", t0));
      t0 = Clock::now();
      break;
    }
    case TerrainKind::kRaster: {
      RasterLoadOptions ro;
      ro.max_cells = p.max_cells;
      ro.cell_size_m = p.cell_size_m;
      ro.resample = p.resample;
      ro.source_crs = p.source_crs;
      ro.target_crs = p.target_crs;
      auto raster = load_raster(path, ro, &notes);
      if (!raster) {
        return raster.error();
      }
      timings.push_back(stage_done("read", t0));
      t0 = Clock::now();
      kind_name = "raster";
      samples = raster->values.size();
      if (std::all_of(raster->values.begin(), raster->values.end(), [](float v) { return std::isnan(v); })) {
        return Error{ErrorCode::kParse, path + ": the raster holds no data (every cell is nodata)"};
      }
      grid = grid_from_raster(*raster);
      break;
    }
  }
  if (!grid) {
    return with_path(path, grid.error());
  }
  timings.push_back(stage_done("grid", t0));
  auto map = finish_terrain_map(std::move(*grid), p, std::move(timings));
  if (!map) {
    return with_path(path, map.error());
  }
  map->input_kind = kind_name;
  map->input_samples = samples;
  map->notes.insert(map->notes.begin(), notes.begin(), notes.end());
  map->warnings = diagnose(*map, p.vehicle);
  return map;
}

}  // namespace ridgeline::terrain
