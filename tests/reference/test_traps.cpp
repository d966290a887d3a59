// One test per known trap of event-driven integration with CVODE
// (docs/reference-solver.md, "Traps"). Each test shows the trap is met in
// its scene (a diagnostic counter, or the contact lost when the guard is
// switched off) and that the result is still right.
#include "common/errors.hpp"
#include "common/scene_builder.hpp"
#include "exact.hpp"
#include "reference/hybrid.hpp"
#include "reference/run.hpp"
#include "reference/solver.hpp"
#include "scenes.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using namespace demlab;

namespace {
const double m = test::sphere_mass(1000, 0.01);
constexpr double k = 1e5, u0 = 4.0;
} // namespace

TEST_CASE("trap: a root function exactly 0 at the start or restart time") {
    // The ball touches the wall at t = 0 (overlap exactly 0) moving in.
    // CVODE ignores a root function that is 0 at the initial time, so a
    // mode taken from the sign of the root function would leave the pair
    // free and the ball would pass through the wall. The mode comes from
    // the state: at a boundary, from the sign of the overlap rate.
    const double alpha = 1.5, r = 0.01;
    const double tc = test::exact::power_duration(m, k, alpha, u0);
    const Scene s = test::ball_on_wall(PowerLaw{k, alpha}, m, r, u0, 0.0, 2 * tc, tc / 20);
    REQUIRE(s.bodies[0].x.y() == r); // exactly touching
    reference::Report rep;
    const Result res = reference::solve(s, reference::Options{}, &rep);
    CHECK(rep.diagnostics.boundary_decisions >= 1);
    REQUIRE(res.episodes.size() == 1);
    const Episode& e = res.episodes[0];
    CHECK(e.onset == 0);
    CHECK(std::abs(e.max_overlap / test::exact::power_max_overlap(m, k, alpha, u0) - 1) <= 1e-10);
    CHECK(std::abs(e.duration() / tc - 1) <= 1e-10);
}

TEST_CASE("trap: two sign changes of the overlap inside one step (a grazing pass)") {
    // p flies past the immovable q with an offset b just below rp + rq: the
    // overlap is positive only for a moment. In free flight CVODE's steps
    // grow without bound (the motion is a polynomial), so the overlap goes
    // - + - inside one step and no root is seen. The closest-approach root
    // (overlap rate from + to -) stops inside the pass; CVODE's root search
    // then finds the onset before it.
    const double rp = 0.01, rq = 0.1, R = rp + rq, depth = 1e-5 * R;
    const double b = R - depth, L = 10.0; // 10 m of flight before the pass
    // One output, at the end (an output time inside the pass would let
    // CVODE see the overlap there).
    const double T = 2.7 * L / u0;
    const Scene s = SceneBuilder("graze", 2)
                        .end_time(T)
                        .sample_dt(T)
                        .body("p", m, rp, Vec3(-L, b, 0), Vec3(u0, 0, 0))
                        .body("q", infinite_mass, rq, Vec3::Zero())
                        .contact("p", "q", PowerLaw{k, 1.5})
                        .build();
    // Straight-line motion until the onset: |(-L + u0 t, b)| = R.
    const double t_on = (L - std::sqrt(depth * (2 * R - depth))) / u0;

    reference::Options off;
    off.closest_approach_roots = false;
    CHECK(reference::solve(s, off).episodes.empty()); // the trap: the contact is lost

    reference::Report rep;
    const Result res = reference::solve(s, reference::Options{}, &rep);
    REQUIRE(res.episodes.size() == 1);
    const Episode& e = res.episodes[0];
    CHECK(std::abs(e.onset - t_on) <= 1e-13 * t_on); // CVODE locates roots to ~100 eps t
    CHECK(e.max_overlap > 0);
    CHECK(e.max_overlap <= depth);
    CHECK(e.restitution == Approx(1).epsilon(1e-8));
}

