// The force on the left intruder against phase, with the cycle average against separation as an inset: the
// layout of the paper's Fig 5.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <tuple>

#include "core/error.hpp"
#include "core/field_names.hpp"
#include "core/format.hpp"
#include "render/figure.hpp"
#include "render/plot.hpp"

namespace vb::render {
namespace {

const Rgba kMd = Rgba::hex(0xb2182b);
const Rgba kEos = Rgba::hex(0x2166ac);
const Rgba kEosRows = Rgba::hex(0x74add1);
const Rgba kInk = Rgba::hex(0x1a1a1a);

// Separation-bin centres (m) of a [bin, …] field: its bin axis holds metres, or bin numbers of width
// bin_width_m (one intruder diameter by default) starting at zero separation.
std::vector<double> bin_centres(const FieldSet& fs, const Field& f) {
  const Axis& a = f.axes[0];
  if (a.unit == "m") return a.coords;
  const double w = fs.attr("bin_width_m", fs.attr("intruder_diameter_m", 6e-3, &f), &f);
  std::vector<double> c;
  for (double k : a.coords) c.push_back((k + 0.5) * w);
  return c;
}

// Phase curves closed over the cycle. A snapshot table (offset 0) puts slice k at k and slice 0 again at
// k = slices; a window table (attribute window_phase_offset_slices = −½: the mean over (k−1, k]) puts slice k
// at k − ½, slice 0's window (the last of the previous cycle) at slices − ½, and the ends at 0 and slices
// halfway between those two windows' values.
Curve phase_curve(const Field& f, std::size_t bin, Rgba colour, bool dashed, std::string label) {
  Curve c;
  const std::vector<double> y = series(f, bin), e = series_error(f, bin);
  const std::size_t n = y.size();
  auto it = f.attrs.find("window_phase_offset_slices");
  const double offset = it == f.attrs.end() ? 0.0 : it->second;
  auto push = [&](double x, double v, double err) {
    c.x.push_back(x);
    c.y.push_back(v);
    c.err.push_back(err);
  };
  const double e0 = e.empty() ? NAN : e.front();
  if (offset == 0 || n < 2) {
    for (std::size_t k = 0; k < n; ++k) push(static_cast<double>(k), y[k], e.empty() ? NAN : e[k]);
    push(static_cast<double>(n), y.front(), e0);
  } else {
    const double y_end = 0.5 * (y[0] + y[1]), e_end = e.empty() ? NAN : 0.5 * std::hypot(e[0], e[1]);
    push(0, y_end, e_end);
    for (std::size_t k = 1; k < n; ++k) push(k + offset, y[k], e.empty() ? NAN : e[k]);
    push(n + offset, y[0], e0);
    push(static_cast<double>(n), y_end, e_end);
  }
  if (std::all_of(c.err.begin(), c.err.end(), [](double v) { return std::isnan(v); })) c.err.clear();
  c.colour = colour;
  c.dashed = dashed;
  c.label = std::move(label);
  return c;
}

Curve mean_curve(const FieldSet& fs, const Field& mean, double d_int, bool dashed, const FieldSet* other) {
  if (mean.axes.size() != 1 || mean.axes[0].name != "bin")
    throw Error("field '" + mean.name + "' in " + fs.source() + " is not a [bin] series");
  Curve c;
  for (double x : bin_centres(fs, mean)) c.x.push_back(x / d_int);
  c.y = mean.value;
  c.err = mean.error;
  c.colour = kInk;
  c.dashed = dashed;
  c.width = 1.6f;
  c.markers = true;
  c.label = fs.label().empty() ? run_label(fs, other) : fs.label();
  return c;
}

}  // namespace

namespace {

std::string number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

// The restitution part of a run's label: "e = 0.9" when all five agree, else the pair types that differ from
// host–host, equal ones joined ("e_HI = e_II = 0.7").
std::string restitution_label(const FieldSet& fs) {
  static const char* kKeys[5] = {"host_host", "host_intruder", "intruder_intruder", "host_floor",
                                 "intruder_floor"};
  static const char* kShort[5] = {"HH", "HI", "II", "HF", "IF"};
  double e[5];
  for (int p = 0; p < 5; ++p) e[p] = fs.attr(std::string("restitution_") + kKeys[p], NAN);
  bool all = true;
  for (int p = 1; p < 5; ++p) all = all && e[p] == e[0];
  if (all) return "e = " + number(e[0]);
  std::string out;
  std::vector<bool> done(5, false);
  for (int p = 1; p < 5; ++p) {
    if (done[p] || e[p] == e[0]) continue;
    std::string part;
    for (int q = p; q < 5; ++q)
      if (!done[q] && e[q] == e[p]) {
        part += (part.empty() ? "e_" : " = e_") + std::string(kShort[q]);
        done[q] = true;
      }
    out += (out.empty() ? "" : ", ") + part + " = " + number(e[p]);
  }
  return out;
}

}  // namespace

std::string run_label(const FieldSet& fs, const FieldSet* other) {
  if (!fs.has_attr("restitution_host_host")) {
    // Fields written before the statistics recorded the physics (or hand-made ones): the host–intruder
    // restitution where some field carries it, else the folder name.
    if (fs.has_attr("restitution_host_intruder"))
      return "e = " + number(fs.attr("restitution_host_intruder", 0));
    std::filesystem::path p(fs.source());
    if (p.filename().empty()) p = p.parent_path();
    return p.filename().string();
  }
  std::string l = restitution_label(fs);
  if (other && other->has_attr("restitution_host_host")) {
    for (const auto& [key, name, unit] :
         {std::tuple{"gamma", "Γ", ""}, std::tuple{"frequency_hz", "f", " Hz"},
          std::tuple{"hosts", "hosts", ""}, std::tuple{"width_m", "W", " m"}})
      if (fs.attr(key, NAN) != other->attr(key, NAN))
        l += std::string(", ") + name + " = " + number(fs.attr(key, NAN)) + unit;
    if (l == restitution_label(*other))
      l += " (" + std::filesystem::path(fs.source()).filename().string() + ")";
  }
  return l;
}

std::string physics_label(const FieldSet& fs) {
  if (!fs.has_attr("restitution_host_host")) return "";
  char b[160];
  std::snprintf(b, sizeof b, "%s, Γ = %g, f = %g Hz, %g hosts, W = %g mm", restitution_label(fs).c_str(),
                fs.attr("gamma", NAN), fs.attr("frequency_hz", NAN), fs.attr("hosts", NAN),
                1e3 * fs.attr("width_m", NAN));
  std::string l = b;
  if (fs.has_attr("intruders")) {
    const int n = static_cast<int>(fs.attr("intruders", 0));
    l += ", " + std::to_string(n) + (n == 1 ? " intruder" : " intruders");
  }
  return l;
}

bool reduced_restitution(const FieldSet& fs) {
  return fs.attr("restitution_host_intruder", 0.9) < fs.attr("restitution_host_host", 0.9) - 1e-9;
}

bool bin_has_data(const Field& table, int bin) {
  const std::size_t n = table.axes[1].size();
  for (std::size_t k = 0; k < n; ++k)
    if (std::isfinite(table.value[bin * n + k])) return true;
  return false;
}

int default_bin(const FieldSet& fs, const Field& table) {
  if (table.axes.size() != 2 || table.axes[0].name != "bin")
    throw Error("field '" + table.name + "' has no bin axis");
  const double target = (fields::kDefaultBin + 0.5) * fs.attr("intruder_diameter_m", 6e-3, &table);
  const auto c = bin_centres(fs, table);
  int best = -1;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const int b = static_cast<int>(i);
    if (bin_has_data(table, b) && (best < 0 || std::fabs(c[i] - target) < std::fabs(c[best] - target)))
      best = b;
  }
  return best < 0 ? 0 : best;
}

