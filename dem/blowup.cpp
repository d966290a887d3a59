// The energy and rebound check of a run (definitions in blowup.hpp).
#include "dem/blowup.hpp"

#include "common/errors.hpp"
#include "common/geometry.hpp"

#include <fmt/core.h>

#include <cmath>
#include <variant>

namespace demlab::dem {

Energy energy_of(const Scene& scene, const std::vector<int>& scene_index, const State& s) {
    Energy e;
    std::vector<Vec3> x(scene.bodies.size()), v(scene.bodies.size());
    for (std::size_t i = 0; i < s.x.size(); ++i) {
        x[static_cast<std::size_t>(scene_index[i])] = s.x[i];
        v[static_cast<std::size_t>(scene_index[i])] = s.v[i];
    }
    for (std::size_t i = 0; i < scene.bodies.size(); ++i) {
        const Body& b = scene.bodies[i];
        if (b.fixed()) continue;
        e.kinetic += 0.5 * b.mass * v[i].squaredNorm();
        e.potential -= b.mass * scene.gravity.dot(x[i]);
    }
    for (const Contact& c : scene.contacts) {
        const Body& a = scene.bodies[static_cast<std::size_t>(c.a)];
        const auto ia = static_cast<std::size_t>(c.a);
        double overlap = 0;
        if (c.b_is_wall) {
            const Wall& w = scene.walls[static_cast<std::size_t>(c.b)];
            const Vec3 d = x[ia] - w.point;
            const double dist = d.dot(w.normal);
            if ((d - dist * w.normal).norm() <= w.half_width) overlap = a.radius - dist;
        } else {
            const auto ib = static_cast<std::size_t>(c.b);
            overlap = sphere_sphere(x[ia], v[ia], a.radius, x[ib], v[ib], scene.bodies[ib].radius)
                          .overlap;
        }
        if (overlap > 0)
            e.elastic += std::visit([&](const auto& law) { return law.energy(overlap); }, c.law);
    }
    return e;
}

BlowUpMonitor::BlowUpMonitor(const Scene& scene, const std::vector<int>& scene_index,
                             const State& s0, std::string method, double dt, BlowUpCheck mode)
    : scene_(scene), index_(scene_index), e0_(energy_of(scene, scene_index, s0)),
      method_(std::move(method)), dt_(dt), mode_(mode) {
    // Contacts per body: a contact whose bodies touch nothing else is the
    // only way energy enters or leaves their relative motion.
    std::vector<int> per_body(scene.bodies.size(), 0);
    for (const Contact& c : scene.contacts) {
        ++per_body[static_cast<std::size_t>(c.a)];
        if (!c.b_is_wall) ++per_body[static_cast<std::size_t>(c.b)];
    }
    for (const Contact& c : scene.contacts)
        if (per_body[static_cast<std::size_t>(c.a)] == 1 &&
            (c.b_is_wall || per_body[static_cast<std::size_t>(c.b)] == 1))
            isolated_.insert(c.key().id());
}

void BlowUpMonitor::fail(std::string what, Result& out) {
    failed_ = true;
    if (mode_ == BlowUpCheck::error) throw NumericalError(NumericalKind::energy_growth, what);
    out.unstable = std::move(what);
}

void BlowUpMonitor::check(long n, double t, const State& s, Result& out) {
    if (failed_) return;
    const double g = scene_.gravity.norm();
    for (; episodes_checked_ < out.episodes.size(); ++episodes_checked_) {
        const Episode& ep = out.episodes[episodes_checked_];
        if (std::isnan(ep.separation)) break;                 // still open: checked once it ends
        if (!(ep.onset > 0 && ep.impact_speed > 0)) continue; // open at t = 0: no impact
        // A pair sharing a body with another contact can be fed by it (a
        // stack, a chain of balls): only the energy balance below applies.
        if (!isolated_.count(ep.pair.id())) continue;
        const double allowed = ep.impact_speed + (ep.pair.wall ? g * ep.duration() : 0.0);
        if (!(ep.rebound_speed <= 2 * allowed)) {
            fail(
                fmt::format("{}: blow-up: contact {}-{} rebounds at {:.4g} m/s from an impact at "
                            "{:.4g} m/s (restitution {:.4g}; its law is passive, so at most {:.4g} "
                            "m/s with gravity's work) at t = {:.9g} s (step {}, dt = {:g} s); the "
                            "step is too large for the contact (try a smaller --dt)",
                            method_, scene_.id_a(ep.pair), scene_.id_b(ep.pair), ep.rebound_speed,
                            ep.impact_speed, ep.restitution, allowed, ep.separation, n, dt_),
                out);
            return;
        }
    }
    const Energy e = energy_of(scene_, index_, s);
    // What the scene can supply: the initial kinetic + elastic energy and
    // the drop in gravitational potential since t = 0.
    const double supply = e0_.kinetic + e0_.elastic + std::max(0.0, e0_.potential - e.potential);
    const double now = e.kinetic + e.elastic;
    if (now <= 2 * supply) return;
    std::string bodies;
    double top = -1;
    for (std::size_t i = 0; i < scene_.bodies.size(); ++i) // the body with most kinetic energy
        if (!scene_.bodies[i].fixed()) {
            std::size_t k = 0;
            while (static_cast<std::size_t>(index_[k]) != i)
                ++k;
            const double ki = 0.5 * scene_.bodies[i].mass * s.v[k].squaredNorm();
            if (!(ki <= top)) top = ki, bodies = scene_.bodies[i].id;
        }
    fail(fmt::format("{}: blow-up: kinetic + elastic energy {:.4g} J at t = {:.9g} s (step {}, dt "
                     "= {:g} s) is more than twice the {:.4g} J the scene can supply (initial "
                     "kinetic + elastic energy and gravity's work); most kinetic energy in body "
                     "{}; the step is too large for the contact stiffness or the scheme is "
                     "unstable here (try a smaller --dt)",
                     method_, now, t, n, dt_, supply, bodies),
         out);
}

} // namespace demlab::dem
