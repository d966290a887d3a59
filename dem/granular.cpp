// The many-body run (granular.hpp): the checks of the options, the choice of
// law type, end rule, periodicity and scheme family, and the splitting
// schemes' time loop (kick-drift-kick over the structure-of-arrays bodies,
// the contact set rebuilt when some body has moved half the skin).
#include "dem/granular.hpp"

#include "common/errors.hpp"
#include "common/sample_budget.hpp"
#include "dem/driver.hpp"
#include "dem/granular_generic.hpp"
#include "dem/granular_kernels.hpp"
#include "dem/granular_table.hpp"
#include "dem/omp.hpp"
#include "dem/schemes.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

namespace demlab::dem {
namespace granular_detail {

double lowest_gravity_energy(const Scene& scene, const Bodies& B) {
    if (!scene.box || scene.gravity.isZero()) return scene.gravity.isZero() ? 0.0 : NAN;
    double per_mass = 0;
    for (int a = 0; a < 3; ++a) {
        const double g = scene.gravity[a];
        if (g == 0) continue;
        if (scene.box->periodic[static_cast<std::size_t>(a)]) return NAN;
        per_mass -= g * (g > 0 ? scene.box->max[a] : scene.box->min[a]);
    }
    double m = 0;
    for (int k = 0; k < B.nfree; ++k)
        m += B.m[static_cast<std::size_t>(k)];
    return m * per_mass;
}

NeighbourSettings search_settings(const Scene& scene, const ManyOptions& opt) {
    NeighbourSettings ns;
    ns.dimension = scene.dimension;
    ns.skin = skin_of(scene, opt);
    ns.box = scene.box;
    if (opt.max_memory > 0) ns.memory_budget = static_cast<std::size_t>(opt.max_memory);
    return ns;
}

} // namespace granular_detail

namespace {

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
    for (long n = n0 + 1; n <= nsteps; ++n) {
        const double t = static_cast<double>(n) * dt;
        e.t = t;
        run.sys.splitting_step(B, run.C, e, run.origin(0), run.origin(1), run.origin(2),
                               0.25 * skin * skin, h1, h2, [&] { run.rebuild(t); });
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

// A scene whose stiffnesses vary per pair (a model rule over several radii,
// ContactRule::per_pair_radius) on a splitting scheme: the law PerPairTsuji,
// compiled once per friction like the generic families (the force-end clamp
// always on, its floor this run's, and the periodic images always applied;
// the same bits as loops compiled for the scene's own end rule and
// periodicity): two instantiations of the splitting loop in all.
ManyResult run_per_pair(const Scene& scene, const ManyOptions& opt, const SampleSink& sink,
                        const RuleTables& rt, const KickDriftKick& kdk, long nsteps,
                        bool force_end) {
    const double floor = force_end ? 0.0 : -INFINITY;
    if (scene.frictional()) {
        ManyRun<PerPairTsuji, true, true, true> run(scene, opt, sink, rt, nsteps);
        run.e.force_floor = floor;
        return run_splitting(run, kdk);
    }
    ManyRun<PerPairTsuji, true, true> run(scene, opt, sink, rt, nsteps);
    run.e.force_floor = floor;
    return run_splitting(run, kdk);
}

} // namespace

std::string bodies_in_contact(const BodyNames& names, const Bodies& B, const ContactLayer& C,
                              std::size_t most) {
    std::vector<std::int32_t> ids;
    for (std::size_t k = 0; k < C.pairs.size(); ++k)
        if (C.pairs.open(k))
            ids.push_back(B.id[static_cast<std::size_t>(C.pairs.keys[k].i)]),
                ids.push_back(B.id[static_cast<std::size_t>(C.pairs.keys[k].j)]);
    for (std::size_t k = 0; k < C.walls.size(); ++k)
        if (C.walls.open(k)) ids.push_back(B.id[static_cast<std::size_t>(C.walls.keys[k].body)]);
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    if (ids.empty()) return "none";
    std::string s;
    for (std::size_t k = 0; k < std::min(most, ids.size()); ++k)
        s += (k ? ", " : "") + names[static_cast<std::size_t>(ids[k])];
    if (ids.size() > most) s += fmt::format(" and {} more", ids.size() - most);
    return s;
}

std::string friction_refusal(const Scene& scene, const std::string& method) {
    if (!scene.frictional()) return {};
    const SchemeEntry* entry = find_entry(method);
    if (entry && std::holds_alternative<TableMethod>(entry->coefficients))
        return fmt::format("--method {}: a frictional many-body scene ({}) is not served by the "
                           "table methods: a table holds the normal contact alone (run it with "
                           "verlet or se)",
                           method, scene.source);
    if (!entry || std::holds_alternative<const KickDriftKick*>(entry->coefficients)) return {};
    if (std::holds_alternative<Bdf>(entry->coefficients))
        return fmt::format("--method {}: a frictional many-body scene ({}) is not served by the "
                           "backward differences: their Newton solve needs the Jacobian of the "
                           "tangential forces, springs and torques, which the engine does not "
                           "build (run it with verlet, se, rk4, abm4 or gear; docs/friction.md)",
                           method, scene.source);
    for (const ContactRule& r : scene.rules)
        if (r.friction.rolling_mu > 0)
            return fmt::format(
                "--method {}: rolling resistance ({}: rolling_mu = {:g}) runs with the "
                "splitting schemes (verlet, se) alone: its torque is capped at what stops the "
                "rotation within one step, a rule of the fixed step that is not a rate a "
                "generic scheme can integrate (docs/friction.md)",
                method, r.where, r.friction.rolling_mu);
    return {};
}

std::string many_body_refusal(const std::string& method) {
    const SchemeEntry* entry = find_entry(method);
    if (!entry) return fmt::format("--method {}: not a scheme of the registry", method);
    return {};
}

ManyResult run_many(const Scene& scene, const ManyOptions& opt, const SampleSink& sink) {
    if (!scene.detected)
        throw InputError(
            fmt::format("{}: not a many-body scene (it has no [[fill]])", scene.source));
    if (const std::string why = many_body_refusal(opt.method); !why.empty()) throw InputError(why);
    if (const std::string why = friction_refusal(scene, opt.method); !why.empty())
        throw InputError(why);
    const auto* kdk = std::get_if<const KickDriftKick*>(&find_entry(opt.method)->coefficients);
    if (!kdk) // the generic families and the table methods take one law per rule
        if (const std::string why = per_pair_refusal(scene, "--method " + opt.method); !why.empty())
            throw InputError(why);
    if (!(std::isfinite(opt.dt) && opt.dt > 0))
        throw InputError(fmt::format("--dt: expected a time step > 0 s, got {}", opt.dt));
    if (opt.dt > scene.end_time)
        throw InputError(fmt::format("--dt: {} s exceeds the scene's end_time {} s ({})", opt.dt,
                                     scene.end_time, scene.source));
    if (opt.threads < 1 || opt.threads > 1024)
        throw InputError(fmt::format("--threads: expected 1 to 1024, got {}", opt.threads));
    if (!(opt.skin >= 0) || !std::isfinite(opt.skin))
        throw InputError(fmt::format("--skin: expected a length >= 0 m, got {}", opt.skin));
    const std::int64_t steps = count_of(scene.end_time, opt.dt, "--dt (steps to end_time)");
    if (steps > opt.max_steps)
        throw InputError(fmt::format("--dt {:g} s: {} steps to end_time {:g} s exceed the step "
                                     "budget of {} (--max-steps)",
                                     opt.dt, steps, scene.end_time, opt.max_steps));
    const double sdt = opt.sample_dt > 0 ? opt.sample_dt : scene.sample_dt;
    if (opt.keep_trajectory)
        check_sample_memory(scene.end_time, sdt, scene.bodies.size(), scene.dimension,
                            opt.max_memory,
                            opt.sample_dt > 0 ? fmt::format("--sample {:g} s", sdt)
                                              : fmt::format("{}: sample_interval", scene.source));
    const RuleTables rt = rule_tables(scene);
    const Coefficients& coef = find_entry(opt.method)->coefficients;
    const Law law = scene.rules.empty() ? Law{Linear{}} : scene.rules.front().law;
    const bool force_end = std::visit([](const auto& l) { return l.end == EndRule::force; }, law);
    const bool periodic = scene.box && scene.box->any_periodic();
    const long n = static_cast<long>(steps);
    if (rt.per_pair) return run_per_pair(scene, opt, sink, rt, **kdk, n, force_end);
    return std::visit(
        [&](const auto& l) {
            using W = std::decay_t<decltype(l)>;
            if (force_end)
                return periodic ? run_typed<W, true, true>(scene, opt, sink, rt, coef, n)
                                : run_typed<W, true, false>(scene, opt, sink, rt, coef, n);
            return periodic ? run_typed<W, false, true>(scene, opt, sink, rt, coef, n)
                            : run_typed<W, false, false>(scene, opt, sink, rt, coef, n);
        },
        law);
}

ManyResult run_many(Scene&& scene, const ManyOptions& opt, const SampleSink& sink) {
    ManyOptions own = opt;
    own.release_bodies = &scene.bodies;
    return run_many(static_cast<const Scene&>(scene), own, sink);
}

} // namespace demlab::dem
