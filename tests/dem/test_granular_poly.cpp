// Polydisperse material rules in the many-body engine (docs/friction.md,
// "Polydisperse materials"): a detected `model = "hertz-mindlin"` rule over
// bodies of several radii takes each pair's own R* (PerPairTsuji, the
// pair's scale sqrt(R*) in the contact-set layer). One pair's normal and
// tangential force against LIGGGHTS' expressions in closed form, collisions
// of two pairs of different R* against the declared-pairs engine (which
// expands the rule with each pair's own R*), a small polydisperse pile
// with the same bits on 1 and 2 threads and after a resume, and the
// solvers that refuse such a rule.
#include "common/errors.hpp"
#include "common/scene.hpp"
#include "dem/engine.hpp"
#include "dem/granular.hpp"
#include "dem/granular_run.hpp"

#include <catch2/catch.hpp>
#include <fmt/core.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

using namespace demlab;

namespace {

const std::string glass = R"(
[[material]]
id = "glass"
youngs_modulus = 4.8e10
poisson_ratio = 0.2
density = 2800.0
restitution = 0.9
friction = 0.35
)";

// LIGGGHTS' hertz / tangential history (normal_model_hertz.h) written out
// for one material (E, nu), restitution e, R* and m* at overlap x: the
// normal force at overlap rate vn, and the tangential force of a spring s
// at slip velocity vt (stick: below mu Fn).
struct Expected {
    double fn, ft;
};
Expected liggghts(double E, double nu, double e, double R, double m, double x, double vn, double s,
                  double vt) {
    const double Y = 1 / (2 * (1 - nu * nu) / E);
    const double G = 1 / (2 * 2 * (2 - nu) * (1 + nu) / E);
    const double beta =
        std::log(e) / std::sqrt(std::log(e) * std::log(e) + std::numbers::pi * std::numbers::pi);
    const double sqrtval = std::sqrt(R * x);
    const double Sn = 2 * Y * sqrtval, St = 8 * G * sqrtval;
    const double kn = 4.0 / 3.0 * Y * sqrtval;
    const double gamman = -2 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(Sn * m);
    const double gammat = -2 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(St * m);
    return {kn * x + gamman * vn, -St * s - gammat * vt};
}

std::size_t slot_of(const dem::Bodies& B, int scene_index) {
    for (std::size_t u = 0; u < static_cast<std::size_t>(B.n); ++u)
        if (B.id[u] == scene_index) return u;
    FAIL("no body " << scene_index);
    return 0;
}

} // namespace

