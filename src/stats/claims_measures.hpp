#pragma once
// The numbers the paper's claims derive from the analysed fields (claims_paper.cpp poses the rules on them):
// the halo against the run's own far field, the pair force's curve over the separations the pair visits, the
// Γ = 6 waveform against the Γ = 3.6 one. Pure functions of a Field's values, so a caller that recomputes
// them on each block replica of the fields gets their errors with every covariance; the errors they return
// themselves are the fallback for fields without replicas: linear numbers propagate the entries' errors
// (entries taken as independent), nonlinear ones (a zero crossing, a lag, a slope) redraw every entry from
// its error and take the spread of the number (redrawn_error).
#include <cstddef>
#include <functional>
#include <vector>

#include "core/field.hpp"
#include "stats/claims.hpp"

namespace vb::stats {

// Values with independent errors: one row of a field (the whole of a 1-D one).
struct Series {
  std::vector<double> value, error;
  std::size_t size() const { return value.size(); }
};
// Row `r` of the outer axis of a 2-D field, or the whole of a 1-D field (r = 0); empty when out of range.
Series row_of(const Field& f, std::size_t r);

// The spread of `f` over `draws` redrawings of every entry of `in` from N(value, error²) (a fixed seed: the
// same inputs give the same error): half its central 68 % interval, the standard deviation where `f` is
// normal and robust where it has long tails (a ratio, a crossing). Entries without a finite positive error
// stay fixed. NaN when fewer than half the draws give a finite number.
double redrawn_error(const std::vector<Series>& in,
                     const std::function<double(const std::vector<Series>&)>& f, int draws = 400);

// Mean of entries `idx` (errors in quadrature); NaN when idx is empty or an entry is not finite.
Number mean_of(const Series& s, const std::vector<std::size_t>& idx);
// Cyclic window mean of entries k0 … k1 (indices taken modulo the size).
Number window_mean(const Series& s, int k0, int k1);

// --- Fig 1: the band through the intruder's rows, x relative to the intruder (the last axis, pixel centres,
// x = 0 the intruder's column). The pixel width is the field's pixel_m attribute (else the axis spacing).
double pixel_of(const Field& f);
// Columns whose pixels lie wholly at lo ≤ |x| ≤ hi (m), both sides.
std::vector<std::size_t> columns_at(const Field& f, double lo, double hi);
// The far field: the columns wholly beyond `from` (m) out to W/2 (every column the axis holds past it).
std::vector<std::size_t> far_columns(const Field& f, double from);
// Mean over `cols` minus the mean over `ref` (disjoint columns: errors in quadrature).
Number contrast(const Series& s, const std::vector<std::size_t>& cols, const std::vector<std::size_t>& ref);
// Where the profile, both sides averaged, minus the far-field mean first crosses zero going out from the
// first column wholly beyond `contact` (m): linear between the two columns around the crossing; NaN when the
// first column is not below the far field or no crossing lies within W/2. Error redrawn.
Number depletion_range(const Field& profile, double contact, double far_from);
// The deepest column (both sides averaged) beyond `contact` against the far field.
Number deepest_contrast(const Field& profile, double contact, double far_from);

// --- The pair force against separation ([bin] fields of bin width D; bin 0: stacked or touching intruders).
// Bins b ≥ 1 whose force has an error (a bin seen in fewer than two blocks has none). Chosen by the errors
// alone, so a block replica of the field (new values, the same errors) keeps the same bins.
std::vector<std::size_t> visited_bins(const Field& force_mean);
// The curve's occupancy-weighted mean over the visited bins: Σ w_b F_b / Σ w_b with w_b the fraction of time
// the pair spent in bin b (separation_time; equal weights when it is missing); weights taken as exact.
Number curve_mean(const Field& force_mean, const Field* occupancy);
// The fraction of time the pair spends 1–(1 + bins) D apart over that of a uniformly placed pair on the
// periodic bed ((bins · D) / (W/2)): above 1 the pair stays together, below 1 it keeps apart.
Number bunching(const Field& occupancy, double width, double intruder_diameter, int bins = 4);

// --- Waveforms over the cycle (the MD force of one bin, one value per window).
// The matched filter of `f` against the template `t`: the cyclic lag L (windows) maximising the
// cross-correlation of the mean-removed waveforms, refined by a parabola through its three highest lags
// (lag > 0: `f` later than `t`), and the strength s = Σ f(k) t(k − L) / Σ (t(k)² − σ_t(k)²) at the integer
// lag (1 = the same pulse, noise in the template taken out of the denominator). Errors redrawn unless
// `errors` is false (a caller that redraws around it).
struct Matched {
  Number lag, strength;
  int shift = 0;  // the integer lag the strength uses
};
Matched matched_filter(const Series& f, const Series& t, bool errors = true);

}  // namespace vb::stats
