// Rolling resistance in the many-body reference (reference/hybrid_rolling.cpp,
// docs/many-reference.md, "Rolling resistance"): a sphere rolling on a floor
// decelerates at 5/7 rolling_mu g and then stays stuck (closed form), a
// small cluster of rolling spheres keeps its energy balance (the rolling
// torques' work in W_t) and converges in rtol, and stuck contacts that form
// a cycle (two spheres on a floor touching each other) are solved.
#include "common/scene_builder.hpp"
#include "many_friction.hpp"
#include "reference/many.hpp"
#include "scenes.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

using namespace demlab;

namespace {
using test::balance;
using test::end_state;
using test::max_difference;
using test::rule;

constexpr double r = 1e-3, g = 9.81, kw = 1.16e6, kb = 8.2e5;
const double m = test::sphere_mass(2500, r);

Friction rolling_friction(double mu, double k, double rolling_mu) {
    Friction f;
    f.mu = mu;
    f.model = Tangential::mindlin;
    f.kt = 0.8235 * 1.5 * k;
    f.rolling_mu = rolling_mu;
    return f;
}

// Rolling resistance runs under Inaccuracy::warn only (its direction's
// smoothing, "rolling and its warning" below).
reference::ManyOptions options(double rtol = 1e-12) {
    reference::ManyOptions o;
    o.base.rtol = rtol;
    o.base.inaccuracy = reference::Inaccuracy::warn;
    return o;
}

// The static overlap of a sphere resting on the floor (hertz, k x^1.5 = m g).
double resting_overlap() {
    return std::pow(m * g / kw, 2.0 / 3.0);
}

// One sphere on the floor at its static overlap, rolling without slip at v0
// along x (spin v0 / r about y), rolling_mu mu_r.
Scene rolling_sphere(double v0, double mu_r, double end_time, double sample_dt) {
    Scene s = SceneBuilder("rolling-sphere")
                  .end_time(end_time)
                  .sample_dt(sample_dt)
                  .gravity(Vec3(0, 0, -g))
                  .wall("floor", Vec3::Zero(), Vec3::UnitZ())
                  .body("a", m, r, Vec3(0, 0, 2 * r), Vec3(v0, 0, 0))
                  .build();
    s.bodies[0].x.z() = r - resting_overlap(); // (the builder refuses an undeclared overlap)
    s.bodies[0].w = Vec3(0, v0 / r, 0);
    s.detected = true;
    s.contacts.clear();
    s.rules.push_back(
        rule(ContactRule::Kind::bodies_with_wall, 0, Hertz{kw}, rolling_friction(0.5, kw, mu_r)));
    return s;
}
} // namespace

