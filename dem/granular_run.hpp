// One many-body run's state and bookkeeping, shared by its two time loops
// (the splitting's in granular_typed.hpp, the generic schemes' in
// granular_generic.hpp): the bodies, the contact set and its rebuilds, the
// episode statistics, the energies and their bound, and the samples.
#pragma once
#include "common/checkpoint.hpp"
#include "common/errors.hpp"
#include "common/sample_budget.hpp"
#include "dem/driver.hpp"
#include "dem/granular_reorder.hpp"
#include "dem/granular_setup.hpp"
#include "dem/schemes.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <sstream>

namespace demlab::dem {
namespace granular_detail {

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
    void save(ByteWriter& w) const {
        w.put(keep_), w.put(lo_), w.put(hi_), w.put(seen_);
        std::ostringstream rng;
        rng << rng_;
        w.put(rng.str());
    }
    void load(ByteReader& r) {
        r.get(keep_), r.get(lo_), r.get(hi_), r.get(seen_);
        std::string text;
        r.get(text);
        std::istringstream rng(text);
        rng >> rng_;
        if (!rng) r.mismatch("episode statistics");
    }

private:
    static constexpr std::size_t cap = std::size_t{1} << 20;
    std::vector<double> keep_;
    double lo_ = INFINITY, hi_ = -INFINITY;
    long seen_ = 0;
    std::mt19937_64 rng_{1};
};

/// Lowest gravitational energy the free bodies can reach inside the box, or
/// NaN when it is unbounded (no box, or gravity along a periodic axis).
double lowest_gravity_energy(const Scene& scene, const Bodies& B);

/// The neighbour search's settings for a run.
NeighbourSettings search_settings(const Scene& scene, const ManyOptions& opt);

/// The run of law type W (granular_typed.hpp; instantiated once per law in a
/// translation unit of its own, dem/CMakeLists.txt).
template <class W>
ManyResult run_law(const Scene& scene, const ManyOptions& opt, const SampleSink& sink,
                   const RuleTables& rt, const Coefficients& coef, long nsteps, bool force_end,
                   bool periodic);

/// The run of a scene whose stiffnesses vary per pair (RuleTables::per_pair)
/// on a splitting scheme (granular_per_pair.cpp).
ManyResult run_per_pair(const Scene& scene, const ManyOptions& opt, const SampleSink& sink,
                        const RuleTables& rt, const KickDriftKick& kdk, long nsteps,
                        bool force_end);

/// The model of rule r for its pairing p (RuleTables::body_pairing; -1:
/// the rule's own).
inline const HertzMindlin& rule_model(const ContactRule& r, int p) {
    return p < 0 ? *r.model : r.pairings[static_cast<std::size_t>(p)];
}

/// The many-body law of rule r, pairing p, for a run of law type W. A
/// pairing's law is the model's for its materials (a model rule's law is
/// tsuji). Under PerPairTsuji a model rule gives its k per unit sqrt(R*),
/// 4/3 E* (the pair's scale sqrt(R*) completes it, granular_forces.hpp),
/// any other rule its own k.
template <class W>
auto rule_law(const ContactRule& r, int p) {
    if constexpr (std::is_same_v<W, PerPairTsuji> || std::is_same_v<W, Tsuji>) {
        const Tsuji& own = std::get<Tsuji>(r.law);
        const Tsuji t = p < 0 ? own : rule_model(r, p).normal(own.end);
        if constexpr (std::is_same_v<W, Tsuji>)
            return t;
        else
            return PerPairTsuji{.k = r.model ? 4.0 / 3.0 * rule_model(r, p).pairing.e_star : t.k,
                                .a = t.a,
                                .end = t.end};
    } else {
        return many_law(std::get<W>(r.law));
    }
}
/// The friction of rule r, pairing p; under PerPairTsuji a model rule's kt
/// per unit sqrt(R*), 8 G*.
template <class W>
Friction rule_friction(const ContactRule& r, int p) {
    Friction f = p < 0 ? r.friction : rule_model(r, p).tangential();
    if constexpr (std::is_same_v<W, PerPairTsuji>)
        if (r.model) f.kt = 8.0 * rule_model(r, p).pairing.g_star;
    return f;
}

} // namespace granular_detail

template <class W, bool ForceEnd, bool Periodic, bool Fric = false>
class ManyRun {
public:
    using L = std::decay_t<decltype(many_law(std::declval<const W&>()))>;

