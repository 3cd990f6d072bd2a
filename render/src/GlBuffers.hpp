#pragma once
// The replay's GL objects and the draw calls on them (private to ridgeline::render): vertex
// buffers, the five shader programs, and the terrain's mesh and texture. What to draw where is
// ReplayRenderer.cpp's; every call here needs the replay's context current.

#include <cstdint>
#include <initializer_list>
#include <vector>

#include <Eigen/Core>

#include "GlContext.hpp"
#include "TerrainSurface.hpp"
#include "ridgeline/grid/Expected.hpp"

namespace ridgeline::render::detail {

//! One vertex array with its buffer of interleaved floats.
struct Buffer {
  GLuint vao{0};
  GLuint vbo{0};
  GLsizei count{0};  //!< vertices
};

//! Uploads interleaved floats; `layout` lists the component count of each attribute.
void upload(Buffer& b, const std::vector<float>& data, std::initializer_list<int> layout, bool dynamic = false);
void release(Buffer& b);

//! Line vertices (position, RGBA) and marker vertices (position, RGBA, radius [px], style).
void push_line_vertex(std::vector<float>& out, const Eigen::Vector3d& p, const Eigen::Vector4f& c);
void push_segments(std::vector<float>& out, const std::vector<Eigen::Vector3d>& points, const Eigen::Vector4f& color);
void push_marker(std::vector<float>& out, const Eigen::Vector3d& p, const Eigen::Vector4f& c, float radius_px,
                 float style);

//! The replay's shader programs and the draws of lines, markers and lit solids with them.
class GlPainter {
 public:
  //! Compiles and links the programs; the viewport is the frame's size [px].
  Status build(int width_px, int height_px, double ui_scale);
  void release();

  //! Vertices [first, first + count) of `b` as screen-space lines of `radius_px`, with a dark casing
  //! (`casing`), every vertex in `color` when given (else its own).
  void lines(const Buffer& b, GLint first, GLsizei count, const Eigen::Matrix4d& vp, double radius_px, bool casing,
             double bias, const Eigen::Vector4f* color = nullptr) const;
  void markers(const Buffer& b, const Eigen::Matrix4d& vp, double bias) const;
  //! A lit solid (triangles with normals) placed by `model`.
  void solid(const Buffer& b, const Eigen::Matrix4d& vp, const Eigen::Matrix4d& model,
             const Eigen::Vector3f& color) const;

  GLuint terrain_program() const { return terrain_; }
  GLuint depth_program() const { return depth_; }
  static void set_mvp(GLuint program, const Eigen::Matrix4d& mvp);

 private:
  GLuint terrain_{0};
  GLuint depth_{0};
  GLuint lit_{0};
  GLuint line_{0};
  GLuint marker_{0};
  int width_px_{0};
  int height_px_{0};
  double ui_scale_{1.0};
};

//! The terrain on the GPU: the LOD mesh in chunks and the colour texture of the grid's cells.
class TerrainMesh {
 public:
  //! Uploads the mesh (scene frame: map minus `offset`) of a width x height grid; kLimitExceeded
  //! when the grid is larger than the implementation's textures (before any texel is made).
  Status upload_mesh(const TerrainSurface& surface, const Eigen::Vector2d& offset, int width, int height);
  //! The RGBA texels of the grid, one per cell, mipmapped.
  void upload_texture(const std::vector<std::uint8_t>& texels, int width, int height);
  void release();

  /**
   * Draws the chunks the camera may see, nearest first: colour once per pixel, then, on a
   * multisampled framebuffer, a depth-only multisampled pass. `crisp_cells` draws cells as squares
   * (top view). uv_origin / uv_scale map scene xy to texture coordinates.
   */
  void draw(const GlPainter& painter, const Eigen::Matrix4d& vp, bool crisp_cells, const Eigen::Vector2d& uv_origin,
            const Eigen::Vector2d& uv_scale, bool multisampled) const;

 private:
  struct VisibleChunks {
    std::vector<GLsizei> counts;
    std::vector<const void*> offsets;  //!< into the index buffer [bytes]
  };
  VisibleChunks visible_chunks(const Eigen::Matrix4d& vp) const;

  GLuint vao_{0};
  GLuint vbo_{0};
  GLuint ibo_{0};
  GLuint texture_{0};
  std::vector<TerrainSurface::Chunk> chunks_;
};

}  // namespace ridgeline::render::detail
