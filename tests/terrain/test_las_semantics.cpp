// LAS semantics on real files (tests/data/real, PDAL's test data): the CRS of GeoKey and WKT
// records, classes (LAS 1.4 extended ones included), withheld points, and point spacing.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "../common/TestFiles.hpp"
#include "ridgeline/terrain/Georeference.hpp"
#include "ridgeline/terrain/TerrainIo.hpp"

namespace rt = ridgeline::terrain;
using ridgeline::test::read_text;
using ridgeline::test::temp_path;
using ridgeline::test::write_text;

namespace {

std::string real(const std::string& name) { return std::string(RIDGELINE_SOURCE_DIR) + "/tests/data/real/" + name; }

template <class T>
T at(const std::string& d, std::size_t i) {
  T v;
  std::memcpy(&v, d.data() + i, sizeof v);
  return v;
}

// The records of a LAS file read independently of read_las: class and withheld flag per point.
struct RawPoint {
  int cls;
  bool withheld;
};
struct RawLas {
  int format{0};
  std::size_t point_offset{0};
  std::size_t record_length{0};
  std::vector<RawPoint> points;
};

RawLas raw_las(const std::string& bytes) {
  RawLas r;
  r.format = static_cast<unsigned char>(bytes[104]) & 0x3F;
  r.point_offset = at<std::uint32_t>(bytes, 96);
  r.record_length = at<std::uint16_t>(bytes, 105);
  std::uint64_t n = at<std::uint32_t>(bytes, 107);
  if (n == 0 && bytes[25] == 4) {
    n = at<std::uint64_t>(bytes, 247);
  }
  for (std::uint64_t i = 0; i < n; ++i) {
    const std::size_t p = r.point_offset + i * r.record_length;
    const auto b15 = static_cast<unsigned char>(bytes[p + 15]);
    if (r.format >= 6) {
      r.points.push_back({static_cast<unsigned char>(bytes[p + 16]), (b15 & 0x04) != 0});
    } else {
      r.points.push_back({b15 & 0x1F, (b15 & 0x80) != 0});
    }
  }
  return r;
}

std::map<int, std::size_t> count_classes(const RawLas& r) {
  std::map<int, std::size_t> counts;
  for (const auto& p : r.points) {
    ++counts[p.cls];
  }
  return counts;
}

// The first line of a command's output.
std::string run_line(const std::string& cmd) {
  std::FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (p != nullptr && std::fgets(buf, sizeof buf, p) != nullptr) {
    out += buf;
  }
  if (p != nullptr) {
    pclose(p);
  }
  return out;
}

// noise-dirty.las with some points turned noise (7, 18), other classes and withheld, in place in
// its real records: every 10th point class 7, every 25th class 18, every 40th withheld.
std::string with_noise(const std::string& out_path) {
  std::string bytes = read_text(real("noise-dirty.las"));
  const RawLas r = raw_las(bytes);
  for (std::size_t i = 0; i < r.points.size(); ++i) {
    char& b = bytes[r.point_offset + i * r.record_length + 15];
    if (i % 10 == 0) {
      b = static_cast<char>((b & ~0x1F) | 7);
    } else if (i % 25 == 0) {
      b = static_cast<char>((b & ~0x1F) | 18);
    }
    if (i % 40 == 3) {
      b = static_cast<char>(b | 0x80);
    }
  }
  write_text(out_path, bytes);
  return out_path;
}

}  // namespace

TEST(LasClasses, DefaultDropsNoiseAndWithheldCountedFromTheRawRecords) {
  // The file as shipped holds classes 1 and 2 only (no class 7, despite its name): read as is,
  // nothing is dropped and the counts are the raw ones.
  const RawLas shipped = raw_las(read_text(real("noise-dirty.las")));
  auto plain = rt::read_las(real("noise-dirty.las"));
  ASSERT_TRUE(plain) << plain.error().message;
  EXPECT_EQ(plain->classes.counts, count_classes(shipped));
  EXPECT_EQ(plain->size(), shipped.points.size());

  const std::string path = with_noise(temp_path("noisy.las"));
  const RawLas raw = raw_las(read_text(path));
  std::size_t noise = 0;
  std::size_t withheld = 0;
  for (const auto& p : raw.points) {
    withheld += p.withheld ? 1 : 0;
    noise += !p.withheld && (p.cls == 7 || p.cls == 18) ? 1 : 0;
  }
  ASSERT_GT(noise, 100U);
  ASSERT_GT(withheld, 10U);
  auto cloud = rt::read_las(path);
  ASSERT_TRUE(cloud) << cloud.error().message;
  EXPECT_EQ(cloud->classes.counts, count_classes(raw));
  EXPECT_EQ(cloud->classes.dropped_noise, noise);
  EXPECT_EQ(cloud->classes.dropped_withheld, withheld);
  EXPECT_EQ(cloud->classes.dropped_class, 0U);
  EXPECT_EQ(cloud->size(), raw.points.size() - noise - withheld);

  rt::LoadOptions keep;
  keep.keep_withheld = true;
  auto kept = rt::read_las(path, keep);
  ASSERT_TRUE(kept);
  std::size_t all_noise = 0;
  for (const auto& p : raw.points) {
    all_noise += p.cls == 7 || p.cls == 18 ? 1 : 0;
  }
  EXPECT_EQ(kept->size(), raw.points.size() - all_noise);
  EXPECT_EQ(kept->classes.dropped_withheld, 0U);
}

