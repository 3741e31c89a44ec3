#pragma once
// An off-screen OpenGL context: OSMesa, core profile ≥ 3.3 (llvmpipe on machines without a GPU), rendering
// into a buffer in our memory. It fails loudly: no context, an incomplete framebuffer, a GL error, or a frame
// that came out blank (every pixel the same) each throw a vb::Error that says what to check.
#include <cstdint>
#include <string>
#include <vector>

#include "io/png.hpp"

struct osmesa_context;

namespace vb::render {

class GlContext {
 public:
  GlContext(int width, int height);
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  // Rebinds the context to a buffer of a new size (a no-op when the size is unchanged).
  void resize(int width, int height);
  int width() const { return width_; }
  int height() const { return height_; }

  const std::string& renderer() const {
    return renderer_;
  }  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  const std::string& version() const { return version_; }  // GL_VERSION

  // Throws when a GL error is pending; `where` names the step that caused it.
  void check(const char* where) const;
  // Waits for rendering and copies the frame out, top row first, with 3 (RGB) or 4 (RGBA) channels.
  // A frame whose pixels are all identical is refused unless allow_blank: it means nothing was drawn.
  io::Image read(int channels = 3, bool allow_blank = false);

 private:
  void bind();
  osmesa_context* ctx_ = nullptr;
  std::vector<std::uint8_t> buffer_;  // RGBA, bottom row first (GL's convention)
  int width_ = 0, height_ = 0;
  std::string renderer_, version_;
};

}  // namespace vb::render
