// score(): positions against a reference, episodes matched per contact.
#include "common/score.hpp"

#include <catch2/catch.hpp>
#include <cmath>

using namespace demlab;

namespace {
// One body on x(t) = p(t), sampled every h up to t_end.
template <class P, class V>
Trajectory sampled(P p, V v, double h, int n) {
    Trajectory t;
    t.dimension = 2;
    t.ids = {"A"};
    for (int i = 0; i <= n; ++i) {
        double ti = i * h;
        t.push(ti, {Vec3(p(ti), 0, 0)}, {Vec3(v(ti), 0, 0)});
    }
    return t;
}
} // namespace

TEST_CASE("score: identical trajectories have zero error") {
    Result a;
    a.trajectory = sampled([](double t) { return std::sin(t); },
                           [](double t) { return std::cos(t); }, 0.1, 50);
    Errors e = score(a, a);
    CHECK(e.max_position == 0);
    CHECK(e.rms_position == 0);
    CHECK(e.final_position == 0);
}

TEST_CASE("score: a constant offset is the max, rms and final error") {
    Result ref, run;
    ref.trajectory =
        sampled([](double t) { return t * t; }, [](double t) { return 2 * t; }, 0.1, 20);
    run.trajectory =
        sampled([](double t) { return t * t + 1e-3; }, [](double t) { return 2 * t; }, 0.1, 20);
    Errors e = score(run, ref);
    CHECK(e.max_position == Approx(1e-3).epsilon(1e-9));
    CHECK(e.rms_position == Approx(1e-3).epsilon(1e-9));
    CHECK(e.final_position == Approx(1e-3).epsilon(1e-9));
}

TEST_CASE("score: reference between samples is interpolated exactly for cubics") {
    auto p = [](double t) { return 1 + t - 2 * t * t + 0.5 * t * t * t; };
    auto v = [](double t) { return 1 - 4 * t + 1.5 * t * t; };
    Result ref, run;
    ref.trajectory = sampled(p, v, 0.1, 20);
    run.trajectory = sampled(p, v, 0.03, 60); // times fall between reference samples
    Errors e = score(run, ref);
    CHECK(e.max_position < 1e-13);
}

TEST_CASE("score: episodes are matched per contact in order") {
    Result ref, run;
    ref.trajectory = run.trajectory =
        sampled([](double) { return 0.0; }, [](double) { return 0.0; }, 1, 1);
    auto ep = [](int c, double on, double off, double xmax, double e) {
        Episode x;
        x.pair = {0, c + 1, false}, x.onset = on, x.separation = off, x.max_overlap = xmax,
        x.restitution = e;
        return x;
    };
    ref.episodes = {ep(0, 1, 2, 1e-3, 0.8), ep(1, 1.5, 2.5, 2e-3, 0.5), ep(0, 3, 4, 1e-3, 0.8)};
    run.episodes = {ep(0, 1, 2.1, 1.1e-3, 0.8), ep(1, 1.5, 2.5, 2e-3, 0.6)};
    Errors e = score(run, ref);
    CHECK(e.episodes_matched == 2);
    CHECK(e.episodes_reference == 3);
    CHECK(e.max_overlap_rel == Approx(0.1));
    CHECK(e.duration_rel == Approx(0.1));
    CHECK(e.restitution_rel == Approx(0.2));
}
