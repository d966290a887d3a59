// The many-body time loop (granular.hpp): kick-drift-kick steps over the
// structure-of-arrays bodies, the contact set rebuilt from the neighbour
// search when some body has moved half the skin, samples at step times.
#include "dem/granular.hpp"

#include "common/errors.hpp"
#include "common/sample_budget.hpp"
#include "dem/driver.hpp"
#include "dem/granular_setup.hpp"
#include "dem/omp.hpp"
#include "dem/schemes.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

namespace demlab::dem {
namespace {

// Episode quantities for the statistics: exact count, min and max; the
// median from a reservoir of at most 2^20 values (deterministic: a fixed
// seed, the episodes in a fixed order).
class Reservoir {
public:
    void add(double v) {
        if (!std::isfinite(v)) return;
        lo_ = std::min(lo_, v), hi_ = std::max(hi_, v);
        ++seen_;
        if (keep_.size() < cap) {
            keep_.push_back(v);
        } else {
            const std::uint64_t k = rng_() % static_cast<std::uint64_t>(seen_);
            if (k < cap) keep_[static_cast<std::size_t>(k)] = v;
        }
    }
    Spread spread() {
        if (keep_.empty()) return {};
        auto mid = keep_.begin() + static_cast<std::ptrdiff_t>(keep_.size() / 2);
        std::nth_element(keep_.begin(), mid, keep_.end());
        return {lo_, *mid, hi_};
    }

private:
    static constexpr std::size_t cap = std::size_t{1} << 20;
    std::vector<double> keep_;
    double lo_ = INFINITY, hi_ = -INFINITY;
    long seen_ = 0;
    std::mt19937_64 rng_{1};
};

// Lowest gravitational energy the free bodies can reach inside the box, or
// NaN when it is unbounded (no box, or gravity along a periodic axis).
double lowest_gravity_energy(const Scene& scene, const Bodies& B) {
    if (!scene.box || scene.gravity.isZero()) return scene.gravity.isZero() ? 0.0 : NAN;
    double per_mass = 0;
    for (int a = 0; a < 3; ++a) {
        const double g = scene.gravity[a];
        if (g == 0) continue;
        if (scene.box->periodic[static_cast<std::size_t>(a)]) return NAN;
        per_mass -= g * (g > 0 ? scene.box->max[a] : scene.box->min[a]);
    }
    double m = 0;
    for (int k = 0; k < B.nfree; ++k)
        m += B.m[static_cast<std::size_t>(k)];
    return m * per_mass;
}

template <class W, bool ForceEnd, bool Periodic>
ManyResult run_typed(const Scene& scene, const ManyOptions& opt, const SampleSink& sink,
                     const RuleTables& rt, const KickDriftKick& kdk, long nsteps) {
    using L = std::decay_t<decltype(many_law(std::declval<const W&>()))>;
    const auto clock0 = std::chrono::steady_clock::now();
    ManyResult out;
    out.threads = have_openmp ? opt.threads : 1;
    Bodies B = arrange_bodies(scene);
    ManySystem<L, ForceEnd, Periodic> sys;
    for (int r : rt.body_rules)
        sys.laws.push_back(many_law(std::get<W>(scene.rules[static_cast<std::size_t>(r)].law)));
    for (int r : rt.wall_rules)
        sys.wall_laws.push_back(
            many_law(std::get<W>(scene.rules[static_cast<std::size_t>(r)].law)));
    sys.walls = wall_arrays(scene);
    sys.g = scene.gravity;
    sys.threads = opt.threads;
    const bool index = opt.threads > 1;

    const double skin = skin_of(scene, opt);
    NeighbourSettings ns;
    ns.dimension = scene.dimension;
    ns.skin = skin;
    ns.box = scene.box;
    if (opt.max_memory > 0) ns.memory_budget = static_cast<std::size_t>(opt.max_memory);
    NeighbourSearch search(ns);
    ContactLayer C;
    std::vector<double> x0, y0, z0;
    const auto rebuild = [&](double t) {
        const auto c0 = std::chrono::steady_clock::now();
        wrap_and_check(scene, B, t, true);
        rebuild_contacts(scene, rt, search, B, skin, C, index);
        x0 = B.x, y0 = B.y, z0 = B.z;
        ++out.rebuilds;
        out.neighbour_s +=
            std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count();
    };
    rebuild(0.0);
    out.rebuilds = 0; // the first build is not a rebuild

    const double dt = opt.dt;
    EvalContext e{&B, B.vx.data(), B.vy.data(), B.vz.data(), 0.0, dt};
    if (scene.box) {
        const Vec3 len = scene.box->max - scene.box->min;
        e.lx = len.x(), e.ly = len.y(), e.lz = len.z();
    }

    Reservoir impact, restitution, overlap;
    const auto record = [&](const Ended& x) {
        const double rest = x.impact > 0 ? x.rebound / x.impact : NAN;
        ++out.statistics.episodes;
        impact.add(x.impact);
        restitution.add(rest);
        overlap.add(x.best);
        if (!opt.keep_episodes) return;
        Episode ep;
        const int a = B.id[static_cast<std::size_t>(x.a)];
        if (x.wall) {
            ep.pair = {a, x.b, true};
        } else {
            const int b = B.id[static_cast<std::size_t>(x.b)];
            ep.pair = {std::min(a, b), std::max(a, b), false};
        }
        ep.onset = x.onset, ep.separation = x.separation, ep.max_overlap = x.best;
        ep.t_max_overlap = x.t_best, ep.impact_speed = x.impact, ep.rebound_speed = x.rebound;
        ep.restitution = rest;
        out.result.episodes.push_back(ep);
    };

    sys.accel(B, C, e);
    sys.drain(record);

    // energies, and the bound the scene's energy cannot exceed
    const auto energies = [&]() {
        Energies en;
        for (int k = 0; k < B.nfree; ++k) {
            const auto u = static_cast<std::size_t>(k);
            en.kinetic +=
                0.5 * B.m[u] * (B.vx[u] * B.vx[u] + B.vy[u] * B.vy[u] + B.vz[u] * B.vz[u]);
            en.gravity -= B.m[u] * (sys.g.x() * B.x[u] + sys.g.y() * B.y[u] + sys.g.z() * B.z[u]);
        }
        // the overlaps of the last force evaluation, which was at this state
        for (std::size_t k = 0; k < C.pairs.size(); ++k) {
            const PairTrack& tr = C.pairs.track[k];
            if (!tr.open()) continue;
            const Candidate& c = C.pairs.keys[k];
            const double R =
                B.r[static_cast<std::size_t>(c.i)] + B.r[static_cast<std::size_t>(c.j)];
            en.elastic += sys.law_of(C.pairs, k).energy(R - std::sqrt(tr.last));
            ++en.contacts;
        }
        for (std::size_t k = 0; k < C.walls.size(); ++k) {
            const PairTrack& tr = C.walls.track[k];
            if (!tr.open()) continue;
            en.elastic += sys.wall_law_of(C.walls, k).energy(tr.last);
            ++en.contacts;
        }
        return en;
    };
    const Energies e0 = energies();
    const double total0 = e0.kinetic + e0.gravity + e0.elastic;
    const double gmin = lowest_gravity_energy(scene, B);
    const double supply = total0 - gmin; // NaN: no bound

    const std::vector<double> times =
        sample_times(scene.end_time, opt.sample_dt > 0 ? opt.sample_dt : scene.sample_dt);
    std::size_t next = 0;
    std::vector<double> out_pos[3];
    const auto emit = [&](long step, double t) {
        Energies en = energies();
        en.dissipated = total0 - (en.kinetic + en.gravity + en.elastic);
        if (std::isfinite(supply) && en.kinetic + en.elastic > 2 * supply + 1e-300) {
            throw NumericalError(
                NumericalKind::energy_growth,
                fmt::format("at t = {:.9g} s the kinetic and elastic energy, {:.6g} J, exceed "
                            "twice what the scene can supply ({:.6g} J): the step {:g} s is too "
                            "large for its contacts",
                            t, en.kinetic + en.elastic, supply, dt));
        }
        // positions for output, wrapped into the periodic axes (the state
        // itself is wrapped only at list rebuilds)
        const auto n = static_cast<std::size_t>(B.n);
        std::vector<double>* pos[3] = {&B.x, &B.y, &B.z};
        for (int a = 0; a < 3; ++a) {
            out_pos[a] = *pos[a];
            if (scene.box && scene.box->periodic[static_cast<std::size_t>(a)])
                for (double& p : out_pos[a])
                    p = wrapped(p, scene.box->min[a], scene.box->max[a]);
        }
        if (opt.keep_trajectory) {
            Trajectory& tr = out.result.trajectory;
            const std::size_t s = tr.t.size();
            tr.t.push_back(t);
            tr.x.resize((s + 1) * n);
            tr.v.resize((s + 1) * n);
            for (std::size_t k = 0; k < n; ++k) {
                const auto i = static_cast<std::size_t>(B.id[k]);
                tr.x[s * n + i] = Vec3(out_pos[0][k], out_pos[1][k], out_pos[2][k]);
                tr.v[s * n + i] = Vec3(B.vx[k], B.vy[k], B.vz[k]);
            }
        }
        if (sink) {
            ManySample smp{step,
                           t,
                           out_pos[0],
                           out_pos[1],
                           out_pos[2],
                           {B.vx.data(), n},
                           {B.vy.data(), n},
                           {B.vz.data(), n},
                           {B.r.data(), n},
                           {B.id.data(), n},
                           en};
            sink(smp);
        }
    };
    // sample k is the state at the step nearest its time
    const auto sample_step = [&](std::size_t k) {
        return std::min(nsteps, static_cast<long>(std::llround(times[k] / dt)));
    };
    if (opt.keep_trajectory) {
        Trajectory& tr = out.result.trajectory;
        tr.dimension = scene.dimension;
        for (const Body& b : scene.bodies)
            tr.ids.push_back(b.id);
    }
    while (next < times.size() && sample_step(next) == 0)
        ++next;
    emit(0, 0.0);

    detail::Progress progress(opt.progress, opt.method);
    const double h1 = kdk.first * dt, h2 = kdk.last * dt;
    const bool predict = kdk.last != 0;
    const int T = opt.threads;
    const int nf = B.nfree;
    double *x = B.x.data(), *y = B.y.data(), *z = B.z.data();
    double *vx = B.vx.data(), *vy = B.vy.data(), *vz = B.vz.data();
    double *ax = B.ax.data(), *ay = B.ay.data(), *az = B.az.data();
    double *px = B.px.data(), *py = B.py.data(), *pz = B.pz.data();
    if (predict) e.vx = px, e.vy = py, e.vz = pz;
    const SpheresView now{B.x, B.y, B.z, B.r};
    for (long n = 1; n <= nsteps; ++n) {
        const double t = static_cast<double>(n) * dt;
        DEMLAB_OMP(parallel for num_threads(T) if (T > 1) schedule(static))
        for (int k = 0; k < nf; ++k) {
            vx[k] += h1 * ax[k], vy[k] += h1 * ay[k], vz[k] += h1 * az[k];
            x[k] += dt * vx[k], y[k] += dt * vy[k], z[k] += dt * vz[k];
            if (predict)
                px[k] = vx[k] + h2 * ax[k], py[k] = vy[k] + h2 * ay[k], pz[k] = vz[k] + h2 * az[k];
        }
        const double d2 = max_displacement_sq(now, x0, y0, z0);
        if (!(d2 <= 0.25 * skin * skin)) rebuild(t);
        e.t = t;
        sys.accel(B, C, e);
        if (predict) {
            DEMLAB_OMP(parallel for num_threads(T) if (T > 1) schedule(static))
            for (int k = 0; k < nf; ++k)
                vx[k] += h2 * ax[k], vy[k] += h2 * ay[k], vz[k] += h2 * az[k];
        }
        sys.drain(record);
        if (next < times.size() && sample_step(next) == n) {
            while (next < times.size() && sample_step(next) == n)
                ++next;
            wrap_and_check(scene, B, t, false); // the sample's state is finite and in the box
            emit(n, t);
        }
        if ((n & 1023) == 0) progress.tick(n, nsteps);
    }
    for (const PairTrack& tr : C.pairs.track)
        out.statistics.open += tr.open();
    for (const PairTrack& tr : C.walls.track)
        out.statistics.open += tr.open();
    out.statistics.impact_speed = impact.spread();
    out.statistics.restitution = restitution.spread();
    out.statistics.max_overlap = overlap.spread();

    Cost& cost = out.result.cost;
    cost.steps = nsteps;
    cost.force_evals = sys.pair_evals;
    cost.rhs_evals = nsteps + 1;
    cost.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - clock0).count();
    out.particle_steps_per_s =
        cost.wall_s > 0 ? static_cast<double>(nf) * static_cast<double>(nsteps) / cost.wall_s : 0;
    out.bytes = static_cast<std::size_t>(B.n) * (15 * sizeof(double) + sizeof(std::int32_t) +
                                                 sizeof(int) + 3 * sizeof(double)) +
                C.bytes() + search.bytes();
    return out;
}

const KickDriftKick* splitting_of(const std::string& method) {
    if (method == "verlet") return &velocity_verlet;
    if (method == "se") return &symplectic_euler;
    return nullptr;
}

} // namespace

