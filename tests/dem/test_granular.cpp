// The many-body engine (dem/granular.hpp): it agrees with the declared-pairs
// engine on the same scene, gives the same bits for any thread count,
// conserves energy without damping, interacts across periodic faces, keeps
// episode state across list rebuilds, and refuses what it cannot do.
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

ContactRule body_rule(const Law& law) {
    ContactRule r;
    r.kind = ContactRule::Kind::body_pairs;
    r.law = law;
    r.where = "test rule";
    return r;
}

// A gas of n spheres at random in a box, periodic on the axes asked.
Scene gas(long long n, double side, std::array<bool, 3> periodic, const Law& law, double end_time,
          double spread = 1.0) {
    FillSpec f;
    f.prefix = "p";
    f.count = n;
    f.region_min = Vec3::Zero();
    f.region_max = Vec3::Constant(side);
    f.arrangement = Arrangement::random;
    f.radius_min = 0.8e-3;
    f.radius_max = 1.2e-3;
    f.density = 2500;
    f.velocity_spread = spread;
    f.seed = 7;
    Scene s;
    s.name = "gas";
    s.source = "gas (built in code)";
    s.end_time = end_time;
    s.sample_dt = end_time / 4;
    s.bodies = fill_bodies(f);
    s.box = Box{Vec3::Zero(), Vec3::Constant(side), periodic};
    s.detected = true;
    s.rules.push_back(body_rule(law));
    return s;
}

struct Final {
    std::vector<double> x, y, z, vx, vy, vz;
    std::vector<int> id;
};

Final final_state(const Scene& s, dem::ManyOptions opt, dem::ManyResult* out = nullptr) {
    Final f;
    const auto sink = [&](const dem::ManySample& m) {
        f.x.assign(m.x.begin(), m.x.end());
        f.y.assign(m.y.begin(), m.y.end());
        f.z.assign(m.z.begin(), m.z.end());
        f.vx.assign(m.vx.begin(), m.vx.end());
        f.vy.assign(m.vy.begin(), m.vy.end());
        f.vz.assign(m.vz.begin(), m.vz.end());
        f.id.assign(m.id.begin(), m.id.end());
    };
    dem::ManyResult r = dem::run_many(s, opt, sink);
    if (out) *out = std::move(r);
    return f;
}

const Law hertz_damped = Tsuji{.k = 2.5e6, .a = 0.07};

} // namespace

TEST_CASE("many-body run agrees with the declared-pairs engine on the same head-on pair",
          "[granular]") {
    // Two spheres approach, collide and separate; the same scene as declared
    // pairs (dem::run) and as a detected rule (dem::run_many).
    const Law law = Tsuji{.k = 2.5e6, .a = 0.1};
    const double m = 2500 * 4.0 / 3 * M_PI * 1e-9;
    Scene declared = SceneBuilder("pair")
                         .end_time(2e-3)
                         .sample_dt(5e-4)
                         .body("a", m, 1e-3, Vec3(0, 0, 0), Vec3(0.5, 0, 0))
                         .body("b", m, 1e-3, Vec3(2.2e-3, 0.3e-3, 0), Vec3(-0.5, 0, 0))
                         .contact("a", "b", law)
                         .build();
    Scene many = declared;
    many.contacts.clear();
    many.detected = true;
    many.rules.push_back(body_rule(law));
    const double dt = 1e-6;
    dem::Options o;
    o.method = "verlet";
    o.dt = dt;
    const Result r = dem::run(declared, o);
    dem::ManyOptions mo;
    mo.dt = dt;
    mo.keep_trajectory = true;
    mo.keep_episodes = true;
    const dem::ManyResult mr = dem::run_many(many, mo);
    const Trajectory& a = r.trajectory;
    const Trajectory& b = mr.result.trajectory;
    REQUIRE(a.samples() == b.samples());
    double worst = 0;
    for (std::size_t s = 0; s < a.samples(); ++s)
        for (std::size_t i = 0; i < 2; ++i) {
            worst = std::max(worst, (a.pos(s, i) - b.pos(s, i)).norm());
            CHECK(a.t[s] == b.t[s]);
        }
    CHECK(worst < 1e-15); // rounding only: 1e-3 m positions
    REQUIRE(r.episodes.size() == 1);
    REQUIRE(mr.result.episodes.size() == 1);
    const Episode& e1 = r.episodes[0];
    const Episode& e2 = mr.result.episodes[0];
    // the step-resolution tracker against the declared engine's (parabola
    // roots, vertex): within a step and a step's change of the speeds
    CHECK(std::abs(e1.onset - e2.onset) < dt);
    CHECK(std::abs(e1.separation - e2.separation) < dt);
    CHECK(std::abs(e1.max_overlap - e2.max_overlap) < 1e-3 * e1.max_overlap);
    CHECK(std::abs(e1.restitution - e2.restitution) < 1e-2 * e1.restitution);
    CHECK(mr.statistics.episodes == 1);
}

