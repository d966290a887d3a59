// Cost of the fixed-step engine (speed is measured here only, as figures
// side by side in one run).
//
// 1. BM_contact_step/<scheme>/<law>: 8 balls, each resting on the floor
//    under gravity and oscillating in contact (every step of every pair is a
//    contact step): time per contact-step ("per_contact_step", seconds; shown
//    with an SI prefix) and force evaluations per step ("evals_per_step": one
//    evaluation = every pair's force once; implicit schemes: per step,
//    summed over Newton iterations; "jacobians_per_step" for them).
// 2. zhang_whiten_1 (one ball, bounded floor, Tsuji k = 2000, a = 0.4,
//    gravity) with verlet at dt = 1e-4 s through dem::run, against a
//    minimal hand-written velocity-Verlet loop for that one ball and floor
//    (same Tsuji force function, same samples every 0.01 s, no episode
//    tracking). BM_zw1_ratio times both inside each iteration and reports
//    "ratio" = engine / hand loop, and "max_diff" between their samples.
//    BM_zw1_hand_loop_2d/_3d: the same loop on 2- and 3-vectors. One
//    process's ratio is not evidence on a shared VM (it has two modes):
//    scripts/bench-zw1 runs it over several processes and counts
//    instructions per step.
#include "bench_scenes.hpp"
#include "common/errors.hpp"
#include "common/geometry.hpp"
#include "common/laws.hpp"
#include "common/scene.hpp"
#include "dem/engine.hpp"

#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <string>
#include <vector>

using namespace demlab;

