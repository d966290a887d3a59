// The energy/rebound check of a run (dem/blowup.hpp): a finite blow-up is a
// NumericalError, or with BlowUpCheck::mark a result marked unstable; a good
// run (and an oscillator under gravity, whose energy trades between kinds)
// is never flagged.
#include "dem/blowup.hpp"

#include "common/errors.hpp"
#include "dem/engine.hpp"
#include "scenes.hpp"

#include <catch2/catch.hpp>

using namespace demlab;

namespace {
Scene feather() {
    test::Danby d;
    d.mass = 1e-300; // collision time ~1e-120 s: any step is coarse
    return d.elastic(2 * d.t_impact());
}
dem::Options opts(const std::string& method, double dt) {
    dem::Options o;
    o.method = method;
    o.dt = dt;
    return o;
}
} // namespace

TEST_CASE("blow-up check: energy_of sums kinetic, gravity's potential and elastic energy") {
    test::Oscillator osc;
    const Scene s = osc.scene(1.0);
    dem::State st{{s.bodies[0].x}, {Vec3(0, 0.5, 0)}};
    const dem::Energy e = dem::energy_of(s, {0}, st);
    const double y = s.bodies[0].x.y(), x = s.bodies[0].radius - y;
    CHECK(e.kinetic == Approx(0.5 * osc.m * 0.25));
    CHECK(e.potential == Approx(osc.m * osc.g * y));
    CHECK(e.elastic == Approx(0.5 * osc.k * x * x));
    CHECK(e.kinetic + e.potential + e.elastic == Approx(osc.energy(y, 0.5)));
}

TEST_CASE("blow-up check: a finite blow-up throws NumericalError naming time, step and bodies") {
    const Scene s = feather();
    try {
        (void)dem::run(s, opts("verlet", 1e-6));
        FAIL("no NumericalError");
    } catch (const NumericalError& e) {
        const std::string m = e.what();
        INFO(m);
        CHECK(m.find("blow-up") != std::string::npos);
        CHECK(m.find("t = ") != std::string::npos);
        CHECK(m.find("step ") != std::string::npos);
        CHECK(
            (m.find("body p") != std::string::npos || m.find("contact p-q") != std::string::npos));
    }
}

TEST_CASE("blow-up check: mark keeps the run and says why") {
    dem::Options o = opts("verlet", 1e-6);
    o.blow_up = dem::BlowUpCheck::mark;
    const Result r = dem::run(feather(), o);
    CHECK(r.unstable.find("blow-up") != std::string::npos);
    REQUIRE_FALSE(r.episodes.empty());
    CHECK(r.episodes[0].restitution > 2); // the run was kept as it came out
}

TEST_CASE("blow-up check: good runs are not flagged, whatever the scheme") {
    test::Danby d;
    const Scene s = d.elastic(2 * d.t_impact() + d.t_c());
    for (const char* m : {"verlet", "rk4", "fe", "bd2", "gear"}) {
        dem::Options o = opts(m, d.t_c() / 50);
        o.blow_up = dem::BlowUpCheck::mark;
        const Result r = dem::run(s, o);
        INFO(m << ": " << r.unstable);
        CHECK(r.unstable.empty());
    }
    // an oscillator resting on a floor under gravity: energy trades between
    // kinetic, elastic and potential, the supply is gravity's work
    test::Oscillator osc;
    dem::Options o = opts("verlet", 1e-3);
    const Result r = dem::run(osc.scene(5.0), o);
    CHECK(r.unstable.empty());
}

TEST_CASE("blow-up check: fe at two steps per collision gains energy without bound") {
    test::Danby d;
    const Scene s = d.elastic(2 * d.t_impact() + 2 * d.t_c());
    dem::Options o = opts("fe", d.t_c() / 2);
    CHECK_THROWS_AS(dem::run(s, o), NumericalError);
    o.blow_up = dem::BlowUpCheck::mark;
    CHECK_FALSE(dem::run(s, o).unstable.empty());
}
