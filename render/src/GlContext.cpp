#include "GlContext.hpp"

#include <cstring>

namespace ridgeline::render::detail {
namespace {

Error unsupported(const std::string& message) { return Error{ErrorCode::kUnsupported, message}; }

std::string shader_log(GLuint object, bool is_program) {
  GLint length = 0;
  if (is_program) {
    glGetProgramiv(object, GL_INFO_LOG_LENGTH, &length);
  } else {
    glGetShaderiv(object, GL_INFO_LOG_LENGTH, &length);
  }
  std::string log(static_cast<std::size_t>(length > 1 ? length : 1), '\0');
  if (is_program) {
    glGetProgramInfoLog(object, length, nullptr, log.data());
  } else {
    glGetShaderInfoLog(object, length, nullptr, log.data());
  }
  return log;
}

Expected<GLuint> compile(GLenum type, const char* source) {
  const GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok == 0) {
    const std::string log = shader_log(shader, false);
    glDeleteShader(shader);
    return unsupported("OpenGL shader does not compile: " + log);
  }
  return shader;
}

}  // namespace

Expected<std::unique_ptr<GlContext>> GlContext::create(int width_px, int height_px, int samples) {
  if (width_px < 16 || height_px < 16 || width_px > 16384 || height_px > 16384) {
    return Error{ErrorCode::kInvalidArgument, "image size " + std::to_string(width_px) + "x" +
                                                  std::to_string(height_px) + " is outside 16..16384 pixels"};
  }
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            24,
                            OSMESA_STENCIL_BITS,
                            0,
                            OSMESA_PROFILE,
                            OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION,
                            3,
                            OSMESA_CONTEXT_MINOR_VERSION,
                            3,
                            0};
  std::unique_ptr<GlContext> gl(new GlContext());
  gl->context_ = OSMesaCreateContextAttribs(attributes, nullptr);
  if (gl->context_ == nullptr) {
    return unsupported(
        "cannot create an off-screen OpenGL 3.3 core context with OSMesa (is Mesa's libOSMesa with the llvmpipe "
        "driver installed? Debian: libosmesa6)");
  }
  gl->width_ = width_px;
  gl->height_ = height_px;
  gl->dummy_buffer_.assign(4 * 4 * 4, 0);
  if (!gl->make_current()) {
    return unsupported("OSMesaMakeCurrent failed: the OSMesa context cannot be bound");
  }
  GLint max_samples = 1;
  GLint max_size = 0;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
  if (width_px > max_size || height_px > max_size) {
    return Error{ErrorCode::kInvalidArgument,
                 "image size exceeds this OpenGL's renderbuffer limit of " + std::to_string(max_size) + " pixels"};
  }
  gl->samples_ = samples < 1 ? 1 : (samples > max_samples ? max_samples : samples);

  glGenFramebuffers(1, &gl->draw_fbo_);
  glBindFramebuffer(GL_FRAMEBUFFER, gl->draw_fbo_);
  glGenRenderbuffers(1, &gl->draw_color_);
  glBindRenderbuffer(GL_RENDERBUFFER, gl->draw_color_);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, gl->samples_ > 1 ? gl->samples_ : 0, GL_RGBA8, width_px, height_px);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, gl->draw_color_);
  glGenRenderbuffers(1, &gl->draw_depth_);
  glBindRenderbuffer(GL_RENDERBUFFER, gl->draw_depth_);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, gl->samples_ > 1 ? gl->samples_ : 0, GL_DEPTH_COMPONENT24, width_px,
                                   height_px);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, gl->draw_depth_);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    return unsupported("the multisampled off-screen framebuffer is incomplete");
  }
  glGenFramebuffers(1, &gl->resolve_fbo_);
  glBindFramebuffer(GL_FRAMEBUFFER, gl->resolve_fbo_);
  glGenRenderbuffers(1, &gl->resolve_color_);
  glBindRenderbuffer(GL_RENDERBUFFER, gl->resolve_color_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width_px, height_px);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, gl->resolve_color_);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    return unsupported("the resolve framebuffer is incomplete");
  }
  glBindFramebuffer(GL_FRAMEBUFFER, gl->draw_fbo_);
  glViewport(0, 0, width_px, height_px);
  return gl;
}

