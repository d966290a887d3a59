// The table methods in the many-body engine (dem/granular_table.hpp): a
// detected head-on pair equals the declared pair of the few-body table
// method; a sphere striking two at once (velocity summation) conserves
// momentum; a wall impact rebounds with the table's restitution; episode
// state survives list rebuilds; polydisperse pairs share one scaled table;
// and what no table serves is refused naming the rule; the -strang methods
// converge at second order on an oblique damped pair and on simultaneous
// contacts (table-curve-strang against the many-body reference), and on a
// Kuwabara-Kono oblique pair (a family of curves, the pair's impact speed
// kept consistent with its state).
#include "common/closed_forms.hpp"
#include "common/errors.hpp"
#include "common/fill.hpp"
#include "common/scene_builder.hpp"
#include "dem/engine.hpp"
#include "dem/granular.hpp"
#include "dem/granular_table.hpp"
#include "reference/many.hpp"
#include "reference/table_builder.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <initializer_list>
#include <memory>
#include <vector>

using namespace demlab;

namespace {

const Tsuji law{.k = 2.5e6, .a = 0.1};
const double mass = 2500 * 4.0 / 3 * M_PI * 1e-9; // r = 1 mm

ContactRule rule(const Law& l, ContactRule::Kind kind = ContactRule::Kind::body_pairs,
                 int wall = -1) {
    ContactRule r;
    r.kind = kind;
    r.law = l;
    r.wall = wall;
    r.where = "test rule";
    return r;
}

// The scene's declared pairs turned into detection rules.
Scene detected(Scene s) {
    s.contacts.clear();
    s.detected = true;
    s.rules.push_back(rule(law));
    return s;
}

std::shared_ptr<const table::MotionTable> motion(double m_eff, double dt, double v_max) {
    reference::MotionSpec spec{law, m_eff, dt, v_max};
    spec.accuracy = 1e-3;
    return std::make_shared<const table::MotionTable>(reference::build_motion_table(spec));
}

// The tables of a many-body scene, built in memory (no cache).
std::shared_ptr<const table::TableSet> tables_of(const Scene& s, const std::string& method,
                                                 double dt) {
    const dem::ManyTablePlan plan = dem::many_table_plan(s, method);
    auto ts = std::make_shared<table::TableSet>();
    ts->table_dt = dt;
    for (const dem::ManyTableGroup& g : plan.groups) {
        reference::MotionSpec spec{g.law, g.m_ref, dt, g.v_max};
        spec.accuracy = 1e-3;
        ts->motion.push_back(
            std::make_shared<const table::MotionTable>(reference::build_motion_table(spec)));
        ts->curves.push_back(nullptr);
    }
    return ts;
}

} // namespace

TEST_CASE("table: a detected head-on pair equals the declared pair of the few-body method",
          "[granular][table]") {
    Scene declared = SceneBuilder("pair")
                         .end_time(2e-4)
                         .sample_dt(1e-5)
                         .body("a", mass, 1e-3, Vec3(0, 0, 0), Vec3(0.5, 0, 0))
                         .body("b", mass, 1e-3, Vec3(2.02e-3, 0, 0), Vec3(-0.5, 0, 0))
                         .contact("a", "b", law)
                         .build();
    const double dt = 1e-6;
    const double m_eff = declared.contacts[0].m_eff;
    auto ts = std::make_shared<table::TableSet>();
    ts->table_dt = dt;
    ts->motion = {motion(m_eff, dt, 1.5)};
    for (const std::string method : {"table", "table-strang"}) {
        dem::Options o;
        o.method = method;
        o.dt = dt;
        o.tables = ts;
        const Result r = dem::run(declared, o);
        dem::ManyOptions mo;
        mo.method = method;
        mo.dt = dt;
        mo.keep_trajectory = true;
        mo.keep_episodes = true;
        mo.tables = ts;
        const dem::ManyResult mr = dem::run_many(detected(declared), mo);
        const Trajectory& a = r.trajectory;
        const Trajectory& b = mr.result.trajectory;
        REQUIRE(a.samples() == b.samples());
        double worst = 0, worst_v = 0;
        for (std::size_t s = 0; s < a.samples(); ++s)
            for (std::size_t i = 0; i < 2; ++i) {
                worst = std::max(worst, (a.pos(s, i) - b.pos(s, i)).norm());
                worst_v = std::max(worst_v, (a.vel(s, i) - b.vel(s, i)).norm());
            }
        INFO(method << ": position " << worst << " m, velocity " << worst_v << " m/s");
        CHECK(worst < 1e-17);   // rounding of 1e-3 m positions
        CHECK(worst_v < 1e-14); // of 0.5 m/s velocities
        // the pair collided and separated once, rebounding with e ~ 0.88
        REQUIRE(mr.statistics.episodes == 1);
        CHECK(b.vel(b.samples() - 1, 0).x() < -0.4);
    }
}

