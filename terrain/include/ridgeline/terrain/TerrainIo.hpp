#pragma once

#include <cmath>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "ridgeline/grid/Crs.hpp"
#include "ridgeline/grid/Expected.hpp"
#include "ridgeline/grid/LayeredGrid.hpp"
#include "ridgeline/grid/Limits.hpp"
#include "ridgeline/grid/Progress.hpp"
#include "ridgeline/terrain/EsriAscii.hpp"
#include "ridgeline/terrain/PointCloud.hpp"

namespace ridgeline::terrain {

//! Which axis of a mesh file points up (meshes only; see read_mesh).
enum class UpAxis { kAuto, kX, kY, kZ };
//! "auto", "x", "y", "z".
const char* to_string(UpAxis axis);
//! The axis of one of those names; kInvalidArgument names the text otherwise.
Expected<UpAxis> up_axis_from_string(const std::string& name);

//! The LAS classes kept when LoadOptions::classes is empty: all but 7 (low noise) and 18 (high noise).
bool is_noise_class(int code);

//! Options shared by the point-cloud and mesh loaders.
struct LoadOptions {
  //! Refuse inputs with more points (or mesh vertices) than this before allocating them [points].
  std::size_t max_points{kDefaultMaxPoints};
  //! Refuse text files (XYZ) larger than this before reading them [bytes].
  std::size_t max_file_bytes{kDefaultMaxFileBytes};
  //! Drop NaN/inf points instead of failing (organised PCD clouds always drop their NaN points).
  bool skip_invalid_points{false};
  //! Give up on a mesh import after this long [s]. assimp runs in a child process, so a file that
  //! crashes it or makes it loop fails with an Error instead of taking the caller down.
  double import_timeout_s{300.0};
  //! LAS: the classification codes to keep (0-255); empty keeps every class but the noise ones
  //! (is_noise_class). Other formats have no classes and ignore it.
  std::vector<int> classes;
  //! LAS: keep the points flagged withheld (dropped by default, as the LAS specification asks).
  bool keep_withheld{false};
  //! Meshes: the file's up axis (kAuto: the format's metadata, else z, with a warning when the
  //! mesh is taller than wide).
  UpAxis up_axis{UpAxis::kAuto};
  //! Called as the load goes; returning false cancels it (kCancelled).
  grid::ProgressCallback progress;
  //! Called with each cloud (read_point_cloud) or mesh (read_mesh) as read, in the file's units,
  //! before a pipeline reprojects, filters or grids it: how a caller of build_terrain_map sees the
  //! class counts, warnings and point spacing of its input. May be empty.
  std::function<void(const PointCloud&)> on_cloud;
  std::function<void(const TriangleMesh&)> on_mesh;
};

/**
 * XYZ text: one point per line, `x y z` separated by spaces, tabs, commas or semicolons; extra
 * columns are ignored; `#` starts a comment; a first line that is not numeric is taken as a column
 * header. Errors name the file and line (too few columns, a number that is not finite, no points).
 */
Expected<PointCloud> read_xyz(const std::string& path, const LoadOptions& options = {});
//! Writes `x y z` lines with millimetre precision, atomically.
Status write_xyz(const std::string& path, const PointCloud& cloud);

/**
 * LAS 1.2-1.4, uncompressed, point data formats 0-3 and 6-8, read by hand (ASPRS LAS 1.4 R15):
 * X/Y/Z records scaled and offset by the header; the stored cloud's offset_m is the header offset.
 * Classes: formats 0-5 keep theirs in the 5 low bits of the classification byte (bit 7: withheld),
 * formats 6-10 in a byte of their own (withheld: bit 2 of the flags byte). Points flagged withheld
 * (unless options.keep_withheld) and of classes not in options.classes are dropped; cloud.classes
 * counts every class of the file and the dropped points; no point left is a kInvalidArgument.
 * CRS (cloud.crs, in the file's units: nothing is reprojected here): the OGC WKT VLR or EVLR
 * (record 2112) when the global encoding says WKT (LAS 1.4) or there are no GeoKeys, else the
 * GeoKey directory (LASF_Projection 34735, with 34736 doubles and 34737 ASCII): the EPSG code of
 * ProjectedCSTypeGeoKey or GeographicTypeGeoKey, the linear unit of ProjLinearUnitsGeoKey, and the
 * vertical unit of VerticalUnitsGeoKey (or of the EPSG VerticalCSTypeGeoKey). A CRS that cannot be
 * read (user-defined keys, an unparsable WKT) stays unknown with the reason in cloud.warnings.
 * LAZ (a `.laz` name or the compression bit of the point format) fails with kUnsupported and says
 * to decompress it (`laszip -i in.laz -o out.las`). Header checks: signature, version, header size,
 * point data offset, record length against the format, point count against the file size, finite
 * non-zero scales; the errors name the file and the field.
 */
Expected<PointCloud> read_las(const std::string& path, const LoadOptions& options = {});
//! Writes LAS 1.2 point format 0 with the given scale [m] (offset = the cloud's minimum), atomically.
Status write_las(const std::string& path, const PointCloud& cloud, double scale_m = 0.001);

/**
 * PCD (ascii, binary, binary_compressed with a bounds-checked LZF; read by hand, since PCL's reader
 * crashed on malformed files) and PLY (ascii, binary; float or double x/y/z; other properties
 * ignored; the header is checked here; binary vertices of a fixed record size are then read here
 * in large blocks, bounds-checked against the size the header implies; other layouts, ascii
 * among them, PCL reads in a child process, as read_mesh does with assimp). Errors name the file
 * and what the reader or the field check found (a file shorter than its header says: "truncated").
 */
Expected<PointCloud> read_pcd(const std::string& path, const LoadOptions& options = {});
Expected<PointCloud> read_ply_cloud(const std::string& path, const LoadOptions& options = {});
//! PCD data encodings.
enum class PcdEncoding { kAscii, kBinary, kBinaryCompressed };
/**
 * Writes a PCD through PCL, atomically: x y z in the map frame (offset_m added back) as float32,
 * the type PCL's typed loaders (pcl::PointXYZ) require. float32 keeps 1 mm only below 8192 m: a
 * UTM cloud (eastings and northings of 10^5 to 10^7 m) is rounded by 8 to 500 mm, so write
 * georeferenced clouds as LAS (write_las: scaled integers with an offset, exact to its scale).
 */
Status write_pcd(const std::string& path, const PointCloud& cloud, PcdEncoding encoding = PcdEncoding::kBinary);
//! Writes a binary little-endian PLY point cloud (float x y z, rounded as write_pcd's), atomically.
Status write_ply_cloud(const std::string& path, const PointCloud& cloud);

/**
 * A mesh through assimp (OBJ, PLY, STL, glTF/GLB, DAE, OFF, ... everything assimp imports),
 * triangulated, all meshes of the scene merged with their node transforms applied, in a z-up
 * frame (x east, y north, z up). options.up_axis names the file's up axis: y is turned z-up by
 * (x, y, z) -> (x, -z, y), x by (x, y, z) -> (y, z, x) (both rotations). kAuto takes y for glTF/GLB
 * (y-up by its specification) and files whose metadata says UpAxis = Y (FBX; Collada files are
 * y-up after assimp's import), else z (OBJ, STL, PLY, OFF carry no axis convention), and adds a
 * warning to mesh.warnings when the result's vertical extent exceeds its horizontal one (the
 * geometric mean of the x and y extents), naming the --up that would fit. Each mesh of
 * the file becomes one TriangleMesh::Part with its material's colour (the vehicle model in the
 * renderer uses them).
 *
 * assimp imports in a forked child process: a file on which it crashes, aborts, runs out of
 * address space (8 GiB beyond the caller's) or runs past options.import_timeout_s fails with an
 * Error that names the file (kParse; kLimitExceeded with limit "import_timeout_s"), and the caller's
 * process is untouched. The progress callback is polled while the child runs, so a cancel ends
 * the import at once.
 */
Expected<TriangleMesh> read_mesh(const std::string& path, const LoadOptions& options = {});
//! Writes a Wavefront OBJ (`v` and `f` lines), atomically.
Status write_obj(const std::string& path, const TriangleMesh& mesh);

/**
 * A raster through GDAL as a Raster: band 1, nodata as NaN, north-up geotransforms only (rotated
 * ones are refused), square cells, the file's CRS in geometry.crs. `.tif`/`.tiff` names are
 * opened with the GTiff driver only; any other name with every raster driver GDAL has (SRTM
 * `.hgt`, DTED, `.img`, VRT, ...). No reprojection or resampling: see load_raster. Errors name
 * the file.
 */
Expected<grid::Raster> read_geotiff(const std::string& path, std::size_t max_cells = std::size_t{1} << 28);

//! Resampling kernels, as `gdalwarp -r`.
enum class Resample { kNearest, kBilinear, kCubic };
const char* to_string(Resample r);
Expected<Resample> resample_from_string(const std::string& name);

//! How a raster becomes a grid in metres.
struct RasterLoadOptions {
  //! Refuse rasters (the file's, and the warped result) with more cells than this [cells].
  std::size_t max_cells{std::size_t{1} << 28};
  //! Cell size of the result; 0 keeps the raster's own (or, when reprojecting, GDAL's choice,
  //! which keeps the number of cells along the diagonal) [m].
  double cell_size_m{0.0};
  Resample resample{Resample::kBilinear};
  //! Taken as the raster's CRS instead of the file's (for files without one), as `-s_srs`.
  grid::Crs source_crs;
  //! Reproject to this CRS. Unknown: a metric CRS is kept, and a CRS in degrees or feet is
  //! reprojected to the WGS 84 / UTM zone of the raster's centre.
  grid::Crs target_crs;
};

/**
 * Reads a raster (ESRI ASCII grid with its `.prj`, or any GDAL raster as read_geotiff) and turns
 * it into square cells in metres: reprojected (PROJ through GDAL's warper) when its CRS is not in
 * metres or `target_crs` is given, resampled to `cell_size_m` with `resample` (GDAL's kernels,
 * which skip nodata cells, so every cell whose centre lies inside the valid data gets a value),
 * elevations in feet (band unit or vertical CRS) converted to metres. Each such step adds one
 * line to `notes`. The result's geometry.crs is the CRS of its cells (unknown if the file had none).
 */
Expected<grid::Raster> load_raster(const std::string& path, const RasterLoadOptions& options,
                                   std::vector<std::string>* notes = nullptr);
//! Writes a Float32 GeoTIFF (deflate-compressed) with NaN written as `nodata`, atomically.
Status write_geotiff(const std::string& path, const grid::Raster& raster, double nodata = -9999.0);
/**
 * write_geotiff of geometry.cell_count() values laid out as Raster::values, read in place (no
 * copy of the layer), with infinite values written as `infinity_as` (NaN: as nodata). Safe to
 * call for different files on several threads at once. `float_predictor` (TIFF predictor 3)
 * shrinks smooth surfaces such as elevation; without it (no predictor) derived layers full of
 * repeated values and noise come out smaller and decode about 20 % faster.
 */
Status write_geotiff(const std::string& path, const grid::GridGeometry& geometry, const float* values,
                     double nodata = -9999.0, float infinity_as = INFINITY, bool float_predictor = true);

//! What load_terrain_file() recognised in a file.
enum class TerrainKind { kPointCloud, kMesh, kOctree, kRaster };

//! The kind of terrain a file name denotes (by extension, case-insensitive), or an Error.
Expected<TerrainKind> terrain_kind_of(const std::string& path);

//! Reads any supported point cloud by extension: .xyz/.txt/.csv, .las (.laz refused), .pcd, .ply.
Expected<PointCloud> read_point_cloud(const std::string& path, const LoadOptions& options = {});
//! Reads a raster by extension: .asc (ESRI ASCII grid, with the CRS of a `.prj` beside it) or any
//! other raster GDAL reads (see read_geotiff), as stored.
Expected<grid::Raster> read_raster(const std::string& path, std::size_t max_cells = std::size_t{1} << 28);

}  // namespace ridgeline::terrain
