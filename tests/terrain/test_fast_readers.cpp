// The large-file paths of the readers (XYZ parsed on every core, PCD binary in large blocks)
// against a reference: the points a straightforward read gives, and the errors of the
// line-by-line read.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <string>

#include "../common/TestFiles.hpp"
#include "ridgeline/grid/Random.hpp"
#include "ridgeline/terrain/TerrainIo.hpp"

namespace rt = ridgeline::terrain;
using ridgeline::ErrorCode;
using ridgeline::test::expect_error;
using ridgeline::test::temp_path;
using ridgeline::test::write_text;

namespace {

void expect_identical(const rt::PointCloud& a, const rt::PointCloud& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.offset_m, b.offset_m);
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(std::memcmp(a.points[i].data(), b.points[i].data(), 12), 0) << "point " << i;
  }
}

// About 12 MB of XYZ lines in every form read_xyz takes (a header, comments, blank lines, CRLF,
// commas, tabs, extra columns, trailing comments, '+' signs), and the cloud they describe.
std::string big_xyz(rt::PointCloud& expected, std::size_t lines = 400000) {
  std::string text = "X,Y,Z,intensity\n# georeferenced, mm\n";
  char buf[128];
  for (std::size_t i = 0; i < lines; ++i) {
    const double x = 512000.0 + 0.001 * static_cast<double>(i * 7919 % 1000003);
    const double y = 4123000.0 + 0.001 * static_cast<double>(i * 104729 % 999983);
    const double z = 800.0 + 0.001 * static_cast<double>(i % 100000);
    switch (i % 6) {
      case 0:
        std::snprintf(buf, sizeof buf, "%.3f %.3f %.3f\n", x, y, z);
        break;
      case 1:
        std::snprintf(buf, sizeof buf, "%.3f,%.3f,%.3f,17\r\n", x, y, z);
        break;
      case 2:
        std::snprintf(buf, sizeof buf, "\t%.3f\t%.3f\t+%.3f # c\n", x, y, z);
        break;
      case 3:
        std::snprintf(buf, sizeof buf, "# comment %zu\n\n%.3f; %.3f; %.3f; 1 2 3\n", i, x, y, z);
        break;
      case 4:
        std::snprintf(buf, sizeof buf, "   \n%.3fe0 %.3f %.3f\n", x, y, z);
        break;
      default:
        std::snprintf(buf, sizeof buf, "%.3f %.3f %.3f 0.5 0.25", x, y, z);
        std::strcat(buf, "\n");
        break;
    }
    text += buf;
    char num[3][32];
    std::snprintf(num[0], 32, "%.3f", x);
    std::snprintf(num[1], 32, "%.3f", y);
    std::snprintf(num[2], 32, "%.3f", z);
    expected.add_map_point(
        Eigen::Vector3d(std::strtod(num[0], nullptr), std::strtod(num[1], nullptr), std::strtod(num[2], nullptr)));
  }
  return text;
}

}  // namespace

TEST(FastXyz, LargeFileGivesTheSamePointsAsTheLineByLineRead) {
  rt::PointCloud expected;
  const std::string text = big_xyz(expected);
  ASSERT_GT(text.size(), std::size_t{8} << 20);  // the parallel path
  const std::string p = temp_path("big.xyz");
  write_text(p, text);
  auto c = rt::read_xyz(p);
  ASSERT_TRUE(c) << c.error().message;
  expect_identical(*c, expected);
  // The first 2 MB alone take the line-by-line path: the same points as the start of the cloud.
  const std::string q = temp_path("big_head.xyz");
  write_text(q, text.substr(0, text.find('\n', 2 << 20) + 1));
  auto head = rt::read_xyz(q);
  ASSERT_TRUE(head) << head.error().message;
  ASSERT_LT(head->size(), c->size());
  rt::PointCloud start = *c;
  start.points.resize(head->size());
  expect_identical(*head, start);
}

