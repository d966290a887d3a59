// Cost of the table method (Zhang & Whiten 1998), measured side by side:
//
// 1. BM_build_motion/<accuracy>, BM_build_curve: building the example-1
//    contact's tables (tsuji k = 2000, a = 0.4, m = 40 kg, step 0.01 s,
//    v_max 17 m/s) in memory; one iteration each ("integrations" counter).
// 2. BM_contact_step/<method>: 8 balls resting on a floor under gravity with
//    the example-1 law (every step of every pair is a contact step), dt 1e-3
//    s: time per contact-step for table, table-curve, table-strang beside
//    verlet and rk4 (tables built before the timing), and verlet-hertz:
//    verlet on the same scene with the undamped Hertz law k x^1.5 (a `pow`
//    per force), the cost the table contact-step is to stay under.
// 4. BM_lookup/<search|index>: one motion-table lookup of the example-1
//    table at 4096 random states of its contact grid (the coverage test,
//    then the interpolation where covered), "search": table::table_covers
//    and table::interpolate as the stepper used them before (separate dv,
//    dx arrays, the coverage by powers and a loop over the strip rows),
//    "index": table::MotionIndex (interleaved pairs, one threshold per rate
//    stencil). Both give the same bits (tests/dem/test_table_index.cpp).
// 3. BM_equal_accuracy/<example>/<table>/<classic>: the table method and a
//    classic scheme at steps of about equal accuracy (from `demlab study
//    zhang-whiten`), both timed inside every iteration; counters: "ratio" =
//    classic / table run time, and both errors against the reference
//    ("err_table", "err_classic", max |x - x_ref| in m; example 2 before
//    its multiple contact) so the equality is visible.
#include "bench_scenes.hpp"
#include "common/scene.hpp"
#include "common/score.hpp"
#include "common/table_index.hpp"
#include "dem/engine.hpp"
#include "reference/solver.hpp"
#include "reference/table_builder.hpp"
#include "reference/table_cache.hpp"
#include "studies/tables_for.hpp"
#include "studies/zhang_whiten.hpp"

#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

using namespace demlab;

