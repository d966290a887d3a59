// Every scheme on many bodies (dem/granular_generic.hpp): each agrees with
// the declared-pairs engine on the same scene, gives the same bits for any
// thread count, keeps its history through the wraps of a periodic box, and
// reports a Newton failure as a numerical error; the table methods refuse.
#include "common/errors.hpp"
#include "common/fill.hpp"
#include "common/scene_builder.hpp"
#include "dem/engine.hpp"
#include "dem/granular.hpp"

#include <catch2/catch.hpp>
#include <fmt/core.h>

#include <cmath>
#include <string>
#include <vector>

using namespace demlab;

namespace {

const Law law = Tsuji{.k = 2.5e6, .a = 0.07};

std::vector<Body> gas_bodies(long long n, double side, double spread, std::uint64_t seed) {
    FillSpec f;
    f.prefix = "p";
    f.count = n;
    f.region_min = Vec3::Constant(1.5e-3);
    f.region_max = Vec3::Constant(side - 1.5e-3);
    f.arrangement = Arrangement::random;
    f.radius_min = 0.8e-3;
    f.radius_max = 1.2e-3;
    f.density = 2500;
    f.velocity_spread = spread;
    f.seed = seed;
    return fill_bodies(f);
}

ContactRule rule(ContactRule::Kind kind, int wall = -1) {
    ContactRule r;
    r.kind = kind;
    r.law = law;
    r.wall = wall;
    r.where = "test rule";
    return r;
}

// A closed box of spheres under gravity with six walls, as a detected scene
// and as the same scene with every pair declared.
std::pair<Scene, Scene> closed_box(int n) {
    const double side = 0.012;
    const std::vector<Body> bodies = gas_bodies(n, side, 0.5, 3);
    SceneBuilder b("box");
    b.end_time(2e-3).sample_dt(5e-4).gravity(Vec3(0, 0, -9.81));
    for (const Body& x : bodies)
        b.body(x.id, x.mass, x.radius, x.x, x.v);
    for (int a = 0; a < 3; ++a)
        for (int side_ = 0; side_ < 2; ++side_) {
            Vec3 nrm = Vec3::Zero();
            nrm[a] = side_ ? -1 : 1;
            b.wall(fmt::format("w{}{}", a, side_), side_ ? Vec3::Constant(side) : Vec3::Zero(),
                   nrm);
        }
    for (std::size_t i = 0; i < bodies.size(); ++i) {
        for (std::size_t j = i + 1; j < bodies.size(); ++j)
            b.contact(bodies[i].id, bodies[j].id, law);
        for (int a = 0; a < 3; ++a)
            for (int side_ = 0; side_ < 2; ++side_)
                b.contact(bodies[i].id, fmt::format("w{}{}", a, side_), law);
    }
    const Scene declared = b.build();
    Scene many = declared;
    many.contacts.clear();
    many.detected = true;
    many.box = Box{Vec3::Zero(), Vec3::Constant(side), {false, false, false}};
    many.rules.push_back(rule(ContactRule::Kind::body_pairs));
    for (int w = 0; w < 6; ++w)
        many.rules.push_back(rule(ContactRule::Kind::bodies_with_wall, w));
    return {declared, many};
}

Scene periodic_gas(int n, double side, double end_time) {
    Scene s;
    s.name = "gas";
    s.source = "gas (built in code)";
    s.end_time = end_time;
    s.sample_dt = end_time / 2;
    s.bodies = gas_bodies(n, side, 1.0, 9);
    s.box = Box{Vec3::Zero(), Vec3::Constant(side), {true, true, true}};
    s.detected = true;
    s.rules.push_back(rule(ContactRule::Kind::body_pairs));
    return s;
}

// The last sample's state in scene order (and the engine's memory order).
std::vector<double> last_state(const Scene& s, const dem::ManyOptions& o,
                               dem::ManyResult* out = nullptr,
                               std::vector<std::int32_t>* memory = nullptr) {
    std::vector<double> st;
    const auto sink = [&](const dem::ManySample& m) {
        if (memory) memory->assign(m.id.begin(), m.id.end());
        st.assign(6 * m.id.size(), 0.0);
        for (std::size_t k = 0; k < m.id.size(); ++k) {
            const auto i = static_cast<std::size_t>(m.id[k]);
            const double v[6] = {m.x[k], m.y[k], m.z[k], m.vx[k], m.vy[k], m.vz[k]};
            for (int c = 0; c < 6; ++c)
                st[6 * i + static_cast<std::size_t>(c)] = v[c];
        }
    };
    dem::ManyResult r = dem::run_many(s, o, sink);
    if (out) *out = std::move(r);
    return st;
}

// Largest position difference of two states (last_state) in a periodic
// box of side `side`: the same point across a face is no difference.
double worst_position(const std::vector<double>& a, const std::vector<double>& b, double side) {
    double worst = 0;
    for (std::size_t k = 0; k < a.size(); k += 6)
        for (std::size_t c = 0; c < 3; ++c) {
            const double d = std::abs(a[k + c] - b[k + c]);
            worst = std::max(worst, std::min(d, side - d));
        }
    return worst;
}

const char* const generic[] = {"fe",  "rk2", "rk4", "ab2",  "ab4", "abm4",
                               "bd1", "bd2", "bd4", "gear", "se",  "verlet"};

} // namespace

