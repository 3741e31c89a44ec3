#pragma once
// The disk layer: every disk one instanced quad, its edge found by a signed-distance fragment shader
// (shaders/disk.*), so edges are anti-aliased at any size and 10³–10⁵ disks cost one draw call. A disk may
// carry a mark (a radial line at its angle θ, in a colour contrasting with its fill) that shows it turning.
#include <memory>
#include <span>
#include <vector>

#include "render/geometry.hpp"

namespace vb::render {

class Program;

struct Disk {
  float x = 0, z = 0, r = 0;  // m
  Rgba fill;
  // A radial line from the centre to the rim at angle theta (rad, counter-clockwise from +x) shows the disk's
  // rotation; without it (mark = false) the disk is drawn exactly as before rotation existed.
  bool mark = false;
  double theta = 0;  // rad
};

struct DiskStyle {
  float edge_px = 0;  // outline width (px); 0: none
  Rgba edge = Rgba::hex(0x202020, 0.55f);
};

class DiskLayer {
 public:
  DiskLayer();
  ~DiskLayer();
  // Draws into `view` (clipped to it) of a framebuffer fb_w × fb_h px.
  void draw(const View& view, std::span<const Disk> disks, const DiskStyle& style, int fb_w, int fb_h);

 private:
  std::unique_ptr<Program> program_;
  unsigned vao_ = 0, vbo_ = 0;
  std::size_t capacity_ = 0;  // instances the buffer holds
  std::vector<unsigned char> staging_;
};

}  // namespace vb::render
