// The generic schemes (Runge-Kutta, Adams, backward differences, Gear) on a
// frictional many-body scene: the tangential springs and the angular
// velocities are part of the integrated state, so a scheme's stages and
// history see them as they see positions and velocities.
//
// The stepper's state x'' = a(x, x') holds three blocks of 3-vectors:
//   [0, nb)          the free bodies: x, v, a = force / m;
//   [nb, 2 nb)       their rotation: an angle nobody reads, w, dw/dt = torque / I;
//   [2 nb, 2 nb + S) the springs: their integral (read by nobody), s,
//                    ds/dt = u - (s . dn/dt) n, u the contact points' slip
//                    velocity: s follows the tangent plane as it turns, with
//                    its length changed by u alone (the model's carry, in
//                    rate form; against a wall dn/dt = 0).
// A spring entry is a pool slot of the contact-set layer (PairSet::spring,
// the open contacts), body pairs' pool first, then the walls', then for the
// step's duration one entry per pair that is not in contact but close
// enough to touch within the step ("near": a gap below what the stages can
// close), which starts at zero. A contact opened at the step's end moves its
// entry and history to its new slot; a contact that ended drops its entry;
// a list rebuild that renumbers the pool moves the entries with it. Each
// move applies to the state and to every history vector of the stepper
// (visit_state); a newborn spring's history then restarts as a smooth
// motion through its onset start (the steppers' restart).
//
// The Coulomb limit: a stage's force is the trial force -kt s - eta
// sqrt(m kt) u truncated at mu Fn (as the splitting's); at each step's end
// the spring of a contact whose trial force is outside the cone is set to
// -Ft / kt, the model's slip rule (a projection after the step, no event:
// docs/friction.md, "Every scheme on friction", for the order it permits).
#pragma once
#include "dem/granular_generic.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace demlab::dem {
namespace granular_detail {

// The trial tangential force of spring s (projected onto the tangent plane
// first) and slip velocity u, truncated at mu max(Fn, 0); true when
// truncated. kt: the spring's stiffness at this overlap.
inline bool coulomb(const Friction& fr, const Touch& t, Vec3& s, const Vec3& u, Vec3& Ft,
                    double& kt) {
    const Vec3 n(t.nx, t.ny, t.nz);
    s -= s.dot(n) * n;
    kt = fr.stiffness(t.ov);
    const double g = fr.damping != 0 ? fr.damping * std::sqrt(t.m * kt) : 0.0;
    Ft = -kt * s - g * u;
    const double limit = fr.mu * std::max(t.F, 0.0);
    const double f2 = Ft.squaredNorm();
    if (!(f2 > limit * limit)) return false;
    Ft *= limit / std::sqrt(f2);
    return true;
}

inline Vec3 slip(const Vec3& vrel, const Vec3& arot, const Touch& t) {
    double u[3];
    slip_velocity(vrel.x(), vrel.y(), vrel.z(), arot.x(), arot.y(), arot.z(), t, u);
    return {u[0], u[1], u[2]};
}

} // namespace granular_detail

template <class W, bool ForceEnd, bool Periodic>
class ManyFrictionAdapter {
public:
    using Run = ManyRun<W, ForceEnd, Periodic, true>;
    using Newton = SparseNewton;

    explicit ManyFrictionAdapter(Run& r)
        : run_(&r), nb(r.B.nfree), nfree(2 * r.B.nfree), gravity(r.scene.gravity) {
        e_ = r.e;
        e_.vx = r.B.px.data(), e_.vy = r.B.py.data(), e_.vz = r.B.pz.data();
        e_.wx = r.B.pwx.data(), e_.wy = r.B.pwy.data(), e_.wz = r.B.pwz.data();
    }