TEST_CASE("many-body results are the same bit for bit on 1, 2 and 3 threads", "[granular]") {
    for (bool periodic : {false, true}) {
        Scene s = gas(400, 0.03, {periodic, periodic, periodic}, hertz_damped, 4e-3);
        if (!periodic) { // closed box: walls on all six faces
            for (int a = 0; a < 3; ++a)
                for (int side = 0; side < 2; ++side) {
                    Wall w;
                    w.id = fmt::format("w{}{}", a, side);
                    w.point = side ? Vec3::Constant(0.03) : Vec3::Zero();
                    w.normal = Vec3::Zero();
                    w.normal[a] = side ? -1 : 1;
                    s.walls.push_back(w);
                    ContactRule r = body_rule(hertz_damped);
                    r.kind = ContactRule::Kind::bodies_with_wall;
                    r.wall = static_cast<int>(s.walls.size()) - 1;
                    s.rules.push_back(r);
                }
            s.gravity = Vec3(0, 0, -9.81);
        }
        dem::ManyOptions o;
        o.dt = 2e-6;
        o.keep_episodes = true;
        dem::ManyResult r1;
        const Final f1 = final_state(s, o, &r1);
        CHECK(r1.rebuilds > 3);
        CHECK(r1.statistics.episodes > 50);
        const auto& e1 = r1.result.episodes;
        for (int t : {2, 3}) {
            o.threads = t;
            dem::ManyResult rt;
            const Final ft = final_state(s, o, &rt);
            CHECK(ft.x == f1.x);
            CHECK(ft.y == f1.y);
            CHECK(ft.z == f1.z);
            CHECK(ft.vx == f1.vx);
            CHECK(ft.vy == f1.vy);
            CHECK(ft.vz == f1.vz);
            CHECK(rt.statistics.episodes == r1.statistics.episodes);
            CHECK(rt.statistics.restitution.median == r1.statistics.restitution.median);
            // the episodes in the same order with the same bits: the threads'
            // logs (cross pairs and own pairs) are joined in pair order
            const auto& et = rt.result.episodes;
            REQUIRE(et.size() == e1.size());
            std::size_t same = 0;
            for (std::size_t k = 0; k < e1.size(); ++k)
                same += et[k].pair == e1[k].pair && et[k].onset == e1[k].onset &&
                        et[k].separation == e1[k].separation &&
                        et[k].max_overlap == e1[k].max_overlap &&
                        et[k].restitution == e1[k].restitution;
            CHECK(same == e1.size());
        }
    }
}

TEST_CASE("an undamped periodic gas keeps its energy; a damped one cools", "[granular]") {
    std::vector<dem::Energies> seen;
    const auto sink = [&](const dem::ManySample& m) { seen.push_back(m.energy); };
    dem::ManyOptions o;
    o.dt = 1e-6;
    Scene elastic = gas(300, 0.025, {true, true, true}, Hertz{.k = 2.5e6}, 5e-3);
    const dem::ManyResult r = dem::run_many(elastic, o, sink);
    REQUIRE(seen.size() == 5);
    CHECK(r.statistics.episodes > 30);
    const double e0 = seen.front().kinetic + seen.front().elastic;
    for (const auto& e : seen)
        CHECK(std::abs(e.dissipated) < 1e-5 * e0);
    seen.clear();
    Scene damped = gas(300, 0.025, {true, true, true}, hertz_damped, 5e-3);
    dem::run_many(damped, o, sink);
    CHECK(seen.back().kinetic < 0.97 * seen.front().kinetic);
    CHECK(seen.back().dissipated > 0);
}