TEST_CASE("table: a sphere striking two at once conserves momentum (velocity summation)",
          "[granular][table]") {
    // A moves along x onto B and C, placed symmetrically at +-30 degrees so
    // that both contacts open in the same step.
    const double r = 1e-3, d = 2.05e-3, c30 = std::cos(M_PI / 6), s30 = std::sin(M_PI / 6);
    Scene s = SceneBuilder("three")
                  .end_time(3e-4)
                  .sample_dt(1e-5)
                  .body("A", mass, r, Vec3(0, 0, 0), Vec3(1.0, 0, 0))
                  .body("B", mass, r, Vec3(d * c30, d * s30, 0), Vec3::Zero())
                  .body("C", mass, r, Vec3(d * c30, -d * s30, 0), Vec3::Zero())
                  .build();
    s = detected(s);
    const double dt = 5e-7;
    dem::ManyOptions mo;
    mo.method = "table";
    mo.dt = dt;
    mo.keep_trajectory = true;
    mo.keep_episodes = true;
    mo.tables = tables_of(s, "table", dt);
    const dem::ManyResult mr = dem::run_many(s, mo);
    const Trajectory& t = mr.result.trajectory;
    REQUIRE(mr.statistics.episodes == 2);
    Vec3 p0 = Vec3::Zero(), p1 = Vec3::Zero();
    for (std::size_t i = 0; i < 3; ++i)
        p0 += mass * t.vel(0, i), p1 += mass * t.vel(t.samples() - 1, i);
    INFO("momentum before " << p0.transpose() << ", after " << p1.transpose());
    CHECK((p1 - p0).norm() < 1e-15 * p0.norm());
    // B and C leave as mirror images, and A has given them most of its speed
    const Vec3 vb = t.vel(t.samples() - 1, 1), vc = t.vel(t.samples() - 1, 2);
    CHECK(std::abs(vb.x() - vc.x()) < 1e-15);
    CHECK(std::abs(vb.y() + vc.y()) < 1e-15);
    CHECK(vb.x() > 0.3);
}

TEST_CASE("table: a wall impact rebounds with the table's restitution", "[granular][table]") {
    const double v0 = 1.0, dt = 1e-6;
    Scene s = SceneBuilder("wall", 3)
                  .end_time(2e-4)
                  .sample_dt(1e-5)
                  .body("A", mass, 1e-3, Vec3(0, 1.02e-3, 0), Vec3(0, -v0, 0))
                  .wall("floor", Vec3::Zero())
                  .build();
    s.detected = true;
    s.contacts.clear();
    s.rules.push_back(rule(law, ContactRule::Kind::bodies_with_wall, 0));
    for (const std::string method : {"table", "table-strang"}) {
        dem::ManyOptions mo;
        mo.method = method;
        mo.dt = dt;
        mo.keep_trajectory = true;
        mo.tables = tables_of(s, method, dt);
        const double stated = mo.tables->motion[0]->accuracy();
        const dem::ManyResult mr = dem::run_many(s, mo);
        const Trajectory& t = mr.result.trajectory;
        const double e = t.vel(t.samples() - 1, 0).y() / v0;
        const double e_table = std::exp(-M_PI * law.a / std::sqrt(5 - law.a * law.a));
        INFO(method << ": restitution " << e << ", closed form " << e_table << ", table accuracy "
                    << stated);
        REQUIRE(mr.statistics.episodes == 1);
        CHECK(std::abs(e - e_table) <= 4 * stated); // docs/table-method.md's bound
        CHECK(mr.statistics.restitution.median == Approx(e).epsilon(2e-2));
    }
}

