// reference::solve and reference::estimate_error (solver.hpp). The event
// loop is in run.cpp, the hybrid model in hybrid.cpp, calibration in
// calibrate.cpp; docs/reference-solver.md explains the whole.
#include "reference/solver.hpp"

#include "reference/calibrate.hpp"
#include "reference/run.hpp"
#include "reference/scales.hpp"

#include "common/errors.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace demlab::reference {

Result solve(const Scene& scene, const Options& opt, Report* report) {
    if (scene.detected)
        throw InputError(fmt::format("{}: a many-body scene ([[fill]], contacts by detection) is "
                                     "solved by `demlab reference` (reference::solve_many, "
                                     "docs/many-reference.md), not by this few-body solve",
                                     scene.source));
    if (scene.frictional())
        throw InputError(fmt::format(
            "{}: key 'mu': the few-body reference of declared pairs has no friction; the "
            "many-body reference solves friction on detected rules (docs/many-reference.md, "
            "\"Friction\"), reference/oblique one frictional impact (docs/friction-reference.md)",
            scene.source));
    check_scales(scene); // before any calibration or integration
    Scene s = scene;
    detail::Calibrator cal(s, opt); // targets with a given speed: calibrated here
    const Scene run = s;            // the others: at their first impact, in the run
    Diagnostics diag;
    Result r = detail::integrate(run, opt, cal.hooks(), &diag);
    cal.finish();
    if (report) {
        report->calibrations = cal.done;
        report->diagnostics = diag;
    }
    return r;
}

Result solve(const Scene& scene, const Options& opt) {
    return solve(scene, opt, nullptr);
}

namespace {
constexpr double eps = std::numeric_limits<double>::epsilon();

// The estimate of one quantity from the two solves: twice the difference
// (the repeat's own error is ~1/100 of the first's; the factor covers a
// difference that misjudges the error, as on some closed-form cases of
// docs/reference-solver.md) plus a rounding floor of 16 eps |value|.
// `scale` is the magnitude the rounding refers to (a duration's times).
double bound(double a, double b, double scale) {
    return 2 * std::abs(a - b) + 16 * eps * scale;
}
void keep_max(double& m, double a, double b, double scale) {
    if (std::isnan(a) && std::isnan(b)) return;
    const double d = bound(a, b, scale);
    m = std::isnan(d) ? d : std::max(m, d);
}
void keep_max(double& m, double a, double b) {
    keep_max(m, a, b, std::max(std::abs(a), std::abs(b)));
}
} // namespace

ErrorEstimate estimate_error(const Scene& scene, const Options& opt, const Result& result) {
    Options tight = opt;
    tight.rtol = opt.rtol / 100;
    tight.atol = opt.atol / 100;
    const Result r = solve(scene, tight);
    ErrorEstimate e;
    e.rtol = tight.rtol;
    e.atol = tight.atol;
    const Trajectory& a = result.trajectory;
    const Trajectory& b = r.trajectory;
    const std::size_t ns = std::min(a.samples(), b.samples());
    for (std::size_t s = 0; s < ns; ++s)
        for (std::size_t i = 0; i < a.bodies(); ++i) {
            const Vec3 &xa = a.pos(s, i), &xb = b.pos(s, i), &va = a.vel(s, i), &vb = b.vel(s, i);
            e.max_position = std::max(e.max_position, 2 * (xa - xb).norm() + 16 * eps * xa.norm());
            e.max_velocity = std::max(e.max_velocity, 2 * (va - vb).norm() + 16 * eps * va.norm());
        }
    e.episodes = static_cast<int>(result.episodes.size());
    e.episodes_repeat = static_cast<int>(r.episodes.size());
    e.episodes_match = e.episodes == e.episodes_repeat;
    const std::size_t ne = std::min(result.episodes.size(), r.episodes.size());
    for (std::size_t k = 0; k < ne; ++k) {
        const Episode& p = result.episodes[k];
        const Episode& q = r.episodes[k];
        if (!(p.pair == q.pair)) e.episodes_match = false;
        keep_max(e.onset, p.onset, q.onset);
        keep_max(e.separation, p.separation, q.separation);
        keep_max(e.duration, p.duration(), q.duration(), std::abs(p.separation));
        keep_max(e.t_max_overlap, p.t_max_overlap, q.t_max_overlap);
        keep_max(e.max_overlap, p.max_overlap, q.max_overlap);
        keep_max(e.max_overlap_rel, p.max_overlap / q.max_overlap, 1.0);
        keep_max(e.impact_speed, p.impact_speed, q.impact_speed);
        keep_max(e.rebound_speed, p.rebound_speed, q.rebound_speed);
        keep_max(e.restitution, p.restitution, q.restitution);
    }
    return e;
}

} // namespace demlab::reference
