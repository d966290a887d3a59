// One quantile of the population as a single head-on contact built in code
// (studies/advise.hpp): body A of the pair's mass and radius meets B (a
// body, fixed or free, or a wall) at the quantile's impact speed, under the
// gravity that presses A into B along the normal (none between two free
// bodies: they fall alike). The run ends shortly after the reference's
// separation, before a rebound under gravity could bring A back, so the
// contact is the one episode scored.
#include "common/closed_forms.hpp"
#include "common/errors.hpp"
#include "common/scene_builder.hpp"
#include "dem/engine.hpp"
#include "reference/table_cache.hpp"
#include "studies/advise.hpp"
#include "studies/stability.hpp"
#include "studies/tables_for.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace demlab::studies::advise {

const char* to_string(Measure m) {
    switch (m) {
    case Measure::contact:
        return "contact";
    case Measure::restitution:
        return "restitution";
    case Measure::overlap:
        return "overlap";
    }
    return "?";
}

Measure parse_measure(const std::string& text, const std::string& flag) {
    if (text == "contact") return Measure::contact;
    if (text == "restitution") return Measure::restitution;
    if (text == "overlap") return Measure::overlap;
    throw InputError(fmt::format("{}: '{}' is not a measure (expected contact, restitution or "
                                 "overlap)",
                                 flag, text));
}

double measure_of(const Errors& e, Measure m) {
    switch (m) {
    case Measure::contact:
        // NaN stays NaN (std::max would drop it)
        if (std::isnan(e.restitution_rel) || std::isnan(e.max_overlap_rel)) return nan;
        return std::max(e.restitution_rel, e.max_overlap_rel);
    case Measure::restitution:
        return e.restitution_rel;
    case Measure::overlap:
        return e.max_overlap_rel;
    }
    return nan;
}

namespace {

// `shift` lengthens the free flight (the onset phase); end 0: a first,
// long run to find the separation.
Scene contact_scene(const ContactType& t, const MassPair& p, double speed, int dimension,
                    double end, double shift = 0) {
    const double tc = closed_form::estimated_collision_time(t.law, p.m_eff, speed);
    const double gn = t.gravity_normal;
    // Free flight before the impact: no whole number of any step, and short
    // enough under gravity that A still approaches at half the speed or more.
    double tf = 0.3183 * tc;
    if (gn > 0) tf = std::min(tf, 0.5 * speed / gn);
    tf += shift;
    if (end > 0) end += shift;
    const double v0 = speed - gn * tf;
    const double gap = v0 * tf + 0.5 * gn * tf * tf;
    SceneBuilder s("advise-contact", dimension);
    s.source(fmt::format("advise single contact '{}' ({}, {:.4g} m/s)", t.name, p.label, speed))
        .end_time(end > 0 ? end : tf + 4 * tc)
        .sample_dt(end > 0 ? end : tf + 4 * tc);
    if (gn != 0) s.gravity(Vec3(0, -gn, 0));
    const Vec3 v(0, -v0, 0);
    if (t.wall) {
        s.body("A", p.m_a, p.r_a, Vec3(0, p.r_a + gap, 0), v).wall("B", Vec3::Zero());
    } else {
        s.body("A", p.m_a, p.r_a, Vec3(0, p.r_a + p.r_b + gap, 0), v)
            .body("B", p.m_b, p.r_b, Vec3::Zero());
    }
    s.contact("A", "B", t.law);
    return s.build();
}

// The tables a run of `method` reads (nullptr for a classic scheme); curves
// from the contact's memo, motion tables (which depend on the step) built.
std::shared_ptr<const table::TableSet> tables(const SingleContact& sc, const Scene& scene,
                                              const std::string& method, double dt) {
    if (!is_table_method(method)) return nullptr;
    reference::TablePlan plan;
    plan.use_cache = false;
    plan.verbose = false;
    plan.accuracy = 1e-4; // motion tables: seconds per build (1e-5 by default)
    if (method.find("curve") == std::string::npos) return tables_for(scene, method, dt, plan);
    const std::lock_guard<std::mutex> hold(sc.curves->lock);
    auto& set = sc.curves->sets[method];
    if (!set) set = tables_for(scene, method, dt, plan);
    return set;
}

} // namespace

