// The many-body run of one law type (granular.cpp's run_many dispatches to
// run_law<W>): the splitting schemes' time loop, the generic families and the
// table methods' kernel (granular_table_loop.hpp), for the scene's end rule
// and periodicity. Included only by
// the per-law translation units that dem/CMakeLists.txt generates (one
// explicit instantiation each), so that the six laws' force loops compile in
// parallel rather than in one file.
#pragma once

#include "common/errors.hpp"
#include "dem/driver.hpp"
#include "dem/granular.hpp"
#include "dem/granular_generic.hpp"
#include "dem/granular_kernels.hpp"
#include "dem/granular_run.hpp"
#include "dem/granular_table_loop.hpp"
#include "dem/omp.hpp"
#include "dem/schemes.hpp"

#include <fmt/core.h>

#include <cmath>

namespace demlab::dem::granular_detail {

// The splitting schemes' loop: kick, drift, the force at the new positions
// with the predicted velocity (its evaluation also tracks the pairs), kick.
template <class W, bool ForceEnd, bool Periodic, bool Fric>
ManyResult run_splitting(ManyRun<W, ForceEnd, Periodic, Fric>& run, const KickDriftKick& kdk) {
    Bodies& B = run.B;
    EvalContext& e = run.e;
    const double dt = run.dt, skin = run.skin;
    const long nsteps = run.nsteps;
    long n0 = 0;
    if (run.opt.resume) {
        ByteReader r(*run.opt.resume, run.opt.resume_source);
        n0 = run.load(r); // the accelerations too: the next opening kick's
        if (!r.done()) r.mismatch("engine state");
    } else {
        run.sys.accel(B, run.C, e);
        run.start();
    }

    detail::Progress progress(run.opt.progress, run.opt.method);
    const double h1 = kdk.first * dt, h2 = kdk.last * dt;
    if (kdk.last != 0) {
        e.vx = B.px.data(), e.vy = B.py.data(), e.vz = B.pz.data();
        if constexpr (Fric) e.wx = B.pwx.data(), e.wy = B.pwy.data(), e.wz = B.pwz.data();
    }
    // A step's closing kick (v += h2 a) waits for the next step's opening
    // one (v += h1 a, the same a), one pass over the bodies instead of two,
    // unless something reads the state after the step.
    double pending = 0;
    for (long n = n0 + 1; n <= nsteps; ++n) {
        const double t = static_cast<double>(n) * dt;
        e.t = t;
        const bool close = run.state_read_after(n);
        run.sys.splitting_step(B, run.C, e, run.origin(0), run.origin(1), run.origin(2),
                               0.25 * skin * skin, pending, h1, h2, close, [&] { run.rebuild(t); });
        pending = close ? 0.0 : h2;
        run.end_of_step(n, t);
        run.checkpoint(n, [](ByteWriter&) {});
        if ((n & 1023) == 0) progress.tick(n, nsteps);
    }
    run.out.result.cost.rhs_evals = nsteps + 1;
    return run.finish();
}

// The generic families (Runge-Kutta, Adams, backward differences, Gear) of
// one law type, compiled once per law: with the periodic images always
// applied (on a non-periodic axis the image is 0 and a pair's separation
// loses exactly 0) and with the force-end clamp always on, its floor 0 for
// the force-end rule and -inf for the overlap end (max(F, -inf) is F). The
// bits are those of loops compiled for the scene's own end rule and
// periodicity; the cost is one subtraction and one maximum a pair, small
// beside a generic scheme's stages.
template <class W>
ManyResult run_generic_typed(const Scene& scene, const ManyOptions& opt, const SampleSink& sink,
                             const RuleTables& rt, const Coefficients& coef, long nsteps,
                             bool force_end) {
    const double floor = force_end ? 0.0 : -INFINITY;
    if (scene.frictional()) {
        ManyRun<W, true, true, true> run(scene, opt, sink, rt, nsteps);
        run.e.force_floor = floor;
        return std::visit(
            [&](const auto& c) -> ManyResult {
                using C = std::decay_t<decltype(c)>;
                if constexpr (std::is_same_v<C, const ButcherTableau*>)
                    return many_rk(run, *c);
                else if constexpr (std::is_same_v<C, Adams>)
                    return many_adams(run, c);
                else if constexpr (std::is_same_v<C, const GearCoefficients*>)
                    return many_gear(run, *c);
                else
                    throw InputError(friction_refusal(scene, opt.method)); // refused before
            },
            coef);
    }
    ManyRun<W, true, true> run(scene, opt, sink, rt, nsteps);
    run.e.force_floor = floor;
    return std::visit(
        [&](const auto& c) -> ManyResult {
            using C = std::decay_t<decltype(c)>;
            if constexpr (std::is_same_v<C, const ButcherTableau*>)
                return many_rk(run, *c);
            else if constexpr (std::is_same_v<C, Adams>)
                return many_adams(run, c);
            else if constexpr (std::is_same_v<C, Bdf>)
                return many_bdf(run, c);
            else if constexpr (std::is_same_v<C, const GearCoefficients*>)
                return many_gear(run, *c);
            else
                throw InputError(many_body_refusal(opt.method)); // refused before
        },
        coef);
}

// The run of one law type, end rule and periodicity with the method's
// family: the splitting schemes and the table methods here, the generic
// families through run_generic_typed; a frictional scene runs the families
// friction_refusal lets through.
template <class W, bool ForceEnd, bool Periodic>
ManyResult run_typed(const Scene& scene, const ManyOptions& opt, const SampleSink& sink,
                     const RuleTables& rt, const Coefficients& coef, long nsteps) {
    const auto* kdk = std::get_if<const KickDriftKick*>(&coef);
    const auto* table = std::get_if<TableMethod>(&coef);
    if (!kdk && !table) return run_generic_typed<W>(scene, opt, sink, rt, coef, nsteps, ForceEnd);
    if (scene.frictional()) {
        if (!kdk) throw InputError(friction_refusal(scene, opt.method)); // refused before
        ManyRun<W, ForceEnd, Periodic, true> run(scene, opt, sink, rt, nsteps);
        return run_splitting(run, **kdk);
    }
    ManyRun<W, ForceEnd, Periodic> run(scene, opt, sink, rt, nsteps);
    if (kdk) return run_splitting(run, **kdk);
    return many_table(run, *table);
}

// The run of law type W: the end rule and periodicity chosen at run time.
template <class W>
ManyResult run_law(const Scene& scene, const ManyOptions& opt, const SampleSink& sink,
                   const RuleTables& rt, const Coefficients& coef, long nsteps, bool force_end,
                   bool periodic) {
    if (force_end)
        return periodic ? run_typed<W, true, true>(scene, opt, sink, rt, coef, nsteps)
                        : run_typed<W, true, false>(scene, opt, sink, rt, coef, nsteps);
    return periodic ? run_typed<W, false, true>(scene, opt, sink, rt, coef, nsteps)
                    : run_typed<W, false, false>(scene, opt, sink, rt, coef, nsteps);
}

} // namespace demlab::dem::granular_detail

// The explicit instantiation of one law's run (the generated per-law files).
#define DEMLAB_INSTANTIATE_RUN_LAW(W)                                                              \
    template demlab::dem::ManyResult demlab::dem::granular_detail::run_law<demlab::W>(             \
        const demlab::Scene&, const demlab::dem::ManyOptions&, const demlab::dem::SampleSink&,     \
        const demlab::dem::RuleTables&, const demlab::dem::Coefficients&, long, bool, bool);
