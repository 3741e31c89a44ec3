#pragma once
// The functions that apply the paper's rules (claims_paper.cpp holds each claim's sentence and rule): each
// fills a ClaimResult's numbers and conditions from the runs of the systems the claim needs, in its order.
#include "stats/claims.hpp"

namespace vb::stats::rules {

void fig1_depletion(const ClaimInput& in, ClaimResult& r);
void fig1_depletion_size(const ClaimInput& in, ClaimResult& r);
void fig1_range(const ClaimInput& in, ClaimResult& r);
void fig1_excess(const ClaimInput& in, ClaimResult& r);
void shock_front(const ClaimInput& in, ClaimResult& r);
void shock_rising(const ClaimInput& in, ClaimResult& r);
void shock_dissipated(const ClaimInput& in, ClaimResult& r);
void fig3_merge(const ClaimInput& in, ClaimResult& r);
void fig4b_more_negative(const ClaimInput& in, ClaimResult& r);
void fig4c_positive(const ClaimInput& in, ClaimResult& r);
void fig4c_more_positive(const ClaimInput& in, ClaimResult& r);
void fig5_early_attraction(const ClaimInput& in, ClaimResult& r);
void fig5_late_repulsion(const ClaimInput& in, ClaimResult& r);
void e07_no_halo(const ClaimInput& in, ClaimResult& r);
void e07_early_weaker(const ClaimInput& in, ClaimResult& r);
void e07_repulsion_stronger(const ClaimInput& in, ClaimResult& r);
void e07_net_shift(const ClaimInput& in, ClaimResult& r);
void clustering_09(const ClaimInput& in, ClaimResult& r);
void clustering_07(const ClaimInput& in, ClaimResult& r);
void gamma6_weaker(const ClaimInput& in, ClaimResult& r);
void gamma6_later(const ClaimInput& in, ClaimResult& r);
void gamma6_attraction(const ClaimInput& in, ClaimResult& r);
void gamma6_e07(const ClaimInput& in, ClaimResult& r);
void deep(const ClaimInput& in, ClaimResult& r);
// Fig 5's agreement of EOS and MD: its shape (correlation, shape = true) or scale (slope).
void fig5_agreement(const ClaimInput& in, ClaimResult& r, bool shape);
// The curve of the cycle-averaged force against separation: attractive or repulsive.
void net_force(const ClaimInput& in, ClaimResult& r, bool attractive);

}  // namespace vb::stats::rules
