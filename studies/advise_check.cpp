// The scene-level check of `demlab advise` (studies/advise.hpp): the advised
// method and step, and each usual rule's step, run on the scene itself and
// scored against the scene's reference with the same per-episode measure
// as the single contacts. A many-body scene's reference (reference/many.hpp)
// is solved within a budget of events, and its runs are scored by
// score_many (common/score_many.hpp, as `demlab run --reference`): the
// measure over the matched episodes.
#include "common/errors.hpp"
#include "dem/engine.hpp"
#include "dem/granular.hpp"
#include "reference/many.hpp"
#include "reference/table_cache.hpp"
#include "studies/advise.hpp"
#include "studies/tables_for.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

namespace demlab::studies::advise {
namespace {

constexpr int refine_rungs = 12; // 2^3: each method's step down to an eighth

// The many-body reference's budget for the check: about half a minute here
// (docs/many-reference.md: some 3 ms an event). Beyond it the check is
// skipped and says so: `demlab reference` solves such a scene without it.
constexpr long many_event_budget = 10000;

SceneReference many_reference(const Scene& calibrated, const AdviseOptions& opt) {
    SceneReference ref;
    reference::ManyOptions mo;
    mo.base = opt.reference;
    mo.base.inaccuracy = opt.check_inaccuracy;
    mo.base.max_events = std::min(mo.base.max_events, many_event_budget);
    try {
        reference::ManyReport rep;
        ref.many.result = reference::solve_many(calibrated, mo, &rep);
        for (const reference::ManyEnergy& e : rep.energy)
            ref.many.energy.add(e.t, e.kinetic, e.dissipated, e.contacts);
        ref.warnings = rep.warnings;
        ref.available = true;
    } catch (const NumericalError& e) {
        ref.pending = fmt::format("the scene's reference failed: {}", e.what());
    } catch (const InputError& e) {
        ref.pending = fmt::format("the scene's reference is not affordable within {} events or "
                                  "refused it ({}); the advice stands on the single contacts",
                                  many_event_budget, e.what());
    }
    return ref;
}

// A many-body run at (method, dt) scored against the scene's reference;
// dt is rounded down to divide the sample interval, so that both have the
// same output times.
SceneCheck many_check(const Scene& calibrated, const SceneReference& ref, SceneCheck c,
                      const AdviseOptions& opt) {
    const double sample = calibrated.sample_dt;
    const double dt = sample / std::ceil(sample / c.dt - 1e-9);
    c.reference_evals = static_cast<double>(ref.many.result.cost.rhs_evals);
    ManyRecord run;
    const PointOutcome o = run_guarded([&](PointOutcome&) {
        dem::ManyOptions mo;
        mo.method = c.method;
        mo.dt = dt;
        mo.keep_trajectory = true;
        mo.keep_episodes = true;
        if (is_table_method(c.method)) mo.tables = many_tables_for(calibrated, c.method, dt, {});
        const auto sink = [&](const dem::ManySample& s) {
            run.energy.add(s.t, s.energy.kinetic, s.energy.dissipated, s.energy.contacts);
        };
        run.result = dem::run_many(calibrated, mo, sink).result;
    });
    if (!o.ok()) {
        c.status = "failed";
        c.message = fmt::format("{}: {}", status_name(o), o.message);
        return c;
    }
    const ManyErrors e = score_many(calibrated, run, ref.many);
    c.error = measure_of(e.summary, opt.measure);
    c.position_error = e.overlap_scale > 0 ? e.summary.max_position / e.overlap_scale : nan;
    c.episodes = e.summary.episodes_run;
    c.episodes_reference = e.summary.episodes_reference;
    c.run_evals = static_cast<double>(run.result.cost.force_evals);
    const std::string unmatched =
        e.summary.episodes_matched < e.summary.episodes_reference
            ? fmt::format(" ({} of the reference's {} episodes matched: the trajectories part)",
                          e.summary.episodes_matched, e.summary.episodes_reference)
            : "";
    if (!(c.error <= opt.target)) {
        c.status = "misses";
        c.message = fmt::format("misses the target on the matched episodes: {} error {:.3g} > "
                                "{:g}{}",
                                to_string(opt.measure), c.error, opt.target, unmatched);
    } else {
        c.status = "ok";
        c.message = unmatched.empty() ? "" : unmatched.substr(1);
    }
    return c;
}

} // namespace

SceneReference scene_reference(const Scene& calibrated, const AdviseOptions& opt) {
    if (calibrated.detected) return many_reference(calibrated, opt);
    SceneReference ref;
    try {
        reference::Options ro = opt.reference;
        ro.inaccuracy = opt.check_inaccuracy;
        reference::Report rep;
        ref.result = reference::solve(calibrated, ro, &rep);
        ref.warnings = rep.diagnostics.warnings;
        ref.available = true;
    } catch (const NumericalError& e) {
        ref.pending = fmt::format("the scene's reference failed: {}", e.what());
    } catch (const InputError& e) {
        ref.pending = fmt::format("the scene's reference refused it: {}", e.what());
    }
    return ref;
}

SceneCheck check_on_scene(const Scene& calibrated, const SceneReference& ref,
                          const std::string& method, double dt, const AdviseOptions& opt,
                          Result* run) {
    SceneCheck c;
    c.method = method;
    c.dt = dt;
    if (!ref.available) {
        c.status = "skipped";
        c.message = ref.pending;
        return c;
    }
    if (calibrated.detected) return many_check(calibrated, ref, c, opt);
    c.reference_evals = static_cast<double>(ref.result.cost.rhs_evals) *
                        static_cast<double>(std::max<std::size_t>(calibrated.contacts.size(), 1));
    Result r;
    const PointOutcome o = run_guarded([&](PointOutcome&) {
        dem::Options eo;
        eo.method = method;
        eo.dt = dt;
        eo.blow_up = dem::BlowUpCheck::mark;
        reference::TablePlan plan;
        plan.use_cache = false;
        plan.verbose = false;
        plan.accuracy = 1e-4;
        eo.tables = tables_for(calibrated, method, dt, plan);
        r = dem::run(calibrated, eo);
    });
    if (!o.ok()) {
        c.status = "failed";
        c.message = fmt::format("{}: {}", status_name(o), o.message);
        return c;
    }
    const Errors e = score(r, ref.result);
    double overlap = 0;
    for (const Episode& ep : ref.result.episodes)
        if (std::isfinite(ep.max_overlap)) overlap = std::max(overlap, ep.max_overlap);
    c.error = measure_of(e, opt.measure);
    c.position_error = overlap > 0 ? e.max_position / overlap : nan;
    c.episodes = e.episodes_run;
    c.episodes_reference = e.episodes_reference;
    c.run_evals = static_cast<double>(r.cost.force_evals + r.cost.jacobian_evals);
    if (e.episodes_matched != e.episodes_reference || e.episodes_run != e.episodes_reference) {
        c.status = "failed";
        c.message = fmt::format("{} episodes, reference {}", e.episodes_run, e.episodes_reference);
    } else if (!r.unstable.empty()) {
        c.status = "failed";
        c.message = r.unstable;
    } else if (!(c.error <= opt.target)) {
        c.status = "misses";
        c.message = fmt::format("misses the target: {} error {:.3g} > {:g}", to_string(opt.measure),
                                c.error, opt.target);
    } else {
        c.status = "ok";
    }
    if (run) *run = std::move(r);
    return c;
}

Refined refine_on_scene(const Scene& calibrated, const SceneReference& ref,
                        const std::vector<MethodAdvice>& methods, const AdviseOptions& opt,
                        Result* run) {
    struct Candidate {
        const MethodAdvice* m;
        double dt, cost_rate;
    };
    std::vector<Candidate> cands;
    for (const MethodAdvice& m : methods)
        if (std::isfinite(m.dt))
            for (int j = 0; j <= refine_rungs; ++j) {
                const double dt = m.dt / std::exp2(j / 4.0);
                cands.push_back({&m, dt, m.evals_per_step / dt});
            }
    std::stable_sort(cands.begin(), cands.end(), [](const Candidate& a, const Candidate& b) {
        return a.cost_rate < b.cost_rate;
    });
    Refined out;
    out.tried = true;
    for (const Candidate& c : cands) {
        Result r;
        out.check = check_on_scene(calibrated, ref, c.m->method, c.dt, opt, &r);
        ++out.checks;
        if (out.check.status == "ok") {
            out.method = c.m->method;
            out.dt = c.dt;
            out.cost_rate = c.cost_rate;
            if (run) *run = std::move(r);
            return out;
        }
    }
    out.check.message = fmt::format("no method meets it on the scene within {} finer rungs of "
                                    "its ladder ({} scene runs); the last: {}",
                                    refine_rungs, out.checks, out.check.message);
    return out;
}

} // namespace demlab::studies::advise
