// Adams family: Bashforth (ab2, ab4) and Bashforth-Moulton PECE (abm4), one
// stepper reading the coefficient rows of schemes.hpp. History: f = (v, a)
// at the last `order` steps, newest first.
//
// Start-up (Options::startup): rk4 -> the first order-1 steps are RK4 steps
// (their first stage supplies f at each start-up step); low_order -> step k
// (k = 0, 1, ...) uses order min(k + 1, order) of the same family.
#pragma once
#include "dem/steppers_onestep.hpp"

#include <algorithm>
#include <array>

namespace demlab::dem {

template <class Sys>
class AdamsStepper {
public:
    AdamsStepper(Adams m, Startup su, int n) : m_(m), su_(su), rk4_(classic_rk4, n) {
        for (auto* h : {&hv_, &ha_})
            for (auto& e : *h)
                e.assign(static_cast<std::size_t>(n), Vec3::Zero());
        x0_.assign(static_cast<std::size_t>(n), Vec3::Zero());
        v0_ = a_ = x0_;
    }
    void reset(const Sys& sys, const State& s) {
        count_ = 0;
        have_f_ = false;
        rk4_.reset(sys, s);
        x0_ = s.x;
        v0_ = s.v;
    }
    /// f(member) for the state carried from step to step (checkpoints).
    template <class F>
    void visit_state(F&& f) {
        for (auto* h : {&hv_, &ha_})
            for (auto& e : *h)
                f(e);
        f(count_), f(have_f_);
    }
    /// Restarts entry b's history as a smooth motion through its current
    /// velocity v at the constant rate a: past derivatives (v - j dt a, a).
    /// For a state that starts between steps (a frictional spring opened at
    /// the step's end, docs/friction.md): the history it had holds the jump
    /// of its rate at the onset, which the Bashforth sum would carry for
    /// `order` steps, an O(dt) error kept in a sticking spring.
    void restart(int b, const Vec3& v, const Vec3& a, double dt) {
        const auto u = static_cast<std::size_t>(b);
        // the newest entry is this step's f after a corrector, the last step's before
        const double t0 = have_f_ ? 0.0 : -dt;
        for (std::size_t j = 0; j < hv_.size(); ++j) {
            hv_[j][u] = v + (t0 - static_cast<double>(j) * dt) * a;
            ha_[j][u] = a;
        }
    }
    /// Room for at least n state entries (RungeKutta::grow).
    void grow(std::size_t n) {
        rk4_.grow(n);
        for (auto* h : {&hv_, &ha_})
            for (auto& e : *h)
                if (e.size() < n) e.resize(n, Vec3::Zero());
        for (auto* v : {&x0_, &v0_, &a_})
            if (v->size() < n) v->resize(n, Vec3::Zero());
    }
    DEMLAB_HOT void step(const Sys& sys, State& s, double dt) {
        const int nf = sys.nfree;
        if (!have_f_ && su_ == Startup::rk4 && count_ < m_.order - 1) {
            for (int b = 0; b < nf; ++b)
                v0_[b] = s.v[b];
            rk4_.step(sys, s, dt);
            push(nf, v0_, rk4_.first_accel()); // its first stage is f(y_n)
            return;
        }
        if (!have_f_) {
            sys.accel(s.x.data(), s.v.data(), a_.data());
            push(nf, s.v, a_);
        }
        const int k = std::min(count_, m_.order);
        const double* ab = adams_bashforth[k - 1];
        // predictor (Bashforth); keep y_n for the corrector
        for (int b = 0; b < nf; ++b) {
            x0_[b] = s.x[b];
            v0_[b] = s.v[b];
            Vec3 dx = Vec3::Zero(), dv = Vec3::Zero();
            for (int j = 0; j < k; ++j) {
                dx += ab[j] * hv_[j][b];
                dv += ab[j] * ha_[j][b];
            }
            s.x[b] += dt * dx;
            s.v[b] += dt * dv;
        }
        have_f_ = false;
        if (!m_.corrector) return;
        // evaluate, correct (Moulton of the same order), evaluate
        sys.accel(s.x.data(), s.v.data(), a_.data());
        const double* am = adams_moulton[k - 1];
        for (int b = 0; b < nf; ++b) {
            Vec3 dx = am[0] * s.v[b], dv = am[0] * a_[b];
            for (int j = 1; j < k; ++j) {
                dx += am[j] * hv_[j - 1][b];
                dv += am[j] * ha_[j - 1][b];
            }
            s.x[b] = x0_[b] + dt * dx;
            s.v[b] = v0_[b] + dt * dv;
        }
        sys.accel(s.x.data(), s.v.data(), a_.data());
        push(nf, s.v, a_);
        have_f_ = true;
    }

private:
    // f = (v, a) of the current step becomes the newest history entry.
    void push(int nf, const std::vector<Vec3>& v, const std::vector<Vec3>& a) {
        std::rotate(hv_.rbegin(), hv_.rbegin() + 1, hv_.rend());
        std::rotate(ha_.rbegin(), ha_.rbegin() + 1, ha_.rend());
        for (int b = 0; b < nf; ++b) {
            hv_[0][b] = v[b];
            ha_[0][b] = a[b];
        }
        count_ = std::min(count_ + 1, 4);
    }

    Adams m_;
    Startup su_;
    RungeKutta<Sys> rk4_;
    std::array<std::vector<Vec3>, 4> hv_, ha_;
    std::vector<Vec3> x0_, v0_, a_;
    int count_ = 0;
    bool have_f_ = false;
};

} // namespace demlab::dem
