#include "dem/table_curve.hpp"

#include <algorithm>
#include <cmath>

namespace demlab::dem {

namespace {

/// The curve's cubic Hermite interpolant on sample interval i at t (x with
/// slope v, v with slope the samples' accelerations), its value exactly as
/// table::curve_state computes it, and its derivative in t.
struct Local {
    double x, v, dx, dv;
};

Local hermite(const table::Curve& c, const std::vector<double>& acc, std::size_t i, double t) {
    const double h = c.t[i + 1] - c.t[i];
    const double s = (t - c.t[i]) / h;
    const double s2 = s * s, s3 = s2 * s;
    const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s;
    const double h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
    const double a0 = acc[i], a1 = acc[i + 1];
    // d/ds of h00 = -(d/ds of h01) = 6 s (s - 1); of h10: (3s - 1)(s - 1); of h11: s (3s - 2).
    const double e = 6 * s * (s - 1) / h, e10 = (3 * s - 1) * (s - 1), e11 = s * (3 * s - 2);
    return {h00 * c.x[i] + h * (h10 * c.v[i] + h11 * c.v[i + 1]) + h01 * c.x[i + 1],
            h00 * c.v[i] + h * (h10 * a0 + h11 * a1) + h01 * c.v[i + 1],
            e * (c.x[i] - c.x[i + 1]) + e10 * c.v[i] + e11 * c.v[i + 1],
            e * (c.v[i] - c.v[i + 1]) + e10 * a0 + e11 * a1};
}

} // namespace

CurveLookup::CurveLookup(std::shared_ptr<const table::Curve> curve, double k_over_m)
    : c_(std::move(curve)), km_(k_over_m), alpha_(c_->form.alpha), q_(0.5 * (alpha_ + 1)) {}

table::CurveState CurveLookup::state(const table::CurveSamples& d, std::size_t i, double t) const {
    return table::curve_state(*c_, i, t, [&d](std::size_t k) { return d.acc[k]; });
}

bool CurveLookup::time_at(const table::CurveSamples& d, double v, double y, Root& r) const {
    const table::Curve& c = *c_;
    const std::vector<double>& lift = d.lift;
    // sin(phase - phase_i) has the sign of y v_i - v lift_i (both phases in
    // [0, pi]): positive while the state's phase is past sample i's.
    const auto past = [&](std::size_t i) { return y * c.v[i] - v * lift[i]; };
    const std::size_t n = c.t.size();
    if (past(n - 1) > 0) return false;
    if (!(past(0) > 0)) {
        r = {0, 0, 0};
        return true;
    }
    std::size_t lo = 0, hi = n - 1; // past(lo) > 0 >= past(hi)
    while (hi - lo > 1) {
        const std::size_t mid = (lo + hi) / 2;
        (past(mid) > 0 ? lo : hi) = mid;
    }
    const std::size_t i = lo;
    // The root of g(t) = lift(t) v - v*(t) y on [t_i, t_i+1], where lift(t)
    // = x*(t)^q of the interpolant: g(t_i) = -past(i) < 0 <= g(t_i+1). Start
    // from the chord, then Newton with g's exact derivative (so quadratic),
    // kept inside the shrinking bracket (a bisection when a step would
    // leave it). It stops once a step is below 1e-8 of the interval: the
    // error left is then of order (the step)^2 g''/g', below rounding, so
    // the result does not depend on where the iteration stopped.
    const double p0 = past(i), p1 = past(i + 1);
    double a = c.t[i], b = c.t[i + 1];
    const double tol = 1e-8 * (b - a);
    double t = a + (b - a) * (p0 / (p0 - p1));
    for (int k = 1; k <= 60; ++k) {
        const Local s = hermite(c, d.acc, i, t);
        const double xp = std::max(s.x, 0.0);
        const double X = std::pow(xp, q_);
        const double g = X * v - s.v * y;
        if (g < 0)
            a = t;
        else if (g > 0)
            b = t;
        else {
            r = {t, i, k};
            return true;
        }
        const double dX = xp > 0 ? q_ * X / xp * s.dx : 0.0;
        double next = t - g / (dX * v - s.dv * y);
        if (std::abs(next - t) <= tol) {
            r = {std::clamp(next, a, b), i, k};
            return true;
        }
        if (!(next > a && next < b)) next = 0.5 * (a + b);
        t = next;
    }
    r = {t, i, 60};
    return true;
}

double CurveLookup::time_at_phase(double ph, int* iterates) const {
    if (iterates) *iterates = 0;
    if (ph <= 0) return 0;
    const table::CurveSamples& d = c_->samples();
    if (ph >= d.phase.back()) return c_->t.back();
    Root r{};
    if (!time_at(d, std::cos(ph), std::sin(ph), r)) return c_->t.back();
    if (iterates) *iterates = r.iterates;
    return r.t;
}

TableStep CurveLookup::step(double x, double v, double h) const {
    return step_impl<false>(x, v, h, nullptr);
}

TableStep CurveLookup::step(double x, double v, double h, double& v0) const {
    return step_impl<true>(x, v, h, &v0);
}

template <bool WantV0>
TableStep CurveLookup::step_impl(double x, double v, double h, double* v0_out) const {
    const table::Curve& c = *c_;
    const table::CurveSamples& d = c.samples();
    if (x <= 0) {
        if (v <= 0 || x + v * h <= 0) return {{}, TableStep::free_motion};
        // Free flight to onset, then the curve from t* = 0 with v0 = v.
        const double s = h + x / v; // time in contact
        const double L = std::pow(v * v / km_, 1 / (alpha_ + 1));
        const table::CurveState e = state(d, s * v / L);
        if constexpr (WantV0) *v0_out = v;
        return {{v * (e.v - 1), L * e.x - v * s}, TableStep::ok};
    }
    // The phase is the angle of (v, y): y^2 = (k/m) x^(alpha+1).
    const double y2 = km_ * std::pow(x, alpha_ + 1);
    Root r{};
    if (!time_at(d, v, std::sqrt(y2), r)) {
        // Past the end: for end rule "force" the contact is over (the force
        // would pull); otherwise the curve never reached this phase.
        if (c.ended) return {{}, TableStep::free_motion};
        return {{}, TableStep::off_curve};
    }
    const double tn = r.t;
    const table::CurveState sn = state(d, r.seg, tn);
    double v0;
    if (v * v >= y2 && sn.v != 0) // |z| = |cos phase| >= 1/sqrt(2)
        v0 = v / sn.v;
    else
        v0 = std::sqrt(km_ * std::pow(x / sn.x, alpha_ + 1));
    if constexpr (WantV0) *v0_out = v0;
    const double L = std::pow(v0 * v0 / km_, 1 / (alpha_ + 1));
    const double dts = h * v0 / L;
    const table::CurveState s1 = state(d, tn + dts);
    return {{v0 * (s1.v - sn.v), L * (s1.x - sn.x - sn.v * dts)}, TableStep::ok};
}

} // namespace demlab::dem
