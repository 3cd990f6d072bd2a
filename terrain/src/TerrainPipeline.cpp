#include "ridgeline/terrain/TerrainPipeline.hpp"

#include <chrono>

#include "ridgeline/terrain/OctreeGround.hpp"

namespace ridgeline::terrain {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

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

Expected<LayeredGrid> grid_of_cloud(const PointCloud& cloud, const PipelineParams& p);

// The given geometry, or one from the data's extent.
Expected<GridGeometry> geometry_for(const Bounds3& bounds, const PipelineParams& p) {
  if (p.use_geometry) {
    if (p.geometry.empty() || !(p.geometry.resolution_m > 0.0)) {
      return Error{ErrorCode::kInvalidArgument, "the given grid geometry is empty"};
    }
    if (p.geometry.cell_count() > p.max_cells) {
      return Error{ErrorCode::kLimitExceeded, "the given grid of " + std::to_string(p.geometry.cell_count()) +
                                                  " cells exceeds the limit of " + std::to_string(p.max_cells) +
                                                  " cells",
                   "max_cells"};
    }
    return p.geometry;
  }
  return geometry_from_bounds(bounds, p.cell_size_m, p.max_cells);
}

// Filters (when asked) and grids a cloud, timing both.
Expected<LayeredGrid> filter_and_grid(const PointCloud& cloud, const PipelineParams& p,
                                      std::vector<StageTiming>& timings, CloudFilterStats& stats) {
  stats.input = cloud.size();
  auto t0 = Clock::now();
  if (any_filter(p.filter)) {
    auto filtered = filter_cloud(cloud, p.filter);
    if (!filtered) {
      return filtered.error();
    }
    stats = filtered->stats;
    timings.push_back({"filter", seconds_since(t0)});
    t0 = Clock::now();
    auto grid = grid_of_cloud(filtered->cloud, p);
    timings.push_back({"grid", seconds_since(t0)});
    return grid;
  }
  auto grid = grid_of_cloud(cloud, p);
  timings.push_back({"grid", seconds_since(t0)});
  return grid;
}

Expected<LayeredGrid> grid_of_cloud(const PointCloud& cloud, const PipelineParams& p) {
  if (!(p.cell_size_m > 0.0) && !p.use_geometry) {
    return Error{ErrorCode::kInvalidArgument, "a point cloud needs a cell size (--cell)"};
  }
  if (p.octree_resolution_m > 0.0) {
    OctreeGroundParams o;
    o.clearance_height_m = p.vehicle.clearance_height_m;
    o.cell_size_m = p.cell_size_m;
    o.max_cells = p.max_cells;
    o.progress = p.progress;
    return octree_ground_from_cloud(cloud, p.octree_resolution_m, o);
  }
  auto geometry = geometry_for(bounds_of(cloud), p);
  if (!geometry) {
    return geometry.error();
  }
  return rasterize(cloud, *geometry, raster_params(p));
}

}  // namespace

Expected<TerrainMap> finish_terrain_map(LayeredGrid grid, const PipelineParams& p, std::vector<StageTiming> timings) {
  if (Status s = validate(p.vehicle); !s) {
    return s.error();
  }
  TerrainMap map;
  auto t0 = Clock::now();
  map.filled_cells = fill_holes(grid, p.vehicle.hole_fill_radius_m);
  timings.push_back({"fill", seconds_since(t0)});
  t0 = Clock::now();
  compute_features(grid, p.vehicle);
  timings.push_back({"features", seconds_since(t0)});
  if (p.progress && !p.progress("features", 1.0)) {
    return Error{ErrorCode::kCancelled, "cancelled"};
  }
  t0 = Clock::now();
  auto cost = compute_cost(grid, p.vehicle);
  if (!cost) {
    return cost.error();
  }
  timings.push_back({"cost", seconds_since(t0)});
  map.grid = std::move(grid);
  map.traversability = std::move(*cost);
  map.timings = std::move(timings);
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
  Expected<LayeredGrid> grid = Error{};
  std::string kind_name;
  std::size_t samples = 0;
  CloudFilterStats filter_stats;
  switch (*kind) {
    case TerrainKind::kPointCloud: {
      auto cloud = read_point_cloud(path, load_options(p));
      if (!cloud) {
        return cloud.error();
      }
      timings.push_back({"read", seconds_since(t0)});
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
      return map;
    }
    case TerrainKind::kMesh: {
      auto mesh = read_mesh(path, load_options(p));
      if (!mesh) {
        return mesh.error();
      }
      timings.push_back({"read", seconds_since(t0)});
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
        const auto& count = grid->layer(layers::kCount);
        for (float c : count) {
          samples += static_cast<std::size_t>(c);
        }
      }
      timings.push_back({"read", seconds_since(t0)});
      t0 = Clock::now();
      break;
    }
    case TerrainKind::kRaster: {
      auto raster = read_raster(path, p.max_cells);
      if (!raster) {
        return raster.error();
      }
      timings.push_back({"read", seconds_since(t0)});
      t0 = Clock::now();
      kind_name = "raster";
      samples = raster->values.size();
      const double cell = raster->geometry.resolution_m;
      if (p.cell_size_m > 0.0 && std::abs(p.cell_size_m - cell) > 1e-9 * cell) {
        // Resample by binning the cell centres into the requested grid.
        PointCloud centres;
        centres.offset_m = Eigen::Vector3d(raster->geometry.origin_m.x(), raster->geometry.origin_m.y(), 0.0);
        for (std::size_t i = 0; i < raster->values.size(); ++i) {
          if (!std::isnan(raster->values[i])) {
            const Position c = raster->geometry.center(raster->geometry.cell_of_linear(i)) - raster->geometry.origin_m;
            centres.points.emplace_back(static_cast<float>(c.x()), static_cast<float>(c.y()), raster->values[i]);
          }
        }
        PipelineParams q = p;
        q.ground_band_m = 1e9;  // the mean of the cells, not the lowest band
        q.vehicle.clearance_height_m = 1e9;
        grid = grid_of_cloud(centres, q);
      } else {
        grid = grid_from_raster(*raster);
      }
      break;
    }
  }
  if (!grid) {
    return with_path(path, grid.error());
  }
  timings.push_back({"grid", seconds_since(t0)});
  auto map = finish_terrain_map(std::move(*grid), p, std::move(timings));
  if (!map) {
    return with_path(path, map.error());
  }
  map->input_kind = kind_name;
  map->input_samples = samples;
  return map;
}

}  // namespace ridgeline::terrain
