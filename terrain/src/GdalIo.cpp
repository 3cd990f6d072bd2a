// Rasters through GDAL: reading any raster driver, warping (reprojection, resampling), GeoTIFF output.
#include <cpl_conv.h>
#include <cpl_error.h>
#include <cpl_string.h>
#include <gdal.h>
#include <gdal_utils.h>
#include <ogr_spatialref.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "IoUtil.hpp"
#include "OgrCrs.hpp"
#include "ridgeline/grid/AtomicFile.hpp"
#include "ridgeline/grid/detail/LayerMemory.hpp"
#include "ridgeline/terrain/Georeference.hpp"
#include "ridgeline/terrain/TerrainIo.hpp"

namespace ridgeline::terrain {
namespace {

using detail::QuietGdal;
using detail::register_gdal;

struct DatasetCloser {
  void operator()(void* ds) const {
    if (ds != nullptr) {
      GDALClose(static_cast<GDALDatasetH>(ds));
    }
  }
};
using Dataset = std::unique_ptr<void, DatasetCloser>;

Expected<Dataset> open_dataset(const std::string& path, const char* const* drivers) {
  GDALDatasetH ds = GDALOpenEx(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, drivers, nullptr, nullptr);
  if (ds == nullptr) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (f == nullptr) {
      return detail::io_error(path, std::strerror(errno));
    }
    std::fclose(f);
    return detail::parse_error(path, "GDAL could not open the raster" + QuietGdal::last());
  }
  return Dataset(ds);
}

grid::Crs crs_of_dataset(GDALDatasetH ds) {
  if (const OGRSpatialReferenceH srs = GDALGetSpatialRef(ds); srs != nullptr) {
    return detail::crs_of(*OGRSpatialReference::FromHandle(srs));
  }
  return {};
}

// Metres per unit of the band's values, from its unit type ("ft", "metre", ...): 1 when unknown.
double band_unit_m(GDALRasterBandH band) {
  std::string unit = GDALGetRasterUnitType(band);
  std::transform(unit.begin(), unit.end(), unit.begin(), [](unsigned char c) { return std::tolower(c); });
  if (unit == "ft" || unit == "foot" || unit == "feet" || unit == "international foot") {
    return 0.3048;
  }
  if (unit == "us-ft" || unit == "us survey foot" || unit == "ftus" || unit == "us_survey_foot") {
    return 1200.0 / 3937.0;
  }
  return 1.0;
}

// Checks a dataset's size and blocks against the cell limit before anything is allocated.
Status check_dataset_size(GDALDatasetH ds, const std::string& path, std::size_t max_cells) {
  const int w = GDALGetRasterXSize(ds);
  const int h = GDALGetRasterYSize(ds);
  if (GDALGetRasterCount(ds) < 1 || w <= 0 || h <= 0) {
    return detail::parse_error(path, "the raster has no band or no cells");
  }
  if (static_cast<double>(w) * h > static_cast<double>(max_cells)) {
    return Error{ErrorCode::kLimitExceeded,
                 path + ": raster of " + std::to_string(w) + "x" + std::to_string(h) + " cells exceeds the limit of " +
                     std::to_string(max_cells) + " cells",
                 "max_cells"};
  }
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
  return {};
}

// The extensions read with GDAL's GTiff driver only: probing every driver GDAL has would expose
// dozens of parsers to files that are named .tif but are something else.
bool is_tiff(const std::string& path) {
  const std::string ext = detail::lower_extension(path);
  return ext == "tif" || ext == "tiff";
}

// Band 1 of a north-up dataset with square cells as a Raster (nodata and NaN as NaN). With
// `reopen` (ds is the file at `path`), the strips are decoded on every core, each thread through
// a dataset of its own (a GDAL dataset is not to be shared between threads).
Expected<grid::Raster> read_band(GDALDatasetH ds, const std::string& path, std::size_t max_cells, bool reopen = false) {
  if (Status s = check_dataset_size(ds, path, max_cells); !s) {
    return s.error();
  }
  const int w = GDALGetRasterXSize(ds);
  const int h = GDALGetRasterYSize(ds);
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
                                              compact_number(gt[1]) + " x " + compact_number(gt[5]) +
                                              "; give --cell to resample)"};
  }
  const bool north_up = gt[5] < 0.0;
  GDALRasterBandH band = GDALGetRasterBand(ds, 1);
  int has_nodata = 0;
  const double nodata = GDALGetRasterNoDataValue(band, &has_nodata);
  grid::Raster r;
  r.geometry.width = w;
  r.geometry.height = h;
  r.geometry.resolution_m = cell;
  r.geometry.origin_m = grid::Position(gt[0], north_up ? gt[3] + gt[5] * h : gt[3]);
  r.geometry.crs = crs_of_dataset(ds);
  r.values = grid::detail::layer_of(r.geometry.cell_count(), NAN);
  // Strips of whole blocks (at least 256 rows), read into a buffer and put in place bottom-up.
  int block_w = 0;
  int block_h = 0;
  GDALGetBlockSize(band, &block_w, &block_h);
  block_h = std::max(block_h, 1);
  const int strip_rows = std::min(h, (std::max(256, block_h) + block_h - 1) / block_h * block_h);
  const int strips = (h + strip_rows - 1) / strip_rows;
  const auto nodata_f = static_cast<float>(nodata);
  // The first failure in file order wins, whatever thread met it.
  std::vector<std::optional<Error>> errors(static_cast<std::size_t>(strips));
  std::atomic<int> next{0};
  std::atomic<bool> failed{false};
  auto work = [&](GDALRasterBandH b) {
    std::vector<float> buffer(static_cast<std::size_t>(w) * strip_rows);
    for (int s = next++; s < strips && !failed; s = next++) {
      const int top = s * strip_rows;
      const int rows = std::min(strip_rows, h - top);
      if (GDALRasterIO(b, GF_Read, 0, top, w, rows, buffer.data(), w, rows, GDT_Float32, 0, 0) != CE_None) {
        errors[static_cast<std::size_t>(s)] =
            detail::parse_error(path, "GDAL could not read row " + std::to_string(top) + QuietGdal::last());
        failed = true;
        return;
      }
      for (int k = 0; k < rows; ++k) {
        const int file_row = top + k;
        const int y = north_up ? h - 1 - file_row : file_row;
        const float* in = buffer.data() + static_cast<std::size_t>(k) * w;
        float* out = r.values.data() + static_cast<std::size_t>(y) * w;
        for (int x = 0; x < w; ++x) {
          const float v = in[x];
          if (std::isnan(v) || (has_nodata != 0 && v == nodata_f)) {
            out[x] = NAN;
          } else if (!std::isfinite(v)) {
            errors[static_cast<std::size_t>(s)] =
                detail::parse_error(path, "cell (" + std::to_string(x) + ", row " + std::to_string(file_row) +
                                              " from the top) is infinite");
            failed = true;
            return;
          } else {
            out[x] = v;
          }
        }
      }
    }
  };
  const int threads =
      reopen ? std::max(1, std::min({static_cast<int>(std::thread::hardware_concurrency()), strips, 4})) : 1;
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) {
    pool.emplace_back([&] {
      QuietGdal quiet;
      static const char* const kDrivers[] = {"GTiff", nullptr};
      GDALDatasetH own = GDALOpenEx(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, is_tiff(path) ? kDrivers : nullptr,
                                    nullptr, nullptr);
      if (own != nullptr) {
        work(GDALGetRasterBand(own, 1));
        GDALClose(own);
      }  // else the other threads read its strips
    });
  }
  work(band);
  for (auto& t : pool) {
    t.join();
  }
  for (auto& e : errors) {
    if (e) {
      return *e;
    }
  }
  return r;
}

