// Regression cases: the reference (calibrated, with its own error
// estimate), the engine run, and the figures scored from both.
#include "common/contact_set.hpp"
#include "common/errors.hpp"
#include "common/law_registry.hpp"
#include "common/score.hpp"
#include "dem/engine.hpp"
#include "reference/solver.hpp"
#include "reference/table_cache.hpp"
#include "studies/regress_run.hpp"
#include "studies/tables_for.hpp"

#include <fmt/core.h>

#include <chrono>
#include <cmath>
#include <map>
#include <memory>

namespace demlab::studies::regress {
namespace {

double rel(double a, double b) {
    return std::abs(a - b) / std::abs(b);
}

// Per-episode figures of `a` against `b` (the more accurate one), one set
// per episode of b: the k-th episode of a contact against the k-th of the
// same contact, as common/score.cpp matches them.
std::vector<Figure> episode_figures(const Scene& s, const Result& a, const Result& b) {
    std::map<PairKey, std::vector<const Episode*>> by_a;
    for (const Episode& e : a.episodes)
        by_a[e.pair].push_back(&e);
    std::map<PairKey, int> seen;
    std::vector<Figure> out;
    for (const Episode& r : b.episodes) {
        const int k = seen[r.pair]++;
        const auto& list = by_a[r.pair];
        const Episode* m =
            k < static_cast<int>(list.size()) ? list[static_cast<std::size_t>(k)] : nullptr;
        const std::string base = fmt::format("{}#{}.", s.pair_name(r.pair), k);
        const int record = contact_index(s, r.pair); // contact_records(s) has the same order
        auto add = [&](const char* what, double value) {
            Figure f;
            f.name = base + what;
            f.unit = "1";
            f.value = std::isfinite(value) ? value : nan;
            f.contact = record;
            f.episode = k;
            f.onset = r.onset;
            out.push_back(std::move(f));
        };
        add("overlap", m ? rel(m->max_overlap, r.max_overlap) : nan);
        add("duration", m ? rel(m->duration(), r.duration()) : nan);
        add("restitution", m ? rel(m->restitution, r.restitution) : nan);
    }
    return out;
}

// Every figure of `a` scored against `b`, values only.
std::vector<Figure> all_figures(const Scene& s, const Result& a, const Result& b) {
    const Errors e = score(a, b);
    std::vector<Figure> out;
    auto add = [&](const char* name, const char* unit, double value) {
        Figure f;
        f.name = name;
        f.unit = unit;
        f.value = std::isfinite(value) ? value : nan;
        out.push_back(std::move(f));
    };
    add("position.max", "m", e.max_position);
    add("position.rms", "m", e.rms_position);
    add("position.final", "m", e.final_position);
    add("episodes.unmatched", "count",
        std::abs(static_cast<double>(a.episodes.size()) - static_cast<double>(b.episodes.size())));
    for (Figure& f : episode_figures(s, a, b))
        out.push_back(std::move(f));
    return out;
}

} // namespace

reference::Options reference_options(const ReferenceSettings& s) {
    reference::Options o;
    o.rtol = s.rtol;
    o.atol = s.atol;
    return o;
}

std::string reference_key(const Scene& scene, const ReferenceSettings& s) {
    return ReferenceCache::key(scene, reference_options(s), true);
}

std::shared_ptr<const ReferenceData> reference_data(ReferenceCache& cache, const Scene& scene,
                                                    const ReferenceSettings& s) {
    const auto c = cache.get(scene, reference_options(s), true);
    if (!c->tight)
        throw InputError(fmt::format("reference cache {}: the entry of {} lacks its tight repeat; "
                                     "delete it to recompute",
                                     cache.dir(), scene.source));
    auto d = std::make_shared<ReferenceData>();
    d->calibrated = c->calibrated;
    d->result = c->result;
    // The figures between the reference and its tight repeat estimate the
    // reference's own error on each figure.
    d->error = all_figures(calibrated(scene, *d), c->result, *c->tight);
    return d;
}

Scene calibrated(const Scene& scene, const ReferenceData& ref) {
    return reference::with_calibration(scene, ref.calibrated);
}

std::vector<Figure> figures(const Scene& scene, const Result& run, const ReferenceData& ref) {
    std::vector<Figure> out = all_figures(scene, run, ref.result);
    std::map<std::string, double> err;
    for (const Figure& f : ref.error)
        err.emplace(f.name, f.value);
    for (Figure& f : out) {
        auto it = err.find(f.name);
        // An episode the tighter reference did not see has no error
        // estimate: NaN, read as 0 by derive_band.
        f.reference_error = it == err.end() ? nan : it->second;
    }
    return out;
}

Measurement measure(const Scene& scene, const std::string& method, double dt,
                    const ReferenceData& ref, const std::string& table_cache,
                    const EngineHook& hook) {
    Scene s = calibrated(scene, ref);
    if (hook) hook(s);
    dem::Options o;
    o.method = method;
    o.dt = dt;
    o.table_cache = table_cache;
    {
        // the tables of the (possibly hooked) scene the engine runs
        reference::TablePlan plan;
        if (!table_cache.empty()) plan.cache_dir = table_cache;
        plan.verbose = false;
        o.tables = tables_for(s, method, dt, plan);
    }
    const auto t0 = std::chrono::steady_clock::now();
    const Result run = dem::run(s, o);
    Measurement m;
    m.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    m.figures = figures(scene, run, ref);
    m.calibrated = ref.calibrated;
    return m;
}

} // namespace demlab::studies::regress
