// Friction in the many-body reference (reference/hybrid_friction.cpp,
// docs/many-reference.md, "Friction"): one oblique impact through the
// many-body path equals reference/oblique (on a wall and between two
// spheres, without and with a tangential dashpot), a frictional cluster on
// a floor keeps its energy balance with the works integrated in the state
// and converges in rtol (also with a dashpot), and a dashpot is refused
// naming the key unless its smoothing is accepted as a warning (rolling
// resistance: test_many_rolling.cpp).
#include "common/closed_forms.hpp"
#include "common/errors.hpp"
#include "common/scene.hpp"
#include "common/scene_builder.hpp"
#include "many_friction.hpp"
#include "reference/many.hpp"
#include "reference/oblique.hpp"
#include "scenes.hpp"
#include "support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

using namespace demlab;
namespace ob = demlab::reference::oblique;

namespace {
using test::balance;
using test::end_state;
using test::max_difference;
using test::rule;

// Chung & Ooi's test 4 sphere (alumina, R = 2.5 mm, 3.9 m/s), elastic
// Hertz on a rigid wall, Mindlin springs from the material.
constexpr double R = 0.0025, rho = 4000, E = 3.8e11, nu = 0.23, speed = 3.9;
const double mass = test::sphere_mass(rho, R);
const double Es = E / (1 - nu * nu);
const double Gs = E / (2 * (1 + nu)) / (2 - nu);
const double kn = 4.0 / 3.0 * Es * std::sqrt(R);
const double kt = 8 * Gs * std::sqrt(R);

Friction mindlin(double mu, double k) {
    Friction f;
    f.mu = mu;
    f.model = Tangential::mindlin;
    f.kt = k;
    return f;
}

// Inaccuracy::warn: the dashpot's smoothed slip -> stick is accepted as a
// warning (its refusal under the default is tested below).
reference::ManyOptions options(double rtol = 1e-13) {
    reference::ManyOptions o;
    o.base.rtol = rtol;
    o.base.inaccuracy = reference::Inaccuracy::warn;
    return o;
}

// The rebound's largest difference (velocity and r w of each body, over
// the impact speed) between the many-body path's end state and oblique's.
double rebound_difference(const Scene& s, const ob::Problem& p, double v0,
                          const reference::ManyOptions& opt = options(),
                          reference::ManyReport* report = nullptr) {
    reference::ManyReport own;
    reference::ManyReport& rep = report ? *report : own;
    const Result m = reference::solve_many(s, opt, &rep);
    const ob::Result o = ob::solve(p);
    REQUIRE(o.contact);
    REQUIRE(m.episodes.size() == 1);
    CHECK(std::abs(m.episodes[0].onset - o.onset) < 1e-9 * (o.separation - o.onset));
    CHECK(std::abs(m.episodes[0].separation - o.separation) < 1e-9 * (o.separation - o.onset));
    const std::size_t last = m.trajectory.samples() - 1;
    const Vec3 va = m.trajectory.vel(last, 0);
    double d = std::max({std::abs(va.x() - o.after.va.x()), std::abs(va.y() - o.after.va.y()),
                         std::abs(va.z()), p.a.radius * std::abs(rep.spin[0].z() - o.after.wa)});
    if (p.b) {
        const Vec3 vb = m.trajectory.vel(last, 1);
        d = std::max({d, std::abs(vb.x() - o.after.vb.x()), std::abs(vb.y() - o.after.vb.y()),
                      p.b->radius * std::abs(rep.spin[1].z() - o.after.wb)});
    }
    INFO("spin " << rep.spin[0].z() << " against " << o.after.wa);
    return d / v0;
}

// The end_time for a free flight of `gap` at `v` and three contact times.
double end_after(double gap, double v, const Law& law, double m) {
    return gap / v + 3 * closed_form::estimated_collision_time(law, m, v);
}

} // namespace

