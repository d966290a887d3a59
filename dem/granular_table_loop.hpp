// The table methods' many-body kernel (many_table, granular_table.hpp): Zhang & Whiten's
// velocity summation over the contact set. Per step, from the state at its
// start:
//   1. every candidate pair's overlap x, unit normal n and rate v; its
//      episode track follows (the evaluation at a step's end, as the
//      splitting's: onset, impact rate and largest overlap in the contact
//      set's pool, which list rebuilds carry by key);
//   2. pairs in contact, or approaching and touching within the step: the
//      contact-only change (dv, dx) of the relative normal motion from the
//      pair's table (scaled onto it, granular_table.hpp), split by mass
//      along n and summed on each body (eq. 15-16's dV_c, dX_c);
//   3. X += V dt + dX_c + g dt^2/2, V += dV_c + g dt.
// The "-strang" methods read each pair's table from the rate after half a
// gravity kick (the positions are the same; docs/table-method.md, section
// 6) and apply a body pair's increment along its normal at the step's
// midpoint of free flight (docs/table-method.md, "Many bodies"); their rate
// also takes half a kick of the normal's turning, and a body's simultaneous
// contacts are composed to second order by a second lookup (compose;
// section 9, "Where the gas's first order comes from"). One pass over the
// pairs per step (and the second lookups), one thread. The classic schemes' loops are untouched:
// this file is their only user of the tables. Included by granular_typed.hpp alone: each law's
// translation unit instantiates the kernels of its law.
#pragma once
#include "dem/granular_table.hpp"

#include "common/errors.hpp"
#include "dem/granular_kernels.hpp"
#include "dem/table_curve.hpp"
#include "dem/table_family.hpp"
#include "dem/table_motion.hpp"

#include <fmt/core.h>

#include <cmath>
#include <memory>
#include <type_traits>
#include <vector>

namespace demlab::dem {

namespace granular_table_detail {

// A pair's table and how its states scale onto it.
template <class Lookup>
struct Served {
    const Lookup* lookup = nullptr; // null: the rule covers no moving pair
    double inv_m_ref = 1, power = 0;
};

// Per-body sums of the step's contact-only changes.
struct Sums {
    std::vector<double> vx, vy, vz, xx, xy, xz;
    void reset(int n) {
        for (auto* a : {&vx, &vy, &vz, &xx, &xy, &xz})
            a->assign(static_cast<std::size_t>(n), 0.0);
    }
};

// Law types whose normalised damping may depend on the impact speed
// (docs/table-method.md, section 8): their runs keep each pair's impact
// speed (PairSet::impact) and read it through the lookups' speed_step (a
// curve family where the law needs one, the plain step where it does not).
// Every other law's kernel is the loop without it.
template <class W>
inline constexpr bool speed_law = std::is_same_v<W, KuwabaraKono> || std::is_same_v<W, General>;

template <class W, bool ForceEnd, bool Periodic, bool Strang, class Lookup>
class TableLoop {
public:
    using Run = ManyRun<W, ForceEnd, Periodic>;
    static constexpr bool Speed = speed_law<W>;

    TableLoop(Run& run, std::vector<Served<Lookup>> pairs, std::vector<Served<Lookup>> walls)
        : run_(run), pairs_(std::move(pairs)), walls_(std::move(walls)) {
        if constexpr (Speed) {
            ContactLayer& C = run.C;
            C.pairs.impact.assign(C.pairs.size(), 0.0), C.walls.impact.assign(C.walls.size(), 0.0);
            C.pairs.impacts = C.walls.impacts = true; // carried by every rebuild from now on
        }
    }

