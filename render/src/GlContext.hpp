#pragma once
// Private to ridgeline::render: the OSMesa context, the off-screen framebuffers and GL helpers.

// osmesa.h brings gl.h, which glext.h needs first.
// clang-format off
#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/glext.h>
// clang-format on

#include <memory>
#include <string>
#include <vector>

#include "ridgeline/grid/Expected.hpp"
#include "ridgeline/raster/Image.hpp"

namespace ridgeline::render::detail {

/**
 * An OSMesa core-profile context (3.3 or later) with a multisampled colour + depth framebuffer of
 * the image size and a single-sampled one to resolve into before reading pixels back.
 */
class GlContext {
 public:
  static Expected<std::unique_ptr<GlContext>> create(int width_px, int height_px, int samples);
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  //! Binds the context to the calling thread and the multisampled framebuffer for drawing.
  bool make_current();
  //! Copies the drawn colour and depth aside (a static background), and back into the framebuffer.
  void store_background();
  void restore_background();
  //! Resolves the multisampled image and reads it back as RGB, rows top-down.
  void read_rgb(raster::Image& out);
  //! The same as OpenGL's RGBA, rows bottom-up (valid until the next read).
  const std::vector<unsigned char>& read_rgba();
  int width() const { return width_; }
  int height() const { return height_; }
  int samples() const { return samples_; }
  std::string renderer_name() const;

 private:
  GlContext() = default;
  OSMesaContext context_{nullptr};
  std::vector<unsigned char> dummy_buffer_;
  int width_{0};
  int height_{0};
  int samples_{1};
  GLuint draw_fbo_{0};
  GLuint draw_color_{0};
  GLuint draw_depth_{0};
  GLuint cache_fbo_{0};
  GLuint cache_color_{0};
  GLuint cache_depth_{0};
  GLuint resolve_fbo_{0};
  GLuint resolve_color_{0};
  std::vector<unsigned char> rgba_;
};

//! Compiles and links a program from vertex, optional geometry (empty) and fragment sources.
Expected<GLuint> build_program(const char* vertex, const char* geometry, const char* fragment);

}  // namespace ridgeline::render::detail
