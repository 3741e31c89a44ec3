#pragma once
// The errors and the time to decide of a claim (claims_errors.cpp), used by evaluate_claim (claims.cpp).
#include <string>
#include <vector>

#include "stats/claims.hpp"

namespace vb::stats {

// The σ at which the effect `e` would be seen at the bar it is beyond with 84 % probability: |e − edge| =
// (z_bar + 1) σ (the estimate scatters ±1σ about e). A greater or less condition has one edge; inside an
// interval both edges must be cleared (the nearer sets it), outside the nearer one is failed. 0: e is on an
// edge (never); NaN: no effect.
double sigma_required(const Condition& c, double e);
// The effect a power calculation assumes: the paper's (Condition::effect), else the measured value once it
// is 1σ from the threshold (within 1σ it says nothing about the side); NaN: unknown.
double assumed_effect(const Condition& c);

// Every number's and condition value's error from the jackknife replicas of the runs (the rule evaluated
// again with one block of one independent run left out), its degrees of freedom and its origin; where the
// replicas cannot give it, the rule's propagated error with ν = blocks − 1. The conditions are judged again.
// Adds a short account to r.error_note.
void jackknife_errors(const Claim& claim, const std::vector<const ClaimRun*>& runs, const ClaimOptions& o,
                      ClaimResult& r);

// Blocking analysis of a value from its jackknife replicas q_j over the B blocks of one run (issue 23):
// Tukey's pseudo-values p_j = B q − (B − 1) q_j are the block values of the statistic (exactly, for a linear
// one), so their pairwise means are those of blocks twice as long. Returns "blocking (SOURCE): σ at 1×, 2×,
// 4× the block length = …" (Flyvbjerg & Petersen 1989: a σ that still rises means the blocks are too short)
// with the lag-1 correlation of the pseudo-values, and says the blocks are shorter than the statistic's
// correlation time when that exceeds 2/√B (1/√B is its spread for independent blocks). Empty under 8 blocks
// or with a replica without a value.
std::string blocking_note(const std::string& source, double full, const std::vector<double>& q);

// The claim's heading and, for an undecided claim or a first look, the power calculation of the simulated
// time that decides it (decide_run, decide_runs, decide_factor, decide_seconds, decide_note).
void plan_decision(const std::vector<const ClaimRun*>& runs, ClaimResult& r);

}  // namespace vb::stats
