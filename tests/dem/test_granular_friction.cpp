// Friction and rotation in the many-body engine (dem/granular_friction.hpp):
// a sphere sliding on a floor against the rigid-body relations in closed
// form, the same bits on any thread count, springs carried through memory
// sorts and checkpoints, and the schemes it refuses.
#include "common/errors.hpp"
#include "common/fill.hpp"
#include "dem/granular.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

using namespace demlab;

namespace {

constexpr double R = 1e-3, rho = 2500, g = 9.81, k_hertz = 8e6;
const double mass = rho * 4.0 / 3.0 * M_PI * R * R * R;

ContactRule wall_rule(int wall, const Friction& fr, double a = 0.3) {
    ContactRule r;
    r.kind = ContactRule::Kind::bodies_with_wall;
    r.law = Tsuji{.k = k_hertz, .a = a};
    r.friction = fr;
    r.wall = wall;
    r.where = "test rule";
    return r;
}

Friction mindlin(double mu, double damping = 0.5) {
    Friction f;
    f.mu = mu;
    f.model = Tangential::mindlin;
    f.kt = 1.5 * k_hertz * 2 * (1 - 0.3) / (2 - 0.3); // kt_ratio of nu = 0.3
    f.damping = damping;
    return f;
}

// One sphere resting at its equilibrium overlap on the floor y = 0,
// launched along x at v0 without spin (2-D or 3-D).
Scene sliding(double v0, const Friction& fr, double end_time, int dimension = 3) {
    Scene s;
    s.name = "sliding";
    s.source = "sliding (built in code)";
    s.dimension = dimension;
    s.end_time = end_time;
    s.sample_dt = end_time / 40;
    s.gravity = Vec3(0, -g, 0);
    const double overlap = std::pow(mass * g / k_hertz, 2.0 / 3.0);
    Body b;
    b.id = "ball";
    b.mass = mass;
    b.radius = R;
    b.x = Vec3(0.01, R - overlap, 0);
    b.v = Vec3(v0, 0, 0);
    s.bodies.push_back(b);
    Wall w;
    w.id = "floor";
    w.point = Vec3::Zero();
    w.normal = Vec3::UnitY();
    s.walls.push_back(w);
    s.box = Box{Vec3(0, -R, -0.01), Vec3(1.0, 0.01, 0.01), {false, false, false}};
    s.detected = true;
    s.rules.push_back(wall_rule(0, fr));
    return s;
}

struct Sample {
    double t, vx, vy, wz;
};

std::vector<Sample> run(const Scene& s, double dt, const char* method = "verlet") {
    dem::ManyOptions o;
    o.method = method;
    o.dt = dt;
    std::vector<Sample> out;
    dem::run_many(s, o, [&](const dem::ManySample& m) {
        REQUIRE(m.wz.size() == 1);
        out.push_back({m.t, m.vx[0], m.vy[0], m.wz[0]});
    });
    return out;
}

} // namespace

TEST_CASE("A sliding sphere decelerates at mu g, spins up at 5 mu g / 2R and rolls at 5/7 v0",
          "[granular][friction]") {
    const double v0 = 0.2, mu = 0.3;
    const double t_roll = 2 * v0 / (7 * mu * g); // the end of sliding, rigid-body limit
    for (int dimension : {3, 2}) {
        CAPTURE(dimension);
        const Scene s = sliding(v0, mindlin(mu), 3 * t_roll, dimension);
        const std::vector<Sample> r = run(s, 2e-7);
        // gross sliding from the first step: the friction is mu m g (the
        // normal force is m g) and never more (the Coulomb cone holds the
        // dashpot too: docs/friction.md)
        int sliding_checked = 0;
        for (const Sample& x : r) {
            if (x.t == 0 || x.t > 0.9 * t_roll) continue;
            CHECK(x.vx == Approx(v0 - mu * g * x.t).epsilon(1e-6));
            CHECK(-x.wz == Approx(2.5 * mu * g * x.t / R).epsilon(1e-6));
            ++sliding_checked;
        }
        CHECK(sliding_checked > 5);
        // rolling: the angular momentum about the contact point is kept, so
        // v = 5/7 v0 whatever the spring did, and the contact point is at rest
        const Sample& end = r.back();
        CHECK(end.vx == Approx(5.0 / 7.0 * v0).epsilon(1e-3));
        CHECK(std::abs(end.vx + end.wz * R) < 1e-3 * v0);
    }
}

