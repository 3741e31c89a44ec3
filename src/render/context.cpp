#include "render/context.hpp"

// GL first: osmesa.h includes GL/gl.h, which must see GL_GLEXT_PROTOTYPES.
#include "render/gl.hpp"
// clang-format off
#include <GL/osmesa.h>
// clang-format on

#include <bit>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "core/error.hpp"

namespace vb::render {
namespace {

const char* gl_error_name(GLenum e) {
  switch (e) {
    case GL_INVALID_ENUM:
      return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE:
      return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION:
      return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION:
      return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY:
      return "GL_OUT_OF_MEMORY";
    default:
      return "unknown GL error";
  }
}

// Drops alpha four pixels at a time (16 bytes in, 12 out, little-endian words): the per-byte loop was an
// eighth of a movie frame's cost.
void rgba_to_rgb(const std::uint8_t* s, std::uint8_t* d, int n) {
  static_assert(std::endian::native == std::endian::little);
  int x = 0;
  for (; x + 4 <= n; x += 4, s += 16, d += 12) {
    std::uint32_t p[4];
    std::memcpy(p, s, 16);
    const std::uint32_t o[3] = {(p[0] & 0xffffffu) | (p[1] << 24), ((p[1] >> 8) & 0xffffu) | (p[2] << 16),
                                ((p[2] >> 16) & 0xffu) | (p[3] << 8)};
    std::memcpy(d, o, 12);
  }
  for (; x < n; ++x, s += 4, d += 3) {
    d[0] = s[0];
    d[1] = s[1];
    d[2] = s[2];
  }
}

constexpr int kMaxSide = 16384;  // px; larger frames would exceed llvmpipe's limits

void check_size(int w, int h) {
  if (w <= 0 || h <= 0 || w > kMaxSide || h > kMaxSide)
    throw Error("image size " + std::to_string(w) + "×" + std::to_string(h) +
                " is not drawable: each side must be 1–" + std::to_string(kMaxSide) + " px");
}

// OSMesa renders with Mesa's software rasterisers only, and Mesa 22 crashes inside OSMesaCreateContextAttribs
// when GALLIUM_DRIVER names anything else: refuse that with a message instead.
void check_driver() {
  const char* d = std::getenv("GALLIUM_DRIVER");
  if (!d || !*d) return;
  const std::string name = d;
  if (name != "llvmpipe" && name != "softpipe")
    throw Error("GALLIUM_DRIVER=" + name +
                " cannot make an off-screen context: OSMesa renders with llvmpipe (or softpipe) only; set "
                "GALLIUM_DRIVER=llvmpipe or unset it");
}

}  // namespace

GlContext::GlContext(int width, int height) {
  check_size(width, height);
  check_driver();
  const int attrs[] = {OSMESA_FORMAT,
                       OSMESA_RGBA,
                       OSMESA_DEPTH_BITS,
                       0,
                       OSMESA_STENCIL_BITS,
                       0,
                       OSMESA_PROFILE,
                       OSMESA_CORE_PROFILE,
                       OSMESA_CONTEXT_MAJOR_VERSION,
                       3,
                       OSMESA_CONTEXT_MINOR_VERSION,
                       3,
                       0};
  ctx_ = OSMesaCreateContextAttribs(attrs, nullptr);
  if (!ctx_)
    throw Error(
        "cannot create an OpenGL 3.3 core-profile context through OSMesa: install Mesa's off-screen library "
        "(apt-get install libosmesa6) and make sure it uses a Gallium driver (GALLIUM_DRIVER=llvmpipe)");
  width_ = width;
  height_ = height;
  try {
    bind();
  } catch (...) {
    OSMesaDestroyContext(ctx_);
    throw;
  }
  const auto* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const auto* v = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  renderer_ = r ? r : "unknown";
  version_ = v ? v : "unknown";
  GLint major = 0, minor = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &major);
  glGetIntegerv(GL_MINOR_VERSION, &minor);
  if (major * 10 + minor < 33) {
    OSMesaDestroyContext(ctx_);
    throw Error("OSMesa gave OpenGL " + version_ + " on " + renderer_ +
                "; vibrobed needs 3.3 core: use the llvmpipe driver (GALLIUM_DRIVER=llvmpipe)");
  }
}

GlContext::~GlContext() {
  if (ctx_) OSMesaDestroyContext(ctx_);
}

void GlContext::bind() {
  buffer_.assign(std::size_t(width_) * height_ * 4, 0);
  if (!OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, width_, height_))
    throw Error("OSMesaMakeCurrent failed for a " + std::to_string(width_) + "×" + std::to_string(height_) +
                " buffer (out of memory, or larger than the driver allows)");
  const GLenum fb = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (fb != GL_FRAMEBUFFER_COMPLETE) {
    char status[16];
    std::snprintf(status, sizeof status, "0x%x", fb);
    throw Error(std::string("the OSMesa framebuffer is incomplete (status ") + status +
                "); the Mesa installation is broken");
  }
  glViewport(0, 0, width_, height_);
}

void GlContext::resize(int width, int height) {
  if (width == width_ && height == height_) return;
  check_size(width, height);
  width_ = width;
  height_ = height;
  bind();
}

void GlContext::check(const char* where) const {
  const GLenum e = glGetError();
  if (e == GL_NO_ERROR) return;
  while (glGetError() != GL_NO_ERROR) {
  }
  throw Error(std::string("OpenGL error ") + gl_error_name(e) + " in " + where + " (renderer " + renderer_ +
              ")");
}

io::Image GlContext::read(int channels, bool allow_blank) {
  glFinish();
  check("rendering the frame");
  io::Image img(width_, height_, channels);
  const std::size_t row = std::size_t(width_) * 4;
  for (int y = 0; y < height_; ++y) {
    const std::uint8_t* s = buffer_.data() + std::size_t(height_ - 1 - y) * row;
    std::uint8_t* d = img.at(0, y);
    if (channels == 4) {
      std::memcpy(d, s, row);
    } else {
      rgba_to_rgb(s, d, width_);
    }
  }
  if (!allow_blank) {
    // Compare words: the first differing pixel ends the scan, which for any real frame is early.
    const auto* p = reinterpret_cast<const std::uint32_t*>(buffer_.data());
    const std::size_t n = std::size_t(width_) * height_;
    std::size_t i = 1;
    while (i < n && p[i] == p[0]) ++i;
    if (i == n)
      throw Error("the rendered " + std::to_string(width_) + "×" + std::to_string(height_) +
                  " frame is blank (one colour everywhere): nothing was drawn. Renderer: " + renderer_ +
                  "; check that the data is finite and inside the view, and try GALLIUM_DRIVER=llvmpipe");
  }
  return img;
}

}  // namespace vb::render