    ManyRun(const Scene& sc, const ManyOptions& o, const SampleSink& sk, const RuleTables& rules,
            long steps)
        : scene(sc), opt(o), sink(sk), rt(rules), nsteps(steps), dt(o.dt),
          clock0(std::chrono::steady_clock::now()), B(arrange_bodies(sc)), names(sc.bodies),
          skin(skin_of(sc, o)), search(granular_detail::search_settings(sc, o)) {
        out.threads = have_openmp ? opt.threads : 1;
        for (std::size_t v = 0; v < rt.body_rules.size(); ++v)
            sys.laws.push_back(granular_detail::rule_law<W>(
                scene.rules[static_cast<std::size_t>(rt.body_rules[v])], rt.body_pairing[v]));
        for (std::size_t v = 0; v < rt.wall_rules.size(); ++v)
            sys.wall_laws.push_back(granular_detail::rule_law<W>(
                scene.rules[static_cast<std::size_t>(rt.wall_rules[v])], rt.wall_pairing[v]));
        sys.walls = wall_arrays(scene);
        sys.g = scene.gravity;
        sys.threads = opt.threads;
        if constexpr (Fric) {
            for (std::size_t v = 0; v < rt.body_rules.size(); ++v)
                sys.frictions.push_back(granular_detail::rule_friction<W>(
                    scene.rules[static_cast<std::size_t>(rt.body_rules[v])], rt.body_pairing[v]));
            for (std::size_t v = 0; v < rt.wall_rules.size(); ++v)
                sys.wall_frictions.push_back(granular_detail::rule_friction<W>(
                    scene.rules[static_cast<std::size_t>(rt.wall_rules[v])], rt.wall_pairing[v]));
            for (const auto* fs : {&sys.frictions, &sys.wall_frictions})
                for (const Friction& f : *fs)
                    sys.rolling = sys.rolling || f.rolling_mu > 0;
            B.add_rotation();
            sys.kernel = pick_friction_kernel();
            sys.far_bodies = pick_friction_far_bodies();
            for (int k = 0; k < B.n; ++k) {
                const auto u = static_cast<std::size_t>(k);
                const Body& b = scene.bodies[static_cast<std::size_t>(B.id[u])];
                B.wx[u] = B.pwx[u] = b.w.x(), B.wy[u] = B.pwy[u] = b.w.y();
                B.wz[u] = B.pwz[u] = b.w.z();
                B.inv_I[u] = inverse_inertia(b);
            }
            C.torques = true;
            C.pairs.springs = C.walls.springs = true;
        }
        if (rt.slots > 1) // the rules look bodies up by group and material
            for (int k = 0; k < B.n; ++k) {
                const auto u = static_cast<std::size_t>(k);
                B.group[u] = rt.class_of(scene.bodies[static_cast<std::size_t>(B.id[u])]);
            }
        rebuild(0.0);
        out.rebuilds = 0; // the first build is not a rebuild
        e = {&B, B.vx.data(), B.vy.data(), B.vz.data(), 0.0, dt};
        if constexpr (Fric) e.wx = B.wx.data(), e.wy = B.wy.data(), e.wz = B.wz.data();
        if (scene.box) {
            const Vec3 len = scene.box->max - scene.box->min;
            e.lx = len.x(), e.ly = len.y(), e.lz = len.z();
        }
        if (opt.keep_trajectory) {
            Trajectory& tr = out.result.trajectory;
            tr.dimension = scene.dimension;
            for (const Body& b : scene.bodies)
                tr.ids.push_back(b.id);
        }
    }

    /// A new contact set from the neighbour search at the bodies' positions
    /// (wrapped into the periodic axes first). True when the bodies were
    /// also sorted in memory again (granular_reorder.hpp; `order` is the
    /// permutation, for the state a loop keeps per body).
    bool rebuild(double t) {
        const auto c0 = std::chrono::steady_clock::now();
        wrap_and_check(scene, names, B, t, true);
        bool sorted = false;
        if (opt.reorder_every > 0 && t - sorted_t >= static_cast<double>(opt.reorder_every) * dt) {
            order = reorder_bodies(scene, B, C);
            sorted_t = t;
            sorted = true;
            ++out.sorts;
        }
        rebuild_contacts(scene, rt, search, B, skin, C, opt.threads);
        x0 = B.x, y0 = B.y, z0 = B.z;
        ++out.rebuilds;
        out.neighbour_s +=
            std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count();
        return sorted;
    }

    /// The positions at the last rebuild along axis a.
    const double* origin(int a) const { return (a == 0 ? x0 : a == 1 ? y0 : z0).data(); }

    /// Squared largest displacement of a body since the last rebuild.
    double moved_sq() const {
        return max_displacement_sq(SpheresView{B.x, B.y, B.z, B.r}, x0, y0, z0);
    }

    /// The completed episodes of the last evaluation, into the statistics.
    void drain() {
        sys.drain(C, [this](const Ended& x) { record(x); });
    }

