// Every terrain loader with good and bad files written by the tests.
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <vector>

#include "../common/TestFiles.hpp"
#include "ridgeline/grid/Random.hpp"
#include "ridgeline/terrain/EsriAscii.hpp"
#include "ridgeline/terrain/GridDirectory.hpp"
#include "ridgeline/terrain/OctreeGround.hpp"
#include "ridgeline/terrain/TerrainIo.hpp"

namespace rt = ridgeline::terrain;
namespace rg = ridgeline::grid;
using ridgeline::ErrorCode;
using ridgeline::test::expect_error;
using ridgeline::test::read_text;
using ridgeline::test::temp_path;
using ridgeline::test::write_text;

namespace {

rt::PointCloud sample_cloud(const Eigen::Vector3d& offset = Eigen::Vector3d::Zero()) {
  rt::PointCloud c;
  c.offset_m = offset;
  for (int i = 0; i < 50; ++i) {
    c.points.emplace_back(0.25F * static_cast<float>(i % 10), 0.5F * static_cast<float>(i / 10),
                          0.01F * static_cast<float>(i));
  }
  return c;
}

void expect_same_points(const rt::PointCloud& a, const rt::PointCloud& b, double tol) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_LT((a.position(i) - b.position(i)).norm(), tol) << "point " << i;
  }
}

}  // namespace

// ---- XYZ ----------------------------------------------------------------------------------------
TEST(Xyz, ReadsHeaderCommentsSeparatorsAndExtraColumns) {
  const std::string p = temp_path("good.xyz");
  write_text(p, "X,Y,Z,intensity\n# a comment\n1.5, 2.5, 3.5, 99\n\n-4 5e1 +6 # trailing comment\r\n7\t8\t9\n");
  auto c = rt::read_xyz(p);
  ASSERT_TRUE(c) << c.error().message;
  ASSERT_EQ(c->size(), 3U);
  EXPECT_NEAR(c->position(0).x(), 1.5, 1e-6);
  EXPECT_NEAR(c->position(1).y(), 50.0, 1e-6);
  EXPECT_NEAR(c->position(1).z(), 6.0, 1e-6);
  EXPECT_NEAR(c->position(2).z(), 9.0, 1e-6);
}

TEST(Xyz, KeepsMillimetresOfGeoreferencedCoordinates) {
  const std::string p = temp_path("utm.xyz");
  write_text(p, "512345.123 4123456.789 1234.567\n512346.001 4123457.002 1235.004\n");
  auto c = rt::read_xyz(p);
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_NEAR(c->position(0).x(), 512345.123, 1e-3);
  EXPECT_NEAR(c->position(1).y(), 4123457.002, 1e-3);
}

TEST(Xyz, RoundTripsThroughTheWriter) {
  const std::string p = temp_path("rt.xyz");
  const rt::PointCloud c = sample_cloud(Eigen::Vector3d(1000, 2000, 300));
  ASSERT_TRUE(rt::write_xyz(p, c));
  auto back = rt::read_xyz(p);
  ASSERT_TRUE(back) << back.error().message;
  expect_same_points(c, *back, 1e-3);
}

TEST(Xyz, BadFilesGiveErrorsNamingFileAndLine) {
  const std::string p = temp_path("bad.xyz");
  write_text(p, "1 2 3\n4 5\n");
  expect_error(rt::read_xyz(p), ErrorCode::kParse, {p, "line 2", "x y z"});
  write_text(p, "1 2 3\n4 5 nan\n");
  expect_error(rt::read_xyz(p), ErrorCode::kParse, {p, "line 2", "not finite"});
  write_text(p, "1 2 3\n4 5 inf\n");
  expect_error(rt::read_xyz(p), ErrorCode::kParse, {"line 2", "not finite"});
  write_text(p, "1 2 3\n4 five 6\n");
  expect_error(rt::read_xyz(p), ErrorCode::kParse, {"line 2", "five"});
  write_text(p, "");
  expect_error(rt::read_xyz(p), ErrorCode::kParse, {p, "no points"});
  write_text(p, "# only a comment\nx y z\n");
  expect_error(rt::read_xyz(p), ErrorCode::kParse, {"no points"});
  expect_error(rt::read_xyz(temp_path("missing.xyz")), ErrorCode::kIo, {"missing.xyz"});
}

