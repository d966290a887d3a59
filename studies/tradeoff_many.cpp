// The many-body trade-off sweep (tradeoff_many.hpp): the reference solved
// (or read back from out_dir/reference), then per method a ladder of steps
// that divide the output interval (so every output time of the run is one
// of the reference's), run one at a time so that the wall times compare.
#include "studies/tradeoff_many.hpp"

#include "common/errors.hpp"
#include "common/output_folder.hpp"
#include "dem/granular.hpp"
#include "dem/schemes.hpp"
#include "studies/many_folder.hpp"
#include "studies/many_reference_folder.hpp"
#include "studies/stats.hpp"
#include "studies/tables_for.hpp"
#include "studies/tradeoff_many_detail.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace demlab::studies {
namespace {

constexpr std::array<std::pair<ManyMeasure, const char*>, 8> names{{
    {ManyMeasure::position_at_t, "position-at-T"},
    {ManyMeasure::energy, "energy"},
    {ManyMeasure::episode_restitution, "episode-restitution"},
    {ManyMeasure::episode_overlap, "episode-overlap"},
    {ManyMeasure::restitution, "restitution"},
    {ManyMeasure::max_overlap, "max-overlap"},
    {ManyMeasure::coordination, "coordination"},
    {ManyMeasure::tangential, "tangential"},
}};

// The warnings a reference folder was accepted with (--inaccuracy warn).
std::vector<std::string> folder_warnings(const nlohmann::json& s) {
    const auto& d = s.at("solver").at("diagnostics");
    return d.contains("warnings") ? d.at("warnings").get<std::vector<std::string>>()
                                  : std::vector<std::string>{};
}

// Whether the reference folder was solved with these settings. A folder
// accepted only as a warning is not reused without --inaccuracy warn: it is
// solved again, and so refused as `demlab reference` refuses it.
bool same_reference(const nlohmann::json& s, const Scene& scene, const reference::ManyOptions& o,
                    double sample) {
    try {
        const auto& sv = s.at("solver");
        if (o.base.inaccuracy == reference::Inaccuracy::error && !folder_warnings(s).empty())
            return false;
        return s.at("scene").at("hash").get<std::string>() == scene.hash &&
               sv.at("rtol").get<double>() == o.base.rtol &&
               sv.at("atol").get<double>() == o.base.atol &&
               (o.skin == 0 || sv.at("skin").get<double>() == o.skin) &&
               sv.at("sample_interval").get<double>() == sample;
    } catch (const nlohmann::json::exception&) {
        return false;
    }
}

struct Reference {
    ManyRecord record;
    long events = 0;
    bool cached = false;
    std::vector<std::string> warnings; // what it was accepted with (--inaccuracy warn)
};

Reference reference_of(const Scene& scene, const ManyTradeoffOptions& opt, double sample) {
    const std::string dir = (std::filesystem::path(opt.out_dir) / "reference").string();
    reference::ManyOptions ro = opt.reference;
    ro.base.sample_dt = sample;
    Reference r;
    if (std::filesystem::exists(std::filesystem::path(dir) / "summary.json")) {
        try {
            ManyFolder f = read_many_folder(dir, scene);
            if (same_reference(f.summary, scene, ro, sample)) {
                r.record = std::move(f.record);
                r.events = f.summary["solver"]["diagnostics"]["events"].get<long>();
                r.warnings = folder_warnings(f.summary);
                r.cached = true;
                if (opt.verbose)
                    for (const std::string& w : r.warnings)
                        fmt::print(stderr, "warning: {}\n", w);
                return r;
            }
        } catch (const InputError&) { // another scene's or an old folder: solved again
        }
    }
    ManyReferenceRun run = write_many_reference(scene, ro, dir, "adams", "csv", opt.verbose);
    r.record = std::move(run.record);
    r.events = run.report.counts.events;
    r.warnings = run.report.warnings;
    return r;
}

double median_duration(const std::vector<Episode>& eps) {
    std::vector<double> d;
    for (const Episode& e : eps)
        if (std::isfinite(e.separation)) d.push_back(e.duration());
    return d.empty() ? nan : median(d);
}

// One engine run, its samples and episodes kept, under run_guarded.
ManyTradeoffPoint measure_point(const Scene& scene, const ManyRecord& ref,
                                const std::string& method, double dt, double tc,
                                const ManyTradeoffOptions& opt, double sample, double at) {
    ManyTradeoffPoint p;
    p.method = method;
    p.dt = dt;
    p.steps_per_collision = tc / dt;
    p.outcome = run_guarded([&](PointOutcome& o) {
        dem::ManyOptions mo;
        mo.method = method;
        mo.dt = dt;
        mo.sample_dt = sample;
        mo.keep_trajectory = true;
        mo.keep_episodes = true;
        // the table methods read one table per law shape (cached; its build
        // is not part of the run's cost, as in the few-body trade-off)
        if (is_table_method(method)) {
            reference::TablePlan plan;
            plan.cache_dir = (std::filesystem::path(opt.out_dir) / "tables").string();
            plan.accuracy = opt.table_accuracy;
            plan.verbose = false;
            mo.tables = many_tables_for(scene, method, dt, plan);
        }
        std::vector<double> walls;
        ManyRecord run;
        for (int k = 0; k < opt.repeats; ++k) {
            ManySeries series;
            const auto sink = [&](const dem::ManySample& s) {
                series.add(s.t, s.energy.kinetic, s.energy.dissipated, s.energy.contacts);
            };
            dem::ManyResult m = dem::run_many(scene, mo, sink);
            walls.push_back(m.result.cost.wall_s);
            run = ManyRecord{std::move(m.result), std::move(series)};
        }
        p.wall_s = median(walls);
        p.steps = run.result.cost.steps;
        p.force_evals = run.result.cost.force_evals;
        p.errors = score_many(scene, run, ref);
        p.error = many_measure_of(p.errors, opt.measure, at);
        if (!std::isfinite(p.error)) o.fail(PointStatus::non_finite, "the measure is not finite");
    });
    return p;
}

// One engine run of a single frictional impact, its bodies at end_time
// against the frictional reference's rebound (--measure tangential).
ManyTradeoffPoint tangential_point(const Scene& scene, const TangentialReference& ref,
                                   const std::string& method, double dt,
                                   const ManyTradeoffOptions& opt) {
    ManyTradeoffPoint p;
    p.method = method;
    p.dt = dt;
    p.steps_per_collision = ref.duration / dt;
    p.outcome = run_guarded([&](PointOutcome& o) {
        dem::ManyOptions mo;
        mo.method = method;
        mo.dt = dt;
        mo.sample_dt = scene.end_time;
        mo.threads = 1;
        std::vector<double> walls;
        for (int k = 0; k < opt.repeats; ++k) {
            bool last = false;
            const auto sink = [&](const dem::ManySample& s) {
                if (s.step == 0) return;
                last = true;
                p.tangential = tangential_errors(ref, s.id, s.vx, s.vy, s.wz);
            };
            dem::ManyResult m = dem::run_many(scene, mo, sink);
            if (!last) o.fail(PointStatus::non_finite, "the run gave no state at end_time");
            walls.push_back(m.result.cost.wall_s);
            p.steps = m.result.cost.steps;
            p.force_evals = m.result.cost.force_evals;
        }
        p.wall_s = median(walls);
        p.error = p.tangential.tangential();
        if (!std::isfinite(p.error)) o.fail(PointStatus::non_finite, "the measure is not finite");
    });
    return p;
}

} // namespace

