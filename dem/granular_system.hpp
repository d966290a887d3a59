// The accelerations of a many-body scene over its contact set: one thread
// scatters each pair's force onto its two bodies in list order; several
// threads compute the pair forces into per-pair arrays and then gather them
// per body. Both add a body's forces in the same order (granular.hpp), so
// the result does not depend on the thread count. Episode ends found by a
// thread go to its own buffer; the buffers are joined in pair order.
#pragma once
#include "dem/granular_forces.hpp"
#include "dem/granular_friction.hpp"

#include "dem/omp.hpp"

#include <algorithm>
#include <array>
#include <exception>
#include <vector>

namespace demlab::dem {

/// The pairs of a run and what the gather needs of them.
struct ContactLayer {
    PairSet<Candidate> pairs;
    PairSet<WallCandidate> walls;
    // per body: [first[b], first[b+1]) its pairs as body i (the list is
    // sorted by i); as_j[as_j_start[b] .. as_j_start[b+1]) its pairs as j;
    // [wall_first[b], wall_first[b+1]) its wall pairs. Built for threads > 1.
    std::vector<std::int32_t> first, as_j_start, as_j, wall_first;
    std::vector<double> fx, fy, fz, wfx, wfy, wfz; // per-pair forces (threads > 1)
    std::vector<std::uint8_t> touch, wtouch;
    // a frictional run's per-pair n x (tangential force), for the torques
    // (threads > 1)
    bool torques = false;
    std::vector<double> cx, cy, cz, wcx, wcy, wcz;
    std::vector<double> mx, my, mz, wmx, wmy, wmz; // rolling torques on body i
    std::size_t bytes() const {
        std::size_t s = pairs.bytes() + walls.bytes();
        for (const auto* v : {&first, &as_j_start, &as_j, &wall_first})
            s += v->capacity() * sizeof(std::int32_t);
        for (const auto* v : {&fx, &fy, &fz, &wfx, &wfy, &wfz, &cx, &cy, &cz, &wcx, &wcy, &wcz, &mx,
                              &my, &mz, &wmx, &wmy, &wmz})
            s += v->capacity() * sizeof(double);
        return s + touch.capacity() + wtouch.capacity();
    }
};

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
    std::vector<double> moved; // per thread: largest squared displacement of its bodies
    long pair_evals = 0;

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

    void init_accel(Bodies& B) const {
        for (int k = 0; k < B.n; ++k) {
            const bool free = k < B.nfree;
            B.ax[static_cast<std::size_t>(k)] = free ? g.x() : 0.0;
            B.ay[static_cast<std::size_t>(k)] = free ? g.y() : 0.0;
            B.az[static_cast<std::size_t>(k)] = free ? g.z() : 0.0;
        }
        if constexpr (Fric)
            for (auto* a : {&B.awx, &B.awy, &B.awz})
                std::fill(a->begin(), a->end(), 0.0);
    }

