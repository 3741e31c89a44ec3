#pragma once
// Which drive steps a particle snapshot export takes: every `stride` steps of its window (export.rate), or,
// with export.phases (ωt/2π in [0, 1)), in every cycle of the window the steps nearest those phases. The
// schedule's drive-step trigger then fires every gcd(offsets, steps per cycle) steps and the sink keeps the
// steps on one of the phases; snapshots are numbered in time order either way.
#include <cstdint>
#include <string>
#include <vector>

#include "pipeline/plan.hpp"

namespace vb::pipeline {

// The phases' offsets in steps within a cycle of `spc` steps (each phase × spc rounded to the nearest step),
// sorted. Throws vb::Error naming `at` when two phases fall on the same step.
std::vector<std::int64_t> phase_offsets(const std::vector<double>& phases, std::int64_t spc,
                                        const std::string& at);
// Sets the stride and count of a job with phases (its from and to already set).
void plan_phase_snapshots(SnapshotJob& j, std::int64_t spc, const std::string& at);
// The index of drive step `step` among the job's snapshots, −1 when it takes none there.
std::int64_t snapshot_index(const SnapshotJob& j, std::int64_t spc, std::int64_t step);
// The drive step of snapshot i.
std::int64_t snapshot_step(const SnapshotJob& j, std::int64_t spc, std::int64_t i);

}  // namespace vb::pipeline