    /// The accelerations of the three blocks at state (x, v).
    void accel(const Vec3* x, const Vec3* v, Vec3* a) const {
        ++rhs_evals;
        Bodies& B = run_->B;
        ContactLayer& C = run_->C;
        auto& sys = run_->sys;
        for (int k = 0; k < nb; ++k) {
            const auto u = static_cast<std::size_t>(k);
            B.x[u] = x[k].x(), B.y[u] = x[k].y(), B.z[u] = x[k].z();
            B.px[u] = v[k].x(), B.py[u] = v[k].y(), B.pz[u] = v[k].z();
            const Vec3& w = v[nb + k];
            B.pwx[u] = w.x(), B.pwy[u] = w.y(), B.pwz[u] = w.z();
        }
        const Vec3* s = v + 2 * nb;
        Vec3* ds = a + 2 * nb;
        std::fill(ds, ds + (nfree - 2 * nb), Vec3::Zero());
        sys.init_accel(B);
        sys.pair_evals += static_cast<long>(C.pairs.size() + C.walls.size());
        const auto add = [&B](std::size_t i, double sign, const Vec3& f, const Vec3& c) {
            double* a = B.acc_of(i);
            a[0] += sign * B.inv_m[i] * f.x(), a[1] += sign * B.inv_m[i] * f.y();
            a[2] += sign * B.inv_m[i] * f.z();
            const double q = B.r[i] * B.inv_I[i]; // torque -r c on either body
            a[3] -= q * c.x(), a[4] -= q * c.y(), a[5] -= q * c.z();
        };
        for (std::size_t k = 0; k < C.pairs.size(); ++k)
            pair_contact<typename Run::L, ForceEnd, Periodic, false>(
                e_, C.pairs, k, sys.law_of(C.pairs, k), log_, [&](const Touch& t) {
                    const Vec3 n(t.nx, t.ny, t.nz);
                    Vec3 f = t.F * n, c = Vec3::Zero();
                    const Friction& fr = sys.friction_of(C.pairs, k);
                    if (fr.active()) {
                        const std::size_t i = t.i, j = t.j;
                        const Vec3 vrel(B.px[i] - B.px[j], B.py[i] - B.py[j], B.pz[i] - B.pz[j]);
                        const Vec3 arot = B.r[i] * Vec3(B.pwx[i], B.pwy[i], B.pwz[i]) +
                                          B.r[j] * Vec3(B.pwx[j], B.pwy[j], B.pwz[j]);
                        const Vec3 u = granular_detail::slip(vrel, arot, t);
                        const std::int32_t q = pidx[k];
                        Vec3 sp = q >= 0 ? s[q] : Vec3::Zero();
                        Vec3 Ft;
                        double kt;
                        granular_detail::coulomb(fr, t, sp, u, Ft, kt);
                        f += Ft;
                        c = n.cross(Ft);
                        if (q >= 0) { // the normal turns at (vrel's tangential part) / distance
                            const double dist = B.r[i] + B.r[j] - t.ov;
                            const Vec3 ndot = (vrel - vrel.dot(n) * n) / dist;
                            ds[q] = u - sp.dot(ndot) * n;
                        } else {
                            ++unforeseen;
                        }
                    }
                    add(t.i, 1, f, c);
                    add(t.j, -1, f, c);
                });
        for (std::size_t k = 0; k < C.walls.size(); ++k)
            wall_contact<typename Run::L, ForceEnd, false>(
                e_, C.walls, k, sys.walls, sys.wall_law_of(C.walls, k), log_, [&](const Touch& t) {
                    const Vec3 n(t.nx, t.ny, t.nz);
                    Vec3 f = t.F * n, c = Vec3::Zero();
                    const Friction& fr = sys.wall_friction_of(C.walls, k);
                    if (fr.active()) {
                        const std::size_t i = t.i;
                        const Vec3 u =
                            granular_detail::slip(Vec3(B.px[i], B.py[i], B.pz[i]),
                                                  B.r[i] * Vec3(B.pwx[i], B.pwy[i], B.pwz[i]), t);
                        const std::int32_t q = widx[k];
                        Vec3 sp = q >= 0 ? s[q] : Vec3::Zero();
                        Vec3 Ft;
                        double kt;
                        granular_detail::coulomb(fr, t, sp, u, Ft, kt);
                        f += Ft;
                        c = n.cross(Ft);
                        if (q >= 0)
                            ds[q] = u;
                        else
                            ++unforeseen;
                    }
                    add(t.i, 1, f, c);
                });
        for (int k = 0; k < nb; ++k) {
            const auto u = static_cast<std::size_t>(k);
            a[k] = B.a(u);
            a[nb + k] = B.alpha(u);
        }
    }

    Run* run_;
    int nb;    // free bodies
    int nfree; // integrated entries: bodies, rotations, springs (what the steppers loop over)
    Vec3 gravity;
    mutable long rhs_evals = 0, jacobian_evals = 0;
    mutable long unforeseen = 0; // touching frictional pairs without a spring entry (none expected)
    // the spring block's layout: per body pair and per wall pair, its entry
    // in the block or -1
    std::vector<std::int32_t> pidx, widx;

private:
    EvalContext e_; // velocities from p*, angular velocities from pw*
    mutable TrackLog log_;
};