namespace {

const Law zw_law = Tsuji{2000, 0.4, EndRule::overlap};

void BM_build_motion(benchmark::State& state, double accuracy) {
    reference::MotionSpec spec;
    spec.law = zw_law;
    spec.m_eff = 40;
    spec.dt = 0.01;
    spec.v_max = 17.1;
    spec.accuracy = accuracy;
    table::MotionTable t;
    for (auto _ : state)
        t = reference::build_motion_table(spec);
    state.counters["integrations"] = static_cast<double>(t.integrations);
    state.counters["achieved"] = t.accuracy();
}

void BM_build_curve(benchmark::State& state) {
    table::Curve c;
    for (auto _ : state)
        c = reference::build_curve(zw_law, 40);
    state.counters["samples"] = static_cast<double>(c.t.size());
}

std::shared_ptr<const table::TableSet> tables(const Scene& scene, const std::string& method,
                                              double dt) {
    reference::TablePlan plan;
    plan.verbose = false;
    return studies::tables_for(scene, method, dt, plan);
}

void BM_contact_step(benchmark::State& state, const std::string& name) {
    const int balls = 8;
    const double dt = 1e-3;
    const long steps = 2000;
    const bool hertz = name == "verlet-hertz";
    const std::string method = hertz ? "verlet" : name;
    const Law law = hertz ? Law(Hertz{2000, EndRule::overlap}) : zw_law;
    const Scene scene = bench::resting_balls(law, balls, steps * dt);
    dem::Options opt;
    opt.method = method;
    opt.dt = dt;
    opt.record_trajectory = false;
    opt.tables = tables(scene, method, dt);
    Result r;
    for (auto _ : state) {
        r = dem::run(scene, opt);
        benchmark::DoNotOptimize(r.cost.steps);
    }
    if (r.episodes.size() != static_cast<std::size_t>(balls)) state.SkipWithError("left contact");
    state.counters["per_contact_step"] = benchmark::Counter(
        static_cast<double>(r.cost.steps) * balls,
        benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

enum class Lookup { search, index };

void BM_lookup(benchmark::State& state, Lookup how) {
    reference::MotionSpec spec;
    spec.law = zw_law;
    spec.m_eff = 40;
    spec.dt = 0.01;
    spec.v_max = 17.1;
    spec.accuracy = 1e-3;
    static const table::MotionTable t = reference::build_motion_table(spec);
    const table::MotionIndex ix(t);
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> ux(0.0, 1.0), uv(-1.0, 1.0);
    std::vector<double> xs(4096), vs(4096);
    for (std::size_t i = 0; i < xs.size(); ++i)
        xs[i] = t.x_max * ux(rng), vs[i] = t.v_max * uv(rng);
    long covered = 0;
    for (auto _ : state) {
        double sum = 0;
        covered = 0;
        for (std::size_t i = 0; i < xs.size(); ++i) {
            table::Increment r{};
            if (how == Lookup::search) {
                if (table::table_covers(t, xs[i], vs[i]))
                    r = table::interpolate(t.contact, xs[i], vs[i]), ++covered;
            } else if (ix.inside(xs[i], vs[i])) {
                const table::GridCell c = ix.contact().cell(xs[i], vs[i]);
                if (ix.covered(c)) r = ix.contact().interpolate(c), ++covered;
            }
            sum += r.dv + r.dx;
        }
        benchmark::DoNotOptimize(sum);
    }
    state.counters["covered"] = static_cast<double>(covered) / static_cast<double>(xs.size());
    state.counters["per_lookup"] = benchmark::Counter(
        static_cast<double>(xs.size()),
        benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

struct Pair {
    int example;
    std::string table_method;
    double table_dt;
    std::string classic;
    double classic_dt;
};

double error_of(const Result& run, const Result& ref) {
    const double t_multi = studies::zw::first_multiple_contact(ref);
    const std::vector<double> e = studies::zw::error_series(run, ref);
    double m = 0;
    for (std::size_t s = 0; s < e.size(); ++s)
        if (!(run.trajectory.t[s] >= t_multi)) m = std::max(m, e[s]);
    return m;
}

void BM_equal_accuracy(benchmark::State& state, const Pair& p) {
    const Scene scene = read_scene(std::string(DEMLAB_SOURCE_DIR) + "/data/scenes/zhang_whiten_" +
                                   std::to_string(p.example) + ".toml");
    const Result ref = reference::solve(scene, reference::Options{});
    dem::Options t, c;
    t.method = p.table_method;
    t.dt = p.table_dt;
    t.tables = tables(scene, p.table_method, p.table_dt);
    c.method = p.classic;
    c.dt = p.classic_dt;
    using clock = std::chrono::steady_clock;
    double t_table = 0, t_classic = 0;
    Result rt, rc;
    for (auto _ : state) {
        auto a = clock::now();
        rt = dem::run(scene, t);
        auto b = clock::now();
        rc = dem::run(scene, c);
        auto e = clock::now();
        t_table += std::chrono::duration<double>(b - a).count();
        t_classic += std::chrono::duration<double>(e - b).count();
    }
    state.counters["ratio"] = t_classic / t_table;
    state.counters["table_s"] = t_table / static_cast<double>(state.iterations());
    state.counters["classic_s"] = t_classic / static_cast<double>(state.iterations());
    state.counters["err_table"] = error_of(rt, ref);
    state.counters["err_classic"] = error_of(rc, ref);
}

// Pairs of about equal error found by `demlab study zhang-whiten` (runs.csv).
const Pair pairs[] = {
    {1, "table", 0.01, "fe", 1e-4},            // the paper's pair: 0.0142 m and 0.0149 m
    {1, "table", 0.01, "rk4", 0.01},           // the best classic at that error: 0.0061 m
    {1, "table-strang", 0.01, "verlet", 1e-4}, // 1.5e-4 m and 9.0e-5 m
    {2, "table", 0.001, "verlet", 1e-4},       // 0.0043 m and 0.0049 m
    {2, "table-strang", 0.001, "rk4", 2e-6},   // 1.1e-5 m and 2.0e-5 m
};

std::string fmt_name(const Pair& p) {
    auto g = [](double x) {
        char b[32];
        std::snprintf(b, sizeof b, "%g", x);
        return std::string(b);
    };
    return "BM_equal_accuracy/zw" + std::to_string(p.example) + "/" + p.table_method + "@" +
           g(p.table_dt) + "/" + p.classic + "@" + g(p.classic_dt);
}

void register_all() {
    for (double acc : {1e-3, 1e-4})
        benchmark::RegisterBenchmark(("BM_build_motion/" + std::to_string(acc)).c_str(),
                                     [acc](benchmark::State& st) { BM_build_motion(st, acc); })
            ->Iterations(1)
            ->Unit(benchmark::kSecond);
    benchmark::RegisterBenchmark("BM_build_curve", BM_build_curve)->Unit(benchmark::kMillisecond);
    for (const char* m : {"table", "table-curve", "table-strang", "verlet", "verlet-hertz", "rk4"})
        benchmark::RegisterBenchmark(
            ("BM_contact_step/" + std::string(m)).c_str(),
            [name = std::string(m)](benchmark::State& st) { BM_contact_step(st, name); })
            ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("BM_lookup/search",
                                 [](benchmark::State& st) { BM_lookup(st, Lookup::search); });
    benchmark::RegisterBenchmark("BM_lookup/index",
                                 [](benchmark::State& st) { BM_lookup(st, Lookup::index); });
    for (const Pair& p : pairs)
        benchmark::RegisterBenchmark(fmt_name(p).c_str(), [p](benchmark::State& st) {
            BM_equal_accuracy(st, p);
        })->Unit(benchmark::kMillisecond);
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