TEST_CASE("many-body rolling: a sphere rolling on a floor decelerates at 5/7 rolling_mu g and "
          "stays stuck",
          "[many][friction][rolling]") {
    // Rolling without slip on its Mindlin spring s (the contact sticks;
    // kt(x) constant at the resting overlap, Fn = m g): with K = 1/m + r^2/I
    // and L = mu_r r m g, s'' = -kt K s + r L / I, so from s = 0 s = s_eq (1
    // - cos w t), w = sqrt(kt K), and m X'' = -kt s gives X = v0 t - a t^2/2
    // + (a/w^2)(1 - cos w t), a = r L / (I + m r^2) = 5/7 mu_r g. With v0 =
    // a 2 pi N / w the spin stops where the spring is back at 0 at rest
    // (t_s = v0/a): then the sphere stays at x_s = v0^2/(2a) with w_t held at
    // 0 (the torque needed is 0 < L).
    const double mu_r = 0.1, a = 5.0 / 7.0 * mu_r * g, I = 0.4 * m * r * r;
    const double kt = 0.8235 * 1.5 * kw * std::sqrt(resting_overlap());
    const double w = std::sqrt(kt * (1 / m + r * r / I));
    const double v0 =
        a * 2 * std::numbers::pi * std::round(0.05 * w / (2 * std::numbers::pi * a)) / w;
    const double ts = v0 / a, xs = v0 * v0 / (2 * a);
    const Scene s = rolling_sphere(v0, mu_r, 1.4 * ts, ts / 20);
    // the direction's smoothing is below the reference's accuracy off a
    // plane: refused under the default, one warning under warn
    reference::ManyOptions strict = options();
    strict.base.inaccuracy = reference::Inaccuracy::error;
    CHECK_THROWS_WITH(reference::solve_many(s, strict, nullptr), Catch::Contains("'rolling_mu'"));
    reference::ManyReport rep;
    const Result res = reference::solve_many(s, options(), &rep);
    REQUIRE(rep.warnings.size() == 1);
    CHECK_THAT(rep.warnings[0], Catch::Contains("'rolling_mu'"));
    double dx = 0, dv = 0;
    for (std::size_t k = 0; k < res.trajectory.samples(); ++k) {
        const double t = std::min(res.trajectory.t[k], ts);
        const double x = v0 * t - 0.5 * a * t * t + a / (w * w) * (1 - std::cos(w * t));
        const double v = v0 - a * t + a / w * std::sin(w * t);
        dx = std::max(dx, std::abs(res.trajectory.pos(k, 0).x() - x));
        dv = std::max(dv, std::abs(res.trajectory.vel(k, 0).x() - v));
    }
    INFO("v0 " << v0 << " m/s, t_s " << ts << " s; largest |x - closed form| " << dx << " m of "
               << xs << " m; |v - closed form| " << dv << " m/s; spin at the end "
               << rep.spin[0].transpose() << "; switches " << rep.counts.friction_switches);
    CHECK(dx < 1e-12 * xs);                    // measured 8.8e-17 m (5e-14)
    CHECK(dv < 1e-10 * v0);                    // measured 3.6e-13 m/s
    CHECK(rep.spin[0].norm() * r < 1e-9 * v0); // stuck: w_t held at 0
    CHECK(rep.counts.friction_switches >= 1);
}

namespace {
// Four spheres dropped onto each other and onto the floor with lateral
// velocities and spins (frictional_cluster of test_many_friction.cpp), with
// rolling resistance mu_r on every rule.
Scene rolling_cluster(double end_time, double mu_r) {
    Scene s = SceneBuilder("rolling-cluster")
                  .end_time(end_time)
                  .sample_dt(end_time / 4)
                  .gravity(Vec3(0, 0, -g))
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
        rule(ContactRule::Kind::body_pairs, 0, Hertz{kb}, rolling_friction(0.3, kb, mu_r)));
    s.rules.push_back(
        rule(ContactRule::Kind::bodies_with_wall, 0, Hertz{kw}, rolling_friction(0.5, kw, mu_r)));
    return s;
}

} // namespace

TEST_CASE("many-body rolling: a rolling cluster keeps its energy balance and converges in rtol",
          "[many][friction][rolling]") {
    const Scene s = rolling_cluster(0.02, 0.1);
    reference::ManyReport rep;
    const Result res = reference::solve_many(s, options(1e-13), &rep);
    REQUIRE(res.episodes.size() >= 6);
    const double scale = rep.energy.front().kinetic + rep.energy.front().rotational;
    INFO("balance " << balance(rep) << " J of " << scale << " J; W_t " << rep.work_tangential
                    << "; switches " << rep.counts.friction_switches << ", largest cluster "
                    << rep.counts.largest_cluster);
    CHECK(std::abs(balance(rep)) < 1e-9 * scale);
    CHECK(rep.counts.largest_cluster >= 3);
    // without rolling resistance the same scene dissipates less (elastic
    // normal laws: only slip and rolling take energy)
    reference::ManyReport free;
    reference::solve_many(rolling_cluster(0.02, 0.0), options(1e-13), &free);
    INFO("dissipated " << rep.energy.back().dissipated << " J, without rolling "
                       << free.energy.back().dissipated << " J");
    CHECK(rep.energy.back().dissipated > free.energy.back().dissipated);
    const std::vector<double> ref = end_state(s, options(1e-13)),
                              d11 = end_state(s, options(1e-11)),
                              d12 = end_state(s, options(1e-12));
    INFO("1e-11: " << max_difference(d11, ref) << ", 1e-12: " << max_difference(d12, ref));
    CHECK(max_difference(d12, ref) < max_difference(d11, ref));
    CHECK(max_difference(d11, ref) < 1e-8);
}

