// Backward differences (bd1, bd2, bd4), implicit, one stepper reading the
// rows of schemes.hpp:
//     x+ = X + h v+,  v+ = V + h a(x+, v+),  h = beta dt,
// with X, V the alpha-weighted history. Eliminating x+ leaves 3 nfree
// unknowns v+, solved by Newton's method with the contact Jacobian:
//     R(v) = v - V - h a(X + h v, v),  J = I - h^2 da/dx - h da/dv
// (the linear algebra is the system's Newton type: dense LU unless the
// system names a sparse one; da/dx, da/dv from the laws' dforce_dx,
// dforce_dv and the turning of the normal). Initial iterate v_n + dt a_n. Converged when the
// residual or the update is at most newton_tol * (|v|max + dt |a|max) in
// max-norm, plus a rounding floor 16 eps (|v|max + h (|g| + |da/dx| |x|)).
// After newton_max_iter iterations without convergence, the same again
// with backtracking steps; then NewtonFailure.
// Start-up as in the Adams family: RK4 steps, or BDF1..BDF(order-1).
#pragma once
#include "dem/steppers_onestep.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace demlab::dem {

/// Newton's linear algebra for a few bodies: dense Jacobians, partial-pivot
/// LU. A system with a `Newton` member type uses that instead (the same
/// interface; dem/granular_newton.hpp has the sparse one).
struct DenseNewton {
    using Matrix = Eigen::MatrixXd;
    /// J = I - h^2 Ax - h Av, factorised.
    void factor(const Matrix& Ax, const Matrix& Av, double h) {
        J_ = -(h * h) * Ax - h * Av;
        J_.diagonal().array() += 1.0;
        lu_.compute(J_);
    }
    /// J^-1 r (non-finite when J is singular).
    Eigen::VectorXd solve(const Eigen::VectorXd& r) const { return lu_.solve(r); }
    static double max_row_sum(const Matrix& A) { return A.cwiseAbs().rowwise().sum().maxCoeff(); }

private:
    Matrix J_;
    Eigen::PartialPivLU<Matrix> lu_;
};

template <class Sys>
struct newton_of {
    using type = DenseNewton;
};
template <class Sys>
requires requires {
    typename Sys::Newton;
}
struct newton_of<Sys> {
    using type = typename Sys::Newton;
};

template <class Sys>
class BdfStepper {
public:
    BdfStepper(Bdf m, Startup su, double tol, int max_iter, int n)
        : m_(m), su_(su), tol_(tol), max_iter_(max_iter), rk4_(classic_rk4, n) {
        for (auto* h : {&hx_, &hv_})
            for (auto& e : *h)
                e.assign(static_cast<std::size_t>(n), Vec3::Zero());
        X_.assign(static_cast<std::size_t>(n), Vec3::Zero());
        V_ = a_ = X_;
    }
    void reset(const Sys& sys, const State& s) {
        count_ = 0;
        have_a_ = false;
        rk4_.reset(sys, s);
    }
    /// f(member) for the state carried from step to step (checkpoints).
    template <class F>
    void visit_state(F&& f) {
        for (auto* h : {&hx_, &hv_})
            for (auto& e : *h)
                f(e);
        f(a_), f(count_), f(have_a_);
    }
    /// Moves body b's position history by d (a wrap into a periodic box).
    void shift(int b, const Vec3& d) {
        for (auto& h : hx_)
            h[static_cast<std::size_t>(b)] += d;
    }
    /// Room for at least n state entries (RungeKutta::grow).
    void grow(std::size_t n) {
        rk4_.grow(n);
        for (auto* h : {&hx_, &hv_})
            for (auto& e : *h)
                if (e.size() < n) e.resize(n, Vec3::Zero());
        for (auto* v : {&X_, &V_, &a_})
            if (v->size() < n) v->resize(n, Vec3::Zero());
    }
    DEMLAB_HOT void step(const Sys& sys, State& s, double dt) {
        const int nf = sys.nfree;
        push(nf, s);
        if (su_ == Startup::rk4 && count_ < m_.order) {
            rk4_.step(sys, s, dt);
            a_ = rk4_.first_accel(); // a at the step's start: the next guess uses it
            have_a_ = true;
            return;
        }
        const int k = std::min(count_, m_.order);
        const BdfRow& row = bdf_rows[k - 1];
        const double h = row.beta * dt;
        for (int b = 0; b < nf; ++b) {
            Vec3 X = Vec3::Zero(), V = Vec3::Zero();
            for (int j = 0; j < k; ++j) {
                X += row.alpha[j] * hx_[j][b];
                V += row.alpha[j] * hv_[j][b];
            }
            X_[b] = X;
            V_[b] = V;
        }
        if (!have_a_) sys.accel(s.x.data(), s.v.data(), a_.data());
        for (int b = 0; b < nf; ++b)
            s.v[b] += dt * a_[b]; // initial iterate
        solve(sys, s, h, dt);
        have_a_ = true;
    }

private:
    void push(int nf, const State& s) {
        std::rotate(hx_.rbegin(), hx_.rbegin() + 1, hx_.rend());
        std::rotate(hv_.rbegin(), hv_.rbegin() + 1, hv_.rend());
        for (int b = 0; b < nf; ++b) {
            hx_[0][b] = s.x[b];
            hv_[0][b] = s.v[b];
        }
        count_ = std::min(count_ + 1, 4);
    }

