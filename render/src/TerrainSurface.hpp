#pragma once
// Private to ridgeline::render: the terrain as drawn (level-of-detail mesh) and its colour texture.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "Overlays.hpp"
#include "ridgeline/render/ColorMap.hpp"
#include "ridgeline/render/ReplayRenderer.hpp"
#include "ridgeline/run/RunRecord.hpp"

namespace ridgeline::render::detail {

//! The vertex stride (in cells) that keeps a width x height grid under max_triangles triangles.
int choose_lod_stride(int width, int height, double max_triangles);

/**
 * The ground surface: full-resolution heights (z_scale applied, holes filled) and a decimated
 * vertex grid at every `stride`-th cell centre (the last row and column always included). Heights
 * between vertices follow the mesh's triangles, so what stands on ground_z stands on the drawing.
 */
class TerrainSurface {
 public:
  TerrainSurface(const run::RunRecord& run, double z_scale, int stride);

  //! Height of the drawn surface at a map position (clamped to the grid) [m].
  double ground_z(double x_m, double y_m) const;
  //! Interleaved x, y, z of the LOD vertices, relative to `offset` (x, y) [m].
  std::vector<float> vertices(const Eigen::Vector2d& offset) const;
  //! A square block of the mesh's quads: its range in indices() and its bounding box (relative to
  //! the offset of vertices()), for drawing only the blocks in view, nearest first.
  struct Chunk {
    std::uint32_t first_index{0};
    std::uint32_t index_count{0};
    Eigen::Vector3f lo;
    Eigen::Vector3f hi;
  };
  //! Triangles of the mesh, chunk after chunk (chunks() in order).
  std::vector<std::uint32_t> indices() const;
  std::vector<Chunk> chunks(const Eigen::Vector2d& offset) const;
  //! The walls under the mesh's border down to `base_z` (interleaved position + outward normal,
  //! triangles), so that perspective views show the terrain as a solid block.
  std::vector<float> skirt(const Eigen::Vector2d& offset, double base_z) const;
  //! Quads along a chunk's edge.
  static constexpr int kChunkQuads = 16;
  std::size_t triangle_count() const { return 2 * static_cast<std::size_t>(nx_ - 1) * (ny_ - 1); }
  int stride() const { return stride_; }
  double z_min() const { return z_min_; }
  double z_max() const { return z_max_; }
  const grid::GridGeometry& geometry() const { return geometry_; }
  //! Full-resolution drawn height of a cell [m].
  float cell_z(int x, int y) const { return z_[static_cast<std::size_t>(y) * geometry_.width + x]; }

 private:
  grid::GridGeometry geometry_;
  std::vector<float> z_;
  int stride_{1};
  int nx_{0};
  int ny_{0};
  std::vector<int> vx_;  //!< cell column of each vertex column
  std::vector<int> vy_;
  std::vector<float> lod_z_;
  double z_min_{0.0};
  double z_max_{0.0};
};

/**
 * The colour texture (RGBA, one texel per cell, row 0 = grid row 0): the layer through the colour
 * map, lethal cells dark, unknown cells grey, hillshaded from the north-west.
 */
std::vector<std::uint8_t> build_terrain_texture(const run::RunRecord& run, const TerrainSurface& surface,
                                                ColorLayer layer, ColorMap map, LayerLegend& legend);

}  // namespace ridgeline::render::detail
