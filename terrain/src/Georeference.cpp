// CRS operations through GDAL/OGR (PROJ underneath).
#include "ridgeline/terrain/Georeference.hpp"

#include <cpl_conv.h>
#include <cpl_error.h>
#include <gdal.h>
#include <ogr_spatialref.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>

#include "IoUtil.hpp"
#include "OgrCrs.hpp"
#include "ridgeline/grid/AtomicFile.hpp"
#include "ridgeline/terrain/PointCloud.hpp"

namespace ridgeline::terrain {
namespace detail {

void register_gdal() {
  static std::once_flag once;
  std::call_once(once, [] { GDALAllRegister(); });
}

QuietGdal::QuietGdal() {
  CPLPushErrorHandler(CPLQuietErrorHandler);
  CPLErrorReset();
}
QuietGdal::~QuietGdal() { CPLPopErrorHandler(); }
std::string QuietGdal::last() {
  const char* m = CPLGetLastErrorMsg();
  return m != nullptr && *m != '\0' ? std::string(": ") + m : std::string();
}

grid::Crs crs_of(const OGRSpatialReference& srs_in) {
  grid::Crs crs;
  if (srs_in.IsEmpty()) {
    return crs;
  }
  OGRSpatialReference srs(srs_in);
  char* wkt = nullptr;
  const char* const options[] = {"FORMAT=WKT2_2019", nullptr};
  if (srs.exportToWkt(&wkt, options) == OGRERR_NONE && wkt != nullptr) {
    crs.wkt = wkt;
  }
  CPLFree(wkt);
  // An EPSG code: the CRS's own authority, else what OGR can identify.
  const char* authority = srs.GetAuthorityName(nullptr);
  const char* code = srs.GetAuthorityCode(nullptr);
  if (authority == nullptr || code == nullptr) {
    // A WKT without authority (ESRI .prj, GeoKeys): the EPSG CRS PROJ finds equivalent, if any.
    OGRSpatialReference probe(srs);
    const char* a = nullptr;
    const char* c = nullptr;
    if (probe.AutoIdentifyEPSG() == OGRERR_NONE) {
      a = probe.GetAuthorityName(nullptr);
      c = probe.GetAuthorityCode(nullptr);
    }
    std::unique_ptr<OGRSpatialReference, void (*)(OGRSpatialReference*)> match(
        a == nullptr ? srs.FindBestMatch(90, "EPSG", nullptr) : nullptr,
        [](OGRSpatialReference* m) { OGRSpatialReference::DestroySpatialReference(m); });
    if (match) {
      a = match->GetAuthorityName(nullptr);
      c = match->GetAuthorityCode(nullptr);
    }
    if (a != nullptr && c != nullptr && EQUAL(a, "EPSG")) {
      crs.epsg = std::atoi(c);
    }
  } else if (EQUAL(authority, "EPSG")) {
    crs.epsg = std::atoi(code);
  }
  if (srs.IsGeographic()) {
    crs.geographic = true;
    crs.linear_unit = "degree";
    crs.linear_unit_m = 0.0;
  } else {
    const char* name = nullptr;
    crs.linear_unit_m = srs.GetLinearUnits(&name);
    crs.linear_unit = name != nullptr ? name : "metre";
    if (std::abs(crs.linear_unit_m - 1.0) < 1e-12) {
      crs.linear_unit_m = 1.0;
    }
  }
  if (srs.IsCompound() || srs.IsVertical()) {
    const char* vname = nullptr;
    const double v = srs.GetTargetLinearUnits("VERT_CS", &vname);
    if (v > 0.0 && std::isfinite(v)) {
      crs.vertical_unit_m = std::abs(v - 1.0) < 1e-12 ? 1.0 : v;
    }
  }
  return crs;
}

Expected<OGRSpatialReference> srs_of(const grid::Crs& crs) {
  if (!crs.known()) {
    return Error{ErrorCode::kInvalidArgument, "no CRS is known"};
  }
  OGRSpatialReference srs;
  QuietGdal quiet;
  if (srs.importFromWkt(crs.wkt.c_str()) != OGRERR_NONE) {
    return Error{ErrorCode::kParse, "the CRS's WKT does not parse" + QuietGdal::last()};
  }
  srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  return srs;
}

}  // namespace detail

namespace {

std::string shorten(const std::string& text) { return text.size() > 80 ? text.substr(0, 77) + "..." : text; }

}  // namespace

Expected<grid::Crs> crs_from_user_input(const std::string& text) {
  detail::QuietGdal quiet;
  OGRSpatialReference srs;
  if (text.empty() || srs.SetFromUserInput(text.c_str()) != OGRERR_NONE) {
    return Error{ErrorCode::kInvalidArgument, "'" + shorten(text) +
                                                  "' is not a CRS GDAL knows (e.g. EPSG:32632, a WKT or a .prj file)" +
                                                  detail::QuietGdal::last()};
  }
  return detail::crs_of(srs);
}

Expected<grid::Crs> crs_from_epsg(int code) {
  detail::QuietGdal quiet;
  OGRSpatialReference srs;
  if (code <= 0 || srs.importFromEPSG(code) != OGRERR_NONE) {
    return Error{ErrorCode::kInvalidArgument, "EPSG:" + std::to_string(code) + " is not a CRS PROJ knows"};
  }
  return detail::crs_of(srs);
}

Expected<grid::Crs> crs_from_wkt(const std::string& wkt) {
  detail::QuietGdal quiet;
  OGRSpatialReference srs;
  if (wkt.empty() || srs.importFromWkt(wkt.c_str()) != OGRERR_NONE) {
    // ESRI WKT (.prj files) needs the morphing import.
    OGRSpatialReference esri;
    const char* lines[] = {wkt.c_str(), nullptr};
    if (wkt.empty() || esri.importFromESRI(const_cast<char**>(lines)) != OGRERR_NONE) {
      return Error{ErrorCode::kParse, "the WKT does not parse: '" + shorten(wkt) + "'" + detail::QuietGdal::last()};
    }
    return detail::crs_of(esri);
  }
  return detail::crs_of(srs);
}

grid::Crs utm_crs_for(double lon_deg, double lat_deg) {
  const double lon = std::remainder(lon_deg, 360.0);  // [-180, 180]
  int zone = static_cast<int>(std::floor((lon + 180.0) / 6.0)) + 1;
  zone = std::clamp(zone, 1, 60);
  const int code = (lat_deg >= 0.0 ? 32600 : 32700) + zone;
  auto crs = crs_from_epsg(code);
  // Every UTM code is in PROJ's database; a failure here is a broken installation.
  if (!crs) {
    throw std::runtime_error("PROJ does not know " + std::to_string(code) + ": " + crs.error().message);
  }
  return *crs;
}

Expected<grid::Crs> utm_crs_at(const grid::Crs& crs, const Eigen::Vector2d& xy) {
  auto ll = to_lon_lat(crs, {xy});
  if (!ll) {
    return ll.error();
  }
  return utm_crs_for(ll->front().x(), ll->front().y());
}

std::string crs_to_esri_wkt(const grid::Crs& crs) {
  auto srs = detail::srs_of(crs);
  if (!srs) {
    return {};
  }
  char* wkt = nullptr;
  const char* const options[] = {"FORMAT=WKT1_ESRI", nullptr};
  std::string out;
  detail::QuietGdal quiet;
  if (srs->exportToWkt(&wkt, options) == OGRERR_NONE && wkt != nullptr) {
    out = wkt;
  }
  CPLFree(wkt);
  return out;
}

Status write_prj(const std::string& path, const grid::Crs& crs) {
  if (!crs.known()) {
    return {};
  }
  const std::string wkt = crs_to_esri_wkt(crs);
  if (wkt.empty()) {
    return Error{ErrorCode::kInvalidArgument, path + ": the CRS cannot be written as ESRI WKT"};
  }
  AtomicFile file(path);
  {
    std::ofstream out(file.temp_path(), std::ios::binary);
    out << wkt << '\n';
    if (!out.flush()) {
      return detail::io_error(path, std::strerror(errno));
    }
  }
  return file.commit();
}

Expected<grid::Crs> read_prj(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return detail::io_error(path, std::strerror(errno));
  }
  std::string text;
  text.resize(1 << 16);
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (!in.eof()) {
    return Error{ErrorCode::kParse, path + ": a .prj file over 64 KiB is not a CRS"};
  }
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) {
    text.pop_back();
  }
  auto crs = crs_from_wkt(text);
  if (!crs) {
    return Error{crs.error().code, path + ": " + crs.error().message};
  }
  return crs;
}