namespace {
// Chung & Ooi's test 4 sphere at `deg` degrees with spin `spin` on a wall,
// as a plane problem and as a many-body scene (a detected wall rule).
std::pair<ob::Problem, Scene> wall_impact(double deg, double spin, double damping = 0) {
    const double th = deg * std::numbers::pi / 180, gap = 1e-5;
    const double vn = speed * std::cos(th);
    ob::Problem p;
    p.a = {R, mass, 0, ob::Vec2(0, R + gap), ob::Vec2(speed * std::sin(th), -vn), spin};
    p.law = Hertz{kn};
    p.friction = mindlin(0.092, kt);
    p.friction.damping = damping;
    Scene s = SceneBuilder("oblique-wall")
                  .end_time(end_after(gap, vn, p.law, mass))
                  .sample_dt(end_after(gap, vn, p.law, mass))
                  .wall("floor", Vec3::Zero(), Vec3::UnitY())
                  .body("a", mass, R, Vec3(0, R + gap, 0), Vec3(p.a.velocity.x(), -vn, 0))
                  .build();
    s.bodies[0].w = Vec3(0, 0, spin);
    s.detected = true;
    s.contacts.clear();
    s.rules.push_back(rule(ContactRule::Kind::bodies_with_wall, 0, p.law, p.friction));
    return {p, s};
}
} // namespace

TEST_CASE("many-body friction: an oblique impact on a wall equals reference/oblique",
          "[many][friction]") {
    // 20 degrees: stick, slip and stick again (the contact-point slip
    // reverses); 60 degrees: gross sliding; 5 degrees with backspin.
    for (const auto& [deg, spin] : {std::pair{20.0, 0.0}, {60.0, 0.0}, {5.0, -800.0}}) {
        const auto [p, s] = wall_impact(deg, spin);
        INFO(deg << " degrees");
        CHECK(rebound_difference(s, p, speed) < 1e-9);
    }
}

TEST_CASE("many-body friction: an oblique impact with a tangential dashpot equals "
          "reference/oblique",
          "[many][friction]") {
    // The dashpot's slip ends where |u| reaches 0, rooted at |u| =
    // stick_speed (1e-10 of the speed scale): the plane model roots the
    // sign change of its scalar slip velocity exactly. 20 degrees: slides
    // from onset (the dashpot's trial force outgrows the Coulomb bound at
    // onset), sticks when the contact-point slip stops, slips back and
    // sticks again; 60: gross sliding; 5 with backspin.
    for (const auto& [deg, spin] : {std::pair{20.0, 0.0}, {60.0, 0.0}, {5.0, -800.0}}) {
        const auto [p, s] = wall_impact(deg, spin, 0.3);
        INFO(deg << " degrees");
        reference::ManyReport rep;
        const double d = rebound_difference(s, p, speed, options(), &rep);
        CHECK(d < 1e-9);
        if (deg == 20.0) CHECK(rep.counts.friction_switches >= 2); // slip -> stick -> slip
        // halving stick_speed moves the rebound by less than 1e-11 of the impact speed
        reference::ManyOptions half = options();
        half.stick_speed /= 2;
        const double dh = rebound_difference(s, p, speed, half);
        CHECK(std::abs(dh - d) < 1e-11);
    }
}

TEST_CASE("many-body friction: an oblique impact of two spinning spheres equals "
          "reference/oblique",
          "[many][friction]") {
    // Chung & Ooi's test 7 pair (aluminium alloy spheres of 0.1 m, 0.2 m/s
    // each) at 30 degrees with opposite spins, elastic.
    const double r = 0.1, rho_al = 2699, m = test::sphere_mass(rho_al, r);
    const double Ea = 7.0e10, na = 0.3;
    const double Esa = Ea / (2 * (1 - na * na)), Gsa = Ea / (2 * (1 + na)) / (2 * (2 - na));
    const double Rs = r / 2, k = 4.0 / 3.0 * Esa * std::sqrt(Rs), k_t = 8 * Gsa * std::sqrt(Rs);
    const double th = 30 * std::numbers::pi / 180, v = 0.2, gap = 1e-4;
    const ob::Vec2 dir(std::sin(th), -std::cos(th));
    ob::Problem p;
    p.a = {r, m, 0, ob::Vec2(0, 2 * r + gap), v * dir, 3.0};
    p.b = ob::Sphere{r, m, 0, ob::Vec2(0, 0), -v * dir, 1.0};
    p.law = Hertz{k};
    p.friction = mindlin(0.4, k_t);
    const double end = end_after(gap, 2 * v * std::cos(th), p.law, m / 2);
    Scene s = SceneBuilder("oblique-pair")
                  .end_time(end)
                  .sample_dt(end)
                  .body("a", m, r, Vec3(0, 2 * r + gap, 0), Vec3(v * dir.x(), v * dir.y(), 0))
                  .body("b", m, r, Vec3::Zero(), Vec3(-v * dir.x(), -v * dir.y(), 0))
                  .build();
    s.bodies[0].w = Vec3(0, 0, 3.0);
    s.bodies[1].w = Vec3(0, 0, 1.0);
    s.detected = true;
    s.contacts.clear();
    s.rules.push_back(rule(ContactRule::Kind::body_pairs, 0, p.law, p.friction));
    CHECK(rebound_difference(s, p, 2 * v) < 1e-9);
    SECTION("with a tangential dashpot") {
        p.friction.damping = 0.3;
        s.rules[0].friction.damping = 0.3;
        CHECK(rebound_difference(s, p, 2 * v) < 1e-9);
    }
}

