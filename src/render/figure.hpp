#pragma once
// The paper's figures from saved Fields (no simulation): rows of phase-slice maps like Figs 1–4, and the
// force against phase with its inset like Fig 5. Same Fields and options → the same pixels.
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "io/png.hpp"
#include "render/canvas.hpp"
#include "render/field_set.hpp"
#include "render/footer.hpp"
#include "render/plot.hpp"

namespace vb::render {

enum class Toggle { automatic, on, off };

// How a figure's sizes follow from its width. dpi 0: a screen figure, its font following its width in px
// (clamped; every figure's layout before print sizes). dpi > 0: a print figure, its base font `pt` points
// (pt × dpi/72 px, whatever the width) and its lines dpi/96 px per screen px (a screen px taken as CSS's
// 1/96 in: a 1 px frame becomes ¾ pt), so that it reads the same printed at any width.
struct PrintScale {
  int dpi = 0;
  float font(float screen_px, float pt) const {
    return dpi > 0 ? pt * static_cast<float>(dpi) / 72 : screen_px;
  }
  float line() const { return dpi > 0 ? static_cast<float>(dpi) / 96 : 1.0f; }
};
// The base fonts of print figures (pt): the maps' panel titles and axis labels (ticks 0.85 of it), the plots'
// tick labels (axis labels 1.1 of it): 7–9 pt text, as journals ask for.
inline constexpr float kMapFontPt = 8.5f, kPlotFontPt = 7.5f;

struct MapFigureOptions {
  std::string field = "dn1";
  std::vector<int> slices = {0, 4, 8, 12, 16};
  int width = 1500;                    // px; the height follows from the data's aspect (square data pixels)
  int layers = 15;                     // height shown, in host diameters above the grid's lowest edge
  double margin_d = 3.5;               // shown beyond the intruder(s) on each side, in intruder diameters
  std::optional<ColormapId> colormap;  // default: coolwarm for Δ fields, viridis otherwise
  std::optional<double> limit;         // |limit| of a diverging map or the top of a sequential one
  bool smooth = false;                 // bilinear between pixel centres instead of the paper's pixels
  Toggle arrows = Toggle::automatic;   // shock-front arrows; automatic: on for K fields when shock_z exists
  PrintScale print;
};

// Every figure ends in the footer of its run's statistics (footer_lines); `layout`, when given, gets where
// its parts went (FigureLayout).
io::Image render_map_figure(Canvas& c, const FieldSet& fields, const MapFigureOptions& opt,
                            FigureLayout* layout = nullptr);
// Where render_map_figure draws its data panels, one View per slice of `opt.slices` (px and the window in m),
// with the same checks; e.g. for where an intruder's disk lands.
std::vector<View> map_figure_panels(const FieldSet& fields, const MapFigureOptions& opt);
// The map figure's layout model (pure: no GL), after the checks every map figure makes: the window shown (m),
// the panels (px, one per slice of opt.slices), the font and spacing, the ticks (mm) and axis texts; the
// colour map, limits and whether shock arrows are drawn once colour_map_figure has set them.
struct MapFigureModel {
  const Field* field = nullptr;
  double x0 = 0, x1 = 0, z0 = 0, z1 = 0;  // m, the window
  float font = 0, left = 0, gap = 0, top = 0, pw = 0, ph = 0;
  std::vector<View> panels;
  std::vector<double> x_ticks, z_ticks;  // mm
  int x_decimals = 0, z_decimals = 0;
  std::string x_label, bin_text;  // bin_text: the separation bin of a two-intruder map, else empty
  ColormapId colormap = ColormapId::viridis;
  Limits limits{0, 1};
  bool arrows = false;
};
MapFigureModel map_figure_model(const FieldSet& fields, const MapFigureOptions& opt);
// The colour map (the quantity's policy unless opt.colormap), the limits over every shown pixel of every
// shown slice (render::map_limits), and whether the shock arrows are drawn.
void colour_map_figure(MapFigureModel& m, const FieldSet& fields, const MapFigureOptions& opt);
// What render_map_figure refuses before it looks at any field: the width (200–8000 px), no slices, panels too
// narrow for their number. Throws vb::Error saying which and what to change.
void check_map_figure(const MapFigureOptions& opt);

struct ForceFigureOptions {
  int bin = -1;  // separation bin; −1: default_bin()
  int width = 900, height = 600;
  PrintScale print;
};

// force_md and force_eos [bin, slice] of `run` against phase; the inset shows force_md_mean [bin] of `run`
// and, when given, of `other` (the e = 0.9 and e = 0.7 runs), its y range set by the bins ≥ 1 with data
// (inset_y_range): bin 0, stacked or touching intruders, is drawn clipped with a break mark and its value
// noted.
io::Image render_force_figure(Canvas& c, const FieldSet& run, const FieldSet* other,
                              const ForceFigureOptions& opt, FigureLayout* layout = nullptr);
// The inset's y range over curves of force_md_mean against separation (point i = bin i): the points of
// bins ≥ 1 with their error bands, zero included, padded by `pad` of the span; every point where bins ≥ 1
// hold none.
std::pair<double, double> inset_y_range(std::span<const Curve> curves, double pad);
// The force figure's size limits (300–8000 × 200–8000 px), before any field is read.
void check_force_figure(const ForceFigureOptions& opt);

// The held-pair curve (issue 24, figure_sweep.cpp): one series per restitution, its held runs (one per
// separation, each with force_md_mean of one bin and the attribute held_separation_m) and optionally the free
// pair's run of the same physics (force_md_mean [bin]).
struct SweepSeries {
  std::vector<FieldSet> held;
  const FieldSet* free = nullptr;
  std::string label;  // empty: run_label
};
struct SweepFigureOptions {
  int width = 900, height = 600;
};
void check_sweep_figure(const SweepFigureOptions& opt);
io::Image render_sweep_figure(Canvas& c, std::span<const SweepSeries> series, const SweepFigureOptions& opt,
                              FigureLayout* layout = nullptr);

struct ClusterFigureOptions {
  int width = 900, height = 600;
  PrintScale print;
};
// cluster_sizes [size] of `run` (and of `other`, the other restitution system, when given) against cluster
// size.
io::Image render_cluster_figure(Canvas& c, const FieldSet& run, const FieldSet* other,
                                const ClusterFigureOptions& opt, FigureLayout* layout = nullptr);
void check_cluster_figure(const ClusterFigureOptions& opt);

// The companion panels (laid out as the force figure).
struct PanelFigureOptions {
  int width = 900, height = 600;
  double reach_d = 8;  // the halo profile's |x| range, in intruder diameters (at least contact + 1 D)
  PrintScale print;
};
// dband1_rel_mean [x] (Δn₁/n̄₀ in the rows within D/2 of the intruder's height, cycle-averaged) against |x|/D,
// both sides drawn (right solid, left dashed and mirrored), with its error band, the zero line, the contact
// distance (D + d)/2 marked and the columns inside it left out, and a caption of the run's physics and
// measured time. Refuses fields without dband1_rel_mean, or whose `intruders` attribute is not 1.
io::Image render_halo_profile_figure(Canvas& c, const FieldSet& run, const PanelFigureOptions& opt,
                                     FigureLayout* layout = nullptr);
// separation_time [bin] (else separation_hist [separation]) as the share of the measured time per bin, with
// its errors, against two non-interacting intruders placed uniformly in the periodic bed (share
// (hi − lo)/(W/2) per bin, W from width_m; the last bin ends at W/2). Refuses fields without either, without
// width_m, or whose `intruders` attribute is not 2.
io::Image render_separation_figure(Canvas& c, const FieldSet& run, const PanelFigureOptions& opt,
                                   FigureLayout* layout = nullptr);
// The panels' size limits (300–8000 × 200–8000 px), before any field is read.
void check_panel_figure(const PanelFigureOptions& opt);

// "ωt = 0.4π": the phase of slice k of `slices`.
std::string phase_text(int k, int slices);
// The intruder heights [slice] of a map's frame (intruder_z, or intruder_z_b<K> of a two-intruder bin), or
// null.
const Field* intruder_heights(const FieldSet& fields, const Field& map);
// The right intruder's heights [slice] of a two-intruder bin's map: intruder_z2_b<K> where the run wrote it,
// else the left one's (intruder_heights: fields from before the right height was recorded); null for other
// maps or without heights.
const Field* right_intruder_heights(const FieldSet& fields, const Field& map);
// Where a two-intruder map draws its right intruder (m from the left one): the bin's centre; 0 for other
// maps.
double right_intruder_x(const FieldSet& fields, const Field& map);
// The pixels [z][x] of slice k of a map that the intruder(s) occupy (1): within the intruders' reach (the
// pixel nearer than (D + d)/2 to the left one's centre column, or to anywhere in the right one's bin), where
// the run's density in the same frame (n1, n2_b<K>) is more than 10 % below the reference n̄₀(z): the intruder
// covers the pixel more than a tenth of the time (twice the depth of the paper's halo, which is never
// masked), joined side by side to the pixels at its mean height in its own columns (each intruder its own:
// right_intruder_heights). Without n1/n2_b<K> and n0_z: the pixels within (D + d)/2 + a pixel of the drawn
// intruders. Figures mask them; colour scales leave
// them out.
std::vector<char> occupied_pixels(const FieldSet& fields, const Field& map, int slice);
// The values of `slices` of a map inside [x0, x1] × [z0, z1] (m) that a colour scale should span: the pixels
// the intruders occupy are left out (their large |Δn|, |ΔK| would set the scale and wash out the halo).
std::vector<double> shown_values(const FieldSet& fields, const Field& map, const std::vector<int>& slices,
                                 double x0, double x1, double z0, double z1);
// The shock front to mark at slice k: true with its height and error where shock_significance reaches its
// significance_threshold attribute (stats/eos.hpp, the rule); false where it does not or the fields are
// missing.
bool shock_shown(const FieldSet& fields, int slice, double* z, double* error);

// Of the bins of a [bin, slice] table that hold data, the one whose centre is nearest 3.5 intruder diameters
// (the paper's 3–4 D); its bin axis holds bin numbers of width bin_width_m, or centres in metres.
int default_bin(const FieldSet& fields, const Field& table);
bool bin_has_data(const Field& table, int bin);
// How legends name a run, from its physics attributes (the statistics write them on every field): "e = 0.9"
// when all five restitutions agree, else the ones that differ from host–host ("e_HI = e_II = 0.7"); with
// `other`, also Γ and the bed where the two runs differ. The folder name when the attributes are missing.
std::string run_label(const FieldSet& fields, const FieldSet* other = nullptr);
// One line of the run's physics for a figure caption ("e = 0.9, Γ = 3.6, f = 30 Hz, 1000 hosts, W = 200 mm,
// 1 intruder"); empty without the attributes.
std::string physics_label(const FieldSet& fields);
// Whether a run is the paper's e = 0.7 system (host–intruder restitution below host–host): drawn dashed in
// the inset, as in the paper.
bool reduced_restitution(const FieldSet& fields);

}  // namespace vb::render