TEST_CASE("table: episodes survive list rebuilds; a polydisperse gas shares one scaled table",
          "[granular][table]") {
    FillSpec f;
    f.prefix = "p";
    f.count = 60;
    f.region_max = Vec3::Constant(0.012);
    f.arrangement = Arrangement::random;
    f.radius_min = 0.8e-3;
    f.radius_max = 1.2e-3;
    f.density = 2500;
    f.velocity_spread = 1.0;
    f.seed = 3;
    Scene s;
    s.name = "poly";
    s.source = "poly (built in code)";
    s.end_time = 2e-3;
    s.sample_dt = 1e-3;
    s.bodies = fill_bodies(f);
    s.box = Box{Vec3::Zero(), Vec3::Constant(0.012), {true, true, true}};
    s.detected = true;
    s.rules.push_back(rule(law));
    const double dt = 1e-6;
    const dem::ManyTablePlan plan = dem::many_table_plan(s, "table");
    REQUIRE(plan.groups.size() == 1);
    CHECK(plan.groups[0].power == 2); // tsuji: l = (m / m_ref)^2
    dem::ManyOptions mo;
    mo.method = "table";
    mo.dt = dt;
    mo.tables = tables_of(s, "table", dt);
    double e_small = 0, e_large = 0;
    long n_small = 0, n_large = 0;
    const auto energy = [](double& out) {
        return [&out](const dem::ManySample& m) { out = m.energy.kinetic + m.energy.elastic; };
    };
    mo.skin = 0.05e-3; // rebuilt every few steps
    const dem::ManyResult a = dem::run_many(s, mo, energy(e_small));
    n_small = a.rebuilds;
    mo.skin = 0.6e-3;
    const dem::ManyResult b = dem::run_many(s, mo, energy(e_large));
    n_large = b.rebuilds;
    INFO("rebuilds " << n_small << " and " << n_large << ", energies " << e_small << " and "
                     << e_large << ", episodes " << a.statistics.episodes << " and "
                     << b.statistics.episodes);
    CHECK(n_small > 5 * n_large);
    CHECK(a.statistics.episodes > 20);
    CHECK(a.statistics.episodes == b.statistics.episodes);
    CHECK(a.statistics.restitution.median == b.statistics.restitution.median);
    // the same run but for the rounding of the periodic wraps at rebuilds
    CHECK(std::abs(e_small - e_large) < 1e-9 * e_large);
    // every restitution of this tsuji law is 0.88 whatever the pair's mass
    CHECK(a.statistics.restitution.median == Approx(0.8676).epsilon(0.05));
}

TEST_CASE("table: what no table serves is refused naming the rule", "[granular][table]") {
    Scene s = detected(SceneBuilder("pair")
                           .end_time(1e-4)
                           .sample_dt(1e-5)
                           .body("a", mass, 1e-3, Vec3(0, 0, 0), Vec3(0.5, 0, 0))
                           .body("b", 2 * mass, 1.2e-3, Vec3(3e-3, 0, 0), Vec3(-0.5, 0, 0))
                           .build());
    // damping proportional to v0^-0.2: no finite family covers slow impacts
    s.rules[0].law = General{.k = 2.5e6, .alpha = 1.5, .c = 1, .beta = 0, .gamma = 1};
    CHECK_THROWS_WITH(dem::many_table_plan(s, "table"), Catch::Contains("test rule") &&
                                                            Catch::Contains("'general'") &&
                                                            Catch::Contains("impact speed"));
    // with damping, general's normal form keeps the mass: one mass only
    s.rules[0].law = General{.k = 2.5e6, .alpha = 1.5, .c = 1, .beta = 0.5, .gamma = 1};
    CHECK_THROWS_WITH(dem::many_table_plan(s, "table"), Catch::Contains("test rule") &&
                                                            Catch::Contains("'general'") &&
                                                            Catch::Contains("effective mass"));
    s.rules[0].law = Linear{.k = 1e3, .c = 0.01};
    CHECK_THROWS_WITH(dem::many_table_plan(s, "table"), Catch::Contains("test rule") &&
                                                            Catch::Contains("'linear'") &&
                                                            Catch::Contains("effective mass"));
    s.rules[0].law = law;
    s.rules[0].friction.mu = 0.3;
    CHECK_THROWS_WITH(dem::many_table_plan(s, "table"),
                      Catch::Contains("test rule") && Catch::Contains("friction"));
    s.rules[0].friction.mu = 0;
    dem::ManyOptions mo;
    mo.method = "table";
    mo.dt = 1e-6;
    CHECK_THROWS_WITH(dem::run_many(s, mo), Catch::Contains("no tables"));
}

