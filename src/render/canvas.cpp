#include "render/canvas.hpp"

#include "core/error.hpp"
#include "render/gl.hpp"

namespace vb::render {

Canvas::Canvas() : gl_(64, 64) {
  gl_.check("creating the layers");
}

void Canvas::begin(int width, int height, Rgba background, float line_scale) {
  if (in_frame_) throw Error("Canvas::begin called twice without finish");
  gl_.resize(width, height);
  glViewport(0, 0, width, height);
  glDisable(GL_SCISSOR_TEST);
  glClearColor(background.r, background.g, background.b, background.a);
  glClear(GL_COLOR_BUFFER_BIT);
  overlay_.begin(width, height);
  overlay_.set_line_scale(line_scale);
  in_frame_ = true;
}

io::Image Canvas::finish(int channels) {
  if (!in_frame_) throw Error("Canvas::finish called without begin");
  in_frame_ = false;
  overlay_.end();
  return gl_.read(channels);
}

}  // namespace vb::render
