// Throughput of the many-body engine (docs/many-body.md, "The engine").
//
// The bed: N spheres, r = 1 mm, density 2500 kg/m^3, on a simple cubic
// lattice (common/fill, spacing 2 r (1 + 5e-7)) ten layers deep in a box
// periodic in x and y, on a floor, under gravity, with velocities uniform in
// +-0.1 m/s per component; tsuji contacts (Y = 5e7 Pa, nu = 0.3, e = 0.9,
// docs/peers.md), dt = 2.142374431e-6 s (t_c / 50 of a pair at 1 m/s) and
// skin 0.1 mm, as scripts/peers/bed_throughput.py runs LIGGGHTS. Each
// benchmark first settles the bed for 0.05 s (not timed; the driver's
// default), then times `steps` steps from there: LIGGGHTS's timed phase.
//
// BM_bed/N/threads: counters particle_steps_per_s, ns_per_particle_step,
//   bytes_per_body (engine and neighbour search), contacts_per_body
//   (touching pairs per body at the end), rebuild share (neighbour_s /
//   wall_s).
// BM_bed_no_walls/N: the same bed without the floor rule (bodies fall
//   freely: the engine pays nothing for walls it does not have).
// BM_bed_friction/N/threads: the bed with friction 0.5 and Mindlin springs
//   as LIGGGHTS's `model hertz tangential history` derives them from the
//   same material (kt = 8 G* sqrt(R*), damping 2 sqrt(5/6) |beta|), side
//   by side with BM_bed: the price of friction and rotation; labelled with
//   the pair loop's kernel (dem/granular_friction_simd.hpp).
// BM_bed_friction_scalar/N/1: BM_bed_friction on the scalar pair loop.
// BM_bed_table/N/M: the settled bed (one thread) with method M = 0 verlet,
//   1 table, 2 table-strang, side by side (docs/table-method.md, "Many
//   bodies"); the tables come from the cache build/tables (run from the
//   source folder; a missing table is built before the timing).
#include "common/fill.hpp"
#include "dem/granular.hpp"
#include "dem/granular_friction_simd.hpp"
#include "studies/tables_for.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

using namespace demlab;

namespace {

constexpr double dt = 2.142374431e-6;
constexpr double R = 1e-3, rho = 2500, Y = 5e7, nu = 0.3, e_rest = 0.9;

double tsuji_a() {
    const double l = std::log(e_rest);
    return -std::sqrt(5.0) * l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
}
double hertz_k(double r_eff) {
    const double e_star = Y / (2 * (1 - nu * nu));
    return 4.0 / 3.0 * e_star * std::sqrt(r_eff);
}
Friction friction(double r_eff, bool on) {
    Friction f;
    if (!on) return f;
    const double g_star = Y / (2 * (1 + nu)) / (2 * (2 - nu)); // 1/G* = 2 (2-nu)(1+nu)/Y x 2
    const double l = std::log(e_rest);
    f.mu = 0.5;
    f.model = Tangential::mindlin;
    f.kt = 8 * g_star * std::sqrt(r_eff);
    f.damping =
        2 * std::sqrt(5.0 / 6.0) * -l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
    return f;
}

Scene bed(long long n, bool floor, bool fric = false) {
    const int layers = 10;
    const long long per_layer = (n + layers - 1) / layers;
    const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(per_layer))));
    const double a = 2 * R * (1 + 0.5e-6);
    const double lx = side * a;
    FillSpec f;
    f.prefix = "p";
    f.count = n;
    f.region_min = Vec3::Zero();
    f.region_max = Vec3(lx, lx, (layers + 1) * a);
    f.arrangement = Arrangement::lattice;
    f.radius_min = f.radius_max = R;
    f.density = rho;
    f.velocity_spread = 0.1;
    f.seed = 3;
    Scene s;
    s.name = "bench-bed";
    s.source = "bench bed (built in code)";
    s.bodies = fill_bodies(f);
    s.gravity = Vec3(0, 0, -9.81);
    s.box = Box{Vec3::Zero(), Vec3(lx, lx, (layers + 3) * a), {true, true, false}};
    s.detected = true;
    ContactRule pairs;
    pairs.law = Tsuji{.k = hertz_k(R / 2), .a = tsuji_a()};
    pairs.friction = friction(R / 2, fric);
    pairs.where = "bench";
    s.rules.push_back(pairs);
    Wall w;
    w.id = "floor";
    w.point = Vec3::Zero();
    w.normal = Vec3::UnitZ();
    s.walls.push_back(w);
    if (floor) {
        ContactRule wall = pairs;
        wall.kind = ContactRule::Kind::bodies_with_wall;
        wall.wall = 0;
        wall.law = Tsuji{.k = hertz_k(R), .a = tsuji_a()};
        wall.friction = friction(R, fric);
        s.rules.push_back(wall);
    }
    return s;
}

