#pragma once
// A Canvas is one off-screen GL context with its layers and ImGui overlay: begin a frame of any size, draw GL
// layers (fields, disks) and overlay items (text, lines, markers), finish to get the pixels. Reused across
// frames and figures; a process normally has one.
#include <span>

#include "io/png.hpp"
#include "render/context.hpp"
#include "render/disks.hpp"
#include "render/field_layer.hpp"
#include "render/overlay.hpp"

namespace vb::render {

class Canvas {
 public:
  Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  // Sizes the framebuffer, clears it to `background` and starts the overlay's frame, its line widths and
  // dashes multiplied by `line_scale` (a print figure's; Overlay::set_line_scale).
  void begin(int width, int height, Rgba background, float line_scale = 1);
  // Draws the overlay over the GL layers and returns the frame (3 = RGB or 4 = RGBA channels).
  io::Image finish(int channels = 3);

  void draw_field(const View& v, const Grid& g, const FieldStyle& s) {
    fields_.draw(v, g, s, width(), height());
  }
  void draw_disks(const View& v, std::span<const Disk> d, const DiskStyle& s) {
    disks_.draw(v, d, s, width(), height());
  }
  void draw_ramp(const Rect& r, ColormapId map, bool vertical) {
    fields_.draw_ramp(r, map, vertical, width(), height());
  }

  Overlay& overlay() { return overlay_; }
  const GlContext& gl() const { return gl_; }
  int width() const { return gl_.width(); }
  int height() const { return gl_.height(); }

 private:
  GlContext gl_;
  FieldLayer fields_;
  DiskLayer disks_;
  Overlay overlay_;
  bool in_frame_ = false;
};

}  // namespace vb::render
