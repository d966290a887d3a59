// The many-body reference (reference/many.hpp, docs/many-reference.md):
// it equals the few-body reference on a declared pair, flies in closed form
// between contacts, conserves an elastic gas's energy, converges in rtol,
// runs the 27-sphere box the few-body reference failed on, gives
// simultaneous onsets once each, and refuses budgets it would exceed
// naming the flag (friction: test_many_friction.cpp).
#include "common/errors.hpp"
#include "common/fill.hpp"
#include "common/scene_builder.hpp"
#include "reference/hybrid.hpp"
#include "reference/many.hpp"
#include "reference/many_budget.hpp"
#include "reference/solver.hpp"
#include "support.hpp"

#include <catch2/catch.hpp>
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <map>

using namespace demlab;

namespace {

ContactRule body_rule(const Law& law) {
    ContactRule r;
    r.kind = ContactRule::Kind::body_pairs;
    r.law = law;
    r.where = "test rule";
    return r;
}

ContactRule wall_rule(int wall, const Law& law) {
    ContactRule r;
    r.kind = ContactRule::Kind::bodies_with_wall;
    r.wall = wall;
    r.law = law;
    r.where = "test wall rule";
    return r;
}

// The declared-pairs scene turned into a detected one (same bodies, walls).
Scene detected(Scene s) {
    s.detected = true;
    s.contacts.clear();
    return s;
}

Result solve_many(const Scene& s, double rtol = 1e-13, reference::ManyReport* rep = nullptr) {
    reference::ManyOptions o;
    o.base.rtol = rtol;
    return reference::solve_many(s, o, rep);
}

// Events in time order; per pair onset, max, separation in turn.
void check_events(const Result& r) {
    for (std::size_t i = 1; i < r.events.size(); ++i)
        CHECK(r.events[i - 1].t <= r.events[i].t);
    std::map<PairKey, EventKind> last;
    for (const Event& e : r.events) {
        const auto it = last.find(e.pair);
        const EventKind want = it == last.end()                       ? EventKind::onset
                               : it->second == EventKind::onset       ? EventKind::max_overlap
                               : it->second == EventKind::max_overlap ? EventKind::separation
                                                                      : EventKind::onset;
        CHECK(e.kind == want);
        last[e.pair] = e.kind;
    }
}

// An elastic gas of n spheres (hertz, no damping) in a closed box of walls.
Scene walled_gas(long long n, double side, double end_time, bool gravity) {
    FillSpec f;
    f.prefix = "p";
    f.count = n;
    f.region_min = Vec3::Zero();
    f.region_max = Vec3::Constant(side);
    f.arrangement = Arrangement::random;
    f.radius_min = 0.8e-3;
    f.radius_max = 1.2e-3;
    f.density = 2500;
    f.velocity_spread = 1.0;
    f.seed = 11;
    SceneBuilder b("gas");
    b.end_time(end_time).sample_dt(end_time / 5);
    if (gravity) b.gravity(Vec3(0, 0, -9.81));
    for (int k = 0; k < 3; ++k) {
        b.wall(fmt::format("lo{}", k), Vec3::Zero(), Vec3::Unit(k));
        b.wall(fmt::format("hi{}", k), Vec3::Constant(side), -Vec3::Unit(k));
    }
    Scene s = b.build();
    s.bodies = fill_bodies(f);
    s.box = Box{Vec3::Zero(), Vec3::Constant(side), {false, false, false}};
    s.detected = true;
    const Law law = Hertz{.k = 8.2e5};
    s.rules.push_back(body_rule(law));
    for (int w = 0; w < 6; ++w)
        s.rules.push_back(wall_rule(w, Hertz{.k = 1.16e6}));
    return s;
}

} // namespace