TEST(Xyz, SkipsInvalidPointsOnRequestAndHonoursThePointLimit) {
  const std::string p = temp_path("nan.xyz");
  write_text(p, "1 2 3\nnan 1 1\n4 5 6\n");
  rt::LoadOptions o;
  o.skip_invalid_points = true;
  auto c = rt::read_xyz(p, o);
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ(c->size(), 2U);
  o.max_points = 1;
  expect_error(rt::read_xyz(p, o), ErrorCode::kLimitExceeded, {p, "limit"});
}

// ---- LAS ----------------------------------------------------------------------------------------
namespace {

// A LAS file written field by field (to make lying headers): version 1.minor, `format`, records of
// `record_length` bytes holding (X, Y, Z) int32 triples.
struct LasSpec {
  int minor{2};
  int format{0};
  int record_length{20};
  std::uint64_t count_header{0};  // 0: the real count
  double scale{0.01};
  Eigen::Vector3d offset{500000.0, 4000000.0, 1000.0};
  bool bounds{true};
  std::vector<Eigen::Vector3i> records{{0, 0, 0}, {100, 200, 300}, {-150, 50, 25}};
  int header_size{0};  // 0: the version's size
};

template <class T>
void put(std::string& s, std::size_t at, T v) {
  std::memcpy(&s[at], &v, sizeof(T));
}

std::string make_las(const LasSpec& spec) {
  const int hs = spec.header_size != 0 ? spec.header_size : (spec.minor >= 4 ? 375 : (spec.minor == 3 ? 235 : 227));
  const int real_hs = std::max(hs, spec.minor >= 4 ? 375 : 227);
  std::string s(static_cast<std::size_t>(real_hs) + spec.records.size() * spec.record_length, '\0');
  std::memcpy(&s[0], "LASF", 4);
  s[24] = 1;
  s[25] = static_cast<char>(spec.minor);
  put<std::uint16_t>(s, 94, static_cast<std::uint16_t>(hs));
  put<std::uint32_t>(s, 96, static_cast<std::uint32_t>(real_hs));
  s[104] = static_cast<char>(spec.format);
  put<std::uint16_t>(s, 105, static_cast<std::uint16_t>(spec.record_length));
  const std::uint64_t n = spec.count_header != 0 ? spec.count_header : spec.records.size();
  put<std::uint32_t>(s, 107, spec.format >= 6 ? 0U : static_cast<std::uint32_t>(n));
  for (int i = 0; i < 3; ++i) {
    put<double>(s, 131 + 8 * i, spec.scale);
    put<double>(s, 155 + 8 * i, spec.offset[i]);
    if (spec.bounds) {
      int lo = spec.records[0][i];
      int hi = lo;
      for (const auto& r : spec.records) {
        lo = std::min(lo, r[i]);
        hi = std::max(hi, r[i]);
      }
      put<double>(s, 179 + 16 * i, hi * spec.scale + spec.offset[i]);
      put<double>(s, 187 + 16 * i, lo * spec.scale + spec.offset[i]);
    }
  }
  if (spec.minor >= 4) {
    put<std::uint64_t>(s, 247, n);
  }
  for (std::size_t k = 0; k < spec.records.size(); ++k) {
    for (int i = 0; i < 3; ++i) {
      put<std::int32_t>(s, real_hs + k * spec.record_length + 4 * i, spec.records[k][i]);
    }
  }
  return s;
}

}  // namespace

TEST(Las, AppliesScaleAndOffsetForEveryVersionAndSupportedFormat) {
  const struct {
    int minor;
    int format;
    int length;
  } cases[] = {{2, 0, 20}, {2, 1, 28}, {2, 2, 26}, {2, 3, 34}, {3, 1, 28},
               {4, 6, 30}, {4, 7, 36}, {4, 8, 38}, {4, 0, 24}};
  for (const auto& c : cases) {
    LasSpec spec;
    spec.minor = c.minor;
    spec.format = c.format;
    spec.record_length = c.length;
    const std::string p = temp_path("v1" + std::to_string(c.minor) + "f" + std::to_string(c.format) + ".las");
    write_text(p, make_las(spec));
    auto cloud = rt::read_las(p);
    ASSERT_TRUE(cloud) << cloud.error().message;
    ASSERT_EQ(cloud->size(), 3U);
    EXPECT_NEAR(cloud->position(1).x(), 500001.0, 1e-6);
    EXPECT_NEAR(cloud->position(1).y(), 4000002.0, 1e-6);
    EXPECT_NEAR(cloud->position(1).z(), 1003.0, 1e-6);
    EXPECT_NEAR(cloud->position(2).x(), 499998.5, 1e-6);
  }
}

