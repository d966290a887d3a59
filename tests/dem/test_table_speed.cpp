// The table methods on laws whose restitution depends on the impact speed
// (kuwabara-kono: lambda ∝ v0^(1/5)), served by a family of normalised
// curves over lambda (docs/table-method.md section 8): the restitution of
// Danby's damped contact at 0.25 ... 16 m/s against the reference solver,
// the family's interpolation error shrinking with the lambda grid, an
// impact faster than the family covers refused (exit 3 kind), and what
// stays unserved refused naming the law.
#include "common/errors.hpp"
#include "common/scene_builder.hpp"
#include "dem/engine.hpp"
#include "dem/table_family.hpp"
#include "reference/solver.hpp"
#include "reference/table_builder.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <vector>

using namespace demlab;

namespace {

// Danby's damped contact (data/scenes/danby_damped.toml) with the damping
// fixed: e = 0.8 at 4 m/s. A sphere of p's mass against a wall has p's m_eff.
constexpr double k = 1e5, c = 16.7273, m = 4.18879020478639e-3, gap = 4e-4;
const Law kk = KuwabaraKono{k, c, EndRule::overlap};

Scene impact(double speed, double dt) {
    return SceneBuilder("kk-impact", 2)
        .source("(test scene)")
        .end_time(gap / speed + 6e-3)
        .sample_dt(dt)
        .body("A", m, 0.01, Vec3(0, 0.01 + gap, 0), Vec3(0, -speed, 0))
        .wall("B", Vec3::Zero())
        .contact("A", "B", kk)
        .build();
}

double rebound(const Scene& s, const std::string& method, double dt,
               std::shared_ptr<const table::TableSet> ts, double speed) {
    dem::Options opt;
    opt.method = method;
    opt.dt = dt;
    opt.tables = std::move(ts);
    const Result r = dem::run(s, opt);
    const Trajectory& t = r.trajectory;
    return t.vel(t.samples() - 1, 0).y() / speed;
}

// One contact stepped by a lookup from just before onset until it ends:
// the rebound speed over the impact speed.
template <class Step>
double stepped_restitution(double speed, double h, Step&& step) {
    double x = -0.3 * speed * h, v = speed;
    for (int n = 0; n < 100000; ++n) {
        const dem::TableStep r = step(x, v, h);
        REQUIRE(r.status != dem::TableStep::off_curve);
        REQUIRE(r.status != dem::TableStep::off_family);
        if (r.status == dem::TableStep::free_motion && x > 0) FAIL("free motion in contact");
        if (r.status == dem::TableStep::free_motion && v < 0) return -v / speed;
        x += v * h + r.inc.dx;
        v += r.inc.dv;
    }
    FAIL("the contact did not end");
    return 0;
}

} // namespace

TEST_CASE("kuwabara-kono: the table methods' restitution follows the impact speed, as the "
          "reference's") {
    // The reference's restitution falls from 0.879 at 0.25 m/s to 0.746 at
    // 16 m/s. One curve family (17 nodes, to 20 m/s) and one motion table
    // (accuracy 1e-4, |v| <= 20 m/s, its family to 40 m/s) serve every speed.
    // Measured (dt = 2.14e-5 s, t_c/100 at 16 m/s, t_c/225 at 0.25 m/s):
    // table-curve within 2.3e-8 of the reference, table within 1.5e-7 at
    // accuracy 1e-5 (docs/table-method.md section 8). The bounds: 1e-7 for
    // the curves (their interpolation and the family's), 4 x the stated
    // accuracy for the motion table (as for the speed-free laws); a lambda
    // fixed at one speed would miss by up to 0.08.
    const double dt = 2.1396e-3 / 100;
    auto curves = std::make_shared<table::TableSet>();
    curves->kind = table::TableSet::Kind::curve;
    auto family = std::make_shared<const table::CurveFamily>(
        reference::build_curve_family(kk, m, 20.0, reference::default_lambda_nodes));
    curves->curves = {std::make_shared<const table::Curve>(family->curves.back())};
    curves->families = {family};
    reference::MotionSpec spec{kk, m, dt, 20.0};
    spec.accuracy = 1e-4;
    auto motion = std::make_shared<table::TableSet>();
    motion->table_dt = dt;
    motion->motion = {
        std::make_shared<const table::MotionTable>(reference::build_motion_table(spec))};
    const double stated = motion->motion[0]->accuracy();
    REQUIRE(stated <= 1e-4);
    REQUIRE(motion->motion[0]->family.v_max == 40.0);
    double previous = 1;
    for (const double speed : {0.25, 1.0, 4.0, 16.0}) {
        const Scene s = impact(speed, dt);
        reference::Options ro;
        ro.sample_dt = dt;
        const Result ref = reference::solve(s, ro);
        REQUIRE(ref.episodes.size() == 1);
        const double e_ref = ref.episodes[0].restitution;
        CAPTURE(speed, e_ref);
        CHECK(e_ref < previous - 0.03); // the law's restitution does depend on the speed
        previous = e_ref;
        for (const char* method : {"table-curve", "table-curve-strang"})
            CHECK(std::abs(rebound(s, method, dt, curves, speed) - e_ref) <= 1e-7);
        for (const char* method : {"table", "table-strang"})
            CHECK(std::abs(rebound(s, method, dt, motion, speed) - e_ref) <= 4 * stated);
    }
}