    /// B.a* = gravity + contact forces / mass at B.x* and the velocities of
    /// e; with Track, the pairs' tracks follow (an evaluation at a step's
    /// end, as the splitting's).
    template <bool Track = true>
    void accel(Bodies& B, ContactLayer& C, const EvalContext& e) {
        pair_evals += static_cast<long>(C.pairs.size() + C.walls.size());
        if (threads <= 1)
            scatter<Track>(B, C, e);
        else
            gather<Track>(B, C, e);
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

    /// One step of a splitting scheme: kick h1, drift e.dt and the
    /// predicted velocity v + h2 a (h2 != 0), `rebuild()` when some free
    /// body has moved more than sqrt(limit_sq) from (x0, y0, z0) (the
    /// check fused into the drift), the forces at the new positions
    /// (tracked), and the closing kick h2. On several threads the whole step
    /// is one parallel region: the drift and the check over contiguous
    /// ranges of bodies, the rebuild on one thread (an exception it throws
    /// is re-thrown after the region), the gather with the kick fused in.
    /// The check is a max, which no order changes: the result does not
    /// depend on the thread count.
    template <class Rebuild>
    void splitting_step(Bodies& B, ContactLayer& C, const EvalContext& e, const double* x0,
                        const double* y0, const double* z0, double limit_sq, double h1, double h2,
                        Rebuild&& rebuild) {
        const int T = threads, nf = B.nfree;
        if (T <= 1) {
            if (!(kick_drift(B, 0, nf, x0, y0, z0, h1, e.dt, h2) <= limit_sq)) rebuild();
            accel(B, C, e);
            if (h2 != 0)
                for (int k = 0; k < nf; ++k) {
                    const auto u = static_cast<std::size_t>(k);
                    B.vx[u] += h2 * B.ax[u], B.vy[u] += h2 * B.ay[u], B.vz[u] += h2 * B.az[u];
                    if constexpr (Fric)
                        B.wx[u] += h2 * B.awx[u], B.wy[u] += h2 * B.awy[u],
                            B.wz[u] += h2 * B.awz[u];
                }
            return;
        }
        logs.resize(static_cast<std::size_t>(2 * T));
        moved.assign(static_cast<std::size_t>(T), 0.0);
        std::exception_ptr failed;
        DEMLAB_OMP(parallel num_threads(T))
        {
            const int t = thread_index(), nt = thread_count();
            moved[static_cast<std::size_t>(t)] =
                kick_drift(B, nf * t / nt, nf * (t + 1) / nt, x0, y0, z0, h1, e.dt, h2);
            DEMLAB_OMP(barrier)
            double m = 0;
            for (int u = 0; u < nt; ++u)
                m = std::max(m, moved[static_cast<std::size_t>(u)]);
            if (!(m <= limit_sq)) { // the same branch on every thread
                DEMLAB_OMP(single)
                {
                    try {
                        rebuild();
                    } catch (...) {
                        failed = std::current_exception();
                    }
                }
            }
            if (!failed) gather_team<true>(B, C, e, h2);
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
            TrackLog& log = logs[u];
            for (const Ended& x : log.ended)
                f(x);
            if (u < half)
                C.pairs.commit(log);
            else
                C.walls.commit(log);
            clear_log(log.ended, log.ended.size());
        }
    }

private:
    template <bool Track>
    DEMLAB_HOT void scatter(Bodies& B, ContactLayer& C, const EvalContext& e) {
        logs.resize(static_cast<std::size_t>(2 * threads));
        TrackLog& out = logs[0];
        TrackLog& wout = logs[static_cast<std::size_t>(threads)];
        init_accel(B);
        if constexpr (Fric) {
            scatter_friction(B, C, e, out, wout);
            return;
        }
        double fx, fy, fz;
        const std::size_t np = C.pairs.size();
        for (std::size_t k = 0; k < np; ++k) {
            if (pair_force<L, ForceEnd, Periodic, Track>(e, C.pairs, k, law_of(C.pairs, k), fx, fy,
                                                         fz, out)) {
                const Candidate& c = C.pairs.keys[k];
                const auto i = static_cast<std::size_t>(c.i), j = static_cast<std::size_t>(c.j);
                B.ax[i] += B.inv_m[i] * fx;
                B.ay[i] += B.inv_m[i] * fy;
                B.az[i] += B.inv_m[i] * fz;
                B.ax[j] -= B.inv_m[j] * fx;
                B.ay[j] -= B.inv_m[j] * fy;
                B.az[j] -= B.inv_m[j] * fz;
            }
        }
        const std::size_t nw = C.walls.size();
        for (std::size_t k = 0; k < nw; ++k) {
            if (wall_force<L, ForceEnd, Track>(e, C.walls, k, walls, wall_law_of(C.walls, k), fx,
                                               fy, fz, wout)) {
                const WallCandidate& c = C.walls.keys[k];
                const auto i = static_cast<std::size_t>(c.body);
                B.ax[i] += B.inv_m[i] * fx;
                B.ay[i] += B.inv_m[i] * fy;
                B.az[i] += B.inv_m[i] * fz;
            }
        }
    }

    // The frictional scatter: forces and torques, one thread.
    DEMLAB_HOT void scatter_friction(Bodies& B, ContactLayer& C, const EvalContext& e,
                                     TrackLog& out, TrackLog& wout) {
        double fx, fy, fz, cx, cy, cz, mx, my, mz;
        const std::size_t np = C.pairs.size();
        for (std::size_t k = 0; k < np; ++k) {
            if (pair_force_friction<L, ForceEnd, Periodic>(e, C.pairs, k, law_of(C.pairs, k),
                                                           friction_of(C.pairs, k), fx, fy, fz, cx,
                                                           cy, cz, mx, my, mz, out)) {
                const Candidate& c = C.pairs.keys[k];
                const auto i = static_cast<std::size_t>(c.i), j = static_cast<std::size_t>(c.j);
                B.ax[i] += B.inv_m[i] * fx, B.ay[i] += B.inv_m[i] * fy, B.az[i] += B.inv_m[i] * fz;
                B.ax[j] -= B.inv_m[j] * fx, B.ay[j] -= B.inv_m[j] * fy, B.az[j] -= B.inv_m[j] * fz;
                const double qi = B.r[i] * B.inv_I[i], qj = B.r[j] * B.inv_I[j];
                B.awx[i] -= qi * cx, B.awy[i] -= qi * cy, B.awz[i] -= qi * cz;
                B.awx[j] -= qj * cx, B.awy[j] -= qj * cy, B.awz[j] -= qj * cz;
                B.awx[i] += B.inv_I[i] * mx, B.awy[i] += B.inv_I[i] * my;
                B.awz[i] += B.inv_I[i] * mz;
                B.awx[j] -= B.inv_I[j] * mx, B.awy[j] -= B.inv_I[j] * my;
                B.awz[j] -= B.inv_I[j] * mz;
            }
        }
        const std::size_t nw = C.walls.size();
        for (std::size_t k = 0; k < nw; ++k) {
            if (wall_force_friction<L, ForceEnd>(e, C.walls, k, walls, wall_law_of(C.walls, k),
                                                 wall_friction_of(C.walls, k), fx, fy, fz, cx, cy,
                                                 cz, mx, my, mz, wout)) {
                const auto i = static_cast<std::size_t>(C.walls.keys[k].body);
                B.ax[i] += B.inv_m[i] * fx, B.ay[i] += B.inv_m[i] * fy, B.az[i] += B.inv_m[i] * fz;
                const double qi = B.r[i] * B.inv_I[i];
                B.awx[i] -= qi * cx, B.awy[i] -= qi * cy, B.awz[i] -= qi * cz;
                B.awx[i] += B.inv_I[i] * mx, B.awy[i] += B.inv_I[i] * my;
                B.awz[i] += B.inv_I[i] * mz;
            }
        }
    }

    template <bool Track>
    void gather(Bodies& B, ContactLayer& C, const EvalContext& e) {
        logs.resize(static_cast<std::size_t>(2 * threads));
        DEMLAB_OMP(parallel num_threads(threads))
        gather_team<Track>(B, C, e, 0.0);
    }

    // Run by every thread of a parallel region: each thread's contiguous
    // range of pairs (logs joined in pair order), a barrier, then each body
    // sums its own forces in the scatter's order; with h2 != 0 the free
    // bodies' closing kick v += h2 a follows at once.
    template <bool Track>
    DEMLAB_HOT void gather_team(Bodies& B, ContactLayer& C, const EvalContext& e, double h2) {
        const auto np = static_cast<std::int64_t>(C.pairs.size());
        const auto nw = static_cast<std::int64_t>(C.walls.size());
        const int t = thread_index(), nt = thread_count();
        TrackLog& out = logs[static_cast<std::size_t>(t)];
        const std::int64_t p0 = np * t / nt, p1 = np * (t + 1) / nt;
        for (std::int64_t k = p0; k < p1; ++k) {
            const auto u = static_cast<std::size_t>(k);
            if constexpr (Fric)
                C.touch[u] = pair_force_friction<L, ForceEnd, Periodic>(
                    e, C.pairs, u, law_of(C.pairs, u), friction_of(C.pairs, u), C.fx[u], C.fy[u],
                    C.fz[u], C.cx[u], C.cy[u], C.cz[u], C.mx[u], C.my[u], C.mz[u], out);
            else
                C.touch[u] = pair_force<L, ForceEnd, Periodic, Track>(
                    e, C.pairs, u, law_of(C.pairs, u), C.fx[u], C.fy[u], C.fz[u], out);
        }
        TrackLog& wout = logs[static_cast<std::size_t>(threads + t)];
        const std::int64_t w0 = nw * t / nt, w1 = nw * (t + 1) / nt;
        for (std::int64_t k = w0; k < w1; ++k) {
            const auto u = static_cast<std::size_t>(k);
            if constexpr (Fric)
                C.wtouch[u] = wall_force_friction<L, ForceEnd>(
                    e, C.walls, u, walls, wall_law_of(C.walls, u), wall_friction_of(C.walls, u),
                    C.wfx[u], C.wfy[u], C.wfz[u], C.wcx[u], C.wcy[u], C.wcz[u], C.wmx[u], C.wmy[u],
                    C.wmz[u], wout);
            else
                C.wtouch[u] =
                    wall_force<L, ForceEnd, Track>(e, C.walls, u, walls, wall_law_of(C.walls, u),
                                                   C.wfx[u], C.wfy[u], C.wfz[u], wout);
        }
        DEMLAB_OMP(barrier)
        DEMLAB_OMP(for schedule(static))
        for (int b = 0; b < B.n; ++b) {
            const auto u = static_cast<std::size_t>(b);
            const bool free = b < B.nfree;
            double ax = free ? g.x() : 0.0, ay = free ? g.y() : 0.0, az = free ? g.z() : 0.0;
            const double im = B.inv_m[u];
            for (std::int32_t q = C.as_j_start[u]; q < C.as_j_start[u + 1]; ++q) {
                const auto k = static_cast<std::size_t>(C.as_j[static_cast<std::size_t>(q)]);
                if (!C.touch[k]) continue;
                ax -= im * C.fx[k];
                ay -= im * C.fy[k];
                az -= im * C.fz[k];
            }
            for (std::int32_t q = C.first[u]; q < C.first[u + 1]; ++q) {
                const auto k = static_cast<std::size_t>(q);
                if (!C.touch[k]) continue;
                ax += im * C.fx[k];
                ay += im * C.fy[k];
                az += im * C.fz[k];
            }
            for (std::int32_t q = C.wall_first[u]; q < C.wall_first[u + 1]; ++q) {
                const auto k = static_cast<std::size_t>(q);
                if (!C.wtouch[k]) continue;
                ax += im * C.wfx[k];
                ay += im * C.wfy[k];
                az += im * C.wfz[k];
            }
            B.ax[u] = ax;
            B.ay[u] = ay;
            B.az[u] = az;
            if (h2 != 0 && free) B.vx[u] += h2 * ax, B.vy[u] += h2 * ay, B.vz[u] += h2 * az;
            if constexpr (Fric) gather_torque(B, C, u, h2 != 0 && free ? h2 : 0.0);
        }
    }

    // Body u's angular acceleration from its pairs' n x Ft, in the order of
    // the forces (as j, as i, walls), and its closing kick h2.
    static void gather_torque(Bodies& B, const ContactLayer& C, std::size_t u, double h2) {
        double tx = 0, ty = 0, tz = 0;
        const double q = B.r[u] * B.inv_I[u], iI = B.inv_I[u];
        for (std::int32_t s = C.as_j_start[u]; s < C.as_j_start[u + 1]; ++s) {
            const auto k = static_cast<std::size_t>(C.as_j[static_cast<std::size_t>(s)]);
            if (!C.touch[k]) continue;
            tx -= q * C.cx[k], ty -= q * C.cy[k], tz -= q * C.cz[k];
            tx -= iI * C.mx[k], ty -= iI * C.my[k], tz -= iI * C.mz[k];
        }
        for (std::int32_t s = C.first[u]; s < C.first[u + 1]; ++s) {
            const auto k = static_cast<std::size_t>(s);
            if (!C.touch[k]) continue;
            tx -= q * C.cx[k], ty -= q * C.cy[k], tz -= q * C.cz[k];
            tx += iI * C.mx[k], ty += iI * C.my[k], tz += iI * C.mz[k];
        }
        for (std::int32_t s = C.wall_first[u]; s < C.wall_first[u + 1]; ++s) {
            const auto k = static_cast<std::size_t>(s);
            if (!C.wtouch[k]) continue;
            tx -= q * C.wcx[k], ty -= q * C.wcy[k], tz -= q * C.wcz[k];
            tx += iI * C.wmx[k], ty += iI * C.wmy[k], tz += iI * C.wmz[k];
        }
        B.awx[u] = tx, B.awy[u] = ty, B.awz[u] = tz;
        if (h2 != 0) B.wx[u] += h2 * tx, B.wy[u] += h2 * ty, B.wz[u] += h2 * tz;
    }

    // Bodies [b0, b1): kick h1, drift dt, predicted velocity v + h2 a (when
    // h2 != 0); returns their largest squared displacement from (x0, y0, z0).
    static double kick_drift(Bodies& B, int b0, int b1, const double* x0, const double* y0,
                             const double* z0, double h1, double dt, double h2) {
        double *x = B.x.data(), *y = B.y.data(), *z = B.z.data();
        double *vx = B.vx.data(), *vy = B.vy.data(), *vz = B.vz.data();
        const double *ax = B.ax.data(), *ay = B.ay.data(), *az = B.az.data();
        double *px = B.px.data(), *py = B.py.data(), *pz = B.pz.data();
        double m = 0;
        for (int k = b0; k < b1; ++k) {
            vx[k] += h1 * ax[k], vy[k] += h1 * ay[k], vz[k] += h1 * az[k];
            x[k] += dt * vx[k], y[k] += dt * vy[k], z[k] += dt * vz[k];
            if (h2 != 0)
                px[k] = vx[k] + h2 * ax[k], py[k] = vy[k] + h2 * ay[k], pz[k] = vz[k] + h2 * az[k];
            const double dx = x[k] - x0[k], dy = y[k] - y0[k], dz = z[k] - z0[k];
            m = std::max(m, dx * dx + dy * dy + dz * dz);
        }
        if constexpr (Fric) {
            double *wx = B.wx.data(), *wy = B.wy.data(), *wz = B.wz.data();
            const double *bx = B.awx.data(), *by = B.awy.data(), *bz = B.awz.data();
            double *qx = B.pwx.data(), *qy = B.pwy.data(), *qz = B.pwz.data();
            for (int k = b0; k < b1; ++k) {
                wx[k] += h1 * bx[k], wy[k] += h1 * by[k], wz[k] += h1 * bz[k];
                if (h2 != 0)
                    qx[k] = wx[k] + h2 * bx[k], qy[k] = wy[k] + h2 * by[k],
                    qz[k] = wz[k] + h2 * bz[k];
            }
        }
        return m;
    }
};

/// The gather's index arrays and per-pair force arrays for the current set.
inline void index_layer(ContactLayer& C, int n) {
    const std::size_t nb = static_cast<std::size_t>(n);
    C.first.assign(nb + 1, 0);
    C.as_j_start.assign(nb + 1, 0);
    C.wall_first.assign(nb + 1, 0);
    for (const Candidate& c : C.pairs.keys) {
        ++C.first[static_cast<std::size_t>(c.i) + 1];
        ++C.as_j_start[static_cast<std::size_t>(c.j) + 1];
    }
    for (const WallCandidate& c : C.walls.keys)
        ++C.wall_first[static_cast<std::size_t>(c.body) + 1];
    for (std::size_t b = 0; b < nb; ++b) {
        C.first[b + 1] += C.first[b];
        C.as_j_start[b + 1] += C.as_j_start[b];
        C.wall_first[b + 1] += C.wall_first[b];
    }
    C.as_j.resize(C.pairs.size());
    std::vector<std::int32_t> fill(C.as_j_start.begin(), C.as_j_start.end() - 1);
    for (std::size_t k = 0; k < C.pairs.size(); ++k)
        C.as_j[static_cast<std::size_t>(fill[static_cast<std::size_t>(C.pairs.keys[k].j)]++)] =
            static_cast<std::int32_t>(k);
    const std::size_t np = C.pairs.size(), nw = C.walls.size();
    for (auto* v : {&C.fx, &C.fy, &C.fz})
        v->resize(np);
    for (auto* v : {&C.wfx, &C.wfy, &C.wfz})
        v->resize(nw);
    if (C.torques) {
        for (auto* v : {&C.cx, &C.cy, &C.cz, &C.mx, &C.my, &C.mz})
            v->resize(np);
        for (auto* v : {&C.wcx, &C.wcy, &C.wcz, &C.wmx, &C.wmy, &C.wmz})
            v->resize(nw);
    }
    C.touch.resize(np);
    C.wtouch.resize(nw);
}

} // namespace demlab::dem