TEST_CASE("A polydisperse model pair in the engine: k = 4/3 E* sqrt(R*), kt = 8 G* sqrt(R*)",
          "[granular][materials]") {
    // glass spheres of 10 mm and 4 mm at 1e-5 m overlap, the small one
    // approaching at 0.5 m/s and sliding at 0.2 m/s (stick); a third body of
    // a fill (2 mm) far away. The rule's law is the first pair's; the
    // engine must scale this pair to its own R*.
    const double R1 = 0.01, R2 = 0.004, x = 1e-5, vn = 0.5, vt = 0.2, dt = 1e-6;
    const Scene s = parse_scene(fmt::format(R"(
[scene]
dimension = 3
end_time = 1e-6
sample_interval = 1e-6
{}
[[body]]
id = "A"
material = "glass"
radius = {}
position = [0.0, 0.0, 0.0]

[[body]]
id = "B"
material = "glass"
radius = {}
position = [0.0, 0.0, {:.17g}]
velocity = [{}, 0.0, {}]

[[fill]]
prefix = "f"
count = 1
region = {{ min = [0.1, 0.1, 0.1], max = [0.11, 0.11, 0.11] }}
radius = 0.002
material = "glass"

[[contact]]
rule = "all-body-pairs"
model = "hertz-mindlin"
)",
                                            glass, R1, R2, R1 + R2 - x, vt, -vn),
                                "poly_pair.toml");
    REQUIRE(s.rules.size() == 1);
    REQUIRE(s.rules[0].per_pair_radius);
    const dem::RuleTables rt = dem::rule_tables(s);
    REQUIRE(rt.per_pair);
    dem::ManyOptions o;
    o.dt = dt;
    const dem::SampleSink sink;
    dem::ManyRun<dem::PerPairTsuji, true, true, true> run(s, o, sink, rt, 1);
    run.e.force_floor = -INFINITY;
    const std::size_t b = slot_of(run.B, 1);
    const double m1 = 2800 * 4.0 / 3.0 * std::numbers::pi * R1 * R1 * R1;
    const double m2 = 2800 * 4.0 / 3.0 * std::numbers::pi * R2 * R2 * R2;
    const double m = m1 * m2 / (m1 + m2), R = R1 * R2 / (R1 + R2);
    const double ov = (R1 + R2) - (R1 + R2 - x); // as the engine computes it
    // step 0: the spring opens at zero (the dashpot alone), as LIGGGHTS'
    // setup step; step 1 at the same positions: the spring is vt dt
    for (int step = 0; step < 2; ++step) {
        CAPTURE(step);
        run.e.t = step * dt;
        run.sys.accel(run.B, run.C, run.e);
        run.drain();
        const Expected want = liggghts(4.8e10, 0.2, 0.9, R, m, ov, vn, step * vt * dt, vt);
        REQUIRE(std::abs(want.ft) < 0.35 * want.fn); // stick
        const double fz = run.B.a(b).z() * run.B.m[b], fx = run.B.a(b).x() * run.B.m[b];
        CHECK(fz == Approx(want.fn).epsilon(1e-13));
        CHECK(fx == Approx(want.ft).epsilon(1e-13));
        CHECK(std::abs(run.B.a(b).y()) == 0.0);
        // the rule's own k (the first pair's R*) would be off by far more
        const double k_rule = std::get<Tsuji>(s.rules[0].law).k;
        CHECK(std::abs(k_rule / (4.0 / 3.0 * 4.8e10 / (2 * 0.96) * std::sqrt(R)) - 1) > 0.01);
    }
}

namespace {

// LIGGGHTS' own case (scripts/peers/material_force.py; docs/peers.md,
// "Materials: one contact against LIGGGHTS"): a glass sphere (10 mm) and a
// steel sphere (4 mm) at 1e-5 m overlap, or the glass sphere on a steel
// plane; the moving body approaches at 0.5 m/s and slides at 0.2 m/s. Here
// both spheres are in one group under one detected rule (two materials and
// two radii on one side), with a glass fill body of 2 mm far away.
std::string liggghts_case(bool wall) {
    const double R1 = 0.01, R2 = 0.004, x = 1e-5;
    std::string t = R"(
[scene]
dimension = 3
end_time = 1e-6
sample_interval = 1e-6

[[material]]
id = "glass"
youngs_modulus = 4.8e10
poisson_ratio = 0.2
density = 2800.0
restitution = 0.9
friction = 0.35

[[material]]
id = "steel"
youngs_modulus = 2.0e11
poisson_ratio = 0.3
density = 7800.0
restitution = 0.7
friction = 0.2

[[material_pair]]
materials = ["glass", "steel"]
restitution = 0.6
friction = 0.25

[[fill]]
prefix = "f"
count = 1
region = { min = [0.3, 0.3, 0.3], max = [0.31, 0.31, 0.31] }
radius = 0.002
material = "glass"
)";
    if (wall)
        t += fmt::format(R"(
[[body]]
id = "A"
material = "glass"
radius = {}
position = [0.0, 0.0, 0.0]
velocity = [0.2, 0.0, -0.5]

[[body]]
id = "B"
material = "steel"
radius = {}
position = [0.2, 0.0, 0.0]

[[wall]]
id = "floor"
material = "steel"
point = [0.0, 0.0, {:.17g}]
normal = [0.0, 0.0, 1.0]

[[contact]]
rule = "bodies-with-wall"
wall = "floor"
model = "hertz-mindlin"
)",
                         R1, R2, -(R1 - x));
    else
        t += fmt::format(R"(
[[body]]
id = "A"
material = "glass"
radius = {}
position = [0.0, 0.0, 0.0]

[[body]]
id = "B"
material = "steel"
radius = {}
position = [0.0, 0.0, {:.17g}]
velocity = [0.2, 0.0, -0.5]
)",
                         R1, R2, R1 + R2 - x);
    t += R"(
