// The many-body engine's frictional contact scored against the frictional
// reference (reference/oblique.hpp) on one oblique sphere-wall impact: the
// rebound velocity and spin converge to the reference's as the step falls,
// at the splitting schemes' realised order (docs/friction.md, "Realised
// orders", gives the figures).
#include "dem/granular.hpp"
#include "reference/oblique.hpp"

#include <catch2/catch.hpp>
#include <fmt/core.h>

#include <cmath>
#include <vector>

using namespace demlab;
namespace ob = demlab::reference::oblique;

namespace {

// Chung & Ooi's test 4 sphere (alumina, R = 2.5 mm) on a rigid plane at
// 3.9 m/s, elastic Hertz contact, mu = 0.092, Mindlin springs from the
// material (E* = E / (1 - nu^2) against a rigid plane, G* = G / (2 - nu)).
constexpr double R = 2.5e-3, rho = 4000, E = 3.8e11, nu = 0.23, mu = 0.092, speed = 3.9;
const double mass = rho * 4.0 / 3.0 * M_PI * R * R * R;
const double e_star = E / (1 - nu * nu);
const double g_star = E / (2 * (1 + nu)) / (2 - nu);

struct Impact {
    Law law;
    Friction friction;
    double vx, vy; // approach velocity (the wall is y = 0)
};

Impact impact(double angle_deg, double damping) {
    const double a = angle_deg * M_PI / 180;
    Friction f;
    f.mu = mu;
    f.model = Tangential::mindlin;
    f.kt = 8 * g_star * std::sqrt(R);
    f.damping = damping;
    return {Hertz{4.0 / 3.0 * e_star * std::sqrt(R)}, f, speed * std::sin(a), -speed * std::cos(a)};
}

constexpr double gap = 0.02 * R; // the sphere starts this far from the wall

ob::Result solve_reference(const Impact& im) {
    ob::Problem p;
    p.a = {R, mass, 0, {0, R + gap}, {im.vx, im.vy}, 0};
    p.wall = {{0, 0}, {0, 1}};
    p.law = im.law;
    p.friction = im.friction;
    return ob::solve(p);
}

struct After {
    double vx, vy, w;
};

After engine(const Impact& im, double dt, double end_time, const char* method) {
    Scene s;
    s.name = "oblique";
    s.source = "oblique (built in code)";
    s.end_time = end_time;
    s.sample_dt = end_time;
    Body b;
    b.id = "ball";
    b.mass = mass;
    b.radius = R;
    b.x = Vec3(0.05, R + gap, 0.05);
    b.v = Vec3(im.vx, im.vy, 0);
    s.bodies.push_back(b);
    Wall w;
    w.id = "plane";
    s.walls.push_back(w);
    s.box = Box{Vec3::Zero(), Vec3(0.1, 0.1, 0.1), {false, false, false}};
    s.detected = true;
    ContactRule r;
    r.kind = ContactRule::Kind::bodies_with_wall;
    r.wall = 0;
    r.law = im.law;
    r.friction = im.friction;
    r.where = "test rule";
    s.rules.push_back(r);
    dem::ManyOptions o;
    o.method = method;
    o.dt = dt;
    After a{};
    dem::run_many(s, o, [&](const dem::ManySample& m) { a = {m.vx[0], m.vy[0], m.wz[0]}; });
    return a;
}

// The error of the rebound against the reference, relative to the impact
// speed (the spin as R w).
double error(const After& a, const ob::Result& ref) {
    return std::max({std::abs(a.vx - ref.after.va.x()), std::abs(a.vy - ref.after.va.y()),
                     R * std::abs(a.w - ref.after.wa)}) /
           speed;
}

} // namespace

TEST_CASE("An oblique frictional impact converges to the frictional reference",
          "[granular][friction][reference]") {
    // 20 degrees: stick, then slip, then stick again (the compliant regime);
    // 60 degrees: gross sliding after the onset's brief stick
    for (double angle : {20.0, 60.0}) {
        for (double damping : {0.0, 0.3}) {
            CAPTURE(angle, damping);
            const Impact im = impact(angle, damping);
            const ob::Result ref = solve_reference(im);
            REQUIRE(ref.contact);
            const double tc = ref.separation - ref.onset;
            const double end = ref.separation + 0.5 * tc;
            for (const char* m : {"verlet", "se"}) {
                CAPTURE(m);
                std::vector<double> err;
                for (int per : {50, 100, 200, 400})
                    err.push_back(error(engine(im, tc / per, end, m), ref));
                for (std::size_t k = 0; k + 1 < err.size(); ++k)
                    WARN(fmt::format("{} deg, damping {}, {}: t_c/{}: error {:.3e}, ratio {:.2f}",
                                     angle, damping, m, 50 << k, err[k], err[k] / err[k + 1]));
                // converging: the error at t_c/400 is small and well below t_c/50's
                CHECK(err.back() < 2e-3);
                CHECK(err.back() < 0.25 * err.front());
            }
        }
    }
}

