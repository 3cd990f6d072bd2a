#include "ridgeline/terrain/TerrainIo.hpp"

#include "IoUtil.hpp"

namespace ridgeline::terrain {
namespace {

// Raster formats by extension: ESRI ASCII (read by hand) and the GDAL drivers of elevation data.
bool is_raster_extension(const std::string& ext) {
  static const char* const kExtensions[] = {"asc", "tif", "tiff", "hgt", "dem", "dt0", "dt1", "dt2",
                                            "img", "vrt", "bil",  "flt", "grd", "nc",  "adf"};
  for (const char* e : kExtensions) {
    if (ext == e) {
      return true;
    }
  }
  return false;
}

}  // namespace

const char* to_string(UpAxis axis) {
  switch (axis) {
    case UpAxis::kX:
      return "x";
    case UpAxis::kY:
      return "y";
    case UpAxis::kZ:
      return "z";
    default:
      return "auto";
  }
}

Expected<UpAxis> up_axis_from_string(const std::string& name) {
  for (UpAxis a : {UpAxis::kAuto, UpAxis::kX, UpAxis::kY, UpAxis::kZ}) {
    if (name == to_string(a)) {
      return a;
    }
  }
  return Error{ErrorCode::kInvalidArgument, "up axis must be auto, x, y or z, not '" + name + "'"};
}

Expected<TerrainKind> terrain_kind_of(const std::string& path) {
  const std::string ext = detail::lower_extension(path);
  if (ext == "xyz" || ext == "txt" || ext == "csv" || ext == "pts" || ext == "las" || ext == "laz" || ext == "pcd" ||
      ext == "ply") {
    return TerrainKind::kPointCloud;
  }
  if (ext == "obj" || ext == "stl" || ext == "gltf" || ext == "glb" || ext == "dae" || ext == "off" || ext == "fbx" ||
      ext == "3ds") {
    return TerrainKind::kMesh;
  }
  if (ext == "bt" || ext == "ot") {
    return TerrainKind::kOctree;
  }
  if (is_raster_extension(ext)) {
    return TerrainKind::kRaster;
  }
  return Error{ErrorCode::kUnsupported,
               path + ": unknown terrain format '." + ext +
                   "' (clouds: .xyz .txt .csv .las .pcd .ply; meshes: .obj .stl .gltf .glb .dae .off .fbx .3ds "
                   "(a mesh in .ply: read_mesh); OcTrees: .bt .ot; rasters: .asc .tif .hgt .dem .dt0-.dt2 .img .vrt "
                   ".bil .flt .grd .nc .adf)"};
}

namespace {

Expected<PointCloud> read_cloud_by_extension(const std::string& path, const LoadOptions& options) {
  const std::string ext = detail::lower_extension(path);
  if (ext == "las" || ext == "laz") {
    return read_las(path, options);
  }
  if (ext == "pcd") {
    return read_pcd(path, options);
  }
  if (ext == "ply") {
    return read_ply_cloud(path, options);
  }
  if (ext == "xyz" || ext == "txt" || ext == "csv" || ext == "pts") {
    return read_xyz(path, options);
  }
  return Error{ErrorCode::kUnsupported, path + ": not a point cloud format (.xyz .txt .csv .pts .las .pcd .ply)"};
}

}  // namespace

Expected<PointCloud> read_point_cloud(const std::string& path, const LoadOptions& options) {
  auto cloud = read_cloud_by_extension(path, options);
  if (cloud && options.on_cloud) {
    options.on_cloud(*cloud);
  }
  return cloud;
}

Expected<grid::Raster> read_raster(const std::string& path, std::size_t max_cells) {
  const std::string ext = detail::lower_extension(path);
  if (ext == "asc") {
    return read_esri_ascii(path, max_cells);
  }
  if (is_raster_extension(ext)) {
    return read_geotiff(path, max_cells);
  }
  return Error{ErrorCode::kUnsupported, path + ": not a raster format (.asc .tif .hgt .dem .img .vrt ...)"};
}

}  // namespace ridgeline::terrain
