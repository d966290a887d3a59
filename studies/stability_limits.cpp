// Largest stable step per method: a ladder scan over a = t_c/dt and a
// bisection at the lowest stable rung (studies/stability.hpp).
#include "common/errors.hpp"
#include "common/scene_builder.hpp"
#include "dem/engine.hpp"
#include "studies/stability.hpp"

#include <fmt/core.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>

namespace demlab::studies::stability {
namespace {

// The oscillator of tests/dem/scenes.hpp: m = 1, r = 1, k = 4 pi^2
// (omega = 2 pi, period 1 s), started 0.5 x_eq deeper than equilibrium.
constexpr double m = 1, r = 1, g = 9.81;
constexpr double k_osc = 4 * std::numbers::pi * std::numbers::pi;

Scene oscillator_scene(const Oscillator& o) {
    const double x_eq = m * g / k_osc;
    return SceneBuilder("oscillator", 2)
        .source("stability oscillator")
        .end_time(o.periods)
        .sample_dt(o.periods)
        .gravity(Vec3(0, -g, 0))
        .body("A", m, r, Vec3(0, r - 1.5 * x_eq, 0))
        .wall("floor", Vec3::Zero())
        .contact("A", "floor", Linear{k_osc, 2 * o.zeta * std::sqrt(m * k_osc), EndRule::overlap})
        .build();
}

// Oscillation energy 1/2 m v^2 + 1/2 k u^2, u the overlap's deviation from
// mg/k: maxima over the first and the last period.
bool oscillator_stable(const Oscillator& o, const std::string& method, double a, double tol,
                       std::string* why) {
    const Scene s = oscillator_scene(o);
    const double x_eq = m * g / k_osc;
    double first = 0, last = 0;
    const double t_last = o.periods - 1.0;
    const Outcome out =
        run_scene(s, method, 0.5 / a, nullptr, [&](const Vec3& x, const Vec3& v, double t) {
            const double u = (r - x.y()) - x_eq; // t_c = pi/omega = 0.5 s above
            const double e = 0.5 * m * v.squaredNorm() + 0.5 * k_osc * u * u;
            if (t <= 1.0) first = std::max(first, e);
            if (t >= t_last) last = std::max(last, e);
        });
    if (!out.ok()) {
        if (why) *why = stability_status(out) + ": " + out.message;
        return false;
    }
    const bool ok = std::isfinite(last) && last <= (1 + tol) * first;
    if (!ok && why)
        *why = fmt::format("energy of the last period {:.4g} x the first's", last / first);
    return ok;
}

} // namespace

double theory_limit(const std::string& method) {
    // omega dt where |R(i omega dt)| first exceeds 1 for x'' = -omega^2 x
    // (amplification factors derived in docs/stability.md).
    const double inf = std::numeric_limits<double>::infinity();
    if (method == "se" || method == "verlet") return 2.0;
    if (method == "rk4") return 2 * std::numbers::sqrt2;
    if (method == "ab4") return 0.430;
    if (method == "bd1" || method == "bd2") return inf;
    if (method == "fe" || method == "rk2" || method == "ab2" || method == "abm4" || method == "bd4")
        return 0.0;
    return nan; // gear, table methods: not derived
}

bool stable_at(const LimitCase& lc, const std::string& method, double a, const LimitOptions& opt,
               std::string* why) {
    if (lc.oscillator) return oscillator_stable(lc.osc, method, a, opt.energy_tol, why);
    const Outcome o = run_collision(lc.collision, method, a);
    if (!o.ok()) {
        if (why) *why = stability_status(o) + ": " + o.message;
        return false;
    }
    const Exact ex = collision_exact(lc.collision);
    const double e_ref = std::isfinite(ex.restitution) ? ex.restitution : 1.0;
    // The bodies must move apart (e > 0) with no more energy than exact + tol.
    const bool ok =
        o.restitution > 0 && o.restitution * o.restitution <= e_ref * e_ref + opt.energy_tol;
    if (!ok && why)
        *why = fmt::format("rebound energy ratio {:.4g} (exact {:.4g})",
                           o.restitution * o.restitution, e_ref * e_ref);
    return ok;
}

Limit find_limit(const LimitCase& lc, const std::string& method, const LimitOptions& opt) {
    Limit L;
    L.case_name = lc.name;
    L.method = method;
    if (lc.linear_elastic) L.theory_omega_dt = theory_limit(method);
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<double> rungs;
    for (int k = 0;; ++k) {
        const double a = opt.a_lo * std::exp2(0.25 * k);
        if (a > opt.a_hi * (1 + 1e-12)) break;
        rungs.push_back(a);
    }
    std::vector<char> ok(rungs.size());
    std::vector<std::string> why(rungs.size());
    for (std::size_t i = 0; i < rungs.size(); ++i)
        ok[i] = stable_at(lc, method, rungs[i], opt, &why[i]);
    // lowest rung with every rung above it stable
    std::size_t lo = rungs.size();
    while (lo > 0 && ok[lo - 1])
        --lo;
    if (lo == rungs.size()) {
        L.a_min = std::numeric_limits<double>::infinity();
        L.failure = why.back();
    } else if (lo == 0) {
        L.a_min = 0;
    } else {
        for (std::size_t i = 0; i + 1 < lo; ++i)
            L.unstable_below += ok[i];
        double a_u = rungs[lo - 1], a_s = rungs[lo];
        L.failure = why[lo - 1];
        for (int b = 0; b < opt.bisections; ++b) {
            const double mid = std::sqrt(a_u * a_s);
            std::string w;
            if (stable_at(lc, method, mid, opt, &w))
                a_s = mid;
            else
                a_u = mid, L.failure = w;
        }
        L.a_min = a_s;
        L.omega_dt = std::numbers::pi / a_s;
    }
    L.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return L;
}

} // namespace demlab::studies::stability