TEST(Las, ReadBufferIsBoundedByTheFileNotTheRecordLength) {
  // One point in records of 65535 bytes: the reader's buffer was 65536 records (4 GiB). Read in a
  // child whose address space is limited to 1 GiB (left out under ASan, whose allocation size
  // limit catches it instead).
  LasSpec spec;
  spec.record_length = 65535;
  spec.records = {{0, 0, 0}};
  const std::string p = temp_path("long_records.las");
  write_text(p, make_las(spec));
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    bool asan = false;
#if defined(__SANITIZE_ADDRESS__)
    asan = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
    asan = true;
#endif
#endif
    if (!asan) {
      const rlimit limit{rlim_t{1} << 30, rlim_t{1} << 30};
      ::setrlimit(RLIMIT_AS, &limit);
    }
    auto cloud = rt::read_las(p);
    ::_exit(cloud && cloud->size() == 1 ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "status " << status;
}

TEST(Las, RoundTripsThroughTheWriter) {
  const std::string p = temp_path("rt.las");
  const rt::PointCloud c = sample_cloud(Eigen::Vector3d(600000, 5000000, 2000));
  ASSERT_TRUE(rt::write_las(p, c, 0.001));
  auto back = rt::read_point_cloud(p);
  ASSERT_TRUE(back) << back.error().message;
  expect_same_points(c, *back, 1e-3);
}

TEST(Las, RefusesLazWithAHintToDecompress) {
  const std::string p = temp_path("x.laz");
  write_text(p, make_las({}));
  expect_error(rt::read_point_cloud(p), ErrorCode::kUnsupported, {p, "LAZ", "decompress", "laszip"});
  LasSpec spec;
  spec.format = 0x80 | 1;
  spec.record_length = 28;
  const std::string q = temp_path("compressed.las");
  write_text(q, make_las(spec));
  expect_error(rt::read_las(q), ErrorCode::kUnsupported, {q, "LAZ", "decompress"});
}

TEST(Las, LyingOrBrokenHeadersGiveClearErrors) {
  const std::string p = temp_path("bad.las");
  auto check = [&](const LasSpec& spec, ErrorCode code, std::initializer_list<std::string> what,
                   int line = __builtin_LINE()) {
    write_text(p, make_las(spec));
    expect_error(rt::read_las(p), code, what, line);
  };
  LasSpec s;
  s.count_header = 1000;
  check(s, ErrorCode::kParse, {p, "truncated", "1000 points"});
  s = {};
  s.scale = 0.0;
  check(s, ErrorCode::kParse, {"scale"});
  s = {};
  s.record_length = 12;
  check(s, ErrorCode::kParse, {"record length 12"});
  s = {};
  s.format = 4;
  s.record_length = 57;
  check(s, ErrorCode::kUnsupported, {"format 4"});
  s = {};
  s.format = 6;
  s.record_length = 30;
  check(s, ErrorCode::kParse, {"needs LAS 1.4"});
  s = {};
  s.header_size = 100;
  check(s, ErrorCode::kParse, {"header size 100"});
  s = {};
  s.records = {};
  s.bounds = false;
  check(s, ErrorCode::kParse, {"no points"});
  // Bounds that do not contain the points.
  std::string text = make_las({});
  put<double>(text, 179, 500000.5);  // max x below the second point's 500001
  write_text(p, text);
  expect_error(rt::read_las(p), ErrorCode::kParse, {"outside the header's bounds", "header is wrong"});
  write_text(p, make_las({}).substr(0, 100));
  expect_error(rt::read_las(p), ErrorCode::kParse, {"truncated LAS header"});
  text = make_las({});
  text[0] = 'X';
  write_text(p, text);
  expect_error(rt::read_las(p), ErrorCode::kParse, {"LASF"});
  expect_error(rt::read_las(temp_path("none.las")), ErrorCode::kIo, {"none.las"});
}

// ---- PCD and PLY through PCL ---------------------------------------------------------------------
TEST(Pcd, RoundTripsAllThreeEncodings) {
  const rt::PointCloud c = sample_cloud(Eigen::Vector3d(100, 200, 50));
  for (auto enc : {rt::PcdEncoding::kAscii, rt::PcdEncoding::kBinary, rt::PcdEncoding::kBinaryCompressed}) {
    const std::string p = temp_path("rt" + std::to_string(static_cast<int>(enc)) + ".pcd");
    ASSERT_TRUE(rt::write_pcd(p, c, enc));
    auto back = rt::read_point_cloud(p);
    ASSERT_TRUE(back) << back.error().message;
    expect_same_points(c, *back, 1e-4);
  }
}

TEST(Pcd, ReadsDoubleFieldsAndExtraFields) {
  const std::string p = temp_path("double.pcd");
  write_text(
      p,
      "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z intensity\nSIZE 8 8 8 4\nTYPE F F F F\nCOUNT 1 1 1 1\n"
      "WIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n512345.125 4123456.5 10.25 7\n1 2 3 8\n");
  auto c = rt::read_pcd(p);
  ASSERT_TRUE(c) << c.error().message;
  ASSERT_EQ(c->size(), 2U);
  EXPECT_NEAR(c->position(0).x(), 512345.125, 1e-3);
  EXPECT_NEAR(c->position(1).z(), 3.0, 1e-6);
}

TEST(Pcd, BadFilesGiveErrors) {
  const std::string p = temp_path("bad.pcd");
  const rt::PointCloud c = sample_cloud();
  ASSERT_TRUE(rt::write_pcd(p, c, rt::PcdEncoding::kBinary));
  const std::string full = read_text(p);
  const std::size_t data_at = full.find("DATA binary\n") + 12;
  write_text(p, full.substr(0, data_at + 300));  // 25 of the 50 points (PCL pads files to pages)
  expect_error(rt::read_pcd(p), ErrorCode::kParse, {p, "truncated", "50 points"});
  write_text(p, "this is not a pcd file\n");
  expect_error(rt::read_pcd(p), ErrorCode::kParse, {p});
  write_text(p,
             "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA "
             "ascii\n1 2 3\nnan 1 2\n");
  expect_error(rt::read_pcd(p), ErrorCode::kParse, {p, "point 1", "not finite"});
  write_text(p,
             "VERSION 0.7\nFIELDS a b c\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA "
             "ascii\n1 2 3\n");
  expect_error(rt::read_pcd(p), ErrorCode::kParse, {p, "no 'x' field"});
  expect_error(rt::read_pcd(temp_path("none.pcd")), ErrorCode::kIo, {"none.pcd"});
}

TEST(Ply, ReadsBinaryFloatAndAsciiDoubleWithExtraProperties) {
  const rt::PointCloud c = sample_cloud(Eigen::Vector3d(10, 20, 30));
  const std::string p = temp_path("rt.ply");
  ASSERT_TRUE(rt::write_ply_cloud(p, c));
  auto back = rt::read_point_cloud(p);
  ASSERT_TRUE(back) << back.error().message;
  expect_same_points(c, *back, 1e-4);

  const std::string q = temp_path("ascii.ply");
  write_text(q,
             "ply\nformat ascii 1.0\nelement vertex 2\nproperty float quality\nproperty double x\nproperty double y\n"
             "property double z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n"
             "0.5 512345.125 4123456.5 10.25 255 0 0\n0.1 1 2 3 0 0 255\n");
  auto a = rt::read_ply_cloud(q);
  ASSERT_TRUE(a) << a.error().message;
  ASSERT_EQ(a->size(), 2U);
  EXPECT_NEAR(a->position(0).x(), 512345.125, 1e-3);
  EXPECT_NEAR(a->position(0).y(), 4123456.5, 1e-3);
  EXPECT_NEAR(a->position(1).z(), 3.0, 1e-6);
}

TEST(Ply, BadFilesGiveErrors) {
  const std::string p = temp_path("bad.ply");
  write_text(p,
             "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float "
             "z\nend_header\n1 2 3\n");
  expect_error(rt::read_ply_cloud(p), ErrorCode::kParse, {p});
  write_text(p, "not a ply at all\n");
  expect_error(rt::read_ply_cloud(p), ErrorCode::kParse, {p});
  write_text(p,
             "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float "
             "z\nend_header\n1 inf 3\n");
  expect_error(rt::read_ply_cloud(p), ErrorCode::kParse, {p, "not finite"});
}

// ---- Meshes through assimp ----------------------------------------------------------------------
TEST(Mesh, ReadsObjAndStlAndRoundTripsTheWriter) {
  ridgeline::TriangleMesh m;
  m.vertices = {{0, 0, 0}, {4, 0, 1}, {4, 4, 2}, {0, 4, 1}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  const std::string p = temp_path("m.obj");
  ASSERT_TRUE(rt::write_obj(p, m));
  auto back = rt::read_mesh(p);
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(back->triangles.size(), 2U);
  EXPECT_EQ(back->vertices.size(), 4U);

  const std::string s = temp_path("m.stl");
  write_text(s,
             "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n"
             "endsolid t\n");
  auto stl = rt::read_mesh(s);
  ASSERT_TRUE(stl) << stl.error().message;
  EXPECT_EQ(stl->triangles.size(), 1U);
  // Quads are triangulated.
  const std::string q = temp_path("quad.obj");
  write_text(q, "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
  auto quad = rt::read_mesh(q);
  ASSERT_TRUE(quad) << quad.error().message;
  EXPECT_EQ(quad->triangles.size(), 2U);
}

// Each material of the file becomes one part with its MTL diffuse colour (the renderer's vehicle
// colours): a red quad at z = 0 and a blue triangle at z = 1.
TEST(Mesh, MaterialsBecomePartsWithTheirColours) {
  write_text(temp_path("parts.mtl"), "newmtl red\nKd 0.9 0.1 0.2\nnewmtl blue\nKd 0.1 0.2 0.7\n");
  const std::string p = temp_path("parts.obj");
  write_text(p,
             "mtllib parts.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 0 1 1\n"
             "usemtl red\nf 1 2 3 4\nusemtl blue\nf 5 6 7\n");
  auto mesh = rt::read_mesh(p);
  ASSERT_TRUE(mesh) << mesh.error().message;
  ASSERT_EQ(mesh->parts.size(), 2U);
  std::size_t covered = 0;
  for (const ridgeline::TriangleMesh::Part& part : mesh->parts) {
    const bool red = part.color.x() > 0.5F;
    EXPECT_TRUE(part.color.isApprox(red ? Eigen::Vector3f(0.9F, 0.1F, 0.2F) : Eigen::Vector3f(0.1F, 0.2F, 0.7F), 1e-5F))
        << part.color.transpose();
    EXPECT_EQ(part.triangle_count, red ? 2U : 1U);
    EXPECT_EQ(part.first_triangle, covered);
    covered += part.triangle_count;
    for (std::size_t t = part.first_triangle; t < part.first_triangle + part.triangle_count; ++t) {
      for (std::uint32_t v : mesh->triangles[t]) {
        EXPECT_NEAR(mesh->position(v).z(), red ? 0.0 : 1.0, 1e-9);
      }
    }
  }
  EXPECT_EQ(covered, mesh->triangles.size());
}

// glTF is y-up by its specification: a ramp rising towards +x with y_gltf as its height must come
// out z-up, its height in z and its glTF -z axis as north (+y).
std::string base64(const std::string& bytes) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::uint32_t n = (static_cast<std::uint8_t>(bytes[i]) << 16) |
                            (i + 1 < bytes.size() ? static_cast<std::uint8_t>(bytes[i + 1]) << 8 : 0) |
                            (i + 2 < bytes.size() ? static_cast<std::uint8_t>(bytes[i + 2]) : 0);
    out += kAlphabet[(n >> 18) & 63];
    out += kAlphabet[(n >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(n >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kAlphabet[n & 63] : '=';
  }
  return out;
}

TEST(Mesh, GltfIsTurnedZUp) {
  // Vertices (glTF frame): a 4 m x 4 m ramp, height y = 0.5 * x, north = -z.
  const float positions[] = {0, 0, 0, 4, 2, 0, 4, 2, -4, 0, 0, -4};
  const std::uint16_t indices[] = {0, 1, 2, 0, 2, 3};
  std::string buffer(reinterpret_cast<const char*>(positions), sizeof positions);
  buffer.append(reinterpret_cast<const char*>(indices), sizeof indices);
  const std::string gltf =
      R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
 "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
 "buffers": [{"byteLength": 60, "uri": "data:application/octet-stream;base64,)" +
      base64(buffer) + R"("}],
 "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48, "byteLength": 12}],
 "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [0, 0, -4], "max": [4, 2, 0]},
               {"bufferView": 1, "componentType": 5123, "count": 6, "type": "SCALAR"}]})";
  const std::string p = temp_path("ramp.gltf");
  write_text(p, gltf);
  auto mesh = rt::read_mesh(p);
  ASSERT_TRUE(mesh) << mesh.error().message;
  ASSERT_EQ(mesh->triangles.size(), 2U);
  double max_y = -1e9;
  for (const auto& v : mesh->vertices) {
    const Eigen::Vector3d w = v.cast<double>() + mesh->offset_m;
    EXPECT_NEAR(w.z(), 0.5 * w.x(), 1e-6) << "height must be z";
    EXPECT_GE(w.y(), -1e-6) << "glTF -z is north (+y)";
    max_y = std::max(max_y, w.y());
  }
  EXPECT_NEAR(max_y, 4.0, 1e-6);
}

TEST(Mesh, BadFilesGiveErrors) {
  const std::string p = temp_path("bad.obj");
  write_text(p, "v 0 0 0\nv 1 0 0\n");
  expect_error(rt::read_mesh(p), ErrorCode::kParse, {p});
  const std::string q = temp_path("bad.stl");
  write_text(q, "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0\n");
  expect_error(rt::read_mesh(q), ErrorCode::kParse, {q});
  expect_error(rt::read_mesh(temp_path("none.obj")), ErrorCode::kIo, {"none.obj"});
}

// ---- Rasters --------------------------------------------------------------------------------------
namespace {

rg::Raster sample_raster() {
  rg::Raster r;
  r.geometry.origin_m = rg::Position(1000.0, 2000.0);
  r.geometry.resolution_m = 2.0;
  r.geometry.width = 4;
  r.geometry.height = 3;
  for (int i = 0; i < 12; ++i) {
    r.values.push_back(i == 5 ? NAN : 100.0F + 0.5F * static_cast<float>(i));
  }
  return r;
}

void expect_same_raster(const rg::Raster& a, const rg::Raster& b) {
  EXPECT_EQ(a.geometry, b.geometry);
  ASSERT_EQ(a.values.size(), b.values.size());
  for (std::size_t i = 0; i < a.values.size(); ++i) {
    if (std::isnan(a.values[i])) {
      EXPECT_TRUE(std::isnan(b.values[i])) << i;
    } else {
      EXPECT_NEAR(a.values[i], b.values[i], 1e-4) << i;
    }
  }
}

}  // namespace

TEST(Raster, GeoTiffAndEsriAsciiRoundTripWithNodata) {
  const rg::Raster r = sample_raster();
  const std::string t = temp_path("r.tif");
  ASSERT_TRUE(rt::write_geotiff(t, r));
  auto back = rt::read_raster(t);
  ASSERT_TRUE(back) << back.error().message;
  expect_same_raster(r, *back);
  const std::string a = temp_path("r.asc");
  ASSERT_TRUE(rt::write_esri_ascii(a, r));
  auto back_a = rt::read_raster(a);
  ASSERT_TRUE(back_a) << back_a.error().message;
  expect_same_raster(r, *back_a);
}

TEST(Raster, EsriAsciiBadFilesGiveErrors) {
  const std::string p = temp_path("bad.asc");
  const std::string head = "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\nNODATA_value -9999\n";
  write_text(p, head + "1 2\n3\n");
  expect_error(rt::read_esri_ascii(p), ErrorCode::kParse, {p, "truncated"});
  write_text(p, head + "1 2\n3 4\n5\n");
  expect_error(rt::read_esri_ascii(p), ErrorCode::kParse, {p, "more than"});
  write_text(p, head + "1 nan\n3 4\n");
  expect_error(rt::read_esri_ascii(p), ErrorCode::kParse, {p});
  write_text(p, "ncols 2\nnrows 2\nxllcorner 0\ncellsize 1\n1 2\n3 4\n");
  expect_error(rt::read_esri_ascii(p), ErrorCode::kParse, {p, "incomplete header"});
  write_text(p, "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize -1\n1 2\n3 4\n");
  expect_error(rt::read_esri_ascii(p), ErrorCode::kParse, {p, "cellsize"});
  write_text(p, "ncols 100000\nnrows 100000\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2\n");
  expect_error(rt::read_esri_ascii(p, 1000000), ErrorCode::kLimitExceeded, {p, "limit"});
}

TEST(Raster, GeoTiffBadFilesGiveErrors) {
  const std::string p = temp_path("bad.tif");
  write_text(p, "II*\0garbage that is not a tiff");
  expect_error(rt::read_geotiff(p), ErrorCode::kParse, {p});
  const rg::Raster r = sample_raster();
  ASSERT_TRUE(rt::write_geotiff(p, r));
  expect_error(rt::read_geotiff(p, 5), ErrorCode::kLimitExceeded, {p, "limit"});
  expect_error(rt::read_geotiff(temp_path("none.tif")), ErrorCode::kIo, {"none.tif"});
}

TEST(Raster, KindsByExtension) {
  EXPECT_EQ(*rt::terrain_kind_of("a/b.LAS"), rt::TerrainKind::kPointCloud);
  EXPECT_EQ(*rt::terrain_kind_of("b.glb"), rt::TerrainKind::kMesh);
  EXPECT_EQ(*rt::terrain_kind_of("c.bt"), rt::TerrainKind::kOctree);
  EXPECT_EQ(*rt::terrain_kind_of("d.tiff"), rt::TerrainKind::kRaster);
  expect_error(rt::terrain_kind_of("e.doc"), ErrorCode::kUnsupported, {"e.doc", ".doc"});
}

// ---- OctoMap --------------------------------------------------------------------------------------
TEST(Octree, BadFilesGiveErrors) {
  const std::string p = temp_path("bad.bt");
  write_text(p, "garbage\n");
  expect_error(rt::read_octree_ground(p), ErrorCode::kParse, {p, "OctoMap"});
  rt::PointCloud c = sample_cloud();
  ASSERT_TRUE(rt::write_octree(p, c, 0.1));
  const std::string full = read_text(p);
  write_text(p, full.substr(0, full.size() / 2));
  expect_error(rt::read_octree_ground(p), ErrorCode::kParse, {p});
  expect_error(rt::read_octree_ground(temp_path("none.bt")), ErrorCode::kIo, {"none.bt"});
}

TEST(Raster, TruncatedGeoTiffGivesAnError) {
  rg::Raster r;
  r.geometry.width = 300;
  r.geometry.height = 300;
  ridgeline::Random rng(3);
  for (int i = 0; i < 300 * 300; ++i) {
    r.values.push_back(static_cast<float>(rng.uniform(0.0, 100.0)));  // incompressible
  }
  const std::string p = temp_path("trunc.tif");
  ASSERT_TRUE(rt::write_geotiff(p, r));
  const std::string full = read_text(p);
  write_text(p, full.substr(0, full.size() / 2));
  expect_error(rt::read_geotiff(p), ErrorCode::kParse, {p});
}

TEST(Progress, ReadersReportAndCanBeCancelled) {
  const std::string p = temp_path("big.xyz");
  std::string text;
  for (int i = 0; i < 20000; ++i) {
    text += std::to_string(i) + " 1 2\n";
  }
  write_text(p, text);
  rt::LoadOptions o;
  int calls = 0;
  double last = 0.0;
  o.progress = [&](const char*, double f) {
    ++calls;
    EXPECT_GE(f, last);
    last = f;
    return true;
  };
  ASSERT_TRUE(rt::read_xyz(p, o));
  EXPECT_GT(calls, 10);
  EXPECT_DOUBLE_EQ(last, 1.0);
  o.progress = [](const char*, double f) { return f < 0.5; };
  expect_error(rt::read_xyz(p, o), ErrorCode::kCancelled, {p, "cancelled"});
  const std::string las = temp_path("big.las");
  rt::PointCloud c;
  for (int i = 0; i < 200000; ++i) {
    c.points.emplace_back(0.01F * static_cast<float>(i % 1000), 0.01F * static_cast<float>(i / 1000), 1.0F);
  }
  ASSERT_TRUE(rt::write_las(las, c));
  expect_error(rt::read_las(las, o), ErrorCode::kCancelled, {"cancelled"});
}

TEST(Ply, ReadsBinaryDoubleCoordinates) {
  const std::string p = temp_path("double.ply");
  std::string s =
      "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty double x\nproperty double y\n"
      "property double z\nproperty uchar intensity\nend_header\n";
  const double pts[2][3] = {{512345.125, 4123456.5, 10.25}, {1.0, 2.0, 3.0}};
  for (const auto& q : pts) {
    s.append(reinterpret_cast<const char*>(q), sizeof(q));
    s.push_back('\x07');
  }
  write_text(p, s);
  auto c = rt::read_ply_cloud(p);
  ASSERT_TRUE(c) << c.error().message;
  ASSERT_EQ(c->size(), 2U);
  EXPECT_NEAR(c->position(0).x(), 512345.125, 1e-3);
  EXPECT_NEAR(c->position(0).y(), 4123456.5, 1e-3);
  EXPECT_NEAR(c->position(1).z(), 3.0, 1e-6);
}

TEST(Las, SkipsVariableLengthRecordsBeforeThePoints) {
  std::string text = make_las({});
  // Move the points 60 bytes further, as a VLR between header and points would.
  const std::string head = text.substr(0, 227);
  const std::string points = text.substr(227);
  text = head + std::string(60, 'V') + points;
  put<std::uint32_t>(text, 96, 227 + 60);
  put<std::uint32_t>(text, 100, 1);
  const std::string p = temp_path("vlr.las");
  write_text(p, text);
  auto c = rt::read_las(p);
  ASSERT_TRUE(c) << c.error().message;
  ASSERT_EQ(c->size(), 3U);
  EXPECT_NEAR(c->position(1).z(), 1003.0, 1e-6);
  put<std::uint32_t>(text, 96, 100);  // points "inside" the header
  write_text(p, text);
  expect_error(rt::read_las(p), ErrorCode::kParse, {"inside the header"});
}

// A `ridgeline grid` directory read back: the cost (lethal -1), the layers asked for, only the files
// its summary.json lists, and errors that name what is wrong.
TEST(GridDirectory, ReadsTheListedLayersAndNamesWhatIsWrong) {
  const std::string dir = temp_path("grid");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  rg::Raster cost;
  cost.geometry.width = 4;
  cost.geometry.height = 3;
  cost.geometry.resolution_m = 2.0;
  cost.values = {0.0F, 0.5F, -1.0F, NAN, 0.0F, 0.0F, 0.0F, 0.0F, 0.25F, 0.0F, 0.0F, 1.0F};
  ASSERT_TRUE(rt::write_esri_ascii(dir + "/cost.asc", cost));
  rg::Raster elevation = cost;
  elevation.values.assign(12, 100.0F);
  ASSERT_TRUE(rt::write_esri_ascii(dir + "/elevation.asc", elevation));
  ASSERT_TRUE(rt::write_esri_ascii(dir + "/slope.asc", elevation));

  auto all = rt::read_grid_directory(dir);
  ASSERT_TRUE(all) << all.error().message;
  EXPECT_EQ(all->cost.geometry.width, 4);
  EXPECT_TRUE(std::isinf(all->cost.cost[2]));  // -1: lethal
  EXPECT_TRUE(std::isnan(all->cost.cost[3]));  // nodata: unknown
  EXPECT_FLOAT_EQ(all->cost.cost[1], 0.5F);
  EXPECT_TRUE(all->layers.has("elevation") && all->layers.has("slope"));
  auto only = rt::read_grid_directory(dir, std::size_t{1} << 28, {"elevation"});
  ASSERT_TRUE(only);
  EXPECT_FALSE(only->layers.has("slope"));
  // summary.json lists its files: a stale slope.asc beside them is not read.
  write_text(dir + "/summary.json", R"({"files": ["cost.asc", "elevation.asc"]})");
  auto listed = rt::read_grid_directory(dir);
  ASSERT_TRUE(listed);
  EXPECT_TRUE(listed->layers.has("elevation"));
  EXPECT_FALSE(listed->layers.has("slope"));

  expect_error(rt::read_grid_directory(dir, 10), ErrorCode::kLimitExceeded, {"cost.asc"});
  rg::Raster wrong = elevation;
  wrong.geometry.resolution_m = 1.0;
  ASSERT_TRUE(rt::write_esri_ascii(dir + "/elevation.asc", wrong));
  expect_error(rt::read_grid_directory(dir), ErrorCode::kParse, {"elevation.asc", "geometry"});
  std::filesystem::remove(dir + "/cost.asc");
  expect_error(rt::read_grid_directory(dir), ErrorCode::kIo, {dir, "not a grid directory"});
}
