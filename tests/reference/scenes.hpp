// Scenes built in code for the reference-solver tests (no files needed).
#pragma once
#include "common/pair_values.hpp"
#include "common/scene.hpp"

#include <numbers>

namespace demlab::test {

inline double sphere_mass(double density, double radius) {
    return density * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
}

/// A ball of mass m and radius r moving along -y towards the wall y = 0,
/// its surface `gap` above it, at speed v. 2-D.
inline Scene ball_on_wall(const Law& law, double m, double r, double v, double gap, double end_time,
                          double sample_dt, Vec3 gravity = Vec3::Zero(),
                          Vec3 offset = Vec3::Zero()) {
    Scene s;
    s.name = "ball-on-wall";
    s.dimension = 2;
    s.end_time = end_time;
    s.sample_dt = sample_dt;
    s.gravity = gravity;
    Body b;
    b.id = "ball";
    b.mass = m;
    b.radius = r;
    b.x = offset + Vec3(0, r + gap, 0);
    b.v = Vec3(0, -v, 0);
    s.bodies.push_back(b);
    Wall w;
    w.id = "floor";
    w.point = offset;
    s.walls.push_back(w);
    Contact c;
    c.a = 0;
    c.b = 0;
    c.b_is_wall = true;
    c.law = law;
    const PairValues pv = pair_values(s, c.key());
    c.m_eff = pv.m_eff;
    c.r_eff = pv.r_eff;
    s.contacts.push_back(c);
    return s;
}

/// Danby's test: particle p (radius rp, mass m) at speed v towards the
/// immovable particle q (radius rq) at `offset`, surface gap `gap`. 2-D.
inline Scene two_spheres(const Law& law, double m, double rp, double rq, double v, double gap,
                         double end_time, double sample_dt, Vec3 offset = Vec3::Zero()) {
    Scene s;
    s.name = "two-spheres";
    s.dimension = 2;
    s.end_time = end_time;
    s.sample_dt = sample_dt;
    Body p;
    p.id = "p";
    p.mass = m;
    p.radius = rp;
    p.x = offset + Vec3(0, rp + rq + gap, 0);
    p.v = Vec3(0, -v, 0);
    Body q;
    q.id = "q";
    q.mass = infinite_mass;
    q.radius = rq;
    q.x = offset;
    s.bodies = {p, q};
    Contact c;
    c.a = 0;
    c.b = 1;
    c.law = law;
    const PairValues pv = pair_values(s, c.key());
    c.m_eff = pv.m_eff;
    c.r_eff = pv.r_eff;
    s.contacts.push_back(c);
    return s;
}

} // namespace demlab::test