    // Step 1 and 2 at the state of time t: tracks, then the increments.
    DEMLAB_HOT void pass(double t) {
        Bodies& B = run_.B;
        ContactLayer& C = run_.C;
        auto& sys = run_.sys;
        sys.logs.resize(2);
        TrackLog& out = sys.logs[0];
        TrackLog& wout = sys.logs[1];
        EvalContext e = run_.e;
        e.t = t;
        s_.reset(B.n);
        if constexpr (Strang) {
            applied_.clear();
            count_.assign(static_cast<std::size_t>(B.n), 0);
        }
        const double h = run_.dt, kick = Strang ? 0.5 * h : 0.0;
        const Vec3 g = sys.g;
        PairSet<Candidate>& S = C.pairs;
        const std::size_t np = S.size();
        for (std::size_t k = 0; k < np; ++k) {
            const Candidate& c = S.keys[k];
            const auto i = static_cast<std::size_t>(c.i), j = static_cast<std::size_t>(c.j);
            double dx = B.x[i] - B.x[j], dy = B.y[i] - B.y[j], dz = B.z[i] - B.z[j];
            if constexpr (Periodic) {
                dx -= c.image[0] * e.lx;
                dy -= c.image[1] * e.ly;
                dz -= c.image[2] * e.lz;
            }
            const double d2 = dx * dx + dy * dy + dz * dz;
            const double R = B.r[i] + B.r[j];
            const double wx = B.vx[i] - B.vx[j], wy = B.vy[i] - B.vy[j], wz = B.vz[i] - B.vz[j];
            const double wd = wx * dx + wy * dy + wz * dz;
            const bool touching = d2 < R * R;
            if (!touching) {
                if constexpr (Speed) S.impact[k] = 0; // set again by the onset's lookup
                const bool open = S.episode[k] >= 0;
                if (open) [[unlikely]] {
                    const double dist = std::sqrt(d2);
                    granular_detail::ending(
                        S, k, out, c.i, c.j, false,
                        granular_detail::crossing(e.t, e.dt, R - std::sqrt(S.last[k]), R - dist),
                        wd / dist);
                }
                S.last[k] = d2;
                // moving apart: free flight (under Strang, a fixed partner sees the kick)
                if (!(wd < 0) && (!Strang || (B.inv_m[i] > 0) == (B.inv_m[j] > 0))) continue;
            }
            const double dist = std::sqrt(d2), inv = 1 / dist;
            const double n0x = dx * inv, n0y = dy * inv, n0z = dz * inv;
            const double ov = R - dist;
            double rate = -wd * inv;
            if (touching) {
                granular_detail::touching(
                    S, k, out, e, [&] { return R - std::sqrt(S.last[k]); }, ov, rate);
                S.last[k] = d2;
            }
            if constexpr (Strang) {
                // the free bodies' half kick, seen along n
                rate -= kick * (g.x() * n0x + g.y() * n0y + g.z() * n0z) *
                        ((B.inv_m[i] > 0) - (B.inv_m[j] > 0));
                // and the turning of the normal: in free flight the distance
                // accelerates by |w_t|^2 / dist (w_t: w less its part along
                // n), an acceleration of the overlap the 1-D table does not
                // see; with a rate-dependent force, ignoring it is first
                // order in dt (docs/table-method.md, section 9). Half of it
                // kicks the table's rate, as gravity's does.
                rate -= kick * (wx * wx + wy * wy + wz * wz - wd * wd / d2) * inv;
            }
            if (!touching && !(rate > 0 && ov + rate * h > 0)) continue;
            const Served<Lookup>& sv = pairs_[S.rule.empty() ? 0 : S.rule[k]];
            const double m = 1.0 / (B.inv_m[i] + B.inv_m[j]);
            double dv, dxc;
            double* vimp = Speed ? &S.impact[k] : nullptr;
            if (!increment(sv, m, ov, rate, h, dv, dxc, t, i, j, false, vimp)) continue;
            const double fv = -m * dv, fx = -m * dxc;
            const double ai = B.inv_m[i], aj = B.inv_m[j];
            double nx = n0x, ny = n0y, nz = n0z;
            if constexpr (Strang) {
                // along the normal at the step's midpoint (free flight from the
                // kicked state): the normal of an oblique contact turns during
                // the step, and the start's normal makes the impulse's
                // direction lag by half a step (first order in dt)
                const double f = kick * ((ai > 0) - (aj > 0));
                const double mx = dx + kick * (wx + f * g.x()), my = dy + kick * (wy + f * g.y()),
                             mz = dz + kick * (wz + f * g.z());
                const double im = 1 / std::sqrt(mx * mx + my * my + mz * mz);
                nx = mx * im, ny = my * im, nz = mz * im;
            }
            s_.vx[i] += (fv * ai) * nx, s_.vy[i] += (fv * ai) * ny, s_.vz[i] += (fv * ai) * nz;
            s_.xx[i] += (fx * ai) * nx, s_.xy[i] += (fx * ai) * ny, s_.xz[i] += (fx * ai) * nz;
            s_.vx[j] -= (fv * aj) * nx, s_.vy[j] -= (fv * aj) * ny, s_.vz[j] -= (fv * aj) * nz;
            s_.xx[j] -= (fx * aj) * nx, s_.xy[j] -= (fx * aj) * ny, s_.xz[j] -= (fx * aj) * nz;
            if constexpr (Strang) {
                applied_.push_back(
                    {i, j, false, nx, ny, nz, fv, fx, ov, rate, m, Speed ? *vimp : 0.0, &sv});
                ++count_[i], ++count_[j];
            }
        }
        PairSet<WallCandidate>& Q = C.walls;
        const Walls& Wl = sys.walls;
        const std::size_t nw = Q.size();
        for (std::size_t k = 0; k < nw; ++k) {
            const WallCandidate& c = Q.keys[k];
            const auto i = static_cast<std::size_t>(c.body), w = static_cast<std::size_t>(c.wall);
            const double ex = B.x[i] - Wl.px[w], ey = B.y[i] - Wl.py[w], ez = B.z[i] - Wl.pz[w];
            const double nx = Wl.nx[w], ny = Wl.ny[w], nz = Wl.nz[w];
            const double dist = ex * nx + ey * ny + ez * nz;
            const double ov = B.r[i] - dist;
            const double qx = ex - dist * nx, qy = ey - dist * ny, qz = ez - dist * nz;
            const bool in_range = qx * qx + qy * qy + qz * qz <= Wl.hw2[w];
            double rate = -(B.vx[i] * nx + B.vy[i] * ny + B.vz[i] * nz);
            const bool touching = ov > 0 && in_range;
            if (!touching) {
                if constexpr (Speed) Q.impact[k] = 0;
                if (Q.episode[k] >= 0) [[unlikely]]
                    granular_detail::ending(Q, k, wout, c.body, c.wall, true,
                                            granular_detail::crossing(e.t, e.dt, Q.last[k], ov),
                                            -rate);
                Q.last[k] = ov;
            } else {
                granular_detail::touching(
                    Q, k, wout, e, [&] { return Q.last[k]; }, ov, rate);
                Q.last[k] = ov;
            }
            if constexpr (Strang) rate -= kick * (g.x() * nx + g.y() * ny + g.z() * nz);
            if (!touching && !(in_range && rate > 0 && ov + rate * h > 0)) continue;
            const Served<Lookup>& sv = walls_[Q.rule.empty() ? 0 : Q.rule[k]];
            const double m = B.m[i];
            double dv, dxc;
            double* vimp = Speed ? &Q.impact[k] : nullptr;
            if (!increment(sv, m, ov, rate, h, dv, dxc, t, i, w, true, vimp)) continue;
            const double fv = -m * dv, fx = -m * dxc, ai = B.inv_m[i];
            s_.vx[i] += (fv * ai) * nx, s_.vy[i] += (fv * ai) * ny, s_.vz[i] += (fv * ai) * nz;
            s_.xx[i] += (fx * ai) * nx, s_.xy[i] += (fx * ai) * ny, s_.xz[i] += (fx * ai) * nz;
            if constexpr (Strang) {
                applied_.push_back(
                    {i, w, true, nx, ny, nz, fv, fx, ov, rate, m, Speed ? *vimp : 0.0, &sv});
                ++count_[i];
            }
        }
        sys.pair_evals += static_cast<long>(np + nw);
        if constexpr (Strang) compose(t, h);
    }

