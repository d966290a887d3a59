// The table methods on one contact against the reference solver: the
// restitution and the overlap at every step (hence the maximum overlap) to
// the table's stated accuracy, for steps from t_c/5 to t_c/500; mismatched
// tables refused; a step below the table step warned; impacts faster than
// the table covers stepped by the curve and counted.
#include "common/errors.hpp"
#include "common/scene_builder.hpp"
#include "dem/engine.hpp"
#include "dem/table_motion.hpp"
#include "dem/table_run.hpp"
#include "reference/solver.hpp"
#include "reference/table_builder.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <memory>

using namespace demlab;

namespace {

constexpr double m = 40, k = 2000, a = 0.4, v0 = 5, gap = 0.3;

Scene one_contact(double end_time, double sample_dt, double speed = v0) {
    return SceneBuilder("table-contact", 2)
        .source("(test scene)")
        .end_time(end_time)
        .sample_dt(sample_dt)
        .body("A", m, 1, Vec3(0, 1 + gap, 0), Vec3(0, -speed, 0))
        .wall("B", Vec3::Zero())
        .contact("A", "B", Tsuji{k, a, EndRule::overlap})
        .build();
}

// Collision time at v0 from the normalised curve's end (cross-checked with
// the reference solver below).
double collision_time(const table::Curve& c, double speed) {
    const double L = std::pow(m * speed * speed / k, 0.4);
    return c.t_end() * L / speed;
}

struct Outcome {
    double restitution;     // final rebound speed / impact speed
    double overlap_err;     // max over steps |x - x_ref| / x_max_ref
    double max_overlap_err; // |max_n x - max_n x_ref| / x_max_ref
};

Outcome compare(const Scene& scene, const dem::Options& opt, const Result& ref, double speed) {
    const Result run = dem::run(scene, opt);
    const Trajectory& a = run.trajectory;
    const Trajectory& b = ref.trajectory;
    REQUIRE(a.samples() == b.samples());
    double x_max = 0, xa_max = 0, xb_max = 0, err = 0;
    for (std::size_t s = 0; s < a.samples(); ++s) {
        REQUIRE(a.t[s] == Approx(b.t[s]).margin(1e-12));
        const double xa = 1 - a.pos(s, 0).y(), xb = 1 - b.pos(s, 0).y();
        x_max = std::max(x_max, xb);
        xa_max = std::max(xa_max, xa), xb_max = std::max(xb_max, xb);
        err = std::max(err, std::abs(xa - xb));
    }
    const double e = a.vel(a.samples() - 1, 0).y() / speed;
    return {e, err / x_max, std::abs(xa_max - xb_max) / x_max};
}

void check_steps(bool curve, double divisor) {
    const table::Curve c = reference::build_curve(Tsuji{k, a}, m);
    const double tc = collision_time(c, v0);
    const double dt = tc / divisor;
    const double t_end = gap / v0 + tc + 0.1;
    const Scene scene = one_contact(t_end, dt);
    reference::Options ro;
    ro.sample_dt = dt;
    const Result ref = reference::solve(scene, ro);
    REQUIRE(ref.episodes.size() == 1);
    CHECK(ref.episodes[0].duration() == Approx(tc).epsilon(1e-8));

    auto ts = std::make_shared<table::TableSet>();
    double stated;
    if (curve) {
        ts->kind = table::TableSet::Kind::curve;
        ts->curves = {std::make_shared<const table::Curve>(c)};
        stated = 1e-8; // the curve's stated interpolation error (docs/table-method.md)
    } else {
        reference::MotionSpec spec{Tsuji{k, a}, m, dt, 1.2 * v0};
        spec.accuracy = 1e-4;
        auto t = std::make_shared<const table::MotionTable>(reference::build_motion_table(spec));
        ts->table_dt = dt;
        ts->motion = {t};
        stated = t->accuracy();
        REQUIRE(stated <= 1e-4);
    }
    dem::Options opt;
    opt.method = curve ? "table-curve" : "table";
    opt.dt = dt;
    opt.tables = ts;
    const Outcome o = compare(scene, opt, ref, v0);
    const double e_ref = ref.episodes[0].restitution;
    INFO("dt = t_c/" << divisor << ", stated accuracy " << stated << ": restitution "
                     << o.restitution << " vs " << e_ref << ", overlap error " << o.overlap_err
                     << ", max overlap error " << o.max_overlap_err);
    // The bound of docs/table-method.md: per-step errors of at most
    // accuracy x max|dv| summed over a contact give at most ~pi x accuracy.
    const double bound = 4 * stated;
    CHECK(std::abs(o.restitution - e_ref) <= bound);
    CHECK(o.overlap_err <= bound);
    CHECK(o.max_overlap_err <= bound);
}

} // namespace