TEST_CASE("many-body reference: a head-on pair equals the few-body reference of the declared "
          "pair",
          "[many]") {
    const Law law = Tsuji{.k = 2.5e6, .a = 0.1};
    const double m = 2500 * 4.0 / 3 * M_PI * 1e-9;
    const Scene declared = SceneBuilder("pair")
                               .end_time(2e-3)
                               .sample_dt(5e-4)
                               .gravity(Vec3(0, -9.81, 0))
                               .body("a", m, 1e-3, Vec3(0, 0, 0), Vec3(0.5, 0, 0))
                               .body("b", m, 1e-3, Vec3(2.2e-3, 0.3e-3, 0), Vec3(-0.5, 0, 0))
                               .contact("a", "b", law)
                               .build();
    Scene many = detected(declared);
    many.rules.push_back(body_rule(law));
    const Result a = reference::solve(declared, reference::Options{});
    const Result b = solve_many(many);
    REQUIRE(a.episodes.size() == 1);
    REQUIRE(b.episodes.size() == 1);
    const Episode &p = a.episodes[0], &q = b.episodes[0];
    CHECK(p.pair == q.pair);
    CHECK(std::abs(q.onset - p.onset) < 1e-10 * (p.separation - p.onset));
    CHECK(std::abs(q.separation - p.separation) < 1e-10 * (p.separation - p.onset));
    CHECK(std::abs(q.t_max_overlap - p.t_max_overlap) < 1e-10 * (p.separation - p.onset));
    CHECK(std::abs(q.max_overlap / p.max_overlap - 1) < 1e-10);
    CHECK(std::abs(q.restitution / p.restitution - 1) < 1e-10);
    CHECK(std::abs(q.impact_speed / p.impact_speed - 1) < 1e-10);
    REQUIRE(a.trajectory.samples() == b.trajectory.samples());
    for (std::size_t s = 0; s < a.trajectory.samples(); ++s)
        for (std::size_t i = 0; i < 2; ++i) {
            CHECK(a.trajectory.t[s] == b.trajectory.t[s]);
            CHECK((a.trajectory.pos(s, i) - b.trajectory.pos(s, i)).norm() < 1e-10 * 1e-3);
            CHECK((a.trajectory.vel(s, i) - b.trajectory.vel(s, i)).norm() < 1e-10 * 0.5);
        }
    check_events(b);
}

TEST_CASE("many-body reference: a ball bouncing on a wall flies in closed form between contacts",
          "[many]") {
    // Elastic hertz: each flight from separation (overlap 0, rebound speed
    // v) back to onset lasts 2 v / g, and lands at the speed it left with.
    const double m = 2500 * 4.0 / 3 * M_PI * 1e-9, g = 9.81;
    Scene s = SceneBuilder("bounce")
                  .end_time(0.2)
                  .sample_dt(0.01)
                  .gravity(Vec3(0, 0, -g))
                  .wall("floor", Vec3::Zero(), Vec3::UnitZ())
                  .body("ball", m, 1e-3, Vec3(0, 0, 3e-3), Vec3(0.1, 0, 0))
                  .contact("ball", "floor", Hertz{.k = 1.16e6})
                  .build();
    const Scene declared = s;
    s = detected(s);
    s.rules.push_back(wall_rule(0, Hertz{.k = 1.16e6}));
    const Result r = solve_many(s);
    REQUIRE(r.episodes.size() >= 4);
    for (std::size_t k = 1; k < r.episodes.size(); ++k) {
        const Episode &p = r.episodes[k - 1], &q = r.episodes[k];
        const double flight = 2 * p.rebound_speed / g;
        CHECK(std::abs((q.onset - p.separation) / flight - 1) < 1e-10);
        CHECK(std::abs(q.impact_speed / p.rebound_speed - 1) < 1e-10);
        CHECK(std::abs(p.restitution - 1) < 1e-10);
    }
    // the first onset: free fall from 2 mm above contact
    const double t_first = std::sqrt(2 * 2e-3 / g);
    CHECK(std::abs(r.episodes[0].onset / t_first - 1) < 1e-12);
    // and the samples are where the few-body reference puts them
    const Result f = reference::solve(declared, reference::Options{});
    REQUIRE(f.trajectory.samples() == r.trajectory.samples());
    for (std::size_t k = 0; k < r.trajectory.samples(); ++k)
        CHECK((f.trajectory.pos(k, 0) - r.trajectory.pos(k, 0)).norm() < 1e-12);
    check_events(r);
}

