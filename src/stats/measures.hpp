#pragma once
// The paper's own measures, derived from the Fields of an analysis (no accumulators): they read the maps,
// series and tables analyse() made and add Fields and Scalars beside them. analyse() calls add_paper_measures
// last.
//
//   the reference (n0_z, k0_z): shock_z, shock_prominence, shock_significance, bed_surface_z [slice], the
//                                    shock front by the rule of eos.hpp (shock_front)
//   two intruders (per bin with maps):
//     force_eos_window [bin, slice]  the EOS force averaged over the MD force's window (k−1, k]: the
//     trapezoid
//                                    ½ (F_EOS(k−1) + F_EOS(k)), mean phase k − ½ like force_md (Fig 5, like
//                                    with like); error ½ √(σ²(k−1) + σ²(k)) (slices taken as independent)
//     force_eos_rows [bin, slice]    Eq. (1) with P averaged over the pixels of the rows whose centres lie
//     within
//                                    D/2 of the left intruder's mean height (one column per side, the paper's
//                                    pixel column), a variant with less variance; force_eos_rows_window its
//                                    trapezoid, force_eos_rows_mean [bin] its cycle average
//     eos_clip_fired, eos_clip_fired_rows [bin]  how many force-pixel values (slice × side × row) had n̄ above
//                                    the clip eos_clip · n_c (the clip is not in the paper); scalars of the
//                                    same names count all bins, with the number of force-pixel values as
//                                    `samples`
//     dk2_between, dk2_outside [bin, slice]  ΔK₂ averaged over the pixels between the intruders and over
//     equal
//                                    widths outside them, in the rows of the left intruder's mean height ±
//                                    D/2; dk2_contrast = between − outside (from K̄₂ alone: the reference
//                                    cancels)
//   one intruder, from the band fields (dband1_rel [slice, x], dband1_rel_mean [x]):
//     halo_band_depletion [slice] and scalar   Δn₁/n̄₀ next to the intruder: the mean over the columns whose
//                                    pixels lie entirely between the contact distance (D + d)/2 and one D
//                                    further, both sides (the ring's radii, but in the rows the intruder
//                                    occupies; halo_depth keeps the ring)
//     halo_band_range (scalar, m)    the horizontal range of the depletion: where the cycle-averaged profile,
//                                    both sides averaged, first crosses zero going out from the contact
//                                    distance (linear between the two columns around the crossing)
//     halo_band_excess [slice] and scalar  mean Δn₁/n̄₀ over 3 D < |x| ≤ 6 D ("a slight excess in density
//                                    further away": beyond the paper's range of about three diameters)
// Errors of means over pixels add the pixels' errors in quadrature (pixels taken as independent; neighbouring
// pixels are positively correlated, so these errors are somewhat optimistic).
#include "stats/analysis.hpp"
#include "stats/config.hpp"

namespace vb::stats {

void add_paper_measures(Analysis& a, const Config& c);

// Columns of a relative frame [lo, hi] (m, the pixel's extent) that lie entirely inside; for tests and
// claims.
std::vector<int> columns_within(const Config& c, double lo, double hi);

}  // namespace vb::stats
