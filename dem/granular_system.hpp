// The accelerations of a many-body scene over its contact set. One thread
// scatters each pair's force onto its two bodies in list order. Several
// threads own contiguous ranges of bodies and the pairs whose first body
// they own (the list is sorted by it); a pair whose second body another
// thread owns (a cross pair) has its force computed first into a per-pair
// array, and after one barrier each thread adds its bodies' incoming cross
// forces and then scatters its own pairs directly, as the single thread
// does. Since a pair's first body precedes its second, a body's incoming
// cross pairs are exactly the first of its pairs in list order, so every
// body adds its forces in the single thread's order: the result does not
// depend on the thread count, and only the pairs across a range boundary
// pay for the arrays. Episode logs are joined in pair order.
#pragma once
#include "dem/granular_forces.hpp"
#include "dem/granular_friction.hpp"
#include "dem/granular_friction_simd.hpp"

#include "dem/omp.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cstddef>
#include <exception>
#include <limits>
#include <vector>

namespace demlab::dem {

/// The pairs of a run and, for several threads, who owns which (built by
/// index_layer at every new contact set).
struct ContactLayer {
    PairSet<Candidate> pairs;
    PairSet<WallCandidate> walls;
    // Thread t owns the bodies [part[t], part[t+1]), the pairs
    // [pair_start[t], pair_start[t+1]) (first body in its range) and the wall
    // pairs [wall_start[t], wall_start[t+1]). Its cross pairs (second body
    // beyond its range) are cross[cross_start[t] .. cross_start[t+1]), in
    // list order; incoming[in_start[t] .. in_start[t+1]) are the cross pairs
    // (indices into cross) whose second body it owns, by body then list
    // order.
    std::vector<std::int32_t> part, cross, incoming;
    std::vector<std::int64_t> pair_start, wall_start, cross_start, in_start;
    std::vector<double> fx, fy, fz; // per cross pair: the force on its first body
    std::vector<std::uint8_t> touch;
    // a frictional run's per cross pair n x (tangential force) and rolling
    // torque on the first body
    bool torques = false;
    std::vector<double> cx, cy, cz, mx, my, mz;
    int owners() const { return part.empty() ? 1 : static_cast<int>(part.size()) - 1; }
    std::size_t bytes() const {
        std::size_t s = pairs.bytes() + walls.bytes();
        for (const auto* v : {&part, &cross, &incoming})
            s += v->capacity() * sizeof(std::int32_t);
        for (const auto* v : {&pair_start, &wall_start, &cross_start, &in_start})
            s += v->capacity() * sizeof(std::int64_t);
        for (const auto* v : {&fx, &fy, &fz, &cx, &cy, &cz, &mx, &my, &mz})
            s += v->capacity() * sizeof(double);
        return s + touch.capacity();
    }
};

/// The ownership of bodies and pairs among `threads` threads for the
/// current contact set (ContactLayer), and the cross pairs' arrays
/// (granular_setup.cpp; out of line: the flattened loops that call it
/// would otherwise inline its sorts).
void index_layer(ContactLayer& C, int n, int threads);

/// The accelerations over the contact set; with Fric (a frictional scene,
/// splitting schemes only) also the tangential forces and the angular
/// accelerations.
template <class L, bool ForceEnd, bool Periodic, bool Fric = false>
struct ManySystem {
    std::vector<L> laws;                             // per body-pair rule
    std::vector<L> wall_laws;                        // per wall rule
    std::vector<Friction> frictions, wall_frictions; // per rule, with Fric
    Walls walls;
    Vec3 g = Vec3::Zero();
    int threads = 1;
    // per thread: logs [0, threads) of the body pairs, [threads, 2 threads)
    // of the wall pairs
    std::vector<TrackLog> logs;
    std::vector<TrackLog> cross_logs; // per thread: of its cross pairs (threads > 1)
    std::vector<double> moved;        // per thread: largest squared displacement of its bodies
    long pair_evals = 0;
    bool rolling = false; // with Fric: some rule has rolling resistance
    // with Fric: the kernel (granular_friction_simd.hpp), chosen once per
    // run; the vector pair loops run a Tsuji law's single frictional rule
    // without rolling resistance, every other case the scalar loop; the
    // vector kick runs for every frictional run on a vector kernel
    FrictionKernel kernel = FrictionKernel::scalar;
    long lane_pairs = 0; // with Fric: touching body pairs the vector kernel evaluated
    // with Fric: from this many bodies the records are taken to be beyond
    // the caches (friction_far_bodies: prefetches, streamed stores)
    int far_bodies = friction_far_bodies;

    const L& law_of(const PairSet<Candidate>& s, std::size_t k) const {
        return laws[s.rule.empty() ? 0 : s.rule[k]];
    }
    const L& wall_law_of(const PairSet<WallCandidate>& s, std::size_t k) const {
        return wall_laws[s.rule.empty() ? 0 : s.rule[k]];
    }

    const Friction& friction_of(const PairSet<Candidate>& s, std::size_t k) const {
        return frictions[s.rule.empty() ? 0 : s.rule[k]];
    }
    const Friction& wall_friction_of(const PairSet<WallCandidate>& s, std::size_t k) const {
        return wall_frictions[s.rule.empty() ? 0 : s.rule[k]];
    }