TEST_CASE("many-body reference: an elastic walled gas keeps its energy to 1e-9 and converges in "
          "rtol",
          "[many]") {
    const Scene s = walled_gas(40, 0.016, 0.01, true);
    reference::ManyReport rep;
    const Result r = solve_many(s, 1e-13, &rep);
    REQUIRE(rep.energy.size() == 6);
    const double e0 = rep.energy[0].kinetic + rep.energy[0].elastic;
    double worst = 0;
    for (const reference::ManyEnergy& e : rep.energy)
        worst = std::max(worst, std::abs(e.dissipated) / e0);
    CHECK(worst < 1e-9);
    CHECK(rep.episodes > 50); // the gas collides: the figure means something
    check_events(r);
    // Self-convergence: final positions at rtol 1e-11 and 1e-12 against 1e-13.
    const Result r11 = solve_many(s, 1e-11), r12 = solve_many(s, 1e-12);
    const auto diff = [&](const Result& x) {
        double d = 0;
        const std::size_t last = x.trajectory.samples() - 1;
        for (std::size_t i = 0; i < x.trajectory.bodies(); ++i)
            d = std::max(d, (x.trajectory.pos(last, i) - r.trajectory.pos(last, i)).norm());
        return d;
    };
    const double d11 = diff(r11), d12 = diff(r12);
    INFO("rtol 1e-11: " << d11 << " m, 1e-12: " << d12 << " m");
    CHECK(r11.episodes.size() == r.episodes.size());
    CHECK(d12 < d11);
    CHECK(d11 < 1e-6 * 1e-3);
}

TEST_CASE("many-body reference: the 27-sphere box under gravity runs to its end time", "[many]") {
    const Scene s = read_scene(test::source_path("tests/data/many/box27.toml"));
    reference::ManyReport rep;
    const Result r = solve_many(s, 1e-13, &rep);
    REQUIRE(r.trajectory.samples() > 0);
    CHECK(r.trajectory.t.back() == s.end_time);
    CHECK(rep.episodes > 100);
    CHECK(rep.counts.largest_cluster >= 2);
    // damped contacts only take energy: dissipated grows
    for (std::size_t k = 1; k < rep.energy.size(); ++k)
        CHECK(rep.energy[k].dissipated >= rep.energy[k - 1].dissipated - 1e-15);
    check_events(r);
}

TEST_CASE("many-body reference: simultaneous onsets give both events once", "[many]") {
    // b at rest between a and c, which approach it at the same speed from
    // the same distance: a-b and b-c touch at the same instant.
    const double m = 2500 * 4.0 / 3 * M_PI * 1e-9;
    const Law law = Hertz{.k = 8.2e5};
    const Scene declared = SceneBuilder("three")
                               .end_time(4e-3)
                               .sample_dt(1e-3)
                               .body("a", m, 1e-3, Vec3(-3e-3, 0, 0), Vec3(0.7, 0, 0))
                               .body("b", m, 1e-3, Vec3(0, 0, 0), Vec3(0, 0, 0))
                               .body("c", m, 1e-3, Vec3(3e-3, 0, 0), Vec3(-0.7, 0, 0))
                               .contact("a", "b", law)
                               .contact("b", "c", law)
                               .contact("a", "c", law)
                               .build();
    Scene s = detected(declared);
    s.rules.push_back(body_rule(law));
    const Result r = solve_many(s);
    check_events(r);
    std::map<PairKey, int> onsets;
    for (const Event& e : r.events)
        onsets[e.pair] += e.kind == EventKind::onset;
    REQUIRE(onsets.size() == 2);
    for (const auto& [k, n] : onsets)
        CHECK(n == 1);
    REQUIRE(r.episodes.size() == 2);
    CHECK(r.episodes[0].onset == r.episodes[1].onset);
    CHECK(std::abs(r.episodes[0].onset - 1e-3 / 0.7) < 1e-12 * 1e-3);
    CHECK(r.episodes[0].max_overlap == Approx(r.episodes[1].max_overlap).epsilon(1e-12));
    // the few-body reference of the same pairs
    const Result f = reference::solve(declared, reference::Options{});
    REQUIRE(f.episodes.size() == 2);
    for (std::size_t k = 0; k < 2; ++k) {
        CHECK(std::abs(f.episodes[k].separation - r.episodes[k].separation) < 1e-15);
        CHECK(std::abs(f.episodes[k].restitution / r.episodes[k].restitution - 1) < 1e-10);
    }
}

