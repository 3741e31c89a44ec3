#pragma once
// What a figure says about its statistics (issue 23 §3): a footer under every figure with the simulated time
// its numbers rest on, the independent blocks its errors come from (of how many cycles and seconds each) and
// the replicas merged, for each run it draws; "first look" where the blocks are too few for a verdict. The
// figures stack it under their notes, the space laid out from the text's own size (TextStack), never at a
// fixed offset.
#include <cmath>
#include <string>
#include <vector>

#include "render/field_set.hpp"
#include "render/overlay.hpp"

namespace vb::render {

// Below this many blocks a verdict is a first look (issue 23 §1: Student t with few degrees of freedom).
inline constexpr int kFirstLookBlocks = 10;

// "2000 s measured, 40 blocks of 1500 cycles (50 s each), 8 replicas merged", and "; first look: 3 blocks"
// under kFirstLookBlocks; "blocks and replicas not recorded" without the summary's statistics.
std::string statistics_text(const RunStatistics& s);
// The footer of a figure of `run` and, when given, `other`: one line per run, each named by its legend label
// when there are two ("Statistics, e = 0.7: …"), else "Statistics: …".
std::vector<std::string> footer_lines(const FieldSet& run, const FieldSet* other);

// Lines of small text stacked top-down (notes and the footer under a figure), wrapped to a width.
struct TextStack {
  std::vector<std::string> lines;
  float size = 10;  // px, the font
  float row = 11;   // px from one line's top to the next
  float height() const { return static_cast<float>(lines.size()) * row; }
};
// Wraps each line at ", " or "; " (then at spaces) so that none is wider than `width` px; a line break never
// splits a number from its unit.
TextStack stack_lines(const Overlay& o, const std::vector<std::string>& lines, float size, float width);
// Draws the stack with its first line's top at `at`; returns the rectangle its text occupies.
Rect draw_stack(Overlay& o, Vec2f at, const TextStack& s, Rgba colour);

// Where a figure put its parts (the figures' layout model, for tests and scripts): `body` holds everything
// above the footer (axes, their labels, notes, colour bar), `footer` the statistics lines as drawn. The force
// figure also reports its inset: the data area and the y range, and how many points lie off that range
// (bin 0, drawn clipped with a break mark).
struct FigureLayout {
  int width = 0, height = 0;  // px, the image
  float font = 0;             // px, the figure's base font (PrintScale)
  Rect body, footer;
  std::vector<std::string> footer_lines;  // as drawn, wrapped
  Rect inset;                             // empty: no inset
  double inset_y0 = NAN, inset_y1 = NAN;
  int inset_off_scale = 0;
};

// The vertical layout of the one-panel plot figures (force, clusters, the companion panels): the title above
// the data area, its tick labels and x label below it, then the notes and the footer, each as tall as its
// lines wrapped to the figure's width. Throws vb::Error when `height` leaves the data area too little.
struct PlotFrame {
  float font = 0;  // px, the base font it was laid out with
  Rect axes;
  TextStack notes, footer;
  Vec2f notes_at, footer_at;
};
PlotFrame plot_frame(const Overlay& o, int width, int height, float font,
                     const std::vector<std::string>& notes, const std::vector<std::string>& footer);
// Draws the notes and the footer where plot_frame put them; fills `layout` (if given) with them.
void draw_plot_notes(Overlay& o, const PlotFrame& f, int width, int height, FigureLayout* layout);

}  // namespace vb::render
