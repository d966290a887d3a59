// The scene-level check of `demlab advise` (studies/advise.hpp): the advised
// method and step, and each usual rule's step, run on the scene itself and
// scored against the scene's reference with the same per-episode measure
// as the single contacts. Declared-pair scenes only, so far: a many-body
// scene's reference exists (reference/many.hpp) but its score (issue 18
// item 2, `demlab run --reference` on many-body scenes) is not on main yet.
// To plug it in: solve_many in scene_reference and the many-body score in
// check_on_scene, in place of the two "pending" branches below.
#include "common/errors.hpp"
#include "dem/engine.hpp"
#include "reference/table_cache.hpp"
#include "studies/advise.hpp"
#include "studies/tables_for.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

namespace demlab::studies::advise {
namespace {

constexpr int refine_rungs = 12; // 2^3: each method's step down to an eighth

const char* many_body_pending =
    "many-body scene: the scene-level score waits for `demlab run --reference` on many-body "
    "scenes (issue 18 item 2); the advice is validated by the single-contact scores only";

} // namespace

SceneReference scene_reference(const Scene& calibrated, const AdviseOptions& opt) {
    SceneReference ref;
    if (calibrated.detected) {
        ref.pending = many_body_pending;
        return ref;
    }
    try {
        ref.result = reference::solve(calibrated, opt.reference);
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
        c.status = calibrated.detected ? "pending" : "skipped";
        c.message = ref.pending;
        return c;
    }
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