TEST_CASE("Without friction the sphere slides on without spinning", "[granular][friction]") {
    Friction none;
    Scene s = sliding(0.2, mindlin(0.3), 0.01);
    s.rules[0].friction = none; // frictionless: no rotation state at all
    dem::ManyOptions o;
    o.dt = 2e-7;
    double vx = 0;
    dem::run_many(s, o, [&](const dem::ManySample& m) {
        CHECK(m.wz.empty());
        vx = m.vx[0];
    });
    CHECK(vx == 0.2);
}

Scene frictional_bed() {
    FillSpec f;
    f.prefix = "p";
    f.count = 150;
    f.region_min = Vec3(1.2e-3, 1.2e-3, 1.2e-3);
    f.region_max = Vec3(0.0128, 0.02, 0.0128);
    f.arrangement = Arrangement::random;
    f.radius_min = 0.8e-3;
    f.radius_max = 1.1e-3;
    f.density = rho;
    f.velocity_spread = 0.3;
    f.seed = 5;
    Scene s;
    s.name = "bed";
    s.source = "bed (built in code)";
    s.end_time = 4e-3;
    s.sample_dt = 2e-3;
    s.gravity = Vec3(0, -g, 0);
    s.bodies = fill_bodies(f);
    s.box = Box{Vec3::Zero(), Vec3(0.014, 0.03, 0.014), {true, false, true}};
    s.detected = true;
    Wall floor;
    floor.id = "floor";
    s.walls.push_back(floor);
    ContactRule pairs = wall_rule(-1, mindlin(0.5));
    pairs.kind = ContactRule::Kind::body_pairs;
    s.rules.push_back(pairs);
    s.rules.push_back(wall_rule(0, mindlin(0.5)));
    return s;
}

// The last sample in scene order: x, y, vx, wx, wy, wz per body.
std::vector<double> bed_state(const Scene& s, const dem::ManyOptions& o) {
    std::vector<double> st;
    double rotational = 0;
    dem::run_many(s, o, [&](const dem::ManySample& m) {
        st.assign(m.wx.size() * 6, 0.0);
        for (std::size_t k = 0; k < m.wx.size(); ++k) {
            const auto i = 6 * static_cast<std::size_t>(m.id[k]);
            st[i] = m.x[k], st[i + 1] = m.y[k], st[i + 2] = m.vx[k];
            st[i + 3] = m.wx[k], st[i + 4] = m.wy[k], st[i + 5] = m.wz[k];
        }
        rotational = m.energy.rotational;
    });
    CHECK(rotational > 0);
    return st;
}

TEST_CASE("A frictional bed gives the same bits on 1 and 2 threads and after a resume",
          "[granular][friction]") {
    const Scene s = frictional_bed();
    dem::ManyOptions o;
    o.dt = 2e-6;
    std::vector<std::pair<long, std::string>> saved;
    o.checkpoint_steps = 500;
    o.checkpoint = [&](long n, const std::string& st) { saved.emplace_back(n, st); };
    const std::vector<double> one = bed_state(s, o);
    REQUIRE(saved.size() == 3);
    o.checkpoint = {};
    o.threads = 2;
    CHECK(bed_state(s, o) == one);
    o.resume = &saved[1].second;
    o.resume_source = "test checkpoint";
    CHECK(bed_state(s, o) == one);
}

TEST_CASE("Memory sorts turn the springs of the pairs they turn round", "[granular][friction]") {
    // sorted every 50 steps against never: the same motion to rounding (a
    // spring left unturned flips its tangential force, far beyond rounding)
    const Scene s = frictional_bed();
    dem::ManyOptions o;
    o.dt = 2e-6;
    const std::vector<double> a = bed_state(s, o);
    o.reorder_every = 50;
    const std::vector<double> b = bed_state(s, o);
    REQUIRE(a.size() == b.size());
    double worst = 0;
    for (std::size_t k = 0; k < a.size(); k += 6)
        worst = std::max(worst, std::abs(a[k + 1] - b[k + 1])); // y: not periodic
    CHECK(worst < 1e-9);
}

