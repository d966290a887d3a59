// The fixed-step engine on Chung & Ooi's points: each point's problem as a
// detected many-body scene (a sphere on a plane wall, or two spheres, moving
// in the plane z = const), run by one scheme at dt = the point's reference
// contact duration / steps, from a short free flight before the onset to
// well past the separation, and its bodies after measured as the
// reference's are. Free flight has no force (the problems have no gravity),
// so starting before the onset changes nothing but lets the engine find the
// onset as it would in a scene.
#include "common/errors.hpp"
#include "common/scene.hpp"
#include "dem/granular.hpp"
#include "studies/chung_ooi.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

namespace demlab::studies::chung_ooi {

namespace {

constexpr double lead = 0.05; // free flight before the onset, in contact durations
constexpr double tail = 1.0;  // run on after the reference's separation, in contact durations

Body body_of(const ob::Sphere& s, const char* id, const Vec3& shift, double back) {
    Body b;
    b.id = id;
    b.mass = s.mass;
    b.radius = s.radius;
    b.x = shift +
          Vec3(s.position.x() - back * s.velocity.x(), s.position.y() - back * s.velocity.y(), 0);
    b.v = Vec3(s.velocity.x(), s.velocity.y(), 0);
    b.w = Vec3(0, 0, s.spin);
    return b;
}

// The point's problem as a scene, onset (at the reference's onset time)
// `back` seconds after its start; the box is wide enough for the whole run.
Scene scene_of(const ob::Problem& p, double back, double span, const Vec3& shift, double half) {
    Scene s;
    s.name = "chung-ooi point";
    s.source = "chung-ooi (built in code)";
    s.detected = true;
    s.box = Box{shift - Vec3::Constant(half), shift + Vec3::Constant(half), {false, false, false}};
    s.end_time = span;
    s.sample_dt = span;
    s.bodies.push_back(body_of(p.a, "a", shift, back));
    ContactRule r;
    r.law = p.law;
    r.friction = p.friction;
    r.where = "chung-ooi";
    if (p.b) {
        s.bodies.push_back(body_of(*p.b, "b", shift, back));
    } else {
        Wall w;
        w.id = "plane";
        w.point = shift + Vec3(p.wall.point.x(), p.wall.point.y(), 0);
        w.normal = Vec3(p.wall.normal.x(), p.wall.normal.y(), 0);
        s.walls.push_back(w);
        r.kind = ContactRule::Kind::bodies_with_wall;
        r.wall = 0;
    }
    s.rules.push_back(r);
    return s;
}

ob::Bodies engine_after(const Point& pt, const ob::Result& ref, const std::string& method,
                        int steps) {
    const ob::Problem& p = pt.problem;
    const double tc = ref.separation - ref.onset;
    const double back = lead * tc + ref.onset;
    const double span = back + (1 + tail) * tc;
    double reach = p.a.radius + p.a.velocity.norm() * span;
    if (p.b) reach += p.b->radius + p.b->velocity.norm() * span;
    const double half = 4 * reach + std::abs(p.a.position.y()) + std::abs(p.a.position.x());
    const Vec3 shift = Vec3::Constant(half);
    const Scene s = scene_of(p, back, span, shift, half);
    dem::ManyOptions o;
    o.method = method;
    o.dt = tc / steps;
    o.threads = 1;
    ob::Bodies after; // Eigen leaves its vectors unset: b's stay zero for a wall
    after.xa = after.va = after.xb = after.vb = ob::Vec2::Zero();
    after.wa = p.a.spin;
    if (p.b) after.wb = p.b->spin;
    bool sampled = false;
    dem::run_many(s, o, [&](const dem::ManySample& m) {
        if (m.step == 0) return;
        sampled = true;
        for (std::size_t k = 0; k < m.id.size(); ++k) {
            const ob::Vec2 x(m.x[k] - shift.x(), m.y[k] - shift.y()), v(m.vx[k], m.vy[k]);
            const double w = m.wz.empty() ? (m.id[k] == 0 ? p.a.spin : after.wb) : m.wz[k];
            if (m.id[k] == 0)
                after.xa = x, after.va = v, after.wa = w;
            else
                after.xb = x, after.vb = v, after.wb = w;
        }
    });
    if (!sampled)
        throw NumericalError(NumericalKind::inaccuracy,
                             fmt::format("chung-ooi: the engine ({}) gave no final state", method));
    return after;
}

} // namespace

EngineCurve engine_curve(const Curve& c, const std::string& method, int steps) {
    EngineCurve e;
    e.label = fmt::format("{} t_c/{}", method, steps);
    e.test = c.c.test;
    e.material = c.c.material.name;
    e.method = method;
    e.steps_per_contact = steps;
    for (std::size_t i = 0; i < c.rows.size(); ++i) {
        const ob::Result& ref = c.rows[i].ref;
        e.before.push_back(ref.before);
        e.after.push_back(ref.contact ? engine_after(c.c.points[i], ref, method, steps)
                                      : ref.before);
    }
    return e;
}

EngineError engine_error(const Curve& c, const EngineCurve& e) {
    EngineError out;
    const auto worse = [](double& to, double a, double b) {
        if (std::isfinite(a) && std::isfinite(b)) to = std::max(to, std::abs(a - b));
    };
    for (std::size_t i = 0; i < e.after.size() && i < c.rows.size(); ++i) {
        const Point& p = c.c.points[i];
        const Row& r = c.rows[i];
        const Quantities q = quantities(p, r.ref, e.after[i]);
        const ob::Vec2 rel = p.problem.a.velocity -
                             (p.problem.b ? p.problem.b->velocity : ob::Vec2(ob::Vec2::Zero()));
        const double speed = rel.norm();
        worse(out.en, q.en, r.q.en);
        worse(out.et, q.et, r.q.et);
        if (speed > 0)
            worse(out.spin, p.problem.a.radius * q.spin / speed,
                  p.problem.a.radius * r.q.spin / speed);
        worse(out.angle, q.angle, r.q.angle);
    }
    return out;
}

} // namespace demlab::studies::chung_ooi
