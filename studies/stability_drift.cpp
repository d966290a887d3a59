// Section 4 of `demlab stability`: energy drift of an elastic bouncing ball
// over many contacts, per method and for the reference solver.
#include "common/closed_forms.hpp"
#include "common/errors.hpp"
#include "common/scene_builder.hpp"
#include "reference/solver.hpp"
#include "studies/stability.hpp"
#include "studies/sweep.hpp"

#include <fmt/core.h>

#include <chrono>
#include <cmath>

namespace demlab::studies::stability {
namespace {

// Hertz ball on a floor: m = 1 kg, r = 0.1 m, k = 1e6 N/m^1.5, impact at
// 0.1 m/s: contact time (no gravity) 0.0185 s, flight 2v/g = 0.0204 s.
constexpr double m = 1, r = 0.1, k = 1e6, v_impact = 0.1, g = 9.81;
const Hertz law{k, EndRule::overlap};

double contact_time() {
    return closed_form::power_collision_time(m, k, 1.5, v_impact);
}
double bounce_period() {
    return contact_time() + 2 * v_impact / g;
}

// Total energy relative to the ball at rest touching the floor.
double energy(const Vec3& x, const Vec3& v) {
    const double overlap = r - x.y();
    const double U = overlap > 0 ? law.energy(overlap) : 0.0;
    return 0.5 * m * v.squaredNorm() + m * g * (x.y() - r) + U;
}

double final_energy(const Result& res) {
    const Trajectory& tr = res.trajectory;
    const std::size_t last = tr.samples() - 1;
    return energy(tr.pos(last, 0), tr.vel(last, 0));
}

} // namespace

Scene bouncing_ball(long contacts) {
    const double end = (static_cast<double>(contacts) - 0.5) * bounce_period();
    return SceneBuilder("bouncing-ball", 2)
        .source("stability bouncing ball")
        .end_time(end)
        .sample_dt(end)
        .gravity(Vec3(0, -g, 0))
        .body("A", m, r, Vec3(0, r + v_impact * v_impact / (2 * g), 0)) // apex
        .wall("floor", Vec3::Zero())
        .contact("A", "floor", law)
        .build();
}

Drift run_drift(const std::string& method, long contacts, double a) {
    Drift d;
    d.method = method;
    d.a = a;
    d.contacts_asked = contacts;
    const double e0 = 0.5 * m * v_impact * v_impact;
    Result res;
    const Outcome o = run_scene(bouncing_ball(contacts), method, contact_time() / a, &res);
    d.wall_s = o.wall_s;
    d.unstable = o.unstable;
    if (!o.ok()) {
        d.outcome = o;
        return d;
    }
    d.contacts = static_cast<long>(res.episodes.size());
    d.energy_rel = (final_energy(res) - e0) / e0;
    d.per_contact = d.energy_rel / static_cast<double>(std::max(1L, d.contacts));
    return d;
}

Drift run_reference_drift(long contacts) {
    Drift d;
    d.method = "reference";
    d.contacts_asked = contacts;
    const double e0 = 0.5 * m * v_impact * v_impact;
    const auto t0 = std::chrono::steady_clock::now();
    d.outcome = run_guarded([&](PointOutcome&) {
        const Result res = reference::solve(bouncing_ball(contacts), reference::Options{});
        d.contacts = static_cast<long>(res.episodes.size());
        d.energy_rel = (final_energy(res) - e0) / e0;
        d.per_contact = d.energy_rel / static_cast<double>(std::max(1L, d.contacts));
    });
    d.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return d;
}

std::vector<Drift> drift(const Options& opt) {
    const std::vector<std::string> methods = opt.methods.empty() ? all_methods() : opt.methods;
    std::vector<Drift> out(methods.size() + 1);
    parallel_for(
        methods.size() + 1,
        [&](std::size_t i) {
            if (i == methods.size()) {
                out[i] = run_reference_drift(opt.reference_drift_contacts);
                return;
            }
            // Pilot of 1e4 contacts; the full count when it fits the budget.
            const long pilot = std::min(10'000L, opt.drift_contacts);
            Drift p = run_drift(methods[i], pilot, opt.drift_a);
            long n = opt.drift_contacts;
            if (p.outcome.ok() && p.wall_s > 0) {
                const double per = p.wall_s / static_cast<double>(pilot);
                if (per * static_cast<double>(n) > opt.drift_budget_s) {
                    const double fit = opt.drift_budget_s / per;
                    const double e = std::pow(10.0, std::floor(std::log10(fit)));
                    n = std::max(pilot, static_cast<long>(std::floor(fit / e) * e));
                }
            }
            out[i] = n == pilot || !p.outcome.ok() ? p : run_drift(methods[i], n, opt.drift_a);
            if (p.outcome.ok() && out[i].outcome.message.empty())
                out[i].outcome.message =
                    fmt::format("pilot {} contacts in {:.3g} s", pilot, p.wall_s);
        },
        "stability: energy drift", opt.threads);
    return out;
}

} // namespace demlab::studies::stability
