// Routes out through OGR (GeoJSON, GPX, KML, CSV) and the map_server writer, checked against GDAL's
// own readers and tools (ogrinfo, gdaltransform) rather than against ridgeline's readers.
#include <gtest/gtest.h>

#include <gdal_priv.h>
#include <ogrsf_frmts.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "../common/RunCommand.hpp"
#include "ridgeline/terrain/Georeference.hpp"
#include "ridgeline/terrain/OccupancyMap.hpp"
#include "ridgeline/terrain/RouteIo.hpp"

namespace rt = ridgeline::terrain;
namespace rg = ridgeline::grid;
namespace fs = std::filesystem;

namespace {

fs::path temp_dir() { return ridgeline::test::fresh_test_dir("ridgeline_route_"); }

std::string shell(const std::string& cmd) { return ridgeline::test::shell(cmd).output; }

// lon, lat of a UTM 32N position by gdaltransform (PROJ through another path than the library's).
Eigen::Vector2d gdaltransform_lon_lat(const rg::Position& p) {
  char cmd[200];
  std::snprintf(cmd, sizeof cmd, "echo %.6f %.6f | gdaltransform -s_srs EPSG:32632 -t_srs EPSG:4326 -output_xy", p.x(),
                p.y());
  std::istringstream in(shell(cmd));
  double lon = NAN;
  double lat = NAN;
  in >> lon >> lat;
  return {lon, lat};
}

// A UTM 32N grid of 40 x 30 cells of 2 m near 9 E, 47 N, with elevation 400 + x/10 m (cell centres).
struct UtmMap {
  rg::GridGeometry geometry;
  std::vector<float> elevation;
  UtmMap() {
    geometry.origin_m = rg::Position(500000.0, 5200000.0);
    geometry.resolution_m = 2.0;
    geometry.width = 40;
    geometry.height = 30;
    geometry.crs = *rt::crs_from_epsg(32632);
    elevation.resize(geometry.cell_count());
    for (std::size_t i = 0; i < elevation.size(); ++i) {
      elevation[i] = static_cast<float>(400.0 + geometry.center(geometry.cell_of_linear(i)).x() / 10.0 - 50000.0);
    }
  }
};

rt::Route sample_route(const rg::GridGeometry& g, const std::vector<float>* elevation) {
  const std::vector<rg::Position> waypoints = {{500001.0, 5200001.0}, {500041.0, 5200021.0}, {500079.0, 5200059.0}};
  const std::vector<rg::Position> path = {
      {500001.0, 5200001.0}, {500021.0, 5200011.0}, {500041.0, 5200021.0}, {500079.0, 5200059.0}};
  const std::vector<rg::Position> driven = {{500001.0, 5200001.0}, {500030.0, 5200020.0}, {500078.5, 5200058.5}};
  rt::Route route;
  route.crs = g.crs;
  route.waypoints = *rt::route_points(g, elevation, waypoints);
  route.lines.push_back({rt::RouteLine::Kind::kPlanned, "path", *rt::route_points(g, elevation, path)});
  route.lines.push_back({rt::RouteLine::Kind::kDriven, "driven", *rt::route_points(g, elevation, driven)});
  return route;
}

struct Closer {
  void operator()(GDALDataset* d) const { GDALClose(GDALDataset::ToHandle(d)); }
};
std::unique_ptr<GDALDataset, Closer> open_vector(const fs::path& p) {
  GDALAllRegister();
  return std::unique_ptr<GDALDataset, Closer>(
      GDALDataset::FromHandle(GDALOpenEx(p.c_str(), GDAL_OF_VECTOR, nullptr, nullptr, nullptr)));
}

// The first point geometry of a layer's features, in feature order.
std::vector<OGRPoint> points_of(OGRLayer& layer) {
  std::vector<OGRPoint> out;
  layer.ResetReading();
  for (auto& f : layer) {
    const OGRGeometry* g = f->GetGeometryRef();
    if (g != nullptr && wkbFlatten(g->getGeometryType()) == wkbPoint) {
      out.push_back(*g->toPoint());
    }
  }
  return out;
}

std::size_t files_in(const fs::path& dir) {
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

}  // namespace

TEST(RouteIo, RoutePointsCarryElevationAndLonLat) {
  const UtmMap map;
  const auto pts = rt::route_points(map.geometry, &map.elevation, {{500041.0, 5200021.0}, {400000.0, 5200021.0}});
  ASSERT_TRUE(pts) << pts.error().message;
  EXPECT_NEAR((*pts)[0].z_m, 400.0 + 500041.0 / 10.0 - 50000.0, 1e-3);  // the cell holding it (centre x 500041)
  EXPECT_TRUE(std::isnan((*pts)[1].z_m)) << "outside the grid: no z";
  const Eigen::Vector2d ll = gdaltransform_lon_lat({500041.0, 5200021.0});
  EXPECT_NEAR((*pts)[0].lon_deg, ll.x(), 1e-8);
  EXPECT_NEAR((*pts)[0].lat_deg, ll.y(), 1e-8);
  EXPECT_GT(ll.x(), 8.9);  // a sanity check of the check: 9 E, 47 N
  EXPECT_LT(ll.x(), 9.1);
  EXPECT_GT(ll.y(), 46.9);
  EXPECT_LT(ll.y(), 47.0);
  rg::GridGeometry local = map.geometry;
  local.crs = {};
  const auto no_crs = rt::route_points(local, nullptr, {{500041.0, 5200021.0}});
  ASSERT_TRUE(no_crs);
  EXPECT_FALSE((*no_crs)[0].has_lon_lat());
  EXPECT_FALSE((*no_crs)[0].has_z());
}

TEST(RouteIo, GeoJsonIsRfc7946LonLatWithMapCoordinatesAsProperties) {
  const fs::path dir = temp_dir();
  const UtmMap map;
  const rt::Route route = sample_route(map.geometry, &map.elevation);
  const fs::path file = dir / "route.geojson";
  ASSERT_TRUE(rt::write_route(file.string(), route));
  EXPECT_EQ(files_in(dir), 1U) << "no temporary file left behind";
  const std::string info = shell("ogrinfo -al " + file.string());
  EXPECT_NE(info.find("using driver `GeoJSON' successful"), std::string::npos) << info;
  EXPECT_NE(info.find("Feature Count: 5"), std::string::npos) << info;  // 3 waypoints, path, driven
  EXPECT_NE(info.find("ID[\"EPSG\",4326]"), std::string::npos) << info;
  auto ds = open_vector(file);
  ASSERT_TRUE(ds);
  OGRLayer* layer = ds->GetLayer(0);
  const std::vector<OGRPoint> pts = points_of(*layer);
  ASSERT_EQ(pts.size(), route.waypoints.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector2d ll = gdaltransform_lon_lat(route.waypoints[i].xy_m);
    EXPECT_NEAR(pts[i].getX(), ll.x(), 1e-6) << i;  // RFC 7946: 7 decimals
    EXPECT_NEAR(pts[i].getY(), ll.y(), 1e-6) << i;
    EXPECT_NEAR(pts[i].getZ(), route.waypoints[i].z_m, 1e-3) << i;
  }
  layer->ResetReading();
  std::unique_ptr<OGRFeature> first(layer->GetNextFeature());
  ASSERT_TRUE(first);
  EXPECT_STREQ(first->GetFieldAsString("kind"), "waypoint");
  EXPECT_DOUBLE_EQ(first->GetFieldAsDouble("x"), 500001.0);
  EXPECT_DOUBLE_EQ(first->GetFieldAsDouble("y"), 5200001.0);
}

TEST(RouteIo, GpxHasWaypointsRouteAndTrackInLonLatWithElevation) {
  const fs::path dir = temp_dir();
  const UtmMap map;
  const rt::Route route = sample_route(map.geometry, &map.elevation);
  const fs::path file = dir / "route.gpx";
  ASSERT_TRUE(rt::write_route(file.string(), route));
  const std::string info = shell("ogrinfo -al " + file.string());
  for (const char* layer : {"Layer name: waypoints", "Layer name: routes", "Layer name: tracks"}) {
    EXPECT_NE(info.find(layer), std::string::npos) << layer << "\n" << info;
  }
  auto ds = open_vector(file);
  ASSERT_TRUE(ds);
  OGRLayer* wpt = ds->GetLayerByName("waypoints");
  ASSERT_NE(wpt, nullptr);
  const std::vector<OGRPoint> pts = points_of(*wpt);
  ASSERT_EQ(pts.size(), route.waypoints.size());
  wpt->ResetReading();
  std::size_t i = 0;
  for (auto& f : *wpt) {
    const Eigen::Vector2d ll = gdaltransform_lon_lat(route.waypoints[i].xy_m);
    EXPECT_NEAR(pts[i].getX(), ll.x(), 1e-8);
    EXPECT_NEAR(pts[i].getY(), ll.y(), 1e-8);
    EXPECT_NEAR(f->GetFieldAsDouble("ele"), route.waypoints[i].z_m, 1e-3);
    ++i;
  }
  OGRLayer* rte = ds->GetLayerByName("routes");
  ASSERT_NE(rte, nullptr);
  EXPECT_EQ(rte->GetFeatureCount(), 1);
  OGRLayer* trk = ds->GetLayerByName("tracks");
  ASSERT_NE(trk, nullptr);
  EXPECT_EQ(trk->GetFeatureCount(), 1);
}

TEST(RouteIo, KmlAndCsvCarryLonLat) {
  const fs::path dir = temp_dir();
  const UtmMap map;
  const rt::Route route = sample_route(map.geometry, &map.elevation);
  ASSERT_TRUE(rt::write_route((dir / "route.kml").string(), route));
  auto kml = open_vector(dir / "route.kml");
  ASSERT_TRUE(kml);
  const std::vector<OGRPoint> pts = points_of(*kml->GetLayer(0));
  ASSERT_EQ(pts.size(), route.waypoints.size());
  const Eigen::Vector2d ll = gdaltransform_lon_lat(route.waypoints[1].xy_m);
  EXPECT_NEAR(pts[1].getX(), ll.x(), 1e-7);
  EXPECT_NEAR(pts[1].getY(), ll.y(), 1e-7);

  ASSERT_TRUE(rt::write_route((dir / "route.csv").string(), route));
  EXPECT_TRUE(fs::is_regular_file(dir / "route.csv"));
  std::ifstream in(dir / "route.csv");
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "kind,index,x,y,z,lon,lat");
  std::size_t rows = 0;
  std::string line;
  while (std::getline(in, line)) {
    ++rows;
  }
  EXPECT_EQ(rows, 3U + 4U + 3U);
  auto csv = open_vector(dir / "route.csv");
  ASSERT_TRUE(csv);
  OGRLayer* layer = csv->GetLayer(0);
  std::unique_ptr<OGRFeature> second(layer->GetFeature(2));  // CSV feature ids start at 1
  ASSERT_TRUE(second);
  EXPECT_STREQ(second->GetFieldAsString("kind"), "waypoint");
  EXPECT_NEAR(second->GetFieldAsDouble("lon"), ll.x(), 1e-9);
  EXPECT_NEAR(second->GetFieldAsDouble("lat"), ll.y(), 1e-9);
  EXPECT_NEAR(second->GetFieldAsDouble("z"), route.waypoints[1].z_m, 1e-6);
  EXPECT_EQ(files_in(dir), 2U);
}