TEST_CASE("table: a pair of unequal spheres read from a table scaled onto another mass",
          "[granular][table]") {
    // masses m and 8 m: the rule's pairs range from m/2 to 4 m, the table is
    // built for m_ref = sqrt(m/2 4 m) = sqrt(2) m and this pair (8/9 m) is
    // scaled onto it by l = (8/9 / sqrt(2))^2
    const double v0 = 1.0, dt = 1e-6;
    Scene s = detected(SceneBuilder("unequal")
                           .end_time(3e-4)
                           .sample_dt(1e-5)
                           .body("a", mass, 1e-3, Vec3(0, 0, 0), Vec3(v0, 0, 0))
                           .body("b", 8 * mass, 2e-3, Vec3(3.05e-3, 0, 0), Vec3::Zero())
                           .build());
    const dem::ManyTablePlan plan = dem::many_table_plan(s, "table");
    REQUIRE(plan.groups.size() == 1);
    CHECK(plan.groups[0].m_ref == Approx(std::sqrt(2.0) * mass).epsilon(1e-12));
    for (const std::string method : {"table", "table-strang"}) {
        dem::ManyOptions mo;
        mo.method = method;
        mo.dt = dt;
        mo.keep_trajectory = true;
        mo.tables = tables_of(s, method, dt);
        const double stated = mo.tables->motion[0]->accuracy();
        const dem::ManyResult mr = dem::run_many(s, mo);
        const Trajectory& t = mr.result.trajectory;
        const std::size_t last = t.samples() - 1;
        const double e = (t.vel(last, 1).x() - t.vel(last, 0).x()) / v0;
        const double e_closed = std::exp(-M_PI * law.a / std::sqrt(5 - law.a * law.a));
        const Vec3 p0 = mass * t.vel(0, 0) + 8 * mass * t.vel(0, 1);
        const Vec3 p1 = mass * t.vel(last, 0) + 8 * mass * t.vel(last, 1);
        INFO(method << ": restitution " << e << ", closed form " << e_closed << ", accuracy "
                    << stated);
        REQUIRE(mr.statistics.episodes == 1);
        CHECK(std::abs(e - e_closed) <= 4 * stated);
        CHECK((p1 - p0).norm() < 1e-15 * p0.norm());
    }
}

// The largest velocity error over the bodies at the last sample, of
// table-curve-strang at each step in `dts` against the many-body reference
// (the curve has no grid error, so the step's order shows alone).
static std::vector<double> curve_strang_errors(const Scene& s, long episodes,
                                               std::initializer_list<double> dts) {
    const dem::ManyTablePlan plan = dem::many_table_plan(s, "table-curve-strang");
    REQUIRE(plan.groups.size() == 1);
    const dem::ManyTableGroup& g = plan.groups[0];
    auto ts = std::make_shared<table::TableSet>();
    ts->kind = table::TableSet::Kind::curve;
    if (table::normalise_family(g.law, g.m_ref).speed_free()) {
        ts->curves = {std::make_shared<const table::Curve>(reference::build_curve(g.law, g.m_ref))};
    } else { // a family over the impact speeds the plan asks for (section 8)
        auto f = std::make_shared<const table::CurveFamily>(
            reference::build_curve_family(g.law, g.m_ref, g.v_max));
        ts->curves = {std::make_shared<const table::Curve>(f->curves.back())};
        ts->families = {f};
    }
    const Result ref = reference::solve_many(s, reference::ManyOptions{}, nullptr);
    const Trajectory& rt = ref.trajectory;
    std::vector<double> out;
    for (const double dt : dts) {
        dem::ManyOptions mo;
        mo.method = "table-curve-strang";
        mo.dt = dt;
        mo.keep_trajectory = true;
        mo.tables = ts;
        const dem::ManyResult mr = dem::run_many(s, mo);
        REQUIRE(mr.statistics.episodes == episodes);
        const Trajectory& t = mr.result.trajectory;
        double e = 0;
        for (std::size_t i = 0; i < s.bodies.size(); ++i)
            e = std::max(e, (t.vel(t.samples() - 1, i) - rt.vel(rt.samples() - 1, i)).norm());
        out.push_back(e);
    }
    return out;
}

