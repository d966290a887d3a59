// Scoring a run against a reference: both come from the same scene, so
// both trajectories share ids and (ideally) sample times.
#pragma once
#include "common/trajectory.hpp"

namespace demlab {

struct Errors {
    double max_position = nan;    // max over samples and bodies of |x - x_ref|, m
    double rms_position = nan;    // rms over samples and bodies, m
    double final_position = nan;  // max over bodies at the last common sample, m
    double max_overlap_rel = nan; // max over matched episodes of |dx_max| / x_max,ref
    double duration_rel = nan;    // max over matched episodes, relative
    double restitution_rel = nan; // max over matched episodes, relative
    int episodes_run = 0;
    int episodes_reference = 0;
    int episodes_matched = 0;
};

/// Positions are compared at the run's sample times, the reference
/// interpolated (cubic Hermite with its velocities) when times differ.
/// Episodes are matched per contact in order of onset.
Errors score(const Result& run, const Result& reference);

/// Position of body b at time t: cubic Hermite through the two samples
/// around t with their velocities (exact at sample times; the last sample
/// beyond the end).
Vec3 interpolate_position(const Trajectory& ref, std::size_t b, double t);

} // namespace demlab
