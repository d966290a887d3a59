// Gear's 5-value predictor-corrector for x'' = a(x, x') on the Nordsieck
// vector r = (x, dt v, dt^2 a/2, dt^3 a'/6, dt^4 a''/24) (Gear 1971; Allen &
// Tildesley 1987, section 3.2 and Table E.2):
//   predict: r <- P r, P the Pascal triangle (Taylor series to 4th order);
//   evaluate: a_c = a(r0, r1/dt);
//   correct:  r_i += c_i (dt^2 a_c/2 - r2), c from GearCoefficients.
// One force evaluation per step. Start-up (Options::startup): rk4 -> two RK4
// steps, then a', a'' from the accelerations at the three steps (second-
// order one-sided differences: errors O(dt^2), O(dt), which the dt^3, dt^4
// factors lift to O(dt^5)); low_order -> r3 = r4 = 0 at the first step.
#pragma once
#include "dem/steppers_onestep.hpp"

#include <array>

namespace demlab::dem {

template <class Sys>
class GearStepper {
public:
    GearStepper(const std::array<double, 5>& c, Startup su, int n)
        : c_(c), su_(su), rk4_(classic_rk4, n) {
        for (auto& e : r_)
            e.assign(static_cast<std::size_t>(n), Vec3::Zero());
        for (auto& e : ah_)
            e.assign(static_cast<std::size_t>(n), Vec3::Zero());
        a_.assign(static_cast<std::size_t>(n), Vec3::Zero());
        vp_ = a_;
    }
    void reset(const Sys& sys, const State& s) {
        ready_ = false;
        count_ = 0;
        rk4_.reset(sys, s);
    }
    /// f(member) for the state carried from step to step (checkpoints).
    template <class F>
    void visit_state(F&& f) {
        for (auto& e : r_)
            f(e);
        for (auto& e : ah_)
            f(e);
        f(ready_), f(count_);
    }
    /// Moves body b's position by d in the Nordsieck vector (a wrap into a
    /// periodic box).
    void shift(int b, const Vec3& d) { r_[0][static_cast<std::size_t>(b)] += d; }
    /// Sets entry b's velocity in the Nordsieck vector (a state changed
    /// between steps: the Coulomb truncation of a spring).
    void set_velocity(int b, const Vec3& v, double dt) {
        r_[1][static_cast<std::size_t>(b)] = dt * v;
    }
    /// Restarts entry b's Nordsieck vector as a smooth motion through
    /// velocity v at the constant acceleration a (r1 = dt v, r2 = dt^2 a/2,
    /// r3 = r4 = 0; the position r0 kept): for a state that starts between
    /// steps (a frictional spring opened at the step's end), whose r2..r4
    /// hold the jump of its rate at the onset otherwise.
    void restart(int b, const Vec3& v, const Vec3& a, double dt) {
        const auto u = static_cast<std::size_t>(b);
        r_[1][u] = dt * v;
        r_[2][u] = 0.5 * dt * dt * a;
        r_[3][u].setZero();
        r_[4][u].setZero();
    }
    /// Room for at least n state entries (RungeKutta::grow).
    void grow(std::size_t n) {
        rk4_.grow(n);
        for (auto& e : r_)
            if (e.size() < n) e.resize(n, Vec3::Zero());
        for (auto& e : ah_)
            if (e.size() < n) e.resize(n, Vec3::Zero());
        for (auto* v : {&a_, &vp_})
            if (v->size() < n) v->resize(n, Vec3::Zero());
    }
    DEMLAB_HOT void step(const Sys& sys, State& s, double dt) {
        const int nf = sys.nfree;
        if (!ready_) {
            if (su_ == Startup::rk4 && count_ < 2) {
                rk4_.step(sys, s, dt);
                ah_[static_cast<std::size_t>(count_++)] = rk4_.first_accel();
                return;
            }
            start(sys, s, dt);
        }
        // predict
        auto& [r0, r1, r2, r3, r4] = r_;
        for (int b = 0; b < nf; ++b) {
            r0[b] += r1[b] + r2[b] + r3[b] + r4[b];
            r1[b] += 2 * r2[b] + 3 * r3[b] + 4 * r4[b];
            r2[b] += 3 * r3[b] + 6 * r4[b];
            r3[b] += 4 * r4[b];
            s.x[b] = r0[b];
            vp_[b] = r1[b] / dt;
        }
        // evaluate, correct
        sys.accel(s.x.data(), vp_.data(), a_.data());
        const double h2 = 0.5 * dt * dt;
        for (int b = 0; b < nf; ++b) {
            const Vec3 d = h2 * a_[b] - r2[b];
            r0[b] += c_[0] * d;
            r1[b] += c_[1] * d;
            r2[b] += c_[2] * d;
            r3[b] += c_[3] * d;
            r4[b] += c_[4] * d;
            s.x[b] = r0[b];
            s.v[b] = r1[b] / dt;
        }
    }

private:
    void start(const Sys& sys, const State& s, double dt) {
        const int nf = sys.nfree;
        sys.accel(s.x.data(), s.v.data(), a_.data());
        auto& [r0, r1, r2, r3, r4] = r_;
        const bool fit = su_ == Startup::rk4;
        for (int b = 0; b < nf; ++b) {
            r0[b] = s.x[b];
            r1[b] = dt * s.v[b];
            r2[b] = 0.5 * dt * dt * a_[b];
            if (fit) {
                const Vec3 &a0 = ah_[0][b], &a1 = ah_[1][b], &a2 = a_[b];
                const Vec3 da = (3 * a2 - 4 * a1 + a0) / (2 * dt); // a'(t2)
                const Vec3 dda = (a2 - 2 * a1 + a0) / (dt * dt);   // a''(t2)
                r3[b] = (dt * dt * dt / 6) * da;
                r4[b] = (dt * dt * dt * dt / 24) * dda;
            } else {
                r3[b].setZero();
                r4[b].setZero();
            }
        }
        ready_ = true;
    }

    std::array<double, 5> c_;
    Startup su_;
    RungeKutta<Sys> rk4_;
    std::array<std::vector<Vec3>, 5> r_;
    std::array<std::vector<Vec3>, 2> ah_;
    std::vector<Vec3> a_, vp_;
    bool ready_ = false;
    int count_ = 0;
};

} // namespace demlab::dem
