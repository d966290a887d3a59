// The reference solver at numerical extremes (issue 7): impact speeds over
// nine decades, stiffness 1e12, mass ratio 1e20, restitution 0.01 and 1 with
// both end rules, alpha 1/2 and 5/2, resting contacts (one ball, a stack of
// three), two simultaneous contacts on one body; each either within its
// stated accuracy (1e-10 relative, docs/reference-solver.md) of the closed
// forms (exact.hpp, independent of common/closed_forms) or a clear error.
#include "common/errors.hpp"
#include "exact.hpp"
#include "reference/solver.hpp"
#include "scenes.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using namespace demlab;
using Catch::Matchers::Contains;

namespace {

constexpr double stated = 1e-10; // the solver's stated accuracy (relative)
double rel(double a, double b) {
    return std::abs(a / b - 1);
}

// Power-law collision with the wall: x_max, t_c, e against the closed form.
void check_power(double m, double k, double alpha, double v, double r,
                 reference::Options opt = {}) {
    const double xm = test::exact::power_max_overlap(m, k, alpha, v);
    const double tc = test::exact::power_duration(m, k, alpha, v);
    const double gap = 0.5 * v * tc;
    const Scene s = test::ball_on_wall(PowerLaw{k, alpha, EndRule::overlap}, m, r, v, gap,
                                       gap / v + 1.5 * tc, tc / 4);
    const Result res = reference::solve(s, opt);
    REQUIRE(res.episodes.size() == 1);
    const Episode& e = res.episodes[0];
    INFO("v = " << v << " k = " << k << " alpha = " << alpha << ": x_max " << rel(e.max_overlap, xm)
                << ", t_c " << rel(e.duration(), tc) << ", e - 1 " << e.restitution - 1);
    CHECK(rel(e.max_overlap, xm) <= stated);
    CHECK(rel(e.duration(), tc) <= stated);
    CHECK(std::abs(e.restitution - 1) <= stated);
}

} // namespace

TEST_CASE("reference at extremes: Hertz impact speeds 1e-4 ... 1e5 m/s, closed-form scaling") {
    // x_max ~ v^(4/5), t_c ~ v^(-1/5): nine decades of speed, 7 of overlap.
    const double m = 4.18879e-3, k = 1e5;
    for (int d = -4; d <= 5; ++d)
        check_power(m, k, 1.5, std::pow(10.0, d), 0.01);
}

TEST_CASE("reference at extremes: stiffness 1e12 (linear and Hertz), alpha 1/2 and 5/2") {
    const double m = 1;
    check_power(m, 1e12, 1.5, 1.0, 1.0);
    check_power(m, 1e12, 1.0, 1.0, 1.0); // linear elastic: t_c = pi/omega = 3.1e-6 s
    check_power(4.18879e-3, 1e5, 0.5, 1e3, 0.01);
    for (double v : {1e-3, 1e3})
        check_power(4.18879e-3, 1e5, 2.5, v, 0.01);
}

TEST_CASE("reference at extremes: alpha 1/2 at 1e-3 m/s (overlap 1e-7 of the radius)") {
    // Was 2.1e-9 off in x_max and 1.4e-9 in e, silently: the overlap was
    // formed as R - (distance), losing ~eps R = 1.7e-9 of it, and the
    // displacement tolerance was scaled by R (1e-8 of this overlap). Now
    // the pair keeps its overlap as its own number and a body in contact
    // scales its displacement tolerance by the episode's estimated overlap.
    check_power(4.18879e-3, 1e5, 0.5, 1e-3, 0.01);
}

TEST_CASE("reference at extremes: alpha 1/2 at 1e-3 m/s after flights of 0.3 s and 1 s") {
    // The onset follows a long flight (1e-3 m, 1e6 times the overlap, folded
    // into the pair's overlap at the onset; CVODE's root refined by a Newton
    // step). Measured with radius-scaled displacement tolerances: x_max
    // 9.6e-11 and 9.8e-11 off, e 8.7e-11 (just inside); after 100 s (the
    // test below) 2.2e-10 and 1.9e-10. Now ~5e-13 and ~2e-11.
    const double m = 4.18879e-3, k = 1e5, v = 1e-3, r = 0.01;
    const double xm = test::exact::power_max_overlap(m, k, 0.5, v);
    const double tc = test::exact::power_duration(m, k, 0.5, v);
    for (double flight : {0.3, 1.0}) {
        const Scene s = test::ball_on_wall(PowerLaw{k, 0.5, EndRule::overlap}, m, r, v, v * flight,
                                           flight + 1.5 * tc, 0.25);
        reference::Report rep;
        const Result res = reference::solve(s, reference::Options{}, &rep);
        REQUIRE(res.episodes.size() == 1);
        const Episode& e = res.episodes[0];
        CAPTURE(flight);
        CHECK(rel(e.max_overlap, xm) <= stated);
        CHECK(rel(e.duration(), tc) <= stated);
        CHECK(std::abs(e.restitution - 1) <= stated);
        CHECK(rep.diagnostics.refined_roots >= 2); // onset and maximum at least
        CHECK(rep.diagnostics.warnings.empty());
    }
}