TEST_CASE("kuwabara-kono: the family's interpolation error shrinks with the lambda grid") {
    // Against the one curve built at the contact's own lambda (what a
    // speed-free law's single curve is), the same steps: only the
    // interpolation across the family differs. 3 m/s lies between nodes.
    const double speed = 3, vmax = 20;
    const table::Normalisation n = table::normalise_family(kk, m);
    REQUIRE(n.exponent == Approx(0.2));
    table::NormalForm exact = n.form;
    exact.lambda = n.lambda_at(speed);
    const dem::CurveLookup one(std::make_shared<const table::Curve>(reference::build_curve(exact)),
                               n.k_over_m);
    const double h = 2.5e-3 / 80;
    const double e_exact = stepped_restitution(
        speed, h, [&](double x, double v, double s) { return one.step(x, v, s); });
    // Measured: 5.3e-7, 1.9e-8, 4.6e-9 for 5, 9, 17 nodes. 5 -> 9 is the
    // Catmull-Rom order (27x); at 17 the members' own interpolation error
    // (1e-10 per step over ~80 steps) is reached, hence the looser ratio.
    std::vector<double> err;
    for (const int nodes : {5, 9, 17}) {
        const dem::FamilyLookup f(std::make_shared<const table::CurveFamily>(
                                      reference::build_curve_family(kk, m, vmax, nodes)),
                                  n.k_over_m);
        double v_imp = 0;
        const double e = stepped_restitution(
            speed, h, [&](double x, double v, double s) { return f.step(x, v, s, v_imp); });
        err.push_back(std::abs(e - e_exact));
        INFO(nodes << " nodes: restitution " << e << ", one curve at lambda " << e_exact
                   << ", error " << err.back());
        CHECK(v_imp == 0); // the contact is over: its impact speed cleared
    }
    CAPTURE(err[0], err[1], err[2]);
    CHECK(err[1] < err[0] / 8);
    CHECK(err[2] < err[1] / 2);
    CHECK(err[2] < 1e-8);
}

TEST_CASE("kuwabara-kono: an impact faster than the family covers is refused, never "
          "extrapolated") {
    const double dt = 2e-5;
    auto ts = std::make_shared<table::TableSet>();
    ts->kind = table::TableSet::Kind::curve;
    auto family =
        std::make_shared<const table::CurveFamily>(reference::build_curve_family(kk, m, 2.0, 5));
    ts->curves = {std::make_shared<const table::Curve>(family->curves.back())};
    ts->families = {family};
    const Scene s = impact(4.0, dt);
    try {
        rebound(s, "table-curve", dt, ts, 4.0);
        FAIL("an impact at 4 m/s was stepped by a family built to 2 m/s");
    } catch (const NumericalError& e) {
        CHECK(e.kind() == NumericalKind::table_out_of_range);
        CHECK_THAT(e.what(), Catch::Contains("impact speed 4 m/s") &&
                                 Catch::Contains("bodies A (with a wall)") &&
                                 Catch::Contains("--vmax"));
    }
    // A single curve for a speed-dependent law is refused before the run.
    ts->families = {nullptr};
    CHECK_THROWS_WITH(rebound(s, "table-curve", dt, ts, 4.0),
                      Catch::Contains("kuwabara-kono") && Catch::Contains("family of curves"));
}

TEST_CASE("speed-dependent laws that stay unserved are refused naming the law and why") {
    // general with e < 0: lambda -> infinity as v0 -> 0 (here e = -1/5).
    const Law g = General{k, 1.5, 1.0, 0.0, 1.0};
    CHECK_THROWS_WITH(table::normalise_family(g, m), Catch::Contains("'general'") &&
                                                         Catch::Contains("v0^-0.2") &&
                                                         Catch::Contains("slow impacts"));
    // The single-curve paths (the many-body kernel) name the speed.
    CHECK_THROWS_WITH(table::normalise(kk, m),
                      Catch::Contains("'kuwabara-kono'") && Catch::Contains("impact speed"));
    // A family for a speed-free law is not built (one curve serves it).
    CHECK_THROWS_WITH(reference::build_curve_family(Tsuji{k, 0.4}, m, 5.0),
                      Catch::Contains("one curve serves it"));
}
