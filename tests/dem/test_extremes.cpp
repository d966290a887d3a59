// The engine at numerical extremes (issue 7): a = 2, 3, 5, 9 steps per
// collision (finite outputs or a blow-up naming time and bodies), e = 0.01
// and 1 with both end rules, alpha 1/2 and 5/2, mass ratio 1e20 against a
// wall, speeds over nine decades and stiffness 1e12 (the exact scaling of
// the contact equation), table-method range, resting contacts (one ball,
// a stack of three), a grazing contact, two simultaneous contacts.
#include "common/closed_forms.hpp"
#include "common/errors.hpp"
#include "dem/engine.hpp"
#include "reference/solver.hpp"
#include "reference/table_cache.hpp"
#include "scenes.hpp"
#include "support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <memory>
#include <numbers>

using namespace demlab;
using Catch::Matchers::Contains;

namespace {

double rel(double a, double b) {
    return std::abs(a / b - 1);
}

bool finite(const Result& r) {
    for (std::size_t i = 0; i < r.trajectory.x.size(); ++i)
        if (!r.trajectory.x[i].allFinite() || !r.trajectory.v[i].allFinite()) return false;
    for (const Episode& e : r.episodes) {
        if (!std::isfinite(e.onset) || !std::isfinite(e.max_overlap) ||
            !std::isfinite(e.impact_speed))
            return false;
        if (std::isinf(e.separation) || std::isinf(e.restitution)) return false;
        // restitution NaN: open episode, or no impact (in contact at t = 0)
        if (std::isfinite(e.separation) && e.impact_speed > 0 && !std::isfinite(e.restitution))
            return false;
        if (std::isnan(e.separation) && !std::isnan(e.restitution)) return false;
    }
    return true;
}

// Ball A (mass m, radius 1) at speed v towards the floor, impact at
// 1.3183 t_c, run to impact + 3 t_c; sampled at the end only.
// With dt > 0 the impact falls a quarter step after a step (N_FM = 0.25
// whatever the step, so errors converge instead of following N_FM).
Scene collision(const Law& law, double m, double v, double tc, double dt = 0) {
    const double t_i = dt > 0 ? (std::floor(1.3183 * tc / dt) + 0.25) * dt : 1.3183 * tc;
    return SceneBuilder("collision", 2)
        .source("(test collision)")
        .end_time(t_i + 3 * tc)
        .sample_dt(t_i + 3 * tc)
        .body("A", m, 1.0, Vec3(0, 1 + v * t_i, 0), Vec3(0, -v, 0))
        .wall("floor", Vec3::Zero())
        .contact("A", "floor", law)
        .build();
}

double rebound(const Result& r, double v) {
    const auto& tr = r.trajectory;
    return tr.vel(tr.samples() - 1, 0).y() / v;
}

Result run(const Scene& s, const std::string& method, double dt) {
    dem::Options o;
    o.method = method;
    o.dt = dt;
    if (method == "table-curve") {
        reference::TablePlan plan;
        plan.curve = true;
        plan.dt = dt;
        plan.use_cache = false;
        plan.verbose = false;
        o.tables = std::make_shared<const table::TableSet>(reference::prepare_tables(s, plan));
        return dem::run(s, o);
    }
    return dem::run(s, o);
}

} // namespace

TEST_CASE("extremes: at a = 2, 3, 5, 9 every scheme ends with finite outputs or a blow-up naming "
          "the time and the body") {
    // A persistent contact (ball between two walls it touches at rest,
    // linear law k = 1 on either side: omega = 1 /s, t_c = pi) for 400
    // periods, and a Hertz collision.
    const Scene squeeze =
        test::squeeze(1.0, 800 * std::numbers::pi, 800 * std::numbers::pi / 4, 0.01);
    const double t_sq = std::numbers::pi; // omega = sqrt(k / m) = 1
    const test::Danby d;
    const Scene hertz = d.elastic(d.t_impact() + 3 * d.t_c());
    int blow_ups = 0, runs = 0;
    std::vector<std::string> methods;
    for (const auto& s : dem::schemes())
        methods.emplace_back(s.name);
    methods.emplace_back("table-curve");
    for (const auto& m : methods)
        for (double a : {2.0, 3.0, 5.0, 9.0})
            for (int which : {0, 1}) {
                const Scene& s = which == 0 ? squeeze : hertz;
                const double dt = (which == 0 ? t_sq : d.t_c()) / a;
                CAPTURE(m, a, s.name);
                ++runs;
                try {
                    const Result r = run(s, m, dt);
                    CHECK(finite(r));
                } catch (const NumericalError& e) {
                    const std::string msg = e.what();
                    INFO(msg);
                    const bool blow = msg.find("blow-up") != std::string::npos;
                    blow_ups += blow;
                    CHECK((blow || msg.find("Newton") != std::string::npos));
                    CHECK_THAT(msg, Contains("t = ") && Contains(" s") && Contains(m));
                    CHECK_THAT(msg, Contains(which == 0 ? "A" : "p"));
                }
            }
    // Theory: forward Euler multiplies the amplitude by sqrt(1 + (pi/a)^2)
    // per step: at a = 2, 1.86^1600 = 1e431 overflows within the run.
    INFO(blow_ups << " blow-ups in " << runs << " runs");
    CHECK(blow_ups >= 1);
    CHECK_THROWS_WITH(run(squeeze, "fe", t_sq / 2), Contains("blow-up") && Contains("A"));
}

