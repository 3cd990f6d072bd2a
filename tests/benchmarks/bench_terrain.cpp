// Terrain pipeline benchmark: a 10-million-point cloud -> full cost grid at 0.5 m cells, with the
// binning step compared against PCL's VoxelGrid on the same cloud in the same run; first the
// cloud is written as a binary PLY (to --dir) and read back by ridgeline and by PCL's
// loadPLYFile, from a warm page cache.
//
//   bench_terrain [--points N] [--cell M] [--repeat R] [--dir DIR] [--read-only]
//
// Targets: reading binary PLY at >= 1 GB/s (issue 13); under 3 s after the cloud is in memory,
// and binning at least as fast as VoxelGrid (issue 3).
#include <pcl/PCLPointCloud2.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "ridgeline/terrain/DistanceTransform.hpp"
#include "ridgeline/terrain/Features.hpp"
#include "ridgeline/terrain/Rasterize.hpp"
#include "ridgeline/terrain/SyntheticTerrain.hpp"
#include "ridgeline/terrain/TerrainIo.hpp"
#include "ridgeline/terrain/TerrainPipeline.hpp"

namespace rt = ridgeline::terrain;
using Clock = std::chrono::steady_clock;

namespace {
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Writes `cloud` as a binary PLY under `dir`, reads it once with each reader (to warm the page
// cache), then `repeat` times each, alternating; prints the best MB/s of each and the ratio.
bool bench_ply_read(const rt::PointCloud& cloud, const std::string& dir, int repeat) {
  const std::string path = dir + "/bench_terrain_read.ply";
  if (auto st = rt::write_ply_cloud(path, cloud); !st) {
    std::fprintf(stderr, "cannot write %s: %s\n", path.c_str(), st.error().message.c_str());
    return false;
  }
  std::FILE* f = std::fopen(path.c_str(), "rb");
  std::fseek(f, 0, SEEK_END);
  const double mb = static_cast<double>(std::ftell(f)) / 1e6;
  std::fclose(f);
  double ours = INFINITY;
  double theirs = INFINITY;
  bool ok = true;
  for (int r = 0; r <= repeat && ok; ++r) {  // run 0 warms the cache
    auto t0 = Clock::now();
    const auto back = rt::read_point_cloud(path);
    const double ours_s = since(t0);
    ok = back && back->size() == cloud.size();
    pcl::PCLPointCloud2 blob;
    t0 = Clock::now();
    ok = ok && pcl::io::loadPLYFile(path, blob) == 0;
    const double theirs_s = since(t0);
    ok = ok && static_cast<std::size_t>(blob.width) * blob.height == cloud.size();
    if (r > 0) {
      ours = std::min(ours, ours_s);
      theirs = std::min(theirs, theirs_s);
    }
  }
  std::remove(path.c_str());
  if (!ok) {
    std::fprintf(stderr, "reading %s back failed\n", path.c_str());
    return false;
  }
  std::printf("%-28s %10s %10s   (%.0f MB binary PLY, %zu points, best of %d, warm cache)\n", "read binary PLY",
              "time [s]", "MB/s", mb, cloud.size(), repeat);
  std::printf("%-28s %10.3f %10.0f\n", "ridgeline read_point_cloud", ours, mb / ours);
  std::printf("%-28s %10.3f %10.0f\n", "PCL loadPLYFile", theirs, mb / theirs);
  std::printf("%-28s %10.2f   (loadPLYFile time / read_point_cloud time)\n", "ratio", theirs / ours);
  std::printf("target: >= 1 GB/s: %s\n\n", mb / ours >= 1000.0 ? "met" : "NOT MET");
  return true;
}
}  // namespace

int main(int argc, char** argv) {
  double points = 10e6;
  double cell = 0.5;
  int repeat = 3;
  std::string dir = "/tmp";
  bool read_only = false;
  for (int i = 1; i < argc; i += 2) {
    if (std::strcmp(argv[i], "--read-only") == 0) {
      read_only = true;
      --i;
    } else if (i + 1 >= argc) {
      break;
    } else if (std::strcmp(argv[i], "--dir") == 0) {
      dir = argv[i + 1];
    } else if (std::strcmp(argv[i], "--points") == 0) {
      points = std::atof(argv[i + 1]);
    } else if (std::strcmp(argv[i], "--cell") == 0) {
      cell = std::atof(argv[i + 1]);
    } else if (std::strcmp(argv[i], "--repeat") == 0) {
      repeat = std::max(1, std::atoi(argv[i + 1]));
    }
  }
  // 10 points per m^2 (airborne lidar): the area follows from the point count.
  rt::SyntheticTerrainParams sp;
  sp.seed = 2025;
  sp.points_per_m2 = 10.0;
  sp.size_m = std::sqrt(points / sp.points_per_m2);
  sp.gullies = static_cast<int>(sp.size_m / 60.0);
  auto t0 = Clock::now();
  const rt::PointCloud cloud = rt::SyntheticTerrain(sp).point_cloud();
  const double gen_s = since(t0);
  std::printf("cloud: %zu points over %.0f x %.0f m (generated in %.2f s, not timed below)\n", cloud.size(), sp.size_m,
              sp.size_m, gen_s);
  if (!bench_ply_read(cloud, dir, repeat)) {
    return 1;
  }
  if (read_only) {
    return 0;
  }

  rt::PipelineParams params;
  params.cell_size_m = cell;
  double best_total = INFINITY;
  rt::TerrainMap best;
  for (int r = 0; r < repeat; ++r) {
    t0 = Clock::now();
    auto map = rt::build_terrain_map(cloud, params);
    const double total = since(t0);
    if (!map) {
      std::fprintf(stderr, "pipeline failed: %s\n", map.error().message.c_str());
      return 1;
    }
    if (total < best_total) {
      best_total = total;
      best = std::move(*map);
    }
  }
  const auto& g = best.grid.geometry();
  std::printf(
      "grid:  %d x %d cells of %.2f m (%zu cells), %zu lethal\n\n", g.width, g.height, cell, g.cell_count(),
      static_cast<std::size_t>(std::count_if(best.traversability.cost.cost.begin(), best.traversability.cost.cost.end(),
                                             [](float c) { return std::isinf(c); })));
  std::printf("%-28s %10s\n", "stage (best of runs)", "time [s]");
  double binning_s = 0.0;
  for (const auto& t : best.timings) {
    std::printf("%-28s %10.3f\n", t.stage.c_str(), t.seconds);
    if (t.stage == "grid") {
      binning_s = t.seconds;
    }
  }
  std::printf("%-28s %10.3f   (target < 3 s: %s)\n", "total after read", best_total,
              best_total < 3.0 ? "met" : "MISSED");

  // The feature and cost stages one by one, on the same grid.
  const auto& z = best.grid.layer(rt::layers::kElevation);
  const auto& v = params.vehicle;
  auto time_it = [](const char* name, auto&& f) {
    const auto t = Clock::now();
    f();
    std::printf("  %-26s %10.3f\n", name, since(t));
  };
  std::printf("\n%-28s %10s\n", "feature stages", "time [s]");
  time_it("slope (Horn)", [&] { (void)rt::compute_slope_deg(g, z); });
  time_it("roughness (plane fit)", [&] { (void)rt::compute_roughness(g, z, v.roughness_radius_m); });
  time_it("step (rise/drop)", [&] { (void)rt::compute_step(g, z, v.step_radius_m); });
  time_it("gully", [&] { (void)rt::compute_gully_depth(g, z, v.gully_max_width_m, v.gully_min_depth_m); });
  time_it("cost + EDT inflation", [&] { (void)rt::compute_cost(best.grid, v); });
  time_it("EDT alone", [&] { (void)rt::obstacle_distance(best.traversability.cost); });

  // PCL VoxelGrid on the same points: 2D bins of the same cell size (one voxel over the height).
  pcl::PointCloud<pcl::PointXYZ>::Ptr pcl_cloud(new pcl::PointCloud<pcl::PointXYZ>);
  pcl_cloud->points.reserve(cloud.size());
  for (const auto& p : cloud.points) {
    pcl_cloud->points.emplace_back(p.x(), p.y(), p.z());
  }
  pcl_cloud->width = static_cast<std::uint32_t>(pcl_cloud->points.size());
  pcl_cloud->height = 1;
  const rt::Bounds3 b = rt::bounds_of(cloud);
  double voxel_best = INFINITY;
  double bin_best = INFINITY;
  std::size_t voxels = 0;
  for (int r = 0; r < repeat; ++r) {
    pcl::VoxelGrid<pcl::PointXYZ> vg;
    vg.setInputCloud(pcl_cloud);
    vg.setLeafSize(static_cast<float>(cell), static_cast<float>(cell),
                   static_cast<float>(b.max_m.z() - b.min_m.z() + 1.0));
    pcl::PointCloud<pcl::PointXYZ> out;
    t0 = Clock::now();
    vg.filter(out);
    voxel_best = std::min(voxel_best, since(t0));
    voxels = out.size();
    t0 = Clock::now();
    auto geometry = rt::geometry_from_bounds(b, cell, params.max_cells);
    auto grid = rt::rasterize(cloud, *geometry);
    bin_best = std::min(bin_best, since(t0));
    if (!grid) {
      return 1;
    }
  }
  (void)binning_s;
  std::printf("\n%-28s %10s\n", "binning, same cloud", "time [s]");
  std::printf("%-28s %10.3f\n", "ridgeline rasterize", bin_best);
  std::printf("%-28s %10.3f   (%zu voxels)\n", "PCL VoxelGrid", voxel_best, voxels);
  std::printf("%-28s %10.2f   (VoxelGrid time / rasterize time; >= 1 means at least as fast: %s)\n", "ratio",
              voxel_best / bin_best, voxel_best >= bin_best ? "met" : "MISSED");
  return 0;
}