    // Bodies [from, n): gravity (free ones), no angular acceleration.
    void init_accel(Bodies& B, int from = 0) const { init_accel(B, from, B.n); }
    // The same for bodies [from, to).
    void init_accel(Bodies& B, int from, int to) const {
        for (int k = from; k < to; ++k) {
            const bool free = k < B.nfree;
            const auto u = static_cast<std::size_t>(k);
            if constexpr (Fric) {
                double* a = B.acc_of(u);
                a[0] = free ? g.x() : 0.0, a[1] = free ? g.y() : 0.0, a[2] = free ? g.z() : 0.0;
                a[3] = a[4] = a[5] = 0.0;
            } else {
                B.ax[u] = free ? g.x() : 0.0, B.ay[u] = free ? g.y() : 0.0;
                B.az[u] = free ? g.z() : 0.0;
            }
        }
    }

    /// B.a* = gravity + contact forces / mass at B.x* and the velocities of
    /// e; with Track, the pairs' tracks follow (an evaluation at a step's
    /// end, as the splitting's).
    template <bool Track = true>
    void accel(Bodies& B, ContactLayer& C, const EvalContext& e) {
        if constexpr (Fric) B.pack_kin(0, B.n, e.vx, e.vy, e.vz, e.wx, e.wy, e.wz);
        forces<Track>(B, C, e);
    }

    /// The tracks alone at B.x* and the velocities of e (the generic
    /// schemes' step end): what accel<true> does to them, without the sums.
    void track(ContactLayer& C, const EvalContext& e) {
        const int T = threads;
        logs.resize(static_cast<std::size_t>(2 * T));
        const auto np = static_cast<std::int64_t>(C.pairs.size());
        const auto nw = static_cast<std::int64_t>(C.walls.size());
        DEMLAB_OMP(parallel num_threads(T) if (T > 1))
        {
            const int t = thread_index(), nt = thread_count();
            double fx, fy, fz;
            TrackLog& out = logs[static_cast<std::size_t>(t)];
            const std::int64_t p0 = np * t / nt, p1 = np * (t + 1) / nt;
            for (std::int64_t k = p0; k < p1; ++k) {
                const auto u = static_cast<std::size_t>(k);
                pair_force<L, ForceEnd, Periodic>(e, C.pairs, u, law_of(C.pairs, u), fx, fy, fz,
                                                  out);
            }
            TrackLog& wout = logs[static_cast<std::size_t>(T + t)];
            const std::int64_t w0 = nw * t / nt, w1 = nw * (t + 1) / nt;
            for (std::int64_t k = w0; k < w1; ++k) {
                const auto u = static_cast<std::size_t>(k);
                wall_force<L, ForceEnd>(e, C.walls, u, walls, wall_law_of(C.walls, u), fx, fy, fz,
                                        wout);
            }
        }
    }

    /// One step of a splitting scheme: the last step's closing kick h0 when
    /// it was left to this one (h0 != 0: v += h0 a, then v += h1 a, with the
    /// same a: the same operations as two kicks), kick h1, drift e.dt and the
    /// predicted velocity v + h2 a (h2 != 0), `rebuild()` when some free
    /// body has moved more than sqrt(limit_sq) from (x0, y0, z0) (the
    /// check fused into the drift), the forces at the new positions
    /// (tracked), and the closing kick h2 when `close` (else the caller
    /// passes h2 as the next step's h0). On several threads the whole step
    /// is one parallel region: the drift and the check over contiguous
    /// ranges of bodies, the rebuild on one thread (an exception it throws
    /// is re-thrown after the region), the forces with the kick fused in.
    /// The check is a max, which no order changes: the result does not
    /// depend on the thread count.
    template <class Rebuild>
    void splitting_step(Bodies& B, ContactLayer& C, const EvalContext& e, const double* x0,
                        const double* y0, const double* z0, double limit_sq, double h0, double h1,
                        double h2, bool close, Rebuild&& rebuild) {
        const int T = threads, nf = B.nfree;
        // kick_drift packs B.kin and B.pos of the free bodies for e (its
        // velocities are B.p* and B.pw* exactly when h2 != 0); the arrays
        // B.p* and B.pw* themselves are needed only after a step whose state
        // is read (a checkpoint holds them) and by rolling resistance
        const bool keep = close || rolling;
        assert(!Fric || (h2 != 0) == (e.wx == B.pwx.data()));
        assert(!Fric || (h2 != 0) == (e.vx == B.px.data()));
        if (T <= 1) {
            // with Fric the free bodies' accelerations are reset in the
            // drift's pass (one pass less over B.acc a step)
            if (!(kick_drift<Fric>(B, 0, nf, x0, y0, z0, h0, h1, e.dt, h2, keep, g) <= limit_sq)) {
                rebuild();
                if constexpr (Fric) B.pack_pos(0, nf); // kin is permuted with a sort
            }
            if constexpr (Fric) // the fixed bodies (whose p* and pw* no kick writes)
                B.pack_kin(nf, B.n, e.vx, e.vy, e.vz, e.wx, e.wy, e.wz);
            forces<true>(B, C, e, Fric ? nf : 0);
            if (h2 != 0 && close) closing_kick(B, 0, nf, h2);
            return;
        }
        logs.resize(static_cast<std::size_t>(2 * T));
        cross_logs.resize(static_cast<std::size_t>(T));
        if (C.owners() != T) index_layer(C, B.n, T);
        moved.assign(static_cast<std::size_t>(T), 0.0);
        std::exception_ptr failed;
        DEMLAB_OMP(parallel num_threads(T))
        {
            const int t = thread_index(), nt = thread_count();
            const auto ut = static_cast<std::size_t>(t);
            moved[ut] = kick_drift(B, std::min(C.part[ut], nf), std::min(C.part[ut + 1], nf), x0,
                                   y0, z0, h0, h1, e.dt, h2, keep); // the bodies this thread owns
            if constexpr (Fric)                                     // and its fixed ones
                B.pack_kin(std::max(C.part[ut], nf), std::max(C.part[ut + 1], nf), e.vx, e.vy, e.vz,
                           e.wx, e.wy, e.wz);
            DEMLAB_OMP(barrier)
            double m = 0;
            for (int u = 0; u < nt; ++u)
                m = std::max(m, moved[static_cast<std::size_t>(u)]);
            if (!(m <= limit_sq)) { // the same branch on every thread
                DEMLAB_OMP(single)
                {
                    try {
                        rebuild();
                        if constexpr (Fric) B.pack_pos(0, B.n);
                    } catch (...) {
                        failed = std::current_exception();
                    }
                }
            }
            if (!failed) team<true>(B, C, e, close ? h2 : 0.0);
        }
        if (failed) std::rethrow_exception(failed);
        pair_evals += static_cast<long>(C.pairs.size() + C.walls.size());
    }