// An in-memory GDAL dataset holding a Raster (NaN as nodata), for warping rasters read by hand.
Expected<Dataset> memory_dataset(const grid::Raster& raster) {
  const auto& g = raster.geometry;
  GDALDriverH driver = GDALGetDriverByName("MEM");
  if (driver == nullptr) {
    return Error{ErrorCode::kUnsupported, "this GDAL has no MEM driver"};
  }
  Dataset ds(GDALCreate(driver, "", g.width, g.height, 1, GDT_Float32, nullptr));
  if (!ds) {
    return Error{ErrorCode::kIo, "GDAL could not create an in-memory raster" + QuietGdal::last()};
  }
  double gt[6] = {g.origin_m.x(), g.resolution_m, 0.0, g.origin_m.y() + g.resolution_m * g.height, 0.0,
                  -g.resolution_m};
  GDALSetGeoTransform(ds.get(), gt);
  if (g.crs.known()) {
    GDALSetProjection(ds.get(), g.crs.wkt.c_str());
  }
  GDALRasterBandH band = GDALGetRasterBand(ds.get(), 1);
  GDALSetRasterNoDataValue(band, NAN);
  for (int file_row = 0; file_row < g.height; ++file_row) {
    const int y = g.height - 1 - file_row;
    float* row = const_cast<float*>(raster.values.data()) + static_cast<std::size_t>(y) * g.width;
    if (GDALRasterIO(band, GF_Write, 0, file_row, g.width, 1, row, g.width, 1, GDT_Float32, 0, 0) != CE_None) {
      return Error{ErrorCode::kIo, "GDAL could not fill an in-memory raster" + QuietGdal::last()};
    }
  }
  return ds;
}