TEST_CASE("reference at extremes: power law sweep, alpha 1/2 ... 5/2 at 1e-3 ... 1e3 m/s") {
    // Danby's mass and stiffness, overlaps from 1e-7 to 47 times the radius
    // (a wall: the law is only a law of the overlap here).
    const double m = 4.18879e-3, k = 1e5;
    for (double alpha : {0.5, 1.0, 1.5, 2.0, 2.5})
        for (int d = -3; d <= 3; ++d)
            check_power(m, k, alpha, std::pow(10.0, d), 0.01);
}

TEST_CASE("reference at extremes: a contact too short for its absolute times is an error") {
    // alpha 1/2 at 1e-3 m/s after 100 s of flight: t_c = 3.4e-6 s, but onset
    // and separation are absolute times ~100 s in double precision, so the
    // duration is resolved to eps/2 (200 s) / t_c = 6.5e-9 only. Never a
    // silent result: an error naming the contact, the time and the bound,
    // or (warn) the result with the same text as a diagnostic.
    const double m = 4.18879e-3, k = 1e5, v = 1e-3, flight = 100;
    const double tc = test::exact::power_duration(m, k, 0.5, v);
    const Scene s = test::ball_on_wall(PowerLaw{k, 0.5, EndRule::overlap}, m, 0.01, v, v * flight,
                                       flight + 1.5 * tc, flight / 2);
    CHECK_THROWS_AS(reference::solve(s, reference::Options{}), NumericalError);
    CHECK_THROWS_WITH(reference::solve(s, reference::Options{}),
                      Contains("contact ball-floor") && Contains("resolved only to 6.5e-09") &&
                          Contains("from t = 100 s") && Contains("(in contact: ball-floor)") &&
                          Contains("stated accuracy 1e-10"));
    reference::Options o;
    o.inaccuracy = reference::Inaccuracy::warn;
    reference::Report rep;
    const Result res = reference::solve(s, o, &rep);
    REQUIRE(res.episodes.size() == 1);
    REQUIRE(rep.diagnostics.warnings.size() == 1);
    CHECK_THAT(rep.diagnostics.warnings[0], Contains("ball-floor") && Contains("6.5e-09"));
    const Episode& e = res.episodes[0];
    // what is resolvable stays right (2.2e-10 and 1.9e-10 off with
    // radius-scaled displacement tolerances)
    CHECK(rel(e.max_overlap, test::exact::power_max_overlap(m, k, 0.5, v)) <= stated);
    CHECK(std::abs(e.restitution - 1) <= stated);
    // the duration really misses the stated accuracy, within the bound
    const double err = rel(e.duration(), tc);
    INFO("duration error " << err);
    CHECK(err > stated);
    CHECK(err <= 6.5e-9);
}

TEST_CASE("reference at extremes: spheres whose overlap reaches the sum of the radii fail") {
    // alpha 5/2 at 100 m/s: x_max = 0.25 m, 13 R: the centres would pass.
    const double m = 4.18879e-3, k = 1e5, v = 100, r = 0.01;
    const double tc = test::exact::power_duration(m, k, 2.5, v);
    const Scene s = test::two_spheres(PowerLaw{k, 2.5, EndRule::overlap}, m, r, r, v, 0.01,
                                      0.01 / v + 1.5 * tc, tc / 4);
    CHECK_THROWS_WITH(reference::solve(s, reference::Options{}),
                      Contains("contact p-q") && Contains("sum of the radii"));
}

TEST_CASE("reference at extremes: restitution 0.01 and 1 with both end rules") {
    const double m = 0.5, k = 1e4, v = 2, r = 0.05, gap = 0.01;
    for (EndRule end : {EndRule::overlap, EndRule::force})
        for (double target : {0.01, 1.0}) {
            // zeta for the target (bisection on the independent closed form)
            double lo = 0, hi = end == EndRule::overlap ? 1.0 : 100.0;
            for (int i = 0; i < 200 && target < 1; ++i) {
                const double mid = 0.5 * (lo + hi);
                const test::exact::Linear L{m, k, 2 * mid * std::sqrt(m * k), v};
                const double e =
                    end == EndRule::overlap ? L.restitution_overlap() : L.restitution_force();
                (e > target ? lo : hi) = mid;
            }
            const double zeta = target < 1 ? 0.5 * (lo + hi) : 0.0;
            const test::exact::Linear L{m, k, 2 * zeta * std::sqrt(m * k), v};
            const double tc = end == EndRule::overlap ? L.duration_overlap() : L.duration_force();
            const double e_exact =
                end == EndRule::overlap ? L.restitution_overlap() : L.restitution_force();
            const Scene s =
                test::ball_on_wall(Linear{k, L.c, end}, m, r, v, gap, gap / v + 2 * tc, tc / 4);
            const Result res = reference::solve(s, reference::Options{});
            REQUIRE(res.episodes.size() == 1);
            const Episode& e = res.episodes[0];
            INFO("end " << (end == EndRule::overlap ? "overlap" : "force") << ", zeta " << zeta
                        << ": e " << e.restitution << " vs " << e_exact);
            CHECK(rel(e_exact, target) <= 1e-12); // the bisection itself
            CHECK(rel(e.restitution, e_exact) <= stated);
            CHECK(rel(e.duration(), tc) <= stated);
            CHECK(rel(e.max_overlap, L.max_overlap()) <= stated);
        }
}