    /// After a tracked evaluation: its completed episodes to f, in pair
    /// order (then walls), and the episodes it opened into the pools. Must
    /// follow every tracked evaluation, before the next one or a rebuild.
    template <class F>
    void drain(ContactLayer& C, F&& f) {
        const std::size_t half = logs.size() / 2;
        for (std::size_t u = 0; u < logs.size(); ++u) {
            TrackLog* log = &logs[u];
            TrackLog* extra = u < cross_logs.size() ? &cross_logs[u] : nullptr;
            if (extra && (!extra->ended.empty() || !extra->opened.empty())) {
                merge_logs(*extra, *log, merged);
                clear_log(extra->ended, extra->ended.size());
                clear_log(extra->opened, extra->opened.size());
                clear_log(extra->springs, extra->springs.size());
                clear_log(log->ended, log->ended.size());
                clear_log(log->opened, log->opened.size());
                clear_log(log->springs, log->springs.size());
                log = &merged;
            }
            for (const Ended& x : log->ended)
                f(x);
            if (u < half)
                C.pairs.commit(*log);
            else
                C.walls.commit(*log);
            clear_log(log->ended, log->ended.size());
        }
    }

private:
    TrackLog merged; // a thread's two pair logs joined in pair order

    // accel without packing B.kin (the caller has)
    // (one thread: the bodies before `from` have their accelerations reset)
    template <bool Track>
    void forces(Bodies& B, ContactLayer& C, const EvalContext& e, int from = 0) {
        pair_evals += static_cast<long>(C.pairs.size() + C.walls.size());
        if (threads <= 1)
            scatter<Track>(B, C, e, from);
        else
            gather<Track>(B, C, e);
    }

    // Two logs of one pair kind, each in pair order, into `out` in pair order.
    static void merge_logs(const TrackLog& a, const TrackLog& b, TrackLog& out) {
        out.ended.resize(a.ended.size() + b.ended.size());
        std::merge(a.ended.begin(), a.ended.end(), b.ended.begin(), b.ended.end(),
                   out.ended.begin(),
                   [](const Ended& x, const Ended& y) { return x.pair < y.pair; });
        out.opened.clear(), out.springs.clear();
        const bool springs = !a.springs.empty() || !b.springs.empty();
        std::size_t p = 0, q = 0;
        while (p < a.opened.size() || q < b.opened.size()) {
            const bool take_a = q == b.opened.size() ||
                                (p < a.opened.size() && a.opened[p].pair < b.opened[q].pair);
            const TrackLog& src = take_a ? a : b;
            std::size_t& u = take_a ? p : q;
            out.opened.push_back(src.opened[u]);
            if (springs) out.springs.push_back(src.springs[u]);
            ++u;
        }
    }

    template <bool Track>
    void scatter(Bodies& B, ContactLayer& C, const EvalContext& e, int from) {
        logs.resize(static_cast<std::size_t>(2 * threads));
        init_accel(B, from);
        scatter_pairs<Track>(B, C, e, 0, C.pairs.size(), std::numeric_limits<std::int32_t>::max(),
                             0, logs[0]);
        scatter_walls<Track>(B, C, e, 0, C.walls.size(), logs[static_cast<std::size_t>(threads)]);
    }