namespace granular_detail {

// v's block [base, ...) remapped: its entry q takes the old entry
// |from[q]| - 1, negated when from[q] < 0 (a spring turned with its pair),
// or zero (from[q] = 0); the entries after the new block are zeroed.
inline void remap_block(std::vector<Vec3>& v, std::size_t base,
                        const std::vector<std::int64_t>& from, std::vector<Vec3>& old) {
    old.assign(v.begin() + static_cast<std::ptrdiff_t>(std::min(base, v.size())), v.end());
    v.resize(std::max(v.size(), base + from.size()), Vec3::Zero());
    for (std::size_t q = 0; q < from.size(); ++q) {
        const std::int64_t f = from[q];
        v[base + q] = f == 0  ? Vec3(Vec3::Zero())
                      : f > 0 ? old[static_cast<std::size_t>(f - 1)]
                              : Vec3(-old[static_cast<std::size_t>(-f - 1)]);
    }
    for (std::size_t q = base + from.size(); q < v.size(); ++q)
        v[q].setZero();
}

// v[base + k] = old v[base + order[k]] for k < order.size().
inline void permute_block(std::vector<Vec3>& v, std::size_t base,
                          const std::vector<std::int32_t>& order) {
    const std::vector<Vec3> old(v.begin() + static_cast<std::ptrdiff_t>(base),
                                v.begin() + static_cast<std::ptrdiff_t>(base + order.size()));
    for (std::size_t k = 0; k < order.size(); ++k)
        v[base + k] = old[static_cast<std::size_t>(order[k])];
}

} // namespace granular_detail

