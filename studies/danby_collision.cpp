#include "studies/danby_collision.hpp"

#include "common/closed_forms.hpp"
#include "common/errors.hpp"

#include <fmt/core.h>

#include <cmath>
#include <numbers>

namespace demlab::studies::danby {

double particle_mass() {
    return density_p * 4.0 / 3.0 * std::numbers::pi * radius_p * radius_p * radius_p;
}

Exact elastic_exact(double alpha) {
    const double m = particle_mass();
    return {closed_form::power_max_overlap(m, stiffness, alpha, impact_speed),
            closed_form::power_collision_time(m, stiffness, alpha, impact_speed), 1.0,
            "closed form"};
}

Placement place(const Exact& exact, double dt, double nfm, int free_steps) {
    if (!(dt > 0) || !std::isfinite(dt))
        throw InputError(fmt::format("danby: time step must be > 0, got {}", dt));
    if (!(std::abs(nfm) <= 0.5))
        throw InputError(fmt::format("danby: N_FM must be in [-0.5, 0.5], got {}", nfm));
    if (free_steps < 1)
        throw InputError(fmt::format("danby: free steps must be >= 1, got {}", free_steps));
    Placement p;
    p.dt = dt;
    p.nfm = nfm;
    p.free_steps = free_steps;
    p.t_impact = (free_steps + nfm) * dt;
    p.gap = impact_speed * p.t_impact;
    p.end_time =
        p.t_impact + exact.duration + p.t_impact / exact.restitution + 0.5 * exact.duration;
    return p;
}

std::string scene_toml(const Collision& c, const Placement& p, double target_e) {
    // Shortest round-trip formatting ({}): the reader gets the exact doubles.
    std::string law;
    const bool kk = c.beta == 0.5;
    const std::string damped_law =
        kk ? fmt::format("law = \"kuwabara-kono\"\nk = {}\n", stiffness)
           : fmt::format("law = \"general\"\nk = {}\nalpha = 1.5\nbeta = {}\ngamma = 1\n",
                         stiffness, c.beta);
    if (c.damped())
        law = damped_law + fmt::format("c = {}\n", c.damping);
    else if (target_e < 1)
        law = damped_law +
              fmt::format("restitution = {}\nimpact_speed = {}\n", target_e, impact_speed);
    else
        law = fmt::format("law = \"power\"\nk = {}\nalpha = {}\n", stiffness, c.alpha);
    return fmt::format(
        "# Danby, Shrimpton & Palmer (2013) binary collision (studies/danby_collision.hpp)\n"
        "# dt = {} s, N_FM = {}, impact at t_i = {} s after {} free steps\n"
        "[scene]\nname = \"danby_{}\"\ndimension = 3\nend_time = {}\n"
        "sample_interval = {}\n\n"
        "[[body]]\nid = \"p\"\ndensity = {}\nradius = {}\n"
        "position = [0.0, 0.0, 0.0]\nvelocity = [{}, 0.0, 0.0]\n\n"
        "[[body]]\nid = \"q\"\nfixed = true\nradius = {}\n"
        "position = [{}, 0.0, 0.0]\n\n"
        "[[contact]]\npair = [\"p\", \"q\"]\n{}",
        p.dt, p.nfm, p.t_impact, p.free_steps, c.kind(), p.end_time, p.end_time, density_p,
        radius_p, impact_speed, radius_q, radius_p + radius_q + p.gap, law);
}

Scene make_scene(const Collision& c, const Placement& p) {
    return parse_scene(scene_toml(c, p), "danby collision");
}

DampedCase damped_case(double e, const reference::Options& ref, double beta) {
    if (!(e > 0 && e <= 1))
        throw InputError(fmt::format("danby: restitution must be in (0, 1], got {}", e));
    DampedCase d;
    d.collision.target_e = e;
    d.collision.beta = beta;
    if (e == 1) {
        d.exact = elastic_exact(1.5);
        return d;
    }
    const Exact guess = elastic_exact(1.5);
    const Placement p = place(guess, guess.duration / 100, 0.0);
    const Scene target = parse_scene(scene_toml(d.collision, p, e), "danby calibration");
    std::vector<reference::Calibration> report;
    const Scene calibrated = reference::calibrate(target, ref, &report);
    if (report.size() != 1 || !(report[0].damping > 0))
        throw NumericalError(
            NumericalKind::calibration,
            fmt::format(
                "danby: calibrating Kuwabara-Kono damping for e = {} (bodies p, q) gave no damping",
                e));
    d.collision.damping = report[0].damping;

    // The exact contact of the calibrated law, from the reference solver.
    const Scene s = make_scene(d.collision, p);
    const Result r = reference::solve(s, ref);
    if (r.episodes.empty() || !std::isfinite(r.episodes[0].separation))
        throw NumericalError(
            NumericalKind::missing_contact,
            fmt::format("danby: the reference contact of p and q (e = {}) did not end by t = {} s",
                        e, p.end_time));
    const Episode& ep = r.episodes[0];
    d.exact = {ep.max_overlap, ep.duration(), ep.restitution, "reference solver"};
    return d;
}

double reference_accuracy(const reference::Options& ref) {
    const Exact exact = elastic_exact(1.5);
    const Collision c;
    const Result r = reference::solve(make_scene(c, place(exact, exact.duration / 100, 0.0)), ref);
    if (r.episodes.empty())
        throw NumericalError(NumericalKind::missing_contact,
                             "danby: the reference solver found no contact of p and q");
    return std::abs(r.episodes[0].max_overlap - exact.max_overlap) / exact.max_overlap;
}

double realised_nfm(const Scene& s, double dt) {
    if (s.bodies.size() != 2)
        throw InputError(fmt::format("{}: expected the two bodies p and q", s.source));
    const Body& p = s.bodies[0];
    const Body& q = s.bodies[1];
    const double gap = (q.x - p.x).norm() - p.radius - q.radius;
    const double t_i = gap / p.v.norm();
    const double n = std::round(t_i / dt);
    return (t_i - n * dt) / dt;
}

} // namespace demlab::studies::danby
