// `ridgeline terrain-gen`: seeded synthetic mountains as a cloud, mesh, raster or OcTree.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <memory>

#include "cli/Checks.hpp"
#include "cli/Cli.hpp"
#include "cli/Limits.hpp"
#include "ridgeline/terrain/EsriAscii.hpp"
#include "ridgeline/terrain/OctreeGround.hpp"
#include "ridgeline/terrain/SyntheticTerrain.hpp"
#include "ridgeline/terrain/TerrainIo.hpp"

namespace ridgeline::cli {
namespace {

struct TerrainGenOptions {
  terrain::SyntheticTerrainParams params;
  std::string out;
  double cell_m{0.5};
  double mesh_spacing_m{1.0};
  double octree_resolution_m{0.2};
  InputLimits limits;
};

// Refuses outputs over the point or cell limit before anything is generated.
void check_size_or_exit(const TerrainGenOptions& o, const std::string& ext) {
  const double area = o.params.size_m * o.params.size_m;
  const bool cloud = ext != "obj" && ext != "asc" && ext != "tif" && ext != "tiff";
  const double points =
      cloud ? area * o.params.points_per_m2 : (ext == "obj" ? area / (o.mesh_spacing_m * o.mesh_spacing_m) : 0.0);
  if (points > static_cast<double>(o.limits.max_points)) {
    throw CliError(kExitBadInput, o.out + ": about " + std::to_string(static_cast<unsigned long long>(points)) +
                                      " points exceed the limit of " + std::to_string(o.limits.max_points) +
                                      " (raise it with --max-points)");
  }
  const double cells = (ext == "asc" || ext == "tif" || ext == "tiff") ? area / (o.cell_m * o.cell_m) : 0.0;
  if (cells > static_cast<double>(o.limits.max_cells)) {
    throw CliError(kExitBadInput, o.out + ": about " + std::to_string(static_cast<unsigned long long>(cells)) +
                                      " cells exceed the limit of " + std::to_string(o.limits.max_cells) +
                                      " (raise it with --max-cells)");
  }
}

int run_terrain_gen(const TerrainGenOptions& o) {
  std::string ext =
      o.out.substr(o.out.find_last_of('.') == std::string::npos ? o.out.size() : o.out.find_last_of('.') + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  check_size_or_exit(o, ext);
  // SIGINT/SIGTERM: generation runs to its end, then nothing is written (outputs are atomic, so
  // an interrupted write leaves no file either).
  InterruptGuard interrupt_guard;
  const terrain::SyntheticTerrain terrain(o.params);
  InterruptGuard::throw_if_interrupted("terrain-gen");
  if (ext == "xyz" || ext == "txt" || ext == "las" || ext == "pcd" || ext == "ply" || ext == "bt") {
    const terrain::PointCloud cloud = terrain.point_cloud();
    InterruptGuard::throw_if_interrupted("terrain-gen");
    if (ext == "pcd" || ext == "ply") {
      // PCD and PLY keep float32 coordinates: past 8192 m they round by more than half a millimetre.
      const terrain::Bounds3 b = terrain::bounds_of(cloud);
      const double far = std::max(b.min_m.cwiseAbs().maxCoeff(), b.max_m.cwiseAbs().maxCoeff());
      if (far > 8192.0) {
        std::fprintf(stderr,
                     "ridgeline: warning: %s stores float32 coordinates; at %.0f m they round by up to %.2g m "
                     "(write .las for exact ones)\n",
                     o.out.c_str(), far, std::ldexp(far, -24));
      }
    }
    if (ext == "las") {
      check_or_exit(terrain::write_las(o.out, cloud));
    } else if (ext == "pcd") {
      check_or_exit(terrain::write_pcd(o.out, cloud, terrain::PcdEncoding::kBinaryCompressed));
    } else if (ext == "ply") {
      check_or_exit(terrain::write_ply_cloud(o.out, cloud));
    } else if (ext == "bt") {
      check_or_exit(terrain::write_octree(o.out, cloud, o.octree_resolution_m));
    } else {
      check_or_exit(terrain::write_xyz(o.out, cloud));
    }
    std::printf("wrote       %s: %zu points over %.0f x %.0f m (seed %llu)\n", o.out.c_str(), cloud.size(),
                o.params.size_m, o.params.size_m, static_cast<unsigned long long>(o.params.seed));
  } else if (ext == "obj") {
    const TriangleMesh mesh = terrain.mesh(o.mesh_spacing_m);
    InterruptGuard::throw_if_interrupted("terrain-gen");
    check_or_exit(terrain::write_obj(o.out, mesh));
    std::printf("wrote       %s: %zu vertices, %zu triangles (seed %llu)\n", o.out.c_str(), mesh.vertices.size(),
                mesh.triangles.size(), static_cast<unsigned long long>(o.params.seed));
  } else if (ext == "asc" || ext == "tif" || ext == "tiff") {
    const grid::Raster raster = terrain.raster(o.cell_m);
    InterruptGuard::throw_if_interrupted("terrain-gen");
    check_or_exit(ext == "asc" ? terrain::write_esri_ascii(o.out, raster) : terrain::write_geotiff(o.out, raster));
    std::printf("wrote       %s: %d x %d cells of %.3f m (seed %llu)\n", o.out.c_str(), raster.geometry.width,
                raster.geometry.height, o.cell_m, static_cast<unsigned long long>(o.params.seed));
  } else {
    throw CliError(kExitUsage, "--out: unknown format '." + ext +
                                   "' (clouds .xyz .las .pcd .ply, OcTree .bt, mesh .obj, rasters .asc .tif)");
  }
  return kExitOk;
}

}  // namespace

void register_terrain_gen(CLI::App& app, Runner& run) {
  auto o = std::make_shared<TerrainGenOptions>();
  CLI::App* sub = app.add_subcommand("terrain-gen", "Generate seeded synthetic mountain terrain (format from --out)");
  sub->add_option("--seed", o->params.seed, "Random seed");
  sub->add_option("--size", o->params.size_m, "Edge of the square area [m]")
      ->check(finite_number())
      ->check(CLI::Range(1.0, 1e5));
  sub->add_option("--out", o->out, "Output: .xyz .las .pcd .ply (cloud), .bt (OcTree), .obj (mesh), .asc .tif (raster)")
      ->check(non_empty_path())
      ->required();
  sub->add_option("--density", o->params.points_per_m2, "Cloud points per m^2")
      ->check(finite_number())
      ->check(CLI::Range(0.01, 1000.0));
  sub->add_option("--relief", o->params.relief_m, "Relief scale [m]")->check(finite_number(NumberRange::kNonNegative));
  sub->add_option("--wavelength", o->params.feature_wavelength_m, "Wavelength of the largest ridges [m]")
      ->check(finite_number(NumberRange::kPositive));
  sub->add_option("--gullies", o->params.gullies, "Number of carved gullies")->check(CLI::Range(0, 1000));
  sub->add_option("--rocks", o->params.rocks_per_ha, "Rocks per hectare")
      ->check(finite_number(NumberRange::kNonNegative))
      ->check(CLI::Range(0.0, terrain::kMaxObjectsPerHa));
  sub->add_option("--trees", o->params.trees_per_ha, "Trees per hectare (cloud only)")
      ->check(finite_number(NumberRange::kNonNegative))
      ->check(CLI::Range(0.0, terrain::kMaxObjectsPerHa));
  sub->add_option("--noise", o->params.noise_sigma_m, "Cloud noise sigma [m]")
      ->check(finite_number(NumberRange::kNonNegative));
  sub->add_option("--gaps", o->params.gaps_per_ha, "Occlusion gaps per hectare (cloud only)")
      ->check(finite_number(NumberRange::kNonNegative))
      ->check(CLI::Range(0.0, terrain::kMaxObjectsPerHa));
  sub->add_option("--cell", o->cell_m, "Raster cell size [m]")->check(finite_number(NumberRange::kPositive));
  sub->add_option("--mesh-spacing", o->mesh_spacing_m, "Mesh vertex spacing [m]")
      ->check(finite_number(NumberRange::kPositive));
  sub->add_option("--octree-resolution", o->octree_resolution_m, "OcTree voxel size [m]")
      ->check(finite_number(NumberRange::kPositive));
  add_limit_options(*sub, o->limits, kLimitPoints | kLimitCells);
  sub->callback([o, &run] { run = [o] { return run_terrain_gen(*o); }; });
}

}  // namespace ridgeline::cli
