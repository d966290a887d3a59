// Cost of the neighbour search (docs/many-body.md, "Neighbour search").
//
// The bed: N spheres placed at random without overlap (common/fill, volume
// fraction 0.25 in a cube), then every position pulled towards the centre by
// 0.85 (fraction 0.41), so that neighbours overlap as in a loaded bed. Mono:
// r = 1 mm; polydisperse: r uniform in [0.1, 1] mm (ratio 10). Skin 0.1 mean
// diameter. Non-periodic box around the bed.
//
// BM_build/<bed>/N: a full list build. Counters: per_body (time per body,
//   seconds, shown with an SI prefix), candidates_per_body, contacts_per_body
//   (pairs that overlap), candidates_per_contact, checks_per_body (distance
//   tests), list_bytes_per_body (the list itself), bytes_per_body (all the
//   search holds: list and buffers).
// BM_build_single_level/poly/N: the same with one grid level (cells sized
//   for the largest pair), to show what the levels save.
// BM_displacement/N: the rebuild check over N bodies (per_body).
// BM_fill_random/N, BM_fill_lattice/N: common/fill at volume fraction 0.25
//   (per_body).
// BM_vtp/N: one .vtp file's bytes in memory (per_body, bytes_per_body).
#include "common/fill.hpp"
#include "common/vtk.hpp"
#include "dem/neighbour.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <tuple>
#include <vector>

using namespace demlab;

namespace {

struct Bed {
    std::vector<double> x, y, z, r;
    dem::SpheresView view() const { return {x, y, z, r}; }
    double skin = 0;
};

enum class Kind { mono, poly, bimodal };

FillSpec fill_spec(long long n, double rmin, double rmax, double mean_r3, double fraction) {
    FillSpec s;
    s.prefix = "p";
    s.count = n;
    s.region_min = Vec3::Zero();
    s.region_max = Vec3::Constant(
        std::cbrt(static_cast<double>(n) * 4.0 / 3.0 * std::numbers::pi * mean_r3 / fraction));
    s.arrangement = Arrangement::random;
    s.radius_min = rmin;
    s.radius_max = rmax;
    s.density = 2500;
    s.seed = 1;
    return s;
}

Bed make_bed(long long n, Kind kind, bool sorted) {
    const double rmax = 1e-3, rmin = kind == Kind::mono ? rmax : rmax / 10;
    std::vector<Body> bodies;
    if (kind == Kind::bimodal) {
        // Equal volumes of large and small: 1000 small per large sphere. The
        // small are placed first over the whole region, then those a large
        // one overlaps are dropped.
        const long long large = std::max(1LL, n / 1001);
        FillSpec s = fill_spec(n - large, rmin, rmin, rmin * rmin * rmin, 0.125);
        FillSpec l = s;
        l.count = large, l.radius_min = l.radius_max = rmax, l.seed = 2;
        const auto small = fill_bodies(s);
        bodies = fill_bodies(l);
        for (const Body& b : small) {
            bool free = true;
            for (long long k = 0; k < large && free; ++k)
                free = (b.x - bodies[static_cast<std::size_t>(k)].x).norm() >= b.radius + rmax;
            if (free) bodies.push_back(b);
        }
    } else {
        // Mean r^3 of r uniform in [rmin, rmax]: (rmax^4 - rmin^4) / (4 (rmax - rmin)).
        const double mean_r3 = kind == Kind::mono
                                   ? rmax * rmax * rmax
                                   : (std::pow(rmax, 4) - std::pow(rmin, 4)) / (4 * (rmax - rmin));
        bodies = fill_bodies(fill_spec(n, rmin, rmax, mean_r3, 0.25));
    }
    Bed b;
    Vec3 c = Vec3::Zero();
    for (const Body& body : bodies)
        c += body.x / static_cast<double>(bodies.size());
    for (const Body& body : bodies) {
        b.x.push_back(c[0] + 0.85 * (body.x[0] - c[0]));
        b.y.push_back(c[1] + 0.85 * (body.x[1] - c[1]));
        b.z.push_back(c[2] + 0.85 * (body.x[2] - c[2]));
        b.r.push_back(body.radius);
    }
    b.skin = kind == Kind::bimodal ? 0.2 * rmin : 0.1 * (rmin + rmax); // 0.1 mean diameter
    if (sorted) {
        const auto order = dem::locality_order(b.view(), 3, 2 * rmax);
        Bed s = b;
        for (std::size_t k = 0; k < order.size(); ++k) {
            const auto o = static_cast<std::size_t>(order[k]);
            s.x[k] = b.x[o], s.y[k] = b.y[o], s.z[k] = b.z[o], s.r[k] = b.r[o];
        }
        return s;
    }
    return b;
}

const Bed& bed(long long n, Kind kind, bool sorted) {
    static std::vector<std::tuple<long long, Kind, bool, Bed>> cache;
    for (const auto& [cn, ck, cs, b] : cache)
        if (cn == n && ck == kind && cs == sorted) return b;
    cache.emplace_back(n, kind, sorted, make_bed(n, kind, sorted));
    return std::get<3>(cache.back());
}

void run_build(benchmark::State& state, Kind kind, bool sorted, int levels) {
    const Bed& b = bed(state.range(0), kind, sorted);
    const double nb = static_cast<double>(b.r.size());
    dem::NeighbourSettings set;
    set.skin = b.skin;
    set.max_levels = levels;
    set.box = dem::Box{};
    set.box->max =
        Vec3(*std::max_element(b.x.begin(), b.x.end()), *std::max_element(b.y.begin(), b.y.end()),
             *std::max_element(b.z.begin(), b.z.end()));
    set.box->min =
        Vec3(*std::min_element(b.x.begin(), b.x.end()), *std::min_element(b.y.begin(), b.y.end()),
             *std::min_element(b.z.begin(), b.z.end()));
    dem::NeighbourSearch search(set);
    for (auto _ : state)
        benchmark::DoNotOptimize(search.build(b.view()).data());
    std::size_t contacts = 0;
    for (const auto& c : search.pairs()) {
        const auto i = static_cast<std::size_t>(c.i), j = static_cast<std::size_t>(c.j);
        const double dx = b.x[j] - b.x[i], dy = b.y[j] - b.y[i], dz = b.z[j] - b.z[i];
        if (std::sqrt(dx * dx + dy * dy + dz * dz) < b.r[i] + b.r[j]) ++contacts;
    }
    const double cand = static_cast<double>(search.pairs().size());
    state.counters["per_body"] = benchmark::Counter(
        nb, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
    state.counters["bodies"] = nb;
    state.counters["levels"] = search.stats().levels;
    state.counters["candidates_per_body"] = cand / nb;
    state.counters["contacts_per_body"] = static_cast<double>(contacts) / nb;
    state.counters["candidates_per_contact"] = cand / static_cast<double>(contacts);
    state.counters["checks_per_body"] = static_cast<double>(search.stats().distance_checks) / nb;
    state.counters["list_bytes_per_body"] = cand * dem::candidate_bytes / nb;
    state.counters["bytes_per_body"] = static_cast<double>(search.bytes()) / nb;
}

void BM_build_mono(benchmark::State& state) {
    run_build(state, Kind::mono, false, 8);
}
void BM_build_mono_sorted(benchmark::State& state) {
    run_build(state, Kind::mono, true, 8);
}
void BM_build_poly(benchmark::State& state) {
    run_build(state, Kind::poly, false, 8);
}
void BM_build_poly_single(benchmark::State& state) {
    run_build(state, Kind::poly, false, 1);
}
void BM_build_bimodal(benchmark::State& state) {
    run_build(state, Kind::bimodal, false, 8);
}
void BM_build_bimodal_single(benchmark::State& state) {
    run_build(state, Kind::bimodal, false, 1);
}

void BM_displacement(benchmark::State& state) {
    const long long n = state.range(0);
    const Bed& b = bed(n, Kind::mono, true);
    std::vector<double> x0 = b.x, y0 = b.y, z0 = b.z;
    for (auto& v : x0)
        v += 1e-5;
    bool rebuild = false;
    for (auto _ : state) {
        rebuild = dem::needs_rebuild(b.view(), x0, y0, z0, b.skin);
        benchmark::DoNotOptimize(rebuild);
    }
    state.counters["per_body"] =
        benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate |
                                                       benchmark::Counter::kInvert);
}

void BM_fill(benchmark::State& state, Arrangement a) {
    const long long n = state.range(0);
    FillSpec s = fill_spec(n, 1e-3, 1e-3, 1e-9, 0.25);
    s.arrangement = a;
    for (auto _ : state)
        benchmark::DoNotOptimize(fill_bodies(s).data());
    state.counters["per_body"] =
        benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate |
                                                       benchmark::Counter::kInvert);
}
void BM_fill_random(benchmark::State& state) {
    BM_fill(state, Arrangement::random);
}
void BM_fill_lattice(benchmark::State& state) {
    BM_fill(state, Arrangement::lattice);
}