std::string format_number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

Expected<grid::Raster> read_geotiff(const std::string& path, std::size_t max_cells) {
  register_gdal();
  QuietGdal quiet;
  static const char* const kDrivers[] = {"GTiff", nullptr};
  auto ds = open_dataset(path, is_tiff(path) ? kDrivers : nullptr);
  if (!ds) {
    return ds.error();
  }
  return read_band(ds->get(), path, max_cells, true);
}

const char* to_string(Resample r) {
  switch (r) {
    case Resample::kNearest:
      return "nearest";
    case Resample::kBilinear:
      return "bilinear";
    case Resample::kCubic:
      return "cubic";
  }
  return "bilinear";
}

Expected<Resample> resample_from_string(const std::string& name) {
  for (Resample r : {Resample::kNearest, Resample::kBilinear, Resample::kCubic}) {
    if (name == to_string(r)) {
      return r;
    }
  }
  return Error{ErrorCode::kInvalidArgument, "resampling must be nearest, bilinear or cubic, not '" + name + "'"};
}

Expected<grid::Raster> load_raster(const std::string& path, const RasterLoadOptions& options,
                                   std::vector<std::string>* notes) {
  register_gdal();
  QuietGdal quiet;
  const std::string ext = detail::lower_extension(path);
  // The dataset to read: the file itself, or an ESRI ASCII grid read by hand (with its .prj).
  Dataset ds;
  grid::Raster hand_read;
  if (ext == "asc") {
    auto r = read_esri_ascii(path, options.max_cells);
    if (!r) {
      return r.error();
    }
    hand_read = std::move(*r);
  } else {
    static const char* const kDrivers[] = {"GTiff", nullptr};
    auto opened = open_dataset(path, is_tiff(path) ? kDrivers : nullptr);
    if (!opened) {
      return opened.error();
    }
    ds = std::move(*opened);
    if (Status s = check_dataset_size(ds.get(), path, options.max_cells); !s) {
      return s.error();
    }
  }
  const grid::Crs file_crs = ds ? crs_of_dataset(ds.get()) : hand_read.geometry.crs;
  const grid::Crs source = options.source_crs.known() ? options.source_crs : file_crs;
  double z_unit_m = source.vertical_unit_m;
  if (ds && z_unit_m == 1.0) {
    z_unit_m = band_unit_m(GDALGetRasterBand(ds.get(), 1));
  }
  // Where the grid must end up: the requested CRS, else the UTM zone of a non-metric one.
  grid::Crs target;
  if (options.target_crs.known()) {
    target = options.target_crs;
  } else if (source.known() && !source.metric()) {
    double gt[6] = {0, 1, 0, 0, 0, 1};
    int w = hand_read.geometry.width;
    int h = hand_read.geometry.height;
    if (ds) {
      GDALGetGeoTransform(ds.get(), gt);
      w = GDALGetRasterXSize(ds.get());
      h = GDALGetRasterYSize(ds.get());
    } else {
      const auto& g = hand_read.geometry;
      gt[0] = g.origin_m.x();
      gt[1] = g.resolution_m;
      gt[3] = g.origin_m.y() + g.resolution_m * g.height;
      gt[5] = -g.resolution_m;
    }
    auto utm = utm_crs_at(
        source, Eigen::Vector2d(gt[0] + gt[1] * w / 2.0 + gt[2] * h / 2.0, gt[3] + gt[4] * w / 2.0 + gt[5] * h / 2.0));
    if (!utm) {
      return Error{utm.error().code, path + ": " + utm.error().message};
    }
    target = std::move(*utm);
  }
  const bool reproject = target.known() && (!source.known() || target.wkt != source.wkt);
  if (reproject && !source.known()) {
    return Error{ErrorCode::kInvalidArgument,
                 path + ": the raster has no CRS to reproject from (give the source CRS with --s-srs)"};
  }
  bool square = true;
  double native_cell = hand_read.geometry.resolution_m;
  if (ds) {
    double gt[6];
    if (GDALGetGeoTransform(ds.get(), gt) != CE_None) {
      return detail::parse_error(path, "the raster has no geotransform (cell size and origin unknown)");
    }
    native_cell = gt[1];
    square = gt[2] == 0.0 && gt[4] == 0.0 && std::abs(std::abs(gt[5]) - gt[1]) <= 1e-9 * std::abs(gt[1]);
  }
  const bool resample = options.cell_size_m > 0.0 && std::abs(options.cell_size_m - native_cell) > 1e-9 * native_cell;
  if (resample && !reproject && source.metric()) {
    // The result's size, before GDAL is asked to make it: a tiny --cell must hit the cell limit.
    const double w = ds ? GDALGetRasterXSize(ds.get()) : hand_read.geometry.width;
    const double h = ds ? GDALGetRasterYSize(ds.get()) : hand_read.geometry.height;
    const double cells =
        (w * std::abs(native_cell) / options.cell_size_m) * (h * std::abs(native_cell) / options.cell_size_m);
    if (!(cells <= static_cast<double>(options.max_cells))) {
      return Error{ErrorCode::kLimitExceeded,
                   path + ": resampled to cells of " + compact_number(options.cell_size_m) +
                       " m, the raster would have " + compact_number(cells) + " cells, more than the limit of " +
                       std::to_string(options.max_cells) + " (use larger cells)",
                   "max_cells"};
    }
  }
  Expected<grid::Raster> out = Error{};
  if (!reproject && !resample && square) {
    out = ds ? read_band(ds.get(), path, options.max_cells, true) : Expected<grid::Raster>(std::move(hand_read));
    if (out && options.source_crs.known()) {
      out->geometry.crs = options.source_crs;
    }
  } else {
    if (!ds) {
      auto mem = memory_dataset(hand_read);
      if (!mem) {
        return Error{mem.error().code, path + ": " + mem.error().message};
      }
      ds = std::move(*mem);
    }
    // A warped VRT: its size is known (and checked) before any cell is computed, and reading it
    // warps block by block.
    std::vector<std::string> args = {"-of",        "VRT", "-ot", "Float32", "-r", to_string(options.resample),
                                     "-dstnodata", "nan"};
    if (options.source_crs.known()) {
      args.insert(args.end(), {"-s_srs", options.source_crs.wkt});
    }
    if (reproject) {
      args.insert(args.end(), {"-t_srs", target.wkt});
    }
    if (options.cell_size_m > 0.0) {
      const std::string c = format_number(options.cell_size_m);
      args.insert(args.end(), {"-tr", c, c, "-tap"});
    }
    std::vector<char*> argv;
    for (auto& a : args) {
      argv.push_back(a.data());
    }
    argv.push_back(nullptr);
    GDALWarpAppOptions* wo = GDALWarpAppOptionsNew(argv.data(), nullptr);
    if (wo == nullptr) {
      return Error{ErrorCode::kInvalidArgument, path + ": GDAL refused the warp options" + QuietGdal::last()};
    }
    GDALDatasetH src = ds.get();
    int usage_error = 0;
    Dataset warped(GDALWarp("", nullptr, 1, &src, wo, &usage_error));
    GDALWarpAppOptionsFree(wo);
    if (!warped) {
      return Error{ErrorCode::kParse, path + ": GDAL could not warp the raster" + QuietGdal::last()};
    }
    out = read_band(warped.get(), path, options.max_cells);
    if (out) {
      if (!out->geometry.crs.known()) {
        out->geometry.crs = reproject ? target : source;
      }
      if (notes != nullptr) {
        char line[512];
        const auto& g = out->geometry;
        if (reproject) {
          std::snprintf(line, sizeof line, "reprojected %s (%s) to %s (metre), %d x %d cells of %.6g m (%s)",
                        path.c_str(), source.label().c_str(), target.label().c_str(), g.width, g.height, g.resolution_m,
                        to_string(options.resample));
        } else {
          std::snprintf(line, sizeof line, "resampled %s to %d x %d cells of %.6g m (%s)", path.c_str(), g.width,
                        g.height, g.resolution_m, to_string(options.resample));
        }
        notes->push_back(line);
      }
    }
  }
  if (out && z_unit_m != 1.0) {
    for (float& v : out->values) {
      v = static_cast<float>(v * z_unit_m);
    }
    out->geometry.crs.vertical_unit_m = 1.0;
    if (notes != nullptr) {
      notes->push_back(path + ": elevations converted to metres (" + format_number(z_unit_m) + " m per unit)");
    }
  }
  return out;
}

