// The trade-off sweep (studies/tradeoff.hpp): a ladder of steps per method,
// run in parallel for accuracy and cost in evaluations, then timed one
// point at a time so that wall times are not distorted by the sweep.
#include "studies/tradeoff.hpp"

#include "common/closed_forms.hpp"
#include "common/errors.hpp"
#include "common/impact_estimate.hpp"
#include "common/output_folder.hpp"
#include "dem/engine.hpp"
#include "reference/table_cache.hpp"
#include "studies/stats.hpp"
#include "studies/sweep.hpp"
#include "studies/tables_for.hpp"
#include "studies/tradeoff_detail.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

namespace demlab::studies {

const char* to_string(Measure m) {
    switch (m) {
    case Measure::position:
        return "position";
    case Measure::restitution:
        return "restitution";
    case Measure::overlap:
        return "overlap";
    }
    return "?";
}

Measure parse_measure(const std::string& text, const std::string& flag) {
    if (text == "position") return Measure::position;
    if (text == "restitution") return Measure::restitution;
    if (text == "overlap") return Measure::overlap;
    throw InputError(fmt::format("{}: '{}' is not a measure (expected position, restitution or "
                                 "overlap)",
                                 flag, text));
}

Measure default_measure(const Scene& scene, const Result& reference) {
    if (reference.episodes.size() > 1) return Measure::position;
    for (const Contact& c : scene.contacts)
        if (is_damped(c.law) || c.target_restitution) return Measure::restitution;
    return Measure::overlap;
}

double collision_time_estimate(const Scene& scene) {
    double tc = std::numeric_limits<double>::infinity();
    for (const Contact& c : scene.contacts) {
        ImpactEstimate est = estimate_impact(scene, c);
        if (!(est.speed > 0)) continue;
        double t = closed_form::estimated_collision_time(c.law, c.m_eff, est.speed);
        if (std::isfinite(t) && t > 0) tc = std::min(tc, t);
    }
    return std::isfinite(tc) ? tc : scene.end_time / 100;
}

std::vector<ParetoPoint> pareto_points(const std::vector<TradeoffPoint>& points, bool wall) {
    std::vector<ParetoPoint> out;
    out.reserve(points.size());
    for (const TradeoffPoint& p : points)
        out.push_back({p.method, p.dt, p.error, wall ? p.wall_s : p.cost, p.failed()});
    return out;
}

namespace {

double length_scale(const Scene& scene, const Result& ref) {
    double L = 0;
    for (const Episode& e : ref.episodes)
        if (std::isfinite(e.max_overlap)) L = std::max(L, e.max_overlap);
    if (L > 0) return L;
    for (const Body& b : scene.bodies)
        L = std::max(L, b.radius);
    return L > 0 ? L : 1.0;
}

double measure_of(const Errors& e, Measure m, double L) {
    switch (m) {
    case Measure::position:
        return e.max_position / L;
    case Measure::restitution:
        return e.restitution_rel;
    case Measure::overlap:
        return e.max_overlap_rel;
    }
    return nan;
}

dem::Options engine_options(const std::string& method, double dt, const TradeoffOptions& opt) {
    dem::Options o;
    o.method = method;
    o.dt = dt;
    o.table_cache = (std::filesystem::path(opt.out_dir) / "tables").string();
    return o;
}

// The table methods read pre-integrated tables: built (or found in the
// output folder's cache) once per method and step, before the run is timed.
void attach_tables(dem::Options& o, const Scene& scene, double accuracy) {
    reference::TablePlan plan;
    plan.cache_dir = o.table_cache;
    plan.accuracy = accuracy;
    plan.verbose = false;
    o.tables = tables_for(scene, o.method, o.dt, plan);
}

// Runs one point and scores it; never throws for the engine's failures.
TradeoffPoint measure_point(const Scene& scene, const Result& ref, const std::string& method,
                            double dt, double tc, Measure m, double L, const TradeoffOptions& opt) {
    TradeoffPoint p;
    p.method = method;
    p.dt = dt;
    p.steps_per_collision = tc / dt;
    p.outcome = run_guarded([&](PointOutcome& o) {
        dem::Options eo = engine_options(method, dt, opt);
        eo.blow_up = dem::BlowUpCheck::mark; // a point of the map, marked below
        attach_tables(eo, scene, opt.table_accuracy);
        Result r = dem::run(scene, eo);
        p.steps = r.cost.steps;
        p.force_evals = r.cost.force_evals;
        p.jacobian_evals = r.cost.jacobian_evals;
        p.cost = static_cast<double>(p.force_evals + p.jacobian_evals);
        p.errors = score(r, ref);
        p.error = measure_of(p.errors, m, L);
        const bool per_episode = m != Measure::position;
        if (!std::isfinite(p.error))
            o.fail(PointStatus::non_finite, "the error measure is not finite");
        else if (p.error > opt.instability)
            o.fail(PointStatus::unstable,
                   fmt::format("relative error {:.3g} above {:g}", p.error, opt.instability));
        else if (!r.unstable.empty())
            o.fail(PointStatus::unstable, r.unstable);
        else if (per_episode && (p.errors.episodes_matched != p.errors.episodes_reference ||
                                 p.errors.episodes_run != p.errors.episodes_reference))
            o.fail(PointStatus::episode_mismatch,
                   fmt::format("{} episodes, reference {}", p.errors.episodes_run,
                               p.errors.episodes_reference));
    });
    if (p.failed()) p.error = std::isfinite(p.error) ? p.error : nan;
    return p;
}

std::vector<std::string> chosen_methods(const TradeoffOptions& opt) {
    if (!opt.methods.empty()) {
        for (const std::string& m : opt.methods)
            if (!dem::find_scheme(m))
                throw InputError(fmt::format("--methods: unknown method '{}' (expected one of {})",
                                             m, dem::scheme_names()));
        return opt.methods;
    }
    std::vector<std::string> all;
    for (const dem::SchemeInfo& s : dem::schemes())
        all.emplace_back(s.name);
    // The table methods too: the curve ones read one normalised curve per
    // contact type (built once, 0.04 s); the motion-table ones build a
    // table per step of the ladder (seconds each, cached in out_dir/tables).
    for (const dem::SchemeInfo& s : dem::table_schemes())
        all.emplace_back(s.name);
    return all;
}

void summarise(TradeoffResult& r, const std::vector<std::string>& methods) {
    for (const std::string& m : methods) {
        MethodSummary s;
        s.method = m;
        for (const TradeoffPoint& p : r.points) {
            if (p.method != m) continue;
            ++s.points;
            if (!p.failed()) {
                ++s.ok;
                if (!(p.dt <= s.coarsest_ok_dt)) s.coarsest_ok_dt = p.dt;
            } else if (p.outcome.status != PointStatus::unsupported &&
                       !(p.dt >= s.finest_failure_dt)) {
                s.finest_failure_dt = p.dt;
                s.finest_failure_status = status_name(p.outcome);
            }
        }
        r.methods.push_back(s);
    }
}

} // namespace

TradeoffResult run_tradeoff(const Scene& input, const TradeoffOptions& opt) {
    namespace fs = std::filesystem;
    if (opt.out_dir.empty()) throw InputError("-o: an output folder is required");
    if (opt.repeats < 1) throw InputError("--repeats: expected an integer >= 1");
    for (double t : opt.targets)
        if (!(t > 0)) throw InputError(fmt::format("--target-error: {} is not > 0", t));
    const std::vector<std::string> methods = chosen_methods(opt);
    create_folder(opt.out_dir, "-o"); // early: the reference cache lives there
    auto say = [&](const std::string& s) {
        if (opt.verbose) fmt::print(stderr, "tradeoff: {}\n", s);
    };

    TradeoffResult r;
    r.scene = input.name;
    r.scene_file = input.source;
    say("reference solution (target restitutions calibrated first)");
    tradeoff_detail::CalibratedReference cr =
        tradeoff_detail::cached_reference(input, opt.reference, opt.out_dir);
    const Scene& scene = cr.scene;
    const Result& ref = cr.result;
    r.reference_cached = cr.cached;
    r.reference_wall_s = ref.cost.wall_s; // the solve's own time, cached or not
    r.reference_cost = static_cast<double>(ref.cost.rhs_evals) *
                       static_cast<double>(std::max<std::size_t>(scene.contacts.size(), 1));
    r.reference_episodes = static_cast<int>(ref.episodes.size());
    r.measure = opt.measure ? *opt.measure : default_measure(scene, ref);
    r.collision_time = collision_time_estimate(scene);
    r.length_scale = length_scale(scene, ref);
    const int rungs = opt.quick ? std::min(opt.max_rungs, 5) : opt.max_rungs;
    const int repeats = opt.quick ? 1 : opt.repeats;

    // Accuracy and evaluations: one ladder per method, in parallel. A ladder
    // stops before the rung whose predicted cost (twice the last, the step
    // halving) would exceed the reference's.
    std::vector<std::vector<TradeoffPoint>> ladders(methods.size());
    const double tightest =
        opt.targets.empty() ? 0 : *std::min_element(opt.targets.begin(), opt.targets.end());
    parallel_for(
        methods.size(),
        [&](std::size_t i) {
            for (int k = 1; k <= rungs; ++k) {
                const double dt = r.collision_time / std::ldexp(1.0, k);
                ladders[i].push_back(measure_point(scene, ref, methods[i], dt, r.collision_time,
                                                   r.measure, r.length_scale, opt));
                const TradeoffPoint& p = ladders[i].back();
                if (p.outcome.status == PointStatus::unsupported) break;
                if (!opt.past_reference && !p.failed() && 2 * p.cost > r.reference_cost) break;
                // past the reference: nothing left to bracket once the
                // tightest target is met
                if (opt.past_reference && !p.failed() && p.error <= tightest) break;
            }
        },
        "tradeoff accuracy sweep", opt.threads);
    for (auto& l : ladders)
        for (auto& p : l)
            r.points.push_back(std::move(p));

    // Wall time: every ok point alone, `repeats` times, median.
    std::vector<std::size_t> timed;
    for (std::size_t i = 0; i < r.points.size(); ++i)
        if (!r.points[i].failed()) timed.push_back(i);
    say(fmt::format("timing {} points one at a time, {} repeat(s) each", timed.size(), repeats));
    parallel_for(
        timed.size(),
        [&](std::size_t j) {
            TradeoffPoint& p = r.points[timed[j]];
            std::vector<double> w;
            dem::Options eo = engine_options(p.method, p.dt, opt);
            attach_tables(eo, scene, opt.table_accuracy); // from the cache: not timed
            for (int k = 0; k < repeats; ++k) {
                auto s = std::chrono::steady_clock::now();
                (void)dem::run(scene, eo);
                w.push_back(
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - s).count());
            }
            p.wall_s = median(w);
        },
        "tradeoff timing (serial)", 1);

    const auto by_evals = pareto_points(r.points, false);
    r.front = pareto_front(by_evals);
    r.front_wall = pareto_front(pareto_points(r.points, true));
    for (std::size_t i : r.front)
        r.points[i].on_front = true;
    for (double t : opt.targets)
        r.choices.push_back(cheapest_for(by_evals, t));
    r.equal = equal_accuracy(by_evals, pareto_points(r.points, true), opt.targets);
    summarise(r, methods);
    tradeoff_detail::write_outputs(scene, opt, r);
    return r;
}

} // namespace demlab::studies