[[contact]]
rule = "all-body-pairs"
model = "hertz-mindlin"
)";
    return t;
}

} // namespace

TEST_CASE("Two materials and two radii on one side of a rule: the engine's force is LIGGGHTS'",
          "[granular][materials]") {
    // LIGGGHTS-PUBLIC 3.8.0's forces on this contact, recorded by
    // scripts/peers/material_force.py (docs/peers.md): F_n, and F_t at
    // step 0 (spring 0) and step 1 (spring v_t dt), the stick case
    struct Row {
        bool wall;
        double fn, ft0, ft1;
    };
    for (const Row& w : {Row{false, 114.705319585502, -8.57446540940836, -10.9870377690258},
                         Row{true, 252.280036516823, -30.1502624724747, -34.6637720677194}}) {
        CAPTURE(w.wall);
        const Scene s = parse_scene(liggghts_case(w.wall), "liggghts_case.toml");
        const ContactRule& rule = s.rules[0]; // the wall rule comes first in the wall case
        CHECK(rule.per_pair_radius);
        REQUIRE(rule.pairings.size() == (w.wall ? 2u : 3u));
        const dem::RuleTables rt = dem::rule_tables(s);
        dem::ManyOptions o;
        o.dt = 1e-6;
        const dem::SampleSink sink;
        dem::ManyRun<dem::PerPairTsuji, true, true, true> run(s, o, sink, rt, 1);
        run.e.force_floor = -INFINITY;
        const std::size_t b = slot_of(run.B, w.wall ? 0 : 1); // the moving body
        for (int step = 0; step < 2; ++step) {
            CAPTURE(step);
            run.e.t = step * o.dt;
            run.sys.accel(run.B, run.C, run.e);
            run.drain();
            CHECK(run.B.a(b).z() * run.B.m[b] == Approx(w.fn).epsilon(1e-13));
            CHECK(run.B.a(b).x() * run.B.m[b] == Approx(step == 0 ? w.ft0 : w.ft1).epsilon(1e-13));
        }
    }
}

namespace {

// Two oblique collisions of different R* (1 mm on 0.5 mm, 0.8 mm on 1.2
// mm) and a far body. `fill` makes it a many-body scene (the far body from
// a [[fill]]), else the rule expands into declared pairs; `grouped` gives
// each pair its own group and rule (one radius per side: the engine's
// one-law-per-rule path) instead of one rule over all radii.
std::string collisions(bool fill, double mu, bool grouped) {
    std::string t = fmt::format(R"(
[scene]
dimension = 3
end_time = 4e-4
sample_interval = 1e-4

[[material]]
id = "glass"
youngs_modulus = 5e7
poisson_ratio = 0.3
density = 2500.0
restitution = 0.6
friction = {}
)",
                                mu);
    const char* id[] = {"A", "B", "C", "D"};
    const double r[] = {0.001, 0.0005, 0.0008, 0.0012};
    const double x[] = {0.0, 0.0016, 0.0, 0.0021}, y[] = {0.0, 0.0002, 0.01, 0.0103};
    const double v[] = {0.5, -0.5, 0.4, -0.4};
    for (int k = 0; k < 4; ++k)
        t += fmt::format(R"(
[[body]]
id = "{}"
material = "glass"
radius = {}
position = [{}, {}, 0.0]
velocity = [{}, 0.0, 0.0]
{})",
                         id[k], r[k], x[k], y[k], v[k],
                         grouped ? fmt::format("group = \"{}\"\n", id[k]) : std::string());
    if (grouped)
        t += R"(