    // Pairs [k0, k1) in list order, each force added to its two bodies; a
    // pair whose second body is at or beyond jend is cross pair q, q + 1, ...
    // (in order): its force is already in C's arrays and goes to its first
    // body only (one thread: jend beyond every body).
    // (Out of line, each loop compiled once: inlined into both the single
    // thread's scatter and the team's, the pair loops doubled the compile.)
    template <bool Track>
    [[gnu::noinline]] DEMLAB_HOT void
    scatter_pairs(Bodies& B, ContactLayer& C, const EvalContext& e, std::size_t k0, std::size_t k1,
                  std::int32_t jend, std::size_t q, TrackLog& out) {
        if constexpr (Fric && std::is_same_v<L, Tsuji>)
            if (kernel != FrictionKernel::scalar && !rolling && laws.size() == 1 &&
                frictions.size() == 1 && frictions[0].active()) {
                scatter_pairs_lanes(B, C, e, k0, k1, jend, q, out);
                return;
            }
        double fx, fy, fz;
        for (std::size_t k = k0; k < k1; ++k) {
            const Candidate& c = C.pairs.keys[k];
            const auto i = static_cast<std::size_t>(c.i), j = static_cast<std::size_t>(c.j);
            if (c.j >= jend) [[unlikely]] {
                if (C.touch[q]) {
                    add_force(B, i, C.fx[q], C.fy[q], C.fz[q]);
                    if constexpr (Fric) {
                        add_torque_i(B, i, C.cx[q], C.cy[q], C.cz[q]);
                        if (rolling) add_rolling_i(B, i, C.mx[q], C.my[q], C.mz[q]);
                    }
                }
                ++q;
                continue;
            }
            if constexpr (Fric) {
                friction_pair(B, C, e, k, out);
            } else if (pair_force<L, ForceEnd, Periodic, Track>(e, C.pairs, k, law_of(C.pairs, k),
                                                                fx, fy, fz, out)) {
                add_force(B, i, fx, fy, fz);
                add_force(B, j, -fx, -fy, -fz);
            }
        }
    }

    // Frictional pair k (not a cross pair) evaluated and scattered.
    [[gnu::always_inline]] void friction_pair(Bodies& B, ContactLayer& C, const EvalContext& e,
                                              std::size_t k, TrackLog& out) {
        double fx, fy, fz, cx, cy, cz, mx, my, mz;
        if (!pair_force_friction<L, ForceEnd, Periodic>(e, C.pairs, k, law_of(C.pairs, k),
                                                        friction_of(C.pairs, k), fx, fy, fz, cx, cy,
                                                        cz, mx, my, mz, out))
            return;
        const Candidate& c = C.pairs.keys[k];
        const auto i = static_cast<std::size_t>(c.i), j = static_cast<std::size_t>(c.j);
        add_friction_pair(B, i, j, fx, fy, fz, cx, cy, cz);
        if (rolling) {
            add_rolling_i(B, i, mx, my, mz);
            double* aj = B.acc_of(j);
            aj[3] -= B.inv_I[j] * mx, aj[4] -= B.inv_I[j] * my, aj[5] -= B.inv_I[j] * mz;
        }
    }

    // A frictional pair's force f on i (j takes -f) and the torques of its
    // tangential force (c = n x Ft) on both.
    [[gnu::always_inline]] static void add_friction_pair(Bodies& B, std::size_t i, std::size_t j,
                                                         double fx, double fy, double fz, double cx,
                                                         double cy, double cz) {
        add_force(B, i, fx, fy, fz);
        add_force(B, j, -fx, -fy, -fz);
        const double qi = B.kin[Bodies::kin_stride * i + 9];
        const double qj = B.kin[Bodies::kin_stride * j + 9];
        double *ai = B.acc_of(i), *aj = B.acc_of(j);
        ai[3] -= qi * cx, ai[4] -= qi * cy, ai[5] -= qi * cz;
        aj[3] -= qj * cx, aj[4] -= qj * cy, aj[5] -= qj * cz;
    }