TEST_CASE("table-curve-strang: an oblique damped pair converges at second order (the normal's "
          "turning in the half kick)",
          "[granular][table]") {
    // A strikes B at rest with an impact parameter of one radius: during the
    // contact the normal turns and, in free flight, the distance accelerates
    // by |w_t|^2 / d, which the 1-D curve does not see; with the rate-
    // dependent damping that was a first-order error (measured 1.06e-6,
    // 5.4e-7, 2.7e-7 m/s at 4, 2, 1 us: docs/table-method.md, section 9).
    const double r = 1e-3;
    Scene s = SceneBuilder("oblique", 3)
                  .end_time(1.6e-3)
                  .sample_dt(1e-4)
                  .body("A", mass, r, Vec3(0, 0, 0), Vec3(1.0, 0, 0))
                  .body("B", mass, r, Vec3(3 * r, r, 0), Vec3::Zero())
                  .build();
    s = detected(s);
    const std::vector<double> e = curve_strang_errors(s, 1, {4e-6, 2e-6, 1e-6});
    INFO("velocity error after the collision: " << e[0] << ", " << e[1] << ", " << e[2] << " m/s");
    // second order: the error falls 4x per halving (first order: 2x)
    CHECK(e[0] / e[1] > 3);
    CHECK(e[1] / e[2] > 3);
    CHECK(e[2] < 1e-7);
}

TEST_CASE("table-curve-strang: a sphere striking two at once converges at second order (the "
          "simultaneous contacts composed)",
          "[granular][table]") {
    // The scene of "a sphere striking two at once": A's two contacts open in
    // the same step, each changing the other's rate while both last. Summed
    // as if each acted alone, the damping's response to that change is lost:
    // first order (docs/table-method.md, section 9); composed, second.
    const double r = 1e-3, d = 2.05e-3, c30 = std::cos(M_PI / 6), s30 = std::sin(M_PI / 6);
    Scene s = SceneBuilder("three")
                  .end_time(3e-4)
                  .sample_dt(1e-5)
                  .body("A", mass, r, Vec3(0, 0, 0), Vec3(1.0, 0, 0))
                  .body("B", mass, r, Vec3(d * c30, d * s30, 0), Vec3::Zero())
                  .body("C", mass, r, Vec3(d * c30, -d * s30, 0), Vec3::Zero())
                  .build();
    s = detected(s);
    const std::vector<double> e = curve_strang_errors(s, 2, {2e-6, 1e-6, 5e-7});
    INFO("velocity error after the collision: " << e[0] << ", " << e[1] << ", " << e[2] << " m/s");
    CHECK(e[0] / e[1] > 3);
    CHECK(e[1] / e[2] > 3);
}

TEST_CASE("table-curve-strang: a Kuwabara-Kono oblique pair converges at second order (the "
          "impact speed kept consistent with the state)",
          "[granular][table]") {
    // The oblique pair above with a speed-dependent restitution: the family
    // of curves over lambda (docs/table-method.md, section 8), its lambda
    // from the pair's impact speed in the contact set. During the contact
    // the normal's turning moves the state off the curve it entered on, so
    // the onset's impact speed no longer gives the contact's lambda: read at
    // it, the error stayed at 2.9e-7 m at 1 ms on the gas64_kk scene from 2
    // to 0.5 us. The impact speed the state implies (FamilyLookup::
    // step_tracked) converges at second order.
    const double r = 1e-3;
    Scene s = SceneBuilder("oblique kk", 3)
                  .end_time(1.6e-3)
                  .sample_dt(1e-4)
                  .body("A", mass, r, Vec3(0, 0, 0), Vec3(1.0, 0, 0))
                  .body("B", 2 * mass, 1.2 * r, Vec3(3 * r, r, 0), Vec3::Zero())
                  .build();
    s = detected(s);
    s.rules[0].law = KuwabaraKono{.k = 2.5e6, .c = 5};
    const std::vector<double> e = curve_strang_errors(s, 1, {4e-6, 2e-6, 1e-6});
    INFO("velocity error after the collision: " << e[0] << ", " << e[1] << ", " << e[2] << " m/s");
    CHECK(e[0] / e[1] > 3);
    CHECK(e[1] / e[2] > 3);
    CHECK(e[2] < 1e-7);
}