// The generic schemes carry the springs and the angular velocity in their
// state (dem/granular_generic_friction.hpp). The rebound's tangential
// error (vx and R w) falls as its normal error (vy) does: the tangential
// update is at the normal one's time level, stage by stage. Both fall at
// about the second order, not the fourth of rk4 or abm4: the Hertz onset
// (x^1.5) and the Coulomb switches are kinks of the force, and a step
// across a kink errs by O(dt^2) (docs/friction.md, "Every scheme on
// friction", has the figures and the Chung & Ooi tests).
TEST_CASE("A generic scheme on an oblique frictional impact converges at its order",
          "[granular][friction][reference]") {
    for (double angle : {20.0, 60.0}) { // stick-slip-stick; gross sliding
        const Impact im = impact(angle, 0.0);
        const ob::Result ref = solve_reference(im);
        REQUIRE(ref.contact);
        const double tc = ref.separation - ref.onset;
        const double end = ref.separation + 0.5 * tc;
        for (const char* m : {"rk2", "rk4", "ab2", "ab4", "abm4", "gear"}) {
            CAPTURE(angle, m);
            std::vector<double> err, normal, tangential;
            for (int per : {50, 100, 200, 400}) {
                const After a = engine(im, tc / per, end, m);
                err.push_back(error(a, ref));
                normal.push_back(std::abs(a.vy - ref.after.va.y()) / speed);
                tangential.push_back(
                    std::max(std::abs(a.vx - ref.after.va.x()), R * std::abs(a.w - ref.after.wa)) /
                    speed);
            }
            for (std::size_t k = 0; k < err.size(); ++k)
                WARN(fmt::format("{} deg, {}: t_c/{}: error {:.3e} (normal {:.3e}, tangential "
                                 "{:.3e})",
                                 angle, m, 50 << k, err[k], normal[k], tangential[k]));
            // from t_c/50 to t_c/400 the error falls by more than 2^(3 * 5/3),
            // a realised order of at least 5/3, and its tangential part by
            // more than 16, at least 4/3: more than a first-order tangential
            // update (as Xue et al. 2023 find in common ones) would give, 8
            CHECK(err.front() / err.back() > 32);
            CHECK(tangential.front() / tangential.back() > 16);
            CHECK(err.back() < 2e-5);
        }
    }
}

// Near-normal incidence (3 degrees, Chung & Ooi's test 4 sphere): the
// contact sticks from its onset to near its end, so the spring's start
// stays in the rebound. A multistep scheme's history of a newborn spring
// restarts as a smooth motion through its onset start (Adams: past rates u;
// Gear: r2 = dt^2 u / 2, r3 = r4 = 0). Measured falls of the tangential
// error from t_c/50 to t_c/400: ab2 84, ab4 110, abm4 833, gear 1012; with
// the history of the jump of ds/dt at the onset kept instead (before the
// restart) 16, 3.7, 12.6 and 12.0, about first order (docs/friction.md,
// "Every scheme on friction"). The bound 24 is an order above 1.5.
TEST_CASE("A multistep scheme restarts a newborn spring's history: second order at near-normal "
          "incidence",
          "[granular][friction][reference]") {
    const Impact im = impact(3.0, 0.0);
    const ob::Result ref = solve_reference(im);
    REQUIRE(ref.contact);
    const double tc = ref.separation - ref.onset;
    const double end = ref.separation + 0.5 * tc;
    for (const char* m : {"ab2", "ab4", "abm4", "gear"}) {
        CAPTURE(m);
        std::vector<double> tangential;
        for (int per : {50, 100, 200, 400}) {
            const After a = engine(im, tc / per, end, m);
            tangential.push_back(
                std::max(std::abs(a.vx - ref.after.va.x()), R * std::abs(a.w - ref.after.wa)) /
                speed);
        }
        for (std::size_t k = 0; k < tangential.size(); ++k)
            WARN(fmt::format("3 deg, {}: t_c/{}: tangential error {:.3e}", m, 50 << k,
                             tangential[k]));
        CHECK(tangential.front() / tangential.back() > 24);
    }
}
