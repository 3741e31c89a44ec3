// The force on the left intruder against phase, with the cycle average against separation as an inset: the
// layout of the paper's Fig 5.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <tuple>

#include "core/error.hpp"
#include "core/field_names.hpp"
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

io::Image render_force_figure(Canvas& cv, const FieldSet& run, const FieldSet* other,
                              const ForceFigureOptions& opt) {
  const Field* md = run.find("force_md");
  const Field* eos = run.find("force_eos");
  if (!md && !eos) run.require("force_md", "the force figure (force_md or force_eos)");
  const Field& table = md ? *md : *eos;
  if (table.axes.size() != 2 || table.axes[0].name != "bin" || table.axes[1].name != "slice")
    throw Error("field '" + table.name + "' in " + run.source() + " is not a [bin, slice] table");
  const int nbins = static_cast<int>(table.axes[0].size());
  const int bin = opt.bin >= 0 ? opt.bin : default_bin(run, table);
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
  check_force_figure(opt);
  const double d_int = run.attr("intruder_diameter_m", 6e-3, &table);
  const double centre = bin_centres(run, table)[bin];

  // Like with like (Fig 5): the MD force is the mean over each window (k−1, k]; the EOS force drawn beside it
  // is the average of its snapshots at k−1 and k over the same window (force_eos_window), where the run wrote
  // it, else the snapshot at k. The variant over the rows of the intruder's height ± D/2, thinner.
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
  // How often the EOS clip (not in the paper) fired at the pixels of this bin's force.
  std::string clip_note;
  if (const Field* clip = run.find("eos_clip_fired");
      clip && clip->axes.size() == 1 && bin < static_cast<int>(clip->value.size())) {
    const double fired = clip->value[bin], total = run.attr("force_pixel_values_per_bin", NAN, clip);
    const double frac = run.attr("eos_clip", 0.95, clip);
    char b[160];
    if (fired == 0)
      std::snprintf(b, sizeof b,
                    "EOS clip n̄ ≤ %g n_c (not in the paper): never fired at this bin's force pixels", frac);
    else
      std::snprintf(b, sizeof b,
                    "EOS clip n̄ ≤ %g n_c (not in the paper): fired at %g of %g force-pixel values", frac,
                    fired, total);
    clip_note = b;
  }
  const float font = std::clamp(opt.width / 60.0f, 11.0f, 18.0f);
  AxesSpec ax;
  const float note_h = clip_note.empty() ? 0.0f : 1.1f * font;
  ax.px = {std::round(6.0f * font), std::round(2.6f * font), std::round(opt.width - 7.2f * font),
           std::round(opt.height - 6.4f * font - note_h)};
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
  char title[256];
  std::snprintf(title, sizeof title,
                "Force on the left intruder (attraction > 0), separation %.1f–%.1f D,  %s",
                centre / d_int - 0.5, centre / d_int + 0.5,
                (run.label().empty() ? run_label(run, other) : run.label()).c_str());
  ax.title = title;

  // The inset: cycle-averaged MD force against separation, for this run and the other one when given.
  // Styles as the paper's (0.9 solid, 0.7 dashed) whichever run is this one; runs of the same restitutions:
  // this one solid, the other dashed.
  std::vector<Curve> inset_curves;
  const bool run_dashed = other && reduced_restitution(run) && !reduced_restitution(*other);
  if (const Field* m = run.find("force_md_mean"))
    inset_curves.push_back(mean_curve(run, *m, d_int, run_dashed, other));
  if (other)
    inset_curves.push_back(
        mean_curve(*other, other->require("force_md_mean", "the inset"), d_int, !run_dashed, &run));

  cv.begin(opt.width, opt.height, Rgba::hex(0xffffff));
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
  if (!clip_note.empty())
    o.text({ax.px.x, ax.px.bottom() + 3.0f * font}, 0.8f * font, clip_note, Rgba::hex(0x555555), Align::left,
           VAlign::top);

  if (!inset_curves.empty()) {
    const Rect box = corner_box(ax.px, ic, inset_size, 0.5f * font);
    o.rect_filled(box, Rgba::hex(0xffffff));
    o.rect(box, Rgba::hex(0xb0b0b0), 1);
    const float f2 = 0.8f * font;
    AxesSpec in;
    in.font = f2;
    in.px = {std::round(box.x + 4.2f * f2), std::round(box.y + 1.8f * f2), std::round(box.w - 5.0f * f2),
             std::round(box.h - 4.6f * f2)};
    double xlo = INFINITY, xhi = -INFINITY;
    for (const Curve& c : inset_curves)
      for (double x : c.x) {
        xlo = std::min(xlo, x);
        xhi = std::max(xhi, x);
      }
    in.x0 = std::floor(xlo);
    in.x1 = std::ceil(xhi);
    if (!(in.x1 > in.x0)) in.x1 = in.x0 + 1;
    auto [iy0, iy1] = curves_y_range(inset_curves, 0.12, true);
    in.y0 = iy0;
    in.y1 = iy1;
    in.xlabel = "separation / D";
    in.title = "cycle average";
    in.background = true;
    in.legend_corner = Corner::top_right;
    // The separation bin of the main plot, shaded.
    const float bx0 =
        in.px.x + static_cast<float>((centre / d_int - 0.5 - in.x0) / (in.x1 - in.x0)) * in.px.w;
    const float bx1 =
        in.px.x + static_cast<float>((centre / d_int + 0.5 - in.x0) / (in.x1 - in.x0)) * in.px.w;
    o.rect_filled(in.px, Rgba::hex(0xffffff));
    in.background = false;
    o.rect_filled(
        {std::max(bx0, in.px.x), in.px.y, std::min(bx1, in.px.right()) - std::max(bx0, in.px.x), in.px.h},
        Rgba::hex(0xe8e8e8));
    const Vec2f ileg = legend_size(o, inset_curves, f2);
    const Corner iorder[] = {Corner::top_right, Corner::bottom_right, Corner::top_left, Corner::bottom_left};
    in.legend_corner = emptiest_corner(in, inset_curves, ileg, 0.4f * f2, iorder);
    draw_axes(o, in, inset_curves);
  }
  return cv.finish();
}

}  // namespace vb::render