TEST(RouteIo, WithoutCrsGeoJsonAndCsvStayInTheMapFrameAndGpxKmlFail) {
  const fs::path dir = temp_dir();
  rg::GridGeometry local = UtmMap().geometry;
  local.crs = {};
  const rt::Route route = sample_route(local, nullptr);
  ASSERT_TRUE(rt::write_route((dir / "route.geojson").string(), route));
  auto ds = open_vector(dir / "route.geojson");
  ASSERT_TRUE(ds);
  const std::vector<OGRPoint> pts = points_of(*ds->GetLayer(0));
  ASSERT_EQ(pts.size(), 3U);
  EXPECT_DOUBLE_EQ(pts[2].getX(), 500079.0);
  EXPECT_DOUBLE_EQ(pts[2].getY(), 5200059.0);
  ASSERT_TRUE(rt::write_route((dir / "route.csv").string(), route));
  std::ifstream in(dir / "route.csv");
  std::string header;
  std::string row;
  std::getline(in, header);
  std::getline(in, row);
  EXPECT_EQ(row, "waypoint,0,500001,5200001,,,");
  for (const char* name : {"route.gpx", "route.kml"}) {
    const ridgeline::Status s = rt::write_route((dir / name).string(), route);
    ASSERT_FALSE(s) << name;
    EXPECT_EQ(s.error().code, ridgeline::ErrorCode::kUnsupported);
    EXPECT_NE(s.error().message.find(name), std::string::npos) << s.error().message;
    EXPECT_NE(s.error().message.find("CRS"), std::string::npos) << s.error().message;
    EXPECT_FALSE(fs::exists(dir / name));
  }
  EXPECT_FALSE(rt::write_route((dir / "route.txt").string(), route));
  EXPECT_EQ(files_in(dir), 2U);
}

