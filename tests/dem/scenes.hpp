// Scenes built in code for the engine tests, with their exact solutions.
#pragma once
#include "common/closed_forms.hpp"
#include "common/pair_values.hpp"
#include "common/scene.hpp"

#include <cmath>
#include <numbers>

namespace demlab::test {

inline Body ball(const std::string& id, double mass, double radius, Vec3 x, Vec3 v = Vec3::Zero()) {
    Body b;
    b.id = id;
    b.mass = mass;
    b.radius = radius;
    b.x = x;
    b.v = v;
    return b;
}

inline Wall floor_wall(const std::string& id = "floor", double half_width = INFINITY) {
    Wall w;
    w.id = id;
    w.point = Vec3::Zero();
    w.normal = Vec3::UnitY();
    w.half_width = half_width;
    return w;
}

inline Contact wall_contact(const Scene& s, int body, int wall, Law law) {
    Contact c;
    c.a = body;
    c.b = wall;
    c.b_is_wall = true;
    c.law = law;
    const PairValues pv = pair_values(s, c.key());
    c.m_eff = pv.m_eff;
    c.r_eff = pv.r_eff;
    return c;
}

inline Contact body_contact(const Scene& s, int a, int b, Law law) {
    Contact c;
    c.a = a;
    c.b = b;
    c.law = law;
    const PairValues pv = pair_values(s, c.key());
    c.m_eff = pv.m_eff;
    c.r_eff = pv.r_eff;
    return c;
}

/// A ball resting on a floor under gravity with the linear law F = k x + c v,
/// started `amp` (relative to the static overlap) above equilibrium: a
/// (damped) harmonic oscillator that never leaves contact. Period 1 s.
struct Oscillator {
    double m = 1, r = 1, g = 9.81;
    double k = 4 * std::numbers::pi * std::numbers::pi;
    double zeta = 0;
    double amp = 0.5;
    double c() const { return 2 * zeta * std::sqrt(m * k); }
    double x_eq() const { return m * g / k; }
    double omega() const { return std::sqrt(k / m); }
    /// Overlap deviation from equilibrium, exact.
    double u(double t) const {
        const double w0 = omega(), wd = w0 * std::sqrt(1 - zeta * zeta), A = amp * x_eq();
        return A * std::exp(-zeta * w0 * t) *
               (std::cos(wd * t) + zeta * w0 / wd * std::sin(wd * t));
    }
    double y(double t) const { return r - x_eq() - u(t); }
    double energy(double y, double vy) const {
        const double x = r - y;
        return 0.5 * m * vy * vy + 0.5 * k * x * x + m * g * y;
    }
    Scene scene(double end_time) const {
        Scene s;
        s.name = "oscillator";
        s.dimension = 2;
        s.end_time = end_time;
        s.sample_dt = end_time;
        s.gravity = Vec3(0, -g, 0);
        s.bodies.push_back(ball("A", m, r, Vec3(0, y(0), 0)));
        s.walls.push_back(floor_wall());
        s.contacts.push_back(wall_contact(s, 0, 0, Linear{k, c(), EndRule::overlap}));
        return s;
    }
};

/// Danby et al. (2013): p (r 0.01 m, 1000 kg/m^3, 4 m/s) hits fixed q (r 0.1 m)
/// head on; `gap` between the surfaces at t = 0.
struct Danby {
    double rp = 0.01, rq = 0.1, u0 = 4.0, k = 1e5, gap = 4e-4;
    double mp() const { return 1000.0 * 4.0 / 3.0 * std::numbers::pi * rp * rp * rp; }
    double t_impact() const { return gap / u0; }
    double x_max() const { return closed_form::power_max_overlap(mp(), k, 1.5, u0); }
    double t_c() const { return closed_form::power_collision_time(mp(), k, 1.5, u0); }
    Scene scene(Law law, double end_time) const {
        Scene s;
        s.name = "danby";
        s.dimension = 3;
        s.end_time = end_time;
        s.sample_dt = end_time / 100;
        s.bodies.push_back(ball("p", mp(), rp, Vec3::Zero(), Vec3(u0, 0, 0)));
        s.bodies.push_back(ball("q", infinite_mass, rq, Vec3(rp + rq + gap, 0, 0)));
        s.contacts.push_back(body_contact(s, 0, 1, law));
        return s;
    }
    Scene elastic(double end_time) const {
        return scene(PowerLaw{k, 1.5, EndRule::overlap}, end_time);
    }
};

} // namespace demlab::test
