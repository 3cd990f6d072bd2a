// GeoTIFF rasters through GDAL (the only file of ridgeline::terrain that includes GDAL).
#include <cpl_conv.h>
#include <cpl_error.h>
#include <cpl_string.h>
#include <gdal.h>

#include <cmath>
#include <mutex>
#include <string>

#include "IoUtil.hpp"
#include "OgrCrs.hpp"
#include "ridgeline/terrain/AtomicFile.hpp"
#include "ridgeline/terrain/TerrainIo.hpp"

namespace ridgeline::terrain {
namespace {

using detail::QuietGdal;
using detail::register_gdal;

}  // namespace

Expected<Raster> read_geotiff(const std::string& path, std::size_t max_cells) {
  register_gdal();
  QuietGdal quiet;
  // Only the GeoTIFF driver: probing every driver GDAL has would expose dozens of parsers to
  // files that are named .tif but are something else.
  static const char* const kDrivers[] = {"GTiff", nullptr};
  GDALDatasetH ds = GDALOpenEx(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, kDrivers, nullptr, nullptr);
  if (ds == nullptr) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (f == nullptr) {
      return detail::io_error(path, std::strerror(errno));
    }
    std::fclose(f);
    return detail::parse_error(path, "GDAL could not open the raster" + QuietGdal::last());
  }
  struct Closer {
    GDALDatasetH ds;
    ~Closer() { GDALClose(ds); }
  } closer{ds};
  const int w = GDALGetRasterXSize(ds);
  const int h = GDALGetRasterYSize(ds);
  if (GDALGetRasterCount(ds) < 1 || w <= 0 || h <= 0) {
    return detail::parse_error(path, "the raster has no band or no cells");
  }
  if (static_cast<double>(w) * h > static_cast<double>(max_cells)) {
    return Error{ErrorCode::kLimitExceeded, path + ": raster of " + std::to_string(w) + "x" + std::to_string(h) +
                                                " cells exceeds the limit of " + std::to_string(max_cells) + " cells",
                 "max_cells"};
  }
  double gt[6];
  if (GDALGetGeoTransform(ds, gt) != CE_None) {
    return detail::parse_error(path, "the raster has no geotransform (cell size and origin unknown)");
  }
  if (gt[2] != 0.0 || gt[4] != 0.0) {
    return Error{ErrorCode::kUnsupported, path + ": rotated or sheared geotransforms are not supported"};
  }
  const double cell = gt[1];
  if (!(cell > 0.0) || !std::isfinite(cell) || std::abs(std::abs(gt[5]) - cell) > 1e-9 * cell) {
    return Error{ErrorCode::kUnsupported, path + ": cells must be square with a positive size (got " +
                                              std::to_string(gt[1]) + " x " + std::to_string(gt[5]) + ")"};
  }
  const bool north_up = gt[5] < 0.0;
  GDALRasterBandH band = GDALGetRasterBand(ds, 1);
  // GDAL allocates a whole strip or tile to read one row, and a lying header can declare blocks
  // far larger than the raster (found by fuzz_geotiff): blocks count against the cell limit too.
  int block_w = 0;
  int block_h = 0;
  GDALGetBlockSize(band, &block_w, &block_h);
  // Pixel-interleaved files read every band's samples with band 1, so bands count as well (a
  // 300-byte file declared 24944 bands).
  const int bands = GDALGetRasterCount(ds);
  const double block_cells = static_cast<double>(block_w) * block_h * bands;
  if (block_cells > static_cast<double>(max_cells) ||
      block_cells > 4.0 * static_cast<double>(w) * h * bands + 1048576.0) {
    return Error{ErrorCode::kLimitExceeded,
                 path + ": TIFF blocks of " + std::to_string(block_w) + "x" + std::to_string(block_h) + " cells x " +
                     std::to_string(bands) + " band(s) for a " + std::to_string(w) + "x" + std::to_string(h) +
                     " raster exceed the limit of " + std::to_string(max_cells) + " cells (or the raster's size)",
                 "max_cells"};
  }
  int has_nodata = 0;
  const double nodata = GDALGetRasterNoDataValue(band, &has_nodata);
  Raster r;
  r.geometry.width = w;
  r.geometry.height = h;
  r.geometry.resolution_m = cell;
  r.geometry.origin_m = Position(gt[0], north_up ? gt[3] + gt[5] * h : gt[3]);
  if (const OGRSpatialReferenceH srs = GDALGetSpatialRef(ds); srs != nullptr) {
    r.geometry.crs = detail::crs_of(*OGRSpatialReference::FromHandle(srs));
  }
  r.values.assign(r.geometry.cell_count(), NAN);
  std::vector<float> row(static_cast<std::size_t>(w));
  for (int file_row = 0; file_row < h; ++file_row) {
    if (GDALRasterIO(band, GF_Read, 0, file_row, w, 1, row.data(), w, 1, GDT_Float32, 0, 0) != CE_None) {
      return detail::parse_error(path, "GDAL could not read row " + std::to_string(file_row) + QuietGdal::last());
    }
    const int y = north_up ? h - 1 - file_row : file_row;
    float* out = r.values.data() + static_cast<std::size_t>(y) * w;
    for (int x = 0; x < w; ++x) {
      const float v = row[static_cast<std::size_t>(x)];
      if (std::isnan(v) ||
          (has_nodata != 0 && static_cast<double>(v) == static_cast<double>(static_cast<float>(nodata)))) {
        out[x] = NAN;
      } else if (!std::isfinite(v)) {
        return detail::parse_error(
            path, "cell (" + std::to_string(x) + ", row " + std::to_string(file_row) + " from the top) is infinite");
      } else {
        out[x] = v;
      }
    }
  }
  return r;
}

