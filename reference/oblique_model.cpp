// The continuous frictional contact (oblique_model.hpp). The modes are the
// dt -> 0 limit of the fixed-step update of common/friction.hpp:
//   s += vt dt;  T = -(kt s + gamma vt);  |T| > mu Fn: Ft = mu Fn T/|T|,
//   s = -Ft/kt.
// Stick (|T| <= mu Fn): ds/dt = vt, Ft = T. In slip the spring sits at the
// limit, |s| = L = mu Fn/kt(x), sign(s) = -sigma; one more step of the
// update from there gives the trial force
//   sigma T = mu Fn_n kt_{n+1}/kt_n - sigma (kt dt + gamma) vt,
// which stays beyond mu Fn_{n+1} (slip goes on) iff, to first order in dt,
//   -sigma (kt dt + gamma) vt > kt dt dL/dt.
// As dt -> 0 that is -sigma vt > 0 when gamma > 0, and -sigma vt > dL/dt
// when gamma = 0: the two slip-continuation functions of slip_rate().
// docs/friction-reference.md has the derivation and what it means for a
// fixed step (the limits dt -> 0 and gamma -> 0 do not commute).
#include "reference/oblique_model.hpp"

#include "reference/tangential_law.hpp"

#include <algorithm>
#include <cmath>

namespace demlab::reference::oblique::detail {

namespace {
double sign(double x) {
    return x > 0 ? 1.0 : x < 0 ? -1.0 : 0.0;
}
double law_force(const Law& law, double x, double v, double m) {
    return tangential::normal_force(law, x, v, m);
}
} // namespace

Forces Model::forces(const double* y) const {
    Forces f{};
    const double x = y[X];
    f.F = law_force(law, x, y[V], m);
    f.Fn = std::max(f.F, 0.0);
    f.vt = y[U] - (ra * y[WA] + rb * y[WB]);
    if (!frictional()) return f;
    f.kt = fr.stiffness(x);
    f.gamma = fr.damping * std::sqrt(m * f.kt);
    f.T = -(f.kt * y[S] + f.gamma * f.vt);
    switch (mode) {
    case Mode::stick:
        f.Ft = f.T;
        break;
    case Mode::slip:
        f.Ft = sigma * fr.mu * f.Fn;
        break;
    case Mode::unloaded:
        f.Ft = 0;
        break;
    }
    return f;
}

void Model::rhs(const double* y, double* yd) const {
    ++evals;
    const Forces f = forces(y);
    const double d = R - y[X];
    yd[X] = y[V];
    yd[V] = -f.F / m - (wall ? 0.0 : y[U] * y[U] / d);
    yd[Q] = wall ? y[U] : y[U] / d;
    yd[U] = f.Ft / m + (wall ? 0.0 : y[V] * y[U] / d);
    yd[WA] = -ra * f.Ft * inv_ia;
    yd[WB] = -rb * f.Ft * inv_ib;
    yd[S] = frictional() && mode == Mode::stick ? f.vt : 0.0;
    yd[JN] = f.F;
    yd[JT] = f.Ft;
    yd[WN] = -f.F * y[V];
    yd[WT] = f.Ft * f.vt;
}

double Model::stick_margin(const double* y) const {
    const Forces f = forces(y);
    return fr.mu * f.Fn - std::abs(f.T);
}

double Model::slip_rate(const double* y) const {
    const Forces f = forces(y);
    const double rate = -sigma * f.vt;
    if (fr.damping > 0) return rate;
    double xdd = 0;
    if (f.F > 0) {
        double yd[SIZE];
        rhs(y, yd);
        xdd = yd[V];
    }
    return rate - tangential::limit_rate(law, fr, y[X], y[V], xdd, m, R);
}

void Model::roots(const double* y, double* g) const {
    const double F = law_force(law, y[X], y[V], m);
    // Separation: the overlap, or for the force end rule the first of
    // overlap and force (as a length) back at 0.
    g[0] = end_rule(law) == EndRule::force ? std::min(y[X], F * x_scale / force_scale) : y[X];
    g[1] = max_armed ? y[V] : 1.0;
    g[2] = can_unload() && frictional() ? F : 1.0;
    g[3] = 1.0;
    if (!frictional()) return;
    // The guards put each switch a hair (1e-13 of the force or speed scale)
    // past the exact crossing, so that the new mode starts strictly inside
    // its region (at slip -> stick without a dashpot the stick margin starts
    // with a double zero).
    if (mode == Mode::stick) g[3] = stick_margin(y) + guard_force;
    if (mode == Mode::slip) g[3] = slip_rate(y) + guard_speed;
}

void Model::directions(int* dir) const {
    dir[0] = dir[1] = dir[3] = -1;
    dir[2] = mode == Mode::unloaded ? 1 : -1;
}

void Model::decide_at_onset(const double* y, double delta) {
    if (!frictional()) return;
    const double vt = y[U] - (ra * y[WA] + rb * y[WB]);
    const tangential::OnsetTrial o = tangential::at_onset(law, fr, m, y[V], std::abs(vt), delta);
    if (o.trial <= o.bound) {
        mode = Mode::stick;
    } else {
        mode = Mode::slip;
        sigma = -sign(vt); // the sign of the trial force -(kt s + gamma vt), s = vt delta
    }
}

double Model::spring_in_slip(const double* y, const Forces& f) const {
    (void)y;
    return f.kt > 0 ? -sigma * fr.mu * f.Fn / f.kt : 0.0;
}

bool Model::stick_limit(double* y) {
    const Forces f = forces(y);
    sigma = sign(f.T);
    y[S] = spring_in_slip(y, f);
    mode = Mode::slip;
    if (slip_rate(y) > 0) return true;
    mode = Mode::stick;
    return false;
}

void Model::slip_end(double* y) {
    const Forces f = forces(y);
    y[S] = spring_in_slip(y, f);
    mode = Mode::stick;
}

void Model::force_zero(double* y) {
    if (mode == Mode::unloaded) {
        mode = Mode::stick;
    } else {
        mode = Mode::unloaded;
    }
    y[S] = 0;
}

} // namespace demlab::reference::oblique::detail