TEST(LasClasses, GroundOnlyKeepsClassTwo) {
  const std::string path = with_noise(temp_path("noisy.las"));
  const RawLas raw = raw_las(read_text(path));
  std::size_t ground = 0;
  for (const auto& p : raw.points) {
    ground += p.cls == 2 && !p.withheld ? 1 : 0;
  }
  ASSERT_GT(ground, 0U);
  rt::LoadOptions o;
  o.classes = {2};
  auto cloud = rt::read_las(path, o);
  ASSERT_TRUE(cloud) << cloud.error().message;
  EXPECT_EQ(cloud->size(), ground);
  EXPECT_EQ(cloud->classes.dropped_class + cloud->classes.dropped_noise + cloud->classes.dropped_withheld + ground,
            raw.points.size());
  o.classes = {6};  // buildings: none in the file
  ridgeline::test::expect_error(rt::read_las(path, o), ridgeline::ErrorCode::kInvalidArgument,
                                {"no point is left", "1: ", "2: "});
  o.classes = {300};
  ridgeline::test::expect_error(rt::read_las(path, o), ridgeline::ErrorCode::kInvalidArgument, {"300", "0-255"});
}

TEST(LasClasses, ExtendedClassesOfFormatSixComeFromTheirOwnByte) {
  const std::string bytes = read_text(real("test1_4.las"));
  const RawLas raw = raw_las(bytes);
  ASSERT_EQ(raw.format, 6);
  // Read as a format 0-5 record (5 low bits of byte 15, withheld bit 7), the flags byte of this
  // file would give other classes and withheld points: the test tells the two layouts apart.
  std::map<int, std::size_t> legacy;
  for (std::size_t i = 0; i < raw.points.size(); ++i) {
    ++legacy[static_cast<unsigned char>(bytes[raw.point_offset + i * raw.record_length + 15]) & 0x1F];
  }
  ASSERT_NE(legacy, count_classes(raw));
  auto cloud = rt::read_las(real("test1_4.las"));
  ASSERT_TRUE(cloud) << cloud.error().message;
  EXPECT_EQ(cloud->classes.counts, count_classes(raw));
  EXPECT_EQ(cloud->size(), raw.points.size());
  EXPECT_EQ(cloud->classes.dropped_withheld, 0U);

  // A class above 31 (only representable in formats 6-10) and the withheld flag of the flags byte.
  std::string edited = bytes;
  edited[raw.point_offset + 16] = static_cast<char>(64);
  edited[raw.point_offset + raw.record_length + 15] |= 0x04;
  const std::string path = temp_path("extended.las");
  write_text(path, edited);
  rt::LoadOptions o;
  o.classes = {64};
  auto only64 = rt::read_las(path, o);
  ASSERT_TRUE(only64) << only64.error().message;
  EXPECT_EQ(only64->size(), 1U);
  EXPECT_EQ(only64->classes.counts.at(64), 1U);
  auto all = rt::read_las(path);
  ASSERT_TRUE(all);
  EXPECT_EQ(all->classes.dropped_withheld, 1U);
  EXPECT_EQ(all->size(), raw.points.size() - 1);
}

// The CRS of each real file, checked against the keys found in its bytes and against gdalsrsinfo.
TEST(LasCrs, GeoKeysGiveTheEpsgCodeOfTheFile) {
  // autzen-utm.las: GeoKey 3072 (ProjectedCSTypeGeoKey) = 26910 in its directory (a hex dump shows
  // the entry 00 0c 00 00 01 00 1e 69), and ProjLinearUnitsGeoKey 9001 (metre).
  const std::string bytes = read_text(real("autzen-utm.las"));
  const std::string entry("\x00\x0c\x00\x00\x01\x00\x1e\x69", 8);
  ASSERT_NE(bytes.find(entry), std::string::npos);
  auto cloud = rt::read_las(real("autzen-utm.las"));
  ASSERT_TRUE(cloud) << cloud.error().message;
  EXPECT_EQ(cloud->crs.epsg, 26910);
  EXPECT_TRUE(cloud->crs.metric());
  EXPECT_FALSE(cloud->crs.geographic);
  const std::string gdal = run_line("gdalsrsinfo -o wkt1 EPSG:26910 2>&1");
  ASSERT_NE(gdal.find("NAD83 / UTM zone 10N"), std::string::npos) << gdal;
  EXPECT_NE(cloud->crs.wkt.find("NAD83 / UTM zone 10N"), std::string::npos);
  EXPECT_TRUE(cloud->warnings.empty());
}

