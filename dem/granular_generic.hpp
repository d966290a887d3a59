// The generic schemes on many bodies: Runge-Kutta, Adams, backward
// differences and Gear, the same steppers as the few-body engine's
// (stepper.hpp), driving the many-body system through an adapter.
//
// The adapter shows the structure-of-arrays bodies and the contact set as
// a stepper's system: accel(x, v, a) loads the positions and velocities of
// the free bodies into the arrays and runs the force loop without tracking
// (a stage is not a step's end); jacobian(x, v, Ax, Av) assembles the sparse
// 3x3 blocks of the touching pairs (granular_newton.hpp solves with them).
//
// The loop: per step the stepper's step, the state stored into the arrays,
// the list rebuilt when some body has moved more than half the skin less
// what a step's stages can add (2 |v|max dt), the tracks updated at the
// step's end by a pass of their own, the sample. A rebuild wraps positions
// into the periodic axes; the steppers that keep a position history move it
// with them (shift), so the wrap changes no difference the scheme forms.
#pragma once
#include "dem/granular_newton.hpp"
#include "dem/granular_run.hpp"
#include "dem/stepper.hpp"
#include "dem/system.hpp"

#include <Eigen/SparseCore>

#include <algorithm>
#include <string>
#include <vector>

namespace demlab::dem {

template <class W, bool ForceEnd, bool Periodic>
class ManyAdapter {
public:
    using Run = ManyRun<W, ForceEnd, Periodic>;
    using Newton = SparseNewton;

    explicit ManyAdapter(Run& r) : run_(&r), nfree(r.B.nfree), n(r.B.n), gravity(r.scene.gravity) {
        e_ = r.e;
        e_.vx = r.B.px.data(), e_.vy = r.B.py.data(), e_.vz = r.B.pz.data();
    }

    void accel(const Vec3* x, const Vec3* v, Vec3* a) const {
        ++rhs_evals;
        load(x, v);
        Bodies& B = run_->B;
        run_->sys.template accel<false>(B, run_->C, e_);
        const int T = run_->opt.threads;
        DEMLAB_OMP(parallel for num_threads(T) if (T > 1) schedule(static))
        for (int k = 0; k < nfree; ++k) {
            const auto u = static_cast<std::size_t>(k);
            a[k] = Vec3(B.ax[u], B.ay[u], B.az[u]);
        }
    }

    void jacobian(const Vec3* x, const Vec3* v, Newton::Matrix& Ax, Newton::Matrix& Av) const {
        ++jacobian_evals;
        load(x, v);
        tx_.clear(), tv_.clear();
        const Bodies& B = run_->B;
        const ContactLayer& C = run_->C;
        const auto& sys = run_->sys;
        for (std::size_t k = 0; k < C.pairs.size(); ++k) {
            const Candidate& c = C.pairs.keys[k];
            const auto i = static_cast<std::size_t>(c.i), j = static_cast<std::size_t>(c.j);
            Vec3 d(B.x[i] - B.x[j], B.y[i] - B.y[j], B.z[i] - B.z[j]);
            if constexpr (Periodic)
                d -= Vec3(c.image[0] * e_.lx, c.image[1] * e_.ly, c.image[2] * e_.lz);
            const double R = B.r[i] + B.r[j];
            if (!(d.squaredNorm() < R * R)) continue;
            const double dist = d.norm();
            const Vec3 nv = d / dist;
            const Vec3 w(B.px[i] - B.px[j], B.py[i] - B.py[j], B.pz[i] - B.pz[j]);
            const double ov = R - dist, rate = -w.dot(nv);
            const double m = 1.0 / (B.inv_m[i] + B.inv_m[j]);
            const auto& law = sys.law_of(C.pairs, k);
            const double F = law.force(ov, rate, m);
            if (ForceEnd && F <= e_.force_floor) continue;
            Eigen::Matrix3d Dx, Dv;
            sphere_jacobian(nv, dist, w, F, law.dforce_dx(ov, rate, m), law.dforce_dv(ov, rate, m),
                            Dx, Dv);
            // acc_i = f / m_i, acc_j = -f / m_j; f depends on x_i - x_j, v_i - v_j
            const int idx[2] = {c.i, c.j};
            const double sgn_inv[2] = {B.inv_m[i], -B.inv_m[j]};
            for (int r = 0; r < 2; ++r)
                for (int q = 0; q < 2; ++q)
                    if (idx[r] < nfree && idx[q] < nfree)
                        add(idx[r], idx[q], sgn_inv[r] * (q == 0 ? 1.0 : -1.0), Dx, Dv);
        }
        const Walls& Wl = sys.walls;
        for (std::size_t k = 0; k < C.walls.size(); ++k) {
            const WallCandidate& c = C.walls.keys[k];
            const auto i = static_cast<std::size_t>(c.body), w = static_cast<std::size_t>(c.wall);
            const Vec3 nv(Wl.nx[w], Wl.ny[w], Wl.nz[w]);
            const Vec3 ex(B.x[i] - Wl.px[w], B.y[i] - Wl.py[w], B.z[i] - Wl.pz[w]);
            const double dist = ex.dot(nv), ov = B.r[i] - dist;
            if (!(ov > 0 && (ex - dist * nv).squaredNorm() <= Wl.hw2[w])) continue;
            const double rate = -Vec3(B.px[i], B.py[i], B.pz[i]).dot(nv);
            const auto& law = sys.wall_law_of(C.walls, k);
            const double F = law.force(ov, rate, B.m[i]);
            if (ForceEnd && F <= e_.force_floor) continue;
            const Eigen::Matrix3d nn = nv * nv.transpose();
            add(c.body, c.body, B.inv_m[i], -law.dforce_dx(ov, rate, B.m[i]) * nn,
                -law.dforce_dv(ov, rate, B.m[i]) * nn);
        }
        const int m = 3 * nfree;
        Ax.resize(m, m), Av.resize(m, m);
        Ax.setFromTriplets(tx_.begin(), tx_.end());
        Av.setFromTriplets(tv_.begin(), tv_.end());
    }

