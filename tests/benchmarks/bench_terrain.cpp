// Terrain pipeline benchmark: a 10-million-point cloud -> full cost grid at 0.5 m cells, with the
// binning step compared against PCL's VoxelGrid on the same cloud in the same run; first the
// cloud is written as a binary PLY (to --dir) and read back by ridgeline and by PCL's
// loadPLYFile, from a warm page cache.
//
//   bench_terrain [--points N] [--cell M] [--repeat R] [--dir DIR] [--read-only] [--quick]
//                 [--size-m WxH] [--scenario-points N] [--no-scenario]
//
// Targets (each printed with its ratio and met / NOT MET):
//  - read binary PLY, PCD binary, PCD binary_compressed and LAS at >= 1 GB/s, warm cache (issue 13)
//  - read XYZ text at >= 200 MB/s (issue 13)
//  - binning (rasterize) >= 10x faster than PCL VoxelGrid on the same cloud (issue 13; issue 3: >= 1x)
//  - the pipeline after the read under 3 s for the 10 M point cloud at 0.5 m (issue 3)
//  - `grid` of a 10 M point, 32 x 27 km binary PLY at 20 m and 10 m: read + grid + fill + features
//    + cost <= 0.5 x (PCL loadPLYFile + VoxelGrid) on the same file (issue 13)
//  - writing every layer as GeoTIFF: ~2 M cells <= 0.5 s, ~9 M cells <= 2 s; loading the ~9 M cell
//    directory for `plan` (cost + elevation) <= 0.5 s (issue 13)
//  - peak RSS is printed after each section (10 M points are 120 MB)
#include <pcl/PCLPointCloud2.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <sys/stat.h>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "ridgeline/grid/DistanceTransform.hpp"
#include "ridgeline/pipeline/SceneRunner.hpp"
#include "ridgeline/terrain/Features.hpp"
#include "ridgeline/terrain/Rasterize.hpp"
#include "ridgeline/terrain/SyntheticTerrain.hpp"
#include "ridgeline/terrain/TerrainIo.hpp"
#include "ridgeline/terrain/TerrainPipeline.hpp"

namespace rt = ridgeline::terrain;
namespace rg = ridgeline::grid;
using Clock = std::chrono::steady_clock;

