// The up axis of meshes (LoadOptions::up_axis): a terrain patch exported y-up (Blender's OBJ
// default) or x-up reads as the same z-up patch once the axis is named; under auto it warns.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "../common/TestFiles.hpp"
#include "ridgeline/terrain/TerrainIo.hpp"

namespace rt = ridgeline::terrain;
using ridgeline::test::temp_path;

namespace {

constexpr double kEast = 80.0;
constexpr double kNorth = 60.0;

double height(double east, double north) { return 2.0 + 1.5 * std::sin(east / 10.0) * std::cos(north / 12.0); }

// An OBJ of the patch, each vertex written as `to_file(east, north, up)` gives it.
template <class F>
std::string write_patch(const std::string& path, F to_file) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  const int nx = 41;
  const int ny = 31;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const double e = kEast * i / (nx - 1);
      const double n = kNorth * j / (ny - 1);
      const Eigen::Vector3d v = to_file(e, n, height(e, n));
      std::fprintf(f, "v %.6f %.6f %.6f\n", v.x(), v.y(), v.z());
    }
  }
  for (int j = 0; j + 1 < ny; ++j) {
    for (int i = 0; i + 1 < nx; ++i) {
      const int a = j * nx + i + 1;
      std::fprintf(f, "f %d %d %d\nf %d %d %d\n", a, a + 1, a + nx + 1, a, a + nx + 1, a + nx);
    }
  }
  std::fclose(f);
  return path;
}

// Blender's default OBJ export: -Z forward, Y up, so (east, north, up) is written (east, up, -north).
std::string y_up_patch(const std::string& path) {
  return write_patch(path, [](double e, double n, double h) { return Eigen::Vector3d(e, h, -n); });
}

void expect_patch(const ridgeline::TriangleMesh& mesh) {
  const rt::Bounds3 b = rt::bounds_of(mesh);
  EXPECT_NEAR(b.max_m.x() - b.min_m.x(), kEast, 1e-3);
  EXPECT_NEAR(b.max_m.y() - b.min_m.y(), kNorth, 1e-3);
  for (std::size_t i = 0; i < mesh.vertices.size(); i += 97) {
    const Eigen::Vector3d p = mesh.position(i);
    EXPECT_NEAR(p.z(), height(p.x(), p.y()), 1e-3) << "vertex " << i;
  }
}

}  // namespace

TEST(MeshUpAxis, YUpObjGridsRightWithUpY) {
  const std::string path = y_up_patch(temp_path("yup.obj"));
  rt::LoadOptions o;
  o.up_axis = rt::UpAxis::kY;
  auto mesh = rt::read_mesh(path, o);
  ASSERT_TRUE(mesh) << mesh.error().message;
  expect_patch(*mesh);
  EXPECT_TRUE(mesh->warnings.empty());
}

TEST(MeshUpAxis, AutoTakesAnObjAsZUpAndWarnsWhenItIsTallerThanWide) {
  const std::string path = y_up_patch(temp_path("yup.obj"));
  std::size_t seen = 0;
  rt::LoadOptions o;
  o.on_mesh = [&seen](const ridgeline::TriangleMesh& m) { seen += m.warnings.size(); };
  auto mesh = rt::read_mesh(path, o);
  ASSERT_TRUE(mesh) << mesh.error().message;
  const rt::Bounds3 b = rt::bounds_of(*mesh);
  EXPECT_NEAR(b.max_m.z() - b.min_m.z(), kNorth, 1e-3);  // the strip the issue saw
  ASSERT_EQ(mesh->warnings.size(), 1U);
  EXPECT_NE(mesh->warnings[0].find("--up y"), std::string::npos) << mesh->warnings[0];
  EXPECT_EQ(seen, 1U);
  // A z-up export of the same patch: no warning.
  const std::string z_up =
      write_patch(temp_path("zup.obj"), [](double e, double n, double h) { return Eigen::Vector3d(e, n, h); });
  auto plain = rt::read_mesh(z_up);
  ASSERT_TRUE(plain) << plain.error().message;
  expect_patch(*plain);
  EXPECT_TRUE(plain->warnings.empty());
}

TEST(MeshUpAxis, XUpAndExplicitZ) {
  // x up: (east, north, up) written (up, east, north), turned back by the rotation (y, z, x).
  const std::string path =
      write_patch(temp_path("xup.obj"), [](double e, double n, double h) { return Eigen::Vector3d(h, e, n); });
  rt::LoadOptions o;
  auto guessed = rt::read_mesh(path, o);
  ASSERT_TRUE(guessed);
  ASSERT_EQ(guessed->warnings.size(), 1U);
  EXPECT_NE(guessed->warnings[0].find("--up x"), std::string::npos) << guessed->warnings[0];
  o.up_axis = rt::UpAxis::kX;
  auto mesh = rt::read_mesh(path, o);
  ASSERT_TRUE(mesh) << mesh.error().message;
  expect_patch(*mesh);
  // An explicit --up z is the user's word: no warning even when the mesh is taller than wide.
  o.up_axis = rt::UpAxis::kZ;
  auto as_is = rt::read_mesh(path, o);
  ASSERT_TRUE(as_is);
  EXPECT_TRUE(as_is->warnings.empty());
}

TEST(MeshUpAxis, Names) {
  for (rt::UpAxis a : {rt::UpAxis::kAuto, rt::UpAxis::kX, rt::UpAxis::kY, rt::UpAxis::kZ}) {
    auto back = rt::up_axis_from_string(rt::to_string(a));
    ASSERT_TRUE(back);
    EXPECT_EQ(*back, a);
  }
  EXPECT_FALSE(rt::up_axis_from_string("up"));
}