TEST_CASE("Rolling resistance decelerates a rolling sphere at 5/7 rolling_mu g and stops it",
          "[granular][friction]") {
    // rolling without slip: (m + I/R^2) dv/dt = -M/R with M = rolling_mu R m g
    const double v0 = 0.05, rolling_mu = 0.05;
    const double decel = 5.0 / 7.0 * rolling_mu * g, t_stop = v0 / decel;
    Friction f = mindlin(0.5);
    f.rolling_mu = rolling_mu;
    Scene s = sliding(v0, f, 1.5 * t_stop);
    s.bodies[0].w = Vec3(0, 0, -v0 / R); // rolling from the start
    s.sample_dt = t_stop / 20;
    const std::vector<Sample> r = run(s, 1e-6);
    int rolling_checked = 0;
    for (const Sample& x : r) {
        if (x.t > 0 && x.t < 0.9 * t_stop) {
            CHECK(x.vx == Approx(v0 - decel * x.t).margin(2e-3 * v0));
            CHECK(std::abs(x.vx + x.wz * R) < 2e-3 * v0); // still rolling
            ++rolling_checked;
        }
        if (x.t > 1.1 * t_stop) { // at rest, no chatter of the constant torque
            CHECK(std::abs(x.vx) < 1e-3 * v0);
            CHECK(std::abs(x.wz * R) < 1e-3 * v0);
        }
    }
    CHECK(rolling_checked > 10);
}

TEST_CASE("A frictional many-body scene refuses what the generic schemes cannot serve",
          "[granular][friction]") {
    dem::ManyOptions o;
    o.dt = 1e-6;
    const Scene s = sliding(0.2, mindlin(0.3), 1e-3);
    for (const char* m : {"bd1", "bd2", "bd4"}) { // no Jacobian of the tangential half
        o.method = m;
        REQUIRE_THROWS_AS(dem::run_many(s, o), InputError);
        REQUIRE_THROWS_WITH(dem::run_many(s, o), Catch::Contains(std::string("--method ") + m) &&
                                                     Catch::Contains("Jacobian"));
    }
    Friction rolling = mindlin(0.3);
    rolling.rolling_mu = 0.1;
    const Scene r = sliding(0.2, rolling, 1e-3);
    for (const char* m : {"rk4", "abm4", "gear"}) { // rolling resistance: the splitting's cap
        o.method = m;
        REQUIRE_THROWS_WITH(dem::run_many(r, o), Catch::Contains(std::string("--method ") + m) &&
                                                     Catch::Contains("rolling_mu"));
    }
    o.method = "rk4"; // a generic scheme's springs live in its history: no checkpoint yet
    o.checkpoint_steps = 100;
    o.checkpoint = [](long, const std::string&) {};
    REQUIRE_THROWS_WITH(dem::run_many(s, o),
                        Catch::Contains("--method rk4") && Catch::Contains("checkpoint"));
}

TEST_CASE("The generic schemes slide and roll a sphere on a floor as the rigid body does",
          "[granular][friction]") {
    // as the splitting test above: v = v0 - mu g t while sliding, then
    // rolling at 5/7 v0 with the contact point at rest
    const double v0 = 0.2, mu = 0.3;
    const double t_roll = 2 * v0 / (7 * mu * g);
    const Scene s = sliding(v0, mindlin(mu), 2.5 * t_roll);
    for (const char* m : {"rk4", "abm4", "gear", "rk2"}) {
        CAPTURE(m);
        const std::vector<Sample> out = run(s, 2e-6, m);
        int sliding_checked = 0, rolling_checked = 0;
        for (const Sample& x : out) {
            if (x.t > 0.05 * t_roll && x.t < 0.9 * t_roll) {
                CHECK(x.vx == Approx(v0 - mu * g * x.t).margin(2e-3 * v0));
                CHECK(x.wz * R == Approx(-2.5 * mu * g * x.t).margin(2e-3 * v0));
                ++sliding_checked;
            }
            if (x.t > 1.2 * t_roll) {
                CHECK(x.vx == Approx(5.0 / 7.0 * v0).margin(2e-3 * v0));
                CHECK(std::abs(x.vx + x.wz * R) < 2e-3 * v0);
                ++rolling_checked;
            }
        }
        CHECK(sliding_checked > 5);
        CHECK(rolling_checked > 5);
    }
}