TEST(FastXyz, LargeFileErrorsNameTheLineAsBefore) {
  rt::PointCloud expected;
  std::string text = big_xyz(expected);
  const std::string p = temp_path("big_bad.xyz");
  // A bad word in the last quarter (another core's part): the error names its line.
  std::size_t at = text.size() * 7 / 8;
  at = text.find('\n', at) + 1;
  const auto line = static_cast<std::size_t>(std::count(text.begin(), text.begin() + at, '\n')) + 1;
  write_text(p, text.substr(0, at) + "1 2 three\n" + text.substr(at));
  expect_error(rt::read_xyz(p), ErrorCode::kParse, {p, "line " + std::to_string(line) + ":", "three"});
  write_text(p, text.substr(0, at) + "1 2 inf\n" + text.substr(at));
  expect_error(rt::read_xyz(p), ErrorCode::kParse, {p, "line " + std::to_string(line) + ":", "not finite"});
  rt::LoadOptions skip;
  skip.skip_invalid_points = true;
  auto c = rt::read_xyz(p, skip);
  ASSERT_TRUE(c) << c.error().message;
  expect_identical(*c, expected);
  // A column header is only taken on the first line of the file.
  write_text(p, text.substr(0, at) + "x y z\n" + text.substr(at));
  expect_error(rt::read_xyz(p), ErrorCode::kParse, {p, "line " + std::to_string(line) + ":"});
  // The point limit names the line of the first point past it.
  write_text(p, text);
  rt::LoadOptions few;
  few.max_points = expected.size() - 10;
  expect_error(rt::read_xyz(p, few), ErrorCode::kLimitExceeded, {p, "more than the limit"});
  // Cancelling stops it.
  rt::LoadOptions cancel;
  cancel.progress = [](const char*, double f) { return f < 0.3; };
  expect_error(rt::read_xyz(p, cancel), ErrorCode::kCancelled, {p, "cancelled"});
}

namespace {

void append(std::string& s, const void* p, std::size_t n) { s.append(static_cast<const char*>(p), n); }

}  // namespace

// PCD binary in another field order, with doubles, extra fields and an organised cloud with NaN
// ("no return"): the same points as the ASCII PCD of the same values (a reader left as it was).
TEST(FastPcd, BinaryOddLayoutsGiveTheSamePointsAsAscii) {
  const std::string fields = "FIELDS intensity z x rgb y\nSIZE 2 8 4 4 8\nTYPE U F F F F\nCOUNT 1 1 1 1 1\n";
  const int w = 300;
  const int h = 2;
  std::string head = "# .PCD v0.7\nVERSION 0.7\n" + fields + "WIDTH " + std::to_string(w) + "\nHEIGHT " +
                     std::to_string(h) + "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(w * h) + "\nDATA ";
  std::string binary = head + "binary\n";
  std::string ascii = head + "ascii\n";
  char buf[256];
  for (int i = 0; i < w * h; ++i) {
    const std::uint16_t intensity = static_cast<std::uint16_t>(i);
    const double z = i % 97 == 5 ? NAN : 1234.5 + 0.001 * i;
    const float x = 0.37F * static_cast<float>(i % 50);
    const float rgb = 1.0F;
    const double y = 4123456.789 + 0.25 * (i / 50);
    append(binary, &intensity, 2);
    append(binary, &z, 8);
    append(binary, &x, 4);
    append(binary, &rgb, 4);
    append(binary, &y, 8);
    std::snprintf(buf, sizeof buf, "%u %.17g %.17g %.17g %.17g\n", intensity, z, static_cast<double>(x), 1.0, y);
    ascii += buf;
  }
  const std::string pb = temp_path("odd_binary.pcd");
  const std::string pa = temp_path("odd_ascii.pcd");
  write_text(pb, binary);
  write_text(pa, ascii);
  auto b = rt::read_pcd(pb);
  auto a = rt::read_pcd(pa);
  ASSERT_TRUE(b) << b.error().message;
  ASSERT_TRUE(a) << a.error().message;
  EXPECT_LT(b->size(), static_cast<std::size_t>(w * h));  // the NaN ones dropped
  expect_identical(*b, *a);
  // Not organised: NaN is an error naming the point, unless skipped.
  std::string flat = binary;
  flat.replace(flat.find("WIDTH 300\nHEIGHT 2"), 18, "WIDTH 600\nHEIGHT 1");
  write_text(pb, flat);
  expect_error(rt::read_pcd(pb), ErrorCode::kParse, {pb, "point 5 ", "not finite"});
  rt::LoadOptions skip;
  skip.skip_invalid_points = true;
  auto s = rt::read_pcd(pb, skip);
  ASSERT_TRUE(s) << s.error().message;
  expect_identical(*s, *a);
}