namespace {
// Four spheres dropped onto a frictional floor and onto each other with
// lateral velocities and spins, elastic hertz, Mindlin springs, gravity.
Scene frictional_cluster(double end_time, double damping = 0) {
    const double r = 1e-3, m = test::sphere_mass(2500, r), k = 8.2e5, kw = 1.16e6;
    Scene s = SceneBuilder("friction-cluster")
                  .end_time(end_time)
                  .sample_dt(end_time / 4)
                  .gravity(Vec3(0, 0, -9.81))
                  .wall("floor", Vec3::Zero(), Vec3::UnitZ())
                  .body("a", m, r, Vec3(0, 0, 1.05e-3), Vec3(0.05, 0, -0.1))
                  .body("b", m, r, Vec3(1.2e-3, 0.9e-3, 3.0e-3), Vec3(-0.1, -0.05, -0.2))
                  .body("c", m, r, Vec3(-1.0e-3, 1.0e-3, 3.4e-3), Vec3(0.15, -0.1, -0.3))
                  .body("d", m, r, Vec3(0.3e-3, -1.5e-3, 3.2e-3), Vec3(0.0, 0.2, -0.25))
                  .build();
    s.bodies[0].w = Vec3(0, 300, 0);
    s.bodies[1].w = Vec3(-200, 0, 100);
    s.bodies[3].w = Vec3(0, 0, -400);
    s.detected = true;
    s.contacts.clear();
    s.rules.push_back(
        rule(ContactRule::Kind::body_pairs, 0, Hertz{k}, mindlin(0.3, 0.8235 * 1.5 * k)));
    s.rules.push_back(
        rule(ContactRule::Kind::bodies_with_wall, 0, Hertz{kw}, mindlin(0.5, 0.8235 * 1.5 * kw)));
    for (ContactRule& r : s.rules)
        r.friction.damping = damping;
    return s;
}

} // namespace

TEST_CASE("many-body friction: a frictional cluster keeps its energy balance and converges in "
          "rtol",
          "[many][friction]") {
    const Scene s = frictional_cluster(0.02);
    reference::ManyReport rep;
    const Result r = reference::solve_many(s, options(), &rep);
    REQUIRE(r.episodes.size() >= 6);
    CHECK(rep.counts.friction_switches >= 4); // sticks and slips
    CHECK(rep.counts.largest_cluster >= 3);
    // kinetic + rotational + gravity's potential - (W_n + W_t) is the
    // initial total: the works come from the integrated state, the
    // energies from the bodies' state.
    const reference::ManyEnergy &e0 = rep.energy.front(), &e1 = rep.energy.back();
    const double total0 = e0.kinetic + e0.rotational + e0.gravity;
    const double scale = e0.kinetic + e0.rotational;
    const double balance =
        e1.kinetic + e1.rotational + e1.gravity - rep.work_normal - rep.work_tangential - total0;
    INFO("balance " << balance << " J of " << scale << " J; W_n " << rep.work_normal << ", W_t "
                    << rep.work_tangential);
    CHECK(std::abs(balance) < 1e-9 * scale);
    // the normal laws are elastic: what the normal forces did is stored in
    // the contacts still open; friction only dissipates (slip work >= 0)
    const double slip_work = -rep.work_tangential - (e1.elastic + rep.work_normal);
    CHECK(slip_work > 0);
    CHECK(e1.dissipated == Approx(slip_work).margin(1e-9 * scale));
    CHECK(e1.rotational > 0);
    // self-convergence: the end state at rtol 1e-11 and 1e-12 against 1e-13
    const std::vector<double> ref = end_state(s, options(1e-13)),
                              d11 = end_state(s, options(1e-11)),
                              d12 = end_state(s, options(1e-12));
    INFO("1e-11: " << max_difference(d11, ref) << ", 1e-12: " << max_difference(d12, ref));
    CHECK(max_difference(d12, ref) < max_difference(d11, ref));
    CHECK(max_difference(d11, ref) < 1e-9); // measured 6.0e-11
}

