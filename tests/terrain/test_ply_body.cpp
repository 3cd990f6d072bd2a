// Binary PLY clouds read by ridgeline (terrain/src/PlyBody.cpp) against PCL's PLYReader on the
// same files (detail::read_ply_cloud_pcl, the path every PLY took before): the same points bit for
// bit, the same Errors; files the direct reader leaves to PCL; truncated and lying headers.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "../common/TestFiles.hpp"
#include "PlyBody.hpp"
#include "ridgeline/terrain/TerrainIo.hpp"

namespace rt = ridgeline::terrain;
namespace detail = ridgeline::terrain::detail;
using ridgeline::ErrorCode;
using ridgeline::test::expect_error;
using ridgeline::test::temp_path;
using ridgeline::test::write_text;

namespace {

struct Prop {
  std::string type;
  std::string name;
};

// Appends v as a value of PLY type `type` in the given byte order.
void put(std::string& out, const std::string& type, double v, bool big) {
  unsigned char b[8];
  std::size_t n = 0;
  auto store = [&](auto x) {
    n = sizeof x;
    std::memcpy(b, &x, n);
  };
  if (type == "char") {
    store(static_cast<std::int8_t>(v));
  } else if (type == "uchar") {
    store(static_cast<std::uint8_t>(v));
  } else if (type == "short") {
    store(static_cast<std::int16_t>(v));
  } else if (type == "ushort") {
    store(static_cast<std::uint16_t>(v));
  } else if (type == "int") {
    store(static_cast<std::int32_t>(v));
  } else if (type == "uint") {
    store(static_cast<std::uint32_t>(v));
  } else if (type == "float") {
    store(static_cast<float>(v));
  } else {
    store(v);
  }
  for (std::size_t i = 0; i < n; ++i) {
    out.push_back(static_cast<char>(b[big ? n - 1 - i : i]));
  }
}

// A binary PLY: `pre` is a header fragment (elements before the vertices) with its body bytes,
// then the vertex element of `props` and `rows`, then `post` (header) with its body bytes.
struct PlySpec {
  bool big{false};
  std::vector<Prop> props;
  std::vector<std::vector<double>> rows;
  std::string pre_header, pre_body, post_header, post_body;
};

std::string ply_bytes(const PlySpec& s) {
  std::string out = std::string("ply\nformat ") + (s.big ? "binary_big_endian" : "binary_little_endian") +
                    " 1.0\ncomment made by test_ply_body\n" + s.pre_header + "element vertex " +
                    std::to_string(s.rows.size()) + "\n";
  for (const auto& p : s.props) {
    out += "property " + p.type + " " + p.name + "\n";
  }
  out += s.post_header + "end_header\n" + s.pre_body;
  for (const auto& row : s.rows) {
    for (std::size_t i = 0; i < s.props.size(); ++i) {
      put(out, s.props[i].type, row[i], s.big);
    }
  }
  return out + s.post_body;
}

// Rows of `props`: x, y, z georeferenced (UTM-like), the others small integers.
std::vector<std::vector<double>> rows_for(const std::vector<Prop>& props, std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<std::vector<double>> rows(n, std::vector<double>(props.size()));
  for (auto& row : rows) {
    for (std::size_t i = 0; i < props.size(); ++i) {
      const std::string& name = props[i].name;
      row[i] = name == "x"   ? 512000.0 + 900.0 * u(rng)
               : name == "y" ? 4123000.0 + 900.0 * u(rng)
               : name == "z" ? 300.0 + 50.0 * u(rng)
                             : std::floor(100.0 * u(rng));
    }
  }
  return rows;
}

bool read_directly(const std::string& path) {
  detail::PlyHeader h;
  return detail::check_ply_header(path, rt::LoadOptions{}.max_points, &h) && detail::ply_body_layout(h).has_value();
}

// The clouds agree bit for bit, or both are errors with the same code.
void expect_same(const ridgeline::Expected<rt::PointCloud>& direct, const ridgeline::Expected<rt::PointCloud>& pcl,
                 bool same_message = true, int line = __builtin_LINE()) {
  SCOPED_TRACE("expect_same called from line " + std::to_string(line));
  ASSERT_EQ(direct.has_value(), pcl.has_value())
      << (direct ? "" : direct.error().message) << (pcl ? "" : pcl.error().message);
  if (!direct) {
    EXPECT_EQ(static_cast<int>(direct.error().code), static_cast<int>(pcl.error().code));
    if (same_message) {
      EXPECT_EQ(direct.error().message, pcl.error().message);
    }
    return;
  }
  EXPECT_EQ(direct->offset_m, pcl->offset_m);
  ASSERT_EQ(direct->size(), pcl->size());
  EXPECT_EQ(std::memcmp(direct->points.data(), pcl->points.data(), direct->size() * sizeof(Eigen::Vector3f)), 0);
  EXPECT_EQ(direct->warnings, pcl->warnings);
  EXPECT_EQ(direct->classes.counts, pcl->classes.counts);
  EXPECT_EQ(direct->crs.epsg, pcl->crs.epsg);
}

void write_and_compare(const std::string& path, const PlySpec& spec, const rt::LoadOptions& o = {}) {
  write_text(path, ply_bytes(spec));
  EXPECT_TRUE(read_directly(path)) << path;
  expect_same(rt::read_ply_cloud(path, o), detail::read_ply_cloud_pcl(path, o));
}

}  // namespace