void check_force_figure(const ForceFigureOptions& opt) {
  if (opt.width < 300 || opt.height < 200 || opt.width > 8000 || opt.height > 8000)
    throw Error("force figure size must be 300–8000 × 200–8000 px");
}

namespace {

// The bin's curves against phase (Fig 5): like with like, the MD force is the mean over each window (k−1, k];
// the EOS force drawn beside it is the average of its snapshots at k−1 and k over the same window
// (force_eos_window), where the run wrote it, else the snapshot at k. The variant over the rows of the
// intruder's height ± D/2, thinner.
std::vector<Curve> phase_curves(const FieldSet& run, const Field* md, const Field* eos, int bin) {
  const Field* eos_w = run.find("force_eos_window");
  const Field* rows_w = run.find("force_eos_rows_window");
  std::vector<Curve> curves;
  if (md)
    curves.push_back(phase_curve(*md, bin, kMd, true, "MD: host contacts, mean over (k−1, k], at k − ½"));
  if (eos_w)
    curves.push_back(phase_curve(*eos_w, bin, kEos, false, "EOS, Eq. (1), pixel beside: mean of k−1 and k"));
  else if (eos)
    curves.push_back(phase_curve(*eos, bin, kEos, false, "EOS: (P_left − P_right) × D, Eq. (1), at k"));
  if (rows_w && bin_has_data(*rows_w, bin)) {
    Curve r = phase_curve(*rows_w, bin, kEosRows, false, "EOS, P over the rows of the intruder ± D/2");
    r.width = 1.2f;
    r.err.clear();
    curves.push_back(std::move(r));
  }
  return curves;
}

// How often the EOS clip (not in the paper) fired at the pixels of this bin's force; empty without the count.
std::string clip_note(const FieldSet& run, int bin) {
  const Field* clip = run.find("eos_clip_fired");
  if (!clip || clip->axes.size() != 1 || bin >= static_cast<int>(clip->value.size())) return "";
  const double fired = clip->value[bin], total = run.attr("force_pixel_values_per_bin", NAN, clip);
  const double frac = run.attr("eos_clip", 0.95, clip);
  char b[160];
  if (fired == 0)
    std::snprintf(b, sizeof b,
                  "EOS clip n̄ ≤ %g n_c (not in the paper): never fired at this bin's force pixels", frac);
  else
    std::snprintf(b, sizeof b, "EOS clip n̄ ≤ %g n_c (not in the paper): fired at %g of %g force-pixel values",
                  frac, fired, total);
  return b;
}

int bin_or_refuse(const FieldSet& run, const Field& table, int asked) {
  const int nbins = static_cast<int>(table.axes[0].size());
  const int bin = asked >= 0 ? asked : default_bin(run, table);
  if (bin >= nbins)
    throw Error("--bin " + std::to_string(bin) + " is outside " + run.source() + " (bins 0–" +
                std::to_string(nbins - 1) + ")");
  if (!bin_has_data(table, bin)) {
    std::string have;
    for (int b = 0; b < nbins; ++b)
      if (bin_has_data(table, b)) have += (have.empty() ? "" : ", ") + std::to_string(b);
    throw Error("separation bin " + std::to_string(bin) + " of " + run.source() +
                " has no force values: the intruders were never at that separation while measuring; bins "
                "with data: " +
                (have.empty() ? "none (a longer run is needed)" : have));
  }
  return bin;
}

// The curves without their first point (bin 0).
std::vector<Curve> beyond_bin0(std::span<const Curve> curves) {
  std::vector<Curve> rest;
  for (const Curve& c : curves) {
    Curve r;
    if (c.y.size() > 1) {
      r.x.assign(c.x.begin() + 1, c.x.end());
      r.y.assign(c.y.begin() + 1, c.y.end());
      if (c.err.size() == c.y.size()) r.err.assign(c.err.begin() + 1, c.err.end());
    }
    rest.push_back(std::move(r));
  }
  return rest;
}

// The curves' bin-0 points outside [y0, y1]: where each curve leaves the range on its way to bin 1 (px on the
// inset's edge, for the break mark) and the note of their values.
struct OffScale {
  std::vector<Vec2f> marks;
  std::string note;
};
// A bin edge in D to two decimals ("0", not "-1.1e-16").
std::string edge_text(double d) {
  return format_number(std::round(d * 100) / 100 + 0.0, 3);
}

OffScale off_scale(const AxesSpec& in, std::span<const Curve> curves) {
  OffScale r;
  auto px_x = [&](double x) { return in.px.x + static_cast<float>((x - in.x0) / (in.x1 - in.x0)) * in.px.w; };
  std::string values;
  double lo = NAN, hi = NAN;
  for (const Curve& c : curves) {
    if (c.y.empty() || !std::isfinite(c.y[0]) || (c.y[0] <= in.y1 && c.y[0] >= in.y0)) continue;
    const bool up = c.y[0] > in.y1;
    const double edge = up ? in.y1 : in.y0;
    double x = c.x[0];
    if (c.y.size() > 1 && std::isfinite(c.y[1]) && c.y[1] <= in.y1 && c.y[1] >= in.y0)
      x += (edge - c.y[0]) / (c.y[1] - c.y[0]) * (c.x[1] - c.x[0]);
    r.marks.push_back({px_x(x), up ? in.px.y : in.px.bottom()});
    const double half = c.x.size() > 1 ? 0.5 * (c.x[1] - c.x[0]) : 0.5;
    lo = c.x[0] - half;
    hi = c.x[0] + half;
    std::string v = format_number(c.y[0], 2);
    if (c.err.size() == c.y.size() && std::isfinite(c.err[0])) v += " ± " + format_number(c.err[0], 1);
    if (curves.size() > 1) v = (c.dashed ? "dashed " : "solid ") + v;
    values += (values.empty() ? "" : ", ") + v;
  }
  if (!values.empty()) r.note = edge_text(lo) + "–" + edge_text(hi) + " D (touching) off scale: " + values;
  return r;
}

// The axis-break mark where a curve leaves the inset: a white gap between two slanted strokes across the
// edge.
void break_mark(Overlay& o, Vec2f at, float f) {
  const float a = 0.3f * f, b = 0.45f * f, g = 0.25f * f;
  const Vec2f gap[4] = {
      {at.x - a - g, at.y + b}, {at.x + a - g, at.y - b}, {at.x + a + g, at.y - b}, {at.x - a + g, at.y + b}};
  o.convex_filled_sharp(gap, Rgba::hex(0xffffff));
  o.line({at.x - a - g, at.y + b}, {at.x + a - g, at.y - b}, kInk, 1.2f);
  o.line({at.x - a + g, at.y + b}, {at.x + a + g, at.y - b}, kInk, 1.2f);
}

// The inset in `box`: force_md_mean against separation, the main plot's bin (centre_d ± ½, in D) shaded, its
// y range from the bins ≥ 1 (inset_y_range), bin 0 clipped with a break mark and its value in a note under
// the axis.
void draw_inset(Overlay& o, const Rect& box, std::span<const Curve> curves, double centre_d, float font,
                FigureLayout* layout) {
  o.rect_filled(box, Rgba::hex(0xffffff));
  o.rect(box, Rgba::hex(0xb0b0b0), 1);
  const float f2 = 0.8f * font;
  AxesSpec in;
  in.font = f2;
  double xlo = INFINITY, xhi = -INFINITY;
  for (const Curve& c : curves)
    for (double x : c.x) {
      xlo = std::min(xlo, x);
      xhi = std::max(xhi, x);
    }
  in.x0 = std::floor(xlo);
  in.x1 = std::ceil(xhi);
  if (!(in.x1 > in.x0)) in.x1 = in.x0 + 1;
  std::tie(in.y0, in.y1) = inset_y_range(curves, 0.12);
  // The title drawn here, not by draw_axes, a little higher: a break mark on the top edge stays clear of it.
  in.px = {std::round(box.x + 4.2f * f2), std::round(box.y + 2.2f * f2), std::round(box.w - 5.0f * f2),
           std::round(box.h - 5.0f * f2)};
  OffScale off = off_scale(in, curves);
  const TextStack note = stack_lines(o, {off.note}, 0.9f * f2, box.w - 1.0f * f2);
  in.px.h -= note.height();
  off = off_scale(in, curves);  // the marks on the shortened axes
  in.xlabel = "separation / D";
  // The separation bin of the main plot, shaded.
  const float bx0 = in.px.x + static_cast<float>((centre_d - 0.5 - in.x0) / (in.x1 - in.x0)) * in.px.w;
  const float bx1 = in.px.x + static_cast<float>((centre_d + 0.5 - in.x0) / (in.x1 - in.x0)) * in.px.w;
  o.rect_filled(in.px, Rgba::hex(0xffffff));
  o.rect_filled(
      {std::max(bx0, in.px.x), in.px.y, std::min(bx1, in.px.right()) - std::max(bx0, in.px.x), in.px.h},
      Rgba::hex(0xe8e8e8));
  const Vec2f ileg = legend_size(o, curves, f2);
  const Corner iorder[] = {Corner::top_right, Corner::bottom_right, Corner::top_left, Corner::bottom_left};
  in.legend_corner = emptiest_corner(in, curves, ileg, 0.4f * f2, iorder);
  // As on the main plot, the legend hides no data of the bins ≥ 1: the range widens until it is clear.
  make_room(in, beyond_bin0(curves), in.legend_corner, ileg, 0.4f * f2);
  off = off_scale(in, curves);
  draw_axes(o, in, curves);
  o.text({in.px.x, box.y + 0.3f * f2}, 1.1f * f2, "cycle average", kInk, Align::left, VAlign::top);
  for (const Vec2f& m : off.marks) break_mark(o, m, f2);
  draw_stack(o, {box.x + 0.5f * f2, in.px.bottom() + 2.85f * f2},
             stack_lines(o, {off.note}, note.size, box.w - 1.0f * f2), Rgba::hex(0x555555));
  if (layout) {
    layout->inset = in.px;
    layout->inset_y0 = in.y0;
    layout->inset_y1 = in.y1;
    layout->inset_off_scale = static_cast<int>(off.marks.size());
  }
}

}  // namespace