TEST_CASE("many-body reference: a budget it would exceed is refused naming the flag", "[many]") {
    Scene s = read_scene(test::source_path("tests/data/many/box27.toml"));
    SECTION("budget") {
        reference::ManyOptions o;
        o.base.max_events = 50;
        try {
            reference::solve_many(s, o, nullptr);
            FAIL("no error");
        } catch (const InputError& e) {
            CHECK_THAT(e.what(), Catch::Contains("--max-events"));
            CHECK_THAT(e.what(), Catch::Contains("end_time"));
        }
    }
    SECTION("estimated minutes") {
        reference::ManyOptions o;
        o.max_minutes = 1e-4; // 6 ms of the estimated cost; the run costs ~1000x that
        try {
            reference::solve_many(s, o, nullptr);
            FAIL("no error");
        } catch (const InputError& e) {
            CHECK_THAT(e.what(), Catch::Contains("--max-minutes"));
            CHECK_THAT(e.what(), Catch::Contains("a shorter end_time (at most about"));
            CHECK_THAT(e.what(), Catch::Contains("--max-events"));
        }
    }
}

TEST_CASE("many-body reference: a body leaving a closed box is a numerical failure naming it",
          "[many]") {
    const double m = 2500 * 4.0 / 3 * M_PI * 1e-9;
    Scene s = SceneBuilder("leave")
                  .end_time(0.02)
                  .sample_dt(0.005)
                  .body("a", m, 1e-3, Vec3(5e-3, 5e-3, 5e-3), Vec3(1, 0, 0))
                  .body("b", m, 1e-3, Vec3(2e-3, 2e-3, 2e-3), Vec3(0, 0, 0))
                  .build();
    s.detected = true;
    s.box = Box{Vec3::Zero(), Vec3::Constant(1e-2), {false, false, false}};
    s.rules.push_back(body_rule(Hertz{.k = 8.2e5}));
    try {
        solve_many(s);
        FAIL("no error");
    } catch (const NumericalError& e) {
        CHECK(e.kind() == NumericalKind::left_domain);
        CHECK_THAT(e.what(), Catch::Contains("body a left the box through its x max face"));
    }
}