TEST_CASE("many-body friction: a frictional cluster with a tangential dashpot keeps its energy "
          "balance and converges in rtol and in stick_speed",
          "[many][friction]") {
    // frictional_cluster with damping 0.3 on every rule to 1.1 ms: a's
    // bounce on the floor and the glancing 3-D impact of b and c (spins
    // about two axes), each sliding from onset (the dashpot's slip, Ft = -mu
    // Fn u/|u|), stopping at u . e = stick_speed and slipping again as it
    // unloads. (Longer, the cluster's later contacts amplify what the
    // smoothing moves: docs/many-reference.md, "The tangential dashpot".)
    const Scene s = frictional_cluster(0.0011, 0.3);
    reference::ManyReport rep;
    const Result r = reference::solve_many(s, options(), &rep);
    CHECK(r.episodes.size() == 2);
    CHECK(rep.counts.friction_switches >= 4);
    const double scale = rep.energy.front().kinetic + rep.energy.front().rotational;
    INFO("balance " << balance(rep) << " J of " << scale << " J; W_t " << rep.work_tangential);
    CHECK(std::abs(balance(rep)) < 1e-9 * scale);
    // the normal laws are elastic: dashpot and slip only take energy
    const reference::ManyEnergy& e1 = rep.energy.back();
    CHECK(-rep.work_tangential - (e1.elastic + rep.work_normal) > 0);
    // self-convergence: the end state at rtol 1e-11 and 1e-12 against
    // 1e-14 (measured 1.05e-10 and 4.3e-13)
    const std::vector<double> ref = end_state(s, options(1e-14)),
                              d11 = end_state(s, options(1e-11)),
                              d12 = end_state(s, options(1e-12));
    INFO("1e-11: " << max_difference(d11, ref) << ", 1e-12: " << max_difference(d12, ref));
    CHECK(max_difference(d12, ref) < max_difference(d11, ref));
    CHECK(max_difference(d11, ref) < 1e-9);
    // the smoothing: stick_speed halved moves the end state by less than
    // rtol 1e-11 does (measured 9.6e-12)
    reference::ManyOptions half = options(1e-14);
    half.stick_speed /= 2;
    const double dh = max_difference(end_state(s, half), ref);
    INFO("stick_speed / 2: " << dh);
    CHECK(dh < max_difference(d11, ref));
}

TEST_CASE("many-body friction: a dashpot is refused unless its smoothing is accepted as a "
          "warning",
          "[many][friction]") {
    Scene s = frictional_cluster(0.01);
    {
        s.end_time = 2e-4;
        s.rules[1].friction.damping = 0.3;
        reference::ManyOptions strict = options();
        strict.base.inaccuracy = reference::Inaccuracy::error;
        CHECK_THROWS_WITH(reference::solve_many(s, strict, nullptr),
                          Catch::Contains("'tangential_damping'") &&
                              Catch::Contains("--inaccuracy warn"));
        reference::ManyReport rep;
        reference::solve_many(s, options(), &rep);
        REQUIRE(rep.warnings.size() == 1);
        CHECK_THAT(rep.warnings[0], Catch::Contains("'tangential_damping'"));
        s.rules[1].friction.damping = 0;
        reference::ManyReport plain;
        reference::solve_many(s, strict, &plain);
        CHECK(plain.warnings.empty());
    }
}

