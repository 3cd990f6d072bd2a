// Routes out through GDAL/OGR: GeoJSON (RFC 7946), GPX, KML and CSV.
#include "ridgeline/terrain/RouteIo.hpp"

#include <gdal_priv.h>
#include <ogrsf_frmts.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

#include "IoUtil.hpp"
#include "OgrCrs.hpp"
#include "ridgeline/grid/AtomicFile.hpp"
#include "ridgeline/terrain/Georeference.hpp"

namespace ridgeline::terrain {
namespace {

enum class Format { kGeoJson, kGpx, kKml, kCsv, kNone };

Format format_of(const std::string& path) {
  const std::string ext = detail::lower_extension(path);
  if (ext == "geojson" || ext == "json") {
    return Format::kGeoJson;
  }
  if (ext == "gpx") {
    return Format::kGpx;
  }
  if (ext == "kml") {
    return Format::kKml;
  }
  return ext == "csv" ? Format::kCsv : Format::kNone;
}

struct DatasetCloser {
  void operator()(GDALDataset* ds) const { GDALClose(GDALDataset::ToHandle(ds)); }
};
using DatasetPtr = std::unique_ptr<GDALDataset, DatasetCloser>;

struct FeatureDeleter {
  void operator()(OGRFeature* f) const { OGRFeature::DestroyFeature(f); }
};
using FeaturePtr = std::unique_ptr<OGRFeature, FeatureDeleter>;

// A point in the output's coordinates: lon/lat when the file is geographic, else map metres.
void set_xy(OGRPoint& p, const RoutePoint& rp, bool geographic, bool with_z) {
  p.setX(geographic ? rp.lon_deg : rp.xy_m.x());
  p.setY(geographic ? rp.lat_deg : rp.xy_m.y());
  if (with_z) {
    p.setZ(rp.z_m);
  }
}

bool all_have_z(const std::vector<RoutePoint>& points) {
  for (const RoutePoint& p : points) {
    if (!p.has_z()) {
      return false;
    }
  }
  return !points.empty();
}

OGRLineString line_of(const std::vector<RoutePoint>& points, bool geographic) {
  const bool with_z = all_have_z(points);
  OGRLineString line;
  for (const RoutePoint& rp : points) {
    OGRPoint p;
    set_xy(p, rp, geographic, with_z);
    line.addPoint(&p);
  }
  return line;
}

void set_if_finite(OGRFeature& f, const char* field, double v) {
  if (std::isfinite(v)) {
    f.SetField(field, v);
  }
}

const char* kind_name(RouteLine::Kind k) { return k == RouteLine::Kind::kDriven ? "driven" : "planned"; }

// Writes a finished feature; false when the driver refuses it.
bool create(OGRLayer& layer, OGRFeature& f) { return layer.CreateFeature(&f) == OGRERR_NONE; }

bool add_field(OGRLayer& layer, const char* name, OGRFieldType type) {
  OGRFieldDefn field(name, type);
  return layer.CreateField(&field) == OGRERR_NONE;
}

// GeoJSON and KML: one layer of waypoint points and lines.
bool write_features(GDALDataset& ds, const Route& route, OGRSpatialReference* srs, bool geographic,
                    char** layer_options) {
  OGRLayer* layer = ds.CreateLayer("route", srs, wkbUnknown, layer_options);
  if (layer == nullptr) {
    return false;
  }
  for (const auto& [name, type] :
       {std::pair{"name", OFTString}, std::pair{"kind", OFTString}, std::pair{"index", OFTInteger},
        std::pair{"x", OFTReal}, std::pair{"y", OFTReal}, std::pair{"z", OFTReal}}) {
    if (!add_field(*layer, name, type)) {
      return false;
    }
  }
  const bool with_z = all_have_z(route.waypoints);
  for (std::size_t i = 0; i < route.waypoints.size(); ++i) {
    const RoutePoint& rp = route.waypoints[i];
    FeaturePtr f(OGRFeature::CreateFeature(layer->GetLayerDefn()));
    f->SetField("name", ("waypoint " + std::to_string(i)).c_str());
    f->SetField("kind", "waypoint");
    f->SetField("index", static_cast<int>(i));
    f->SetField("x", rp.xy_m.x());
    f->SetField("y", rp.xy_m.y());
    set_if_finite(*f, "z", rp.z_m);
    OGRPoint p;
    set_xy(p, rp, geographic, with_z);
    f->SetGeometry(&p);
    if (!create(*layer, *f)) {
      return false;
    }
  }
  for (const RouteLine& line : route.lines) {
    if (line.points.size() < 2) {
      continue;
    }
    FeaturePtr f(OGRFeature::CreateFeature(layer->GetLayerDefn()));
    f->SetField("name", line.name.c_str());
    f->SetField("kind", kind_name(line.kind));
    OGRLineString geometry = line_of(line.points, geographic);
    f->SetGeometry(&geometry);
    if (!create(*layer, *f)) {
      return false;
    }
  }
  return true;
}

// GPX: wpt (waypoints), rte (planned lines), trk (driven lines); lon/lat, ele from z.
bool write_gpx(GDALDataset& ds, const Route& route, OGRSpatialReference* srs) {
  OGRLayer* wpt = ds.CreateLayer("waypoints", srs, wkbPoint, nullptr);
  if (wpt == nullptr || !add_field(*wpt, "name", OFTString) || !add_field(*wpt, "ele", OFTReal)) {
    return false;
  }
  for (std::size_t i = 0; i < route.waypoints.size(); ++i) {
    const RoutePoint& rp = route.waypoints[i];
    FeaturePtr f(OGRFeature::CreateFeature(wpt->GetLayerDefn()));
    f->SetField("name", ("waypoint " + std::to_string(i)).c_str());
    set_if_finite(*f, "ele", rp.z_m);
    OGRPoint p;
    set_xy(p, rp, true, rp.has_z());
    f->SetGeometry(&p);
    if (!create(*wpt, *f)) {
      return false;
    }
  }
  OGRLayer* rte = ds.CreateLayer("routes", srs, wkbLineString, nullptr);
  OGRLayer* trk = ds.CreateLayer("tracks", srs, wkbMultiLineString, nullptr);
  if (rte == nullptr || trk == nullptr || !add_field(*rte, "name", OFTString) || !add_field(*trk, "name", OFTString)) {
    return false;
  }
  for (const RouteLine& line : route.lines) {
    if (line.points.size() < 2) {
      continue;
    }
    const bool driven = line.kind == RouteLine::Kind::kDriven;
    OGRLayer* layer = driven ? trk : rte;
    FeaturePtr f(OGRFeature::CreateFeature(layer->GetLayerDefn()));
    f->SetField("name", line.name.c_str());
    OGRLineString geometry = line_of(line.points, true);
    if (driven) {
      OGRMultiLineString track;
      track.addGeometry(&geometry);
      f->SetGeometry(&track);
    } else {
      f->SetGeometry(&geometry);
    }
    if (!create(*layer, *f)) {
      return false;
    }
  }
  return true;
}

// CSV: kind,index,x,y,z,lon,lat; no geometry column.
bool write_csv(GDALDataset& ds, const Route& route, char** layer_options) {
  OGRLayer* layer = ds.CreateLayer("route", nullptr, wkbNone, layer_options);
  if (layer == nullptr || !add_field(*layer, "kind", OFTString) || !add_field(*layer, "index", OFTInteger)) {
    return false;
  }
  for (const char* name : {"x", "y", "z", "lon", "lat"}) {
    if (!add_field(*layer, name, OFTReal)) {
      return false;
    }
  }
  auto row = [&](const std::string& kind, std::size_t i, const RoutePoint& rp) {
    FeaturePtr f(OGRFeature::CreateFeature(layer->GetLayerDefn()));
    f->SetField("kind", kind.c_str());
    f->SetField("index", static_cast<int>(i));
    f->SetField("x", rp.xy_m.x());
    f->SetField("y", rp.xy_m.y());
    set_if_finite(*f, "z", rp.z_m);
    set_if_finite(*f, "lon", rp.lon_deg);
    set_if_finite(*f, "lat", rp.lat_deg);
    return create(*layer, *f);
  };
  for (std::size_t i = 0; i < route.waypoints.size(); ++i) {
    if (!row("waypoint", i, route.waypoints[i])) {
      return false;
    }
  }
  for (const RouteLine& line : route.lines) {
    for (std::size_t i = 0; i < line.points.size(); ++i) {
      if (!row(line.name, i, line.points[i])) {
        return false;
      }
    }
  }
  return true;
}

bool all_geolocated(const Route& route) {
  for (const RoutePoint& p : route.waypoints) {
    if (!p.has_lon_lat()) {
      return false;
    }
  }
  for (const RouteLine& line : route.lines) {
    for (const RoutePoint& p : line.points) {
      if (!p.has_lon_lat()) {
        return false;
      }
    }
  }
  return true;
}

}  // namespace

bool is_route_extension(const std::string& path) { return format_of(path) != Format::kNone; }

Expected<std::vector<RoutePoint>> route_points(const grid::GridGeometry& geometry, const std::vector<float>* elevation,
                                               const std::vector<grid::Position>& xy) {
  std::vector<RoutePoint> out(xy.size());
  const bool has_elevation = elevation != nullptr && elevation->size() == geometry.cell_count() && !geometry.empty();
  for (std::size_t i = 0; i < xy.size(); ++i) {
    out[i].xy_m = xy[i];
    const grid::Index c = geometry.cell_at(xy[i]);
    if (has_elevation && geometry.contains(c)) {
      out[i].z_m = (*elevation)[geometry.linear(c)];
    }
  }
  if (geometry.crs.known() && !xy.empty()) {
    Expected<std::vector<Eigen::Vector2d>> ll = to_lon_lat(geometry.crs, xy);
    if (!ll) {
      return ll.error();
    }
    for (std::size_t i = 0; i < xy.size(); ++i) {
      out[i].lon_deg = (*ll)[i].x();
      out[i].lat_deg = (*ll)[i].y();
    }
  }
  return out;
}

Status write_route(const std::string& path, const Route& route) {
  const Format format = format_of(path);
  if (format == Format::kNone) {
    return Error{ErrorCode::kUnsupported, path + ": unknown route format (expected .geojson, .gpx, .kml or .csv)"};
  }
  const bool geographic = route.crs.known() && all_geolocated(route);
  if ((format == Format::kGpx || format == Format::kKml) && !geographic) {
    return Error{ErrorCode::kUnsupported,
                 path +
                     ": GPX and KML need longitude and latitude, but the map has no CRS (grid a georeferenced "
                     "input, e.g. a GeoTIFF or a LAS file with a CRS, or write .geojson or .csv in the map frame)"};
  }
  detail::register_gdal();
  detail::QuietGdal quiet;
  const char* driver_name = format == Format::kGeoJson ? "GeoJSON"
                            : format == Format::kGpx   ? "GPX"
                            : format == Format::kKml   ? "KML"
                                                       : "CSV";
  GDALDriver* driver = GetGDALDriverManager()->GetDriverByName(driver_name);
  if (driver == nullptr) {
    return Error{ErrorCode::kUnsupported, path + ": this GDAL has no " + driver_name + " driver"};
  }
  OGRSpatialReference wgs84;
  wgs84.importFromEPSG(4326);
  wgs84.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  AtomicFile file(path);
  // The drivers go by the name's extension (CSV makes a directory without `.csv`): write under the
  // temporary name plus the extension, then move it to the temporary name and commit.
  const std::string scratch = file.temp_path() + "." + detail::lower_extension(path);
  bool ok = false;
  {
    DatasetPtr ds(driver->Create(scratch.c_str(), 0, 0, 0, GDT_Unknown, nullptr));
    if (ds == nullptr) {
      return detail::io_error(
          path, std::string("GDAL could not create the ") + driver_name + " file" + detail::QuietGdal::last());
    }
    char** layer_options = nullptr;
    if (format == Format::kGeoJson && geographic) {
      layer_options = CSLSetNameValue(layer_options, "RFC7946", "YES");
    }
    if (format == Format::kCsv) {
      layer_options = CSLSetNameValue(layer_options, "STRING_QUOTING", "IF_NEEDED");
    }
    switch (format) {
      case Format::kGeoJson:
      case Format::kKml:
        ok = write_features(*ds, route, geographic ? &wgs84 : nullptr, geographic, layer_options);
        break;
      case Format::kGpx:
        ok = write_gpx(*ds, route, &wgs84);
        break;
      case Format::kCsv:
        ok = write_csv(*ds, route, layer_options);
        break;
      case Format::kNone:
        break;
    }
    CSLDestroy(layer_options);
    if (ok) {
      ds->FlushCache();
    }
  }  // closing the dataset finishes the file
  if (!ok) {
    const std::string why = detail::QuietGdal::last();
    std::remove(scratch.c_str());
    return detail::io_error(path, std::string("GDAL could not write the ") + driver_name + " file" + why);
  }
  if (std::rename(scratch.c_str(), file.temp_path().c_str()) != 0) {
    std::remove(scratch.c_str());
    return detail::io_error(path, std::string("cannot move the written file: ") + std::strerror(errno));
  }
  return file.commit();
}

}  // namespace ridgeline::terrain