TEST(PlyBody, FloatAndDoubleInBothByteOrdersMatchPcl) {
  for (const bool big : {false, true}) {
    for (const std::string type : {"float", "double"}) {
      PlySpec s;
      s.big = big;
      s.props = {{type, "x"}, {type, "y"}, {type, "z"}};
      s.rows = rows_for(s.props, 3000, 7);
      write_and_compare(temp_path(type + (big ? "_be.ply" : "_le.ply")), s);
    }
  }
}

TEST(PlyBody, PropertiesBeforeAndBetweenXyzMatchPcl) {
  PlySpec s;
  s.props = {{"uchar", "flags"}, {"double", "x"},    {"short", "s"},    {"float", "z"},        {"int", "i"},
             {"uchar", "red"},   {"uchar", "green"}, {"uchar", "blue"}, {"uchar", "alpha"},    {"ushort", "u"},
             {"char", "c"},      {"uint", "w"},      {"float", "y"},    {"uchar", "intensity"}};
  s.rows = rows_for(s.props, 2000, 11);
  write_and_compare(temp_path("mixed_le.ply"), s);
  s.big = true;
  write_and_compare(temp_path("mixed_be.ply"), s);
}

TEST(PlyBody, ElementsBeforeAndAfterTheVerticesMatchPcl) {
  PlySpec s;
  s.props = {{"float", "x"}, {"float", "y"}, {"float", "z"}};
  s.rows = rows_for(s.props, 500, 3);
  s.pre_header = "element info 3\nproperty int a\nproperty double b\n";
  for (int i = 0; i < 3; ++i) {
    put(s.pre_body, "int", i, false);
    put(s.pre_body, "double", 0.5 * i, false);
  }
  s.post_header =
      "element face 4\nproperty uchar kind\nproperty list uchar int vertex_indices\n"
      "element edge 2\nproperty int a\nproperty int b\n";
  for (int f = 0; f < 4; ++f) {
    put(s.post_body, "uchar", 1, false);
    put(s.post_body, "uchar", f, false);  // lists of 0 to 3 indices
    for (int k = 0; k < f; ++k) {
      put(s.post_body, "int", k, false);
    }
  }
  for (int k = 0; k < 4; ++k) {
    put(s.post_body, "int", k, false);
  }
  write_and_compare(temp_path("elements.ply"), s);
  s.post_body += "trailing bytes";  // PCL 1.13 reads nothing after the last element
  write_and_compare(temp_path("trailing.ply"), s);
}