TEST_CASE("many-body friction: a sliding impact of two spheres in 3-D ends without stalling",
          "[many][friction]") {
    // Glancing, with spins about every axis: the contact slides to its end,
    // where the slip limit mu Fn / kt(x) vanishes and the slip direction's
    // rate |P(u)| / |s| with it (hybrid_friction.cpp, the slip floor).
    const double r = 1e-3, m = test::sphere_mass(2500, r), k = 8.2e5;
    Scene s = SceneBuilder("sliding-pair")
                  .end_time(4e-4)
                  .sample_dt(4e-4)
                  .body("a", m, r, Vec3(0, 0, 0), Vec3(0.2, 1.5, -0.7))
                  .body("b", m, r, Vec3(2.02e-3, 0.3e-3, 0.2e-3), Vec3(-0.2, -0.4, 0.6))
                  .build();
    s.bodies[0].w = Vec3(300, -800, 500);
    s.bodies[1].w = Vec3(-600, 200, 900);
    s.detected = true;
    s.contacts.clear();
    s.rules.push_back(
        rule(ContactRule::Kind::body_pairs, 0, Hertz{k}, mindlin(0.3, 0.8235 * 1.5 * k)));
    reference::ManyReport rep;
    const Result res = reference::solve_many(s, options(), &rep);
    REQUIRE(res.episodes.size() == 1);
    CHECK(res.episodes[0].separation > res.episodes[0].onset);
    const reference::ManyEnergy &e0 = rep.energy.front(), &e1 = rep.energy.back();
    const double balance = e1.kinetic + e1.rotational - rep.work_normal - rep.work_tangential -
                           (e0.kinetic + e0.rotational);
    CHECK(std::abs(balance) < 1e-9 * (e0.kinetic + e0.rotational));
    CHECK(-rep.work_tangential > 0); // closed: the slip work
}

TEST_CASE("many-body friction: box27f (damped, frictional, six walls) is solved, balances its "
          "energy and keeps its budget",
          "[many][friction]") {
    Scene s = read_scene(test::source_path("tests/data/many/box27f.toml"));
    s.end_time = 0.025; // the first half: about 1 s (its whole 0.05 s: docs/many-reference.md)
    SECTION("solved") {
        reference::ManyReport rep;
        const Result r = reference::solve_many(s, options(), &rep);
        CHECK(rep.episodes > 50);
        CHECK(rep.counts.friction_switches > 50);
        const reference::ManyEnergy& e0 = rep.energy.front();
        const double E0 = e0.kinetic + e0.rotational + e0.gravity;
        for (std::size_t k = 1; k < rep.energy.size(); ++k) {
            const reference::ManyEnergy& e = rep.energy[k];
            CHECK(e.dissipated >= rep.energy[k - 1].dissipated); // damping and slip only take
            CHECK(e.rotational > 0);
        }
        const reference::ManyEnergy& e1 = rep.energy.back();
        const double residual =
            e1.kinetic + e1.rotational + e1.gravity - rep.work_normal - rep.work_tangential - E0;
        INFO("residual " << residual << " J of " << e0.kinetic << " J kinetic");
        CHECK(std::abs(residual) < 1e-9 * e0.kinetic);
        for (std::size_t i = 1; i < r.events.size(); ++i)
            CHECK(r.events[i - 1].t <= r.events[i].t);
    }
    SECTION("budget") {
        reference::ManyOptions o = options();
        o.max_minutes = 1e-4; // 6 ms of the estimated cost; the run costs ~200x that
        try {
            reference::solve_many(s, o, nullptr);
            FAIL("no error");
        } catch (const InputError& e) {
            CHECK_THAT(e.what(), Catch::Contains("--max-minutes"));
            CHECK_THAT(e.what(), Catch::Contains("a shorter end_time (at most about"));
        }
    }
}

TEST_CASE("many-body friction: a dashpot's slip resumed at rest keeps the stop direction, so the "
          "rebound does not depend on the sample interval or rtol",
          "[many][friction]") {
    // small_gas_friction's g20-g24 episode alone: the unloading contact
    // stops slipping at 88.2 us, and the cone, shrinking faster than the
    // dashpot relieves, is reached again at once with |u| at stick_speed.
    // The slip resumed there took u/|u| (CVODE's velocity error over |u|)
    // for its direction: the end state moved by 1.7e-3 (of 1 mm and 0.3
    // m/s) between samples every 1.5e-4 and 1e-6 s. Measured since: 3e-8.
    const Scene s = read_scene(test::source_path("tests/data/many/unloading_stop_dashpot.toml"));
    const std::vector<double> base = end_state(s, options());
    reference::ManyOptions fine = options();
    fine.base.sample_dt = 1e-6;
    const double ds = max_difference(base, end_state(s, fine));
    const double dr = max_difference(base, end_state(s, options(1e-12)));
    INFO("sample 1e-6 s: " << ds << ", rtol 1e-12: " << dr);
    CHECK(ds < 1e-6);
    CHECK(dr < 1e-6);
}
