// Regression cases: recording a golden case, and checking many in parallel
// (references first, one per scene and settings, then the engine runs).
#include "common/errors.hpp"
#include "dem/engine.hpp"
#include "demlab_version.hpp"
#include "studies/regress_run.hpp"
#include "studies/run_point.hpp"
#include "studies/sweep.hpp"

#include <fmt/core.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>

namespace demlab::studies::regress {
namespace {
namespace fs = std::filesystem;

bool known_method(const std::string& m) {
    return dem::find_scheme(m) != nullptr;
}

// The scene's path relative to the folder of the golden file, so that a
// checked-in case does not depend on where the repository is.
// (When the two share no folder but the root, the absolute path is clearer.)
std::string relative_to(const std::string& scene, const std::string& golden) {
    const fs::path dir = fs::weakly_canonical(fs::absolute(fs::path(golden))).parent_path();
    const fs::path file = fs::weakly_canonical(fs::absolute(scene));
    auto d = dir.begin(), f = file.begin();
    int common = 0;
    for (; d != dir.end() && f != file.end() && *d == *f; ++d, ++f)
        ++common;
    if (common <= 1) return file.generic_string();
    return fs::proximate(file, dir).generic_string();
}

void note_calibration(const Golden& g, const Measurement& m, CaseResult& r) {
    for (const auto& [contact, damping] : m.calibrated) {
        if (contact < 0 || static_cast<std::size_t>(contact) >= g.contacts.size()) continue;
        const ContactRecord& c = g.contacts[static_cast<std::size_t>(contact)];
        if (!c.calibrated_damping) continue;
        if (std::abs(damping - *c.calibrated_damping) > 1e-9 * std::abs(*c.calibrated_damping))
            r.notes.push_back(fmt::format("calibrated damping of {}-{} is {} now, was {}", c.a, c.b,
                                          damping, *c.calibrated_damping));
    }
}

} // namespace

Golden record(const RecordOptions& opt, ReferenceCache& cache, const std::string& table_cache) {
    if (!(opt.dt > 0)) throw InputError(fmt::format("--dt: expected a step > 0 s, got {}", opt.dt));
    if (!known_method(opt.method))
        throw InputError(fmt::format("--method: unknown method \"{}\"; expected one of: {}",
                                     opt.method, dem::scheme_names()));
    const Scene scene = read_scene(opt.scene);
    const auto ref = reference_data(cache, scene, opt.reference);
    const Measurement m = measure(scene, opt.method, opt.dt, *ref, table_cache);
    Golden g;
    g.file = opt.out;
    g.scene_path = relative_to(opt.scene, opt.out);
    g.scene_id = scene.name;
    g.scene_hash = scene.hash;
    g.definition_hash = definition_hash(scene);
    g.contacts = contact_records(scene);
    for (const auto& [contact, damping] : m.calibrated)
        g.contacts.at(static_cast<std::size_t>(contact)).calibrated_damping = damping;
    g.method = opt.method;
    g.dt = opt.dt;
    g.reference = opt.reference;
    g.rule = opt.rule;
    g.demlab_version = version;
    g.figures = m.figures;
    for (Figure& f : g.figures)
        f.band = derive_band(f.value, f.reference_error, opt.rule);
    return g;
}

RecordOptions record_options(const Golden& g) {
    RecordOptions o;
    o.scene = g.scene_file();
    o.method = g.method;
    o.dt = g.dt;
    o.reference = g.reference;
    o.rule = g.rule;
    o.out = g.file;
    return o;
}

std::vector<CaseResult> check(const std::vector<Golden>& cases, ReferenceCache& cache,
                              const CheckOptions& opt) {
    const std::size_t n = cases.size();
    std::vector<CaseResult> results(n);
    std::vector<Scene> scenes(n);
    std::vector<bool> live(n, false);
    // Bad input first, before anything runs: exit 2 naming file and key.
    for (std::size_t i = 0; i < n; ++i) {
        const Golden& g = cases[i];
        CaseResult& r = results[i];
        r.file = g.file;
        r.scene_id = g.scene_id;
        r.method = g.method;
        r.dt = g.dt;
        try {
            scenes[i] = read_scene(g.scene_file());
        } catch (const InputError& e) {
            throw InputError(
                fmt::format("{}: key 'scene.path' (\"{}\"): {}", g.file, g.scene_path, e.what()));
        }
        if (!known_method(g.method))
            throw InputError(fmt::format("{}: key 'method': unknown method \"{}\"; expected one "
                                         "of: {}",
                                         g.file, g.method, dem::scheme_names()));
        auto why = stale_reasons(g, scenes[i]);
        if (!why.empty()) {
            r.status = Status::stale;
            r.notes = std::move(why);
            continue;
        }
        live[i] = true;
        if (g.demlab_version != version)
            r.notes.push_back(
                fmt::format("recorded with demlab {}, checked with {}", g.demlab_version, version));
    }

    // One reference per scene and settings.
    std::map<std::string, std::size_t> first_of; // cache key -> first case using it
    std::vector<std::string> key(n);
    for (std::size_t i = 0; i < n; ++i)
        if (live[i]) {
            key[i] = reference_key(scenes[i], cases[i].reference);
            first_of.emplace(key[i], i);
        }
    std::vector<std::size_t> firsts;
    for (const auto& [k, i] : first_of)
        firsts.push_back(i);
    std::map<std::string, std::shared_ptr<const ReferenceData>> refs;
    std::map<std::string, std::string> ref_failure;
    std::vector<std::shared_ptr<const ReferenceData>> got(firsts.size());
    std::vector<std::string> failed(firsts.size());
    parallel_for(
        firsts.size(),
        [&](std::size_t j) {
            const std::size_t i = firsts[j];
            const PointOutcome o = run_guarded([&](PointOutcome&) {
                got[j] = reference_data(cache, scenes[i], cases[i].reference);
            });
            if (o.status == PointStatus::unsupported) throw InputError(o.message); // the file's
            failed[j] = o.message;
        },
        "regress: references", opt.jobs);
    for (std::size_t j = 0; j < firsts.size(); ++j) {
        refs[key[firsts[j]]] = got[j];
        ref_failure[key[firsts[j]]] = failed[j];
    }

    std::vector<std::size_t> todo;
    for (std::size_t i = 0; i < n; ++i)
        if (live[i]) todo.push_back(i);
    parallel_for(
        todo.size(),
        [&](std::size_t j) {
            const std::size_t i = todo[j];
            const Golden& g = cases[i];
            CaseResult& r = results[i];
            const auto t0 = std::chrono::steady_clock::now();
            const auto& ref = refs.at(key[i]);
            if (!ref) {
                r.status = Status::regressed;
                r.notes.push_back("reference failed: " + ref_failure.at(key[i]));
                return;
            }
            Measurement m;
            const PointOutcome o = run_guarded([&](PointOutcome&) {
                m = measure(scenes[i], g.method, g.dt, *ref, opt.table_cache, opt.engine_hook);
            });
            if (o.status == PointStatus::unsupported)
                throw InputError(fmt::format("{}: {}", g.file, o.message));
            if (o.ok()) {
                CaseResult c = compare(g, m.figures);
                c.notes = std::move(r.notes);
                r = std::move(c);
                note_calibration(g, m, r);
            } else {
                r.status = Status::regressed;
                r.notes.push_back("run failed: " + o.message);
            }
            r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        },
        "regress: cases", opt.jobs);
    return results;
}

} // namespace demlab::studies::regress