    // Step 3: the free bodies move; returns the largest squared speed.
    double update() {
        Bodies& B = run_.B;
        const double h = run_.dt;
        const Vec3 g = run_.sys.g;
        const double gx = 0.5 * h * h * g.x(), gy = 0.5 * h * h * g.y(), gz = 0.5 * h * h * g.z();
        double v2 = 0;
        for (int q = 0; q < B.nfree; ++q) {
            const auto k = static_cast<std::size_t>(q);
            B.x[k] += B.vx[k] * h + s_.xx[k] + gx;
            B.y[k] += B.vy[k] * h + s_.xy[k] + gy;
            B.z[k] += B.vz[k] * h + s_.xz[k] + gz;
            B.vx[k] += s_.vx[k] + h * g.x();
            B.vy[k] += s_.vy[k] + h * g.y();
            B.vz[k] += s_.vz[k] + h * g.z();
            v2 = std::max(v2, B.vx[k] * B.vx[k] + B.vy[k] * B.vy[k] + B.vz[k] * B.vz[k]);
        }
        return v2;
    }

private:
    // One contact's increment as the first pass applied it (the -strang
    // methods): bodies (b: the wall for a wall contact), the normal it was
    // applied along, -m dv and -m dx, the state it was looked up from (and
    // a speed law's impact speed after that lookup).
    struct Applied {
        std::size_t i, b;
        bool wall;
        double nx, ny, nz, fv, fx, x, v, m, vimp;
        const Served<Lookup>* sv;
    };