TEST_CASE("extremes: restitution 0.01 and 1 with both end rules: rk4 converges onto the closed "
          "forms") {
    const double m = 1, k = 1e4, v = 1;
    const double tc = std::numbers::pi * std::sqrt(m / k);
    for (EndRule end : {EndRule::overlap, EndRule::force})
        for (double target : {0.01, 1.0}) {
            double lo = 0, hi = end == EndRule::overlap ? 1.0 : 100.0;
            for (int i = 0; i < 200 && target < 1; ++i) {
                const double mid = 0.5 * (lo + hi);
                (closed_form::linear_restitution(m, k, 2 * mid * std::sqrt(m * k), end) > target
                     ? lo
                     : hi) = mid;
            }
            const double c = target < 1 ? (lo + hi) * std::sqrt(m * k) : 0.0;
            const double e_exact = closed_form::linear_restitution(m, k, c, end);
            const double x_exact = closed_form::linear_max_overlap(m, k, c, v);
            CHECK(rel(e_exact, target) <= 1e-9);
            double err_e[2], err_x[2];
            for (int i : {0, 1}) {
                const double dt = tc / (i == 0 ? 500 : 2000);
                const Result r = run(collision(Linear{k, c, end}, m, v, tc, dt), "rk4", dt);
                REQUIRE(r.episodes.size() == 1);
                REQUIRE(finite(r));
                err_e[i] = std::abs(rebound(r, v) - e_exact);
                err_x[i] = rel(r.episodes[0].max_overlap, x_exact);
            }
            INFO("target " << target << ", end " << (end == EndRule::overlap ? "overlap" : "force")
                           << ": |e - e_exact| " << err_e[0] << " (a 500), " << err_e[1]
                           << " (a 2000); x_max rel. " << err_x[0] << ", " << err_x[1]);
            // At least first order in dt (the dashpot's force jump at onset
            // limits rk4 there, and the error follows N_FM: hence the fixed
            // N_FM): 4x smaller for 4x a, with a margin of 1.5 -- or already
            // at rounding level.
            // rounding level: 2000+ steps of eps-sized errors, ~1e-10
            CHECK((err_e[1] <= err_e[0] / 2.7 || err_e[1] <= 1e-10));
            CHECK((err_x[1] <= err_x[0] / 2.7 || err_x[1] <= 1e-10));
            CHECK(err_e[1] <= 1e-3);
        }
}

TEST_CASE("extremes: alpha 1/2 and 5/2, rk4 at a = 1000: maximum overlap and rebound") {
    const test::Danby d;
    for (double alpha : {0.5, 2.5}) {
        const double tc = closed_form::power_collision_time(d.mp(), d.k, alpha, d.u0);
        const double xm = closed_form::power_max_overlap(d.mp(), d.k, alpha, d.u0);
        const Result r = run(collision(PowerLaw{d.k, alpha, EndRule::overlap}, d.mp(), d.u0, tc),
                             "rk4", tc / 1000);
        REQUIRE(r.episodes.size() == 1);
        INFO("alpha " << alpha << ": e - 1 = " << rebound(r, d.u0) - 1 << ", x_max "
                      << rel(r.episodes[0].max_overlap, xm));
        CHECK(std::abs(rebound(r, d.u0) - 1) <= 1e-4);
        CHECK(rel(r.episodes[0].max_overlap, xm) <= 1e-4);
    }
}