    // Newton with full steps; should that not converge (a contact whose
    // stiffness switches on and off between iterates can make the full
    // step cycle), again from the same first iterate with each step
    // shortened until the residual falls (backtracking on its max-norm).
    // A step that converges with full steps never takes the second pass.
    void solve(const Sys& sys, State& s, double h, double dt) {
        const int nf = sys.nfree;
        v0_.assign(s.v.begin(), s.v.begin() + nf);
        if (newton(sys, s, h, dt, false)) return;
        std::copy(v0_.begin(), v0_.end(), s.v.begin());
        if (newton(sys, s, h, dt, true)) return;
        throw NewtonFailure(max_iter_, upd_, bound_, s.x, s.v);
    }

    // max-norm of R(v) = v - V - h a(X + h v, v) at s.v (s.x set from it);
    // also the scales of the convergence bound
    double residual(const Sys& sys, State& s, double h, double& vmax, double& amax) {
        const int nf = sys.nfree;
        for (int b = 0; b < nf; ++b)
            s.x[b] = X_[b] + h * s.v[b];
        sys.accel(s.x.data(), s.v.data(), a_.data());
        double rmax = 0;
        vmax = amax = 0;
        R_.resize(3 * nf);
        for (int b = 0; b < nf; ++b) {
            const Vec3 r = s.v[b] - V_[b] - h * a_[b];
            R_.template segment<3>(3 * b) = r;
            vmax = std::max(vmax, s.v[b].cwiseAbs().maxCoeff());
            amax = std::max(amax, a_[b].cwiseAbs().maxCoeff());
            rmax = std::max(rmax, r.cwiseAbs().maxCoeff());
        }
        return rmax;
    }

    bool newton(const Sys& sys, State& s, double h, double dt, bool damped) {
        const int nf = sys.nfree;
        double ax_scale = 0;
        upd_ = 0;
        for (int it = 1; it <= max_iter_; ++it) {
            double vmax, amax;
            const double rmax = residual(sys, s, h, vmax, amax);
            // Plus a rounding floor: at rest the net acceleration is a
            // cancellation of gravity and contact forces, and a bound from
            // it alone can fall below what double precision resolves.
            bound_ = tol_ * (vmax + dt * amax) +
                     16 * std::numeric_limits<double>::epsilon() *
                         (vmax + h * (sys.gravity.cwiseAbs().maxCoeff() + ax_scale));
            if (rmax <= bound_) return true; // x already consistent with v
            sys.jacobian(s.x.data(), s.v.data(), Ax_, Av_);
            // rounding of the force from the positions' rounding (eps |x|)
            double xmax = 0;
            for (int b = 0; b < nf; ++b)
                xmax = std::max(xmax, s.x[b].cwiseAbs().maxCoeff());
            ax_scale = Newton::max_row_sum(Ax_) * xmax;
            newton_.factor(Ax_, Av_, h);
            delta_ = newton_.solve(-R_);
            upd_ = delta_.cwiseAbs().maxCoeff();
            if (!std::isfinite(upd_)) return false; // singular J or non-finite force
            double lambda = 1;
            if (damped) {
                vt_.assign(s.v.begin(), s.v.begin() + nf);
                for (int k = 0; k < 16; ++k, lambda *= 0.5) {
                    for (int b = 0; b < nf; ++b)
                        s.v[b] = vt_[b] + lambda * delta_.template segment<3>(3 * b);
                    double vm, am;
                    if (residual(sys, s, h, vm, am) <= (1 - 1e-4 * lambda) * rmax) break;
                }
                upd_ *= lambda;
            } else {
                for (int b = 0; b < nf; ++b)
                    s.v[b] += delta_.template segment<3>(3 * b);
            }
            if (upd_ <= bound_) {
                for (int b = 0; b < nf; ++b)
                    s.x[b] = X_[b] + h * s.v[b];
                return true;
            }
        }
        return false;
    }

    Bdf m_;
    Startup su_;
    double tol_;
    int max_iter_;
    RungeKutta<Sys> rk4_;
    std::array<std::vector<Vec3>, 4> hx_, hv_;
    std::vector<Vec3> X_, V_, a_;
    using Newton = typename newton_of<Sys>::type;
    typename Newton::Matrix Ax_, Av_;
    Newton newton_;
    Eigen::VectorXd R_, delta_;
    std::vector<Vec3> v0_, vt_; // the first iterate, the iterate before a shortened step
    double upd_ = 0, bound_ = 0;
    int count_ = 0;
    bool have_a_ = false;
};

} // namespace demlab::dem