    // scatter_pairs of a Tsuji law's single frictional rule without rolling
    // resistance through a vector kernel (granular_friction_simd.hpp: phase
    // A here, in list order; B the kernel; C `flush`, in list order): the
    // same operations per pair as the scalar loop, so the same bits.
    [[gnu::noinline]] DEMLAB_HOT void scatter_pairs_lanes(Bodies& B, ContactLayer& C,
                                                          const EvalContext& e, std::size_t k0,
                                                          std::size_t k1, std::int32_t jend,
                                                          std::size_t q, TrackLog& out) {
        PairSet<Candidate>& S = C.pairs;
        const L& law = laws[0];
        const Friction& fr = frictions[0];
        const FrictionBatchParams p{law.k,
                                    law.a,
                                    e.force_floor,
                                    ForceEnd,
                                    fr.mu,
                                    fr.kt,
                                    fr.damping,
                                    fr.model == Tangential::mindlin,
                                    e.dt,
                                    B.kin.data(),
                                    reinterpret_cast<const double*>(S.spring.data())};
        static_assert(sizeof(Spring) == 3 * sizeof(double) && Bodies::kin_stride == 16 &&
                      Bodies::pos_stride == 4);
        const bool far = B.n >= far_bodies;
        FrictionBatch b;
        // the chunk's scatter order: a lane of b (>= 0) or cross pair -1 - it
        constexpr int cap = 4 * friction_batch;
        std::int32_t items[cap];
        int ni = 0;
        long lanes = 0;
        const auto flush = [&] {
            lanes += b.n;
            // the second bodies' accelerations, which the scatter below adds
            // to, requested before phase B when they are far (the first
            // bodies' follow the list)
            if (far)
                for (int l = 0; l < b.n; ++l)
                    __builtin_prefetch(B.acc_of(static_cast<std::size_t>(b.j[l])), 1);
            if (b.n > 0) {
                if (kernel == FrictionKernel::avx512)
                    friction_batch_avx512(b, p);
                else
                    friction_batch_avx2(b, p);
            }
            for (int u = 0; u < ni; ++u) {
                const std::int32_t it = items[u];
                if (it >= 0) {
                    const auto slot = static_cast<std::size_t>(b.slot[it]);
                    S.spring[slot] = {b.sx[it], b.sy[it], b.sz[it]};
                    granular_detail::deepen(S.pool[slot], b.ov[it], e.t);
                    // add_friction_pair with the kernel's products
                    const auto i = static_cast<std::size_t>(b.i[it]);
                    const auto j = static_cast<std::size_t>(b.j[it]);
                    double *ai = B.acc_of(i), *aj = B.acc_of(j);
                    ai[0] += b.aix[it], ai[1] += b.aiy[it], ai[2] += b.aiz[it];
                    aj[0] += b.ajx[it], aj[1] += b.ajy[it], aj[2] += b.ajz[it];
                    ai[3] -= b.wix[it], ai[4] -= b.wiy[it], ai[5] -= b.wiz[it];
                    aj[3] -= b.wjx[it], aj[4] -= b.wjy[it], aj[5] -= b.wjz[it];
                } else {
                    const auto x = static_cast<std::size_t>(-1 - it);
                    const auto i = static_cast<std::size_t>(
                        C.pairs.keys[static_cast<std::size_t>(C.cross[x])].i);
                    add_force(B, i, C.fx[x], C.fy[x], C.fz[x]);
                    add_torque_i(B, i, C.cx[x], C.cy[x], C.cz[x]);
                }
            }
            b.n = 0, ni = 0;
        };
        // Phase A four pairs a vector while every pair of a group is a lane
        // or untouched (friction_scan_avx2), the scalar steps below for the
        // next four after a group it leaves (a pair opening or ending an
        // episode, a cross pair) and for the list's last pairs.
        static_assert(sizeof(Candidate) == 12 && offsetof(Candidate, image) == 8);
        static_assert(sizeof(OpenEpisode) == friction_episode_bytes &&
                      sizeof(Spring) == friction_spring_bytes);
        const FrictionScan scan{.keys = S.keys.data(),
                                .episode = S.episode.data(),
                                .last = S.last.data(),
                                .pos = B.pos.data(),
                                .lx = e.lx,
                                .ly = e.ly,
                                .lz = e.lz,
                                .periodic = Periodic,
                                .jend = jend,
                                .pool = S.pool.data(),
                                .spring = S.spring.data(),
                                .far = far,
                                .kin = B.kin.data()};
        std::size_t k = k0;
        while (k < k1) {
            k = friction_scan_avx2(scan, k, k1, b, items, ni, cap);
            if (b.n > friction_batch - 4 || ni > cap - 4) {
                flush();
                continue;
            }
            for (const std::size_t stop = std::min(k + 4, k1); k < stop; ++k) {
                const Candidate& c = S.keys[k];
                if (c.j >= jend) [[unlikely]] {
                    if (C.touch[q]) items[ni++] = -1 - static_cast<std::int32_t>(q);
                    ++q;
                    if (ni == cap) flush();
                    continue;
                }
                const PairGap gap = pair_gap<Periodic>(B, e, c);
                const double dx = gap.dx, dy = gap.dy, dz = gap.dz, d2 = gap.d2, R = gap.R;
                const std::int32_t slot = S.episode[k];
                const bool touching = d2 < R * R;
                // it opens or ends: the scalar loop's pair (in order: it is
                // scattered now)
                if (touching == (slot < 0)) [[unlikely]] {
                    if (touching) flush();
                    friction_pair(B, C, e, k, out);
                    continue;
                }
                // untouched without an episode, or touching with one: the lane
                // is written either way and kept only when touching (the touch
                // test, taken half the time, costs no branch)
                S.last[k] = d2;
                const int l = b.n;
                b.i[l] = c.i, b.j[l] = c.j, b.slot[l] = slot;
                b.dx[l] = dx, b.dy[l] = dy, b.dz[l] = dz, b.d2[l] = d2, b.R[l] = R;
                items[ni] = l;
                b.n += static_cast<int>(touching), ni += static_cast<int>(touching);
                // phases B and C read the contact set at random slots: started now
                const auto ps = static_cast<std::size_t>(touching ? slot : 0);
                __builtin_prefetch(S.pool.data() + ps);
                __builtin_prefetch(S.spring.data() + ps);
                if (b.n == friction_batch || ni == cap) flush();
            }
        }
        flush();
        DEMLAB_OMP(atomic)
        lane_pairs += lanes;
    }

