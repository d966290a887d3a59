// Friction in the hybrid model (hybrid.hpp): the many-body reference's
// frictional contacts, the continuous model of reference/oblique_model in
// 3-D (docs/many-reference.md, "Friction"; the law: common/friction.hpp,
// docs/friction-reference.md). Per contact in contact, with n the normal
// from b to a, u the tangential slip velocity of the contact points
// (v_a - v_b - (r_a w_a + r_b w_b) x n, its normal part removed), s the
// spring, L = mu Fn / kt(x) the slip limit and T = -(kt(x) s + gamma u) the
// stick force (gamma = damping sqrt(m kt(x)), 0 without a dashpot):
//   stick     Ft = T,                     ds/dt = u - (s . dn/dt) n
//   slip      Ft = -mu Fn e, e = s/|s|,   ds/dt = u - (s . dn/dt) n - h e
//   unloaded  Ft = 0, s = 0 (a damped law's force <= 0)
// with h = u . e - dL/dt the slip-continuation function: slip goes on while
// sticking would stretch the spring faster than the limit grows, and the
// spring then stays on the limit (d|s|/dt = dL/dt). The term in dn/dt keeps
// s in the turning tangent plane with its length changed by u alone: the
// rate form of the engine's carry (projection, length kept). In a plane
// this is oblique_model's scalar spring. Torques: a takes -r_a n x Ft, b
// -r_b n x Ft (lever arms the radii, as the engine).
//
// With a tangential dashpot (damping > 0) the fixed-step update's slip
// turns the force onto -u/|u| within a few steps whatever the step (each
// step takes the direction of mu Fn e + gamma u), so in the limit
//   slip      Ft = -mu Fn u/|u|, the spring L u/|u| (not integrated)
// which goes on while |u| > 0 and ends where u reaches 0: in 3-D without a
// sign change of |u|, so the root is u . e - stop_speed, e the slip's
// direction where it began (a stated smoothing, Model::stick_speed); there
// the spring is set so that the force is continuous, along e carried into
// the tangent plane (stop_direction). At the stick limit the spring is
// truncated to L e (e = -T/|T|) as the update does, and the contact slips
// when the truncated stick force -(mu Fn e + gamma u) is still outside the
// cone, else it sticks on (a truncation). Derivation and measurements:
// docs/many-reference.md, "The tangential dashpot".
// Rolling resistance: hybrid_rolling.cpp.
#include "reference/hybrid.hpp"
#include "reference/tangential_law.hpp"

#include <algorithm>
#include <cmath>

