// The many-body score's parts on hand-made data (common/episode_match.hpp,
// common/score_many.hpp): episodes matched by pair and overlapping contact
// intervals, the minimum image on periodic axes, the growth fit, quantiles.
#include "common/score_many.hpp"

#include <catch2/catch.hpp>
#include <cmath>

using namespace demlab;

namespace {

Episode episode(int a, int b, double onset, double separation, double xmax = 1e-5, double e = 0.9) {
    Episode ep;
    ep.pair = {a, b, false};
    ep.onset = onset, ep.separation = separation, ep.t_max_overlap = 0.5 * (onset + separation);
    ep.max_overlap = xmax, ep.impact_speed = 1, ep.rebound_speed = e, ep.restitution = e;
    return ep;
}

// Two bodies of radius 1 mm in a periodic cube of side 10 mm.
Scene two_bodies() {
    Scene s;
    s.bodies.resize(2);
    s.bodies[0].id = "p0", s.bodies[1].id = "p1";
    s.bodies[0].radius = s.bodies[1].radius = 1e-3;
    s.box = Box{Vec3::Zero(), Vec3::Constant(0.01), {true, true, true}};
    return s;
}

Trajectory samples(const std::vector<double>& t, const std::vector<Vec3>& x0,
                   const std::vector<Vec3>& x1) {
    Trajectory tr;
    tr.ids = {"p0", "p1"};
    for (std::size_t k = 0; k < t.size(); ++k)
        tr.push(t[k], {x0[k], x1[k]}, {Vec3::Zero(), Vec3::Zero()});
    return tr;
}

} // namespace

TEST_CASE("episode matching: by pair and overlapping intervals, the rest unmatched") {
    const std::vector<Episode> ref = {episode(0, 1, 1.0, 1.1), episode(0, 1, 2.0, 2.1),
                                      episode(1, 2, 3.0, 3.1), episode(0, 2, 4.0, 4.1)};
    // (0,1): the first shifted but overlapping, the second missing, one extra;
    // (2,1): the same pair written the other way round; (0,2) missing; (3,4) extra
    std::vector<Episode> run = {episode(1, 0, 1.05, 1.15), episode(0, 1, 2.5, 2.6),
                                episode(2, 1, 3.0, 3.1), episode(3, 4, 5.0, 5.1)};
    run.push_back(episode(0, 1, 9.0, demlab::nan)); // open at the end: not matched, counted
    const EpisodeMatch m = match_episodes(run, ref);
    REQUIRE(m.pairs.size() == 2);
    CHECK(m.pairs[0] == std::pair<std::size_t, std::size_t>{0, 0});
    CHECK(m.pairs[1] == std::pair<std::size_t, std::size_t>{2, 2});
    CHECK(m.unmatched_run == 2);       // (0,1) at 2.5 and (3,4)
    CHECK(m.unmatched_reference == 2); // (0,1) at 2.0 and (0,2)
    CHECK(m.open_run == 1);
    CHECK(m.open_reference == 0);
}

TEST_CASE("many-body score: positions by minimum image, growth rate and overlap-scale time") {
    const Scene s = two_bodies();
    // body 0 across the periodic face: 0.0099 and 0.0001 are 0.2 mm apart
    // body 1's error grows as 1e-9 m x exp(120 t) (t = 0 ... 0.1 s)
    std::vector<double> t;
    std::vector<Vec3> ref0, run0, ref1, run1;
    for (int k = 0; k <= 10; ++k) {
        t.push_back(0.01 * k);
        ref0.push_back(Vec3(0.0099, 0.005, 0.005)), run0.push_back(Vec3(0.0001, 0.005, 0.005));
        ref1.push_back(Vec3(0.005, 0.005, 0.005));
        run1.push_back(Vec3(0.005 + 1e-9 * std::exp(120 * t.back()), 0.005, 0.005));
    }
    ManyRecord ref, run;
    ref.result.trajectory = samples(t, ref0, ref1);
    run.result.trajectory = samples(t, run0, run1);
    ref.result.episodes = {episode(0, 1, 0.0, 1e-3, 2e-5), episode(0, 1, 0.05, 0.051, 4e-5)};
    const ManyErrors e = score_many(s, run, ref);
    REQUIRE(e.series.size() == 11);
    // the largest error is body 0's 0.2 mm at every time, not 9.8 mm
    CHECK(e.series[0].max_position == Approx(2e-4).epsilon(1e-9));
    CHECK(e.summary.max_position == Approx(2e-4).epsilon(1e-9));
    CHECK(e.overlap_scale == Approx(3e-5)); // median of the two maxima
    // above the overlap scale from the start: reached at t = 0
    CHECK(e.time_to_overlap_scale == 0);
    // the max error is flat: no growth fitted (it never grows above its first value)
    CHECK(std::isnan(e.growth_rate));

    // body 0 exact: the max error is body 1's exponential one
    run.result.trajectory = samples(t, ref0, run1);
    const ManyErrors g = score_many(s, run, ref);
    CHECK(g.growth_rate == Approx(120).epsilon(1e-6));
    CHECK(g.growth_points == 11);
    // 1e-9 exp(120 t) = 3e-5 at t = ln(3e4) / 120
    CHECK(g.time_to_overlap_scale == Approx(std::log(3e4) / 120).epsilon(1e-9));
}

TEST_CASE("many-body score: quantiles interpolate linearly and skip non-finite values") {
    const Quantiles q = quantiles({4, 0, 2, demlab::nan, 1, 3});
    CHECK(q[0] == Approx(0.2)); // 5%: 0.05 x 4 between 0 and 1
    CHECK(q[2] == Approx(2));
    CHECK(q[4] == Approx(3.8));
    CHECK(std::isnan(quantiles({})[2]));
}