TEST_CASE("many-body reference: a free pair restarted at its closest approach gets its rate root "
          "below 0, others keep theirs",
          "[many]") {
    // granular_gas.toml looped at t = 0.02295 s: a free pair's rate root
    // (closest approach) fired at a local time below the absolute time's
    // resolution, where the rate is rounding noise, and every restart began
    // from the same state. Pairs: 0 passing its closest approach (D normal
    // to the relative velocity: rate exactly 0), 1 approaching, 2 in
    // contact, 3 at rest relative to each other (rate 0, no acceleration).
    const Law law = Hertz{1e6};
    const Scene s = SceneBuilder("closest")
                        .end_time(1.0)
                        .sample_dt(1.0)
                        .body("a", 1e-3, 1e-5, Vec3(0, 0, 0), Vec3(0, 0.3, 0))
                        .body("b", 1e-3, 1e-5, Vec3(2.1e-3, 0, 0), Vec3(0, 0, 0))
                        .body("c", 1e-3, 1e-5, Vec3(0, 0, 3e-3), Vec3(0, 0, -0.5))
                        .body("d", 1e-3, 1e-5, Vec3(4.0e-3, 0, 0), Vec3(0, 0, 0))
                        .body("e", 1e-3, 1e-5, Vec3(1e-2, 0, 0), Vec3(0, 0, 0))
                        .body("f", 1e-3, 1e-5, Vec3(1.25e-2, 0, 0), Vec3(0, 0, 0))
                        .contact("a", "b", law)
                        .contact("c", "a", law)
                        .contact("b", "d", law)
                        .contact("e", "f", law)
                        .build();
    reference::detail::Model model(s);
    using reference::detail::Arm;
    using reference::detail::Mode;
    for (auto& p : model.pairs)
        p.arm = Arm::closest;
    model.pairs[2].mode = Mode::contact; // b-d overlap 1e-4 m
    model.pairs[2].arm = Arm::max;
    std::vector<double> y(model.size()), yd(model.size()), g(2 * model.pairs.size());
    model.initial_state(y.data());
    model.rhs(y.data(), yd.data());
    REQUIRE(model.kinematics(0, y.data()).v == 0);
    REQUIRE(model.kinematics(1, y.data()).v > 0);
    REQUIRE(model.kinematics(3, y.data()).v == 0);
    model.roots(y.data(), g.data());
    CHECK(g[1] == 0); // unguarded: the rate root of the passing pair sits at 0
    CHECK(model.guard_passed_approaches(y.data(), yd.data()) == 1);
    model.roots(y.data(), g.data());
    CHECK(g[1] < 0);                                // past its closest approach
    CHECK(g[1] >= -16 * 0.3 * 2.3e-16);             // by twice the rounding band only
    CHECK(g[3] == model.kinematics(1, y.data()).v); // approaching: unchanged
    CHECK(g[5] == model.kinematics(2, y.data()).v); // in contact: unchanged
    CHECK(g[7] == 0);                               // no relative motion: no guard
    for (const auto& p : model.pairs)
        CHECK((&p == &model.pairs[0]) == (p.rate_guard > 0));
    // Once the pair has moved on, the next restart clears the guard.
    for (int k = 0; k < 3; ++k)
        y[k] = 1e-4 * (k == 1); // a moved 0.1 mm along its velocity
    CHECK(model.guard_passed_approaches(y.data(), yd.data()) == 0);
    CHECK(model.pairs[0].rate_guard == 0);
}

TEST_CASE("many-body reference: the default skin leaves a resting neighbour out of a collision's "
          "cluster",
          "[many]") {
    // a hits b head-on; c rests beside b with a gap of 0.1 R, never
    // touched. At the default skin (0.05 R) the cluster is a and b; at
    // 0.2 R (the old default, which made a bouncing bed one cluster of ~120
    // bodies: docs/many-reference.md, "Skin") c joins it as a bystander.
    const double m = 2500 * 4.0 / 3 * M_PI * 1e-9, R = 1e-3;
    const Law law = Hertz{.k = 8.2e5};
    Scene s = detected(SceneBuilder("bystander")
                           .end_time(4e-3)
                           .sample_dt(1e-3)
                           .body("a", m, R, Vec3(-3e-3, 0, 0), Vec3(0.7, 0, 0))
                           .body("b", m, R, Vec3(0, 0, 0), Vec3(0, 0, 0))
                           .body("c", m, R, Vec3(0, 2.1e-3, 0), Vec3(0, 0, 0))
                           .build());
    s.rules.push_back(body_rule(law));
    reference::ManyReport def, wide;
    reference::ManyOptions o;
    o.base.rtol = 1e-13;
    const Result r = reference::solve_many(s, o, &def);
    o.skin = 0.2 * R;
    const Result w = reference::solve_many(s, o, &wide);
    CHECK(def.counts.skin == Approx(0.05 * R).epsilon(1e-15));
    CHECK(def.counts.largest_cluster == 2);
    CHECK(wide.counts.largest_cluster == 3);
    REQUIRE(r.episodes.size() == 1);
    REQUIRE(w.episodes.size() == 1);
    CHECK(r.episodes[0].pair == PairKey{0, 1, false});
    CHECK(std::abs(r.episodes[0].onset - 1e-3 / 0.7) < 1e-12 * 1e-3);
    CHECK(std::abs(r.episodes[0].separation - w.episodes[0].separation) < 1e-15);
    CHECK(std::abs(r.episodes[0].restitution - 1) < 1e-10);
    check_events(r);
}