TEST_CASE("trap: the right-hand side is evaluated past a root") {
    // CVODE steps past the separation and interpolates back, so contact
    // forces are evaluated at negative overlap. The laws use odd
    // extensions copysign(|x|^p, x): finite, continuous, no pow of a
    // negative number (which would be NaN for alpha = 1/2 or x^(1/4)).
    const double alpha = 0.5;
    const double tc = test::exact::power_duration(m, k, alpha, u0);
    const Scene s =
        test::two_spheres(PowerLaw{k, alpha}, m, 0.01, 0.1, u0, 4e-4, 2e-4 + 1.5 * tc, tc / 20);
    reference::Report rep;
    const Result res = reference::solve(s, reference::Options{}, &rep);
    CHECK(rep.diagnostics.rhs_past_root > 0);
    REQUIRE(res.episodes.size() == 1);
    CHECK(std::abs(res.episodes[0].duration() / tc - 1) <= 1e-10);
    for (const Vec3& x : res.trajectory.x)
        CHECK(x.allFinite());
    // The model itself: a contact force at negative overlap is finite.
    Scene t = test::ball_on_wall(Tsuji{2000, 0.4}, 40, 1.0, 1.0, 0.0, 1.0, 0.1);
    reference::detail::Model model(t);
    model.pairs[0].mode = reference::detail::Mode::contact;
    std::vector<double> y(model.size()), yd(model.size());
    model.initial_state(y.data());
    y[1] = 1e-3; // the ball 1 mm off the wall: overlap -1e-3
    REQUIRE(model.kinematics(0, y.data()).x < 0);
    CHECK(model.rhs(y.data(), yd.data()) == 0);
    for (double a : yd)
        CHECK(std::isfinite(a));
}

TEST_CASE("trap: CVODE's default of 500 steps per call is too few") {
    // A ball resting on a linear spring under gravity, oscillating about
    // its equilibrium (never leaving the wall) for 400 periods, with one
    // output at the end: one CVode call takes thousands of steps.
    const double mb = 1.0, kb = 1e4, g = 9.81, r = 0.1;
    const double xe = mb * g / kb, A = 0.5 * xe, w = std::sqrt(kb / mb);
    const double T = 400 * 2 * std::numbers::pi / w;
    Scene s = test::ball_on_wall(Linear{kb, 0.0}, mb, r, 0.0, 0.0, T, T, Vec3(0, -g, 0));
    s.bodies[0].x.y() = r - xe - A; // overlap xe + A, at rest: x(t) = xe + A cos(w t)
    reference::Options opt;
    opt.method = reference::Method::adams;
    reference::Report rep;
    const Result res = reference::solve(s, opt, &rep);
    CHECK(rep.diagnostics.root_returns <= 1); // at most the maximum overlap at t = 0+
    CHECK(res.cost.steps > 5000);
    REQUIRE(res.episodes.size() == 1);
    CHECK(std::isnan(res.episodes[0].separation));
    const double y_exact = r - (xe + A * std::cos(w * T));
    CAPTURE(res.cost.steps, (res.trajectory.pos(1, 0).y() - y_exact) / A);
    // The error grows with the number of steps: at most the sum of the
    // per-step tolerances (measured: 2.8e-9 A after 63 000 steps).
    const double steps = static_cast<double>(res.cost.steps);
    CHECK(std::abs(res.trajectory.pos(1, 0).y() - y_exact) <= steps * opt.rtol * A);

    // With CVODE's default the same solve fails, naming the flag, the time
    // and the bodies in contact.
    opt.max_steps = 500;
    try {
        reference::solve(s, opt);
        FAIL("expected a NumericalError");
    } catch (const NumericalError& e) {
        const std::string what = e.what();
        CHECK_THAT(what, Catch::Contains("CV_TOO_MUCH_WORK"));
        CHECK_THAT(what, Catch::Contains("t = "));
        CHECK_THAT(what, Catch::Contains("ball-floor"));
    }
}

TEST_CASE("trap: the overlap is a small difference of large positions") {
    // Danby's Hertz collision 1e6 m from the origin: positions carry about
    // 1e-10 m of rounding, the overlap is 3.7e-3 m. Displacements since the
    // last restart and per-pair relative positions keep its digits.
    const double alpha = 1.5, gap = 4e-4;
    const double tc = test::exact::power_duration(m, k, alpha, u0);
    const double xmax = test::exact::power_max_overlap(m, k, alpha, u0);
    const Vec3 far(1e6, -3e6, 0);
    const Scene s = test::two_spheres(PowerLaw{k, alpha}, m, 0.01, 0.1, u0, gap, 2 * gap / u0 + tc,
                                      tc / 50, far);
    const Result res = reference::solve(s, reference::Options{});
    REQUIRE(res.episodes.size() == 1);
    const Episode& e = res.episodes[0];
    CHECK(std::abs(e.max_overlap / xmax - 1) <= 1e-10);
    CHECK(std::abs(e.duration() / tc - 1) <= 1e-10);
    CHECK(std::abs(e.rebound_speed / u0 - 1) <= 1e-10);
}