TEST_CASE("the many-body engine holds less memory a body than LIGGGHTS (389 bytes)", "[granular]") {
    // a gas with list rebuilds and episodes opening and ending throughout:
    // buffers freed after a build must stay freed, the episode pool compact
    dem::ManyOptions o;
    o.dt = 1e-6;
    Scene s = gas(1000, 0.03, {true, true, true}, hertz_damped, 2e-3);
    const dem::ManyResult r = dem::run_many(s, o);
    REQUIRE(r.rebuilds > 5);
    REQUIRE(r.statistics.episodes > 100);
    const double per_body = static_cast<double>(r.bytes) / 1000.0;
    CHECK(per_body >= 152); // the bodies' arrays alone
    CHECK(per_body <= 389);
}

TEST_CASE("pairs interact across a periodic face", "[granular]") {
    // two spheres either side of the x faces, approaching through them
    const double m = 1e-5;
    Scene s = SceneBuilder("wrap")
                  .end_time(3e-3)
                  .sample_dt(1e-3)
                  .body("a", m, 1e-3, Vec3(1.5e-3, 5e-3, 5e-3), Vec3(-1, 0, 0))
                  .body("b", m, 1e-3, Vec3(8.5e-3, 5e-3, 5e-3), Vec3(1, 0, 0))
                  .build();
    s.detected = true;
    s.box = Box{Vec3::Zero(), Vec3::Constant(1e-2), {true, true, true}};
    s.rules.push_back(body_rule(Hertz{.k = 1e6}));
    dem::ManyOptions o;
    o.dt = 1e-7;
    o.keep_episodes = true;
    const dem::ManyResult r = dem::run_many(s, o);
    REQUIRE(r.result.episodes.size() == 1);
    // they meet at x = 0 (= 1e-2) after 0.5 mm each at 1 m/s: t = 0.5 ms
    CHECK(r.result.episodes[0].onset == Approx(0.5e-3).epsilon(1e-3));
    CHECK(r.result.episodes[0].restitution == Approx(1).epsilon(1e-3));
}

TEST_CASE("a body leaving a closed box is a numerical failure naming it", "[granular]") {
    Scene s = gas(50, 0.02, {true, true, false}, hertz_damped, 0.05, 0.0);
    s.gravity = Vec3(0, 0, -9.81); // no floor: the gas falls out through z min
    dem::ManyOptions o;
    o.dt = 1e-5;
    try {
        dem::run_many(s, o);
        FAIL("no error");
    } catch (const NumericalError& e) {
        CHECK(e.kind() == NumericalKind::left_domain);
        const std::string w = e.what();
        CHECK(w.find("left the box through its z min face") != std::string::npos);
        CHECK(w.find("body p") != std::string::npos);
        CHECK(w.find("at t = ") != std::string::npos);
    }
}

TEST_CASE("the many-body engine refuses what it cannot serve", "[granular]") {
    Scene s = gas(20, 0.02, {true, true, true}, hertz_damped, 1e-3);
    dem::ManyOptions o;
    o.dt = 1e-6;
    o.threads = 0;
    CHECK_THROWS_WITH(dem::run_many(s, o), Catch::Contains("--threads"));
    o.threads = 1;
    Scene mixed = s;
    mixed.rules.push_back(body_rule(Linear{.k = 1, .c = 0}));
    CHECK_THROWS_WITH(dem::run_many(mixed, o), Catch::Contains("one law type"));
}

