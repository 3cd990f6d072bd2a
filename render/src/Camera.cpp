#include "ridgeline/render/Camera.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "ridgeline/grid/Units.hpp"

namespace ridgeline::render {

const char* to_string(CameraMode mode) {
  switch (mode) {
    case CameraMode::kTop:
      return "top";
    case CameraMode::kOrbit:
      return "orbit";
    case CameraMode::kChase:
      return "chase";
    case CameraMode::kFixed:
      return "fixed";
  }
  return "?";
}

const EnumNames<CameraMode>& camera_mode_names() {
  static const auto table = enum_names({CameraMode::kTop, CameraMode::kOrbit, CameraMode::kChase, CameraMode::kFixed});
  return table;
}

Expected<CameraMode> camera_mode_from_string(const std::string& name) {
  return parse_enum(camera_mode_names(), name, "camera");
}

using Vec3 = Eigen::Vector3d;

Eigen::Matrix4d look_at(const Vec3& eye, const Vec3& target, const Vec3& up_hint) {
  const Vec3 f = (target - eye).normalized();
  Vec3 s = f.cross(up_hint);
  if (s.norm() < 1e-9) {
    s = f.cross(Vec3(0.0, 1.0, 0.0));
  }
  s.normalize();
  const Vec3 u = s.cross(f);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m;
}

Eigen::Matrix4d perspective(double fovy_rad, double aspect, double near_m, double far_m) {
  const double t = 1.0 / std::tan(0.5 * fovy_rad);
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 0) = t / aspect;
  m(1, 1) = t;
  m(2, 2) = (far_m + near_m) / (near_m - far_m);
  m(2, 3) = 2.0 * far_m * near_m / (near_m - far_m);
  m(3, 2) = -1.0;
  return m;
}

Eigen::Matrix4d ortho(double left, double right, double bottom, double top, double near_m, double far_m) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m(0, 0) = 2.0 / (right - left);
  m(1, 1) = 2.0 / (top - bottom);
  m(2, 2) = -2.0 / (far_m - near_m);
  m(0, 3) = -(right + left) / (right - left);
  m(1, 3) = -(top + bottom) / (top - bottom);
  m(2, 3) = -(far_m + near_m) / (far_m - near_m);
  return m;
}

double top_pixels_per_metre(const CameraScene& scene) {
  const double margin = 14.0 * scene.ui_scale;
  const double avail_w = scene.width_px - scene.legend_width_px - 2.0 * margin;
  const double avail_h = scene.height_px - 2.0 * margin;
  return std::min(avail_w / scene.extent_m.x(), avail_h / scene.extent_m.y());
}

namespace {

// Near and far planes that keep the whole terrain box (and a vehicle above its top) in view.
void near_far(const CameraScene& scene, const Vec3& eye, double& near_m, double& far_m) {
  const double z_lo = scene.z_min_m;
  const double z_hi = scene.z_max_m + 2.0 * scene.vehicle_height_m + 1.0;
  far_m = 1.0;
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3 p((corner & 1) ? scene.extent_m.x() / 2 : -scene.extent_m.x() / 2,
                 (corner & 2) ? scene.extent_m.y() / 2 : -scene.extent_m.y() / 2, (corner & 4) ? z_hi : z_lo);
    far_m = std::max(far_m, (p - eye).norm() * 1.05);
  }
  near_m = std::max(far_m / 4000.0, 0.02);
}

double ground(const CameraScene& scene, double x_m, double y_m) {
  return scene.ground_z ? scene.ground_z(x_m, y_m) : 0.0;
}

Eigen::Matrix4d top(const CameraScene& scene) {
  const double w = scene.width_px;
  const double h = scene.height_px;
  const double z_lo = scene.z_min_m;
  const double z_hi = scene.z_max_m + 2.0 * scene.vehicle_height_m + 1.0;
  const double ppm = top_pixels_per_metre(scene);
  const double cx = 14.0 * scene.ui_scale + 0.5 * (w - scene.legend_width_px - 28.0 * scene.ui_scale);
  const double cy = 0.5 * h;
  const Eigen::Matrix4d view = look_at(Vec3(0, 0, z_hi + 10.0), Vec3(0, 0, z_lo), Vec3(0, 1, 0));
  return ortho(-cx / ppm, (w - cx) / ppm, -cy / ppm, (h - cy) / ppm, 1.0, z_hi - z_lo + 20.0) * view;
}