[[contact]]
rule = "all-body-pairs"
groups = ["A", "B"]
model = "hertz-mindlin"

[[contact]]
rule = "all-body-pairs"
groups = ["C", "D"]
model = "hertz-mindlin"
)";
    else
        t += R"(
[[contact]]
rule = "all-body-pairs"
model = "hertz-mindlin"
)";
    if (fill)
        t += R"(
[[fill]]
prefix = "far"
count = 1
region = { min = [0.1, 0.1, 0.1], max = [0.102, 0.102, 0.102] }
radius = 0.0006
material = "glass"
)";
    else
        t += R"(
[[body]]
id = "far0"
material = "glass"
radius = 0.0006
position = [0.101, 0.101, 0.101]
)";
    return t;
}

dem::ManyResult run_many_kept(const Scene& s, double dt) {
    dem::ManyOptions mo;
    mo.dt = dt;
    mo.keep_trajectory = true;
    mo.keep_episodes = true;
    return dem::run_many(s, mo);
}

} // namespace

TEST_CASE("Polydisperse model collisions in the engine follow the declared pairs' own R*",
          "[granular][materials]") {
    const double dt = 2e-7;
    // frictionless: against the declared-pairs engine, whose rule expands
    // into pairs of their own R*
    const Scene declared = parse_scene(collisions(false, 0.0, false), "declared.toml");
    const Scene many = parse_scene(collisions(true, 0.0, false), "many.toml");
    REQUIRE(many.rules.front().per_pair_radius);
    REQUIRE(declared.contacts.size() == 10);
    dem::Options o;
    o.method = "verlet";
    o.dt = dt;
    const Result r = dem::run(declared, o);
    const dem::ManyResult mr = run_many_kept(many, dt);
    const Trajectory& a = r.trajectory;
    const Trajectory& b = mr.result.trajectory;
    REQUIRE(a.samples() == b.samples());
    double worst = 0, moved = 0;
    for (std::size_t k = 0; k < a.samples(); ++k)
        for (std::size_t i = 0; i < 4; ++i) {
            worst = std::max(worst, (a.pos(k, i) - b.pos(k, i)).norm());
            moved = std::min(moved, a.vel(k, i).x() * a.vel(0, i).x());
        }
    CHECK(moved < 0);     // every sphere rebounded
    CHECK(worst < 1e-15); // rounding only: 1e-3 m positions
    REQUIRE(r.episodes.size() == 2);
    REQUIRE(mr.result.episodes.size() == 2);
    for (std::size_t k = 0; k < 2; ++k) {
        CHECK(std::abs(r.episodes[k].max_overlap - mr.result.episodes[k].max_overlap) <
              1e-3 * r.episodes[k].max_overlap);
        CHECK(std::abs(r.episodes[k].separation - mr.result.episodes[k].separation) < dt);
    }
    // with friction (which the declared engine lacks): one rule over all
    // radii against a rule per pair of groups, each with one R*; the
    // same k and kt bits, so the same trajectories and spins
    const dem::ManyResult one = run_many_kept(parse_scene(collisions(true, 0.3, false), "one"), dt);
    const dem::ManyResult per =
        run_many_kept(parse_scene(collisions(true, 0.3, true), "grouped"), dt);
    const Trajectory& p = one.result.trajectory;
    const Trajectory& q = per.result.trajectory;
    REQUIRE(p.samples() == q.samples());
    REQUIRE(!p.w.empty());
    double spin = 0;
    for (std::size_t k = 0; k < p.samples(); ++k)
        for (std::size_t i = 0; i < 5; ++i) {
            CHECK(p.pos(k, i) == q.pos(k, i));
            CHECK(p.vel(k, i) == q.vel(k, i));
            CHECK(p.w[k * 5 + i] == q.w[k * 5 + i]);
            spin = std::max(spin, p.w[k * 5 + i].norm());
        }
    CHECK(spin > 10); // the oblique impacts spun the spheres (rad/s)
}