    // a += f / m, written as the single thread has always written it
    // (B.a -= m^-1 f for the second body: -(x) * y is exactly -(x * y)).
    static void add_force(Bodies& B, std::size_t u, double fx, double fy, double fz) {
        if constexpr (Fric) {
            double* a = B.acc_of(u);
            a[0] += B.inv_m[u] * fx, a[1] += B.inv_m[u] * fy, a[2] += B.inv_m[u] * fz;
        } else {
            B.ax[u] += B.inv_m[u] * fx;
            B.ay[u] += B.inv_m[u] * fy;
            B.az[u] += B.inv_m[u] * fz;
        }
    }
    // The first body's share of a frictional pair's torques: of the
    // tangential force (c = n x Ft) and the rolling torque m (only when a
    // rule has rolling resistance: otherwise m = 0).
    static void add_torque_i(Bodies& B, std::size_t i, double cx, double cy, double cz) {
        const double qi = B.kin[Bodies::kin_stride * i + 9]; // r_i / I_i
        double* a = B.acc_of(i);
        a[3] -= qi * cx, a[4] -= qi * cy, a[5] -= qi * cz;
    }
    static void add_rolling_i(Bodies& B, std::size_t i, double mx, double my, double mz) {
        double* a = B.acc_of(i);
        a[3] += B.inv_I[i] * mx, a[4] += B.inv_I[i] * my, a[5] += B.inv_I[i] * mz;
    }

    // A frictional wall pair's reads of its body and contact, requested
    // wall_ahead pairs ahead when the bodies are beyond the caches
    // (friction_far_bodies): a wall's bodies (a bed's bottom layer) lie
    // scattered over the arrays, a dozen lines a body, so that without it
    // each pair waits on memory several times over.
    static constexpr std::size_t wall_ahead = 8;
    static void prefetch_wall(const Bodies& B, const PairSet<WallCandidate>& S, std::size_t k) {
        const auto i = static_cast<std::size_t>(S.keys[k].body);
        for (const double* p :
             {B.x.data(), B.y.data(), B.z.data(), B.r.data(), B.m.data(), B.inv_m.data()})
            __builtin_prefetch(p + i);
        const double* q = B.kin.data() + Bodies::kin_stride * i;
        __builtin_prefetch(q), __builtin_prefetch(q + 8);
        __builtin_prefetch(B.acc.data() + Bodies::acc_stride * i, 1);
        const auto slot = static_cast<std::size_t>(std::max(S.episode[k], std::int32_t{0}));
        __builtin_prefetch(S.pool.data() + slot, 1);
        __builtin_prefetch(S.spring.data() + slot, 1);
    }

    // Wall pairs [k0, k1), each force added to its body.
    template <bool Track>
    [[gnu::noinline]] DEMLAB_HOT void scatter_walls(Bodies& B, ContactLayer& C,
                                                    const EvalContext& e, std::size_t k0,
                                                    std::size_t k1, TrackLog& wout) {
        double fx, fy, fz, cx, cy, cz, mx, my, mz;
        [[maybe_unused]] const bool far = B.n >= far_bodies;
        for (std::size_t k = k0; k < k1; ++k) {
            const auto i = static_cast<std::size_t>(C.walls.keys[k].body);
            if constexpr (Fric) {
                if (far && k + wall_ahead < k1) prefetch_wall(B, C.walls, k + wall_ahead);
                if (wall_force_friction<L, ForceEnd>(e, C.walls, k, walls, wall_law_of(C.walls, k),
                                                     wall_friction_of(C.walls, k), fx, fy, fz, cx,
                                                     cy, cz, mx, my, mz, wout)) {
                    add_force(B, i, fx, fy, fz);
                    add_torque_i(B, i, cx, cy, cz);
                    if (rolling) add_rolling_i(B, i, mx, my, mz);
                }
            } else if (wall_force<L, ForceEnd, Track>(e, C.walls, k, walls, wall_law_of(C.walls, k),
                                                      fx, fy, fz, wout)) {
                add_force(B, i, fx, fy, fz);
            }
        }
    }

    template <bool Track>
    void gather(Bodies& B, ContactLayer& C, const EvalContext& e) {
        logs.resize(static_cast<std::size_t>(2 * threads));
        cross_logs.resize(static_cast<std::size_t>(threads));
        if (C.owners() != threads) index_layer(C, B.n, threads);
        DEMLAB_OMP(parallel num_threads(threads))
        team<Track>(B, C, e, 0.0);
    }