namespace {
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

const char* met(bool ok) { return ok ? "met" : "NOT MET"; }

double file_mb(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 ? static_cast<double>(st.st_size) / 1e6 : 0.0;
}

void print_rss(const char* section) { std::printf("peak RSS after %-22s %8.0f MiB\n\n", section, rt::peak_rss_mib()); }

// Reads `path` once with ridgeline's read_point_cloud and with `peer` (to warm the page cache),
// then `repeat` times each, alternating (the peer only `peer_repeat` times); the best time of each.
struct ReadTimes {
  double ours{INFINITY};
  double theirs{INFINITY};
  bool ok{true};
};
ReadTimes time_reads(const std::string& path, std::size_t points, int repeat, int peer_repeat,
                     const std::function<std::size_t()>& peer) {
  ReadTimes t;
  for (int r = 0; r <= repeat && t.ok; ++r) {  // run 0 warms the cache
    auto t0 = Clock::now();
    const auto back = rt::read_point_cloud(path);
    const double ours_s = since(t0);
    if (!back || back->size() != points) {
      std::fprintf(stderr, "%s: read_point_cloud: %s\n", path.c_str(),
                   back ? "wrong point count" : back.error().message.c_str());
      t.ok = false;
    }
    double theirs_s = INFINITY;
    if (peer && r <= peer_repeat) {
      t0 = Clock::now();
      const std::size_t n = peer();
      theirs_s = since(t0);
      if (n != points) {
        std::fprintf(stderr, "%s: the peer read %zu points, not %zu\n", path.c_str(), n, points);
        t.ok = false;
      }
    }
    if (r > 0 || repeat == 0) {
      t.ours = std::min(t.ours, ours_s);
    }
    if (r > 0 || peer_repeat == 0) {
      t.theirs = std::min(t.theirs, theirs_s);
    }
  }
  return t;
}

// Writes `cloud` as a binary PLY under `dir`, reads it once with each reader (to warm the page
// cache), then `repeat` times each, alternating; prints the best MB/s of each and the ratio.
// Returns the MB/s of read_point_cloud (0 on failure).
double bench_ply_read(const rt::PointCloud& cloud, const std::string& dir, int repeat) {
  const std::string path = dir + "/bench_terrain_read.ply";
  if (auto st = rt::write_ply_cloud(path, cloud); !st) {
    std::fprintf(stderr, "cannot write %s: %s\n", path.c_str(), st.error().message.c_str());
    return 0.0;
  }
  const double mb = file_mb(path);
  const ReadTimes t = time_reads(path, cloud.size(), repeat, repeat, [&path] {
    pcl::PCLPointCloud2 blob;
    return pcl::io::loadPLYFile(path, blob) == 0 ? static_cast<std::size_t>(blob.width) * blob.height : 0;
  });
  std::remove(path.c_str());
  if (!t.ok) {
    std::fprintf(stderr, "reading %s back failed\n", path.c_str());
    return 0.0;
  }
  std::printf("%-28s %10s %10s   (%.0f MB binary PLY, %zu points, best of %d, warm cache)\n", "read binary PLY",
              "time [s]", "MB/s", mb, cloud.size(), repeat);
  std::printf("%-28s %10.3f %10.0f\n", "ridgeline read_point_cloud", t.ours, mb / t.ours);
  std::printf("%-28s %10.3f %10.0f\n", "PCL loadPLYFile", t.theirs, mb / t.theirs);
  std::printf("%-28s %10.2f   (loadPLYFile time / read_point_cloud time)\n", "ratio", t.theirs / t.ours);
  std::printf("target: >= 1 GB/s: %s\n\n", mb / t.ours >= 1000.0 ? "met" : "NOT MET");
  return mb / t.ours;
}

// Writes `cloud` with `write` to `path`, then times read_point_cloud against `peer` (if any) and
// prints MB/s, the ratio to the peer and to `target_mbs`, and (ply_mbs > 0) to the PLY read.
bool bench_read(const char* title, const rt::PointCloud& cloud, const std::string& path, int repeat, int peer_repeat,
                const std::function<ridgeline::Status()>& write, const char* peer_name,
                const std::function<std::size_t()>& peer, double target_mbs, double ply_mbs) {
  if (auto st = write(); !st) {
    std::fprintf(stderr, "cannot write %s: %s\n", path.c_str(), st.error().message.c_str());
    return false;
  }
  const double mb = file_mb(path);
  const ReadTimes t = time_reads(path, cloud.size(), repeat, peer_repeat, peer);
  std::remove(path.c_str());
  if (!t.ok) {
    return false;
  }
  std::printf("%-28s %10s %10s   (%.0f MB, %zu points, best of %d, warm cache)\n", title, "time [s]", "MB/s", mb,
              cloud.size(), repeat);
  std::printf("%-28s %10.3f %10.0f\n", "ridgeline read_point_cloud", t.ours, mb / t.ours);
  if (peer) {
    std::printf("%-28s %10.3f %10.0f   (best of %d)\n", peer_name, t.theirs, mb / t.theirs, std::max(peer_repeat, 1));
    std::printf("%-28s %10.2f   (peer time / read_point_cloud time)\n", "ratio", t.theirs / t.ours);
  }
  if (ply_mbs > 0.0) {
    std::printf("%-28s %10.2f   (MB/s of this read / MB/s of the binary PLY read of the same points)\n",
                "ratio to PLY read", (mb / t.ours) / ply_mbs);
  }
  std::printf("target: >= %.0f MB/s: %.2f of it, %s\n", target_mbs, (mb / t.ours) / target_mbs,
              met(mb / t.ours >= target_mbs));
  print_rss(title);
  return true;
}

// The layers `ridgeline grid` writes (GridCommand.cpp), each as a GeoTIFF under `dir`, as it writes
// them: read in place, the cost with lethal -1 and the distance with inf as nodata, the
// floating-point predictor on the smooth layers only, one layer per task on up to 4 threads (GDAL
// compressing each file's tiles on every core). No PNG figures (`grid --no-png`).
bool write_grid_layers(const rt::TerrainMap& map, const std::string& dir) {
  const rg::GridGeometry& g = map.grid.geometry();
  struct Output {
    const char* name;
    const std::vector<float>* values;
    float infinity_as;
    bool smooth;
  };
  const Output outputs[] = {{"elevation", &map.grid.layer(rg::layers::kElevation), INFINITY, true},
                            {"slope", &map.grid.layer(rg::layers::kSlope), INFINITY, false},
                            {"roughness", &map.grid.layer(rg::layers::kRoughness), INFINITY, false},
                            {"step", &map.grid.layer(rg::layers::kStep), INFINITY, false},
                            {"gully", &map.grid.layer(rg::layers::kGully), INFINITY, false},
                            {"cost", &map.traversability.cost.cost, -1.0F, false},
                            {"distance", &map.traversability.obstacle_distance_m, NAN, true}};
  std::atomic<std::size_t> next{0};
  std::atomic<bool> ok{true};
  auto work = [&] {
    for (std::size_t k = next++; k < std::size(outputs); k = next++) {
      const Output& o = outputs[k];
      if (auto st =
              rt::write_geotiff(dir + "/" + o.name + ".tif", g, o.values->data(), -9999.0, o.infinity_as, o.smooth);
          !st) {
        std::fprintf(stderr, "%s\n", st.error().message.c_str());
        ok = false;
      }
    }
  };
  std::vector<std::thread> pool;
  const unsigned threads = std::max(1U, std::min<unsigned>(std::thread::hardware_concurrency(), 4U));
  for (unsigned t = 1; t < threads; ++t) {
    pool.emplace_back(work);
  }
  work();
  for (auto& t : pool) {
    t.join();
  }
  return ok;
}

void remove_grid_layers(const std::string& dir) {
  for (const char* name : {"elevation", "slope", "roughness", "step", "gully", "cost", "distance"}) {
    std::remove((dir + "/" + name + ".tif").c_str());
  }
  ::rmdir(dir.c_str());
}

// The whole-command scenario: a binary PLY of `points` points (real-looking DEM relief
// plus noise) over size_x x size_y m, gridded at each of `cells` the way `ridgeline grid` does it
// (build_terrain_map of the file: read + bin + fill + features + cost), against PCL's
// loadPLYFile + VoxelGrid on the same file; then the write and load of the grids.
bool bench_scenario(double points, double size_x, double size_y, const std::vector<double>& cells,
                    const std::string& dir, int repeat) {
  rt::SyntheticTerrainParams sp;
  sp.seed = 13;
  sp.size_m = std::max(size_x, size_y);
  sp.points_per_m2 = points / (size_x * size_y);
  sp.relief_m = 900.0;  // mountains: ~1 km from valley to peak, ridges some km apart
  sp.feature_wavelength_m = std::max(size_x, size_y) / 4.0;
  sp.gullies = 40;
  sp.gully_depth_m = 8.0;
  sp.gully_width_m = 30.0;
  sp.rocks_per_ha = 0.05;
  sp.trees_per_ha = 0.05;
  sp.gaps_per_ha = 0.002;
  sp.noise_sigma_m = 0.5;
  auto t0 = Clock::now();
  rt::PointCloud square = rt::SyntheticTerrain(sp).point_cloud();
  rt::PointCloud cloud;
  cloud.offset_m = square.offset_m;
  cloud.points.reserve(static_cast<std::size_t>(points * 1.05));
  for (std::size_t i = 0; i < square.size(); ++i) {
    const Eigen::Vector3d p = square.position(i);
    if (p.x() < size_x && p.y() < size_y) {
      cloud.points.push_back(square.points[i]);
    }
  }
  square = rt::PointCloud();
  const std::string path = dir + "/bench_terrain_scenario.ply";
  if (auto st = rt::write_ply_cloud(path, cloud); !st) {
    std::fprintf(stderr, "cannot write %s: %s\n", path.c_str(), st.error().message.c_str());
    return false;
  }
  const double mb = file_mb(path);
  const rt::Bounds3 b = rt::bounds_of(cloud);
  std::printf(
      "scenario: %zu points over %.0f x %.0f m, relief %.0f m (z %.0f..%.0f m), %.0f MB binary PLY "
      "(generated in %.1f s, not timed)\n\n",
      cloud.size(), size_x, size_y, sp.relief_m, b.min_m.z(), b.max_m.z(), mb, since(t0));
  const std::size_t n_points = cloud.size();
  cloud = rt::PointCloud();
  bool ok = true;
  for (double cell : cells) {
    rt::PipelineParams params;
    params.cell_size_m = cell;
    double ours = INFINITY;
    double theirs = INFINITY;
    double load_s = INFINITY;
    double voxel_s = INFINITY;
    rt::TerrainMap best;
    std::size_t voxels = 0;
    for (int r = 0; r <= repeat && ok; ++r) {  // run 0 warms the cache
      t0 = Clock::now();
      auto map = rt::build_terrain_map(path, params);
      const double ours_s = since(t0);
      if (!map) {
        std::fprintf(stderr, "grid failed: %s\n", map.error().message.c_str());
        return false;
      }
      pcl::PointCloud<pcl::PointXYZ>::Ptr pc(new pcl::PointCloud<pcl::PointXYZ>);
      t0 = Clock::now();
      ok = pcl::io::loadPLYFile(path, *pc) == 0 && pc->size() == n_points;
      const double l = since(t0);
      pcl::VoxelGrid<pcl::PointXYZ> vg;
      vg.setInputCloud(pc);
      vg.setLeafSize(static_cast<float>(cell), static_cast<float>(cell),
                     static_cast<float>(b.max_m.z() - b.min_m.z() + 1.0));
      pcl::PointCloud<pcl::PointXYZ> out;
      const auto t1 = Clock::now();
      vg.filter(out);
      const double v = since(t1);
      voxels = out.size();
      if (r > 0 || repeat == 0) {
        if (ours_s < ours) {
          ours = ours_s;
          best = std::move(*map);
        }
        if (l + v < theirs) {
          theirs = l + v;
          load_s = l;
          voxel_s = v;
        }
      }
    }
    if (!ok) {
      std::fprintf(stderr, "PCL could not read %s\n", path.c_str());
      return false;
    }
    const auto& g = best.grid.geometry();
    std::printf("%-28s %10s   (%d x %d cells of %.0f m, %zu cells; best of %d)\n", "grid scenario", "time [s]", g.width,
                g.height, cell, g.cell_count(), repeat);
    for (const auto& t : best.timings) {
      std::printf("  %-26s %10.3f   (peak RSS %.0f MiB)\n", t.stage.c_str(), t.seconds, t.peak_rss_mib);
    }
    std::printf("%-28s %10.3f   (read_point_cloud + build_terrain_map, as `ridgeline grid` before writing)\n",
                "ridgeline grid pipeline", ours);
    std::printf("%-28s %10.3f   (loadPLYFile %.3f + VoxelGrid %.3f, %zu voxels)\n", "PCL load + VoxelGrid", theirs,
                load_s, voxel_s, voxels);
    std::printf("%-28s %10.2f   (pipeline time / PCL time)\n", "ratio", ours / theirs);
    std::printf("target: <= 0.5x PCL load + VoxelGrid at %.0f m: %s\n", cell, met(ours / theirs <= 0.5));
    print_rss("grid scenario");

    // Write every layer as `ridgeline grid` does, then load the directory as `plan` does.
    const std::string out = dir + "/bench_terrain_grid_" + std::to_string(static_cast<int>(cell)) + "m";
    ::mkdir(out.c_str(), 0755);
    double write_s = INFINITY;
    double read_s = INFINITY;
    for (int r = 0; r < std::max(repeat, 1) && ok; ++r) {
      t0 = Clock::now();
      ok = write_grid_layers(best, out);
      write_s = std::min(write_s, since(t0));
      t0 = Clock::now();
      auto loaded = ridgeline::pipeline::load_grid_directory(out, std::size_t{1} << 28, {"elevation"});
      read_s = std::min(read_s, since(t0));
      if (!loaded) {
        std::fprintf(stderr, "load_grid_directory: %s\n", loaded.error().message.c_str());
        ok = false;
      }
    }
    remove_grid_layers(out);
    if (!ok) {
      return false;
    }
    const double cells_m = static_cast<double>(g.cell_count()) / 1e6;
    const double write_target = cells_m < 4.0 ? 0.5 : 2.0;
    std::printf("%-28s %10.3f   (7 GeoTIFF layers of %.1f M cells, write_geotiff as `ridgeline grid`; best of %d)\n",
                "write grid layers", write_s, cells_m, std::max(repeat, 1));
    // The targets are for the sizes (~2 M and ~9 M cells); a smaller grid (--quick) only
    // shows where it stands against the nearer one.
    const double target_cells_m = cells_m < 4.0 ? 2.0 : 9.0;
    const bool at_size = cells_m > 0.5 * target_cells_m;
    std::printf("target: <= %.1f s for ~%.0f M cells: %.2f of it, %s\n", write_target, target_cells_m,
                write_s / write_target,
                at_size ? met(write_s <= write_target) : "not judged (this grid is far smaller than the target's)");
    std::printf("%-28s %10.3f   (load_grid_directory, cost + elevation, as `plan`)\n", "load grid directory", read_s);
    if (cells_m >= 4.0) {
      std::printf("target: <= 0.5 s for ~9 M cells: %.2f of it, %s\n", read_s / 0.5, met(read_s <= 0.5));
    }
    print_rss("write + load");
  }
  std::remove(path.c_str());
  return ok;
}

// The binning alone: rasterize against PCL VoxelGrid on the same points, best of `repeat` runs.
bool bench_binning(const rt::PointCloud& cloud, double cell, int repeat, std::size_t max_cells) {
  Clock::time_point t0;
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
    auto geometry = rt::geometry_from_bounds(b, cell, max_cells);
    auto grid = rt::rasterize(cloud, *geometry);
    bin_best = std::min(bin_best, since(t0));
    if (!grid) {
      return false;
    }
  }
  std::printf("\n%-28s %10s\n", "binning, same cloud", "time [s]");
  std::printf("%-28s %10.3f\n", "ridgeline rasterize", bin_best);
  std::printf("%-28s %10.3f   (%zu voxels)\n", "PCL VoxelGrid", voxel_best, voxels);
  std::printf("%-28s %10.2f   (VoxelGrid time / rasterize time; >= 1 means at least as fast: %s)\n", "ratio",
              voxel_best / bin_best, voxel_best >= bin_best ? "met" : "MISSED");
  std::printf("target: >= 10x VoxelGrid (issue 13): %.2f of it, %s\n", voxel_best / bin_best / 10.0,
              met(voxel_best >= 10.0 * bin_best));
  print_rss("binning");
  return true;
}
}  // namespace