TEST_CASE("extremes: a body of mass ratio 1e20 behaves as the wall") {
    const test::Danby d;
    const Law law = PowerLaw{d.k, 1.5, EndRule::overlap};
    const Scene heavy = d.scene(law, d.t_impact() + 1.5 * d.t_c(), 1e20 * d.mp());
    const Scene fixed = d.scene(law, heavy.end_time);
    for (const char* m : {"verlet", "rk4", "bd2", "gear"}) {
        const Result a = run(heavy, m, d.t_c() / 50), b = run(fixed, m, d.t_c() / 50);
        const std::size_t last = a.trajectory.samples() - 1;
        CAPTURE(m);
        CHECK(finite(a));
        CHECK((a.trajectory.vel(last, 0) - b.trajectory.vel(last, 0)).norm() <= 1e-12 * d.u0);
        CHECK(a.trajectory.vel(last, 1).norm() <= 2.1 * d.u0 / 1e20); // momentum
        CHECK(a.trajectory.vel(last, 1).norm() > 0);
    }
}

TEST_CASE("extremes: speeds 1e-4 ... 1e5 m/s (Hertz) and stiffness 1 ... 1e12 (linear) at fixed "
          "a give the same normalised result") {
    // The contact equation scales exactly (x ~ x_max, t ~ t_c): at a fixed
    // a the restitution and x_max / x_max,exact do not depend on v or k.
    const test::Danby d;
    double e_ref = demlab::nan, x_ref = demlab::nan;
    for (int p = -4; p <= 5; ++p) {
        const double v = std::pow(10.0, p);
        const double tc = closed_form::power_collision_time(d.mp(), d.k, 1.5, v);
        const Result r =
            run(collision(PowerLaw{d.k, 1.5, EndRule::overlap}, d.mp(), v, tc), "verlet", tc / 50);
        const double e = rebound(r, v);
        const double x =
            r.episodes.at(0).max_overlap / closed_form::power_max_overlap(d.mp(), d.k, 1.5, v);
        if (std::isnan(e_ref)) e_ref = e, x_ref = x;
        // Rounding bound: the overlap is r - y with r = 1 m, so it carries an
        // absolute error ~ eps r per step; relative to x_max(1e-4 m/s) =
        // 7.6e-7 m over ~100 contact steps: 100 eps r / x_max = 3e-8.
        const double bound = 100 * 2.2e-16 / closed_form::power_max_overlap(d.mp(), d.k, 1.5, 1e-4);
        CAPTURE(v, e, x, bound);
        CHECK(std::abs(e - e_ref) <= bound);
        CHECK(std::abs(x - x_ref) <= bound);
    }
    CHECK(std::abs(e_ref - 1) <= 1e-2); // verlet at a = 50
    for (double k : {1.0, 1e3, 1e6, 1e9, 1e12}) {
        const double tc = std::numbers::pi / std::sqrt(k);
        const Result r =
            run(collision(Linear{k, 0, EndRule::overlap}, 1, 1e-3, tc), "verlet", tc / 50);
        CAPTURE(k);
        CHECK(std::abs(rebound(r, 1e-3) - e_ref) <= 1e-2);
        CHECK(rel(r.episodes.at(0).max_overlap, 1e-3 / std::sqrt(k)) <= 1e-2);
    }
}

TEST_CASE("extremes: the table method holds over nine decades of speed or refuses clearly") {
    const test::Danby d;
    for (double v : {1e-4, 1.0, 1e5}) {
        const double tc = closed_form::power_collision_time(d.mp(), d.k, 1.5, v);
        const Result r = run(collision(PowerLaw{d.k, 1.5, EndRule::overlap}, d.mp(), v, tc),
                             "table-curve", tc / 9);
        CAPTURE(v);
        CHECK(std::abs(rebound(r, v) - 1) <= 1e-6); // the curve's stated 1e-8, x 100
    }
    // A motion table for a step longer than half a contact: refused, named.
    const double tc = closed_form::power_collision_time(d.mp(), d.k, 1.5, d.u0);
    const Scene s = collision(PowerLaw{d.k, 1.5, EndRule::overlap}, d.mp(), d.u0, tc);
    reference::TablePlan plan;
    plan.dt = tc / 2;
    plan.use_cache = false;
    plan.verbose = false;
    CHECK_THROWS_AS(reference::prepare_tables(s, plan), InputError);
    CHECK_THROWS_WITH(reference::prepare_tables(s, plan), Contains("too long for a motion table") &&
                                                              Contains("power") &&
                                                              Contains("table-curve"));
}

TEST_CASE("extremes: a ball and a stack of three settle at the overlaps n m g / k") {
    const double m = 1, r = 0.1, k = 1e5, zeta = 0.3, g = 9.81;
    for (int n : {1, 3}) {
        const Scene s = test::stack(n, m, r, k, zeta, 3.0, g);
        const double dt = std::numbers::pi * std::sqrt(m / k) / 50;
        for (const char* method : {"verlet", "rk4", "bd2"}) {
            const Result res = run(s, method, dt);
            const auto& tr = res.trajectory;
            const std::size_t last = tr.samples() - 1;
            CAPTURE(n, method);
            CHECK(rel(r - tr.pos(last, 0).y(), n * m * g / k) <= 1e-9);
            for (int i = 0; i + 1 < n; ++i)
                CHECK(rel(2 * r - (tr.pos(last, i + 1) - tr.pos(last, i)).norm(),
                          (n - 1 - i) * m * g / k) <= 1e-9);
        }
    }
}