    // Run by every thread of a parallel region (C indexed for as many
    // owners): the forces of its cross pairs into C's arrays, a barrier, then
    // its bodies' accelerations: gravity, the incoming cross forces, its own
    // pairs scattered (the cross ones from the arrays), its wall pairs; with
    // h2 != 0 the free bodies' closing kick v += h2 a follows.
    template <bool Track>
    DEMLAB_HOT void team(Bodies& B, ContactLayer& C, const EvalContext& e, double h2) {
        const int t = thread_index();
        const auto ut = static_cast<std::size_t>(t);
        TrackLog& xout = cross_logs[ut];
        for (auto q = static_cast<std::size_t>(C.cross_start[ut]);
             q < static_cast<std::size_t>(C.cross_start[ut + 1]); ++q) {
            const auto k = static_cast<std::size_t>(C.cross[q]);
            if constexpr (Fric)
                C.touch[q] = pair_force_friction<L, ForceEnd, Periodic>(
                    e, C.pairs, k, law_of(C.pairs, k), friction_of(C.pairs, k), C.fx[q], C.fy[q],
                    C.fz[q], C.cx[q], C.cy[q], C.cz[q], C.mx[q], C.my[q], C.mz[q], xout);
            else
                C.touch[q] = pair_force<L, ForceEnd, Periodic, Track>(
                    e, C.pairs, k, law_of(C.pairs, k), C.fx[q], C.fy[q], C.fz[q], xout);
        }
        const int b0 = C.part[ut], b1 = C.part[ut + 1];
        init_accel(B, b0, b1);
        DEMLAB_OMP(barrier)
        for (auto s = static_cast<std::size_t>(C.in_start[ut]);
             s < static_cast<std::size_t>(C.in_start[ut + 1]); ++s) {
            const auto q = static_cast<std::size_t>(C.incoming[s]);
            if (!C.touch[q]) continue;
            const auto j =
                static_cast<std::size_t>(C.pairs.keys[static_cast<std::size_t>(C.cross[q])].j);
            add_force(B, j, -C.fx[q], -C.fy[q], -C.fz[q]);
            if constexpr (Fric) {
                const double qj = B.kin[Bodies::kin_stride * j + 9];
                double* a = B.acc_of(j);
                a[3] -= qj * C.cx[q], a[4] -= qj * C.cy[q], a[5] -= qj * C.cz[q];
                if (rolling) {
                    a[3] -= B.inv_I[j] * C.mx[q], a[4] -= B.inv_I[j] * C.my[q];
                    a[5] -= B.inv_I[j] * C.mz[q];
                }
            }
        }
        scatter_pairs<Track>(B, C, e, static_cast<std::size_t>(C.pair_start[ut]),
                             static_cast<std::size_t>(C.pair_start[ut + 1]), b1,
                             static_cast<std::size_t>(C.cross_start[ut]), logs[ut]);
        scatter_walls<Track>(B, C, e, static_cast<std::size_t>(C.wall_start[ut]),
                             static_cast<std::size_t>(C.wall_start[ut + 1]),
                             logs[static_cast<std::size_t>(threads + t)]);
        if (h2 != 0) closing_kick(B, b0, std::min(b1, B.nfree), h2);
    }

    // Bodies [b0, b1): the closing kick v += h2 a (and w += h2 alpha).
    static void closing_kick(Bodies& B, int b0, int b1, double h2) {
        for (int b = b0; b < b1; ++b) {
            const auto u = static_cast<std::size_t>(b);
            if constexpr (Fric) {
                const double* a = B.acc_of(u);
                B.vx[u] += h2 * a[0], B.vy[u] += h2 * a[1], B.vz[u] += h2 * a[2];
                B.wx[u] += h2 * a[3], B.wy[u] += h2 * a[4], B.wz[u] += h2 * a[5];
            } else {
                B.vx[u] += h2 * B.ax[u], B.vy[u] += h2 * B.ay[u], B.vz[u] += h2 * B.az[u];
            }
        }
    }

