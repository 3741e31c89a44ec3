#pragma once
// Text and vector overlays through Dear ImGui in headless mode: a fixed display size and time step, no ini
// file, no input, DejaVu Sans from fonts-dejavu-core (another TrueType file with VIBROBED_FONT; ImGui's
// built-in font, with a warning, when the file is missing), drawn by ImGui's OpenGL3 backend into the current
// framebuffer after the GL layers. Only this file's .cpp sees ImGui, and the interactive viewer's panel
// (src/viewer), which submits ImGui widgets into the frame between begin() and end() and feeds ImGui's input
// itself.
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "render/geometry.hpp"

namespace vb::render {

enum class Align { left, centre, right };
enum class VAlign { top, middle, bottom };

class Overlay {
 public:
  // Needs a current GL context (the backend creates its font texture and program there).
  Overlay();
  ~Overlay();
  Overlay(const Overlay&) = delete;
  Overlay& operator=(const Overlay&) = delete;

  void begin(int width, int height);  // starts an ImGui frame covering width × height px
  void end();                         // renders it into the current framebuffer
  // Multiplies every line width and dash length drawn until the next begin() (which resets it to 1): a print
  // figure's lines, whose widths are given in screen px.
  void set_line_scale(float s);
  // Makes this overlay's ImGui context the current one (before feeding its input).
  void make_current();
  // Ends the frame without drawing it: a frame that only runs widget logic (input, one event at a time).
  void discard();

  // The font file in use, or "ImGui built-in (ProggyClean)" when DejaVu was not found.
  const std::string& font_source() const { return font_source_; }

  // Drawing, in pixels from the top-left corner. `size` is the font's pixel height.
  void text(Vec2f at, float size, std::string_view s, Rgba c, Align h = Align::left, VAlign v = VAlign::top);
  // Rotated 90° counter-clockwise (reads bottom to top), centred on `centre`.
  void text_vertical(Vec2f centre, float size, std::string_view s, Rgba c);
  Vec2f text_size(float size, std::string_view s) const;

  void line(Vec2f a, Vec2f b, Rgba c, float width = 1);
  void polyline(std::span<const Vec2f> pts, Rgba c, float width = 1, bool closed = false);
  // Dashes of `dash` px separated by `gap` px, continuing across vertices.
  void dashed_polyline(std::span<const Vec2f> pts, Rgba c, float width, float dash, float gap);
  // The outline's 1 px line lies on the outermost pixels of r (integer r: crisp).
  void rect(const Rect& r, Rgba c, float width = 1);
  void rect_filled(const Rect& r, Rgba c);
  void circle(Vec2f centre, float radius, Rgba c, float width = 1);
  void circle_filled(Vec2f centre, float radius, Rgba c);
  void triangle_filled(Vec2f a, Vec2f b, Vec2f c, Rgba col);
  // A convex polygon without anti-aliased fringes, so adjacent translucent pieces (error bands) tile
  // seamlessly.
  void convex_filled_sharp(std::span<const Vec2f> pts, Rgba c);

  void push_clip(const Rect& r);
  void pop_clip();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string font_source_;
};

// Ticks at 1, 2 or 5 × 10^k inside [lo, hi], about `target` of them; `decimals` gets the digits they need.
std::vector<double> nice_ticks(double lo, double hi, int target, int* decimals = nullptr);

}  // namespace vb::render