namespace demlab::reference::detail {

namespace {
// a x b (the project's Vec3 is Eigen's; its cross product lives in
// Eigen/Geometry, which nothing else includes)
Vec3 cross(const Vec3& a, const Vec3& b) {
    return {a.y() * b.z() - a.z() * b.y(), a.z() * b.x() - a.x() * b.z(),
            a.x() * b.y() - a.y() * b.x()};
}
void set3(double* p, const Vec3& v) {
    p[0] = v[0], p[1] = v[1], p[2] = v[2];
}
} // namespace

Tangent Model::tangent(int pair, const double* y) const {
    const Pair& p = pairs[pair];
    Tangent t;
    t.k = kin(p, y);
    const Vec3& n = t.k.n;
    Vec3 dv = load(v(y, p.a));
    Vec3 arm = scene_.bodies[p.a].radius * spin(y, p.a);
    if (!p.wall) {
        dv -= load(v(y, p.b));
        arm += scene_.bodies[p.b].radius * spin(y, p.b);
        const double d = p.R - t.k.x;
        t.ndot = (dv - dv.dot(n) * n) / d;
    }
    const Vec3 w = dv - cross(arm, n);
    t.u = w - w.dot(n) * n;
    const Vec3 s = spring(y, pair);
    t.s = s - s.dot(n) * n;
    t.F = tangential::normal_force(laws_[pair], t.k.x, t.k.v, p.m);
    t.Fn = std::max(t.F, 0.0);
    if (!p.fr.active()) return t;
    t.kt = p.fr.stiffness(t.k.x);
    t.T = -t.kt * t.s;
    const bool dashpot = p.fr.damping > 0;
    if (dashpot) {
        t.gamma = p.fr.damping * std::sqrt(p.m * t.kt);
        t.T -= t.gamma * t.u;
    }
    switch (p.slide) {
    case Slide::stick:
        t.Ft = t.T;
        break;
    case Slide::slip: {
        const Vec3& along = dashpot ? t.u : t.s;
        const double len = along.norm();
        t.dir = len > 0 ? Vec3(along / len) : p.e;
        t.Ft = -p.fr.mu * t.Fn * t.dir;
        break;
    }
    case Slide::unloaded:
        break;
    }
    return t;
}

void Model::friction_rhs(const double* y, double* yd) const {
    for (long j = ow(); j < size(); ++j)
        yd[j] = 0;
    const int np = static_cast<int>(pairs.size());
    // The forces and torques first (they depend on the state alone), then
    // the springs' rates, whose slip part needs the overlaps' accelerations.
    for (int i = 0; i < np; ++i) {
        const Pair& p = pairs[i];
        if (p.mode != Mode::contact) continue;
        const Tangent t = tangent(i, y);
        yd[oe()] -= t.F * t.k.v; // the normal force's power on the bodies
        if (!p.fr.active()) continue;
        const Vec3 c = cross(t.k.n, t.Ft);
        double* aa = yd + nb_ * dim_ + p.a * dim_;
        for (int k = 0; k < dim_; ++k)
            aa[k] += t.Ft[k] * inv_m_[p.a];
        const double ra = scene_.bodies[p.a].radius;
        for (int k = 0; k < 3; ++k)
            yd[ow() + 3 * p.a + k] -= ra * c[k] * inv_i_[p.a];
        if (!p.wall) {
            double* ab = yd + nb_ * dim_ + p.b * dim_;
            for (int k = 0; k < dim_; ++k)
                ab[k] -= t.Ft[k] * inv_m_[p.b];
            const double rb = scene_.bodies[p.b].radius;
            for (int k = 0; k < 3; ++k)
                yd[ow() + 3 * p.b + k] -= rb * c[k] * inv_i_[p.b];
        }
        yd[oe() + 1] += t.Ft.dot(t.u);
    }
    for (int i = 0; i < np; ++i) {
        const Pair& p = pairs[i];
        if (p.mode != Mode::contact || !p.fr.active() || p.slide == Slide::unloaded) continue;
        Vec3 ds = Vec3::Zero(); // slip with a dashpot: the spring is L u/|u|, not integrated
        if (p.slide == Slide::slip && p.fr.damping > 0) {
            set3(yd + os() + 3 * i, ds);
            continue;
        }
        const Tangent t = tangent(i, y);
        const Vec3 s = spring(y, i);
        ds = t.u - s.dot(t.ndot) * t.k.n;
        if (p.slide == Slide::slip) {
            // u - h e = f P(u) + L' e with P(u) = u - (u . e) e, f = 1: the
            // direction turns at |P(u)| / |s|, which is singular where the
            // limit L = |s| vanishes (the end of a sliding contact, and its
            // start): f = |s| / hypot(|s|, floor) keeps it finite, changing
            // the direction's rate by (floor / |s|)^2 / 2, floor = 1e-9 of
            // the contact's slip limit scale (Pair::slip_floor): above 1e-12
            // only where |s| is below 7e-4 of that scale, at the ends of
            // the contact, where the Coulomb force is small.
            const double h = slip_rate(i, y, yd), ue = t.u.dot(t.dir), len = t.s.norm();
            const double f = len / std::hypot(len, p.slip_floor);
            ds = f * (t.u - ue * t.dir) + (ue - h) * t.dir - s.dot(t.ndot) * t.k.n;
        }
        set3(yd + os() + 3 * i, ds);
    }
}

double Model::slip_rate(int pair, const double* y, const double* yd) const {
    const Pair& p = pairs[pair];
    const Tangent t = tangent(pair, y);
    // With a dashpot: u along the slip's direction at its start (Pair::e)
    // against stop_speed. It changes sign where u stops, even when a step
    // passes the stop (|u| - stop_speed would not, and the state found
    // there has u reversed); a slip whose u turns away from e fires it with
    // |u| large, and slip_end then renews e.
    if (p.fr.damping > 0) return t.u.dot(p.e) - p.stop_speed;
    const double xdd = t.F > 0 ? overlap_accel(pair, y, yd) : 0.0;
    return t.u.dot(t.dir) - tangential::limit_rate(laws_[pair], p.fr, t.k.x, t.k.v, xdd, p.m, p.R);
}

Vec3 Model::spring_now(int pair, const double* y) const {
    const Pair& p = pairs[pair];
    if (p.mode != Mode::contact || p.slide != Slide::slip || !(p.fr.damping > 0))
        return spring(y, pair);
    const Tangent t = tangent(pair, y);
    return t.kt > 0 ? Vec3(p.fr.mu * t.Fn / t.kt * t.dir) : Vec3::Zero();
}

void Model::friction_roots(const double* y, double* g) {
    const int np = static_cast<int>(pairs.size());
    bool slips = false; // a slip root without a dashpot needs the accelerations
    for (int i = 0; i < np; ++i)
        slips = slips || (pairs[i].mode == Mode::contact && pairs[i].slide == Slide::slip &&
                          !(pairs[i].fr.damping > 0));
    if (slips) {
        scratch_.resize(static_cast<std::size_t>(size()));
        rhs(y, scratch_.data());
    }
    for (int i = 0; i < np; ++i) {
        const Pair& p = pairs[i];
        g[2 * i] = g[2 * i + 1] = 1.0;
        if (p.mode != Mode::contact || !p.fr.active()) continue;
        const Tangent t = tangent(i, y);
        // The guards put each switch a hair past the exact crossing, so
        // that the new mode starts strictly inside its region.
        if (p.slide == Slide::stick) g[2 * i] = p.fr.mu * t.Fn - t.T.norm() + p.guard_force;
        // (with a dashpot the slip root u . e - stop_speed needs no guard:
        // the stick spring set at its crossing puts the force on the cone,
        // and the stick margin has its own guard)
        if (p.slide == Slide::slip)
            g[2 * i] = p.fr.damping > 0 ? slip_rate(i, y, nullptr)
                                        : slip_rate(i, y, scratch_.data()) + p.guard_speed;
        if (p.end == EndRule::overlap && is_damped(laws_[i])) g[2 * i + 1] = t.F;
    }
}

void Model::friction_directions(int* dir) const {
    for (std::size_t i = 0; i < pairs.size(); ++i) {
        dir[2 * i] = -1;
        dir[2 * i + 1] = pairs[i].slide == Slide::unloaded ? 1 : -1;
    }
}

void Model::spring_onset(int pair, double* y, double delta) {
    Pair& p = pairs[pair];
    set3(y + os() + 3 * pair, Vec3::Zero());
    p.slide = Slide::stick;
    p.e = Vec3::Zero();
    if (!p.fr.active()) return;
    const double x = p.overlap_scale > 0 ? p.overlap_scale / 10 : p.R;
    p.guard_force = 1e-13 * p.fr.mu *
                    std::visit([&](const auto& l) { return std::abs(l.elastic(x)); }, laws_[pair]);
    p.guard_speed = 1e-13 * speed_scale;
    p.slip_floor = 1e-9 * p.fr.mu *
                   std::visit([&](const auto& l) { return std::abs(l.elastic(x)); }, laws_[pair]) /
                   p.fr.stiffness(x);
    const Tangent t = tangent(pair, y);
    const double ut = t.u.norm();
    const tangential::OnsetTrial o =
        tangential::at_onset(laws_[pair], p.fr, p.m, std::max(t.k.v, 0.0), ut, delta);
    // slides from onset: the spring (0) will grow along u; with a dashpot
    // only above stick_speed, the slip root's level (below it u counts as 0)
    if (o.trial > o.bound && (!(p.fr.damping > 0) || ut > stick_speed) && ut > 0) {
        p.slide = Slide::slip;
        p.e = t.u / ut;
        p.stop_speed = stick_speed;
    }
}

void Model::spring_drop(int pair, double* y) {
    Pair& p = pairs[pair];
    set3(y + os() + 3 * pair, Vec3::Zero());
    p.slide = Slide::stick;
    p.e = Vec3::Zero();
}

bool Model::stick_limit(int pair, double* y) {
    Pair& p = pairs[pair];
    const Tangent t = tangent(pair, y);
    const double T = t.T.norm();
    if (!(T > 0) || !(t.kt > 0)) return false;
    if (p.fr.damping > 0) {
        // The update truncates the spring to L e, e = -T/|T|; its next trial
        // is -(mu Fn e + gamma u) to O(dt): outside the cone (2 mu Fn e.u +
        // gamma |u|^2 > 0) it slips, and its direction turns onto u's.
        const double limit = p.fr.mu * t.Fn, un = t.u.norm();
        const Vec3 e = -t.T / T;
        const bool outside = (limit * e + t.gamma * t.u).squaredNorm() > limit * limit;
        // Within 2 stick_speed of rest (the most a slip_end leaves) the
        // slip resumed is the one that just stopped: it goes on along the
        // stop direction slip_end set (the spring's, carried), as u/|u|
        // down here is CVODE's velocity error over |u| (taking it moved a
        // small_gas_friction rebound by 5e-4 m/s with the sample interval,
        // and the gas by up to 1.3e-4 m with rtol: docs/many-reference.md,
        // "Slip -> stick on many bodies").
        const Vec3 c = p.e - p.e.dot(t.k.n) * t.k.n;
        const double cn = c.norm();
        const bool resumed = un <= 2 * stick_speed && cn > 0 && c.dot(t.u) > 0;
        const Vec3 d = resumed ? Vec3(c / cn) : Vec3(t.u / un);
        const double ud = t.u.dot(d); // > 0: the slip root u . d - stop_speed starts positive
        if (outside && un > stick_speed) {
            p.e = d;
            p.stop_speed = resumed ? std::min(stick_speed, ud / 4) : stick_speed;
            set3(y + os() + 3 * pair, limit / t.kt * p.e);
            p.slide = Slide::slip;
            return true;
        }
        // |u| below stick_speed and still stretching the spring past the
        // cone: a slip that was ended early at |u| = stick_speed (the stick
        // spring then stretches at kt |u|, which outgrows what the dashpot
        // relieves when the contact decelerates slowly: friction barely
        // holding). It slips on to a quarter of the speed it has, down to
        // 1e-2 stick_speed; below that it sticks with the force put 1e-10
        // of the limit inside the cone, along d (above).
        if (outside && un > 1e-2 * stick_speed) {
            p.e = d;
            p.stop_speed = ud / 4;
            set3(y + os() + 3 * pair, limit / t.kt * p.e);
            p.slide = Slide::slip;
            return true;
        }
        // A truncation: stick on with the spring at the limit.
        set3(y + os() + 3 * pair,
             (outside ? Vec3((1 - 1e-10) * limit * e - t.gamma * t.u) : Vec3(limit * e)) / t.kt);
        p.e = e;
        return false;
    }
    p.e = -t.T / T; // the spring's direction (T = -kt s)
    set3(y + os() + 3 * pair, p.fr.mu * t.Fn / t.kt * p.e);
    p.slide = Slide::slip;
    scratch_.resize(static_cast<std::size_t>(size()));
    rhs(y, scratch_.data());
    if (slip_rate(pair, y, scratch_.data()) > 0) return true;
    p.slide = Slide::stick; // truncated, and sticking shrinks it: stick on
    return false;
}

Vec3 Model::stop_direction(int pair, const Tangent& t) const {
    // u' = K Ft + a near the stop, K = 1/m_a + 1/m_b + r_a^2/I_a + r_b^2/I_b
    // (the contact point's compliance, isotropic in the tangent plane), a
    // the rest of u's rate. With u = r d: r' = -K mu Fn + a . d and d' =
    // (a - (a . d) d) / r, so the angle f of d to a obeys (K mu Fn/|a|) ln
    // tan(f/2) - ln sin f = ln r + C: f ~ r^(|a|/(K mu Fn - |a|)). The slip
    // turns onto a/|a| only as r -> 0, as that power (a small one for
    // gravity along a wall): a fixed step, whose slip stops at |u| ~ K mu
    // Fn dt, stops along the slip's own direction for any dt in reach, so
    // a/|a| is no scheme's limit. And u/|u| at |u| = stop_speed carries
    // CVODE's velocity error divided by stop_speed. So: the direction the
    // slip began with (e), carried into the current tangent plane, while
    // within 26 degrees (cos 0.9) of u/|u|; else u/|u|. Measurements:
    // docs/many-reference.md, "The tangential dashpot".
    const Pair& p = pairs[pair];
    const Vec3 e = p.e - p.e.dot(t.k.n) * t.k.n;
    const double en = e.norm();
    return en > 0 && e.dot(t.dir) > 0.9 * en ? Vec3(e / en) : t.dir;
}

bool Model::slip_end(int pair, double* y) {
    Pair& p = pairs[pair];
    const Tangent t = tangent(pair, y);
    // With a dashpot |u| = stop_speed here: the spring that keeps the force
    // (T = -(kt s + gamma u) = -mu Fn u/|u|), on the cone; the limit is that
    // of the update's s = -Ft/kt as stick_speed -> 0.
    if (p.fr.damping > 0 && t.u.norm() > 2 * p.stop_speed) { // u turned away from e
        p.e = t.dir;
        return false;
    }
    if (p.fr.damping > 0 && t.kt > 0) {
        const Vec3 e = stop_direction(pair, t);
        set3(y + os() + 3 * pair, (p.fr.mu * t.Fn * e - t.gamma * t.u) / t.kt);
        p.e = e;
    } else if (t.kt > 0) {
        set3(y + os() + 3 * pair, p.fr.mu * t.Fn / t.kt * t.dir);
    }
    p.slide = Slide::stick;
    return true;
}

void Model::force_zero(int pair, double* y) {
    Pair& p = pairs[pair];
    p.slide = p.slide == Slide::unloaded ? Slide::stick : Slide::unloaded;
    set3(y + os() + 3 * pair, Vec3::Zero());
}

} // namespace demlab::reference::detail
