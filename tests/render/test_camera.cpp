// The replay cameras as pure geometry (render/Camera.hpp), without an OpenGL context: every camera
// is checked by projecting known points and reading where they land.
#include <gtest/gtest.h>

#include <cmath>

#include "ridgeline/grid/Units.hpp"
#include "ridgeline/render/Camera.hpp"

namespace rr = ridgeline::render;
namespace run = ridgeline::run;
using Eigen::Vector3d;
using ridgeline::ErrorCode;

namespace {

// A 200 m x 100 m grid centred at map (1000, 2000), ground tilted up along +x (z = 0.1 (x - 1000)),
// and a vehicle driving east along y = 2000 at 1 m/s.
rr::CameraScene tilted_scene() {
  rr::CameraScene s;
  s.width_px = 1280;
  s.height_px = 720;
  s.legend_width_px = 120.0;
  s.extent_m = {200.0, 100.0};
  s.offset_m = {1000.0, 2000.0};
  s.z_min_m = -10.0;
  s.z_max_m = 10.0;
  s.vehicle_length_m = 2.0;
  s.vehicle_height_m = 1.0;
  s.dt_s = 0.1;
  for (int i = 0; i < 100; ++i) {
    run::TrajectorySample t;
    t.t_s = 0.1 * i;
    t.x_m = 950.0 + 0.1 * i;
    t.y_m = 2000.0;
    t.heading_rad = 0.0;
    s.trajectory.push_back(t);
  }
  s.ground_z = [](double x_m, double) { return 0.1 * (x_m - 1000.0); };
  return s;
}

// Pixel (from the top-left corner) and NDC depth of a scene-frame point.
Vector3d project(const Eigen::Matrix4d& vp, const Vector3d& p, const rr::CameraScene& s) {
  const Eigen::Vector4d clip = vp * Eigen::Vector4d(p.x(), p.y(), p.z(), 1.0);
  const Vector3d ndc = clip.head<3>() / clip.w();
  return {(ndc.x() + 1.0) / 2.0 * s.width_px, (1.0 - ndc.y()) / 2.0 * s.height_px, ndc.z()};
}

bool in_view(const Vector3d& px, const rr::CameraScene& s) {
  return px.x() >= 0 && px.x() <= s.width_px && px.y() >= 0 && px.y() <= s.height_px && px.z() > -1.0 && px.z() < 1.0;
}

}  // namespace

TEST(Camera, TopViewFillsTheAreaLeftOfTheLegendNorthUp) {
  const rr::CameraScene s = tilted_scene();
  const auto vp = rr::camera_view_projection(s, 0, {});
  ASSERT_TRUE(vp) << vp.error().message;
  const double ppm = rr::top_pixels_per_metre(s);
  // The grid is 200 x 100 m in (1280 - 120 - 28) x (720 - 28) px: width limits the scale.
  EXPECT_NEAR(ppm, (1280.0 - 120.0 - 28.0) / 200.0, 1e-12);
  const Vector3d sw = project(*vp, {-100.0, -50.0, 0.0}, s);
  const Vector3d ne = project(*vp, {100.0, 50.0, 0.0}, s);
  EXPECT_NEAR(ne.x() - sw.x(), 200.0 * ppm, 1e-6);
  EXPECT_NEAR(sw.y() - ne.y(), 100.0 * ppm, 1e-6) << "north (+y) is up";
  EXPECT_NEAR(sw.x(), 14.0, 1e-6);
  EXPECT_LE(ne.x(), s.width_px - s.legend_width_px);
  EXPECT_NEAR(0.5 * (sw.y() + ne.y()), 360.0, 1e-6);
  // Everything between the lowest ground and above a vehicle on the highest is inside the depth range.
  EXPECT_TRUE(in_view(project(*vp, {0.0, 0.0, s.z_min_m}, s), s));
  EXPECT_TRUE(in_view(project(*vp, {0.0, 0.0, s.z_max_m + 2.0 * s.vehicle_height_m}, s), s));
}