TEST_CASE("simultaneous events: a ball into a corner touches both walls at once") {
    // Floor y = 0 and wall x = 0; the ball moves at (-u, -u) with equal
    // gaps, so both onsets (and maxima, separations) coincide. The normals
    // are orthogonal: each contact is an exact one-dimensional collision.
    const double alpha = 1.5, r = 0.01, gap = 4e-4;
    const double tc = test::exact::power_duration(m, k, alpha, u0);
    const Law law = PowerLaw{k, alpha};
    const Scene s = SceneBuilder("corner", 2)
                        .end_time(2 * gap / u0 + tc)
                        .sample_dt(tc / 10)
                        .body("ball", m, r, Vec3(r + gap, r + gap, 0), Vec3(-u0, -u0, 0))
                        .wall("floor", Vec3::Zero())
                        .wall("left", Vec3::Zero(), Vec3(1, 0, 0))
                        .contact("ball", "floor", law)
                        .contact("ball", "left", law)
                        .build();
    reference::Report rep;
    const Result res = reference::solve(s, reference::Options{}, &rep);
    REQUIRE(res.episodes.size() == 2);
    CHECK(rep.diagnostics.root_returns == 3); // onsets, maxima, separations: together
    for (const Episode& e : res.episodes) {
        CHECK(e.onset == res.episodes[0].onset);
        CHECK(std::abs(e.duration() / tc - 1) <= 1e-10);
        CHECK(std::abs(e.max_overlap / test::exact::power_max_overlap(m, k, alpha, u0) - 1) <=
              1e-10);
    }
}

TEST_CASE("trap: a free pair passes its closest approach as the integrator restarts for another "
          "pair") {
    // granular_gas.toml hung the many-body reference (docs/many-reference.md,
    // "The bundled granular gas"): a free pair passing its closest approach
    // at a restart has an overlap rate of rounding noise, its rate root
    // fires at a local time below the absolute time's resolution, and each
    // zero-root restart began from the same state. The few-body solver has
    // the same roots and restarts. Here a hits b head-on at t_on = 1 ms
    // while c flies past b (D normal to c's velocity at t_on), its closest
    // approach moved by k x 1e-19 s around the onset, which straddles the
    // resolution of t_on (2.2e-19 s) on both sides. Free flight is linear,
    // so Adams carries it to rounding. Every run must reach end_time with
    // the one episode of a and b, no contact of c, and few restarts. (Also
    // tried, not kept: c at 1 and 0.05 m/s, offsets of 3e-20 and 1e-18 s,
    // onsets at 20 ms, a fourth body hitting b about the onset: none of
    // some 5 000 runs looped; the few-body solver needs no rate guard.)
    const double R = 1e-3, mass = 2500 * 4.0 / 3 * std::numbers::pi * R * R * R;
    const double u = 0.1, gap = 1e-4, t_on = gap / u, w = 0.3;
    const Law law = Hertz{.k = 8.2e5};
    long zero_restarts = 0, closest = 0;
    for (int q = -20; q <= 20; ++q) {
        const double xc = w * (t_on + q * 1e-19);
        const Scene s = SceneBuilder("passing")
                            .end_time(3e-3)
                            .sample_dt(1e-3)
                            .body("a", mass, R, Vec3(-2 * R - gap, 0, 0), Vec3(u, 0, 0))
                            .body("b", mass, R, Vec3(0, 0, 0), Vec3(0, 0, 0))
                            .body("c", mass, R, Vec3(xc, 2.5 * R, 0), Vec3(-w, 0, 0))
                            .contact("a", "b", law)
                            .contact("b", "c", law)
                            .contact("a", "c", law)
                            .build();
        long returns = 0;
        reference::detail::Hooks hooks;
        hooks.done = [&returns] { return ++returns > 10000; };
        reference::Diagnostics d;
        const Result r = reference::detail::integrate(s, reference::Options{}, hooks, &d);
        INFO("offset " << q << " x 1e-19 s: root returns " << d.root_returns << ", zero-root "
                       << d.zero_root_restarts << ", restarts " << d.restarts);
        REQUIRE(returns <= 10000);
        REQUIRE(r.trajectory.t.back() == 3e-3);
        REQUIRE(r.episodes.size() == 1);
        CHECK(r.episodes[0].pair == PairKey{0, 1, false});
        CHECK(std::abs(r.episodes[0].onset - t_on) < 1e-15);
        CHECK(d.restarts <= 4);
        zero_restarts += d.zero_root_restarts;
        closest += d.closest_approach;
    }
    // The coincidence is met: the passing pair's rate root is exactly 0 at
    // a root return in some runs (16 zero-root restarts over these 41
    // when written), and each is restarted past, not looped on.
    CHECK(closest >= 41);
    CHECK(zero_restarts > 0);
}