// PCD binary_compressed (PCL's LZF writer) gives the points the binary encoding gives: on a
// regular grid (back references of every length and distance), on noise (mostly literal runs),
// and on constant and short-period values (back references overlapping their own output).
TEST(FastPcd, CompressedGivesTheSamePointsAsBinary) {
  std::vector<rt::PointCloud> clouds(3);
  ridgeline::Random random(17);
  for (int i = 0; i < 200000; ++i) {
    clouds[0].add_map_point(
        Eigen::Vector3d(500000.0 + 0.01 * (i % 1000), 4100000.0 + 0.01 * (i / 1000), 0.001 * (i % 7)));
    clouds[1].add_map_point(
        Eigen::Vector3d(random.uniform(0.0, 1000.0), random.uniform(0.0, 1000.0), random.uniform(-50.0, 50.0)));
    clouds[2].add_map_point(Eigen::Vector3d(i % 3, 7.0, i < 100000 ? 1.0 : 0.25 * (i % 2)));
  }
  for (std::size_t k = 0; k < clouds.size(); ++k) {
    const std::string pb = temp_path("lzf_ref" + std::to_string(k) + ".pcd");
    const std::string pc = temp_path("lzf" + std::to_string(k) + ".pcd");
    ASSERT_TRUE(rt::write_pcd(pb, clouds[k], rt::PcdEncoding::kBinary));
    ASSERT_TRUE(rt::write_pcd(pc, clouds[k], rt::PcdEncoding::kBinaryCompressed));
    auto b = rt::read_pcd(pb);
    auto z = rt::read_pcd(pc);
    ASSERT_TRUE(b) << b.error().message;
    ASSERT_TRUE(z) << k << ": " << z.error().message;
    expect_identical(*z, *b);
  }
  // A point that is not finite far into the file: an error naming it, or skipped on request as
  // in the binary encoding.
  rt::PointCloud holes = clouds[0];
  holes.points[150000].y() = NAN;
  const std::string pb = temp_path("nan_ref.pcd");
  const std::string pc = temp_path("lzf_nan.pcd");
  ASSERT_TRUE(rt::write_pcd(pb, holes, rt::PcdEncoding::kBinary));
  ASSERT_TRUE(rt::write_pcd(pc, holes, rt::PcdEncoding::kBinaryCompressed));
  expect_error(rt::read_pcd(pc), ErrorCode::kParse, {pc, "point 150000", "not finite"});
  rt::LoadOptions skip;
  skip.skip_invalid_points = true;
  auto b = rt::read_pcd(pb, skip);
  auto z = rt::read_pcd(pc, skip);
  ASSERT_TRUE(b) << b.error().message;
  ASSERT_TRUE(z) << z.error().message;
  ASSERT_EQ(z->size(), holes.size() - 1);
  expect_identical(*z, *b);
}

// What each cloud writer keeps of UTM coordinates: LAS (scaled integers with an offset) to the
// millimetre, PCD and PLY (float32, for PCL's typed loaders) to float32's spacing there (0.5 m at
// a northing of 4.1e6 m); local coordinates to the millimetre everywhere.
TEST(CloudWriters, WhatEachKeepsOfUtmCoordinates) {
  rt::PointCloud utm;
  rt::PointCloud local;
  for (int i = 0; i < 5000; ++i) {
    utm.add_map_point(Eigen::Vector3d(512345.123 + 0.013 * i, 4123456.789 - 0.007 * i, 812.345 + 0.001 * i));
    local.add_map_point(Eigen::Vector3d(0.013 * i, 100.0 - 0.007 * i, 0.001 * i));
  }
  struct Writer {
    const char* name;
    std::function<ridgeline::Status(const std::string&, const rt::PointCloud&)> write;
    double utm_error_m;
  };
  const Writer writers[] = {
      {"binary.pcd", [](const std::string& p, const rt::PointCloud& c) { return rt::write_pcd(p, c); }, 0.25},
      {"lzf.pcd",
       [](const std::string& p, const rt::PointCloud& c) {
         return rt::write_pcd(p, c, rt::PcdEncoding::kBinaryCompressed);
       },
       0.25},
      {"cloud.ply", [](const std::string& p, const rt::PointCloud& c) { return rt::write_ply_cloud(p, c); }, 0.25},
      {"cloud.las", [](const std::string& p, const rt::PointCloud& c) { return rt::write_las(p, c); }, 0.0005},
  };
  for (const Writer& w : writers) {
    for (const rt::PointCloud* cloud : {&utm, &local}) {
      const std::string path = temp_path(std::string(cloud == &utm ? "utm_" : "local_") + w.name);
      ASSERT_TRUE(w.write(path, *cloud)) << path;
      const auto back = rt::read_point_cloud(path);
      ASSERT_TRUE(back) << back.error().message;
      ASSERT_EQ(back->size(), cloud->size()) << path;
      double worst = 0.0;
      for (std::size_t k = 0; k < cloud->size(); ++k) {
        worst = std::max(worst, (back->position(k) - cloud->position(k)).cwiseAbs().maxCoeff());
      }
      EXPECT_LE(worst, cloud == &utm ? w.utm_error_m + 1e-9 : 1e-3) << path;
    }
  }
}