// The settled state (x, v, w of every body, bit for bit) cached in the folder
// DEMLAB_BENCH_SETTLED names, when it is set: a 10^5 bed's settle takes
// minutes, its timed steps seconds. Unset (the default, and CI), every run
// settles its own bed. The cache is the user's: a change of the engine's
// bits needs a fresh folder. DEMLAB_BENCH_STEPS, when set, replaces the
// timed steps (1000 at 10^5, else 5000): many short runs side by side
// (scripts/bench_ab.py) on a machine whose speed drifts.
std::string settle_cache(long long n, bool floor, double settle, bool fric) {
    const char* dir = std::getenv("DEMLAB_BENCH_SETTLED");
    if (!dir || !*dir) return {};
    char name[160];
    std::snprintf(name, sizeof name, "/bed_%lld_%d_%d_%a_%a.bin", n, floor ? 1 : 0, fric ? 1 : 0,
                  settle, dt);
    return std::string(dir) + name;
}

bool load_settled(const std::string& path, Scene& s) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return false;
    std::vector<double> v(9 * s.bodies.size());
    in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(8 * v.size()));
    if (in.gcount() != static_cast<std::streamsize>(8 * v.size()) || in.peek() != EOF) return false;
    for (std::size_t k = 0; k < s.bodies.size(); ++k) {
        const double* q = v.data() + 9 * k;
        s.bodies[k].x = Vec3(q[0], q[1], q[2]);
        s.bodies[k].v = Vec3(q[3], q[4], q[5]);
        s.bodies[k].w = Vec3(q[6], q[7], q[8]);
    }
    return true;
}

void save_settled(const std::string& path, const Scene& s) {
    std::vector<double> v;
    for (const Body& b : s.bodies)
        for (const Vec3& q : {b.x, b.v, b.w})
            v.insert(v.end(), {q.x(), q.y(), q.z()});
    const std::string part = path + ".part";
    {
        std::ofstream out(part, std::ios::binary);
        out.write(reinterpret_cast<const char*>(v.data()),
                  static_cast<std::streamsize>(8 * v.size()));
        if (!out) return;
    }
    std::rename(part.c_str(), path.c_str());
}

// The bed after `settle` seconds: a new scene starting from that state.
Scene settled(long long n, bool floor, double settle, int threads, bool fric) {
    Scene s = bed(n, floor, fric);
    const std::string cache = settle_cache(n, floor, settle, fric);
    if (!cache.empty() && load_settled(cache, s)) return s;
    s.end_time = settle;
    s.sample_dt = settle;
    dem::ManyOptions o;
    o.dt = dt;
    o.skin = 1e-4;
    o.threads = threads;
    dem::run_many(s, o, [&](const dem::ManySample& m) {
        if (m.step == 0) return;
        for (std::size_t k = 0; k < m.id.size(); ++k) {
            Body& b = s.bodies[static_cast<std::size_t>(m.id[k])];
            b.x = Vec3(m.x[k], m.y[k], m.z[k]);
            b.v = Vec3(m.vx[k], m.vy[k], m.vz[k]);
            if (!m.wx.empty()) b.w = Vec3(m.wx[k], m.wy[k], m.wz[k]);
        }
    });
    if (!cache.empty()) save_settled(cache, s);
    return s;
}