Status write_geotiff(const std::string& path, const Raster& raster, double nodata) {
  const auto& g = raster.geometry;
  if (raster.values.size() != g.cell_count() || g.empty()) {
    return Error{ErrorCode::kInvalidArgument, path + ": raster values do not match its geometry"};
  }
  register_gdal();
  QuietGdal quiet;
  GDALDriverH driver = GDALGetDriverByName("GTiff");
  if (driver == nullptr) {
    return Error{ErrorCode::kUnsupported, path + ": this GDAL has no GTiff driver"};
  }
  AtomicFile file(path);
  char** options = nullptr;
  options = CSLSetNameValue(options, "COMPRESS", "DEFLATE");
  options = CSLSetNameValue(options, "PREDICTOR", "3");
  GDALDatasetH ds = GDALCreate(driver, file.temp_path().c_str(), g.width, g.height, 1, GDT_Float32, options);
  CSLDestroy(options);
  if (ds == nullptr) {
    return detail::io_error(path, "GDAL could not create the GeoTIFF" + QuietGdal::last());
  }
  double gt[6] = {g.origin_m.x(), g.resolution_m, 0.0, g.origin_m.y() + g.resolution_m * g.height, 0.0,
                  -g.resolution_m};
  GDALSetGeoTransform(ds, gt);
  if (g.crs.known()) {
    GDALSetProjection(ds, g.crs.wkt.c_str());
  }
  GDALRasterBandH band = GDALGetRasterBand(ds, 1);
  GDALSetRasterNoDataValue(band, nodata);
  std::vector<float> row(static_cast<std::size_t>(g.width));
  bool ok = true;
  for (int file_row = 0; file_row < g.height && ok; ++file_row) {
    const int y = g.height - 1 - file_row;
    for (int x = 0; x < g.width; ++x) {
      const float v = raster.values[static_cast<std::size_t>(y) * g.width + x];
      row[static_cast<std::size_t>(x)] = std::isnan(v) ? static_cast<float>(nodata) : v;
    }
    ok = GDALRasterIO(band, GF_Write, 0, file_row, g.width, 1, row.data(), g.width, 1, GDT_Float32, 0, 0) == CE_None;
  }
  GDALClose(ds);
  if (!ok) {
    return detail::io_error(path, "GDAL could not write the GeoTIFF" + QuietGdal::last());
  }
  return file.commit();
}

}  // namespace ridgeline::terrain