const char* to_string(ManyMeasure m) {
    for (const auto& [k, n] : names)
        if (k == m) return n;
    return "?";
}

std::string many_measure_names() {
    std::string s;
    for (const auto& [k, n] : names)
        s += (s.empty() ? "" : ", ") + std::string(n);
    return s;
}

ManyMeasure parse_many_measure(const std::string& text, const std::string& flag) {
    for (const auto& [k, n] : names)
        if (text == n) return k;
    throw InputError(fmt::format("{}: '{}' is not a many-body measure (expected one of {})", flag,
                                 text, many_measure_names()));
}

double many_measure_of(const ManyErrors& e, ManyMeasure m, double at) {
    switch (m) {
    case ManyMeasure::position_at_t: {
        if (e.series.empty() || !(e.overlap_scale > 0)) return nan;
        auto it = std::find_if(e.series.begin(), e.series.end(),
                               [at](const TimeError& t) { return t.t >= at * (1 - 1e-9); });
        if (it == e.series.end()) it = std::prev(e.series.end());
        return it->max_position / e.overlap_scale;
    }
    case ManyMeasure::energy:
        return std::max(e.kinetic_rel, e.dissipated_rel);
    case ManyMeasure::episode_restitution:
        return e.episodes.restitution_median;
    case ManyMeasure::episode_overlap:
        return e.episodes.overlap_median;
    case ManyMeasure::restitution:
        return e.restitution_quantiles_rel;
    case ManyMeasure::max_overlap:
        return e.overlap_quantiles_rel;
    case ManyMeasure::coordination:
        return e.coordination_rel;
    case ManyMeasure::tangential:
        return nan;
    }
    return nan;
}