/// The generic schemes' loop over a prepared frictional run.
template <class W, bool ForceEnd, bool Periodic, class St>
ManyResult run_generic_friction(ManyRun<W, ForceEnd, Periodic, true>& run, St& stepper) {
    using Adapter = ManyFrictionAdapter<W, ForceEnd, Periodic>;
    using granular_detail::remap_block;
    if (run.opt.checkpoint_steps > 0 || run.opt.resume)
        throw InputError(fmt::format(
            "--method {}: a frictional many-body run of a generic scheme does not checkpoint or "
            "resume yet (its springs' history lives in the scheme); run it whole, or use verlet "
            "or se",
            run.opt.method));
    Bodies& B = run.B;
    ContactLayer& C = run.C;
    Adapter sys(run);
    const int nb = B.nfree;
    const auto base = static_cast<std::size_t>(2 * nb);
    const double dt = run.dt, skin = run.skin;
    State s;
    s.x.assign(base, Vec3::Zero()), s.v.assign(base, Vec3::Zero());
    double v2max = 0;
    for (int k = 0; k < nb; ++k) {
        const auto u = static_cast<std::size_t>(k);
        s.x[u] = Vec3(B.x[u], B.y[u], B.z[u]);
        s.v[u] = Vec3(B.vx[u], B.vy[u], B.vz[u]);
        s.v[u + static_cast<std::size_t>(nb)] = Vec3(B.wx[u], B.wy[u], B.wz[u]);
        v2max = std::max(v2max, s.v[u].squaredNorm());
    }
    if (2 * dt * std::sqrt(v2max) >= 0.5 * skin)
        throw InputError(fmt::format(
            "--skin {:g} m: with --method {} a step's stages move a body up to 2 |v|max dt "
            "= {:.3g} m, at least half the skin; raise --skin or lower --dt",
            skin, run.opt.method, 2 * dt * std::sqrt(v2max)));

    std::vector<Vec3> scratch;
    // the spring block re-laid: every state and history vector follows
    const auto apply = [&](const std::vector<std::int64_t>& from) {
        stepper.grow(base + from.size());
        remap_block(s.x, base, from, scratch), remap_block(s.v, base, from, scratch);
        s.x.resize(base + from.size()), s.v.resize(base + from.size());
        stepper.visit_state([&](auto& m) {
            if constexpr (std::is_same_v<std::decay_t<decltype(m)>, std::vector<Vec3>>)
                remap_block(m, base, from, scratch);
        });
        sys.nfree = static_cast<int>(base + from.size());
    };
    std::vector<std::int64_t> from;
    std::vector<std::int32_t> np, nw;
    std::size_t near_first = 0;       // where the last layout's near entries began
    std::vector<std::uint8_t> bp, bw; // per pair: opened at this step's end
    // the open contacts at their pool slots, each with its entry of the
    // last layout (still numbered by the same pairs)
    const auto open_layout = [&] {
        const std::size_t P = C.pairs.pool.size(), Wp = C.walls.pool.size();
        from.assign(P + Wp, 0);
        np.assign(C.pairs.size(), -1), nw.assign(C.walls.size(), -1);
        bp.assign(C.pairs.size(), 0), bw.assign(C.walls.size(), 0);
        const auto born = [&](const std::vector<std::int32_t>& idx, std::size_t k) {
            return k >= idx.size() || idx[k] < 0 || static_cast<std::size_t>(idx[k]) >= near_first;
        };
        for (std::size_t k = 0; k < C.pairs.size(); ++k)
            if (const std::int32_t slot = C.pairs.episode[k]; slot >= 0) {
                np[k] = slot;
                bp[k] = born(sys.pidx, k);
                if (k < sys.pidx.size() && sys.pidx[k] >= 0)
                    from[static_cast<std::size_t>(slot)] = sys.pidx[k] + 1;
            }
        for (std::size_t k = 0; k < C.walls.size(); ++k)
            if (const std::int32_t slot = C.walls.episode[k]; slot >= 0) {
                nw[k] = static_cast<std::int32_t>(P) + slot;
                bw[k] = born(sys.widx, k);
                if (k < sys.widx.size() && sys.widx[k] >= 0)
                    from[P + static_cast<std::size_t>(slot)] = sys.widx[k] + 1;
            }
        sys.pidx.swap(np), sys.widx.swap(nw);
        apply(from);
    };
    // entries for the pairs that may touch within the next step (zero)
    const auto near_layout = [&] {
        const std::size_t first = C.pairs.pool.size() + C.walls.pool.size();
        near_first = first;
        const double reach = 2 * dt * std::sqrt(v2max);
        auto idx = static_cast<std::int32_t>(first);
        for (std::size_t k = 0; k < C.pairs.size(); ++k) {
            if (sys.pidx[k] >= 0) continue;
            const Candidate& c = C.pairs.keys[k];
            const auto i = static_cast<std::size_t>(c.i), j = static_cast<std::size_t>(c.j);
            Vec3 d(B.x[i] - B.x[j], B.y[i] - B.y[j], B.z[i] - B.z[j]);
            if constexpr (Periodic)
                d -= Vec3(c.image[0] * run.e.lx, c.image[1] * run.e.ly, c.image[2] * run.e.lz);
            const double R = B.r[i] + B.r[j] + 2 * reach;
            if (d.squaredNorm() < R * R) sys.pidx[k] = idx++;
        }
        const Walls& Wl = run.sys.walls;
        for (std::size_t k = 0; k < C.walls.size(); ++k) {
            if (sys.widx[k] >= 0) continue;
            const auto i = static_cast<std::size_t>(C.walls.keys[k].body);
            const auto w = static_cast<std::size_t>(C.walls.keys[k].wall);
            const double dist = (B.x[i] - Wl.px[w]) * Wl.nx[w] + (B.y[i] - Wl.py[w]) * Wl.ny[w] +
                                (B.z[i] - Wl.pz[w]) * Wl.nz[w];
            if (B.r[i] - dist > -reach) sys.widx[k] = idx++;
        }
        from.resize(static_cast<std::size_t>(idx));
        for (std::size_t q = 0; q < from.size(); ++q)
            from[q] = q < first ? static_cast<std::int64_t>(q) + 1 : 0;
        apply(from);
    };
    // At the state: a spring opened by this step's end starts at the
    // displacement since the interpolated onset, (t - onset) u, as the
    // splitting's does (the stages integrate ds/dt across the onset, a
    // jump of ds/dt from 0 to u, to O(dt) only, and in stick that error
    // would stay in the spring to the contact's end); a spring outside the
    // cone is set to -Ft / kt (the slip rule). In the state and in the
    // stepper (a multistep scheme's history of a newborn spring restarted).
    const EvalContext& es = run.e; // the state's velocities and angular velocities
    const auto truncate = [&](std::size_t q, const Friction& fr, const Touch& t, const Vec3& u,
                              double since) {
        Vec3& sp = s.v[base + q];
        bool changed = since >= 0;
        if (changed) sp = since * u;
        Vec3 Ft, proj = sp;
        double kt;
        if (granular_detail::coulomb(fr, t, proj, u, Ft, kt) && kt > 0)
            sp = -Ft / kt, changed = true;
        const int b = static_cast<int>(base + q);
        // a newborn spring's history restarts as a smooth motion through its
        // start at the rate u (a multistep scheme's past holds the jump of
        // ds/dt at the onset otherwise: first order, docs/friction.md)
        if constexpr (requires { stepper.restart(0, Vec3(), Vec3(), dt); })
            if (since >= 0) {
                stepper.restart(b, sp, u, dt);
                return;
            }
        if constexpr (requires { stepper.set_velocity(0, Vec3(), dt); })
            if (changed) stepper.set_velocity(b, sp, dt);
    };
    const auto clamp = [&](double now) {
        const std::size_t P = C.pairs.pool.size();
        for (std::size_t k = 0; k < C.pairs.size(); ++k) {
            const std::int32_t slot = C.pairs.episode[k];
            const Friction& fr = run.sys.friction_of(C.pairs, k);
            if (slot < 0 || !fr.active()) continue;
            pair_contact<typename ManyRun<W, ForceEnd, Periodic, true>::L, ForceEnd, Periodic,
                         false>(
                es, C.pairs, k, run.sys.law_of(C.pairs, k), run.sys.logs[0], [&](const Touch& t) {
                    const std::size_t i = t.i, j = t.j;
                    const Vec3 vrel(B.vx[i] - B.vx[j], B.vy[i] - B.vy[j], B.vz[i] - B.vz[j]);
                    const Vec3 arot = B.r[i] * Vec3(B.wx[i], B.wy[i], B.wz[i]) +
                                      B.r[j] * Vec3(B.wx[j], B.wy[j], B.wz[j]);
                    const auto u = static_cast<std::size_t>(slot);
                    truncate(u, fr, t, granular_detail::slip(vrel, arot, t),
                             bp[k] ? now - C.pairs.pool[u].onset : -1.0);
                });
        }
        for (std::size_t k = 0; k < C.walls.size(); ++k) {
            const std::int32_t slot = C.walls.episode[k];
            const Friction& fr = run.sys.wall_friction_of(C.walls, k);
            if (slot < 0 || !fr.active()) continue;
            wall_contact<typename ManyRun<W, ForceEnd, Periodic, true>::L, ForceEnd, false>(
                es, C.walls, k, run.sys.walls, run.sys.wall_law_of(C.walls, k),
                run.sys.logs[run.sys.logs.size() / 2], [&](const Touch& t) {
                    const std::size_t i = t.i;
                    const auto u = static_cast<std::size_t>(slot);
                    truncate(P + u, fr, t,
                             granular_detail::slip(Vec3(B.vx[i], B.vy[i], B.vz[i]),
                                                   B.r[i] * Vec3(B.wx[i], B.wy[i], B.wz[i]), t),
                             bw[k] ? now - C.walls.pool[u].onset : -1.0);
                });
        }
    };
    // the layer's springs from the state (energies, samples)
    const auto sync = [&] {
        const std::size_t P = C.pairs.pool.size();
        for (std::size_t k = 0; k < C.pairs.size(); ++k)
            if (const std::int32_t slot = C.pairs.episode[k]; slot >= 0) {
                const Vec3& v = s.v[base + static_cast<std::size_t>(slot)];
                C.pairs.spring[static_cast<std::size_t>(slot)] = {v.x(), v.y(), v.z()};
            }
        for (std::size_t k = 0; k < C.walls.size(); ++k)
            if (const std::int32_t slot = C.walls.episode[k]; slot >= 0) {
                const Vec3& v = s.v[base + P + static_cast<std::size_t>(slot)];
                C.walls.spring[static_cast<std::size_t>(slot)] = {v.x(), v.y(), v.z()};
            }
    };
    // a rebuild: the springs' entries follow their pool slots (compacted, a
    // pair turned by a memory sort turns its spring), the bodies' follow a sort
    const auto rebuild = [&](double t) {
        const std::size_t P = C.pairs.pool.size();
        for (std::size_t k = 0; k < C.pairs.size(); ++k)
            if (const std::int32_t slot = C.pairs.episode[k]; slot >= 0)
                C.pairs.spring[static_cast<std::size_t>(slot)] = {static_cast<double>(slot + 1), 0,
                                                                  0};
        for (std::size_t k = 0; k < C.walls.size(); ++k)
            if (const std::int32_t slot = C.walls.episode[k]; slot >= 0)
                C.walls.spring[static_cast<std::size_t>(slot)] = {
                    static_cast<double>(P + static_cast<std::size_t>(slot) + 1), 0, 0};
        if (run.rebuild(t)) {
            const auto nbz = static_cast<std::size_t>(nb);
            const auto both = [&](std::vector<Vec3>& m) {
                granular_detail::permute_block(m, 0, run.order);
                granular_detail::permute_block(m, nbz, run.order);
            };
            both(s.x), both(s.v);
            stepper.visit_state([&](auto& m) {
                if constexpr (std::is_same_v<std::decay_t<decltype(m)>, std::vector<Vec3>>) both(m);
            });
        }
        const std::size_t P2 = C.pairs.pool.size();
        from.assign(P2 + C.walls.pool.size(), 0);
        sys.pidx.assign(C.pairs.size(), -1), sys.widx.assign(C.walls.size(), -1);
        for (std::size_t k = 0; k < C.pairs.size(); ++k)
            if (const std::int32_t slot = C.pairs.episode[k]; slot >= 0) {
                sys.pidx[k] = slot;
                from[static_cast<std::size_t>(slot)] =
                    std::llround(C.pairs.spring[static_cast<std::size_t>(slot)].x);
            }
        for (std::size_t k = 0; k < C.walls.size(); ++k)
            if (const std::int32_t slot = C.walls.episode[k]; slot >= 0) {
                sys.widx[k] = static_cast<std::int32_t>(P2) + slot;
                from[P2 + static_cast<std::size_t>(slot)] =
                    std::llround(C.walls.spring[static_cast<std::size_t>(slot)].x);
            }
        apply(from);
        if constexpr (Periodic)
            for (int k = 0; k < nb; ++k) {
                const auto u = static_cast<std::size_t>(k);
                const Vec3 now(B.x[u], B.y[u], B.z[u]);
                const Vec3 d = now - s.x[u];
                if (d.isZero(0)) continue;
                s.x[u] = now;
                if constexpr (requires { stepper.shift(k, d); }) stepper.shift(k, d);
            }
    };

    EvalContext et = run.e; // the tracks see the state's velocities
    run.sys.track(C, et);
    run.start();
    open_layout();
    near_layout();
    stepper.reset(sys, s);

    detail::Progress progress(run.opt.progress, run.opt.method);
    for (long n = 1; n <= run.nsteps; ++n) {
        const double t = static_cast<double>(n) * dt;
        try {
            stepper.step(sys, s, dt);
        } catch (const NewtonFailure& f) {
            throw NumericalError(
                NumericalKind::newton,
                fmt::format("{}: Newton's method did not converge in step {} (ending at t = "
                            "{:.9g} s, dt = {:g} s): {} iterations, last update {:.3g}, "
                            "needed <= {:.3g} (newton_tol = {:g}); bodies in contact at the "
                            "step's start: {}",
                            run.opt.method, n, t, dt, f.iterations, f.update, f.tolerance,
                            run.opt.newton_tol, bodies_in_contact(run.names, B, C)));
        }
        v2max = 0;
        for (int k = 0; k < nb; ++k) {
            const auto u = static_cast<std::size_t>(k);
            B.x[u] = s.x[u].x(), B.y[u] = s.x[u].y(), B.z[u] = s.x[u].z();
            B.vx[u] = s.v[u].x(), B.vy[u] = s.v[u].y(), B.vz[u] = s.v[u].z();
            const Vec3& w = s.v[u + static_cast<std::size_t>(nb)];
            B.wx[u] = w.x(), B.wy[u] = w.y(), B.wz[u] = w.z();
            v2max = std::max(v2max, s.v[u].squaredNorm());
        }
        et.t = t;
        run.sys.track(C, et);
        run.drain();
        open_layout();
        clamp(t);
        const double reach = 0.5 * skin - 2 * dt * std::sqrt(v2max);
        if (!(reach > 0 && run.moved_sq() <= reach * reach)) rebuild(t);
        near_layout();
        sync();
        run.end_of_step(n, t);
        if ((n & 1023) == 0) progress.tick(n, run.nsteps);
    }
    if (sys.unforeseen > 0)
        throw NumericalError(NumericalKind::inaccuracy,
                             fmt::format("{}: {} frictional contact evaluations had no spring "
                                         "entry (a pair closer than the step's reach missed)",
                                         run.opt.method, sys.unforeseen));
    Cost& cost = run.out.result.cost;
    cost.rhs_evals = sys.rhs_evals;
    cost.jacobian_evals = sys.jacobian_evals;
    return run.finish();
}

} // namespace demlab::dem