    // Bodies [b0, b1): the previous step's closing kick h0 (when h0 != 0),
    // kick h1, drift dt, predicted velocity v + h2 a (when
    // h2 != 0), and with Fric their B.kin and B.pos (the forces then see B.p*,
    // B.pw* when h2 != 0, else B.v*, B.w*); returns their largest squared
    // displacement from (x0, y0, z0). With Reset, each body's
    // accelerations are then set as init_accel sets them (gravity g).
    // With Fric and a vector kernel, the bodies in whole groups of four go
    // through friction_kick_avx2 (the same bits), the rest through the loop
    // below.
    // keep_p false lets it leave B.p* and B.pw* stale (they are then only
    // in kin; the scalar loop writes them all the same).
    template <bool Reset = false>
    double kick_drift(Bodies& B, int b0, int b1, const double* x0, const double* y0,
                      const double* z0, double h0, double h1, double dt, double h2,
                      [[maybe_unused]] bool keep_p,
                      [[maybe_unused]] const Vec3& g = Vec3::Zero()) const {
        double *x = B.x.data(), *y = B.y.data(), *z = B.z.data();
        double *vx = B.vx.data(), *vy = B.vy.data(), *vz = B.vz.data();
        double *px = B.px.data(), *py = B.py.data(), *pz = B.pz.data();
        double m = 0;
        if constexpr (!Fric) {
            double *ax = B.ax.data(), *ay = B.ay.data(), *az = B.az.data();
            for (int k = b0; k < b1; ++k) {
                if (h0 != 0) vx[k] += h0 * ax[k], vy[k] += h0 * ay[k], vz[k] += h0 * az[k];
                vx[k] += h1 * ax[k], vy[k] += h1 * ay[k], vz[k] += h1 * az[k];
                x[k] += dt * vx[k], y[k] += dt * vy[k], z[k] += dt * vz[k];
                if (h2 != 0)
                    px[k] = vx[k] + h2 * ax[k], py[k] = vy[k] + h2 * ay[k],
                    pz[k] = vz[k] + h2 * az[k];
                if constexpr (Reset) ax[k] = g.x(), ay[k] = g.y(), az[k] = g.z();
                const double dx = x[k] - x0[k], dy = y[k] - y0[k], dz = z[k] - z0[k];
                m = std::max(m, dx * dx + dy * dy + dz * dz);
            }
        } else { // one pass over each body's state, acc, kin and pos
            double *wx = B.wx.data(), *wy = B.wy.data(), *wz = B.wz.data();
            double *qx = B.pwx.data(), *qy = B.pwy.data(), *qz = B.pwz.data();
            const double *r = B.r.data(), *inv_I = B.inv_I.data();
            const double* inv_m = B.inv_m.data();
            double *kin = B.kin.data(), *pos = B.pos.data(), *acc = B.acc.data();
            if (kernel != FrictionKernel::scalar && b1 - b0 >= 4) {
                const FrictionKick a{.x = x,
                                     .y = y,
                                     .z = z,
                                     .vx = vx,
                                     .vy = vy,
                                     .vz = vz,
                                     .wx = wx,
                                     .wy = wy,
                                     .wz = wz,
                                     .px = px,
                                     .py = py,
                                     .pz = pz,
                                     .qx = qx,
                                     .qy = qy,
                                     .qz = qz,
                                     .x0 = x0,
                                     .y0 = y0,
                                     .z0 = z0,
                                     .r = r,
                                     .inv_I = inv_I,
                                     .inv_m = inv_m,
                                     .kin = kin,
                                     .pos = pos,
                                     .acc = acc,
                                     .h0 = h0,
                                     .h1 = h1,
                                     .dt = dt,
                                     .h2 = h2,
                                     .reset = Reset,
                                     .gx = g.x(),
                                     .gy = g.y(),
                                     .gz = g.z(),
                                     .stream = B.n >= far_bodies,
                                     .keep_p = keep_p};
                const int groups = (b1 - b0) / 4;
                m = friction_kick_avx2(a, static_cast<std::size_t>(b0),
                                       static_cast<std::size_t>(groups));
                b0 += 4 * groups;
            }
            for (int k = b0; k < b1; ++k) {
                double* a = acc + Bodies::acc_stride * static_cast<std::size_t>(k);
                if (h0 != 0) {
                    vx[k] += h0 * a[0], vy[k] += h0 * a[1], vz[k] += h0 * a[2];
                    wx[k] += h0 * a[3], wy[k] += h0 * a[4], wz[k] += h0 * a[5];
                }
                vx[k] += h1 * a[0], vy[k] += h1 * a[1], vz[k] += h1 * a[2];
                x[k] += dt * vx[k], y[k] += dt * vy[k], z[k] += dt * vz[k];
                wx[k] += h1 * a[3], wy[k] += h1 * a[4], wz[k] += h1 * a[5];
                double* q = kin + Bodies::kin_stride * static_cast<std::size_t>(k);
                q[0] = vx[k], q[1] = vy[k], q[2] = vz[k];
                q[3] = r[k] * wx[k], q[4] = r[k] * wy[k], q[5] = r[k] * wz[k];
                if (h2 != 0) {
                    px[k] = vx[k] + h2 * a[0], py[k] = vy[k] + h2 * a[1], pz[k] = vz[k] + h2 * a[2];
                    qx[k] = wx[k] + h2 * a[3], qy[k] = wy[k] + h2 * a[4], qz[k] = wz[k] + h2 * a[5];
                    q[6] = r[k] * qx[k], q[7] = r[k] * qy[k], q[8] = r[k] * qz[k];
                    q[10] = px[k], q[11] = py[k], q[12] = pz[k];
                } else {
                    q[6] = q[3], q[7] = q[4], q[8] = q[5];
                    q[10] = vx[k], q[11] = vy[k], q[12] = vz[k];
                }
                q[9] = r[k] * inv_I[k], q[13] = inv_m[k];
                double* o = pos + Bodies::pos_stride * static_cast<std::size_t>(k);
                o[0] = x[k], o[1] = y[k], o[2] = z[k], o[3] = r[k];
                if constexpr (Reset)
                    a[0] = g.x(), a[1] = g.y(), a[2] = g.z(), a[3] = a[4] = a[5] = 0;
                const double dx = x[k] - x0[k], dy = y[k] - y0[k], dz = z[k] - z0[k];
                m = std::max(m, dx * dx + dy * dy + dz * dz);
            }
        }
        return m;
    }
};

} // namespace demlab::dem
