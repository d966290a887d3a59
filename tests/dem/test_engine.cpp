// The engine's contract: bad options, blow-up and Newton failures reported
// with time and bodies; samples at the scene's sample times; walls with a
// finite extent; multistep schemes restarted after a discontinuity.
#include "common/errors.hpp"
#include "common/scene_builder.hpp"
#include "dem/engine.hpp"
#include "scenes.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace demlab;
using Catch::Matchers::Contains;

TEST_CASE("bad options are InputErrors that say what was expected") {
    const Scene scene = test::Oscillator{}.scene(1.0);
    dem::Options opt;
    opt.dt = 1e-3;
    opt.method = "rk3";
    CHECK_THROWS_WITH(dem::run(scene, opt), Contains("rk3") && Contains("verlet"));
    opt.method = "rk4";
    opt.dt = 0;
    CHECK_THROWS_AS(dem::run(scene, opt), InputError);
    opt.dt = -1e-3;
    CHECK_THROWS_AS(dem::run(scene, opt), InputError);
    opt.dt = 2.0;
    CHECK_THROWS_WITH(dem::run(scene, opt), Contains("end_time"));
    opt.dt = 1e-3;
    opt.newton_max_iter = 0;
    CHECK_THROWS_AS(dem::run(scene, opt), InputError);
}

TEST_CASE("a blow-up is a NumericalError naming the time and the body") {
    // A ball squeezed between two walls; forward Euler with omega dt = 5
    // multiplies the amplitude by about 5 per step until it overflows.
    const double k = 25e4; // omega = 500 /s
    const Scene s = test::squeeze(k);
    dem::Options opt;
    opt.method = "fe";
    opt.dt = 0.01;
    CHECK_THROWS_AS(dem::run(s, opt), NumericalError);
    CHECK_THROWS_WITH(dem::run(s, opt), Contains("blow-up") && Contains("t = ") && Contains("A"));
    // At omega dt = 0.05 forward Euler still multiplies the energy by
    // 1 + (omega dt)^2 per step: finite after the 1e5 steps, but 1e108 times
    // the initial energy, which the energy check (dem/blowup.hpp) refuses.
    opt.dt = 1e-4;
    CHECK_THROWS_WITH(dem::run(s, opt), Contains("blow-up") && Contains("energy"));
    opt.method = "verlet"; // resolved with a stable scheme: no blow-up
    CHECK_NOTHROW(dem::run(s, opt));
}

TEST_CASE("a Newton failure is a NumericalError naming the step, time and bodies") {
    const test::Danby d;
    const Scene scene = d.elastic(d.t_impact() + d.t_c());
    dem::Options opt;
    opt.dt = d.t_c() / 50;
    for (const char* m : {"bd1", "bd2", "bd4"}) {
        opt.method = m;
        opt.newton_max_iter = 20;
        CHECK_NOTHROW(dem::run(scene, opt));
        opt.newton_max_iter = 1; // one Newton update is never enough in contact
        CHECK_THROWS_AS(dem::run(scene, opt), NumericalError);
        CHECK_THROWS_WITH(dem::run(scene, opt), Contains("Newton") && Contains("step") &&
                                                    Contains("t = ") && Contains("p"));
    }
}

TEST_CASE("samples fall on k * sample_dt and end_time") {
    const auto t = dem::sample_times(1.0, 0.3);
    REQUIRE(t.size() == 5);
    CHECK(t[3] == 3 * 0.3);
    CHECK(t[4] == 1.0);
    CHECK(dem::sample_times(1.0, 0.1).size() == 11);

    const test::Oscillator osc;
    Scene scene = osc.scene(1.0);
    scene.sample_dt = 0.1;
    dem::Options opt;
    opt.method = "rk4";
    SECTION("dt divides the interval: samples are step states") {
        opt.dt = 0.001;
        std::vector<double> y_steps;
        const Result r = dem::run(scene, opt, [&](const dem::StepView& st) {
            if (st.step % 100 == 0) y_steps.push_back(st.x[0].y());
        });
        REQUIRE(r.trajectory.samples() == 11);
        for (std::size_t i = 0; i < 11; ++i) {
            CHECK(r.trajectory.t[i] == static_cast<double>(i) * 0.1);
            CHECK(r.trajectory.pos(i, 0).y() == y_steps[i]);
        }
    }
    SECTION("dt does not divide the interval: Hermite interpolation, O(dt^4)") {
        opt.dt = 0.0007;
        const Result r = dem::run(scene, opt);
        REQUIRE(r.trajectory.samples() == 11);
        for (std::size_t i = 0; i < 11; ++i) {
            CHECK(r.trajectory.t[i] == static_cast<double>(i) * 0.1);
            CHECK(std::abs(r.trajectory.pos(i, 0).y() - osc.y(r.trajectory.t[i])) < 1e-9);
        }
    }
}

