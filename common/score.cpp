// Scoring a run against a reference of the same scene.
#include "common/score.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace demlab {

Vec3 interpolate_position(const Trajectory& ref, std::size_t b, double t) {
    const auto& ts = ref.t;
    auto it = std::lower_bound(ts.begin(), ts.end(), t);
    if (it == ts.end()) return ref.pos(ts.size() - 1, b);
    std::size_t i = static_cast<std::size_t>(it - ts.begin());
    if (*it == t || i == 0) return ref.pos(i, b);
    const std::size_t j = i - 1;
    const double h = ts[i] - ts[j];
    const double s = (t - ts[j]) / h;
    const double h00 = (1 + 2 * s) * (1 - s) * (1 - s), h10 = s * (1 - s) * (1 - s);
    const double h01 = s * s * (3 - 2 * s), h11 = s * s * (s - 1);
    return h00 * ref.pos(j, b) + h10 * h * ref.vel(j, b) + h01 * ref.pos(i, b) +
           h11 * h * ref.vel(i, b);
}

namespace {

Vec3 reference_position(const Trajectory& ref, std::size_t b, double t) {
    return interpolate_position(ref, b, t);
}

double rel(double a, double b) {
    return std::abs(a - b) / std::abs(b);
}

void keep_max(double& acc, double x) {
    if (std::isnan(x)) return;
    acc = std::isnan(acc) ? x : std::max(acc, x);
}

} // namespace

Errors score(const Result& run, const Result& reference) {
    Errors e;
    const Trajectory& tr = run.trajectory;
    const Trajectory& rf = reference.trajectory;
    const double t_end = rf.t.empty() ? 0.0 : rf.t.back();
    double sum2 = 0;
    std::size_t n = 0, last = 0;
    bool any = false;
    for (std::size_t s = 0; s < tr.samples() && !rf.t.empty(); ++s) {
        if (tr.t[s] > t_end * (1 + 1e-12)) break;
        for (std::size_t b = 0; b < tr.bodies(); ++b) {
            double d = (tr.pos(s, b) - reference_position(rf, b, tr.t[s])).norm();
            keep_max(e.max_position, d);
            sum2 += d * d;
            ++n;
        }
        last = s;
        any = true;
    }
    if (any) {
        e.rms_position = std::sqrt(sum2 / static_cast<double>(n));
        e.final_position = 0;
        for (std::size_t b = 0; b < tr.bodies(); ++b)
            e.final_position = std::max(
                e.final_position, (tr.pos(last, b) - reference_position(rf, b, tr.t[last])).norm());
    }

    // Episodes: per contact, the k-th episode of the run against the k-th of
    // the reference.
    std::map<PairKey, std::vector<const Episode*>> by_run, by_ref;
    for (const auto& ep : run.episodes)
        by_run[ep.pair].push_back(&ep);
    for (const auto& ep : reference.episodes)
        by_ref[ep.pair].push_back(&ep);
    e.episodes_run = static_cast<int>(run.episodes.size());
    e.episodes_reference = static_cast<int>(reference.episodes.size());
    for (const auto& [pair, refs] : by_ref) {
        auto found = by_run.find(pair);
        if (found == by_run.end()) continue;
        const auto& runs = found->second;
        for (std::size_t k = 0; k < std::min(refs.size(), runs.size()); ++k) {
            const Episode& a = *runs[k];
            const Episode& r = *refs[k];
            ++e.episodes_matched;
            keep_max(e.max_overlap_rel, rel(a.max_overlap, r.max_overlap));
            if (std::isfinite(r.separation) && std::isfinite(a.separation))
                keep_max(e.duration_rel, rel(a.duration(), r.duration()));
            if (std::isfinite(r.restitution) && std::isfinite(a.restitution))
                keep_max(e.restitution_rel, rel(a.restitution, r.restitution));
        }
    }
    return e;
}

} // namespace demlab
