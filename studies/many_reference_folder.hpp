// The many-body reference solved and written as an output folder (what
// `demlab reference` writes for a scene with [[fill]] blocks, and the
// reference point of `demlab tradeoff` on such a scene).
#pragma once
#include "common/scene.hpp"
#include "common/score_many.hpp"
#include "reference/many.hpp"

#include <string>

namespace demlab::studies {

struct ManyReferenceRun {
    ManyRecord record; // trajectory (when written), every episode, energy.csv
    reference::ManyReport report;
};

/// Solves and writes into dir, staged and swapped in whole: trajectory.csv
/// (up to 64 bodies with trajectory "auto", always with "csv", never with
/// "none"), events.csv (up to 64 bodies), episodes.csv (every episode),
/// energy.csv and summary.json ("bodies", "contact_statistics"; above 64
/// bodies no "contacts"). Prints one line on stdout when `say`.
ManyReferenceRun write_many_reference(const Scene& scene, const reference::ManyOptions& opt,
                                      const std::string& dir, const std::string& method,
                                      const std::string& trajectory = "auto", bool say = true);

} // namespace demlab::studies