Status write_geotiff(const std::string& path, const grid::Raster& raster, double nodata) {
  if (raster.values.size() != raster.geometry.cell_count()) {
    return Error{ErrorCode::kInvalidArgument, path + ": raster values do not match its geometry"};
  }
  return write_geotiff(path, raster.geometry, raster.values.data(), nodata);
}

Status write_geotiff(const std::string& path, const grid::GridGeometry& g, const float* values, double nodata,
                     float infinity_as, bool float_predictor) {
  if (values == nullptr || g.empty()) {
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
  // Lossless and fast: DEFLATE at its fastest level (with the floating-point predictor where
  // asked), in 256 x 256 tiles that GDAL compresses on every core (and readers can fetch a
  // window of).
  constexpr int kTile = 256;
  options = CSLSetNameValue(options, "COMPRESS", "DEFLATE");
  options = CSLSetNameValue(options, "PREDICTOR", float_predictor ? "3" : "1");
  options = CSLSetNameValue(options, "ZLEVEL", "1");
  options = CSLSetNameValue(options, "TILED", "YES");
  options = CSLSetNameValue(options, "BLOCKXSIZE", std::to_string(kTile).c_str());
  options = CSLSetNameValue(options, "BLOCKYSIZE", std::to_string(kTile).c_str());
  options = CSLSetNameValue(options, "NUM_THREADS", "ALL_CPUS");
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
  // A whole row of tiles at a time: GDAL compresses the tiles of a strip on its threads as soon
  // as the strip is written, and no block waits in its cache.
  const auto nodata_f = static_cast<float>(nodata);
  const float inf_out = std::isnan(infinity_as) ? nodata_f : infinity_as;
  const bool map_inf = !(std::isinf(infinity_as) && infinity_as > 0.0F);  // else both signs kept
  std::vector<float> strip(static_cast<std::size_t>(g.width) * kTile);
  bool ok = true;
  for (int top = 0; top < g.height && ok; top += kTile) {
    const int rows = std::min(kTile, g.height - top);
    for (int r = 0; r < rows; ++r) {
      const int y = g.height - 1 - (top + r);
      const float* in = values + static_cast<std::size_t>(y) * g.width;
      float* out = strip.data() + static_cast<std::size_t>(r) * g.width;
      for (int x = 0; x < g.width; ++x) {
        const float v = in[x];
        out[x] = std::isnan(v) ? nodata_f : (map_inf && std::isinf(v) ? inf_out : v);
      }
    }
    ok = GDALRasterIO(band, GF_Write, 0, top, g.width, rows, strip.data(), g.width, rows, GDT_Float32, 0, 0) == CE_None;
  }
  GDALClose(ds);
  if (!ok) {
    return detail::io_error(path, "GDAL could not write the GeoTIFF" + QuietGdal::last());
  }
  return file.commit();
}

}  // namespace ridgeline::terrain