// T(t) / T_Haff(t) at t = k tau / 8, k = 0..8, of a periodic gas of 1000
// monodisperse spheres (tsuji, e = 0.9, Young's modulus Y), volume fraction
// 0.1, no gravity. Kinetic theory of inelastic hard spheres (homogeneous
// cooling, Maxwellian velocities, Enskog collision frequency omega = 4
// sigma^2 n g2 sqrt(pi T/m), Carnahan-Starling g2): T(t) = T0 / (1 +
// t/tau)^2 with 1/tau = (1 - e^2) omega0 / 6 (docs/many-body.md, "Granular
// gas"). T = m <|v - <v>|^2> / 3.
std::vector<double> haff_ratios(double youngs, double dt, long* episodes) {
    const int n = 1000;
    const double r = 1e-3, rho = 2500, phi = 0.1, e = 0.9, s = 1.0;
    const double m = rho * 4.0 / 3 * M_PI * r * r * r;
    const double side = std::cbrt(n * 4.0 / 3 * M_PI * r * r * r / phi);
    const double l = std::log(e);
    const Law law = Tsuji{.k = 4.0 / 3 * youngs / (2 * (1 - 0.09)) * std::sqrt(r / 2),
                          .a = -std::sqrt(5.0) * l / std::sqrt(l * l + M_PI * M_PI)};
    FillSpec f;
    f.prefix = "g";
    f.count = n;
    f.region_max = Vec3::Constant(side);
    f.arrangement = Arrangement::random;
    f.radius_min = f.radius_max = r;
    f.density = rho;
    f.velocity_spread = s;
    f.seed = 11;
    Scene sc;
    sc.name = "haff";
    sc.source = "haff (built in code)";
    sc.bodies = fill_bodies(f);
    sc.box = Box{Vec3::Zero(), Vec3::Constant(side), {true, true, true}};
    sc.detected = true;
    sc.rules.push_back(body_rule(law));
    const double g2 = (1 - phi / 2) / std::pow(1 - phi, 3);
    const double nd = n / (side * side * side);
    const auto temperature = [&](const dem::ManySample& smp) {
        double mx = 0, my = 0, mz = 0;
        for (int k = 0; k < n; ++k)
            mx += smp.vx[k], my += smp.vy[k], mz += smp.vz[k];
        mx /= n, my /= n, mz /= n;
        double sum = 0;
        for (int k = 0; k < n; ++k)
            sum += std::pow(smp.vx[k] - mx, 2) + std::pow(smp.vy[k] - my, 2) +
                   std::pow(smp.vz[k] - mz, 2);
        return m * sum / (3.0 * n);
    };
    double T0 = 0;
    {
        sc.end_time = dt;
        sc.sample_dt = dt;
        dem::ManyOptions o0;
        o0.dt = dt;
        dem::run_many(sc, o0, [&](const dem::ManySample& smp) {
            if (smp.step == 0) T0 = temperature(smp);
        });
    }
    const double omega0 = 4 * 4 * r * r * nd * g2 * std::sqrt(M_PI * T0 / m);
    const double tau = 6 / ((1 - e * e) * omega0);
    sc.end_time = tau;
    sc.sample_dt = tau / 8;
    dem::ManyOptions o;
    o.dt = dt;
    std::vector<double> ratio;
    const dem::ManyResult res = dem::run_many(sc, o, [&](const dem::ManySample& smp) {
        ratio.push_back(temperature(smp) / (T0 / std::pow(1 + smp.t / tau, 2)));
    });
    if (episodes) *episodes = res.statistics.episodes;
    return ratio;
}

TEST_CASE("a periodic gas of stiff spheres cools by Haff's law", "[granular]") {
    long episodes = 0;
    const std::vector<double> q = haff_ratios(5e9, 2e-7, &episodes); // dt about t_c / 50
    REQUIRE(q.size() == 9);
    for (std::size_t k = 0; k < q.size(); ++k) {
        INFO("t / tau = " << k / 8.0 << ", T / T_Haff = " << q[k]);
        CHECK(std::abs(q[k] - 1) < 0.03);
    }
    // collisions per sphere by tau: omega0 tau ln 2 = 6 ln 2 / (1 - e^2) = 21.9
    CHECK(2.0 * episodes / 1000 == Approx(6 * std::log(2.0) / 0.19).epsilon(0.05));
}

TEST_CASE("a gas of soft spheres cools slower than Haff's law", "[granular]") {
    // The same gas 100x softer (Y = 5e7 Pa, contact 30x longer): oblique
    // impacts of frictionless soft spheres lose less than (1 - e^2) of their
    // normal energy (their normal turns during the contact), so the gas
    // cools more slowly than hard-sphere theory says (docs/many-body.md).
    const std::vector<double> soft = haff_ratios(5e7, 2e-6, nullptr);
    REQUIRE(soft.size() == 9);
    INFO("T / T_Haff at tau/4, tau/2, tau: " << soft[2] << ", " << soft[4] << ", " << soft[8]);
    CHECK(soft.back() > 1.03);
    for (std::size_t k = 2; k < soft.size(); ++k)
        CHECK(soft[k] >= soft[k - 2]); // the lag grows with time
}