Eigen::Matrix4d orbit(const CameraScene& scene, std::size_t step, const CameraParams& cam) {
  const double fov = deg_to_rad(cam.fov_deg);
  const Vec3 target(0.0, 0.0, 0.5 * (scene.z_min_m + scene.z_max_m));
  const double radius = 0.5 * Vec3(scene.extent_m.x(), scene.extent_m.y(), scene.z_max_m - scene.z_min_m).norm();
  const double distance = radius / std::sin(0.5 * fov) * 0.72;
  const double n = std::max<double>(static_cast<double>(scene.trajectory.size()) - 1.0, 1.0);
  const double azimuth = -0.5 * kPi - 0.25 * kPi + 2.0 * kPi * cam.orbit_revolutions * step / n;
  const double el = deg_to_rad(cam.orbit_elevation_deg);
  const Vec3 eye =
      target + distance * Vec3(std::cos(el) * std::cos(azimuth), std::cos(el) * std::sin(azimuth), std::sin(el));
  double near_m = 0.0;
  double far_m = 0.0;
  near_far(scene, eye, near_m, far_m);
  return perspective(fov, static_cast<double>(scene.width_px) / scene.height_px, near_m, far_m) *
         look_at(eye, target, Vec3(0, 0, 1));
}

Eigen::Matrix4d chase(const CameraScene& scene, std::size_t step, const CameraParams& cam) {
  if (scene.trajectory.empty()) {
    return top(scene);
  }
  step = std::min(step, scene.trajectory.size() - 1);
  const run::TrajectorySample& s = scene.trajectory[step];
  Eigen::Vector2d dir(0.0, 0.0);
  const std::size_t window = static_cast<std::size_t>(std::max(1.0, std::round(1.5 / std::max(scene.dt_s, 1e-3))));
  for (std::size_t k = step >= window ? step - window : 0; k <= step; ++k) {
    dir += Eigen::Vector2d(std::cos(scene.trajectory[k].heading_rad), std::sin(scene.trajectory[k].heading_rad));
  }
  if (dir.norm() < 1e-9) {
    dir = Eigen::Vector2d(std::cos(s.heading_rad), std::sin(s.heading_rad));
  }
  dir.normalize();
  const double distance =
      cam.chase_distance_m > 0.0 ? cam.chase_distance_m : std::max(4.5 * scene.vehicle_length_m, 5.0);
  const Eigen::Vector2d eye_xy = Eigen::Vector2d(s.x_m, s.y_m) - distance * dir;
  double eye_z = ground(scene, s.x_m, s.y_m) + 0.45 * distance;
  eye_z = std::max(eye_z, ground(scene, eye_xy.x(), eye_xy.y()) + 0.25 * distance);
  const Vec3 eye(eye_xy.x() - scene.offset_m.x(), eye_xy.y() - scene.offset_m.y(), eye_z);
  const Eigen::Vector2d ahead = Eigen::Vector2d(s.x_m, s.y_m) + 1.5 * scene.vehicle_length_m * dir;
  const Vec3 target(ahead.x() - scene.offset_m.x(), ahead.y() - scene.offset_m.y(),
                    ground(scene, ahead.x(), ahead.y()) + 0.5 * scene.vehicle_height_m);
  double near_m = 0.0;
  double far_m = 0.0;
  near_far(scene, eye, near_m, far_m);
  near_m = std::min(near_m, 0.05 * distance);
  return perspective(deg_to_rad(cam.fov_deg), static_cast<double>(scene.width_px) / scene.height_px, near_m, far_m) *
         look_at(eye, target, Vec3(0, 0, 1));
}

}  // namespace

Expected<Eigen::Matrix4d> camera_view_projection(const CameraScene& scene, std::size_t step, const CameraParams& cam) {
  switch (cam.mode) {
    case CameraMode::kTop:
      return top(scene);
    case CameraMode::kOrbit:
      return orbit(scene, step, cam);
    case CameraMode::kChase:
      return chase(scene, step, cam);
    case CameraMode::kFixed: {
      const std::optional<run::CameraPose> pose = cam.fixed ? cam.fixed : scene.scene_camera;
      if (!pose) {
        return Error{ErrorCode::kInvalidArgument,
                     "the fixed camera needs a pose: none given and the run's scene has no camera: {eye, target}"};
      }
      const Vec3 off(scene.offset_m.x(), scene.offset_m.y(), 0.0);
      const Vec3 eye = pose->eye_m - off;
      const Vec3 target = pose->target_m - off;
      if ((target - eye).norm() < 1e-9) {
        return Error{ErrorCode::kInvalidArgument, "the fixed camera's eye and target coincide"};
      }
      double near_m = 0.0;
      double far_m = 0.0;
      near_far(scene, eye, near_m, far_m);
      return Eigen::Matrix4d(
          perspective(deg_to_rad(pose->fov_deg), static_cast<double>(scene.width_px) / scene.height_px, near_m, far_m) *
          look_at(eye, target, Vec3(0, 0, 1)));
    }
  }
  return Error{ErrorCode::kInvalidArgument, "unknown camera mode"};
}

}  // namespace ridgeline::render