TEST(Camera, OrbitCirclesTheCentreWithTheTerrainInsideNearAndFar) {
  const rr::CameraScene s = tilted_scene();
  rr::CameraParams cam;
  cam.mode = rr::CameraMode::kOrbit;
  cam.orbit_revolutions = 0.5;
  for (std::size_t step : {std::size_t{0}, std::size_t{33}, std::size_t{99}}) {
    const auto vp = rr::camera_view_projection(s, step, cam);
    ASSERT_TRUE(vp) << vp.error().message;
    // It looks at the terrain's centre (halfway between the lowest and highest ground) ...
    const Vector3d centre = project(*vp, {0.0, 0.0, 0.0}, s);
    EXPECT_NEAR(centre.x(), 640.0, 1e-6) << "step " << step;
    EXPECT_NEAR(centre.y(), 360.0, 1e-6) << "step " << step;
    // ... from close enough to fill the image (corners may leave it sideways) with no corner of the
    // terrain box cut by the near or far plane.
    for (int corner = 0; corner < 8; ++corner) {
      const Vector3d p((corner & 1) ? 100.0 : -100.0, (corner & 2) ? 50.0 : -50.0, (corner & 4) ? 10.0 : -10.0);
      const double depth = project(*vp, p, s).z();
      EXPECT_GT(depth, -1.0) << "step " << step << " corner " << corner;
      EXPECT_LT(depth, 1.0) << "step " << step << " corner " << corner;
    }
  }
  // Half a turn over the replay: the first and last views look at the terrain from opposite sides,
  // so the +x edge that is on one side of the image at the start is on the other side at the end.
  const auto first = rr::camera_view_projection(s, 0, cam);
  const auto last = rr::camera_view_projection(s, 99, cam);
  const double east_first = project(*first, {100.0, 0.0, 0.0}, s).x() - project(*first, {-100.0, 0.0, 0.0}, s).x();
  const double east_last = project(*last, {100.0, 0.0, 0.0}, s).x() - project(*last, {-100.0, 0.0, 0.0}, s).x();
  EXPECT_LT(east_first * east_last, 0.0) << east_first << " " << east_last;
}

TEST(Camera, ChaseLooksPastTheVehicleFromBehindAndAboveTheGround) {
  const rr::CameraScene s = tilted_scene();
  rr::CameraParams cam;
  cam.mode = rr::CameraMode::kChase;
  const std::size_t step = 50;
  const auto vp = rr::camera_view_projection(s, step, cam);
  ASSERT_TRUE(vp) << vp.error().message;
  const run::TrajectorySample& v = s.trajectory[step];
  const Vector3d vehicle(v.x_m - s.offset_m.x(), v.y_m - s.offset_m.y(), s.ground_z(v.x_m, v.y_m));
  const Vector3d px = project(*vp, vehicle, s);
  ASSERT_TRUE(in_view(px, s));
  EXPECT_NEAR(px.x(), 640.0, 1.0) << "driving straight east: the vehicle is centred left to right";
  EXPECT_GT(px.y(), 360.0) << "the camera looks past the vehicle, which sits in the lower half";
  // The road ahead is in view.
  const Vector3d ahead(vehicle.x() + 20.0, vehicle.y(), s.ground_z(v.x_m + 20.0, v.y_m));
  EXPECT_TRUE(in_view(project(*vp, ahead, s), s));
  // On ground rising behind the vehicle the eye stays a quarter of the distance above it: a point
  // on the ground under the eye is below the image centre line, not above the camera.
  rr::CameraScene steep = s;
  steep.ground_z = [](double x_m, double) { return -1.0 * (x_m - 1000.0); };  // falling ahead
  const auto vp_steep = rr::camera_view_projection(steep, step, cam);
  ASSERT_TRUE(vp_steep);
  const double eye_x = v.x_m - 9.0;
  const Vector3d ground_below_eye_ahead(eye_x + 1.0 - s.offset_m.x(), 0.0, steep.ground_z(eye_x + 1.0, 0.0));
  EXPECT_GT(project(*vp_steep, ground_below_eye_ahead, steep).y(), 360.0);
}

TEST(Camera, FixedNeedsAPoseAndUsesTheScenesOwn) {
  rr::CameraScene s = tilted_scene();
  rr::CameraParams cam;
  cam.mode = rr::CameraMode::kFixed;
  auto vp = rr::camera_view_projection(s, 0, cam);
  ASSERT_FALSE(vp);
  EXPECT_EQ(vp.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(vp.error().message.find("needs a pose"), std::string::npos);
  run::CameraPose pose;
  pose.eye_m = {1000.0, 1900.0, 50.0};  // map frame
  pose.target_m = {1000.0, 2000.0, 0.0};
  s.scene_camera = pose;
  vp = rr::camera_view_projection(s, 0, cam);
  ASSERT_TRUE(vp) << vp.error().message;
  // The target (map frame) lands in the image centre.
  const Vector3d centre = project(*vp, {0.0, 0.0, 0.0}, s);
  EXPECT_NEAR(centre.x(), 640.0, 1e-6);
  EXPECT_NEAR(centre.y(), 360.0, 1e-6);
  pose.target_m = pose.eye_m;
  cam.fixed = pose;
  vp = rr::camera_view_projection(s, 0, cam);
  ASSERT_FALSE(vp);
  EXPECT_NE(vp.error().message.find("coincide"), std::string::npos);
}

TEST(Units, DegreesAndRadians) {
  EXPECT_DOUBLE_EQ(ridgeline::deg_to_rad(180.0), ridgeline::kPi);
  EXPECT_DOUBLE_EQ(ridgeline::rad_to_deg(ridgeline::kPi / 2), 90.0);
}
