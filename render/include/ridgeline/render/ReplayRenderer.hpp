#pragma once

#include <memory>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "ridgeline/grid/Expected.hpp"
#include "ridgeline/grid/TriangleMesh.hpp"
#include "ridgeline/raster/Image.hpp"
#include "ridgeline/render/Camera.hpp"
#include "ridgeline/render/ColorMap.hpp"
#include "ridgeline/run/RunRecord.hpp"

namespace ridgeline::render {

//! What colours the terrain.
enum class ColorLayer {
  kElevation,  //!< ground elevation [m]
  kSlope,      //!< ground slope from the elevation [deg]
  kCost,       //!< traversal cost in [0, 1]
  kClass,      //!< traversable / lethal / unknown
};
const char* to_string(ColorLayer layer);
const EnumNames<ColorLayer>& color_layer_names();
Expected<ColorLayer> color_layer_from_string(const std::string& word);

struct RenderParams {
  int width_px{1280};
  int height_px{720};
  //! Multisample anti-aliasing samples: 1 (off), 2 or 4 (llvmpipe's maximum).
  int msaa_samples{4};
  //! Anti-alias by smoothing edges in the read-back frame, in the manner of FXAA, instead of
  //! multisampling (msaa_samples is then ignored): the solids (vehicle, obstacles, skirt) and, in
  //! perspective, the terrain's outline; about as smooth as 4x MSAA and much cheaper on llvmpipe.
  //! Lines and markers are anti-aliased by their shaders either way and left alone.
  bool fxaa{false};
  //! A run without elevation shows kClass for kElevation and kSlope.
  ColorLayer layer{ColorLayer::kElevation};
  ColorMap colormap{ColorMap::kViridis};
  //! Vertical exaggeration of the terrain (1 = true scale).
  double z_scale{1.0};
  //! Decimate the terrain mesh so it has at most about one triangle per `pixels_per_triangle`
  //! pixels of the image; the colour layer and hillshade keep full resolution in a texture.
  bool level_of_detail{true};
  double pixels_per_triangle{8.0};
  //! The vehicle's shape, a mesh of any size (its footprint is scaled to the vehicle's): e.g. from
  //! terrain::read_mesh, or pipeline::load_vehicle_model (which finds data/models/rover.obj); null
  //! draws a plain box.
  std::shared_ptr<const TriangleMesh> vehicle_model;
  //! Length of the moving obstacles' motion trails [s].
  double trail_s{3.0};
  //! Draw the text overlay (time, speed, mode) and the colour legend.
  bool overlay{true};
};

/**
 * Off-screen OpenGL (OSMesa, core profile 3.3+, llvmpipe) replay of a saved run: the terrain
 * coloured by a layer with hillshading, the planned path (red), the pruned waypoints (yellow), the
 * driven trajectory (blue), lethal cells, moving obstacles with motion trails, the active sub-goal
 * and the vehicle model posed on the ground. One renderer owns one GL context, bound to the thread
 * that calls it: use it from one thread at a time.
 */
class ReplayRenderer {
 public:
  /**
   * Builds the context, the framebuffer and the scene. Fails (kUnsupported) with the reason when
   * no OpenGL 3.3 core context can be created, and with kInvalidArgument for bad parameters.
   */
  static Expected<std::unique_ptr<ReplayRenderer>> create(const run::RunRecord& run, const RenderParams& params);
  ~ReplayRenderer();
  ReplayRenderer(const ReplayRenderer&) = delete;
  ReplayRenderer& operator=(const ReplayRenderer&) = delete;

  std::size_t step_count() const;
  //! The frame of trajectory step `step` (RGB, rows top-down).
  Expected<raster::Image> render_frame(std::size_t step, const CameraParams& camera);
  //! The whole run in one image: every plan, the full trajectory and obstacle tracks, the events.
  Expected<raster::Image> render_summary(const CameraParams& camera);

  /**
   * The camera of step `step`: maps map-frame points [m] (with z as drawn, i.e. ground_z + height)
   * to OpenGL clip coordinates. Pixel = ((ndc.x + 1) / 2 * width, (1 - ndc.y) / 2 * height) from
   * the image's top-left corner. Fails like render_frame (e.g. kFixed without a pose).
   */
  Expected<Eigen::Matrix4d> view_projection(std::size_t step, const CameraParams& camera) const;
  //! Height of the drawn ground surface (the LOD mesh, z_scale applied) at a map position [m].
  double ground_z(double x_m, double y_m) const;
  //! Triangles in the terrain mesh after level of detail, and the vertex stride used [cells].
  std::size_t terrain_triangle_count() const;
  int terrain_lod_stride() const;

 private:
  struct Impl;
  explicit ReplayRenderer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace ridgeline::render