namespace {

// A small polydisperse pile: 120 spheres of 0.8-1.2 mm fall onto a floor
// in a box, model rules between them and with the floor.
const std::string poly_pile = R"(
[scene]
dimension = 3
end_time = 0.004
sample_interval = 0.001
gravity = [0.0, 0.0, -9.81]
box = { min = [0.0, 0.0, 0.0], max = [0.012, 0.012, 0.03] }

[[material]]
id = "glass"
youngs_modulus = 5e7
poisson_ratio = 0.3
density = 2500.0
restitution = 0.5
friction = 0.5

[[fill]]
prefix = "g"
count = 120
region = { min = [0.0, 0.0, 0.0], max = [0.012, 0.012, 0.02] }
arrangement = "random"
radius = { min = 0.0008, max = 0.0012 }
velocity = [0.0, 0.0, -0.5]
material = "glass"
seed = 3

[[wall]]
id = "floor"
material = "glass"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]

[[contact]]
rule = "all-body-pairs"
model = "hertz-mindlin"

[[contact]]
rule = "bodies-with-wall"
wall = "floor"
model = "hertz-mindlin"
)";

std::vector<double> final_state(const Scene& s, const dem::ManyOptions& o, long& episodes) {
    std::vector<double> out;
    const dem::ManyResult r = dem::run_many(s, o, [&](const dem::ManySample& m) {
        out.assign(m.x.begin(), m.x.end());
        out.insert(out.end(), m.vz.begin(), m.vz.end());
        out.insert(out.end(), m.wx.begin(), m.wx.end());
    });
    episodes = r.statistics.episodes;
    return out;
}

} // namespace

TEST_CASE("A small polydisperse pile runs, with the same bits on 1 and 2 threads and resumed",
          "[granular][materials]") {
    const Scene s = parse_scene(poly_pile, "poly_pile.toml");
    REQUIRE(s.rules.size() == 2);
    CHECK(s.rules[0].per_pair_radius);
    CHECK(s.rules[1].per_pair_radius);
    dem::ManyOptions o;
    o.dt = 2e-6;
    std::vector<std::pair<long, std::string>> saved;
    o.checkpoint_steps = 500;
    o.checkpoint = [&](long n, const std::string& st) { saved.emplace_back(n, st); };
    long episodes = 0;
    const std::vector<double> one = final_state(s, o, episodes);
    REQUIRE(saved.size() == 3);
    CHECK(episodes > 10); // the spheres met the floor and each other
    o.checkpoint = {};
    o.threads = 2;
    long again = 0;
    CHECK(final_state(s, o, again) == one);
    o.threads = 1;
    o.resume = &saved[1].second;
    o.resume_source = "test checkpoint";
    CHECK(final_state(s, o, again) == one);
}

TEST_CASE("A polydisperse model rule is refused by the schemes and solvers that take one law "
          "per rule",
          "[granular][materials]") {
    // frictionless, so that the table method reaches this refusal rather
    // than the one of friction
    std::string text = poly_pile;
    text.replace(text.find("friction = 0.5"), 14, "friction = 0.0");
    const Scene s = parse_scene(text, "poly_pile.toml");
    REQUIRE_FALSE(s.frictional());
    for (const char* method : {"rk4", "abm4", "table"}) {
        CAPTURE(method);
        dem::ManyOptions o;
        o.method = method;
        o.dt = 2e-6;
        try {
            dem::run_many(s, o);
            FAIL("not refused");
        } catch (const InputError& e) {
            const std::string m = e.what();
            CHECK(m.find("poly_pile.toml") != std::string::npos);
            CHECK(m.find("key 'model'") != std::string::npos);
            CHECK(m.find(std::string("--method ") + method) != std::string::npos);
            CHECK(m.find("several radii") != std::string::npos);
        }
    }
    CHECK(per_pair_refusal(s, "the many-body reference")
              .find("the many-body reference cannot "
                    "run this rule") != std::string::npos);
}
