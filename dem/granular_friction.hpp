// The tangential half of the many-body force loop (common/friction.hpp for
// the model): the spring of each open frictional contact, kept by pool slot
// in the contact-set layer, carried into the current tangent plane, grown by
// the contact points' relative tangential displacement of the step, and
// held at the Coulomb limit in slip; the force it gives, and the torque.
//
// Time levels (the splitting's step n -> n+1): the force is evaluated at
// x_{n+1}; the spring grows by dt times the relative tangential velocity of
// the state (v and w after the opening kick: for velocity Verlet the
// half-step velocities, whose dt multiple is exactly the step's
// displacement), and the dashpot sees the predicted end-of-step velocities,
// as the normal dashpot does. Normal and tangential parts are then both at
// level n+1 (the inconsistency Xue et al. 2023 find in common updates).
#pragma once
#include "common/friction.hpp"
#include "common/scene.hpp"
#include "dem/granular_forces.hpp"

#include <cmath>

namespace demlab::dem {

/// 1 / the moment of inertia of a solid sphere, 2/5 m r^2 (0: fixed). A
/// disc of a 2-D scene is a sphere moving in the plane.
inline double inverse_inertia(const Body& b) {
    return b.fixed() ? 0.0 : 1.0 / (0.4 * b.mass * b.radius * b.radius);
}

namespace granular_detail {

// The tangential part of the relative velocity of the contact points, u =
// (relative velocity) - a x n, with a = r_i w_i + r_j w_j (a wall: r_i w_i).
[[gnu::always_inline]] inline void slip_velocity(double vx, double vy, double vz, double ax,
                                                 double ay, double az, const Touch& t,
                                                 double (&u)[3]) {
    const double ux = vx - (ay * t.nz - az * t.ny);
    const double uy = vy - (az * t.nx - ax * t.nz);
    const double uz = vz - (ax * t.ny - ay * t.nx);
    const double un = ux * t.nx + uy * t.ny + uz * t.nz;
    u[0] = ux - un * t.nx, u[1] = uy - un * t.ny, u[2] = uz - un * t.nz;
}

// The spring of touching contact k updated and its force added to f (which
// holds the normal force); c = n x (tangential force), from which the
// torques follow (body i: -r_i c, body j: -r_j c). d: the slip velocity of
// the displacement, p: the one the dashpot sees.
template <class Key>
[[gnu::always_inline]] inline void
tangential(const EvalContext& e, PairSet<Key>& S, TrackLog& log, const Friction& fr, const Touch& t,
           const double (&d)[3], const double (&p)[3], double& fx, double& fy, double& fz,
           double& cx, double& cy, double& cz) {
    Spring* sp;
    if (t.slot >= 0) {
        sp = &S.spring[static_cast<std::size_t>(t.slot)];
        // carried into the current tangent plane with its length kept: the
        // projection rescaled by q = |s| / |projected s| = sqrt(1 + e), e =
        // sn^2 / |projected s|^2, by its series 1 + e/2 - e^2/8 (error below
        // e^3/16 < 1e-16 while e < 1e-5, a normal turning up to 3e-3 rad a
        // step), by the root beyond
        Spring& s = *sp;
        const double sn = s.x * t.nx + s.y * t.ny + s.z * t.nz;
        if (sn != 0) {
            s.x -= sn * t.nx, s.y -= sn * t.ny, s.z -= sn * t.nz;
            const double after = s.x * s.x + s.y * s.y + s.z * s.z;
            if (after > 0) {
                const double e2 = sn * sn / after;
                const double q = e2 < 1e-5 ? 1 + e2 * (0.5 - 0.125 * e2) : std::sqrt(1 + e2);
                s.x *= q, s.y *= q, s.z *= q;
            }
        }
        s.x += e.dt * d[0], s.y += e.dt * d[1], s.z += e.dt * d[2];
    } else { // opened by this evaluation: the displacement since the onset
        const Opened& op = log.opened.back();
        sp = &log.springs.back();
        const double since = e.t - op.ep.onset;
        *sp = {since * d[0], since * d[1], since * d[2]};
    }
    Spring& s = *sp;
    const double kt = fr.stiffness(t.ov);
    const double g = fr.damping != 0 ? fr.damping * std::sqrt(t.m * kt) : 0.0;
    double tx = -kt * s.x - g * p[0], ty = -kt * s.y - g * p[1], tz = -kt * s.z - g * p[2];
    const double limit = fr.mu * std::max(t.F, 0.0);
    const double t2 = tx * tx + ty * ty + tz * tz;
    if (t2 > limit * limit) { // slip: the force on the Coulomb cone, the spring its share
        const double q = limit / std::sqrt(t2);
        tx *= q, ty *= q, tz *= q;
        if (kt > 0) {
            const double ik = 1 / kt;
            s = {-tx * ik, -ty * ik, -tz * ik};
        }
    }
    fx += tx, fy += ty, fz += tz;
    cx = t.ny * tz - t.nz * ty;
    cy = t.nz * tx - t.nx * tz;
    cz = t.nx * ty - t.ny * tx;
}

// Rolling resistance (friction.hpp): a torque on body i of magnitude
// rolling_mu R* Fn against the relative angular velocity w (i's minus j's,
// its twist about n removed), capped at what stops that rotation within the
// step (q: the pair's summed 1/I), so that it damps the rolling rather
// than flipping it each step near rest (the constant torque's chatter).
[[gnu::always_inline]] inline void rolling(const Friction& fr, const Touch& t, double r_eff,
                                           double wx, double wy, double wz, double q, double dt,
                                           double& mx, double& my, double& mz) {
    const double wn = wx * t.nx + wy * t.ny + wz * t.nz;
    wx -= wn * t.nx, wy -= wn * t.ny, wz -= wn * t.nz;
    const double w = std::sqrt(wx * wx + wy * wy + wz * wz);
    if (!(w > 0)) {
        mx = my = mz = 0;
        return;
    }
    const double m = std::min(fr.rolling_mu * r_eff * std::max(t.F, 0.0), w / (q * dt));
    mx = -m * wx / w, my = -m * wy / w, mz = -m * wz / w;
}

// The friction a touching contact runs: the rule's, or under a PerPairTsuji
// law (granular_forces.hpp) the rule's with kt scaled to the pair, kt_unit s
// (kt = 8 G* sqrt(R*) for a model rule).
[[gnu::always_inline]] inline Friction pair_friction(const Friction& fr, const Touch& t) {
    Friction f = fr;
    f.kt *= t.s;
    return f;
}

} // namespace granular_detail

/// Body pair k of a frictional run (always tracked: only the splitting
/// schemes run friction): true when touching, the force on body i in f
/// (j takes -f), c = n x (tangential force) for the torques and m the
/// rolling torque on i (j takes -m).
template <class L, bool ForceEnd, bool Periodic>
[[gnu::always_inline]] inline bool
pair_force_friction(const EvalContext& e, PairSet<Candidate>& S, std::size_t k, const L& law,
                    const Friction& fr, double& fx, double& fy, double& fz, double& cx, double& cy,
                    double& cz, double& mx, double& my, double& mz, TrackLog& log) {
    return pair_contact<L, ForceEnd, Periodic, true, true>(e, S, k, law, log, [&](const Touch& t) {
        fx = t.F * t.nx, fy = t.F * t.ny, fz = t.F * t.nz;
        cx = cy = cz = 0;
        mx = my = mz = 0;
        if (!fr.active()) return;
        const Bodies& B = *e.b;
        const std::size_t i = t.i, j = t.j;
        const double* ki = B.kin.data() + Bodies::kin_stride * i;
        const double* kj = B.kin.data() + Bodies::kin_stride * j;
        double d[3], p[3];
        granular_detail::slip_velocity(ki[0] - kj[0], ki[1] - kj[1], ki[2] - kj[2], ki[3] + kj[3],
                                       ki[4] + kj[4], ki[5] + kj[5], t, d);
        granular_detail::slip_velocity(t.dvx, t.dvy, t.dvz, ki[6] + kj[6], ki[7] + kj[7],
                                       ki[8] + kj[8], t, p);
        if constexpr (per_pair_law<L>)
            granular_detail::tangential(e, S, log, granular_detail::pair_friction(fr, t), t, d, p,
                                        fx, fy, fz, cx, cy, cz);
        else
            granular_detail::tangential(e, S, log, fr, t, d, p, fx, fy, fz, cx, cy, cz);
        if (fr.rolling_mu > 0) {
            const double ri = B.r[i], rj = B.r[j];
            granular_detail::rolling(fr, t, ri * rj / (ri + rj), e.wx[i] - e.wx[j],
                                     e.wy[i] - e.wy[j], e.wz[i] - e.wz[j], B.inv_I[i] + B.inv_I[j],
                                     e.dt, mx, my, mz);
        }
    });
}

/// Body against wall k of a frictional run: as pair_force_friction (the
/// torque on the body is -r c).
template <class L, bool ForceEnd>
[[gnu::always_inline]] inline bool
wall_force_friction(const EvalContext& e, PairSet<WallCandidate>& S, std::size_t k, const Walls& W,
                    const L& law, const Friction& fr, double& fx, double& fy, double& fz,
                    double& cx, double& cy, double& cz, double& mx, double& my, double& mz,
                    TrackLog& log) {
    return wall_contact<L, ForceEnd, true, true>(e, S, k, W, law, log, [&](const Touch& t) {
        fx = t.F * t.nx, fy = t.F * t.ny, fz = t.F * t.nz;
        cx = cy = cz = 0;
        mx = my = mz = 0;
        if (!fr.active()) return;
        const Bodies& B = *e.b;
        const std::size_t i = t.i;
        const double* ki = B.kin.data() + Bodies::kin_stride * i;
        double d[3], p[3];
        granular_detail::slip_velocity(ki[0], ki[1], ki[2], ki[3], ki[4], ki[5], t, d);
        granular_detail::slip_velocity(t.dvx, t.dvy, t.dvz, ki[6], ki[7], ki[8], t, p);
        if constexpr (per_pair_law<L>)
            granular_detail::tangential(e, S, log, granular_detail::pair_friction(fr, t), t, d, p,
                                        fx, fy, fz, cx, cy, cz);
        else
            granular_detail::tangential(e, S, log, fr, t, d, p, fx, fy, fz, cx, cy, cz);
        if (fr.rolling_mu > 0)
            granular_detail::rolling(fr, t, B.r[i], e.wx[i], e.wy[i], e.wz[i], B.inv_I[i], e.dt, mx,
                                     my, mz);
    });
}

} // namespace demlab::dem