    Run* run_;
    int nfree, n;
    Vec3 gravity;
    mutable long rhs_evals = 0, jacobian_evals = 0;

private:
    // positions and velocities of the free bodies into the arrays: the
    // positions the forces see, the velocities into p* (e_ reads those)
    void load(const Vec3* x, const Vec3* v) const {
        Bodies& B = run_->B;
        const int T = run_->opt.threads;
        DEMLAB_OMP(parallel for num_threads(T) if (T > 1) schedule(static))
        for (int k = 0; k < nfree; ++k) {
            const auto u = static_cast<std::size_t>(k);
            B.x[u] = x[k].x(), B.y[u] = x[k].y(), B.z[u] = x[k].z();
            B.px[u] = v[k].x(), B.py[u] = v[k].y(), B.pz[u] = v[k].z();
        }
    }
    void add(int r, int c, double s, const Eigen::Matrix3d& Dx, const Eigen::Matrix3d& Dv) const {
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) {
                tx_.emplace_back(3 * r + a, 3 * c + b, s * Dx(a, b));
                tv_.emplace_back(3 * r + a, 3 * c + b, s * Dv(a, b));
            }
    }

    EvalContext e_; // velocities from p*
    mutable std::vector<Eigen::Triplet<double>> tx_, tv_;
};

/// The scene ids of the bodies in contact at the last tracked state (for a
/// Newton failure's message), at most `most` of them.
std::string bodies_in_contact(const BodyNames& names, const Bodies& B, const ContactLayer& C,
                              std::size_t most = 8);

