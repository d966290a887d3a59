// Contact episodes at step resolution: onset, separation, speeds and the
// maximum overlap from the parabola through the three steps nearest the
// peak (Danby et al. 2013), against closed forms.
#include "dem/engine.hpp"
#include "scenes.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace demlab;

TEST_CASE("elastic Hertz impact: episode against the closed forms") {
    const test::Danby d;
    const double t_end = d.t_impact() + d.t_c() + d.gap / d.u0;
    const Scene scene = d.elastic(t_end);
    dem::Options opt;
    opt.method = "rk4";
    opt.dt = d.t_c() / 1000;
    const Result r = dem::run(scene, opt);
    REQUIRE(r.episodes.size() == 1);
    const Episode& e = r.episodes[0];
    CHECK(e.pair == scene.contacts[0].key());
    CHECK(e.onset == Approx(d.t_impact()).epsilon(1e-9));
    CHECK(e.duration() == Approx(d.t_c()).epsilon(1e-6));
    CHECK(e.max_overlap == Approx(d.x_max()).epsilon(1e-7));
    CHECK(e.t_max_overlap == Approx(d.t_impact() + 0.5 * d.t_c()).epsilon(1e-6));
    CHECK(e.impact_speed == Approx(d.u0).epsilon(1e-9));
    CHECK(e.restitution == Approx(1.0).epsilon(1e-6));
    REQUIRE(r.events.size() == 3);
    CHECK(r.events[0].kind == EventKind::onset);
    CHECK(r.events[1].kind == EventKind::max_overlap);
    CHECK(r.events[2].kind == EventKind::separation);
    CHECK(r.events[1].t == e.t_max_overlap);
    CHECK(r.cost.steps == static_cast<long>(std::ceil(t_end / opt.dt - 1e-9)));
    CHECK(r.cost.rhs_evals == 4 * r.cost.steps);
}

TEST_CASE("the maximum overlap is the vertex of the parabola through the three peak steps") {
    const test::Danby d;
    const Scene scene = d.elastic(d.t_impact() + d.t_c());
    for (const char* m : {"verlet", "fe", "bd2"}) {
        dem::Options opt;
        opt.method = m;
        opt.dt = d.t_c() / 20.3; // coarse: the parabola differs from the best step
        std::vector<double> overlap, t;
        const Result r = dem::run(scene, opt, [&](const dem::StepView& st) {
            overlap.push_back(d.rp + d.rq - (st.x[1] - st.x[0]).norm());
            t.push_back(st.t);
        });
        REQUIRE(r.episodes.size() >= 1);
        std::size_t i = 0;
        for (std::size_t j = 1; j < overlap.size(); ++j)
            if (overlap[j] > overlap[i]) i = j;
        REQUIRE(i > 0);
        REQUIRE(i + 1 < overlap.size());
        const double y0 = overlap[i - 1], y1 = overlap[i], y2 = overlap[i + 1];
        const double curv = y0 - 2 * y1 + y2;
        const double peak = y1 - (y0 - y2) * (y0 - y2) / (8 * curv);
        const double t_peak = t[i] + opt.dt * (y0 - y2) / (2 * curv);
        INFO(m << ": best step " << y1 << ", parabola " << peak);
        CHECK(r.episodes[0].max_overlap == Approx(peak).epsilon(1e-14));
        CHECK(r.episodes[0].t_max_overlap == Approx(t_peak).epsilon(1e-14));
        CHECK(r.episodes[0].max_overlap > y1);
    }
}

TEST_CASE("linear dashpot: both end rules against the closed forms") {
    // Ball of 1 kg falling onto a floor at 1 m/s, no gravity. The dashpot
    // force jumps from 0 to c v at onset: a fixed step that straddles the
    // jump is wrong by up to (c v / m) dt in velocity, so every scheme,
    // however high its order, converges to first order here; the tolerance
    // is that one-step error, relative: c dt / m.
    const double m = 1, k = 1e4, c = 40; // zeta = 0.2
    for (EndRule end : {EndRule::overlap, EndRule::force}) {
        INFO("end rule " << (end == EndRule::force ? "force" : "overlap"));
        auto episode = [&](double dt) {
            const Scene s = test::dashpot(Linear{k, c, end}, m, 0.01, 0.05, 0.01);
            dem::Options opt;
            opt.method = "rk4";
            opt.dt = dt;
            const Result r = dem::run(s, opt);
            REQUIRE(r.episodes.size() == 1);
            return r.episodes[0];
        };
        const double dt = 1e-6, jump = c * dt / m;
        const Episode e = episode(dt);
        const double x_max = closed_form::linear_max_overlap(m, k, c, 1.0);
        CHECK(e.onset == Approx(0.01).epsilon(1e-10)); // free flight before it: exact
        CHECK(e.impact_speed == Approx(1.0).epsilon(1e-10));
        CHECK(std::abs(e.restitution / closed_form::linear_restitution(m, k, c, end) - 1) < jump);
        CHECK(std::abs(e.duration() / closed_form::linear_duration(m, k, c, end) - 1) < jump);
        CHECK(std::abs(e.max_overlap / x_max - 1) < jump);
        // first order: ten times smaller step, about ten times smaller error
        const double err1 = std::abs(e.max_overlap - x_max);
        const double err2 = std::abs(episode(dt / 10).max_overlap - x_max);
        CHECK(err1 / err2 > 5);
        CHECK(err1 / err2 < 20);
    }
}

TEST_CASE("end rule force: the force never pulls") {
    // With a heavy dashpot the overlap-rule force turns attractive before the
    // surfaces part; with the force rule the pair is apart from then on and
    // the ball leaves with the speed it had when the force reached zero.
    const double m = 1, k = 1e4, c = 120; // zeta = 0.6
    auto speed_after = [&](EndRule end) {
        const Scene s = test::dashpot(Linear{k, c, end}, m, 0.0, 0.1, 0.1);
        dem::Options opt;
        opt.method = "rk4";
        opt.dt = 1e-6;
        const Result r = dem::run(s, opt);
        REQUIRE(r.episodes.size() == 1);
        CHECK(r.episodes[0].rebound_speed ==
              Approx(r.trajectory.vel(r.trajectory.samples() - 1, 0).y()).epsilon(1e-6));
        return r.trajectory.vel(r.trajectory.samples() - 1, 0).y();
    };
    CHECK(speed_after(EndRule::force) > speed_after(EndRule::overlap));
}