    /// After the first evaluation (which set the tracks at t = 0): the
    /// energy at the start, its bound, and the sample at t = 0.
    void start() {
        drain();
        const Energies en = energies();
        total0 = en.kinetic + en.rotational + en.gravity + en.elastic;
        const double gmin = granular_detail::lowest_gravity_energy(scene, B);
        supply = total0 - gmin; // NaN: no bound
        times = sample_times(scene.end_time, opt.sample_dt > 0 ? opt.sample_dt : scene.sample_dt);
        while (next < times.size() && sample_step(next) == 0)
            ++next;
        emit(0, 0.0);
        release_scene_bodies();
    }

    /// Once the engine's arrays hold the bodies (after start() or load()):
    /// the scene's body list freed when its owner asked for it
    /// (ManyOptions::release_bodies); only the ids stay, in `names`.
    void release_scene_bodies() {
        if (opt.release_bodies) std::vector<Body>().swap(*opt.release_bodies);
    }

    /// After step n (the tracks at its end drained): a sample if one is due.
    void end_of_step(long n, double t) {
        drain();
        if (next < times.size() && sample_step(next) == n) {
            while (next < times.size() && sample_step(next) == n)
                ++next;
            wrap_and_check(scene, names, B, t,
                           false); // the sample's state is finite and in the box
            emit(n, t);
        }
    }

    /// Whether anything reads the bodies' state after step n (a sample, a
    /// checkpoint, the run's end): the splitting loop may leave a step's
    /// closing kick to the next step's opening one only where nothing does.
    bool state_read_after(long n) const {
        return n == nsteps || (next < times.size() && sample_step(next) == n) || checkpoint_due(n);
    }

    /// The run's state at the end of step `step` (checkpoint.hpp): bodies,
    /// contact set, positions at the last rebuild, statistics, episodes and
    /// samples so far.
    void save(ByteWriter& w, long step) const;

    /// Replaces the state by a saved one (after construction, in place of
    /// the first evaluation and start()); returns the step it ended.
    long load(ByteReader& r);

    /// At a checkpoint step, the state (then the loop's own, by `extra`) to
    /// ManyOptions::checkpoint.
    template <class Extra>
    void checkpoint(long n, Extra&& extra) const {
        if (!checkpoint_due(n)) return;
        ByteWriter w;
        save(w, n);
        extra(w);
        opt.checkpoint(n, w.bytes());
    }

    bool checkpoint_due(long n) const {
        return opt.checkpoint && opt.checkpoint_steps > 0 && n % opt.checkpoint_steps == 0 &&
               n != nsteps;
    }

    ManyResult finish() {
        for (std::size_t k = 0; k < C.pairs.size(); ++k)
            out.statistics.open += C.pairs.open(k);
        for (std::size_t k = 0; k < C.walls.size(); ++k)
            out.statistics.open += C.walls.open(k);
        out.statistics.impact_speed = impact.spread();
        out.statistics.restitution = restitution.spread();
        out.statistics.max_overlap = overlap.spread();
        Cost& cost = out.result.cost;
        cost.steps = nsteps;
        cost.force_evals = sys.pair_evals;
        if constexpr (Fric) out.friction_lane_pairs = sys.lane_pairs;
        cost.wall_s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - clock0).count();
        out.particle_steps_per_s = cost.wall_s > 0 ? static_cast<double>(B.nfree) *
                                                         static_cast<double>(nsteps) / cost.wall_s
                                                   : 0;
        // the per-body arrays (Bodies::arrays()), id, group and x0, y0, z0;
        // with rotation also B.kin, B.pos and B.acc (the accelerations)
        out.bytes = static_cast<std::size_t>(B.n) *
                        (B.arrays().size() * sizeof(double) + sizeof(std::int32_t) + sizeof(int) +
                         3 * sizeof(double)) +
                    C.bytes() + search.bytes() + names.bytes();
        if constexpr (Fric)
            out.bytes += (B.kin.capacity() + B.pos.capacity() + B.acc.capacity()) * sizeof(double);
        return std::move(out);
    }

    const Scene& scene;
    const ManyOptions& opt;
    const SampleSink& sink;
    const RuleTables& rt;
    const long nsteps;
    const double dt;
    const std::chrono::steady_clock::time_point clock0;
    ManyResult out;
    Bodies B;
    BodyNames names; // the scene ids, for messages (the scene's list may be freed)
    ManySystem<L, ForceEnd, Periodic, Fric> sys;
    const double skin;
    NeighbourSearch search;
    ContactLayer C;
    EvalContext e{};                 // the evaluations' context (velocities: the state's)
    std::vector<std::int32_t> order; // the last memory sort's permutation