GlContext::~GlContext() {
  if (context_ != nullptr) {
    if (make_current()) {
      glDeleteFramebuffers(1, &draw_fbo_);
      glDeleteFramebuffers(1, &resolve_fbo_);
      glDeleteFramebuffers(1, &cache_fbo_);
      glDeleteRenderbuffers(1, &cache_color_);
      glDeleteRenderbuffers(1, &cache_depth_);
      glDeleteRenderbuffers(1, &draw_color_);
      glDeleteRenderbuffers(1, &draw_depth_);
      glDeleteRenderbuffers(1, &resolve_color_);
    }
    OSMesaDestroyContext(context_);
  }
}

bool GlContext::make_current() {
  if (OSMesaMakeCurrent(context_, dummy_buffer_.data(), GL_UNSIGNED_BYTE, 4, 4) == 0) {
    return false;
  }
  if (draw_fbo_ != 0) {
    glBindFramebuffer(GL_FRAMEBUFFER, draw_fbo_);
    glViewport(0, 0, width_, height_);
  }
  return true;
}

std::string GlContext::renderer_name() const {
  const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return std::string(renderer != nullptr ? renderer : "?") + ", OpenGL " + (version != nullptr ? version : "?");
}

void GlContext::store_background() {
  if (cache_fbo_ == 0) {
    const GLsizei samples = samples_ > 1 ? samples_ : 0;
    glGenFramebuffers(1, &cache_fbo_);
    glBindFramebuffer(GL_FRAMEBUFFER, cache_fbo_);
    glGenRenderbuffers(1, &cache_color_);
    glBindRenderbuffer(GL_RENDERBUFFER, cache_color_);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, width_, height_);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, cache_color_);
    glGenRenderbuffers(1, &cache_depth_);
    glBindRenderbuffer(GL_RENDERBUFFER, cache_depth_);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, width_, height_);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, cache_depth_);
  }
  glBindFramebuffer(GL_READ_FRAMEBUFFER, draw_fbo_);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, cache_fbo_);
  glBlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT,
                    GL_NEAREST);
  glBindFramebuffer(GL_FRAMEBUFFER, draw_fbo_);
}

void GlContext::restore_background() {
  glBindFramebuffer(GL_READ_FRAMEBUFFER, cache_fbo_);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, draw_fbo_);
  glBlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT,
                    GL_NEAREST);
  glBindFramebuffer(GL_FRAMEBUFFER, draw_fbo_);
}

const std::vector<unsigned char>& GlContext::read_rgba() {
  if (samples_ > 1) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, draw_fbo_);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo_);
    glBlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  }
  glBindFramebuffer(GL_READ_FRAMEBUFFER, samples_ > 1 ? resolve_fbo_ : draw_fbo_);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  rgba_.resize(static_cast<std::size_t>(width_) * height_ * 4);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, rgba_.data());
  glBindFramebuffer(GL_FRAMEBUFFER, draw_fbo_);
  return rgba_;
}

void GlContext::read_rgb(raster::Image& out) {
  read_rgba();
  if (out.width != width_ || out.height != height_ || out.channels != 3) {
    out = raster::Image(width_, height_, 3);
  }
  // OpenGL's rows come bottom-up; the image's go top-down.
  for (int y = 0; y < height_; ++y) {
    const unsigned char* src = rgba_.data() + static_cast<std::size_t>(height_ - 1 - y) * width_ * 4;
    std::uint8_t* dst = out.at(0, y);
    for (int x = 0; x < width_; ++x) {
      dst[0] = src[0];
      dst[1] = src[1];
      dst[2] = src[2];
      dst += 3;
      src += 4;
    }
  }
}

Expected<GLuint> build_program(const char* vertex, const char* geometry, const char* fragment) {
  std::vector<GLuint> shaders;
  const std::pair<GLenum, const char*> stages[] = {
      {GL_VERTEX_SHADER, vertex}, {GL_GEOMETRY_SHADER, geometry}, {GL_FRAGMENT_SHADER, fragment}};
  for (const auto& [type, source] : stages) {
    if (source == nullptr || std::strlen(source) == 0) {
      continue;
    }
    Expected<GLuint> shader = compile(type, source);
    if (!shader) {
      for (GLuint s : shaders) {
        glDeleteShader(s);
      }
      return shader.error();
    }
    shaders.push_back(*shader);
  }
  const GLuint program = glCreateProgram();
  for (GLuint s : shaders) {
    glAttachShader(program, s);
  }
  glLinkProgram(program);
  for (GLuint s : shaders) {
    glDeleteShader(s);
  }
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (ok == 0) {
    const std::string log = shader_log(program, true);
    glDeleteProgram(program);
    return unsupported("OpenGL program does not link: " + log);
  }
  return program;
}

}  // namespace ridgeline::render::detail