TEST(PlyBody, NonFiniteCoordinatesMatchPclWithAndWithoutSkipping) {
  PlySpec s;
  s.props = {{"float", "q"}, {"double", "x"}, {"double", "y"}, {"float", "z"}};
  s.rows = rows_for(s.props, 100, 5);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  s.rows[0][1] = nan;  // the first point: the cloud's offset comes from the next one
  s.rows[17][3] = inf;
  s.rows[40][2] = -inf;
  s.rows[99][3] = nan;
  const std::string p = temp_path("nonfinite.ply");
  write_text(p, ply_bytes(s));
  ASSERT_TRUE(read_directly(p));
  expect_error(rt::read_ply_cloud(p), ErrorCode::kParse, {p, "point 0", "not finite"});
  expect_same(rt::read_ply_cloud(p), detail::read_ply_cloud_pcl(p));
  rt::LoadOptions skip;
  skip.skip_invalid_points = true;
  const auto cloud = rt::read_ply_cloud(p, skip);
  ASSERT_TRUE(cloud) << cloud.error().message;
  EXPECT_EQ(cloud->size(), 96U);
  expect_same(cloud, detail::read_ply_cloud_pcl(p, skip));
  s.rows[0][1] = 1.0;
  write_and_compare(temp_path("inf17.ply"), s);  // the error names point 17

  for (auto& row : s.rows) {
    row[2] = nan;
  }
  write_and_compare(temp_path("all_nan.ply"), s, skip);
  expect_error(rt::read_ply_cloud(temp_path("all_nan.ply"), skip), ErrorCode::kParse, {"no valid points"});
}

TEST(PlyBody, TruncatedFilesAndLyingHeadersAreParseErrors) {
  PlySpec s;
  s.props = {{"float", "x"}, {"float", "y"}, {"float", "z"}, {"uchar", "k"}};
  s.rows = rows_for(s.props, 50, 9);
  s.post_header = "element face 2\nproperty list uchar int vertex_indices\n";
  for (int f = 0; f < 2; ++f) {
    put(s.post_body, "uchar", 3, false);
    for (int k = 0; k < 3; ++k) {
      put(s.post_body, "int", k, false);
    }
  }
  const std::string full = ply_bytes(s);
  const std::size_t body = full.find("end_header\n") + 11;
  const std::string p = temp_path("cut.ply");
  // Cut within the vertices, at a record boundary, within and at the start of the faces.
  for (const std::size_t keep : {body, body + 7, body + 13 * 25, full.size() - 30, full.size() - 13, full.size() - 1}) {
    write_text(p, full.substr(0, keep));
    ASSERT_TRUE(read_directly(p));
    expect_error(rt::read_ply_cloud(p), ErrorCode::kParse, {p, "truncated"});
    expect_same(rt::read_ply_cloud(p), detail::read_ply_cloud_pcl(p), false);
  }
  // A header that promises more vertices, or longer lists, than the file holds.
  std::string lying = full;
  lying.replace(lying.find("vertex 50"), 9, "vertex 90");
  write_text(p, lying);
  expect_error(rt::read_ply_cloud(p), ErrorCode::kParse, {p, "truncated", "90 vertices"});
  expect_same(rt::read_ply_cloud(p), detail::read_ply_cloud_pcl(p), false);
  lying = full;
  lying[body + 13 * 50] = static_cast<char>(200);  // the first face claims 200 indices
  write_text(p, lying);
  expect_error(rt::read_ply_cloud(p), ErrorCode::kParse, {p, "truncated", "face"});
  expect_same(rt::read_ply_cloud(p), detail::read_ply_cloud_pcl(p), false);
  lying = full;
  lying.replace(lying.find("face 2"), 6, "face 4000000000");
  write_text(p, lying);
  expect_error(rt::read_ply_cloud(p), ErrorCode::kParse, {p, "truncated", "face"});
  // An element before the vertices with a count far beyond the file.
  lying = full;
  lying.replace(lying.find("element vertex"), 0, "element pre 4000000000\nproperty double a\n");
  write_text(p, lying);
  expect_error(rt::read_ply_cloud(p), ErrorCode::kParse, {p, "truncated"});
  // Too many vertices for the limit: refused by the header check, as before.
  rt::LoadOptions small;
  small.max_points = 10;
  write_text(p, full);
  expect_error(rt::read_ply_cloud(p, small), ErrorCode::kLimitExceeded, {p, "50 vertices"});
}

