// The paper's claims (../shared/seeds/000_fdbf8c5bfb2d6ec4.txt), each with its sentence, its rule and the
// function that applies the rule; a compound sentence is one claim per clause. The rules read the paper's
// words: "about / around X" is a factor of two either way of X; "no (significant) X" is X below half of what
// the all-0.9 system shows; "early" and "later" in the cycle are the phases of Fig 4's panels (b) k = 4 and
// (c) k = 8, ± 2 slices; the two-intruder numbers at one separation are those of the paper's 3–4 D (bin 3),
// a statement about the curve against separation is judged over the bins the pair visits (bin 0, stacked or
// touching intruders, left out). Density around one intruder is measured against the same run's far field
// (the columns wholly beyond 6 D, out to W/2): the intruder's area raises the bed, so n̄₀ is not the level the
// halo departs from (the n̄₀-referenced numbers are reported beside). Every number is computed from the
// fields' values (claims_measures.hpp), so its error can come from the fields' block replicas.
#include <map>
#include <utility>

#include "stats/claims.hpp"
#include "stats/claims_paper_rules.hpp"

namespace vb::stats {
namespace {

System sys(int intruders, double e, double gamma = 3.6, bool is_deep = false) {
  System s;
  s.intruders = intruders;
  s.e = e;
  s.gamma = gamma;
  s.deep = is_deep;
  return s;
}
System bed() {
  System s;
  s.bed_only = true;
  return s;
}

// The second measurement (issue 24): every claim about the force at 3–4 D again on held pairs 3.5 D apart,
// the same rule and the same thresholds, its systems the held pairs of the same physics. A held pair's only
// bin is 3–4 D, so a rule over the bins 1–5 D reads that one.
std::vector<Claim> with_held(std::vector<Claim> claims) {
  static const std::map<std::string, std::string> kHeldPreset = {
      {"paper-two", "held-pair"}, {"paper-two-e07", "held-pair-e07"}, {"gamma6", "gamma6-held"}};
  static const std::pair<const char*, const char*> kIds[] = {
      {"fig5_early_attraction", "fig5_early_attraction_held"},
      {"fig5_late_repulsion", "fig5_late_repulsion_held"},
      {"fig5_shape", "fig5_shape_held"},
      {"fig5_scale", "fig5_scale_held"},
      {"e07_early_weaker", "e07_early_weaker_held"},
      {"e07_repulsion_stronger", "e07_repulsion_stronger_held"},
      {"e07_net_shift", "e07_net_shift_held"},
      {"gamma6_weaker", "gamma6_weaker_held"},
      {"gamma6_later", "gamma6_later_held"},
      {"gamma6_attraction", "gamma6_attraction_held"}};
  const std::size_t n = claims.size();
  for (const auto& [id, held] : kIds)
    for (std::size_t i = 0; i < n; ++i) {
      if (claims[i].id != id) continue;
      Claim c = claims[i];
      c.id = held;
      c.rule = "second measurement, held pairs 3.5 D apart (intruders.held_separation = 21 mm): " + c.rule;
      for (System& s : c.systems) s.held = true;
      for (std::string& p : c.presets) p = kHeldPreset.at(p);
      claims.push_back(std::move(c));
    }
  return claims;
}

using V = std::vector<std::string>;
// The fields the rules read, and the sentences several claims share.
const V md{"force_md"}, curve_fields{"force_md_mean", "separation_time"},
    band{"dband1_rel", "dband1_rel_mean"}, band_mean{"dband1_rel_mean"},
    eos{"force_md", "force_eos", "force_eos_window", "force_eos_rows", "force_eos_rows_window"};
const char* const kHalo =
    "around the intruder (shown as a dark blob) there is a slight decrease in the density (of "
    "around 5%) which is shown as a light halo which persists throughout the cycle";
const char* const kFar =
    "the far field is the mean Δn₁/n̄₀ over the columns wholly beyond 6 D from the intruder out to W/2, in "
    "the "
    "same rows and slice";
const char* const kNext =
    "the band next to the intruder is the mean over the columns wholly between the contact distance (D + "
    "d)/2 "
    "and one D further, both sides, in the rows the intruder occupies (dband1_rel)";

// Fig 1: the halo around one intruder.
std::vector<Claim> one_intruder_claims() {
  return {
      {"fig1_depletion",
       "Fig 1",
       kHalo,
       std::string(
           "\"a depletion that persists through the cycle\": the band next to the intruder minus the far "
           "field below zero at every phase slice (each by 2σ; one slice above it by 3σ, the bar for "
           "twenty looks, contradicts); ") +
           kNext + "; " + kFar +
           "; the n̄₀-referenced band and the far field's offset from n̄₀ are reported beside",
       {sys(1, 0.9)},
       {"paper-one"},
       {band},
       rules::fig1_depletion},
      {"fig1_depletion_size",
       "Fig 1",
       kHalo,
       std::string("\"of around 5 %\": the cycle-averaged band next to the intruder minus the far field (the "
                   "measure: a band mean, from dband1_rel_mean) within a factor of two of the paper's −5 % "
                   "(−10 % … −2.5 %); reported beside the paper's reading with the factor between them, the "
                   "deepest column against the far field and the n̄₀-referenced band; ") +
           kNext + "; " + kFar,
       {sys(1, 0.9)},
       {"paper-one"},
       {band_mean},
       rules::fig1_depletion_size},
      {"fig1_range",
       "Fig 1",
       "The horizontal range of the decrease is about three intruder diameters.",
       std::string(
           "where the cycle-averaged Δn₁/n̄₀ in the intruder's rows (both sides averaged) minus the far "
           "field first crosses zero going out from the first column wholly beyond the contact distance "
           "(linear between the two columns around it), within a factor of two of 3 D (1.5 … 6 D); a "
           "prerequisite: the band next to the intruder is below the far field (by 2σ), else the range "
           "is not judged; ") +
           kFar + "; halo_band_range (against n̄₀) is reported beside",
       {sys(1, 0.9)},
       {"paper-one"},
       {band_mean},
       rules::fig1_range},
      {"fig1_excess",
       "Fig 1",
       "leading to a decrease in density close to the intruder and a slight excess in density further away, "
       "as "
       "shown in Fig. 1",
       std::string(
           "the cycle-averaged Δn₁/n̄₀ in the intruder's rows over the columns wholly within 3 D … 6 D "
           "(beyond the paper's range of about three diameters, up to twice it) minus the far field, "
           "positive; ") +
           kFar + "; the 3–6 D band against n̄₀ and the far field's offset are reported beside",
       {sys(1, 0.9)},
       {"paper-one"},
       {band_mean},
       rules::fig1_excess},
  };
}

// Figs 2–4: the shock front and its merging.
std::vector<Claim> shock_claims() {
  return {
      {"shock_front",
       "Figs 2, 4",
       "The arrows in the first three panels indicate the vertical height of the shock wave, defined by the "
       "position of the maximum of −dK̄₀/dz.",
       "on the no-intruder reference of the paper's bed (any run with it): a significant front (a peak of "
       "−dK̄₀/dz inside the bed with prominence ≥ 3σ, stats/eos.hpp) at k = 0, 4 and 8, none of them missing",
       {bed()},
       {"paper-one"},
       {{"shock_z", "shock_prominence", "shock_significance"}},
       rules::shock_front},
      {"shock_rising",
       "Figs 2, 4",
       "In Fig. 4(b) the negative part of ΔK₂ travels upward … The positions of the arrows are correlated "
       "with "
       "the dark region passing the intruder.",
       "the front's height (shock_z) rising from k = 0 to 4 and from 4 to 8 (2σ each)",
       {bed()},
       {"paper-one"},
       {{"shock_z"}},
       rules::shock_rising},
      {"shock_dissipated",
       "Figs 2, 4",
       "By a phase of k=12 the shock wave has largely dissipated.",
       "the front's prominence at k = 12 below half that at k = 8 (no peak counts as zero)",
       {bed()},
       {"paper-one"},
       {{"shock_prominence"}},
       rules::shock_dissipated},
      {"fig3_merge",
       "Fig 3",
       "The low density regions around each intruder merge and create a larger low density area.",
       "gap_contrast_mean at 3–4 D: hosts per pixel area between the intruders minus just outside them (same "
       "widths, the band of their mean height ± D/2, instantaneous positions), cycle-averaged, negative",
       {sys(2, 0.9)},
       {"paper-two"},
       {{"gap_contrast_mean"}},
       rules::fig3_merge},
  };
}

// Fig 4: the kinetic energy between the pair.
std::vector<Claim> pair_map_claims() {
  return {
      {"fig4b_more_negative",
       "Fig 4",
       "In Fig. 4(b) the negative part of ΔK₂ travels upward and has just passed the intruders … The value "
       "of "
       "ΔK₂ is more negative between the intruders than outside.",
       "at 3–4 D, at Fig 4(b)'s k = 4: ΔK₂ between the intruders minus just outside them (gap_k_contrast: "
       "per sample the hosts' ½ m v_x² per pixel area between x_L + D/2 and x_R − D/2 minus in "
       "regions of the same width outside, in the band of the pair's instantaneous mean height ± "
       "D/2; its error from its own blocks) negative; the maps' contrast in the rows of the left intruder's "
       "mean height ± D/2 "
       "(dk2_contrast, errors propagated) and ΔK₂ between (gap_dk_between where the run has it, and "
       "dk2_between) reported beside; statistics without "
       "the K gap (before layout 7) are judged on dk2_contrast",
       {sys(2, 0.9)},
       {"paper-two"},
       {{"dk2_contrast", "dk2_between"}},
       rules::fig4b_more_negative},
      {"fig4c_positive",
       "Fig 4",
       "In Fig. 4(c) the value of ΔK₂ is positive between the intruders",
       "at 3–4 D, at Fig 4(c)'s k = 8: ΔK₂ between the intruders positive (gap_dk_between: per sample the "
       "hosts' ½ m v_x² per pixel area between them, in the band of the pair's instantaneous mean height ± "
       "D/2, less the reference's K̄₀ over the rows that band covered; its error from its own blocks and "
       "the reference's); the maps' dk2_between (rows of the left intruder's mean height ± D/2, errors "
       "propagated) reported beside; statistics without the K gap (before layout 7) are judged on "
       "dk2_between",
       {sys(2, 0.9)},
       {"paper-two"},
       {{"dk2_between"}},
       rules::fig4c_positive},
      {"fig4c_more_positive",
       "Fig 4",
       "and more positive than it is outside.",
       "at 3–4 D, at k = 8: ΔK₂ between minus just outside the intruders (gap_k_contrast, the same band and "
       "regions as fig4b_more_negative, its error from its own blocks) positive; the maps' dk2_contrast "
       "(errors propagated) and ΔK₂ outside (gap_dk_outside where the run has it, and dk2_outside) "
       "reported beside; statistics without the K gap "
       "(before layout 7) are judged on dk2_contrast",
       {sys(2, 0.9)},
       {"paper-two"},
       {{"dk2_contrast", "dk2_outside"}},
       rules::fig4c_more_positive},
  };
}

// Fig 5 and its inset: the force between the pair against phase and separation.
std::vector<Claim> force_claims() {
  return {
      {"fig5_early_attraction",
       "Fig 5",
       "there is both attraction and repulsion during the cycle … a gradient in kinetic energy which leads "
       "to "
       "attraction early in the cycle",
       "the MD force at 3–4 D averaged over the windows (k−1, k] whose mean phase lies around Fig 4(b)'s k = "
       "4 "
       "(2 … 6 slices: k = 3 … 6) positive",
       {sys(2, 0.9)},
       {"paper-two"},
       {md},
       rules::fig5_early_attraction},
      {"fig5_late_repulsion",
       "Fig 5",
       "and repulsion later on",
       "the MD force at 3–4 D averaged over the windows around Fig 4(c)'s k = 8 (6 … 10 slices: k = 7 … 10) "
       "negative",
       {sys(2, 0.9)},
       {"paper-two"},
       {md},
       rules::fig5_late_repulsion},
      {"fig5_shape",
       "Fig 5",
       "The agreement is remarkably good, given the approximate nature of the pressure calculation.",
       "the shape: Pearson's r over the 20 windows between the MD force at 3–4 D and the EOS force averaged "
       "over "
       "the same windows, at the paper's pixel (force_eos_window: the column just beside the intruder at its "
       "height) above 0.5 (the paper's \"remarkably good\" read as r ≈ 0.9); r at the other reasonable pixel "
       "(force_eos_rows_window: that column over the intruder's rows ± D/2) and the spread reported; a "
       "prerequisite: the two pixels' r within ± 0.5 of each other, else the agreement depends on the pixel "
       "and "
       "is not judged; errors redrawn from the MD windows and the EOS snapshots the windows share",
       {sys(2, 0.9)},
       {"paper-two"},
       {eos},
       [](const ClaimInput& in, ClaimResult& r) { rules::fig5_agreement(in, r, true); }},
      {"fig5_scale",
       "Fig 5",
       "The agreement is remarkably good, given the approximate nature of the pressure calculation.",
       "the scale: the slope a of EOS = a · MD over the 20 windows at 3–4 D (errors in both, MD's noise "
       "taken out "
       "of the denominator) at the paper's pixel (force_eos_window) within a factor of two of 1 (0.5 … 2); "
       "the "
       "slope at the other reasonable pixel (force_eos_rows_window) and the spread reported; a prerequisite: "
       "the two pixels' slopes within a factor of two of each other, else the agreement depends on the pixel "
       "and is not judged; errors redrawn from the MD windows and the EOS snapshots the windows share",
       {sys(2, 0.9)},
       {"paper-two"},
       {eos},
       [](const ClaimInput& in, ClaimResult& r) { rules::fig5_agreement(in, r, false); }},
      {"inset_attractive",
       "Fig 5 inset",
       "the average force over a cycle for a system with host-intruder restitution 0.9 (solid line) [the "
       "interaction is attractive]",
       "the curve of the cycle-averaged MD force against separation (force_md_mean), all e = 0.9, over the "
       "separations the pair visits (bins ≥ 1 D with a value and an error; bin 0, stacked or touching "
       "intruders, "
       "left out): its mean weighted by the time the pair spends in each bin (separation_time) positive; the "
       "bins attractive and repulsive by 2σ, the force at 3–4 D and the time at 1–5 D against a uniform pair "
       "reported beside",
       {sys(2, 0.9)},
       {"paper-two"},
       {curve_fields},
       [](const ClaimInput& in, ClaimResult& r) { rules::net_force(in, r, true); }},
      {"inset_repulsive",
       "Fig 5 inset",
       "The latter curve shows that the net intruder interaction is repulsive.",
       "the same curve in the 0.7 system (host–intruder and intruder–intruder e = 0.7): its time-weighted "
       "mean "
       "over the visited bins ≥ 1 D negative; the same evidence beside",
       {sys(2, 0.7)},
       {"paper-two-e07"},
       {curve_fields},
       [](const ClaimInput& in, ClaimResult& r) { rules::net_force(in, r, false); }},
  };
}

// Host–intruder e = 0.7: the halo and the force.
std::vector<Claim> restitution_claims() {
  return {
      {"e07_no_halo",
       "text (e = 0.7)",
       "The simulations show that there is no longer a significant density reduction around a single "
       "intruder.",
       "the cycle-averaged band next to the intruder minus the far field (as fig1_depletion_size) in the 0.7 "
       "system above half the all-0.9 system's (c₇ − ½ c₉ > 0 by 2σ, errors of both; below by 2σ "
       "contradicts); "
       "a prerequisite: the all-0.9 system has a halo (c₉ < 0 by 2σ), else there is no scale",
       {sys(1, 0.7), sys(1, 0.9)},
       {"paper-one-e07", "paper-one"},
       {band_mean, band_mean},
       rules::e07_no_halo},
      {"e07_early_weaker",
       "text (e = 0.7)",
       "there is a reduction in the attractive force early in the cycle",
       "the MD force over the early windows (k = 3 … 6) lower at 0.7 than at 0.9 at every separation bin "
       "within "
       "the paper's interaction range of about five diameters (1–5 D) whose windows have a value and an "
       "error in "
       "both systems (each by 2σ; one higher by 3σ contradicts); the bins beyond are reported",
       {sys(2, 0.7), sys(2, 0.9)},
       {"paper-two-e07", "paper-two"},
       {md, md},
       rules::e07_early_weaker},
      {"e07_repulsion_stronger",
       "text (e = 0.7)",
       "and an increase in the repulsive part",
       "the repulsive part wherever in the cycle it lies: the most repulsive run of four consecutive windows "
       "(the "
       "width of \"later\") of the MD force, lower at 0.7 than at 0.9 at every bin within 1–5 D with every "
       "window "
       "in both (each by 2σ; one higher by 3σ contradicts; errors redrawn from the windows); at 3–4 D the "
       "windows "
       "repulsive by 2σ and the mean phase of the strongest repulsion in each system, and the fixed late "
       "windows "
       "(k = 7 … 10), reported beside",
       {sys(2, 0.7), sys(2, 0.9)},
       {"paper-two-e07", "paper-two"},
       {md, md},
       rules::e07_repulsion_stronger},
      {"e07_net_shift",
       "text (e = 0.7)",
       "leading to a net repulsive force when averaged over a cycle",
       "the net shift: the cycle-averaged MD force (force_md_mean) lower at 0.7 than at 0.9 at every bin "
       "within "
       "1–5 D visited in both (each by 2σ; one higher by 3σ contradicts); its sign is inset_repulsive",
       {sys(2, 0.7), sys(2, 0.9)},
       {"paper-two-e07", "paper-two"},
       {{"force_md_mean"}, {"force_md_mean"}},
       rules::e07_net_shift},
  };
}

// Many intruders: clustering.
std::vector<Claim> cluster_claims() {
  return {
      {"clustering_09",
       "text (many intruders)",
       "whereas the system strongly clusters if the coefficients of restitution are all 0.9",
       "against the null (the same intruders, each x redrawn uniformly, heights kept: non-interacting): the "
       "fraction of intruders in clusters of ≥ 2 and the largest cluster's fraction both above the null (the "
       "paper does not quantify \"strongly\")",
       {sys(3, 0.9)},
       {"clustering"},
       {{"cluster_clustered_fraction_excess", "cluster_largest_fraction_excess"}},
       rules::clustering_09},
      {"clustering_07",
       "text (many intruders)",
       "If simulations are run with multiple intruders, we observe no clustering if the intruder-host "
       "restitution "
       "is 0.7",
       "the excess over the null of the fraction in clusters of ≥ 2 in the 0.7 system below half that of the "
       "all-0.9 system (errors of both); a prerequisite: the all-0.9 system clusters (excess > 0 by 2σ), "
       "else there "
       "is no scale and the claim is not judged",
       {sys(3, 0.7), sys(3, 0.9)},
       {"clustering-e07", "clustering"},
       {{"cluster_clustered_fraction_excess"}, {"cluster_clustered_fraction_excess"}},
       rules::clustering_07},
  };
}

// Γ = 6.
std::vector<Claim> gamma6_claims() {
  return {
      {"gamma6_weaker",
       "text (Γ = 6)",
       "increasing Γ from 3.6 to 6 reduces the overall strength of the interaction",
       "the force at 3–4 D is a pulse, so waveforms are compared by a matched filter: the Γ = 6 MD force "
       "over the "
       "20 windows projected on the Γ = 3.6 one at the lag of their best cross-correlation, s = Σ F₆(k) "
       "F₃.₆(k − "
       "L) / Σ (F₃.₆² − σ²), below 1; the lag and the first harmonics' amplitudes reported beside; errors "
       "redrawn from the windows",
       {sys(2, 0.9, 6), sys(2, 0.9)},
       {"gamma6", "paper-two"},
       {md, md},
       rules::gamma6_weaker},
      {"gamma6_later",
       "text (Γ = 6)",
       "the timing of the attractive and repulsive parts are slightly delayed",
       "the lag of the Γ = 6 MD force at 3–4 D behind the Γ = 3.6 one: the maximum of the cyclic "
       "cross-correlation of the mean-removed waveforms, refined by a parabola through its three highest "
       "lags, "
       "positive (in slices); the first harmonics' phase lag reported beside",
       {sys(2, 0.9, 6), sys(2, 0.9)},
       {"gamma6", "paper-two"},
       {md, md},
       rules::gamma6_later},
      {"gamma6_attraction",
       "text (Γ = 6)",
       "the attractive part is slightly weakened",
       "the attraction's window mean: the MD force at 3–4 D over the early windows k = 3 … 6 at Γ = 3.6, and "
       "over the same windows moved by the integer lag of the best cross-correlation at Γ = 6, lower at Γ = "
       "6",
       {sys(2, 0.9, 6), sys(2, 0.9)},
       {"gamma6", "paper-two"},
       {md, md},
       rules::gamma6_attraction},
      {"gamma6_e07",
       "text (Γ = 6)",
       "Nevertheless, as at lower values of Γ, reducing the coefficient of restitution to 0.7 still turns "
       "the "
       "attraction into a repulsion.",
       "at Γ = 6, the curve of the cycle-averaged MD force over the visited bins ≥ 1 D (time-weighted, as "
       "inset_attractive) positive with all e = 0.9 and negative in the 0.7 system; a prerequisite at Γ = 6 "
       "(every gamma6 claim): the bed is period-1, the even − odd centre-of-mass height within ± 5 % of its "
       "excursion at every slice (com_z_even_minus_odd; runs before this version: not checked, noted)",
       {sys(2, 0.9, 6), sys(2, 0.7, 6)},
       {"gamma6", "gamma6-e07"},
       {curve_fields, curve_fields},
       rules::gamma6_e07},
  };
}

// The deep bed.
std::vector<Claim> deep_claims() {
  return {
      {"deep_no_interaction",
       "text (deep bed)",
       "If the bed is sufficiently deep, the granular Leidenfrost effect occurs, which prevents the "
       "intruders from "
       "moving freely around the bed. … In both cases the intruders do not interact.",
       "the cycle-averaged MD force at 3–4 D in a bed of at least 20 layers within ± half the ten-layer "
       "bed's "
       "(all e = 0.9, Γ = 3.6); a prerequisite: the ten-layer force is attractive (by 2σ), else there is no "
       "scale "
       "and the claim is not judged; and the intruders move less freely: the deep bed's horizontal diffusion "
       "coefficient (intruder_diffusion_x, MSD / 2τ at the longest lag) below half the ten-layer bed's (runs "
       "before this version do not record it: noted, not judged)",
       {sys(2, 0.9, 3.6, true), sys(2, 0.9)},
       {"leidenfrost", "paper-two"},
       {{"force_md_mean"}, {"force_md_mean"}},
       rules::deep},
  };
}

}  // namespace

const std::vector<Claim>& paper_claims() {
  static const std::vector<Claim> claims = [] {
    std::vector<Claim> all;
    for (auto* group : {one_intruder_claims, shock_claims, pair_map_claims, force_claims, restitution_claims,
                        cluster_claims, gamma6_claims, deep_claims})
      for (Claim& c : group()) all.push_back(std::move(c));
    return with_held(std::move(all));
  }();
  return claims;
}

}  // namespace vb::stats