    // A body's simultaneous contacts composed to second order (-strang
    // methods). The first pass sums each contact's increment as if it acted
    // alone from the step's start, which drops (h^2/2) (dF/dv) rho a step,
    // rho the other contacts' part of the contact's rate change:
    // first order with damping (docs/table-method.md, section 9). Each
    // contact whose bodies have another contact in the step is looked up
    // again from its rate shifted by half the others' change of it over
    // the step (the first pass's sums less its own increment, along its
    // normal), which adds that term, and its increment is replaced. All
    // lookups read the first pass's sums; the replacements are applied
    // after them, in the contact set's order: deterministic.
    void compose(double t, double h) {
        const Bodies& B = run_.B;
        redo_.clear();
        for (std::size_t k = 0; k < applied_.size(); ++k) {
            const Applied& a = applied_[k];
            if (count_[a.i] < 2 && (a.wall || count_[a.b] < 2)) continue;
            const double ai = B.inv_m[a.i];
            // the others' change of i's velocity along n, less j's
            double rel = (s_.vx[a.i] - a.fv * ai * a.nx) * a.nx +
                         (s_.vy[a.i] - a.fv * ai * a.ny) * a.ny +
                         (s_.vz[a.i] - a.fv * ai * a.nz) * a.nz;
            if (!a.wall) {
                const double aj = B.inv_m[a.b];
                rel -= (s_.vx[a.b] + a.fv * aj * a.nx) * a.nx +
                       (s_.vy[a.b] + a.fv * aj * a.ny) * a.ny +
                       (s_.vz[a.b] + a.fv * aj * a.nz) * a.nz;
            }
            double dv = 0, dx = 0, vimp = a.vimp; // the pair's speed, read, not kept
            if (!increment(*a.sv, a.m, a.x, a.v - 0.5 * rel, h, dv, dx, t, a.i, a.b, a.wall,
                           Speed ? &vimp : nullptr))
                dv = dx = 0;
            redo_.push_back({k, -a.m * dv, -a.m * dx});
        }
        for (const Redo& r : redo_) {
            const Applied& a = applied_[r.k];
            const double dfv = r.fv - a.fv, dfx = r.fx - a.fx;
            const double ai = B.inv_m[a.i];
            s_.vx[a.i] += (dfv * ai) * a.nx, s_.vy[a.i] += (dfv * ai) * a.ny,
                s_.vz[a.i] += (dfv * ai) * a.nz;
            s_.xx[a.i] += (dfx * ai) * a.nx, s_.xy[a.i] += (dfx * ai) * a.ny,
                s_.xz[a.i] += (dfx * ai) * a.nz;
            if (a.wall) continue;
            const double aj = B.inv_m[a.b];
            s_.vx[a.b] -= (dfv * aj) * a.nx, s_.vy[a.b] -= (dfv * aj) * a.ny,
                s_.vz[a.b] -= (dfv * aj) * a.nz;
            s_.xx[a.b] -= (dfx * aj) * a.nx, s_.xy[a.b] -= (dfx * aj) * a.ny,
                s_.xz[a.b] -= (dfx * aj) * a.nz;
        }
    }
    struct Redo {
        std::size_t k;
        double fv, fx;
    };

