#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ridgeline/grid/EnumNames.hpp"
#include "ridgeline/grid/Expected.hpp"
#include "ridgeline/run/RunRecord.hpp"

namespace ridgeline::render {

enum class CameraMode {
  kTop,    //!< orthographic, straight down, north up (the paper's figure style)
  kOrbit,  //!< perspective, circling the terrain's centre during the replay
  kChase,  //!< perspective, behind and above the vehicle
  kFixed,  //!< perspective from a given pose (CameraParams::fixed or the run's scene camera)
};
const char* to_string(CameraMode mode);
//! Every camera mode, in declaration order.
inline constexpr CameraMode kCameraModes[] = {CameraMode::kTop, CameraMode::kOrbit, CameraMode::kChase,
                                              CameraMode::kFixed};
const EnumNames<CameraMode>& camera_mode_names();
//! The mode whose to_string() is `name`; kInvalidArgument listing the modes otherwise.
Expected<CameraMode> camera_mode_from_string(const std::string& name);

struct CameraParams {
  CameraMode mode{CameraMode::kTop};
  //! The pose for kFixed; when empty, the run's fixed camera (scene file) is used.
  std::optional<run::CameraPose> fixed;
  double orbit_elevation_deg{35.0};
  //! Turns of the orbit over the whole replay.
  double orbit_revolutions{0.25};
  //! Chase distance behind the vehicle; 0 picks 4.5 vehicle lengths (at least 5 m) [m].
  double chase_distance_m{0.0};
  double fov_deg{50.0};
};

/**
 * What the cameras know of a drawn replay: pure geometry, no OpenGL, so that every camera can be
 * tested on its own. The scene frame is the map frame shifted by `offset_m` (the grid's centre at
 * the origin, so floats stay precise); z is as drawn (ground height times the z scale).
 */
struct CameraScene {
  int width_px{1280};
  int height_px{720};
  //! Width of the legend at the image's right edge, left out of the top view's area [px].
  double legend_width_px{0.0};
  //! Overlay scale (1 at 720 px image height) [dimensionless].
  double ui_scale{1.0};
  Eigen::Vector2d extent_m{0.0, 0.0};  //!< the grid's extent, centred on the scene origin
  Eigen::Vector2d offset_m{0.0, 0.0};  //!< map frame minus this = scene frame
  double z_min_m{0.0};                 //!< lowest drawn ground
  double z_max_m{0.0};                 //!< highest drawn ground
  double vehicle_length_m{1.0};
  double vehicle_height_m{0.5};  //!< as drawn
  double dt_s{0.1};              //!< the trajectory's time step (the chase camera's smoothing window)
  std::vector<run::TrajectorySample> trajectory;
  //! The run's own fixed camera (scene file), for kFixed without CameraParams::fixed.
  std::optional<run::CameraPose> scene_camera;
  //! The drawn ground height at a map-frame position [m].
  std::function<double(double x_m, double y_m)> ground_z;
};

//! The top view's scale: the grid fills the image left of the legend, with a margin [px/m].
double top_pixels_per_metre(const CameraScene& scene);

/**
 * The camera of trajectory step `step` (clamped to the trajectory): maps scene-frame points to
 * OpenGL clip coordinates. kTop is orthographic over the whole grid (north up), kOrbit circles the
 * grid's centre with every corner of the terrain in view, kChase follows the heading averaged over
 * the last 1.5 s from behind and above, never below the ground, kFixed looks from a pose in the
 * map frame. Fails with kInvalidArgument for kFixed without a pose or with eye == target.
 */
Expected<Eigen::Matrix4d> camera_view_projection(const CameraScene& scene, std::size_t step,
                                                 const CameraParams& camera);

//! OpenGL's gluLookAt: the view matrix of an eye looking at a target (up_hint need not be exact).
Eigen::Matrix4d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up_hint);
//! OpenGL's gluPerspective with a vertical field of view [rad].
Eigen::Matrix4d perspective(double fovy_rad, double aspect, double near_m, double far_m);
//! OpenGL's glOrtho.
Eigen::Matrix4d ortho(double left, double right, double bottom, double top, double near_m, double far_m);

}  // namespace ridgeline::render
