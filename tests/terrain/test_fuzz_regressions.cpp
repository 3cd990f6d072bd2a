// Inputs that libFuzzer found to crash, leak in or hang a loader (tests/fuzz/regressions/<harness>/),
// replayed through the loader as a GoogleTest, so that every build (not only the clang fuzzing
// build) checks them, plus the properties of the fixes: a clear Error naming the file and where.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "../common/TestFiles.hpp"
#include "ridgeline/terrain/TerrainIo.hpp"

namespace fs = std::filesystem;
namespace rt = ridgeline::terrain;
using ridgeline::ErrorCode;
using ridgeline::test::expect_error;
using ridgeline::test::temp_path;
using ridgeline::test::write_text;

namespace {

// One regression input of a harness, copied to a temporary file named with the suffix the harness
// would give it.
struct RegressionInput {
  std::string path;
  unsigned char selector{0};  // the first byte, for harnesses where it picks the reader
};

// `suffix_of` maps the input's first byte to a file suffix; when `skip_first_byte` the file gets
// the bytes after it (as the harness does).
template <class SuffixOf>
std::vector<RegressionInput> regression_inputs(const std::string& harness, SuffixOf suffix_of, bool skip_first_byte) {
  std::vector<RegressionInput> inputs;
  const fs::path dir = fs::path(RIDGELINE_SOURCE_DIR) / "tests" / "fuzz" / "regressions" / harness;
  if (!fs::is_directory(dir)) {
    return inputs;
  }
  for (const auto& entry : fs::directory_iterator(dir)) {
    std::string bytes = ridgeline::test::read_text(entry.path().string());
    const unsigned char selector = bytes.empty() ? 0 : static_cast<unsigned char>(bytes[0]);
    if (skip_first_byte && !bytes.empty()) {
      bytes.erase(0, 1);
    }
    const std::string path = temp_path(entry.path().filename().string() + suffix_of(selector));
    write_text(path, bytes);
    inputs.push_back({path, selector});
  }
  return inputs;
}

rt::LoadOptions small() {
  rt::LoadOptions o;
  o.max_points = 1U << 18;
  return o;
}

}  // namespace

TEST(FuzzRegressions, PcdInputsFailCleanly) {
  const auto inputs = regression_inputs(
      "fuzz_pcd", [](unsigned char) { return std::string(".pcd"); }, false);
  EXPECT_FALSE(inputs.empty());
  for (const auto& in : inputs) {
    const auto cloud = rt::read_pcd(in.path, small());
    ASSERT_FALSE(cloud) << in.path;
    EXPECT_NE(cloud.error().message.find(in.path), std::string::npos) << cloud.error().message;
  }
}

// assimp hung, aborted (its own asserts), dereferenced null or allocated 16-96 GiB on these. Some
// are refused before assimp sees them; the rest crash or exhaust the import's child process.
// Either way each one is an Error that names the file, and this process carries on.
TEST(FuzzRegressions, MeshInputsFailCleanly) {
  static const char* const kExtensions[] = {".obj", ".stl", ".gltf", ".glb", ".off", ".dae", ".ply", ".mesh"};
  const auto inputs = regression_inputs(
      "fuzz_mesh", [](unsigned char c) { return std::string(kExtensions[c % 8]); }, true);
  EXPECT_GE(inputs.size(), 9U);  // the nine files in tests/fuzz/regressions/fuzz_mesh/
  for (const auto& in : inputs) {
    rt::LoadOptions o = small();
    o.import_timeout_s = 20.0;
    const auto mesh = rt::read_mesh(in.path, o);
    if (in.path.find("assimp_stl_leak") != std::string::npos) {
      continue;  // valid enough to load; it leaked inside assimp
    }
    ASSERT_FALSE(mesh) << in.path;
    EXPECT_NE(mesh.error().message.find(in.path), std::string::npos) << mesh.error().message;
  }
}

// A PLY body under another name is checked like a .ply (assimp took it by its magic and looped).
TEST(FuzzRegressions, PlyContentIsCheckedWhateverTheName) {
  const std::string p = temp_path("ply_body.gltf");
  write_text(p, "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float z3\n");
  expect_error(rt::read_mesh(p), ErrorCode::kParse, {p, "end_header"});
}

// What assimp does on a crash-inducing Collada file (a float_array whose count says 0) is
// contained: the child process dies, the caller gets an Error naming the file and assimp.
TEST(FuzzRegressions, AnAssimpCrashIsAnErrorNotACrash) {
  const auto inputs = regression_inputs(
      "fuzz_mesh", [](unsigned char) { return std::string(".dae"); }, true);
  bool seen = false;
  for (const auto& in : inputs) {
    if (in.path.find("assimp_collada_float_array_count_zero_segv") != std::string::npos) {
      seen = true;
      expect_error(rt::read_mesh(in.path), ErrorCode::kParse, {in.path, "assimp"});
    }
  }
  EXPECT_TRUE(seen);
}

TEST(FuzzRegressions, PlyInputsFailCleanly) {
  const auto inputs = regression_inputs(
      "fuzz_ply", [](unsigned char) { return std::string(".ply"); }, true);
  EXPECT_FALSE(inputs.empty());
  for (const auto& in : inputs) {
    const bool as_mesh = (in.selector & 1) != 0;
    if (as_mesh) {
      const auto mesh = rt::read_mesh(in.path, small());
      ASSERT_FALSE(mesh) << in.path;
      EXPECT_NE(mesh.error().message.find(in.path), std::string::npos) << mesh.error().message;
    } else {
      EXPECT_FALSE(rt::read_ply_cloud(in.path, small())) << in.path;
    }
  }
}