TEST(MapServerWriter, TrinaryAndRawReadBackToTheSameCells) {
  const fs::path dir = temp_dir();
  rg::GridGeometry g;
  g.origin_m = rg::Position(-3.25, 12.1);
  g.resolution_m = 0.1;
  g.width = 7;
  g.height = 5;
  rg::CostGrid grid(g);
  for (std::size_t i = 0; i < grid.cost.size(); ++i) {
    grid.cost[i] = i % 5 == 0 ? rg::CostGrid::kLethal : i % 7 == 3 ? rg::CostGrid::kUnknown : (i % 11) / 10.0F;
  }
  grid.cost[g.linear(rg::Index(0, 4))] = rg::CostGrid::kLethal;  // north-west corner: the image's first pixel
  grid.cost[g.linear(rg::Index(1, 4))] = 0.999F;                 // nearly lethal stays passable in raw mode
  ASSERT_TRUE(rt::write_map_server((dir / "cost.yaml").string(), grid));
  // The image as map_server sees it: P5, top row north, lethal black (0) with negate 0.
  std::ifstream pgm(dir / "cost.pgm", std::ios::binary);
  std::string magic;
  int w = 0;
  int h = 0;
  int maxval = 0;
  pgm >> magic;
  pgm >> std::ws;
  while (pgm.peek() == '#') {
    std::string comment;
    std::getline(pgm, comment);
  }
  pgm >> w >> h >> maxval;
  pgm.get();
  EXPECT_EQ(magic, "P5");
  EXPECT_EQ(w, 7);
  EXPECT_EQ(h, 5);
  EXPECT_EQ(maxval, 255);
  EXPECT_EQ(pgm.get(), 0) << "the top-left pixel is the north-west cell, lethal, black";
  for (rt::MapServerMode mode : {rt::MapServerMode::kTrinary, rt::MapServerMode::kRaw}) {
    const bool raw = mode == rt::MapServerMode::kRaw;
    const fs::path yaml = dir / (raw ? "raw.yaml" : "trinary.yaml");
    ASSERT_TRUE(rt::write_map_server(yaml.string(), grid, mode));
    EXPECT_TRUE(fs::exists(dir / (raw ? "raw.pgm" : "trinary.pgm")));
    const auto back = rt::load_map_server(yaml.string());
    ASSERT_TRUE(back) << back.error().message;
    EXPECT_EQ(back->geometry, g);
    for (std::size_t i = 0; i < grid.cost.size(); ++i) {
      const float a = grid.cost[i];
      const float b = back->cost[i];
      EXPECT_EQ(rg::CostGrid::is_lethal(a), rg::CostGrid::is_lethal(b)) << i;
      EXPECT_EQ(rg::CostGrid::is_unknown(a), rg::CostGrid::is_unknown(b)) << i;
      if (std::isfinite(a)) {
        EXPECT_NEAR(b, raw ? a : 0.0F, raw ? 0.01F : 0.0F) << i;
      }
    }
  }
  std::ifstream in(dir / "raw.yaml");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("mode: raw"), std::string::npos) << text;
  EXPECT_NE(text.find("origin: [-3.25, 12.1, 0]"), std::string::npos) << text;
  EXPECT_NE(text.find("resolution: 0.1\n"), std::string::npos) << text;
}