Status transform_points(const grid::Crs& from, const grid::Crs& to, std::vector<Eigen::Vector3d>& points) {
  auto src = detail::srs_of(from);
  if (!src) {
    return Error{src.error().code, "source CRS: " + src.error().message};
  }
  auto dst = detail::srs_of(to);
  if (!dst) {
    return Error{dst.error().code, "target CRS: " + dst.error().message};
  }
  detail::QuietGdal quiet;
  std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(&*src, &*dst));
  if (!ct) {
    return Error{ErrorCode::kUnsupported,
                 "PROJ cannot transform from " + from.label() + " to " + to.label() + detail::QuietGdal::last()};
  }
  constexpr std::size_t kBatch = 4096;
  std::vector<double> x(kBatch);
  std::vector<double> y(kBatch);
  std::vector<int> ok(kBatch);
  for (std::size_t first = 0; first < points.size(); first += kBatch) {
    const std::size_t n = std::min(kBatch, points.size() - first);
    for (std::size_t i = 0; i < n; ++i) {
      x[i] = points[first + i].x();
      y[i] = points[first + i].y();
    }
    const bool all = ct->Transform(static_cast<int>(n), x.data(), y.data(), nullptr, ok.data()) != 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (!all && ok[i] == 0) {
        std::ostringstream where;
        where.precision(10);
        where << "(" << points[first + i].x() << ", " << points[first + i].y() << ")";
        return Error{ErrorCode::kInvalidArgument, "point " + std::to_string(first + i) + " at " + where.str() +
                                                      " cannot be transformed from " + from.label() + " to " +
                                                      to.label()};
      }
      points[first + i].x() = x[i];
      points[first + i].y() = y[i];
    }
  }
  return {};
}