    // The pair's increment over h from (x, v) by its table, scaled back
    // (false: free motion, nothing to add). A speed law's pair reads and
    // updates its impact speed *vimp (in the table's scaled units: the
    // scaled pair's impact speed, v0 / l).
    bool increment(const Served<Lookup>& sv, double m, double x, double v, double h, double& dv,
                   double& dx, double t, std::size_t a, std::size_t b, bool wall,
                   double* vimp) const {
        if (!sv.lookup) return false;
        double l = 1;
        if (sv.power != 0) {
            const double q = m * sv.inv_m_ref;
            l = sv.power == 2 ? q * q : std::pow(q, sv.power);
        }
        TableStep r;
        if (l == 1) {
            r = step(*sv.lookup, x, v, h, vimp);
        } else {
            const double il = 1 / l;
            r = step(*sv.lookup, x * il, v * il, h, vimp);
            r.inc.dv *= l, r.inc.dx *= l;
        }
        if (r.status == TableStep::off_curve) [[unlikely]]
            off_curve(t, a, b, wall, x, v);
        if constexpr (Speed)
            if (r.status == TableStep::off_family) [[unlikely]]
                off_family(t, a, b, wall, *vimp * l);
        if (r.status != TableStep::ok) return false;
        dv = r.inc.dv, dx = r.inc.dx;
        return true;
    }
    static TableStep step(const Lookup& l, double x, double v, double h, double* vimp) {
        if constexpr (Speed)
            return l.speed_step(x, v, h, *vimp);
        else if constexpr (std::is_same_v<Lookup, MotionLookup>)
            return (void)h, (void)vimp, l.step(x, v);
        else
            return (void)vimp, l.step(x, v, h);
    }
    [[noreturn, gnu::cold]] void off_family(double t, std::size_t a, std::size_t b, bool wall,
                                            double v_imp) const {
        throw NumericalError(
            NumericalKind::table_out_of_range,
            fmt::format("table method at t = {} s, bodies {}: impact speed {} m/s is beyond the "
                        "impact speeds the rule's family of normalised curves covers (its "
                        "damping depends on the impact speed; the family covers the rule's speed "
                        "bound, 1.25 x the bodies' speeds)",
                        t, who(a, b, wall), v_imp));
    }
    std::string who(std::size_t a, std::size_t b, bool wall) const {
        const auto id = [&](std::size_t k) {
            return run_.names[static_cast<std::size_t>(run_.B.id[k])];
        };
        return wall ? id(a) + " (with wall " + run_.scene.walls[b].id + ")" : id(a) + ", " + id(b);
    }
    [[noreturn, gnu::cold]] void off_curve(double t, std::size_t a, std::size_t b, bool wall,
                                           double x, double v) const {
        throw NumericalError(
            NumericalKind::table_out_of_range,
            fmt::format("table method at t = {} s, bodies {}: overlap {} m, rate {} m/s lies past "
                        "the end of a normalised curve whose contact never ended",
                        t, who(a, b, wall), x, v));
    }