std::string many_body_refusal(const std::string& method) {
    if (splitting_of(method)) return {};
    return fmt::format("--method {}: a many-body scene ([[fill]]) runs with the splitting schemes "
                       "verlet and se only, so far; the other schemes keep per-step history or "
                       "solve with a dense Jacobian, which the many-body engine does not have yet "
                       "(docs/many-body.md)",
                       method);
}

ManyResult run_many(const Scene& scene, const ManyOptions& opt, const SampleSink& sink) {
    if (!scene.detected)
        throw InputError(
            fmt::format("{}: not a many-body scene (it has no [[fill]])", scene.source));
    if (const std::string why = many_body_refusal(opt.method); !why.empty()) throw InputError(why);
    if (!(std::isfinite(opt.dt) && opt.dt > 0))
        throw InputError(fmt::format("--dt: expected a time step > 0 s, got {}", opt.dt));
    if (opt.dt > scene.end_time)
        throw InputError(fmt::format("--dt: {} s exceeds the scene's end_time {} s ({})", opt.dt,
                                     scene.end_time, scene.source));
    if (opt.threads < 1 || opt.threads > 1024)
        throw InputError(fmt::format("--threads: expected 1 to 1024, got {}", opt.threads));
    if (!(opt.skin >= 0) || !std::isfinite(opt.skin))
        throw InputError(fmt::format("--skin: expected a length >= 0 m, got {}", opt.skin));
    const std::int64_t steps = count_of(scene.end_time, opt.dt, "--dt (steps to end_time)");
    if (steps > opt.max_steps)
        throw InputError(fmt::format("--dt {:g} s: {} steps to end_time {:g} s exceed the step "
                                     "budget of {} (--max-steps)",
                                     opt.dt, steps, scene.end_time, opt.max_steps));
    const double sdt = opt.sample_dt > 0 ? opt.sample_dt : scene.sample_dt;
    if (opt.keep_trajectory)
        check_sample_memory(scene.end_time, sdt, scene.bodies.size(), scene.dimension,
                            opt.max_memory,
                            opt.sample_dt > 0 ? fmt::format("--sample {:g} s", sdt)
                                              : fmt::format("{}: sample_interval", scene.source));
    const RuleTables rt = rule_tables(scene);
    const KickDriftKick& kdk = *splitting_of(opt.method);
    const Law law = scene.rules.empty() ? Law{Linear{}} : scene.rules.front().law;
    const bool force_end = std::visit([](const auto& l) { return l.end == EndRule::force; }, law);
    const bool periodic = scene.box && scene.box->any_periodic();
    const long n = static_cast<long>(steps);
    return std::visit(
        [&](const auto& l) {
            using W = std::decay_t<decltype(l)>;
            if (force_end)
                return periodic ? run_typed<W, true, true>(scene, opt, sink, rt, kdk, n)
                                : run_typed<W, true, false>(scene, opt, sink, rt, kdk, n);
            return periodic ? run_typed<W, false, true>(scene, opt, sink, rt, kdk, n)
                            : run_typed<W, false, false>(scene, opt, sink, rt, kdk, n);
        },
        law);
}

} // namespace demlab::dem
