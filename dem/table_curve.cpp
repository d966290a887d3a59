#include "dem/table_curve.hpp"

#include <algorithm>
#include <cmath>

namespace demlab::dem {

CurveLookup::CurveLookup(std::shared_ptr<const table::Curve> curve, double k_over_m)
    : c_(std::move(curve)), km_(k_over_m), alpha_(c_->form.alpha) {}

table::CurveState CurveLookup::state(const table::CurveSamples& d, std::size_t i, double t) const {
    return table::curve_state(*c_, i, t, [&d](std::size_t k) { return d.acc[k]; });
}

double CurveLookup::time_at_phase(const table::CurveSamples& d, double ph) const {
    const table::Curve& c = *c_;
    const std::vector<double>& phase = d.phase;
    if (ph <= 0) return 0;
    if (ph >= phase.back()) return c.t.back();
    const auto it = std::upper_bound(phase.begin(), phase.end(), ph);
    const std::size_t i = static_cast<std::size_t>(it - phase.begin()) - 1;
    double lo = c.t[i], hi = c.t[i + 1];
    const double p0 = phase[i], p1 = phase[i + 1];
    double t = lo + (hi - lo) * (ph - p0) / (p1 - p0);
    const table::NormalForm& f = c.form;
    const double q = 0.5 * (alpha_ + 1);
    // Newton on phase(t) - ph, kept inside the bracket [lo, hi].
    for (int k = 0; k < 12; ++k) {
        const table::CurveState s = state(d, i, t);
        const double xp = std::max(s.x, 0.0);
        const double X = std::pow(xp, q);
        const double g = std::atan2(X, s.v) - ph;
        if (g > 0)
            hi = t;
        else
            lo = t;
        const double dX = xp > 0 ? q * X / xp * s.v : 0.0;
        const double a = -f.force(s.x, s.v);
        const double dg = (s.v * dX - X * a) / (X * X + s.v * s.v);
        double next = dg > 0 ? t - g / dg : 0.5 * (lo + hi);
        if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
        if (std::abs(next - t) <= 1e-15 * c.t.back()) return next;
        t = next;
    }
    return t;
}

TableStep CurveLookup::step(double x, double v, double h) const {
    const table::Curve& c = *c_;
    const table::CurveSamples& d = c.samples();
    if (x <= 0) {
        if (v <= 0 || x + v * h <= 0) return {{}, TableStep::free_motion};
        // Free flight to onset, then the curve from t* = 0 with v0 = v.
        const double s = h + x / v; // time in contact
        const double L = std::pow(v * v / km_, 1 / (alpha_ + 1));
        const table::CurveState e = state(d, s * v / L);
        return {{v * (e.v - 1), L * e.x - v * s}, TableStep::ok};
    }
    const double ph = std::atan2(std::sqrt(km_ * std::pow(x, alpha_ + 1)), v);
    if (ph > d.phase.back()) {
        // Past the end: for end rule "force" the contact is over (the force
        // would pull); otherwise the curve never reached this phase.
        if (c.ended) return {{}, TableStep::free_motion};
        return {{}, TableStep::off_curve};
    }
    const double tn = time_at_phase(d, ph);
    const table::CurveState sn = state(d, tn);
    double v0;
    if (std::abs(std::cos(ph)) >= M_SQRT1_2 && sn.v != 0)
        v0 = v / sn.v;
    else
        v0 = std::sqrt(km_ * std::pow(x / sn.x, alpha_ + 1));
    const double L = std::pow(v0 * v0 / km_, 1 / (alpha_ + 1));
    const double dts = h * v0 / L;
    const table::CurveState s1 = state(d, tn + dts);
    return {{v0 * (s1.v - sn.v), L * (s1.x - sn.x - sn.v * dts)}, TableStep::ok};
}

} // namespace demlab::dem