TEST_CASE("every scheme on many bodies agrees with the declared-pairs engine", "[granular]") {
    const auto [declared, many] = closed_box(16);
    const double dt = 1e-6;
    for (const char* m : generic) {
        INFO(m);
        dem::Options o;
        o.method = m;
        o.dt = dt;
        const Result r = dem::run(declared, o);
        dem::ManyOptions mo;
        mo.method = m;
        mo.dt = dt;
        mo.keep_trajectory = true;
        const dem::ManyResult mr = dem::run_many(many, mo);
        const Trajectory& a = r.trajectory;
        const Trajectory& b = mr.result.trajectory;
        REQUIRE(a.samples() == b.samples());
        double worst = 0, moved = 0;
        for (std::size_t s = 0; s < a.samples(); ++s)
            for (std::size_t i = 0; i < declared.bodies.size(); ++i) {
                worst = std::max(worst, (a.pos(s, i) - b.pos(s, i)).norm());
                moved = std::max(moved, (a.pos(s, i) - a.pos(0, i)).norm());
            }
        CHECK(moved > 5e-4);  // the bodies went somewhere: collisions, walls
        CHECK(worst < 1e-12); // rounding (the sums' order differs), on 1e-2 m
        // the same evaluations (the splitting loop's last one, for the next
        // step's opening kick, is counted by the many-body engine only for se)
        if (std::string(m) != "se") CHECK(mr.result.cost.rhs_evals == r.cost.rhs_evals);
    }
}

TEST_CASE("every scheme on many bodies gives the same bits on 1 and 2 threads", "[granular]") {
    const Scene s = periodic_gas(300, 0.024, 2e-3);
    for (const char* m : {"rk4", "abm4", "bd2", "gear"}) {
        INFO(m);
        dem::ManyOptions o;
        o.method = m;
        o.dt = 2e-6;
        dem::ManyResult r1, r2;
        const std::vector<double> a = last_state(s, o, &r1);
        o.threads = 2;
        const std::vector<double> b = last_state(s, o, &r2);
        CHECK(r1.statistics.episodes > 10);
        CHECK(a == b);
        CHECK(r1.statistics.episodes == r2.statistics.episodes);
    }
}

TEST_CASE("a periodic wrap moves the schemes' position history with the body", "[granular]") {
    // Bodies cross the faces many times; two skins rebuild (and wrap) at
    // different steps. A history left behind at a wrap would be a jump of a
    // box length in the scheme's differences.
    const Scene s = periodic_gas(40, 0.016, 0.02);
    for (const char* m : {"bd2", "bd4", "gear", "ab4"}) {
        INFO(m);
        dem::ManyOptions o;
        o.method = m;
        o.dt = 4e-6;
        o.skin = 1e-4;
        dem::ManyResult r1;
        const std::vector<double> a = last_state(s, o, &r1);
        o.skin = 3e-4;
        const std::vector<double> b = last_state(s, o, nullptr);
        CHECK(r1.rebuilds > 50);
        CHECK(worst_position(a, b, 0.016) < 1e-9);
    }
}