Expected<std::vector<Eigen::Vector2d>> to_lon_lat(const grid::Crs& crs, const std::vector<Eigen::Vector2d>& xy) {
  if (!crs.known()) {
    return Error{ErrorCode::kInvalidArgument, "the map has no CRS, so positions have no longitude and latitude"};
  }
  auto wgs84 = crs_from_epsg(4326);
  if (!wgs84) {
    return wgs84.error();
  }
  std::vector<Eigen::Vector3d> p(xy.size());
  for (std::size_t i = 0; i < xy.size(); ++i) {
    p[i] = Eigen::Vector3d(xy[i].x(), xy[i].y(), 0.0);
  }
  if (Status s = transform_points(crs, *wgs84, p); !s) {
    return s.error();
  }
  std::vector<Eigen::Vector2d> out(xy.size());
  for (std::size_t i = 0; i < xy.size(); ++i) {
    out[i] = p[i].head<2>();
  }
  return out;
}

}  // namespace ridgeline::terrain

namespace ridgeline::terrain {

Status georeference_cloud(PointCloud& cloud, const grid::Crs& source, const grid::Crs& target,
                          std::vector<std::string>* notes) {
  if (source.known()) {
    cloud.crs = source;
  }
  const grid::Crs from = cloud.crs;
  if (!from.known()) {
    if (target.known()) {
      return Error{ErrorCode::kInvalidArgument,
                   "the cloud has no CRS to reproject from (give the source CRS with --s-srs)"};
    }
    return {};
  }
  grid::Crs to = target;
  if (!to.known() && !from.metric()) {
    const Bounds3 b = bounds_of(cloud);
    auto utm = utm_crs_at(from, 0.5 * (b.min_m + b.max_m).head<2>());
    if (!utm) {
      return utm.error();
    }
    to = std::move(*utm);
  }
  const bool reproject = to.known() && to.wkt != from.wkt;
  // z in the vertical CRS's unit; a CRS in feet with no vertical unit of its own is taken to
  // measure z in the same feet (as LAS files in state-plane feet do), and a note says so.
  double z_unit = from.vertical_unit_m > 0.0 ? from.vertical_unit_m : 1.0;
  const bool z_assumed = z_unit == 1.0 && !from.geographic && from.linear_unit_m > 0.3 && from.linear_unit_m < 0.31;
  if (z_assumed) {
    z_unit = from.linear_unit_m;
  }
  if (!reproject && z_unit == 1.0) {
    return {};
  }
  // Transformed in double precision, then stored again relative to a new float origin.
  constexpr std::size_t kBatch = 1 << 16;
  std::vector<Eigen::Vector3d> batch;
  PointCloud out;
  out.points.reserve(cloud.points.size());
  for (std::size_t first = 0; first < cloud.points.size(); first += kBatch) {
    const std::size_t n = std::min(kBatch, cloud.points.size() - first);
    batch.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      batch[i] = cloud.position(first + i);
    }
    if (reproject) {
      if (Status s = transform_points(from, to, batch); !s) {
        return s;
      }
    }
    for (auto& p : batch) {
      p.z() *= z_unit;
      out.add_map_point(p);
    }
  }
  out.crs = reproject ? to : from;
  out.crs.vertical_unit_m = 1.0;
  if (notes != nullptr) {
    if (reproject) {
      notes->push_back("reprojected " + std::to_string(cloud.points.size()) + " points from " + from.label() + " (" +
                       from.linear_unit + ") to " + to.label() + " (metre)");
    }
    if (z_unit != 1.0) {
      notes->push_back("z converted to metres (" + compact_number(z_unit) + " m per unit" +
                       (z_assumed ? ", taken from the horizontal unit: the CRS has no vertical unit)" : ")"));
    }
  }
  std::swap(cloud.points, out.points);
  cloud.offset_m = out.offset_m;
  cloud.crs = out.crs;
  return {};
}

}  // namespace ridgeline::terrain
