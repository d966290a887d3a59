// One-step families: explicit Runge-Kutta (fe, rk2, rk4) from a Butcher
// tableau, and kick-drift-kick splitting (se, verlet) from two kick weights.
// The state is y = (x, v) with y' = (v, a(x, v)).
#pragma once
#include "dem/schemes.hpp"
#include "dem/stepper.hpp"

namespace demlab::dem {

template <class Sys>
class RungeKutta {
public:
    RungeKutta(const ButcherTableau& t, int n) : t_(t) {
        for (int i = 0; i < 4; ++i) {
            kx_[i].assign(static_cast<std::size_t>(n), Vec3::Zero());
            kv_[i].assign(static_cast<std::size_t>(n), Vec3::Zero());
        }
    }
    void reset(const Sys&, const State& s) {
        xs_ = s.x; // fixed bodies' entries stay as they are
        vs_ = s.v;
    }
    DEMLAB_HOT void step(const Sys& sys, State& s, double dt) {
        const int nf = sys.nfree;
        for (int i = 0; i < t_.stages; ++i) {
            const Vec3* xi = s.x.data();
            const Vec3* vi = s.v.data();
            if (i > 0) {
                for (int b = 0; b < nf; ++b) {
                    Vec3 x = s.x[b], v = s.v[b];
                    for (int j = 0; j < i; ++j) {
                        const double a = t_.a[i][j];
                        if (a == 0) continue;
                        x += (a * dt) * kx_[j][b];
                        v += (a * dt) * kv_[j][b];
                    }
                    xs_[b] = x;
                    vs_[b] = v;
                }
                xi = xs_.data();
                vi = vs_.data();
            }
            for (int b = 0; b < nf; ++b)
                kx_[i][b] = vi[b];
            sys.accel(xi, vi, kv_[i].data());
        }
        for (int b = 0; b < nf; ++b)
            for (int i = 0; i < t_.stages; ++i) {
                s.x[b] += (t_.b[i] * dt) * kx_[i][b];
                s.v[b] += (t_.b[i] * dt) * kv_[i][b];
            }
    }
    /// Nothing is carried from step to step (checkpoints).
    template <class F>
    void visit_state(F&&) {}
    /// Room for at least n state entries (a system whose state grows: the
    /// springs of a frictional many-body run); new entries zero.
    void grow(std::size_t n) {
        for (auto* v : {&xs_, &vs_})
            if (v->size() < n) v->resize(n, Vec3::Zero());
        for (int i = 0; i < 4; ++i)
            for (auto* v : {&kx_[i], &kv_[i]})
                if (v->size() < n) v->resize(n, Vec3::Zero());
    }
    /// The acceleration at the start of the last step (first stage).
    const std::vector<Vec3>& first_accel() const { return kv_[0]; }

private:
    const ButcherTableau& t_;
    std::vector<Vec3> kx_[4], kv_[4], xs_, vs_;
};

template <class Sys>
class Splitting {
public:
    Splitting(const KickDriftKick& c, int n)
        : c_(c), a_(static_cast<std::size_t>(n), Vec3::Zero()),
          vp_(static_cast<std::size_t>(n), Vec3::Zero()) {}
    void reset(const Sys&, const State&) { have_a_ = false; }
    DEMLAB_HOT void step(const Sys& sys, State& s, double dt) {
        const int nf = sys.nfree;
        Vec3* x = s.x.data();
        Vec3* v = s.v.data();
        Vec3* a = a_.data();
        const double h1 = c_.first * dt, h2 = c_.last * dt;
        if (c_.first != 0 && !have_a_) sys.accel(x, v, a);
        if (c_.last == 0) { // kick with the force at the start, then drift
            for (int b = 0; b < nf; ++b) {
                v[b] += h1 * a[b];
                x[b] += dt * v[b];
            }
            have_a_ = false;
            return;
        }
        // Opening kick, drift and the predicted end-of-step velocity in one
        // pass over the bodies (the same operations in the same order as
        // three passes: bit-identical), then the force and the closing kick.
        Vec3* vp = vp_.data();
        if (c_.first != 0) {
            for (int b = 0; b < nf; ++b) {
                v[b] += h1 * a[b];
                x[b] += dt * v[b];
                vp[b] = v[b] + h2 * a[b];
            }
        } else {
            for (int b = 0; b < nf; ++b) {
                x[b] += dt * v[b];
                vp[b] = v[b] + h2 * a[b];
            }
        }
        sys.accel(x, vp, a);
        for (int b = 0; b < nf; ++b)
            v[b] += h2 * a[b];
        have_a_ = true; // reused by the next step's opening kick
    }

private:
    const KickDriftKick& c_;
    std::vector<Vec3> a_, vp_;
    bool have_a_ = false;
};

} // namespace demlab::dem
