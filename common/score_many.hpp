// Scoring a many-body run against a many-body reference of the same scene
// (issue 18, item 2). A granular gas is chaotic: a difference of 1e-10 m
// grows by orders of magnitude within a few collisions per body
// (docs/many-reference.md), so one largest position error over the whole
// run says little. What is scored instead:
//  - the position error against time (max and RMS over bodies at the
//    output times both runs have), its exponential growth rate and the time
//    at which it reaches the overlap scale;
//  - per-episode errors of the episodes matched by pair and onset
//    (episode_match.hpp), with the unmatched ones counted on each side;
//  - the observables: kinetic and dissipated energy against time, the
//    coordination number against time, and the quantiles of the
//    restitution and maximum-overlap distributions.
#pragma once
#include "common/episode_match.hpp"
#include "common/scene.hpp"
#include "common/score.hpp"
#include "common/trajectory.hpp"

#include <array>
#include <string>
#include <vector>

namespace demlab {

/// energy.csv of a many-body folder: one entry per sample.
struct ManySeries {
    std::vector<double> t, kinetic, dissipated;
    std::vector<double> contacts; // open contacts (pairs and body-wall pairs)
    void add(double at, double k, double d, long open) {
        t.push_back(at), kinetic.push_back(k), dissipated.push_back(d);
        contacts.push_back(static_cast<double>(open));
    }
};

/// What a many-body run or reference gives the score: samples, episodes
/// (every completed one; open ones may be there with separation NaN/inf),
/// cost, and energy.csv.
struct ManyRecord {
    Result result;
    ManySeries energy;
};

/// The quantile levels of the distributions compared.
inline constexpr std::array<double, 5> quantile_levels{0.05, 0.25, 0.5, 0.75, 0.95};
using Quantiles = std::array<double, 5>;
/// Linear-interpolation quantiles (Hyndman-Fan type 7) of the finite
/// values; NaN when there are none.
Quantiles quantiles(std::vector<double> values);

/// The errors at one output time both runs have.
struct TimeError {
    double t = 0;
    double max_position = 0, rms_position = 0;   // over bodies, m (minimum image on periodic axes)
    double kinetic_run = nan, kinetic_ref = nan; // J
    double dissipated_run = nan, dissipated_ref = nan; // J
    double coordination_run = nan, coordination_ref = nan;
};

/// Over the matched episodes: largest and median.
struct EpisodeErrors {
    double onset_max = nan, onset_median = nan;             // |onset - onset_ref|, s
    double duration_max = nan, duration_median = nan;       // relative
    double overlap_max = nan, overlap_median = nan;         // relative, maximum overlap
    double restitution_max = nan, restitution_median = nan; // relative
};

struct ManyErrors {
    /// The contract's keys (max_position, rms_position, final_position,
    /// max_overlap_rel; duration_rel, restitution_rel, episode counts), over
    /// the common output times and the matched episodes.
    Errors summary;
    std::vector<TimeError> series;
    int reference_samples = 0; // of which series.size() are common
    // growth of the largest position error
    double overlap_scale = nan; // m
    std::string overlap_scale_source;
    double time_to_overlap_scale = nan; // s; NaN: never reached
    double growth_rate = nan;           // 1/s, least-squares slope of ln(max error)
    double growth_from = nan, growth_to = nan;
    int growth_points = 0;
    // episodes
    EpisodeMatch match; // pairs: (run, reference) indices
    EpisodeErrors episodes;
    // observables
    double energy_scale = nan;     // J: the reference's largest kinetic energy
    double kinetic_rel = nan;      // max over common times |K - K_ref| / energy_scale
    double dissipated_rel = nan;   // max over common times |D - D_ref| / energy_scale
    double coordination_run = nan; // mean over common times
    double coordination_ref = nan; // mean over common times
    double coordination_rel = nan; // |mean - mean_ref| / mean_ref (absolute when mean_ref = 0)
    Quantiles restitution_run{}, restitution_ref{}, overlap_run{}, overlap_ref{};
    double restitution_quantiles_rel = nan; // max over levels, relative
    double overlap_quantiles_rel = nan;     // max over levels, relative
};

/// Two output times are common when they agree to 1e-9 relative (the run
/// samples at the step nearest each sample time: a step that divides the
/// sample interval lands on it).
bool same_time(double a, double b);

/// The growth fit's floor: errors below floor_factor x the smallest radius
/// are rounding, not yet error, and are left out of the fit.
inline constexpr double growth_floor_factor = 1e-10;

/// Scores `run` against `ref`; both of `scene` (its box gives the periodic
/// axes, its bodies the radii and count). The overlap scale is the
/// reference's median maximum overlap (1e-2 x the smallest radius when it
/// has no completed episode). The growth rate is fitted from the first
/// common time whose error is above the floor to the first at which it
/// reaches the smallest radius (where the linear growth of a perturbation
/// ends) or its largest value, whichever comes first.
ManyErrors score_many(const Scene& scene, const ManyRecord& run, const ManyRecord& ref);

} // namespace demlab