int main(int argc, char** argv) {
  double points = 10e6;
  double cell = 0.5;
  int repeat = 3;
  std::string dir = "/tmp";
  bool read_only = false;
  bool binning_only = false;
  bool scenario = true;
  double scenario_points = 10e6;
  double size_x = 32000.0;
  double size_y = 27000.0;
  for (int i = 1; i < argc; i += 2) {
    if (std::strcmp(argv[i], "--read-only") == 0) {
      read_only = true;
      --i;
    } else if (std::strcmp(argv[i], "--binning-only") == 0) {
      binning_only = true;
      --i;
    } else if (std::strcmp(argv[i], "--quick") == 0) {
      // CI-smoke size: a tenth of the points on a tenth of the area, one timed run.
      points = 1e6;
      scenario_points = 1e6;
      size_x = 10000.0;
      size_y = 8500.0;
      repeat = 1;
      --i;
    } else if (std::strcmp(argv[i], "--no-scenario") == 0) {
      scenario = false;
      --i;
    } else if (i + 1 >= argc) {
      break;
    } else if (std::strcmp(argv[i], "--dir") == 0) {
      dir = argv[i + 1];
    } else if (std::strcmp(argv[i], "--points") == 0) {
      points = std::atof(argv[i + 1]);
    } else if (std::strcmp(argv[i], "--scenario-points") == 0) {
      scenario_points = std::atof(argv[i + 1]);
    } else if (std::strcmp(argv[i], "--size-m") == 0) {
      if (std::sscanf(argv[i + 1], "%lfx%lf", &size_x, &size_y) != 2 || !(size_x > 0.0) || !(size_y > 0.0)) {
        std::fprintf(stderr, "--size-m takes WxH in metres, e.g. 32000x27000\n");
        return 2;
      }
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
  if (binning_only) {
    return bench_binning(cloud, cell, repeat, ridgeline::kDefaultMaxCells) ? 0 : 1;
  }
  const double ply_mbs = bench_ply_read(cloud, dir, repeat);
  if (!(ply_mbs > 0.0)) {
    return 1;
  }
  print_rss("read binary PLY");
  for (const auto encoding : {rt::PcdEncoding::kBinary, rt::PcdEncoding::kBinaryCompressed}) {
    const bool compressed = encoding == rt::PcdEncoding::kBinaryCompressed;
    const std::string path = dir + (compressed ? "/bench_terrain_read_c.pcd" : "/bench_terrain_read.pcd");
    if (!bench_read(
            compressed ? "read PCD binary_compressed" : "read PCD binary", cloud, path, repeat, repeat,
            [&] { return rt::write_pcd(path, cloud, encoding); }, "PCL loadPCDFile",
            [&path] {
              pcl::PCLPointCloud2 blob;
              return pcl::io::loadPCDFile(path, blob) == 0 ? static_cast<std::size_t>(blob.width) * blob.height : 0;
            },
            1000.0, 0.0)) {
      return 1;
    }
  }
  {
    const std::string path = dir + "/bench_terrain_read.las";
    if (!bench_read(
            "read LAS (format 0)", cloud, path, repeat, 0, [&] { return rt::write_las(path, cloud, 0.001); }, "",
            nullptr, 1000.0, ply_mbs)) {
      return 1;
    }
  }
  {
    // PCL 1.12 has no plain XYZ reader (ASCIIReader needs a field layout per file): the peer is
    // the straightforward std::ifstream >> x >> y >> z loop, timed once (it is slow).
    const std::string path = dir + "/bench_terrain_read.xyz";
    if (!bench_read(
            "read XYZ text", cloud, path, repeat, 0, [&] { return rt::write_xyz(path, cloud); },
            "ifstream >> x >> y >> z",
            [&path] {
              std::ifstream in(path);
              std::vector<Eigen::Vector3d> pts;
              double x = 0;
              double y = 0;
              double z = 0;
              while (in >> x >> y >> z) {
                pts.emplace_back(x, y, z);
              }
              return pts.size();
            },
            200.0, 0.0)) {
      return 1;
    }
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
  for (const auto& t : best.timings) {
    std::printf("%-28s %10.3f\n", t.stage.c_str(), t.seconds);
  }
  std::printf("%-28s %10.3f   (target < 3 s: %s)\n", "total after read", best_total,
              best_total < 3.0 ? "met" : "MISSED");
  print_rss("pipeline");

  // The feature and cost stages one by one, on the same grid.
  const auto& z = best.grid.layer(rg::layers::kElevation);
  const auto& v = params.vehicle;
  auto time_it = [](const char* name, auto&& f) {
    const auto t = Clock::now();
    f();
    std::printf("  %-26s %10.3f\n", name, since(t));
  };
  std::printf("\n%-28s %10s\n", "feature stages", "time [s]");
  time_it("slope (Horn)", [&] { (void)rg::compute_slope_deg(g, z); });
  time_it("roughness (plane fit)", [&] { (void)rt::compute_roughness(g, z, v.roughness_radius_m); });
  time_it("step (rise/drop)", [&] { (void)rt::compute_step(g, z, v.step_radius_m); });
  time_it("gully", [&] { (void)rt::compute_gully_depth(g, z, v.gully_max_width_m, v.gully_min_depth_m); });
  time_it("cost + EDT inflation", [&] { (void)rt::compute_cost(best.grid, v); });
  time_it("EDT alone", [&] { (void)rg::obstacle_distance(best.traversability.cost); });

  if (!bench_binning(cloud, cell, repeat, params.max_cells)) {
    return 1;
  }
  if (scenario && !bench_scenario(scenario_points, size_x, size_y, {20.0, 10.0}, dir, std::min(repeat, 2))) {
    return 1;
  }
  return 0;
}