TEST_CASE("many-body reference: the budget refuses by its projection before it is spent",
          "[many]") {
    // end_time 1 s, 10 minutes: a run that spends 0.01 minutes per 0.01 s
    // (1 minute a second) fits; one whose cost rate then jumps to 200
    // minutes a second (a bed that lands) is refused within end_time / 100
    // of the jump, with 2 of the 10 minutes spent.
    using reference::detail::ManyBudget;
    const double per_min = 60 / ManyBudget::s_body_window; // body-windows in a minute
    ManyBudget b(10, 1.0, "scene.toml");
    reference::ManyCounts c;
    double T = 0;
    for (; T < 0.5 - 1e-12; T += 0.001) {
        c.body_windows += 0.001 * per_min;
        REQUIRE_NOTHROW(b.check(T + 0.001, c));
    }
    double refused_at = -1, spent = 0;
    for (; T < 1; T += 0.001) {
        c.body_windows += 0.2 * per_min;
        try {
            b.check(T + 0.001, c);
        } catch (const InputError& e) {
            refused_at = T + 0.001;
            spent = ManyBudget::minutes(c);
            CHECK_THAT(e.what(), Catch::Contains("--max-minutes"));
            CHECK_THAT(e.what(), Catch::Contains("scene.toml"));
            break;
        }
    }
    CHECK(refused_at > 0.5);
    CHECK(refused_at <= 0.51 + 1e-9);
    CHECK(spent < 3);
    // No budget: nothing refused.
    ManyBudget none(0, 1.0, "scene.toml");
    CHECK_NOTHROW(none.check(0.9, c));
}

TEST_CASE("many-body reference: a neighbour within the skin that cannot be reached is split off "
          "the collision's cluster",
          "[many]") {
    // a hits b head-on; c rests beside b with a gap of 0.03 R, inside the
    // default skin (0.05 R): b and c are candidates, one component. In a
    // window no body moves more than skin / 2 = 0.025 R and c, at rest
    // without gravity, not at all, so c cannot touch b: split, the cluster
    // is a and b; whole, c is a bystander in it. The episode is the same.
    const double m = 2500 * 4.0 / 3 * M_PI * 1e-9, R = 1e-3;
    const Law law = Hertz{.k = 8.2e5};
    Scene s = detected(SceneBuilder("split")
                           .end_time(4e-3)
                           .sample_dt(1e-3)
                           .body("a", m, R, Vec3(-3e-3, 0, 0), Vec3(0.7, 0, 0))
                           .body("b", m, R, Vec3(0, 0, 0), Vec3(0, 0, 0))
                           .body("c", m, R, Vec3(0, 2.03e-3, 0), Vec3(0, 0, 0))
                           .build());
    s.rules.push_back(body_rule(law));
    reference::ManyReport split, whole;
    reference::ManyOptions o;
    const Result r = reference::solve_many(s, o, &split);
    o.split = false;
    const Result w = reference::solve_many(s, o, &whole);
    CHECK(split.counts.largest_cluster == 2);
    CHECK(whole.counts.largest_cluster == 3);
    REQUIRE(r.episodes.size() == 1);
    REQUIRE(w.episodes.size() == 1);
    CHECK(r.episodes[0].pair == PairKey{0, 1, false});
    CHECK(std::abs(r.episodes[0].onset - 1e-3 / 0.7) < 1e-12 * 1e-3);
    CHECK(std::abs(r.episodes[0].separation - w.episodes[0].separation) < 1e-15);
    CHECK(std::abs(r.episodes[0].restitution / w.episodes[0].restitution - 1) < 1e-12);
    CHECK(std::abs(r.episodes[0].restitution - 1) < 1e-10);
    check_events(r);
}