TEST(LasCrs, GeographicFilesAreInDegrees) {
  for (const char* name : {"autzen-dd.las", "epsg_4326.las"}) {
    SCOPED_TRACE(name);
    auto cloud = rt::read_las(real(name));
    ASSERT_TRUE(cloud) << cloud.error().message;
    EXPECT_EQ(cloud->crs.epsg, 4326);
    EXPECT_TRUE(cloud->crs.geographic);
    EXPECT_FALSE(cloud->crs.metric());
    // The reader does not reproject: coordinates stay degrees (Oregon and Texas).
    const Eigen::Vector3d p = cloud->position(0);
    EXPECT_LT(std::abs(p.x()), 180.0);
    EXPECT_LT(std::abs(p.y()), 90.0);
  }
}

TEST(LasCrs, FeetHorizontallyAndVertically) {
  // 4_6_crop.las: ProjectedCSTypeGeoKey 2903 (NAD83(HARN) / New Mexico Central (ftUS)),
  // ProjLinearUnitsGeoKey and VerticalUnitsGeoKey 9003 (US survey foot).
  const std::string proj = run_line("gdalsrsinfo -o proj4 EPSG:2903 2>&1");
  ASSERT_NE(proj.find("+units=us-ft"), std::string::npos) << proj;
  auto crop = rt::read_las(real("4_6_crop.las"));
  ASSERT_TRUE(crop) << crop.error().message;
  EXPECT_EQ(crop->crs.epsg, 2903);
  EXPECT_NEAR(crop->crs.linear_unit_m, 1200.0 / 3937.0, 1e-12);
  EXPECT_NEAR(crop->crs.vertical_unit_m, 1200.0 / 3937.0, 1e-12);
  EXPECT_FALSE(crop->crs.metric());
  // test1_4.las: the same CRS as WKT (global encoding bit 4), its vertical CS nested in the PROJCS
  // with a unit named US survey foot; the elevations (5593-5599) are feet of New Mexico.
  auto t14 = rt::read_las(real("test1_4.las"));
  ASSERT_TRUE(t14) << t14.error().message;
  EXPECT_EQ(t14->crs.epsg, 2903);
  EXPECT_NEAR(t14->crs.linear_unit_m, 1200.0 / 3937.0, 1e-12);
  EXPECT_NEAR(t14->crs.vertical_unit_m, 1200.0 / 3937.0, 1e-12);
}

TEST(LasCrs, AnUnreadableCrsStaysUnknownAndSaysWhy) {
  // warsaw_small.las: its WKT record holds two quote marks, no WKT.
  auto cloud = rt::read_las(real("warsaw_small.las"));
  ASSERT_TRUE(cloud) << cloud.error().message;
  EXPECT_FALSE(cloud->crs.known());
  ASSERT_EQ(cloud->warnings.size(), 1U);
  EXPECT_NE(cloud->warnings[0].find("2112"), std::string::npos) << cloud->warnings[0];

  // A user-defined projection (ProjectedCSTypeGeoKey 32767): autzen-utm's key patched.
  std::string bytes = read_text(real("autzen-utm.las"));
  const std::string entry("\x00\x0c\x00\x00\x01\x00\x1e\x69", 8);
  bytes.replace(bytes.find(entry), entry.size(), std::string("\x00\x0c\x00\x00\x01\x00\xff\x7f", 8));
  // ... and its WKT record renamed, so that the GeoKeys are all there is.
  const std::size_t wkt = bytes.find("liblas");
  ASSERT_NE(wkt, std::string::npos);
  bytes.replace(wkt, 6, "others");
  const std::string path = temp_path("user_defined.las");
  write_text(path, bytes);
  auto user = rt::read_las(path);
  ASSERT_TRUE(user) << user.error().message;
  EXPECT_FALSE(user->crs.known());
  ASSERT_EQ(user->warnings.size(), 1U);
  EXPECT_NE(user->warnings[0].find("32767"), std::string::npos) << user->warnings[0];
}