TEST_CASE("many-body rolling: stuck contacts in a cycle (two spheres on a floor, touching, a third "
          "dropped on them) balance their energy and converge in rtol",
          "[many][friction][rolling]") {
    // a and b rest on the floor touching each other, c falls onto both (off
    // their line in x and y): the contacts a-floor, b-floor, a-b (and c's)
    // stick and form cycles, whose equations are redundant (the common twist
    // of a and b about z is free: rank 5 of 6 for the first three); the
    // torques are the least-norm choice (hybrid_rolling.cpp). With c on
    // the mirror plane x = 0 the scene is symmetric, but the mirror
    // contacts' switches then fire in an order rounding decides, and the end
    // state moves by 4e-7 m between rtols (docs/many-reference.md, "Rolling
    // resistance"); off it they converge.
    const double d = 1e-7, z = r - resting_overlap();
    Scene s = SceneBuilder("rolling-cycle")
                  .end_time(0.03)
                  .sample_dt(0.0075)
                  .gravity(Vec3(0, 0, -g))
                  .wall("floor", Vec3::Zero(), Vec3::UnitZ())
                  .body("a", m, r, Vec3(-2 * r, 0, 2 * r), Vec3::Zero())
                  .body("b", m, r, Vec3(2 * r, 0, 2 * r), Vec3::Zero())
                  .body("c", m, r, Vec3(0.1e-3, 0.3e-3, 5.5 * r), Vec3(0, 0, -0.1))
                  .build();
    s.bodies[0].x = Vec3(-(r - d / 2), 0, z); // (the builder refuses undeclared overlaps)
    s.bodies[1].x = Vec3(r - d / 2, 0, z);
    s.detected = true;
    s.contacts.clear();
    s.rules.push_back(
        rule(ContactRule::Kind::body_pairs, 0, Hertz{kb}, rolling_friction(0.5, kb, 0.3)));
    s.rules.push_back(
        rule(ContactRule::Kind::bodies_with_wall, 0, Hertz{kw}, rolling_friction(0.5, kw, 0.3)));
    reference::ManyReport rep;
    const Result res = reference::solve_many(s, options(1e-13), &rep);
    const double scale = rep.energy.front().kinetic + rep.energy.front().rotational;
    INFO("balance " << balance(rep) << " J of " << scale << " J; switches "
                    << rep.counts.friction_switches << "; episodes " << res.episodes.size());
    CHECK(rep.counts.largest_cluster == 3);
    CHECK(res.episodes.size() >= 5); // a-b, a-floor, b-floor, c-a, c-b
    CHECK(rep.counts.friction_switches >= 20);
    CHECK(std::abs(balance(rep)) < 1e-9 * scale);
    // measured against rtol 1e-14: 3.4e-11 (1e-11), 9.6e-12 (1e-12), 3.9e-12 (1e-13)
    const std::vector<double> ref = end_state(s, options(1e-13)),
                              d11 = end_state(s, options(1e-11)),
                              d12 = end_state(s, options(1e-12));
    INFO("1e-11: " << max_difference(d11, ref) << ", 1e-12: " << max_difference(d12, ref));
    CHECK(max_difference(d12, ref) < max_difference(d11, ref));
    CHECK(max_difference(d11, ref) < 1e-9);
}