TEST_CASE("reference at extremes: mass ratio 1e20 is the wall (and the immovable body)") {
    const double m = 4.18879e-3, k = 1e5, v = 4, r = 0.01;
    const Law law = PowerLaw{k, 1.5, EndRule::overlap};
    const double tc = test::exact::power_duration(m, k, 1.5, v);
    const double gap = v * tc / 3;
    for (double ratio : {1e20, infinite_mass}) {
        const Scene s = test::two_spheres(law, m, r, r, v, gap, gap / v + 1.5 * tc, tc / 4,
                                          Vec3::Zero(), ratio * m);
        const Result res = reference::solve(s, reference::Options{});
        REQUIRE(res.episodes.size() == 1);
        const Episode& e = res.episodes[0];
        CAPTURE(ratio);
        CHECK(rel(e.max_overlap, test::exact::power_max_overlap(m, k, 1.5, v)) <= stated);
        CHECK(rel(e.duration(), tc) <= stated);
        CHECK(std::abs(e.restitution - 1) <= stated);
        // the heavy body: finite, and moved at most by momentum conservation
        const Trajectory& tr = res.trajectory;
        const std::size_t last = tr.samples() - 1;
        CHECK(tr.vel(last, 1).allFinite());
        CHECK(tr.vel(last, 1).norm() <= 2.1 * v / ratio);
    }
}

TEST_CASE("reference at extremes: a ball and a stack of three settle at the overlaps n m g / k") {
    const double m = 1, r = 0.1, k = 1e5, zeta = 0.3, g = 9.81;
    for (int n : {1, 3}) {
        const Scene s = test::stack(n, m, r, k, zeta, 3.0); // 3 s: the slowest mode decays by e^-60
        const Result res = reference::solve(s, reference::Options{});
        const Trajectory& tr = res.trajectory;
        const std::size_t last = tr.samples() - 1;
        // floor contact carries n m g, contact i-(i+1) carries (n-1-i) m g
        const double x0 = r - tr.pos(last, 0).y();
        CAPTURE(n);
        CHECK(rel(x0, n * m * g / k) <= 1e-9);
        for (int i = 0; i + 1 < n; ++i) {
            const double xi = 2 * r - (tr.pos(last, i + 1) - tr.pos(last, i)).norm();
            CHECK(rel(xi, (n - 1 - i) * m * g / k) <= 1e-9);
        }
        for (int i = 0; i < n; ++i)
            CHECK(tr.vel(last, i).norm() <= 1e-9 * std::sqrt(g * r));
    }
}

TEST_CASE("reference at extremes: two simultaneous contacts on one body, symmetric") {
    // A and C hit B (at rest, between them) at the same instant with equal
    // speeds: B must not move, A and C rebound with the impact speed.
    const double m = 1, r = 0.1, k = 1e6, v = 1, gap = 0.01;
    const Scene s = test::sandwich(m, r, k, v, gap);
    const Result res = reference::solve(s, reference::Options{});
    REQUIRE(res.episodes.size() >= 2);
    const Trajectory& tr = res.trajectory;
    const std::size_t last = tr.samples() - 1;
    INFO("B at " << tr.pos(last, 1).x() << " moving " << tr.vel(last, 1).x());
    CHECK(std::abs(tr.pos(last, 1).x()) <= 1e-10 * r);
    CHECK(std::abs(tr.vel(last, 1).x()) <= 1e-10 * v);
    CHECK(std::abs(tr.vel(last, 0).x() + tr.vel(last, 2).x()) <= 1e-10 * v); // mirror images
    const double ke = 0.5 * m *
                      (tr.vel(last, 0).squaredNorm() + tr.vel(last, 1).squaredNorm() +
                       tr.vel(last, 2).squaredNorm());
    CHECK(rel(ke, m * v * v) <= stated);
}

TEST_CASE("reference at extremes: too many events is a clear error, never a short trajectory") {
    // An elastic ball bouncing under gravity: 3 events per contact.
    const Scene s = test::ball_on_wall(PowerLaw{1e6, 1.5, EndRule::overlap}, 1, 0.1, 0.1, 0.01, 1.0,
                                       0.1, Vec3(0, -9.81, 0));
    reference::Options o;
    o.max_events = 10;
    CHECK_THROWS_AS(reference::solve(s, o), NumericalError);
    CHECK_THROWS_WITH(reference::solve(s, o), Contains("more than 10 contact events") &&
                                                  Contains("t = ") && Contains("ball"));
}