std::pair<double, double> inset_y_range(std::span<const Curve> curves, double pad) {
  // Bin 0 (separations below one bin: stacked or touching intruders) carries the intruders' direct contact,
  // ten times the force of the other bins in the paper's bed: in the range it flattens the curves the inset
  // is about (0.9 against 0.7 at 1–5 D) into the zero line.
  const std::vector<Curve> rest = beyond_bin0(curves);
  const bool data = std::any_of(rest.begin(), rest.end(), [](const Curve& c) {
    return std::any_of(c.y.begin(), c.y.end(), [](double v) { return std::isfinite(v); });
  });
  return data ? curves_y_range(rest, pad, true) : curves_y_range(curves, pad, true);
}

namespace {

// The title: whose force (both intruders' mean from layout 5 on, else the left one's), the separation (a held
// pair's distance, or the bin's range) and the run's label.
std::string force_title(const FieldSet& run, const FieldSet* other, const Field* md, const Field& table,
                        double centre) {
  const double d_int = run.attr("intruder_diameter_m", 6e-3, &table);
  char title[256];
  // Statistics of layout 5 measure both intruders (their mean); earlier ones the left intruder alone.
  const bool both = md && md->label.find("mean of both") != std::string::npos;
  const std::string label = run.label().empty() ? run_label(run, other) : run.label();
  const char* what = both ? "Force towards the other intruder" : "Force on the left intruder";
  // A held pair sits at one separation (intruders.held_separation), not across a bin.
  if (run.has_attr("held_separation_m"))
    std::snprintf(title, sizeof title, "%s (attraction > 0), held %.2g D apart,  %s", what,
                  run.attr("held_separation_m", NAN, &table) / d_int, label.c_str());
  else
    std::snprintf(title, sizeof title, "%s (attraction > 0), separation %.1f–%.1f D,  %s", what,
                  centre / d_int - 0.5, centre / d_int + 0.5, label.c_str());
  return title;
}

// The inset: cycle-averaged MD force against separation, for this run and the other one when given.
// Styles as the paper's (0.9 solid, 0.7 dashed) whichever run is this one; runs of the same restitutions:
// this one solid, the other dashed.
std::vector<Curve> inset_curves_of(const FieldSet& run, const FieldSet* other, double d_int) {
  std::vector<Curve> inset_curves;
  const bool run_dashed = other && reduced_restitution(run) && !reduced_restitution(*other);
  if (const Field* m = run.find("force_md_mean"))
    inset_curves.push_back(mean_curve(run, *m, d_int, run_dashed, other));
  if (other)
    inset_curves.push_back(
        mean_curve(*other, other->require("force_md_mean", "the inset"), d_int, !run_dashed, &run));
  return inset_curves;
}

}  // namespace

