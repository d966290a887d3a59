// The table method's normalised-curve step (Zhang & Whiten 1998, section 4,
// steps 1-7): from the current overlap x and rate v of one contact, find
// where on the speed-free normalised solution the contact is, scale it to
// the impact speed v0 it implies, advance along it by one step and read the
// change of (v, x) caused by the contact alone.
//
//  1. phase = atan2(sqrt(k/m) x^((alpha+1)/2), v)   (z = cos phase, eq. 19);
//  2. t*_n: the time on the curve with that phase: the sample interval by
//     binary search, then the root on it of the interpolant's phase, by a
//     safeguarded Newton iteration with the interpolant's own derivative
//     (quadratic, so the root is found to rounding in 2-3 iterates and the
//     step is continuous in the state: docs/table-method.md, section 7);
//  3. v0 = v / v*_n while |z| >= 1/sqrt(2) (their rule), else, near the
//     maximum overlap where v is too small for it, v0 = sqrt((k/m) L^(alpha+1))
//     with L = x / x*_n (their step 3 fallback, any alpha);
//  4. L = (m v0^2/k)^(1/(alpha+1)), T = L / v0, t*_{n+1} = t*_n + dt / T;
//  5. (x*, v*) at t*_{n+1} (past the end of the contact: free continuation);
//  6. dv = v0 (v*_{n+1} - v*_n), dx = L (x*_{n+1} - x*_n - v*_n dt / T)
//     (eqs. 20-21: the change beyond the free motion v dt).
// Approaching states that touch within the step (x <= 0 < x + v dt) start
// on the curve at t* = 0 with v0 = v exactly, after the free flight to x = 0.
#pragma once
#include "common/table_file.hpp"

#include <memory>
#include <vector>

namespace demlab::dem {

/// Outcome of one contact step.
struct TableStep {
    table::Increment inc;
    // off_family: a speed-dependent law's impact speed beyond its curve
    // family (table_family.hpp).
    enum Status { ok, free_motion, off_curve, off_family } status = ok;
};

class CurveLookup {
public:
    CurveLookup(std::shared_ptr<const table::Curve> curve, double k_over_m);
    /// The contact-only change over h from (x, v). off_curve: the state's
    /// phase lies past the end of a curve that never ended (an overdamped
    /// contact the curve could not follow); the caller reports it.
    TableStep step(double x, double v, double h) const;
    /// The same, and the impact speed v0 the state implies on this curve
    /// (steps 1-3 above; v for an approaching state touching within h).
    TableStep step(double x, double v, double h, double& v0) const;
    /// t* on the curve where the interpolant's phase equals `phase` (0 ..
    /// the phase at the end); `iterates`, when given, receives the Newton
    /// iterates it took (for tests and measurements).
    double time_at_phase(double phase, int* iterates = nullptr) const;
    const table::Curve& curve() const { return *c_; }
    double k_over_m() const { return km_; }

private:
    template <bool WantV0>
    TableStep step_impl(double x, double v, double h, double* v0_out) const;
    // The samples' phases and accelerations come from the curve's
    // SampleCache (table_file.hpp): derived once per loaded curve, on its
    // first use, not per lookup or per run (a family's members that no
    // contact reads are never derived; docs/table-method.md, section 10).
    /// The interval i of the samples whose phases bracket the angle of the
    /// vector (v, y), y >= 0 (the state's phase: y = sqrt(k/m) x^((alpha+1)/2)
    /// for a dimensional state, any positive multiple of it serves), and
    /// the time on it where the interpolant has that phase. The phases are
    /// compared by the sign of cross products, y v_i - v lift_i, not by
    /// angles: no atan2, and full relative precision where the phase is
    /// within rounding of pi. Returns false when the phase lies past the
    /// last sample's.
    struct Root {
        double t;
        std::size_t seg;
        int iterates;
    };
    bool time_at(const table::CurveSamples& d, double v, double y, Root& r) const;
    /// table::curve_state with the samples' accelerations from `d` (the same
    /// values, without the law's powers at every call).
    table::CurveState state(const table::CurveSamples& d, std::size_t i, double t) const;
    table::CurveState state(const table::CurveSamples& d, double t) const {
        return state(d, table::curve_segment(*c_, t), t);
    }

    std::shared_ptr<const table::Curve> c_;
    double km_;
    double alpha_;
    double q_; // (alpha + 1) / 2: the phase's exponent
};

} // namespace demlab::dem