// The PLY header check names the line and what it expected.
TEST(FuzzRegressions, PlyHeaderIsCheckedLineByLine) {
  const std::string p = temp_path("bad.ply");
  write_text(p, "ply\nformat ascii 1.0\nelement vertex 1\nproperty 1 0\nend_header\n1 2 3\n");
  expect_error(rt::read_mesh(p), ErrorCode::kParse, {p, "line 4", "property TYPE NAME"});
  expect_error(rt::read_ply_cloud(p), ErrorCode::kParse, {p, "line 4", "property TYPE NAME"});
  write_text(p, "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\ne\x01\tz\nend_header\n1\n");
  expect_error(rt::read_mesh(p), ErrorCode::kParse, {p, "line 5", "expected comment, element, property"});
  write_text(p, "ply\nformat ascii 2.0\nend_header\n");
  expect_error(rt::read_ply_cloud(p), ErrorCode::kParse, {p, "line 2", "format"});
}

// fuzz_pcd: PCL read out of bounds on a header without VERSION; every header line is now checked
// before PCL sees the file, and errors name the line and what was expected.
TEST(FuzzRegressions, PcdHeaderIsCheckedLineByLine) {
  const std::string p = temp_path("bad.pcd");
  write_text(p, "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n");
  expect_error(rt::read_pcd(p), ErrorCode::kParse, {p, "line 1", "expected VERSION"});
  write_text(p,
             "VERSION 0.7\nFIELDS x y z\nSIZE 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\n"
             "DATA ascii\n1 2 3\n");
  expect_error(rt::read_pcd(p), ErrorCode::kParse, {p, "line 3", "SIZE needs 3"});
  write_text(p,
             "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 3\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\n"
             "DATA ascii\n1 2 3\n");
  expect_error(rt::read_pcd(p), ErrorCode::kParse, {p, "line 3", "1, 2, 4 or 8"});
  write_text(p,
             "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 99999999\nHEIGHT 1\n"
             "POINTS 99999999\nDATA ascii\n1 2 3\n");
  const auto over = rt::read_pcd(p, small());
  expect_error(over, ErrorCode::kLimitExceeded, {p, "line 9", "99999999", "262144"});
  EXPECT_EQ(over.error().limit, "max_points");
  write_text(p,
             "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\n"
             "DATA binary\n123456789012");
  expect_error(rt::read_pcd(p), ErrorCode::kParse, {p, "truncated", "24 bytes from byte"});
}

// PCL allocates a PLY's vertex element before reading it: the count is checked against the limit.
TEST(FuzzRegressions, PlyVertexCountIsCheckedAgainstTheLimit) {
  const std::string p = temp_path("huge.ply");
  write_text(p,
             "ply\nformat ascii 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\n"
             "property float z\nend_header\n0 0 0\n");
  const auto cloud = rt::read_ply_cloud(p, small());
  expect_error(cloud, ErrorCode::kLimitExceeded, {p, "line 3", "4000000000", "262144"});
  EXPECT_EQ(cloud.error().limit, "max_points");
}

// The text size limit of XYZ (read whole into memory) comes before reading.
TEST(FuzzRegressions, XyzFileSizeLimit) {
  const std::string p = temp_path("big.xyz");
  write_text(p, std::string(4096, '#') + "\n1 2 3\n");
  rt::LoadOptions o;
  o.max_file_bytes = 1000;
  const auto cloud = rt::read_xyz(p, o);
  expect_error(cloud, ErrorCode::kLimitExceeded, {p, "4103 bytes", "1000"});
  EXPECT_EQ(cloud.error().limit, "max_file_bytes");
}

// assimp allocated what a GLB header claimed: the header is checked against the file first.
TEST(FuzzRegressions, GlbHeaderIsCheckedAgainstTheFile) {
  const std::string p = temp_path("bad.glb");
  const char bytes[] = "glTF\x02\x00\x00\x00\xff\xff\xff\x0f\x04\x00\x00\x00JSON{}  ";
  std::string glb(bytes, sizeof bytes - 1);  // 24 bytes
  ASSERT_EQ(glb.size(), 24U);
  write_text(p, glb);
  expect_error(rt::read_mesh(p), ErrorCode::kParse, {p, "byte 8", "268435455", "24"});
  glb.replace(8, 4, std::string("\x18\x00\x00\x00", 4));  // the right total, a JSON chunk too long
  glb.replace(12, 4, std::string("\x00\x01\x00\x00", 4));
  write_text(p, glb);
  expect_error(rt::read_mesh(p), ErrorCode::kParse, {p, "byte 12", "JSON chunk"});
}

// GDAL allocated a strip of 24944 pixel-interleaved bands for a 300-byte file: blocks and bands
// count against the cell limit.
TEST(FuzzRegressions, GeoTiffInputsFailCleanly) {
  const auto inputs = regression_inputs(
      "fuzz_geotiff", [](unsigned char) { return std::string(".tif"); }, false);
  EXPECT_FALSE(inputs.empty());
  for (const auto& in : inputs) {
    const auto raster = rt::read_geotiff(in.path, std::size_t{1} << 20);
    ASSERT_FALSE(raster) << in.path;
    EXPECT_NE(raster.error().message.find(in.path), std::string::npos) << raster.error().message;
  }
}