io::Image render_force_figure(Canvas& cv, const FieldSet& run, const FieldSet* other,
                              const ForceFigureOptions& opt, FigureLayout* layout) {
  const Field* md = run.find("force_md");
  const Field* eos = run.find("force_eos");
  if (!md && !eos) run.require("force_md", "the force figure (force_md or force_eos)");
  const Field& table = md ? *md : *eos;
  if (table.axes.size() != 2 || table.axes[0].name != "bin" || table.axes[1].name != "slice")
    throw Error("field '" + table.name + "' in " + run.source() + " is not a [bin, slice] table");
  const int bin = bin_or_refuse(run, table, opt.bin);
  check_force_figure(opt);
  const double d_int = run.attr("intruder_diameter_m", 6e-3, &table);
  const double centre = bin_centres(run, table)[bin];
  const std::vector<Curve> curves = phase_curves(run, md, eos, bin);
  const std::string note = clip_note(run, bin);

  const float font = opt.print.font(std::clamp(opt.width / 60.0f, 11.0f, 18.0f), kPlotFontPt);
  const PlotFrame frame =
      plot_frame(cv.overlay(), opt.width, opt.height, font, {note}, footer_lines(run, other));
  AxesSpec ax;
  ax.px = frame.axes;
  const int slices = static_cast<int>(table.axes[1].size());
  ax.x0 = 0;
  ax.x1 = slices;
  for (int k = 0; k <= slices; k += std::max(1, slices / 5)) ax.xticks.push_back(k);
  auto [y0, y1] = curves_y_range(curves, 0.1, true);
  ax.y0 = y0;
  ax.y1 = y1;
  ax.font = font;
  ax.xlabel = "phase slice k   (ωt = 2πk/" + std::to_string(slices) + ")";
  ax.ylabel = "force / intruder weight m_I g";
  ax.title = force_title(run, other, md, table, centre);

  const std::vector<Curve> inset_curves = inset_curves_of(run, other, d_int);

  cv.begin(opt.width, opt.height, Rgba::hex(0xffffff), opt.print.line());
  Overlay& o = cv.overlay();
  const Vec2f leg = legend_size(o, curves, font);
  const Corner order[] = {Corner::top_right, Corner::top_left, Corner::bottom_right, Corner::bottom_left};
  ax.legend_corner = emptiest_corner(ax, curves, leg, 0.5f * font, order);
  const Vec2f inset_size{std::round(0.40f * ax.px.w), std::round(0.42f * ax.px.h)};
  Corner ic = Corner::bottom_right;
  if (!inset_curves.empty()) {
    std::vector<Corner> free;
    for (Corner c : order)
      if (c != ax.legend_corner) free.push_back(c);
    ic = emptiest_corner(ax, curves, inset_size, 0.5f * font, free);
  }
  // Neither the legend nor the inset may hide data (the early attraction peak sat under the inset): widen the
  // y range until both boxes are clear; a widening for one box can only move data away from the other's edge
  // or toward it once, so a few passes settle.
  for (int pass = 0; pass < 4; ++pass) {
    bool changed = make_room(ax, curves, ax.legend_corner, leg, 0.5f * font);
    if (!inset_curves.empty()) changed = make_room(ax, curves, ic, inset_size, 0.5f * font) || changed;
    if (!changed) break;
  }
  draw_axes(o, ax, curves);
  draw_plot_notes(o, frame, opt.width, opt.height, layout);
  if (!inset_curves.empty())
    draw_inset(o, corner_box(ax.px, ic, inset_size, 0.5f * font), inset_curves, centre / d_int, font, layout);
  return cv.finish();
}

}  // namespace vb::render