TEST_CASE("a wall's half_width limits where it touches") {
    const Law law = Tsuji{2000, 0.4, EndRule::overlap};
    const Scene s = SceneBuilder("edge", 2)
                        .end_time(2.0)
                        .sample_dt(0.1)
                        .gravity(Vec3(0, -9.8, 0))
                        .body("A", 40, 1.0, Vec3(40.0, 3.0, 0)) // beside the wall
                        .body("B", 40, 1.0, Vec3(20.0, 3.0, 0)) // above it
                        .wall("floor", Vec3(15, 0, 0), Vec3::UnitY(), 15.0)
                        .contact("A", "floor", law)
                        .contact("B", "floor", law)
                        .build();
    dem::Options opt;
    opt.method = "verlet";
    opt.dt = 1e-3;
    const Result r = dem::run(s, opt);
    REQUIRE(!r.episodes.empty());
    for (const auto& e : r.episodes)
        CHECK(e.pair == PairKey{1, 0, true}); // B on the floor, never A
    const auto last = r.trajectory.samples() - 1;
    CHECK(r.trajectory.pos(last, 0).y() == Approx(3.0 - 0.5 * 9.8 * 4.0).epsilon(1e-9));
}

TEST_CASE("multistep schemes restarted after a contact change reproduce their opening steps") {
    // Damped (Kuwabara-Kono) impact: at the step where the contact starts,
    // Restart::contact_change discards the history; the following steps must
    // be those of a fresh run started from that step's state.
    const test::Danby d;
    const Law law = KuwabaraKono{d.k, 16.7, EndRule::overlap};
    const Scene scene = d.scene(law, d.t_impact() + 0.5 * d.t_c());
    for (const auto& s : dem::schemes()) {
        dem::Options opt;
        opt.method = std::string(s.name);
        opt.dt = d.t_c() / 97;
        opt.record_trajectory = false;
        std::vector<Vec3> x_never, x_restart, v_restart;
        auto record = [](std::vector<Vec3>& xs, std::vector<Vec3>* vs) {
            return [&xs, vs](const dem::StepView& st) {
                xs.push_back(st.x[0]);
                if (vs) vs->push_back(st.v[0]);
            };
        };
        dem::run(scene, opt, record(x_never, nullptr));
        opt.restart = dem::Restart::contact_change;
        dem::run(scene, opt, record(x_restart, &v_restart));
        // first step in contact
        std::size_t m = 0;
        while (m < x_restart.size() && d.rp + d.rq - (scene.bodies[1].x - x_restart[m]).norm() <= 0)
            ++m;
        REQUIRE(m + 12 < x_restart.size());

        Scene fresh = scene;
        fresh.bodies[0].x = x_restart[m];
        fresh.bodies[0].v = v_restart[m];
        fresh.end_time = 12 * opt.dt;
        std::vector<Vec3> x_fresh;
        dem::run(fresh, opt, record(x_fresh, nullptr));
        REQUIRE(x_fresh.size() == 13);
        double diff = 0, diff_never = 0;
        for (std::size_t j = 1; j <= 12; ++j) {
            diff = std::max(diff, (x_fresh[j] - x_restart[m + j]).norm());
            diff_never = std::max(diff_never, (x_fresh[j] - x_never[m + j]).norm());
        }
        INFO(s.name << ": restarted vs fresh " << diff << " m; never restarted vs fresh "
                    << diff_never << " m");
        CHECK(diff <= 1e-15 * d.x_max());
        // Schemes carrying history must behave differently without restart.
        if (s.startup_steps > 0 || s.name == "verlet") CHECK(diff_never > 1e-12 * d.x_max());
    }
}