/// The generic schemes' loop over a prepared run.
template <class W, bool ForceEnd, bool Periodic, class St>
ManyResult run_generic(ManyRun<W, ForceEnd, Periodic>& run, St& stepper) {
    Bodies& B = run.B;
    const ManyAdapter<W, ForceEnd, Periodic> sys(run);
    const int nf = B.nfree, T = run.opt.threads;
    const double dt = run.dt, skin = run.skin;
    State s;
    s.x.resize(static_cast<std::size_t>(B.n)), s.v.resize(static_cast<std::size_t>(B.n));
    const auto state_from_arrays = [&] {
        for (int k = 0; k < B.n; ++k) {
            const auto u = static_cast<std::size_t>(k);
            s.x[u] = Vec3(B.x[u], B.y[u], B.z[u]);
            s.v[u] = Vec3(B.vx[u], B.vy[u], B.vz[u]);
        }
    };
    state_from_arrays();
    double v2max = 0;
    for (int k = 0; k < nf; ++k)
        v2max = std::max(v2max, s.v[static_cast<std::size_t>(k)].squaredNorm());
    EvalContext et = run.e; // the tracks see the state's velocities
    long n0 = 0;
    if (run.opt.resume) {
        ByteReader r(*run.opt.resume, run.opt.resume_source);
        n0 = run.load(r);
        et = run.e;
        state_from_arrays();
        stepper.reset(sys, s);
        stepper.visit_state([&](auto& m) {
            if constexpr (std::is_same_v<std::decay_t<decltype(m)>, std::vector<Vec3>>)
                r.get_sized(m, "scheme history");
            else
                r.get(m);
        });
        r.get(sys.rhs_evals), r.get(sys.jacobian_evals);
        if (!r.done()) r.mismatch("engine state");
    } else {
        if (2 * dt * std::sqrt(v2max) >= 0.5 * skin)
            throw InputError(fmt::format(
                "--skin {:g} m: with --method {} a step's stages move a body up to 2 |v|max dt "
                "= {:.3g} m, at least half the skin; raise --skin or lower --dt",
                skin, run.opt.method, 2 * dt * std::sqrt(v2max)));
        run.sys.track(run.C, et);
        run.start();
        stepper.reset(sys, s);
    }

    detail::Progress progress(run.opt.progress, run.opt.method);
    for (long n = n0 + 1; n <= run.nsteps; ++n) {
        const double t = static_cast<double>(n) * dt;
        try {
            stepper.step(sys, s, dt);
        } catch (const NewtonFailure& f) {
            throw NumericalError(
                NumericalKind::newton,
                fmt::format("{}: Newton's method did not converge in step {} (ending at t = "
                            "{:.9g} s, dt = {:g} s): {} iterations, last update {:.3g} m/s, "
                            "needed <= {:.3g} m/s (newton_tol = {:g}); bodies in contact at the "
                            "step's start: {}",
                            run.opt.method, n, t, dt, f.iterations, f.update, f.tolerance,
                            run.opt.newton_tol, bodies_in_contact(run.names, B, run.C)));
        }
        v2max = 0;
        DEMLAB_OMP(parallel for num_threads(T) if (T > 1) schedule(static) reduction(max : v2max))
        for (int k = 0; k < nf; ++k) {
            const auto u = static_cast<std::size_t>(k);
            B.x[u] = s.x[u].x(), B.y[u] = s.x[u].y(), B.z[u] = s.x[u].z();
            B.vx[u] = s.v[u].x(), B.vy[u] = s.v[u].y(), B.vz[u] = s.v[u].z();
            v2max = std::max(v2max, s.v[u].squaredNorm());
        }
        const double reach = 0.5 * skin - 2 * dt * std::sqrt(v2max);
        if (!(reach > 0 && run.moved_sq() <= reach * reach)) {
            if (run.rebuild(t)) { // the bodies were sorted: their state and history follow
                permute_front(s.x, run.order), permute_front(s.v, run.order);
                stepper.visit_state([&](auto& m) {
                    if constexpr (std::is_same_v<std::decay_t<decltype(m)>, std::vector<Vec3>>)
                        permute_front(m, run.order);
                });
            }
            if constexpr (Periodic)
                for (int k = 0; k < nf; ++k) {
                    const auto u = static_cast<std::size_t>(k);
                    const Vec3 now(B.x[u], B.y[u], B.z[u]);
                    const Vec3 d = now - s.x[u];
                    if (d.isZero(0)) continue;
                    s.x[u] = now;
                    if constexpr (requires { stepper.shift(k, d); }) stepper.shift(k, d);
                }
        }
        et.t = t;
        run.sys.track(run.C, et);
        run.end_of_step(n, t);
        run.checkpoint(n, [&](ByteWriter& w) {
            stepper.visit_state([&](auto& m) { w.put(m); });
            w.put(sys.rhs_evals), w.put(sys.jacobian_evals);
        });
        if ((n & 1023) == 0) progress.tick(n, run.nsteps);
    }
    Cost& cost = run.out.result.cost;
    cost.rhs_evals = sys.rhs_evals;
    cost.jacobian_evals = sys.jacobian_evals;
    return run.finish();
}

} // namespace demlab::dem