TEST_CASE("extremes: a grazing contact (overlap 1e-4 of the radii) matches the reference") {
    // A passes the fixed sphere B with its centre line offset by
    // (rA + rB)(1 - 1e-4): elastic Hertz, deflected by a small angle.
    const double m = 1, r = 0.1, k = 1e6, v = 1;
    const double b = 2 * r * (1 - 1e-4);
    const Scene s = SceneBuilder("graze", 2)
                        .end_time(1.0)
                        .sample_dt(1.0)
                        .body("A", m, r, Vec3(-0.5, b, 0), Vec3(v, 0, 0))
                        .body("B", infinite_mass, r, Vec3::Zero())
                        .contact("A", "B", PowerLaw{k, 1.5, EndRule::overlap})
                        .build();
    const Result ref = reference::solve(s, reference::Options{});
    REQUIRE(ref.episodes.size() == 1);
    const Vec3 v_ref = ref.trajectory.vel(1, 0);
    // the contact lasts about t_c at the normal speed: pick dt from it
    const double vn = ref.episodes[0].impact_speed;
    const double tc = closed_form::power_collision_time(m, k, 1.5, vn);
    const Result r4 = run(s, "rk4", tc / 100);
    REQUIRE(r4.episodes.size() == 1);
    const Vec3 v4 = r4.trajectory.vel(1, 0);
    INFO("deflection: reference " << v_ref.y() << " m/s, rk4 " << v4.y());
    CHECK(v_ref.y() > 0);
    CHECK(rel(v4.y(), v_ref.y()) <= 1e-3);
    CHECK(rel(v4.norm(), v) <= 1e-6); // elastic: the speed is kept
}

TEST_CASE("extremes: two simultaneous contacts on one body, symmetric") {
    const double m = 1, r = 0.1, k = 1e6, v = 1, gap = 0.01;
    const Scene s = test::sandwich(m, r, k, v, gap);
    const double tc = closed_form::power_collision_time(0.5 * m, k, 1.5, v);
    for (const auto& sch : dem::schemes()) {
        const Result res = run(s, std::string(sch.name), tc / 50);
        const auto& tr = res.trajectory;
        const std::size_t last = tr.samples() - 1;
        CAPTURE(sch.name);
        CHECK(res.episodes.size() == 2);
        CHECK(std::abs(tr.pos(last, 1).x()) <= 1e-12 * r); // B stays at rest, exactly
        CHECK(std::abs(tr.vel(last, 1).x()) <= 1e-12 * v);
        CHECK(std::abs(tr.vel(last, 0).x() + tr.vel(last, 2).x()) <= 1e-12 * v);
    }
}

TEST_CASE("demlab stability: bad flags exit 2 naming the flag; a quick part writes its files") {
    auto r = test::run_demlab("stability --contacts 0");
    CHECK(r.status == 2);
    CHECK_THAT(r.output, Contains("--contacts"));
    r = test::run_demlab("stability --methods rk3");
    CHECK(r.status == 2);
    CHECK_THAT(r.output, Contains("rk3") && Contains("verlet"));
    r = test::run_demlab("stability --only everything");
    CHECK(r.status == 2);
    CHECK_THAT(r.output, Contains("--only"));
    r = test::run_demlab("stability --only robustness --scenes /nonexistent-dir -o " +
                         std::string("/tmp/demlab-test-stability"));
    CHECK(r.status == 2);
    CHECK_THAT(r.output, Contains("--scenes"));
    // One method, robustness only (0.1 s): every row ok or a named failure.
    const std::string dir = "/tmp/demlab-test-stability";
    r = test::run_demlab("stability --only robustness --methods verlet,bd1 --scenes " +
                         test::source_path("data/scenes") + " -o " + dir);
    INFO(r.output);
    REQUIRE(r.status == 0);
    CHECK_THAT(r.output, Contains("80 runs") && Contains("0 with a non-finite output"));
    std::ifstream csv(dir + "/stability.csv");
    std::string line;
    int rows = 0;
    std::getline(csv, line);
    CHECK_THAT(line, Contains("section,case,method,a,dt,status"));
    while (std::getline(csv, line))
        ++rows;
    CHECK(rows == 80);
}
