// The many-body force loop, written once: the force of one body pair or
// body-wall pair from the structure-of-arrays state, with the pair's episode
// track updated on the way, compiled per law type, end rule and (for body
// pairs) periodicity, so that no pair pays a branch for a feature its scene
// lacks. granular_system.hpp runs these over the contact set, scattered by
// one thread or computed per pair and gathered per body by many.
#pragma once
#include "common/laws.hpp"
#include "dem/granular_pairs.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <new>
#include <type_traits>
#include <vector>

namespace demlab::dem {

/// An allocator of 64-byte aligned blocks (one cache line): for records
/// whose size is a multiple of a line, so that one record is whole lines.
template <class T>
struct LineAligned {
    using value_type = T;
    LineAligned() = default;
    template <class U>
    LineAligned(const LineAligned<U>&) noexcept {}
    T* allocate(std::size_t n) {
        return static_cast<T*>(::operator new (n * sizeof(T), std::align_val_t{64}));
    }
    void deallocate(T* p, std::size_t) noexcept { ::operator delete (p, std::align_val_t{64}); }
    friend bool operator==(LineAligned, LineAligned) { return true; }
};

/// Bodies as structure of arrays: free bodies at [0, nfree), fixed ones
/// after them. p* is the velocity the forces see (the splitting's
/// predicted end-of-step velocity).
struct Bodies {
    int n = 0, nfree = 0;
    std::vector<double> x, y, z, vx, vy, vz, ax, ay, az, px, py, pz;
    std::vector<double> r, inv_m, m;
    std::vector<std::int32_t> id; // scene index of the body stored here
    std::vector<int> group;
    // Rotation, in frictional scenes only (empty otherwise): angular
    // velocity, the angular velocity the forces see (as p*), and 1 / the
    // moment of inertia (solid sphere, 2/5 m r^2; 0 for a fixed body).
    std::vector<double> wx, wy, wz, pwx, pwy, pwz, inv_I;
    bool rotates() const { return !inv_I.empty(); }
    // A rotating run's accelerations and angular accelerations (torque /
    // moment of inertia), interleaved: acc_stride doubles a body, one cache
    // line (a, then alpha, two unused), in place of ax, ay, az (then
    // empty): a frictional pair adds to all six of both its bodies, which
    // is one line a body here instead of six. Vec3 a(u) and alpha(u) read
    // either layout.
    static constexpr std::size_t acc_stride = 8;
    std::vector<double, LineAligned<double>> acc;
    double* acc_of(std::size_t u) { return acc.data() + acc_stride * u; }
    const double* acc_of(std::size_t u) const { return acc.data() + acc_stride * u; }
    Vec3 a(std::size_t u) const {
        if (rotates()) return {acc_of(u)[0], acc_of(u)[1], acc_of(u)[2]};
        return {ax[u], ay[u], az[u]};
    }
    Vec3 alpha(std::size_t u) const {
        if (rotates()) return {acc_of(u)[3], acc_of(u)[4], acc_of(u)[5]};
        return Vec3::Zero();
    }
    void resize(int count) {
        n = count;
        for (auto* a : {&x, &y, &z, &vx, &vy, &vz, &ax, &ay, &az, &px, &py, &pz, &r, &inv_m, &m})
            a->assign(static_cast<std::size_t>(count), 0.0);
        id.assign(static_cast<std::size_t>(count), 0);
        group.assign(static_cast<std::size_t>(count), -1);
    }
    void add_rotation() {
        for (auto* a : {&wx, &wy, &wz, &pwx, &pwy, &pwz, &inv_I})
            a->assign(static_cast<std::size_t>(n), 0.0);
        kin.assign(kin_stride * static_cast<std::size_t>(n), 0.0);
        pos.assign(pos_stride * static_cast<std::size_t>(n), 0.0);
        acc.assign(acc_stride * static_cast<std::size_t>(n), 0.0);
        for (auto* a : {&ax, &ay, &az})
            std::vector<double>().swap(*a);
    }
    /// kin and pos of bodies [b0, b1) from the state and the velocities
    /// (pv*) and angular velocities (pw*) the forces see.
    void pack_kin(int b0, int b1, const double* pvx_, const double* pvy_, const double* pvz_,
                  const double* pwx_, const double* pwy_, const double* pwz_) {
        for (int k = b0; k < b1; ++k) {
            const auto u = static_cast<std::size_t>(k);
            double* q = kin.data() + kin_stride * u;
            const double rk = r[u];
            q[0] = vx[u], q[1] = vy[u], q[2] = vz[u];
            q[3] = rk * wx[u], q[4] = rk * wy[u], q[5] = rk * wz[u];
            q[6] = rk * pwx_[u], q[7] = rk * pwy_[u], q[8] = rk * pwz_[u];
            q[9] = rk * inv_I[u];
            q[10] = pvx_[u], q[11] = pvy_[u], q[12] = pvz_[u], q[13] = inv_m[u];
            put_pos(u);
        }
    }
    /// pos of bodies [b0, b1) from the state.
    void pack_pos(int b0, int b1) {
        for (int k = b0; k < b1; ++k)
            put_pos(static_cast<std::size_t>(k));
    }
    void put_pos(std::size_t u) {
        double* o = pos.data() + pos_stride * u;
        o[0] = x[u], o[1] = y[u], o[2] = z[u], o[3] = r[u];
    }
    /// Every per-body array of one double a body the run holds (rotation
    /// ones only when it rotates, and then not the accelerations, which are
    /// in `acc`), in a fixed order: for permutations.
    std::vector<std::vector<double>*> arrays() {
        std::vector<std::vector<double>*> v{&x,  &y,  &z,  &vx, &vy,    &vz,
                                            &px, &py, &pz, &r,  &inv_m, &m};
        if (rotates())
            for (auto* a : {&wx, &wy, &wz, &pwx, &pwy, &pwz, &inv_I})
                v.push_back(a);
        else
            for (auto* a : {&ax, &ay, &az})
                v.push_back(a);
        return v;
    }
    std::vector<const std::vector<double>*> arrays() const {
        const auto v = const_cast<Bodies*>(this)->arrays();
        return {v.begin(), v.end()};
    }
    // What a frictional evaluation reads of a body beyond the separation,
    // interleaved (kin_stride doubles a body: two whole cache lines instead
    // of fourteen arrays): v and r w (the state's), r w as the forces see it
    // (pw*), r / I, v as the forces see it (p*), 1 / m; two doubles unused.
    // And its separation's operands, x, y, z, r (pos_stride a body, half a
    // line). Copies written before each evaluation (not state: not
    // checkpointed); a memory sort permutes kin with the state, since a
    // rebuild between the kick that wrote it and the forces keeps it
    // (pos is written again from x, which the rebuild may wrap).
    static constexpr std::size_t kin_stride = 16, pos_stride = 4;
    std::vector<double, LineAligned<double>> kin, pos;
};

/// Plane walls as arrays (Scene::walls order); hw2 = half_width^2 (inf:
/// unbounded).
struct Walls {
    std::vector<double> px, py, pz, nx, ny, nz, hw2;
};

/// What every pair evaluation of one step reads.
struct EvalContext {
    const Bodies* b;
    const double *vx, *vy, *vz; // the velocities the forces see
    double t, dt;
    double lx = 0, ly = 0, lz = 0;                            // box lengths (periodic images)
    const double *wx = nullptr, *wy = nullptr, *wz = nullptr; // angular velocities they see
    // The least normal force under ForceEnd: 0 (the force-end rule's clamp),
    // or -inf when a loop compiled with ForceEnd runs an overlap-end scene
    // (the generic families: granular_typed.hpp, run_generic_typed), for which
    // max(F, -inf) is F exactly.
    double force_floor = 0;
};

namespace granular_detail {
// Time at which the overlap crossed zero between the last evaluation (t -
// dt, overlap prev) and now (overlap now), by linear interpolation.
inline double crossing(double t, double dt, double prev, double now) {
    if (!(std::isfinite(prev)) || prev == now) return t;
    return t - dt * now / (now - prev);
}

// Pair k opens an episode (rare: out of line, so that the loops stay small
// enough for the laws to be inlined).
template <class Key>
[[gnu::noinline, gnu::cold]] void opens(PairSet<Key>& S, std::size_t k, TrackLog& log,
                                        const OpenEpisode& ep) {
    S.episode[k] = opening;
    log.opened.push_back({k, ep});
    if (S.springs) log.springs.emplace_back();
}

// An open episode's largest overlap and its time, raised to (ov, t) when ov
// is deeper, without a branch (one taken about half the time in a settled
// bed, so mispredicted): std::max(best, ov) is ov exactly when ov > best;
// the time's bits are chosen by a mask.
inline void deepen(OpenEpisode& ep, double ov, double t) {
    const auto deeper = -static_cast<std::uint64_t>(ov > ep.best);
    ep.t_best = std::bit_cast<double>((std::bit_cast<std::uint64_t>(t) & deeper) |
                                      (std::bit_cast<std::uint64_t>(ep.t_best) & ~deeper));
    ep.best = std::max(ep.best, ov);
}

// A touching evaluation of pair k: opens its episode (onset interpolated
// from the overlap of the last evaluation, which `prev` computes only then;
// the episode goes to the log until PairSet::commit) or raises its maximum.
template <class Key, class Prev>
inline void touching(PairSet<Key>& S, std::size_t k, TrackLog& log, const EvalContext& e,
                     Prev&& prev, double ov, double rate) {
    const std::int32_t slot = S.episode[k];
    if (slot < 0) [[unlikely]] {
        opens(S, k, log, {crossing(e.t, e.dt, prev(), ov), rate, ov, e.t});
        return;
    }
    deepen(S.pool[static_cast<std::size_t>(slot)], ov, e.t);
}

// A non-touching evaluation of pair k with an open episode: it ends.
template <class Key>
[[gnu::noinline, gnu::cold]] void ending(PairSet<Key>& S, std::size_t k, TrackLog& log,
                                         std::int32_t a, std::int32_t b, bool wall,
                                         double separation, double rebound) {
    const std::int32_t slot = S.episode[k];
    const OpenEpisode& ep = S.pool[static_cast<std::size_t>(slot)];
    log.ended.push_back({a, b, wall, slot, static_cast<std::int32_t>(k), ep.onset, separation,
                         ep.impact, rebound, ep.best, ep.t_best});
    S.episode[k] = no_episode;
}
} // namespace granular_detail

/// The normal contact of a touching pair as the force loops pass it on: the
/// unit normal (from the other body, or the wall, towards body i), the
/// overlap, the normal force (clamped at 0 under ForceEnd) and the pair's
/// effective mass.
struct Touch {
    std::size_t i, j;
    double nx, ny, nz, ov, F, m;
    // the pair's episode before this evaluation (tracked evaluations): its
    // pool slot, or negative when this evaluation opened it
    std::int32_t slot = no_episode;
    double dvx = 0, dvy = 0, dvz = 0; // the relative velocity the forces see (i's minus j's)
    // the pair's stiffness scale under a PerPairTsuji law (sqrt(R*), which
    // multiplies k and kt); 1 under every other law, where it folds away
    double s = 1;
};

/// The normal law of a run whose stiffnesses vary per pair (a
/// `model = "hertz-mindlin"` rule over bodies of several radii,
/// ContactRule::per_pair_radius): tsuji with k = k_unit s per pair, s the
/// pair's entry of PairSet::scale (sqrt(R*) for a model rule: k_unit = 4/3
/// E*; 1 for a rule of its own law: k_unit = its k). Only the splitting
/// schemes are compiled for it (granular_per_pair.cpp), so no other
/// loop carries the scale.
struct PerPairTsuji {
    double k = 0; // k_unit: N/m^1.5 per sqrt(m) for a model rule, N/m^1.5 otherwise
    double a = 0;
    EndRule end = EndRule::overlap;
    Tsuji at(double s) const { return Tsuji{.k = k * s, .a = a, .end = end}; }
};
template <class L>
inline constexpr bool per_pair_law = std::is_same_v<L, PerPairTsuji>;

/// What a body-pair loop computes first of candidate c: the separation
/// (body i's centre minus body j's, shifted by the pair's periodic image),
/// its square and the sum of the two radii. Written once for pair_contact
/// and the vector kernel's phase A (granular_system.hpp, its scalar steps);
/// always inlined, so each loop compiles as with the lines in place (objdump:
/// the same instructions). The table methods' loop (granular_table_loop.hpp)
/// keeps its own copy: there the helper changed the register allocation.
struct PairGap {
    double dx, dy, dz, d2, R;
};
template <bool Periodic>
[[gnu::always_inline]] inline PairGap pair_gap(const Bodies& B, const EvalContext& e,
                                               const Candidate& c) {
    const std::size_t i = static_cast<std::size_t>(c.i), j = static_cast<std::size_t>(c.j);
    double dx = B.x[i] - B.x[j], dy = B.y[i] - B.y[j], dz = B.z[i] - B.z[j];
    if constexpr (Periodic) {
        dx -= c.image[0] * e.lx;
        dy -= c.image[1] * e.ly;
        dz -= c.image[2] * e.lz;
    }
    return {dx, dy, dz, dx * dx + dy * dy + dz * dz, B.r[i] + B.r[j]};
}

/// A velocity the forces see (of one body).
struct Vel {
    double x, y, z;
};
template <bool Kin>
[[gnu::always_inline]] inline Vel seen_velocity(const EvalContext& e, std::size_t i) {
    if constexpr (Kin) {
        const double* q = e.b->kin.data() + Bodies::kin_stride * i + 10;
        return {q[0], q[1], q[2]};
    } else {
        return {e.vx[i], e.vy[i], e.vz[i]};
    }
}

/// Body pair c: true when touching, and then `touched(Touch)` is called.
/// With Track, updates the pair's track and a completed episode goes to
/// `ended`; without (the stages of the generic schemes, whose tracking is a
/// pass of its own at the step's end) the track is untouched. With Kin (a
/// frictional run) the velocities the forces see are read from Bodies::kin,
/// packed before every evaluation, instead of e.v* (which the splitting's
/// vector kick may leave stale: ManySystem::splitting_step).
template <class L, bool ForceEnd, bool Periodic, bool Track, bool Kin = false, class Touched>
[[gnu::always_inline]] inline bool pair_contact(const EvalContext& e, PairSet<Candidate>& S,
                                                std::size_t k, const L& law, TrackLog& log,
                                                Touched&& touched) {
    const Bodies& B = *e.b;
    const Candidate& c = S.keys[k];
    const std::size_t i = static_cast<std::size_t>(c.i), j = static_cast<std::size_t>(c.j);
    const PairGap gap = pair_gap<Periodic>(B, e, c);
    const double dx = gap.dx, dy = gap.dy, dz = gap.dz, d2 = gap.d2, R = gap.R;
    if (!(d2 < R * R)) {
        if constexpr (!Track) return false;
        if (S.episode[k] >= 0) [[unlikely]] {
            const double dist = std::sqrt(d2), inv = 1 / dist;
            const Vel vi = seen_velocity<Kin>(e, i), vj = seen_velocity<Kin>(e, j);
            const double rate =
                -((vi.x - vj.x) * dx + (vi.y - vj.y) * dy + (vi.z - vj.z) * dz) * inv;
            const double now = R - dist, prev = R - std::sqrt(S.last[k]);
            granular_detail::ending(S, k, log, c.i, c.j, false,
                                    granular_detail::crossing(e.t, e.dt, prev, now), -rate);
        }
        S.last[k] = d2;
        return false;
    }
    const double dist = std::sqrt(d2), inv = 1 / dist;
    const double nx = dx * inv, ny = dy * inv, nz = dz * inv;
    const double ov = R - dist;
    const Vel vi = seen_velocity<Kin>(e, i), vj = seen_velocity<Kin>(e, j);
    const double dvx = vi.x - vj.x, dvy = vi.y - vj.y, dvz = vi.z - vj.z;
    const double rate = -(dvx * nx + dvy * ny + dvz * nz);
    std::int32_t slot = no_episode;
    if constexpr (Track) {
        slot = S.episode[k];
        granular_detail::touching(
            S, k, log, e, [&] { return R - std::sqrt(S.last[k]); }, ov, rate);
        S.last[k] = d2;
    }
    const double m = 1.0 / (B.inv_m[i] + B.inv_m[j]);
    double F, s = 1;
    if constexpr (per_pair_law<L>) {
        s = S.scale[k];
        F = law.at(s).force(ov, rate, m);
    } else {
        F = law.force(ov, rate, m);
    }
    if constexpr (ForceEnd) F = std::max(F, e.force_floor);
    touched(Touch{i, j, nx, ny, nz, ov, F, m, slot, dvx, dvy, dvz, s});
    return true;
}

/// Body pair c: true when touching, with the (normal) force on body i in f
/// (body j takes -f). Track as for pair_contact.
template <class L, bool ForceEnd, bool Periodic, bool Track = true>
[[gnu::always_inline]] inline bool pair_force(const EvalContext& e, PairSet<Candidate>& S,
                                              std::size_t k, const L& law, double& fx, double& fy,
                                              double& fz, TrackLog& log) {
    return pair_contact<L, ForceEnd, Periodic, Track>(e, S, k, law, log, [&](const Touch& t) {
        fx = t.F * t.nx;
        fy = t.F * t.ny;
        fz = t.F * t.nz;
    });
}

/// Body against plane wall c: true when touching, and then `touched(Touch)`
/// (j = the wall). The track's `last` holds the overlap; Track and Kin as
/// for pair_contact.
template <class L, bool ForceEnd, bool Track, bool Kin = false, class Touched>
[[gnu::always_inline]] inline bool wall_contact(const EvalContext& e, PairSet<WallCandidate>& S,
                                                std::size_t k, const Walls& W, const L& law,
                                                TrackLog& log, Touched&& touched) {
    const Bodies& B = *e.b;
    const WallCandidate& c = S.keys[k];
    const std::size_t i = static_cast<std::size_t>(c.body), w = static_cast<std::size_t>(c.wall);
    const double ex = B.x[i] - W.px[w], ey = B.y[i] - W.py[w], ez = B.z[i] - W.pz[w];
    const double nx = W.nx[w], ny = W.ny[w], nz = W.nz[w];
    const double dist = ex * nx + ey * ny + ez * nz;
    const double ov = B.r[i] - dist;
    const double qx = ex - dist * nx, qy = ey - dist * ny, qz = ez - dist * nz;
    const bool in_range = qx * qx + qy * qy + qz * qz <= W.hw2[w];
    const Vel vi = seen_velocity<Kin>(e, i);
    const double rate = -(vi.x * nx + vi.y * ny + vi.z * nz);
    if (!(ov > 0 && in_range)) {
        if constexpr (!Track) return false;
        if (S.episode[k] >= 0) [[unlikely]]
            granular_detail::ending(S, k, log, c.body, c.wall, true,
                                    granular_detail::crossing(e.t, e.dt, S.last[k], ov), -rate);
        S.last[k] = ov;
        return false;
    }
    std::int32_t slot = no_episode;
    if constexpr (Track) {
        slot = S.episode[k];
        granular_detail::touching(
            S, k, log, e, [&] { return S.last[k]; }, ov, rate);
        S.last[k] = ov;
    }
    double F, s = 1;
    if constexpr (per_pair_law<L>) {
        s = S.scale[k];
        F = law.at(s).force(ov, rate, B.m[i]);
    } else {
        F = law.force(ov, rate, B.m[i]);
    }
    if constexpr (ForceEnd) F = std::max(F, e.force_floor);
    touched(Touch{i, w, nx, ny, nz, ov, F, B.m[i], slot, vi.x, vi.y, vi.z, s});
    return true;
}

/// Body against plane wall c: true when touching, the (normal) force on the
/// body in f. Track as for pair_contact.
template <class L, bool ForceEnd, bool Track = true>
[[gnu::always_inline]] inline bool wall_force(const EvalContext& e, PairSet<WallCandidate>& S,
                                              std::size_t k, const Walls& W, const L& law,
                                              double& fx, double& fy, double& fz, TrackLog& log) {
    return wall_contact<L, ForceEnd, Track>(e, S, k, W, law, log, [&](const Touch& t) {
        fx = t.F * t.nx;
        fy = t.F * t.ny;
        fz = t.F * t.nz;
    });
}

/// Hertz evaluated from square roots (x^1.5 = x sqrt(x)) rather than pow:
/// the many-body loop's form of the law.
struct HertzFast {
    double k = 0;
    EndRule end = EndRule::overlap;
    double force(double x, double, double) const { return k * spow15(x); }
    double energy(double x) const { return 0.4 * k * x * x * std::sqrt(x); }
    double dforce_dx(double x, double, double) const { return 1.5 * k * std::sqrt(x); }
    double dforce_dv(double, double, double) const { return 0.0; }
};
template <class L>
const L& many_law(const L& l) {
    return l;
}
inline HertzFast many_law(const Hertz& l) {
    return {l.k, l.end};
}

} // namespace demlab::dem