// Layouts the direct reader leaves to PCL: the result is PCL's, as it always was.
TEST(PlyBody, OtherLayoutsAreLeftToPcl) {
  const std::string p = temp_path("other.ply");
  auto check = [&](const std::string& text, bool direct) {
    write_text(p, text);
    EXPECT_EQ(read_directly(p), direct) << text.substr(0, text.find("end_header"));
    expect_same(rt::read_ply_cloud(p), detail::read_ply_cloud_pcl(p));
  };
  check(
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\n"
      "end_header\n1 2 3\n4 5 6\n",
      false);
  PlySpec s;
  s.props = {{"float", "x"}, {"uchar", "blue"}, {"uchar", "green"}, {"uchar", "red"}, {"float", "y"}, {"float", "z"}};
  s.rows = rows_for(s.props, 4, 1);
  check(ply_bytes(s), false);  // PCL's rgb field is not where its data go
  s.props = {{"int", "x"}, {"float", "y"}, {"float", "z"}};
  check(ply_bytes(s), false);  // "field 'x' is not float or double"
  s.props = {{"float", "x"}, {"float", "y"}, {"float", "z"}};
  s.pre_header = "obj_info num_cols 2\n";
  check(ply_bytes(s), false);
  s.pre_header = "element face 1\nproperty list uchar int vertex_indices\n";
  s.pre_body = std::string("\x01\x00\x00\x00\x00", 5);
  check(ply_bytes(s), false);  // a list before the vertices
  s.pre_header.clear();
  s.pre_body.clear();
  s.post_header = "element face 1\nproperty list short int vertex_indices\n";  // PCL refuses short lengths
  s.post_body = std::string("\x01\x00\x00\x00\x00\x00", 6);
  check(ply_bytes(s), false);
  s.post_header = "element face 1\nproperty list ushort int vertex_indices\n";
  check(ply_bytes(s), true);
}

TEST(PlyBody, ReportsProgressAndCanBeCancelled) {
  PlySpec s;
  s.props = {{"float", "x"}, {"float", "y"}, {"float", "z"}};
  s.rows = rows_for(s.props, 200000, 2);
  const std::string p = temp_path("progress.ply");
  write_text(p, ply_bytes(s));
  expect_same(rt::read_ply_cloud(p), detail::read_ply_cloud_pcl(p));  // 2.4 MB: several blocks
  rt::LoadOptions o;
  std::vector<double> seen;
  o.progress = [&seen](const std::string& stage, double f) {
    EXPECT_EQ(stage, "read");
    seen.push_back(f);
    return true;
  };
  ASSERT_TRUE(rt::read_ply_cloud(p, o));
  ASSERT_GE(seen.size(), 2U);
  EXPECT_EQ(seen.back(), 1.0);
  for (std::size_t i = 1; i < seen.size(); ++i) {
    EXPECT_LE(seen[i - 1], seen[i]);
  }
  o.progress = [](const std::string&, double) { return false; };
  expect_error(rt::read_ply_cloud(p, o), ErrorCode::kCancelled, {p, "cancelled"});
}

// ridgeline's own writer, read back both ways.
TEST(PlyBody, WritePlyCloudReadsBackAsWithPcl) {
  rt::PointCloud c;
  for (int i = 0; i < 1000; ++i) {
    c.add_map_point(Eigen::Vector3d(600000.0 + 0.37 * i, 5000000.0 - 0.11 * i, 2000.0 + std::sin(i)));
  }
  const std::string p = temp_path("written.ply");
  ASSERT_TRUE(rt::write_ply_cloud(p, c));
  EXPECT_TRUE(read_directly(p));
  expect_same(rt::read_point_cloud(p), detail::read_ply_cloud_pcl(p));
}