private:
    void record(const Ended& x) {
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
    }

    // The energies now; the elastic part from the overlaps of the last
    // tracked evaluation, which was at this state.
    Energies energies() const {
        Energies en;
        for (int k = 0; k < B.nfree; ++k) {
            const auto u = static_cast<std::size_t>(k);
            en.kinetic +=
                0.5 * B.m[u] * (B.vx[u] * B.vx[u] + B.vy[u] * B.vy[u] + B.vz[u] * B.vz[u]);
            en.gravity -= B.m[u] * (sys.g.x() * B.x[u] + sys.g.y() * B.y[u] + sys.g.z() * B.z[u]);
            if constexpr (Fric)
                en.rotational +=
                    0.5 / B.inv_I[u] * (B.wx[u] * B.wx[u] + B.wy[u] * B.wy[u] + B.wz[u] * B.wz[u]);
        }
        for (std::size_t k = 0; k < C.pairs.size(); ++k) {
            if (!C.pairs.open(k)) continue;
            const Candidate& c = C.pairs.keys[k];
            const double R =
                B.r[static_cast<std::size_t>(c.i)] + B.r[static_cast<std::size_t>(c.j)];
            const double ov = R - std::sqrt(C.pairs.last[k]);
            en.elastic += energy(C.pairs, k, sys.law_of(C.pairs, k), ov);
            if constexpr (Fric)
                en.elastic += spring_energy(C.pairs, k, sys.friction_of(C.pairs, k), ov);
            ++en.contacts;
        }
        for (std::size_t k = 0; k < C.walls.size(); ++k) {
            if (!C.walls.open(k)) continue;
            en.elastic += energy(C.walls, k, sys.wall_law_of(C.walls, k), C.walls.last[k]);
            if constexpr (Fric)
                en.elastic +=
                    spring_energy(C.walls, k, sys.wall_friction_of(C.walls, k), C.walls.last[k]);
            ++en.contacts;
        }
        return en;
    }

    // The elastic energy of pair k of S at overlap ov (a PerPairTsuji law
    // at the pair's scale).
    template <class Key>
    static double energy(const PairSet<Key>& S, std::size_t k, const L& law, double ov) {
        if constexpr (per_pair_law<L>)
            return law.at(S.scale[k]).energy(ov);
        else
            return law.energy(ov);
    }

    // The energy held in a tangential spring, kt(x) |s|^2 / 2 (exact for the
    // linear spring; for mindlin, the energy of the spring at its present
    // stiffness; kt at the pair's scale under a PerPairTsuji law).
    template <class Key>
    static double spring_energy(const PairSet<Key>& S, std::size_t k, const Friction& fr,
                                double ov) {
        const std::int32_t slot = S.episode[k];
        if (slot < 0 || !fr.active()) return 0.0;
        const Spring& s = S.spring[static_cast<std::size_t>(slot)];
        Friction f = fr;
        if constexpr (per_pair_law<L>) f.kt *= S.scale[k];
        return 0.5 * f.stiffness(ov) * (s.x * s.x + s.y * s.y + s.z * s.z);
    }

    // sample k is the state at the step nearest its time
    long sample_step(std::size_t k) const {
        return std::min(nsteps, static_cast<long>(std::llround(times[k] / dt)));
    }

    void emit(long step, double t) {
        Energies en = energies();
        en.dissipated = total0 - (en.kinetic + en.rotational + en.gravity + en.elastic);
        if (std::isfinite(supply) &&
            en.kinetic + en.rotational + en.elastic > 2 * supply + 1e-300) {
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
        const std::vector<double>* pos[3] = {&B.x, &B.y, &B.z};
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
            if constexpr (Fric) tr.w.resize((s + 1) * n);
            for (std::size_t k = 0; k < n; ++k) {
                const auto i = static_cast<std::size_t>(B.id[k]);
                tr.x[s * n + i] = Vec3(out_pos[0][k], out_pos[1][k], out_pos[2][k]);
                tr.v[s * n + i] = Vec3(B.vx[k], B.vy[k], B.vz[k]);
                if constexpr (Fric) tr.w[s * n + i] = Vec3(B.wx[k], B.wy[k], B.wz[k]);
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
            if constexpr (Fric)
                smp.wx = {B.wx.data(), n}, smp.wy = {B.wy.data(), n}, smp.wz = {B.wz.data(), n};
            sink(smp);
        }
    }

    std::vector<double> x0, y0, z0; // positions at the last rebuild
    double sorted_t = 0;            // time of the last memory sort
    granular_detail::Reservoir impact, restitution, overlap;
    double total0 = 0, supply = NAN;
    std::vector<double> times;
    std::size_t next = 0;
    std::vector<double> out_pos[3];
};

} // namespace demlab::dem

#include "dem/granular_run_io.hpp"