// One case per step, so that ctest runs the slow table builds side by side.
TEST_CASE("table: one tsuji contact, dt = t_c/5, restitution and overlaps") {
    check_steps(false, 5);
}
TEST_CASE("table: one tsuji contact, dt = t_c/20") {
    check_steps(false, 20);
}
TEST_CASE("table: one tsuji contact, dt = t_c/50") {
    check_steps(false, 50);
}
TEST_CASE("table: one tsuji contact, dt = t_c/200") {
    check_steps(false, 200);
}
TEST_CASE("table: one tsuji contact, dt = t_c/500") {
    check_steps(false, 500);
}
TEST_CASE("table-curve: one tsuji contact, dt = t_c/5 ... t_c/500") {
    for (double d : {5.0, 20.0, 50.0, 200.0, 500.0}) {
        CAPTURE(d);
        check_steps(true, d);
    }
}

TEST_CASE("table: mismatched tables refused naming the mismatch; a smaller step warns") {
    reference::MotionSpec spec{Tsuji{k, a}, m, 0.02, 6};
    spec.grid_dx = 0.1;
    spec.grid_dv = 1;
    auto t = std::make_shared<const table::MotionTable>(reference::build_motion_table(spec));
    table::TableSet ts;
    ts.table_dt = 0.02;
    ts.motion = {t};
    ts.sources = {"t.dlt"};
    Scene scene = one_contact(1, 0.01);
    CHECK(dem::check_tables(scene, 0.02, ts, false).empty());
    // A step that is a multiple: fine; a smaller step: warned (Fig. 9).
    CHECK(dem::check_tables(scene, 0.04, ts, false).empty());
    const auto w = dem::check_tables(scene, 0.01, ts, false);
    REQUIRE(w.size() == 1);
    CHECK(w[0].find("smaller than the table step") != std::string::npos);

    auto refused = [&](const Scene& s, const table::TableSet& set, const std::string& what) {
        try {
            dem::check_tables(s, 0.02, set, false);
            FAIL("a mismatched table was accepted");
        } catch (const InputError& e) {
            const std::string msg = e.what();
            INFO(msg);
            CHECK(msg.find(what) != std::string::npos);
            CHECK(msg.find("A-B") != std::string::npos);
            CHECK(msg.find("t.dlt") != std::string::npos);
        }
    };
    Scene other = scene;
    other.contacts[0].law = Tsuji{k, 0.5};
    refused(other, ts, "parameter a: table 0.4, scene 0.5");
    other = scene;
    other.contacts[0].m_eff = 4; // by hand: no body gives it; the table check must name it
    refused(other, ts, "effective mass: table 40 kg, scene 4 kg");
    other = scene;
    other.contacts[0].law = Hertz{k};
    refused(other, ts, "law: table 'tsuji', scene 'hertz'");
    other = scene;
    other.contacts[0].law = Tsuji{k, a, EndRule::force};
    refused(other, ts, "end rule: table 'overlap', scene 'force'");
    table::TableSet step = ts;
    step.table_dt = 0.01;
    refused(scene, step, "step: table 0.02 s, the run asked for a table step of 0.01 s");
    // Kuwabara-Kono is served (by a table of its own, with its curve family).
    other = scene;
    other.contacts[0].law = KuwabaraKono{k, 10};
    refused(other, ts, "law: table 'tsuji', scene 'kuwabara-kono'");
}

TEST_CASE("table: an impact faster than the table covers is stepped by the curve and counted") {
    const table::Curve c = reference::build_curve(Tsuji{k, a}, m);
    const double fast = 2 * v0;
    const double tc = collision_time(c, fast);
    const double dt = tc / 50;
    const Scene scene = one_contact(gap / fast + tc + 0.1, dt, fast);
    reference::MotionSpec spec{Tsuji{k, a}, m, dt, 1.2 * v0}; // covers v0, not 2 v0
    spec.accuracy = 1e-4;
    auto t = std::make_shared<const table::MotionTable>(reference::build_motion_table(spec));
    dem::MotionLookup lookup(t);
    // Directly: a state outside the grid is counted and matches the curve.
    const dem::CurveLookup cl(std::shared_ptr<const table::Curve>(t, &t->curve), k / m);
    const auto s1 = lookup.table_step(0.2, 1.5 * spec.v_max);
    const auto s2 = cl.step(0.2, 1.5 * spec.v_max, dt);
    CHECK(lookup.outside() == 1);
    CHECK(s1.inc.dv == s2.inc.dv);
    // Through a run: the same outcome as the reference.
    auto ts = std::make_shared<table::TableSet>();
    ts->table_dt = dt;
    ts->motion = {t};
    dem::Options opt;
    opt.method = "table";
    opt.dt = dt;
    opt.tables = ts;
    reference::Options ro;
    ro.sample_dt = dt;
    const Result ref = reference::solve(scene, ro);
    const Outcome o = compare(scene, opt, ref, fast);
    CHECK(std::abs(o.restitution - ref.episodes[0].restitution) <= 4 * t->accuracy());
    CHECK(o.overlap_err <= 4 * t->accuracy());
}