SingleContact single_contact(const ContactType& t, const MassPair& p, double speed, int dimension,
                             const reference::Options& opt) {
    SingleContact sc;
    sc.type = t;
    sc.pair = p;
    sc.speed = speed;
    sc.dimension = dimension;
    try {
        // First to past the separation, then again to just after it.
        sc.scene = contact_scene(t, p, speed, dimension, 0);
        const Result first = reference::solve(sc.scene, opt);
        if (first.episodes.empty() || std::isnan(first.episodes.front().separation)) {
            sc.failure = fmt::format("the contact does not end within {:.4g} s (a resting "
                                     "contact): no impact to score",
                                     sc.scene.end_time);
            return sc;
        }
        const Episode& e = first.episodes.front();
        double margin = 0.25 * e.duration();
        if (t.gravity_normal > 0) margin = std::min(margin, e.rebound_speed / t.gravity_normal);
        sc.end = e.separation + margin;
        sc.scene = contact_scene(t, p, speed, dimension, sc.end);
        sc.reference = reference::solve(sc.scene, opt);
        if (sc.reference.episodes.size() != 1 ||
            std::isnan(sc.reference.episodes.front().separation))
            sc.failure = fmt::format("the reference has {} episodes, not one closed episode",
                                     sc.reference.episodes.size());
    } catch (const NumericalError& e) {
        sc.failure = fmt::format("the reference failed: {}", e.what());
    }
    return sc;
}

Point run_single(const SingleContact& sc, const std::string& method, double dt, Measure m) {
    Point p;
    p.method = method;
    p.dt = dt;
    p.error = 0;
    for (int phase = 0; phase < onset_phases && p.outcome.ok(); ++phase) {
        const double shift = phase * dt / onset_phases;
        const Scene scene =
            phase == 0 ? sc.scene
                       : contact_scene(sc.type, sc.pair, sc.speed, sc.dimension, sc.end, shift);
        Result r;
        p.outcome = run_guarded([&](PointOutcome& o) {
            dem::Options eo;
            eo.method = method;
            eo.dt = dt;
            eo.blow_up = dem::BlowUpCheck::mark; // a point of the map, marked below
            eo.tables = tables(sc, scene, method, dt);
            r = dem::run(scene, eo);
            if (!stability::outputs_finite(r))
                o.fail(PointStatus::non_finite, "an output is NaN or infinite");
        });
        if (!p.outcome.ok()) break;
        if (r.cost.steps > 0)
            p.evals_per_step =
                std::max(std::isnan(p.evals_per_step) ? 0.0 : p.evals_per_step,
                         static_cast<double>(r.cost.force_evals + r.cost.jacobian_evals) /
                             static_cast<double>(r.cost.steps));
        // episodes are matched in order, so the shifted run scores against
        // the one reference episode (the same contact, later)
        const Errors e = score(r, sc.reference);
        const double err = measure_of(e, m);
        if (e.episodes_run != 1 || e.episodes_matched != 1)
            p.outcome.fail(PointStatus::episode_mismatch,
                           fmt::format("{} closed episodes, reference 1", e.episodes_run));
        else if (!std::isfinite(err))
            p.outcome.fail(PointStatus::non_finite, "the error measure is not finite");
        else if (err > 1)
            p.outcome.fail(PointStatus::unstable,
                           fmt::format("relative error {:.3g} above 1", err));
        else if (!r.unstable.empty())
            p.outcome.fail(PointStatus::unstable, r.unstable);
        if (!(err <= p.error)) {
            p.error = err;
            p.restitution_rel = e.restitution_rel;
            p.overlap_rel = e.max_overlap_rel;
        }
    }
    if (!p.outcome.ok() && !std::isfinite(p.error)) p.error = nan;
    return p;
}

} // namespace demlab::studies::advise