TEST_CASE("a Newton failure on many bodies is a numerical error naming the step", "[granular]") {
    const Scene s = periodic_gas(300, 0.024, 2e-4);
    dem::ManyOptions o;
    o.method = "bd2";
    o.dt = 2e-6;
    o.newton_max_iter = 1;
    o.newton_tol = 1e-15;
    CHECK_THROWS_AS(dem::run_many(s, o), NumericalError);
    CHECK_THROWS_WITH(dem::run_many(s, o), Catch::Contains("Newton's method did not converge") &&
                                               Catch::Contains("bodies in contact"));
}

TEST_CASE("the table methods on many bodies refuse to start without their tables", "[granular]") {
    // (their runs: tests/dem/test_granular_table.cpp)
    const Scene s = periodic_gas(20, 0.02, 1e-3);
    dem::ManyOptions o;
    o.dt = 1e-6;
    for (const char* m : {"table", "table-curve", "table-strang", "table-curve-strang"}) {
        o.method = m;
        CHECK_THROWS_AS(dem::run_many(s, o), InputError);
        CHECK_THROWS_WITH(dem::run_many(s, o), Catch::Contains("no tables were given"));
    }
    o.method = "nonsense";
    CHECK_THROWS_WITH(dem::run_many(s, o), Catch::Contains("not a scheme"));
}

TEST_CASE("a many-body run resumed from a checkpoint continues bit for bit", "[granular]") {
    const Scene s = periodic_gas(200, 0.02, 2e-3);
    for (const char* m : {"verlet", "se", "rk4", "abm4", "bd2", "gear"}) {
        INFO(m);
        dem::ManyOptions o;
        o.method = m;
        o.dt = 2e-6;
        o.keep_episodes = true;
        std::vector<std::pair<long, std::string>> saved;
        o.checkpoint_steps = 150;
        o.checkpoint = [&](long n, const std::string& st) { saved.emplace_back(n, st); };
        dem::ManyResult whole;
        const std::vector<double> a = last_state(s, o, &whole);
        REQUIRE(saved.size() == 6); // steps 150, 300, ..., 900 of 1000
        CHECK(saved[2].first == 450);
        dem::ManyOptions r = o;
        r.checkpoint = {};
        r.resume = &saved[2].second;
        r.resume_source = "test checkpoint";
        r.threads = 2;
        dem::ManyResult rest;
        const std::vector<double> b = last_state(s, r, &rest);
        CHECK(a == b);
        CHECK(rest.statistics.episodes == whole.statistics.episodes);
        CHECK(rest.statistics.max_overlap.median == whole.statistics.max_overlap.median);
        CHECK(rest.result.episodes.size() == whole.result.episodes.size());
        CHECK(rest.result.cost.rhs_evals == whole.result.cost.rhs_evals);
        CHECK(rest.rebuilds == whole.rebuilds);
        // a state cut short, or of another method, is refused by name
        std::string cut = saved[2].second.substr(0, saved[2].second.size() / 2);
        r.resume = &cut;
        CHECK_THROWS_WITH(dem::run_many(s, r), Catch::Contains("test checkpoint"));
        r.resume = &saved[2].second;
        r.method = std::string(m) == "verlet" ? "se" : "verlet";
        CHECK_THROWS_AS(dem::run_many(s, r), InputError);
    }
}

TEST_CASE("sorting the bodies in memory again changes nothing but rounding", "[granular]") {
    // A gas mixes; sorted every 20 steps against never. The per-body state
    // of the loop and the schemes' history must follow every permutation.
    const Scene s = periodic_gas(150, 0.018, 0.01);
    for (const char* m : {"verlet", "abm4", "bd2", "gear"}) {
        INFO(m);
        dem::ManyOptions o;
        o.method = m;
        o.dt = 4e-6;
        o.reorder_every = 0;
        dem::ManyResult r0, r1;
        std::vector<std::int32_t> order0, order1;
        const std::vector<double> a = last_state(s, o, &r0, &order0);
        o.reorder_every = 20;
        const std::vector<double> b = last_state(s, o, &r1, &order1);
        CHECK(r0.sorts == 0);
        CHECK(r1.sorts > 20);
        CHECK(order1 != order0); // the bodies did move in memory
        CHECK(r0.statistics.episodes > 20);
        CHECK(r1.statistics.episodes == r0.statistics.episodes);
        // a dilute gas: often the same bits (one contact per body)
        CHECK(worst_position(a, b, 0.018) < 1e-9);
    }
}
