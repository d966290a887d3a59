// Matching the contact episodes of a run to those of a reference of the
// same many-body scene, by pair and onset: once trajectories diverge, the
// k-th episode of a pair in one need not be the k-th in the other, so the
// few-body rule of score.hpp (k-th against k-th) would compare unrelated
// collisions. Here a run episode and a reference episode of the same pair
// match when their contact intervals [onset, separation] overlap in time,
// one to one, in order of onset. What is left on either side is unmatched:
// a collision one of them had and the other did not (or had elsewhere in
// time).
#pragma once
#include "common/trajectory.hpp"

#include <cstddef>
#include <utility>
#include <vector>

namespace demlab {

struct EpisodeMatch {
    /// (index into run, index into reference), by reference onset.
    std::vector<std::pair<std::size_t, std::size_t>> pairs;
    int unmatched_run = 0;                // completed run episodes with no partner
    int unmatched_reference = 0;          // completed reference episodes with no partner
    int open_run = 0, open_reference = 0; // still open at the end: not matched
};

/// Completed episodes only (an open one, separation NaN or infinite, is
/// counted in open_*): per pair, both lists by onset, the earliest pair of
/// overlapping intervals matched first.
EpisodeMatch match_episodes(const std::vector<Episode>& run, const std::vector<Episode>& reference);

} // namespace demlab