void run_bed(benchmark::State& state, bool floor, bool fric = false, const std::string& method = "",
             int one = 0) {
    const long long n = state.range(0);
    const int threads = method.empty() ? static_cast<int>(state.range(1)) : one;
    long steps = n >= 100000 ? 1000 : 5000;
    if (const char* k = std::getenv("DEMLAB_BENCH_STEPS"); k && std::atol(k) > 0)
        steps = std::atol(k); // shorter timed runs, for many of them side by side
    Scene s = settled(n, floor, floor ? 0.05 : dt, threads, fric);
    s.end_time = static_cast<double>(steps) * dt;
    s.sample_dt = s.end_time;
    dem::ManyOptions o;
    o.dt = dt;
    o.skin = 1e-4;
    o.threads = threads;
    if (!method.empty()) {
        o.method = method;
        reference::TablePlan plan;
        plan.verbose = false;
        o.tables = studies::many_tables_for(s, method, dt, plan);
    }
    dem::ManyResult r;
    long contacts = 0;
    for (auto _ : state) {
        r = dem::run_many(s, o, [&](const dem::ManySample& m) { contacts = m.energy.contacts; });
        state.SetIterationTime(r.result.cost.wall_s);
    }
    const double ps = static_cast<double>(n) * static_cast<double>(steps);
    state.counters["particle_steps_per_s"] = r.particle_steps_per_s;
    state.counters["ns_per_particle_step"] = 1e9 * r.result.cost.wall_s / ps;
    state.counters["bytes_per_body"] = static_cast<double>(r.bytes) / static_cast<double>(n);
    state.counters["contacts_per_body"] = static_cast<double>(contacts) / static_cast<double>(n);
    state.counters["neighbour_share"] = r.neighbour_s / r.result.cost.wall_s;
    state.counters["rebuilds"] = static_cast<double>(r.rebuilds);
    if (!method.empty()) // the table methods' curve fallback, per particle-step
        state.counters["curve_per_particle_step"] = static_cast<double>(r.table_curve) / ps;
}

void BM_bed(benchmark::State& state) {
    run_bed(state, true);
}
void BM_bed_no_walls(benchmark::State& state) {
    run_bed(state, false);
}
void BM_bed_friction(benchmark::State& state) {
    state.SetLabel(dem::friction_kernel_name(dem::pick_friction_kernel()));
    run_bed(state, true, true);
}
// The same on the scalar loop (DEMLAB_FRICTION_KERNEL=scalar for its runs):
// the vector kernel's gain side by side, on the same bits.
void BM_bed_friction_scalar(benchmark::State& state) {
    const char* was = std::getenv("DEMLAB_FRICTION_KERNEL");
    const std::string before = was ? was : "";
    setenv("DEMLAB_FRICTION_KERNEL", "scalar", 1);
    state.SetLabel("scalar");
    run_bed(state, true, true);
    if (was)
        setenv("DEMLAB_FRICTION_KERNEL", before.c_str(), 1);
    else
        unsetenv("DEMLAB_FRICTION_KERNEL");
}
void BM_bed_table(benchmark::State& state) {
    const char* methods[] = {"verlet", "table", "table-strang"};
    state.SetLabel(methods[state.range(1)]);
    run_bed(state, true, false, methods[state.range(1)], 1);
}

} // namespace

BENCHMARK(BM_bed)
    ->ArgsProduct({{1000, 10000, 100000}, {1}})
    ->Args({1000, 2})
    ->Args({10000, 2})
    ->Args({100000, 2})
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2);
BENCHMARK(BM_bed_friction)
    ->ArgsProduct({{1000, 10000, 100000}, {1}})
    ->Args({10000, 2})
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2);
BENCHMARK(BM_bed_friction_scalar)
    ->ArgsProduct({{1000, 10000, 100000}, {1}})
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2);
BENCHMARK(BM_bed_table)
    ->ArgsProduct({{1000, 10000}, {0, 1, 2}})
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2);
BENCHMARK(BM_bed_no_walls)
    ->Args({10000, 1})
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK_MAIN();