void BM_vtp(benchmark::State& state) {
    const Bed& b = bed(state.range(0), Kind::mono, true);
    std::vector<Vec3> x, v(b.r.size(), Vec3(0.1, 0.2, 0.3));
    for (std::size_t i = 0; i < b.r.size(); ++i)
        x.emplace_back(b.x[i], b.y[i], b.z[i]);
    std::size_t bytes = 0;
    for (auto _ : state) {
        const std::string f = vtp_file({0.5, x, v, b.r});
        bytes = f.size();
        benchmark::DoNotOptimize(f.data());
    }
    state.counters["per_body"] = benchmark::Counter(static_cast<double>(b.r.size()),
                                                    benchmark::Counter::kIsIterationInvariantRate |
                                                        benchmark::Counter::kInvert);
    state.counters["bytes_per_body"] = static_cast<double>(bytes) / static_cast<double>(b.r.size());
}

} // namespace

BENCHMARK(BM_build_mono)->Name("BM_build/mono")->Arg(1000)->Arg(10000)->Arg(100000);
BENCHMARK(BM_build_mono_sorted)->Name("BM_build/mono_sorted")->Arg(1000)->Arg(10000)->Arg(100000);
BENCHMARK(BM_build_poly)->Name("BM_build/poly10")->Arg(10000);
BENCHMARK(BM_build_poly_single)->Name("BM_build_single_level/poly10")->Arg(10000);
BENCHMARK(BM_build_bimodal)->Name("BM_build/bimodal10")->Arg(10000);
BENCHMARK(BM_build_bimodal_single)->Name("BM_build_single_level/bimodal10")->Arg(10000);
BENCHMARK(BM_displacement)->Arg(10000)->Arg(100000);
BENCHMARK(BM_fill_random)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_fill_lattice)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_vtp)->Arg(100000)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