namespace {

const Law laws[] = {
    Linear{1e4, 20.0, EndRule::overlap},
    Hertz{1e5, EndRule::overlap},
    Tsuji{1e5, 0.3, EndRule::overlap},
    KuwabaraKono{1e5, 50.0, EndRule::overlap},
    General{1e5, 1.5, 50.0, 0.5, 1.0, EndRule::overlap},
};

void BM_contact_step(benchmark::State& state, std::string scheme, const Law& law) {
    const int balls = 8;
    const double dt = 5e-4;
    const long steps = 2000;
    const Scene scene = bench::resting_balls(law, balls, steps * dt);
    dem::Options opt;
    opt.method = scheme;
    opt.dt = dt;
    opt.record_trajectory = false;
    Result r;
    try {
        for (auto _ : state) {
            r = dem::run(scene, opt);
            benchmark::DoNotOptimize(r.cost.steps);
        }
    } catch (const NumericalError& e) {
        // reported, not fatal to the other benchmarks
        state.SkipWithError(e.what());
        return;
    }
    if (r.episodes.size() != static_cast<std::size_t>(balls)) state.SkipWithError("left contact");
    const double per = static_cast<double>(r.cost.steps) * balls;
    state.counters["per_contact_step"] = benchmark::Counter(
        per, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
    state.counters["evals_per_step"] =
        static_cast<double>(r.cost.rhs_evals) / static_cast<double>(r.cost.steps);
    state.counters["jacobians_per_step"] =
        static_cast<double>(r.cost.jacobian_evals) / static_cast<double>(r.cost.steps);
}

// ---- zhang_whiten_1 ----------------------------------------------------
Scene zw1() {
    return read_scene(std::string(DEMLAB_SOURCE_DIR) + "/data/scenes/zhang_whiten_1.toml");
}
constexpr double zw_dt = 1e-4;

struct Samples {
    std::vector<double> y, vy;
};

// The minimal loop: ball A's height y over the floor y = 0 (x in [0, 30]),
// Tsuji law, velocity Verlet with the predicted velocity in the force.
Samples hand_loop(const Scene& s) {
    const Body& A = s.bodies[0];
    const Tsuji law = std::get<Tsuji>(s.contacts[0].law);
    const double m = s.contacts[0].m_eff, inv_m = 1.0 / A.mass, r = A.radius, g = s.gravity.y();
    const double x = A.x.x();
    const bool over_floor = std::abs(x - 15.0) <= 15.0;
    const long n = static_cast<long>(std::ceil(s.end_time / zw_dt - 1e-9));
    const long every = static_cast<long>(std::llround(s.sample_dt / zw_dt));
    auto accel = [&](double y, double vy) {
        const double ov = r - y;
        double a = g;
        if (ov > 0 && over_floor) a += law.force(ov, -vy, m) * inv_m;
        return a;
    };
    Samples out;
    double y = A.x.y(), vy = A.v.y();
    double a = accel(y, vy);
    out.y.push_back(y);
    out.vy.push_back(vy);
    for (long i = 1; i <= n; ++i) {
        vy += 0.5 * zw_dt * a;
        y += zw_dt * vy;
        a = accel(y, vy + 0.5 * zw_dt * a);
        vy += 0.5 * zw_dt * a;
        if (i % every == 0) {
            out.y.push_back(y);
            out.vy.push_back(vy);
        }
    }
    return out;
}

// The same loop on D-vectors (D = 2: the scene's own dimension; D = 3: the
// engine's storage), with the wall's kinematics as the engine computes them
// (distance along the normal, in-plane extent test): how much of the
// engine's gap to hand_loop is the dimension and the general wall, not the
// engine's machinery.
template <class V>
Samples hand_loop_nd(const Scene& s) {
    const Body& A = s.bodies[0];
    const Wall& W = s.walls[0];
    const Tsuji law = std::get<Tsuji>(s.contacts[0].law);
    const double m = s.contacts[0].m_eff, inv_m = 1.0 / A.mass, r = A.radius;
    const double hw2 = W.half_width * W.half_width;
    constexpr int D = V::RowsAtCompileTime;
    const V g = s.gravity.head<D>(), p = W.point.head<D>(), nrm = W.normal.head<D>();
    const long n = static_cast<long>(std::ceil(s.end_time / zw_dt - 1e-9));
    const long every = static_cast<long>(std::llround(s.sample_dt / zw_dt));
    auto accel = [&](const V& x, const V& v) {
        const V d = x - p;
        const double dist = d.dot(nrm), ov = r - dist;
        V a = g;
        if (ov > 0 && (d - dist * nrm).squaredNorm() <= hw2)
            a += (law.force(ov, -v.dot(nrm), m) * inv_m) * nrm;
        return a;
    };
    Samples out;
    V x = A.x.head<D>(), v = A.v.head<D>();
    V a = accel(x, v);
    out.y.push_back(x.y());
    out.vy.push_back(v.y());
    for (long i = 1; i <= n; ++i) {
        v += (0.5 * zw_dt) * a;
        x += zw_dt * v;
        a = accel(x, v + (0.5 * zw_dt) * a);
        v += (0.5 * zw_dt) * a;
        if (i % every == 0) {
            out.y.push_back(x.y());
            out.vy.push_back(v.y());
        }
    }
    return out;
}
Result engine_run(const Scene& s) {
    dem::Options opt;
    opt.method = "verlet";
    opt.dt = zw_dt;
    return dem::run(s, opt);
}

void BM_zw1_engine_verlet(benchmark::State& state) {
    const Scene s = zw1();
    for (auto _ : state) {
        Result r = engine_run(s);
        benchmark::DoNotOptimize(r.trajectory.x.data());
    }
}

void BM_zw1_hand_loop(benchmark::State& state) {
    const Scene s = zw1();
    for (auto _ : state) {
        Samples h = hand_loop(s);
        benchmark::DoNotOptimize(h.y.data());
    }
}

template <class V>
void BM_zw1_hand_loop_nd(benchmark::State& state) {
    const Scene s = zw1();
    for (auto _ : state) {
        Samples h = hand_loop_nd<V>(s);
        benchmark::DoNotOptimize(h.y.data());
    }
}

void BM_zw1_ratio(benchmark::State& state) {
    const Scene s = zw1();
    double engine = 0, hand = 0, diff = 0;
    using clock = std::chrono::steady_clock;
    for (auto _ : state) {
        auto t0 = clock::now();
        Result r = engine_run(s);
        auto t1 = clock::now();
        Samples h = hand_loop(s);
        auto t2 = clock::now();
        engine += std::chrono::duration<double>(t1 - t0).count();
        hand += std::chrono::duration<double>(t2 - t1).count();
        const std::size_t n = std::min(h.y.size(), r.trajectory.samples());
        for (std::size_t i = 0; i < n; ++i)
            diff = std::max(diff, std::abs(r.trajectory.pos(i, 0).y() - h.y[i]));
        if (h.y.size() != r.trajectory.samples()) diff = INFINITY;
    }
    state.counters["ratio"] = engine / hand;
    state.counters["engine_s"] = engine / static_cast<double>(state.iterations());
    state.counters["hand_s"] = hand / static_cast<double>(state.iterations());
    state.counters["max_diff"] = diff;
}

// Registered from main: dem::schemes() is initialised dynamically in another
// translation unit, so it must not be read during static initialisation.
void register_all() {
    for (const auto& s : dem::schemes())
        for (const auto& l : laws)
            benchmark::RegisterBenchmark(
                ("BM_contact_step/" + std::string(s.name) + "/" + std::string(law_name(l))).c_str(),
                [name = std::string(s.name), law = l](benchmark::State& st) {
                    BM_contact_step(st, name, law);
                })
                ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("BM_zw1_engine_verlet", BM_zw1_engine_verlet)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("BM_zw1_hand_loop", BM_zw1_hand_loop)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("BM_zw1_hand_loop_2d", BM_zw1_hand_loop_nd<Eigen::Vector2d>)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("BM_zw1_hand_loop_3d", BM_zw1_hand_loop_nd<Eigen::Vector3d>)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("BM_zw1_ratio", BM_zw1_ratio)
        ->Unit(benchmark::kMillisecond)
        ->Repetitions(5)
        ->ReportAggregatesOnly(false);
}

} // namespace

int main(int argc, char** argv) {
    register_all();
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
