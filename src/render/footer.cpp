#include "render/footer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.hpp"
#include "core/format.hpp"
#include "render/figure.hpp"

namespace vb::render {
namespace {

// Seconds as people read them: whole seconds from 100 s, three digits below.
std::string seconds_text(double s) {
  char b[32];
  std::snprintf(b, sizeof b, s >= 100 ? "%.0f" : "%.3g", s);
  return b;
}

std::string count_text(int n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

}  // namespace

std::string statistics_text(const RunStatistics& s) {
  std::string t;
  if (std::isfinite(s.seconds())) t = seconds_text(s.seconds()) + " s measured";
  if (!s.known()) return t + (t.empty() ? "" : ", ") + "blocks and replicas not recorded";
  t += (t.empty() ? "" : ", ") + count_text(s.blocks, "block", "blocks");
  if (std::isfinite(s.block_cycles)) {
    t += " of " + format_number(s.block_cycles, 6) + " cycles";
    if (std::isfinite(s.period_s)) t += " (" + seconds_text(s.block_cycles * s.period_s) + " s each)";
  }
  if (s.runs > 1)
    t += ", " + std::to_string(s.runs) + " replicas merged";
  else if (s.runs == 1)
    t += ", 1 run";
  if (s.blocks < kFirstLookBlocks) t += "; first look: " + count_text(s.blocks, "block", "blocks");
  return t;
}

std::vector<std::string> footer_lines(const FieldSet& run, const FieldSet* other) {
  if (!other) return {"Statistics: " + statistics_text(run.statistics())};
  auto name = [](const FieldSet& fs, const FieldSet& o) {
    return fs.label().empty() ? run_label(fs, &o) : fs.label();
  };
  return {"Statistics, " + name(run, *other) + ": " + statistics_text(run.statistics()),
          "Statistics, " + name(*other, run) + ": " + statistics_text(other->statistics())};
}

namespace {

// The pieces a line may break after: ", " and "; " first; a piece still too wide breaks at spaces that do
// not follow a number (so "50 s" stays whole).
std::vector<std::string> pieces(const std::string& line, bool at_spaces) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (std::size_t i = 0; i + 1 < line.size(); ++i) {
    const bool comma = (line[i] == ',' || line[i] == ';') && line[i + 1] == ' ';
    // Not after a digit (a number and its unit), nor next to "±" (a value and its error).
    const bool space =
        at_spaces && line[i] == ' ' && i > 0 && !std::isdigit(static_cast<unsigned char>(line[i - 1])) &&
        line.compare(i + 1, 2, "\u00b1") != 0 && (i < 2 || line.compare(i - 2, 2, "\u00b1") != 0);
    if (comma || space) {
      const std::size_t end = comma ? i + 2 : i + 1;
      out.push_back(line.substr(start, end - start));
      start = end;
    }
  }
  out.push_back(line.substr(start));
  return out;
}

void wrap_into(const Overlay& o, const std::string& line, float size, float width, bool at_spaces,
               std::vector<std::string>* out) {
  if (o.text_size(size, line).x <= width) {
    out->push_back(line);
    return;
  }
  std::string cur;
  for (const std::string& p : pieces(line, at_spaces)) {
    if (cur.empty() || o.text_size(size, cur + p).x <= width) {
      cur += p;
      continue;
    }
    while (!cur.empty() && cur.back() == ' ') cur.pop_back();
    if (!at_spaces && o.text_size(size, cur).x > width)
      wrap_into(o, cur, size, width, true, out);
    else
      out->push_back(cur);
    cur = "    " + p;  // continuation lines indented
  }
  if (!at_spaces && o.text_size(size, cur).x > width)
    wrap_into(o, cur, size, width, true, out);
  else
    out->push_back(cur);
}

}  // namespace

TextStack stack_lines(const Overlay& o, const std::vector<std::string>& lines, float size, float width) {
  TextStack s;
  s.size = size;
  s.row = std::round(1.375f * size);
  for (const std::string& l : lines)
    if (!l.empty()) wrap_into(o, l, size, width, false, &s.lines);
  return s;
}

Rect draw_stack(Overlay& o, Vec2f at, const TextStack& s, Rgba colour) {
  float w = 0;
  for (std::size_t i = 0; i < s.lines.size(); ++i) {
    o.text({at.x, at.y + static_cast<float>(i) * s.row}, s.size, s.lines[i], colour, Align::left,
           VAlign::top);
    w = std::max(w, o.text_size(s.size, s.lines[i]).x);
  }
  return {at.x, at.y, w, s.height()};
}

PlotFrame plot_frame(const Overlay& o, int width, int height, float font,
                     const std::vector<std::string>& notes, const std::vector<std::string>& footer) {
  PlotFrame f;
  f.font = font;
  // Margins in fonts: 6 left (tick labels and the rotated y label), 1.2 right, 2.6 above (the title), 3 below
  // the data area for its tick labels and x label, 0.8 under the last line.
  const float left = std::round(6.0f * font), top = std::round(2.6f * font);
  const float text_w = width - left - 0.5f * font;
  f.notes = stack_lines(o, notes, 0.8f * font, text_w);
  f.footer = stack_lines(o, footer, 0.8f * font, text_w);
  const float below = 3.0f * font + f.notes.height() + f.footer.height() + 0.8f * font;
  const float h = std::round(height - top - below);
  if (h < 3.0f * font)
    throw Error("a plot " + std::to_string(height) + " px high has no room for its data under its " +
                std::to_string(f.notes.lines.size() + f.footer.lines.size()) +
                " lines of notes and statistics: choose a height of at least " +
                std::to_string(static_cast<int>(std::ceil(top + below + 3.0f * font))) + " px");
  f.axes = {left, top, std::round(width - 7.2f * font), h};
  f.notes_at = {f.axes.x, f.axes.bottom() + 3.0f * font};
  f.footer_at = {f.axes.x, f.notes_at.y + f.notes.height()};
  return f;
}

void draw_plot_notes(Overlay& o, const PlotFrame& f, int width, int height, FigureLayout* layout) {
  const Rgba grey = Rgba::hex(0x555555);
  draw_stack(o, f.notes_at, f.notes, grey);
  const Rect foot = draw_stack(o, f.footer_at, f.footer, grey);
  if (!layout) return;
  layout->width = width;
  layout->height = height;
  layout->font = f.font;
  layout->body = {0, 0, static_cast<float>(width), f.notes_at.y + f.notes.height()};
  layout->footer = foot;
  layout->footer_lines = f.footer.lines;
}

}  // namespace vb::render
