// The tangential measure's reference (tradeoff_tangential.hpp): a scene of
// one frictional impact turned into reference::oblique's problem, and a
// run's rebound scored against it.
#include "studies/tradeoff_tangential.hpp"

#include "common/errors.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace demlab::studies {
namespace ob = reference::oblique;

namespace {

constexpr const char* what = "a scene of one frictional impact in the x-y plane: one sphere and "
                             "a bodies-with-wall rule, or two spheres and an all-body-pairs rule, "
                             "with mu > 0 and no gravity";

[[noreturn]] void refuse(const std::string& flag, const Scene& s, const std::string& why) {
    throw InputError(fmt::format("{} tangential: {}: {}; the measure needs {} (the frictional "
                                 "reference, reference/oblique.hpp, solves exactly that)",
                                 flag, s.source, why, what));
}

ob::Sphere sphere_of(const Body& b) {
    ob::Sphere s;
    s.radius = b.radius;
    s.mass = b.mass;
    s.position = {b.x.x(), b.x.y()};
    s.velocity = {b.v.x(), b.v.y()};
    s.spin = b.w.z();
    return s;
}

} // namespace

TangentialReference tangential_reference(const Scene& s, const std::string& flag) {
    if (!s.frictional()) refuse(flag, s, "no contact has friction (mu = 0)");
    if (!s.detected)
        refuse(flag, s,
               "its contacts are declared pairs, which no engine runs with friction; give the "
               "sphere by a [[fill]] (count = 1) so that its contacts are rules");
    if (s.rules.size() != 1)
        refuse(flag, s, fmt::format("it has {} contact rules, not one", s.rules.size()));
    const ContactRule& rule = s.rules[0];
    const bool wall = rule.kind == ContactRule::Kind::bodies_with_wall;
    const std::size_t want = wall ? 1 : 2;
    if (s.bodies.size() != want)
        refuse(flag, s,
               fmt::format("its {} rule meets {} bodies, not {}",
                           wall ? "bodies-with-wall" : "all-body-pairs", s.bodies.size(), want));
    if (!rule.friction.active()) refuse(flag, s, rule.where + " has no friction");
    if (rule.friction.rolling_mu > 0)
        refuse(flag, s, rule.where + " has rolling resistance, which the reference does not model");
    if (!s.gravity.isZero(0)) refuse(flag, s, "it has gravity");
    for (const Body& b : s.bodies) {
        if (b.fixed()) refuse(flag, s, fmt::format("body \"{}\" is fixed", b.id));
        if (s.dimension == 3 && (b.v.z() != 0 || b.w.x() != 0 || b.w.y() != 0))
            refuse(flag, s,
                   fmt::format("body \"{}\" moves out of the x-y plane or spins about an axis "
                               "other than z",
                               b.id));
    }
    if (s.dimension == 3 && !wall && s.bodies[0].x.z() != s.bodies[1].x.z())
        refuse(flag, s, "the two spheres' centres are not in one plane z = const");

    TangentialReference r;
    r.plane_z = s.dimension == 3;
    ob::Problem& p = r.problem;
    p.a = sphere_of(s.bodies[0]);
    p.law = rule.law;
    p.friction = rule.friction;
    if (wall) {
        const Wall& w = s.walls[static_cast<std::size_t>(rule.wall)];
        if (w.normal.z() != 0)
            refuse(flag, s, fmt::format("wall \"{}\" is not perpendicular to the x-y plane", w.id));
        if (std::isfinite(w.half_width))
            refuse(flag, s, fmt::format("wall \"{}\" has a finite half_width", w.id));
        p.wall.point = {w.point.x(), w.point.y()};
        p.wall.normal = {w.normal.x(), w.normal.y()};
    } else {
        p.b = sphere_of(s.bodies[1]);
    }
    r.speed = (p.a.velocity - (p.b ? p.b->velocity : ob::Vec2(ob::Vec2::Zero()))).norm();
    const auto t0 = std::chrono::steady_clock::now();
    r.result = ob::solve(p);
    r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!r.result.contact) refuse(flag, s, "its bodies never touch");
    r.duration = r.result.separation - r.result.onset;
    if (!(r.result.separation < s.end_time))
        refuse(flag, s,
               fmt::format("the contact ends at t = {:.6g} s, after end_time = {:g} s; lengthen "
                           "end_time",
                           r.result.separation, s.end_time));
    return r;
}

TangentialErrors tangential_errors(const TangentialReference& ref, std::span<const std::int32_t> id,
                                   std::span<const double> vx, std::span<const double> vy,
                                   std::span<const double> wz) {
    const ob::Result& R = ref.result;
    TangentialErrors e;
    for (std::size_t k = 0; k < id.size(); ++k) {
        const bool a = id[k] == 0;
        const ob::Sphere& body = a ? ref.problem.a : *ref.problem.b;
        const ob::Vec2 dv = ob::Vec2(vx[k], vy[k]) - (a ? R.after.va : R.after.vb);
        const double w = wz.empty() ? body.spin : wz[k];
        e.velocity = std::max(e.velocity, std::abs(dv.dot(R.t0)));
        e.normal = std::max(e.normal, std::abs(dv.dot(R.n0)));
        e.spin = std::max(e.spin, body.radius * std::abs(w - (a ? R.after.wa : R.after.wb)));
    }
    e.velocity /= ref.speed, e.normal /= ref.speed, e.spin /= ref.speed;
    return e;
}

} // namespace demlab::studies