ManyTradeoffResult run_many_tradeoff(const Scene& input, const ManyTradeoffOptions& opt) {
    if (opt.out_dir.empty()) throw InputError("-o: an output folder is required");
    std::vector<std::string> methods = opt.methods;
    if (methods.empty()) methods = {"verlet", "se", "rk2", "rk4", "abm4", "gear"};
    for (const std::string& m : methods)
        if (const std::string why = dem::many_body_refusal(m); !why.empty())
            throw InputError("--methods: " + why);
    for (double t : opt.targets)
        if (!(t > 0)) throw InputError(fmt::format("--target-error: {} is not > 0", t));
    if (!(opt.at >= 0 && opt.at <= input.end_time))
        throw InputError(fmt::format("--at: expected a time in [0, end_time {:g} s], got {}",
                                     input.end_time, opt.at));
    auto say = [&](const std::string& s) {
        if (opt.verbose) fmt::print(stderr, "tradeoff: {}\n", s);
    };
    ManyTradeoffResult r;
    r.scene = input.name;
    r.scene_file = input.source;
    r.measure = opt.measure;
    r.at = opt.at > 0 ? opt.at : input.end_time;
    r.sample_interval = opt.sample > 0 ? opt.sample : input.sample_dt;
    // the engine runs the scene with its rules calibrated as the reference does
    const Scene scene = reference::calibrate_rules(input, opt.reference.base);
    const bool tangential = opt.measure == ManyMeasure::tangential;
    Reference ref;
    TangentialReference tref;
    if (tangential) { // one impact against the frictional reference, one sample at the end
        say("frictional reference (reference/oblique)");
        tref = tangential_reference(scene, "--measure"); // before the folder: refusals first
        create_folder(opt.out_dir, "-o");
        r.sample_interval = input.end_time;
        r.reference_wall_s = tref.wall_s;
        r.reference_steps = tref.result.steps;
        r.reference_events = static_cast<long>(tref.result.events.size());
        r.reference_episodes = 1;
        r.collision_time = tref.duration;
    } else {
        create_folder(opt.out_dir, "-o");
        say("many-body reference (out_dir/reference)");
        ref = reference_of(input, opt, r.sample_interval);
        r.reference_wall_s = ref.record.result.cost.wall_s;
        r.reference_steps = ref.record.result.cost.steps;
        r.reference_events = ref.events;
        r.reference_cached = ref.cached;
        r.reference_warnings = ref.warnings;
        for (const Episode& e : ref.record.result.episodes)
            r.reference_episodes += std::isfinite(e.separation);
        r.collision_time = median_duration(ref.record.result.episodes);
    }
    if (!(r.collision_time > 0))
        throw InputError(fmt::format("{}: the reference has no completed contact episode, so "
                                     "there is no collision to resolve; lengthen end_time",
                                     input.source));
    // Steps of 2, 4, ... per collision, rounded down to divisors of the
    // output interval; a ladder ends once a run costs more than twice the
    // reference (its next rung, twice as dear, could not be cheaper).
    const double tightest =
        opt.targets.empty() ? 0 : *std::min_element(opt.targets.begin(), opt.targets.end());
    for (const std::string& m : methods) {
        double last = 0;
        for (int k = 1; k <= opt.max_rungs; ++k) {
            const double want = r.collision_time / std::ldexp(1.0, k);
            const double dt = r.sample_interval / std::ceil(r.sample_interval / want - 1e-9);
            if (dt == last) continue;
            last = dt;
            say(fmt::format("{} dt {:.4g} s", m, dt));
            r.points.push_back(tangential
                                   ? tangential_point(scene, tref, m, dt, opt)
                                   : measure_point(scene, ref.record, m, dt, r.collision_time, opt,
                                                   r.sample_interval, r.at));
            const ManyTradeoffPoint& p = r.points.back();
            // unsupported here is a step the method refuses (its stages
            // move bodies past half the skin): finer steps may run
            if (!opt.past_reference && p.outcome.ok() && p.wall_s > 2 * r.reference_wall_s) break;
            if (opt.past_reference && p.outcome.ok() && p.error <= tightest) break;
        }
    }
    std::vector<ParetoPoint> pp, pe;
    for (const ManyTradeoffPoint& p : r.points) {
        pp.push_back({p.method, p.dt, p.error, p.wall_s, !p.outcome.ok()});
        pe.push_back(
            {p.method, p.dt, p.error, static_cast<double>(p.force_evals), !p.outcome.ok()});
    }
    r.equal = equal_accuracy(pe, pp, opt.targets);
    r.front = pareto_front(pp);
    for (std::size_t i : r.front)
        r.points[i].on_front = true;
    for (double t : opt.targets)
        r.choices.push_back(cheapest_for(pp, t));
    tradeoff_many_detail::write_outputs(opt, r);
    return r;
}

} // namespace demlab::studies