TEST(PointSpacing, MatchesBruteForceAndTheoryOnRandomPoints) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 100.0);
  rt::PointCloud small;
  for (int i = 0; i < 1500; ++i) {
    small.add_map_point({u(rng), u(rng), 0.0});
  }
  std::vector<double> nn;
  for (std::size_t i = 0; i < small.size(); ++i) {
    double best = INFINITY;
    for (std::size_t j = 0; j < small.size(); ++j) {
      if (i != j) {
        best = std::min(best, (small.position(i) - small.position(j)).head<2>().norm());
      }
    }
    nn.push_back(best);
  }
  std::nth_element(nn.begin(), nn.begin() + nn.size() / 2, nn.end());
  EXPECT_NEAR(rt::median_point_spacing_m(small), nn[nn.size() / 2], 1e-4);

  // Poisson points of density rho: the nearest-neighbour distance has median sqrt(ln 2 / (pi rho)).
  rt::PointCloud big;
  const int n = 300000;
  for (int i = 0; i < n; ++i) {
    big.add_map_point({u(rng), u(rng), u(rng)});
  }
  const double expected = std::sqrt(std::log(2.0) / (M_PI * n / 1e4));
  EXPECT_NEAR(rt::median_point_spacing_m(big), expected, 0.03 * expected);
}

// Every point queried (max_samples = n), on clusters and on a lattice whose steps fall on bucket
// edges: the same median as a brute-force search, to the bit (positions taken from the cloud's
// lower corner, as the search takes them).
TEST(PointSpacing, EveryPointQueriedMatchesBruteForceExactly) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  rt::PointCloud cloud;
  for (int c = 0; c < 40; ++c) {
    const double cx = 500.0 * u(rng);
    const double cy = 300.0 * u(rng);
    for (int k = 0; k < 60; ++k) {
      cloud.add_map_point({cx + 3.0 * u(rng), cy + 3.0 * u(rng), 0.0});
    }
  }
  for (int i = 0; i < 30; ++i) {
    for (int j = 0; j < 20; ++j) {
      cloud.add_map_point({17.0 * i, 15.0 * j, 0.0});
    }
  }
  const Eigen::Vector3d lo = rt::bounds_of(cloud).min_m;
  std::vector<double> nn;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector2d qi = (cloud.position(i) - lo).head<2>();
    double best_sq = INFINITY;
    for (std::size_t j = 0; j < cloud.size(); ++j) {
      const double d_sq = ((cloud.position(j) - lo).head<2>() - qi).squaredNorm();
      if (d_sq > 1e-12) {
        best_sq = std::min(best_sq, d_sq);
      }
    }
    nn.push_back(std::sqrt(best_sq));
  }
  std::nth_element(nn.begin(), nn.begin() + nn.size() / 2, nn.end());
  EXPECT_DOUBLE_EQ(rt::median_point_spacing_m(cloud, cloud.size()), nn[nn.size() / 2]);
}

TEST(PointSpacing, LatticeInFeetAndDegreesComesOutInMetres) {
  rt::PointCloud lattice;
  for (int i = 0; i < 50; ++i) {
    for (int j = 0; j < 50; ++j) {
      lattice.add_map_point({10.0 * i, 10.0 * j, 0.0});
      lattice.add_map_point({10.0 * i, 10.0 * j, 1.0});  // a second return: same xy, not a neighbour
    }
  }
  EXPECT_NEAR(rt::median_point_spacing_m(lattice), 10.0, 1e-6);
  lattice.crs = *rt::crs_from_epsg(2903);  // US survey feet
  EXPECT_NEAR(rt::median_point_spacing_m(lattice), 10.0 * 1200.0 / 3937.0, 1e-6);

  // 0.001 degree steps at 45 N: the east-west step is the shorter one; PROJ measures it in UTM.
  rt::PointCloud degrees;
  degrees.crs = *rt::crs_from_epsg(4326);
  for (int i = 0; i < 30; ++i) {
    for (int j = 0; j < 30; ++j) {
      degrees.add_map_point({9.0 + 0.001 * i, 45.0 + 0.001 * j, 0.0});
    }
  }
  std::vector<Eigen::Vector3d> pair = {{9.015, 45.015, 0.0}, {9.016, 45.015, 0.0}};
  ASSERT_TRUE(rt::transform_points(degrees.crs, rt::utm_crs_for(9.0, 45.0), pair));
  const double utm_step = (pair[1] - pair[0]).head<2>().norm() / 0.9996;  // UTM scale near its meridian
  EXPECT_NEAR(rt::median_point_spacing_m(degrees), utm_step, 0.002 * utm_step);
}

TEST(PointSpacing, FewerThanTwoPositionsHaveNone) {
  rt::PointCloud one;
  one.add_map_point({1.0, 2.0, 3.0});
  EXPECT_TRUE(std::isnan(rt::median_point_spacing_m(one)));
  one.add_map_point({1.0, 2.0, 4.0});
  EXPECT_TRUE(std::isnan(rt::median_point_spacing_m(one)));
}
