// Scenes built in code for the engine tests, with their exact solutions.
#pragma once
#include "common/closed_forms.hpp"
#include "common/scene.hpp"
#include "common/scene_builder.hpp"
#include "shared_scenes.hpp"

#include <cmath>
#include <numbers>

namespace demlab::test {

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
        return SceneBuilder("oscillator", 2)
            .end_time(end_time)
            .sample_dt(end_time)
            .gravity(Vec3(0, -g, 0))
            .body("A", m, r, Vec3(0, y(0), 0))
            .wall("floor", Vec3::Zero())
            .contact("A", "floor", Linear{k, c(), EndRule::overlap})
            .build();
    }
};

/// A ball of mass m and radius 0.1 at 1 m/s straight down onto the floor
/// y = 0 with `law`, its surface `gap` above it. 2-D.
inline Scene dashpot(const Law& law, double m, double gap, double end_time, double sample_dt) {
    return SceneBuilder("dashpot", 2)
        .end_time(end_time)
        .sample_dt(sample_dt)
        .body("A", m, 0.1, Vec3(0, 0.1 + gap, 0), Vec3(0, -1, 0))
        .wall("floor", Vec3::Zero())
        .contact("A", "floor", law)
        .build();
}

/// A ball (1 kg, radius 1) between a floor and a ceiling 2 m above it, touching
/// both at rest and moving up at speed v: the undamped linear law with stiffness
/// k on either side, omega = sqrt(k) /s. 2-D.
inline Scene squeeze(double k, double end_time = 10.0, double sample_dt = 0.5, double v = 1.0) {
    const Law law = Linear{k, 0, EndRule::overlap};
    return SceneBuilder("squeeze", 2)
        .end_time(end_time)
        .sample_dt(sample_dt)
        .body("A", 1.0, 1.0, Vec3(0, 1, 0), Vec3(0, v, 0))
        .wall("bottom", Vec3::Zero())
        .wall("top", Vec3(0, 2, 0), -Vec3::UnitY())
        .contact("A", "bottom", law)
        .contact("A", "top", law)
        .build();
}

/// Danby et al. (2013): p (r 0.01 m, 1000 kg/m^3, 4 m/s) hits fixed q (r 0.1 m)
/// head on; `gap` between the surfaces at t = 0.
struct Danby {
    double rp = 0.01, rq = 0.1, u0 = 4.0, k = 1e5, gap = 4e-4;
    double mass = 0; // p's mass when positive (else from its density)
    double mp() const {
        return mass > 0 ? mass : 1000.0 * 4.0 / 3.0 * std::numbers::pi * rp * rp * rp;
    }
    double t_impact() const { return gap / u0; }
    double x_max() const { return closed_form::power_max_overlap(mp(), k, 1.5, u0); }
    double t_c() const { return closed_form::power_collision_time(mp(), k, 1.5, u0); }
    /// q of mass mq (fixed unless given).
    Scene scene(Law law, double end_time, double mq = infinite_mass) const {
        return SceneBuilder("danby")
            .end_time(end_time)
            .sample_dt(end_time / 100)
            .body("p", mp(), rp, Vec3::Zero(), Vec3(u0, 0, 0))
            .body("q", mq, rq, Vec3(rp + rq + gap, 0, 0))
            .contact("p", "q", law)
            .build();
    }
    Scene elastic(double end_time) const {
        return scene(PowerLaw{k, 1.5, EndRule::overlap}, end_time);
    }
};

} // namespace demlab::test