    Run& run_;
    std::vector<Served<Lookup>> pairs_, walls_;
    Sums s_;
    std::vector<Applied> applied_; // -strang: this step's increments (compose)
    std::vector<int> count_;       // -strang: contacts applied per body this step
    std::vector<Redo> redo_;
};

template <class W, bool ForceEnd, bool Periodic, bool Strang, class Lookup>
ManyResult table_loop(ManyRun<W, ForceEnd, Periodic>& run, const ManyTablePlan& plan,
                      const std::vector<const Lookup*>& lookups) {
    const auto served = [&](const std::vector<int>& groups) {
        std::vector<Served<Lookup>> s;
        for (const int g : groups) {
            if (g < 0) {
                s.push_back({});
                continue;
            }
            const ManyTableGroup& G = plan.groups[static_cast<std::size_t>(g)];
            s.push_back({lookups[static_cast<std::size_t>(g)], 1 / G.m_ref, G.power});
        }
        return s;
    };
    TableLoop<W, ForceEnd, Periodic, Strang, Lookup> loop(run, served(plan.body_group),
                                                          served(plan.wall_group));
    const Bodies& B = run.B;
    const double dt = run.dt, skin = run.skin;
    double v2 = 0;
    for (int k = 0; k < B.nfree; ++k) {
        const auto u = static_cast<std::size_t>(k);
        v2 = std::max(v2, B.vx[u] * B.vx[u] + B.vy[u] * B.vy[u] + B.vz[u] * B.vz[u]);
    }
    if (2 * dt * std::sqrt(v2) >= 0.5 * skin)
        throw InputError(fmt::format(
            "--skin {:g} m: with --method {} a body may move 2 |v|max dt = {:.3g} m between two "
            "list checks, at least half the skin; raise --skin or lower --dt",
            skin, run.opt.method, 2 * dt * std::sqrt(v2)));
    loop.pass(0.0);
    run.start();
    detail::Progress progress(run.opt.progress, run.opt.method);
    for (long n = 1; n <= run.nsteps; ++n) {
        const double t = static_cast<double>(n) * dt;
        v2 = loop.update();
        const double reach = 0.5 * skin - 2 * dt * std::sqrt(v2);
        if (!(reach > 0 && run.moved_sq() <= reach * reach)) run.rebuild(t);
        loop.pass(t);
        run.end_of_step(n, t);
        if ((n & 1023) == 0) progress.tick(n, run.nsteps);
    }
    run.out.result.cost.rhs_evals = run.nsteps + 1;
    run.out.threads = 1;
    ManyResult r = run.finish();
    for (const Lookup* l : lookups)
        if constexpr (std::is_same_v<Lookup, MotionLookup>)
            r.table_outside += l->outside(), r.table_curve += l->outside() + l->from_curve();
    return r;
}

} // namespace granular_table_detail

template <class W, bool ForceEnd, bool Periodic>
ManyResult many_table(ManyRun<W, ForceEnd, Periodic>& run, TableMethod m) {
    const ManyOptions& opt = run.opt;
    if (!opt.tables)
        throw InputError(fmt::format("--method {}: no tables were given to the engine (`demlab "
                                     "run` builds or reads them)",
                                     opt.method));
    if (opt.checkpoint_steps > 0 || opt.resume)
        throw InputError(fmt::format("--method {}: a table-method run does not checkpoint, so "
                                     "far (run it without --checkpoint-every)",
                                     opt.method));
    const ManyTablePlan plan = many_table_plan(run.scene, opt.method);
    const table::TableSet& ts = *opt.tables;
    run.out.table_warnings = check_many_tables(plan, ts, m.curve, run.dt);
    if (m.curve) {
        std::vector<std::unique_ptr<CurveLookup>> own;
        std::vector<const CurveLookup*> ptrs;
        std::vector<std::unique_ptr<FamilyLookup>> fams;
        std::vector<std::unique_ptr<SpeedCurveLookup>> speed;
        std::vector<const SpeedCurveLookup*> sptrs;
        for (std::size_t g = 0; g < plan.groups.size(); ++g) {
            const ManyTableGroup& G = plan.groups[g];
            const double km = table::normalise_family(G.law, G.m_ref).k_over_m;
            own.push_back(std::make_unique<CurveLookup>(ts.curves[g], km));
            ptrs.push_back(own.back().get());
            if constexpr (granular_table_detail::speed_law<W>) {
                const auto* f = g < ts.families.size() ? ts.families[g].get() : nullptr;
                fams.push_back(f ? std::make_unique<FamilyLookup>(ts.families[g], km, true)
                                 : nullptr);
                speed.push_back(std::make_unique<SpeedCurveLookup>(
                    SpeedCurveLookup{own.back().get(), fams.back().get()}));
                sptrs.push_back(speed.back().get());
            }
        }
        if constexpr (granular_table_detail::speed_law<W>)
            return m.strang
                       ? granular_table_detail::table_loop<W, ForceEnd, Periodic, true>(run, plan,
                                                                                        sptrs)
                       : granular_table_detail::table_loop<W, ForceEnd, Periodic, false>(run, plan,
                                                                                         sptrs);
        else
            return m.strang
                       ? granular_table_detail::table_loop<W, ForceEnd, Periodic, true>(run, plan,
                                                                                        ptrs)
                       : granular_table_detail::table_loop<W, ForceEnd, Periodic, false>(run, plan,
                                                                                         ptrs);
    }
    std::vector<std::unique_ptr<MotionLookup>> own;
    std::vector<const MotionLookup*> ptrs;
    for (std::size_t g = 0; g < plan.groups.size(); ++g) {
        own.push_back(std::make_unique<MotionLookup>(ts.motion[g], run.dt,
                                                     granular_table_detail::speed_law<W>));
        ptrs.push_back(own.back().get());
    }
    return m.strang
               ? granular_table_detail::table_loop<W, ForceEnd, Periodic, true>(run, plan, ptrs)
               : granular_table_detail::table_loop<W, ForceEnd, Periodic, false>(run, plan, ptrs);
}

} // namespace demlab::dem
