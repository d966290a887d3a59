// Measuring and checking regression cases: calibrate, reference (cached),
// engine run, scoring into figures (regress_measure.cpp); the record and
// check drivers (regress_drive.cpp); reports (regress_report.cpp).
#pragma once
#include "common/trajectory.hpp"
#include "studies/reference_cache.hpp"
#include "studies/regress.hpp"

#include <atomic>
#include <functional>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace demlab::studies::regress {

/// A scene's reference as regress uses it: the calibrated damping of
/// target-restitution contacts, the reference result, and the reference's
/// own error on every figure (against the cache's repeat at rtol/100,
/// atol/100).
struct ReferenceData {
    std::vector<std::pair<int, double>> calibrated; // contact index, damping value
    Result result;
    std::vector<Figure> error; // the figures' reference_error, by figure name
};

/// The one reference cache (studies/reference_cache.hpp); regress asks it
/// for references with the tight repeat.
using ReferenceCache = studies::ReferenceCache;

/// The reference options of the settings (the solver's defaults otherwise).
reference::Options reference_options(const ReferenceSettings& s);
/// The cache key of a scene's reference at these settings.
std::string reference_key(const Scene& scene, const ReferenceSettings& s);
/// The scene's reference from the cache (solved there once per key) with
/// its error figures. Throws NumericalError on solver failure.
std::shared_ptr<const ReferenceData> reference_data(ReferenceCache& cache, const Scene& scene,
                                                    const ReferenceSettings& s);

/// The scene with the cached calibrated damping applied.
Scene calibrated(const Scene& scene, const ReferenceData& ref);

/// The figures of a run against its reference (value and reference_error;
/// no band yet). Per-episode figures follow the reference's episodes.
std::vector<Figure> figures(const Scene& scene, const Result& run, const ReferenceData& ref);

/// A scene run with the engine and scored against its reference.
struct Measurement {
    std::vector<Figure> figures;
    std::vector<std::pair<int, double>> calibrated;
    double wall_s = 0; // engine run only
};

/// Test-only hook (docs/regress.md, "Testing the checker"): applied to the
/// calibrated scene before the engine runs, never to the reference. A
/// test uses it to emulate a bug in the engine's contact law.
using EngineHook = std::function<void(Scene&)>;

Measurement measure(const Scene& scene, const std::string& method, double dt,
                    const ReferenceData& ref, const std::string& table_cache,
                    const EngineHook& hook = {});

// --- drivers (regress_drive.cpp) ---

struct RecordOptions {
    std::string scene; // path of the scene file
    std::string method;
    double dt = 0;
    ReferenceSettings reference{};
    BandRule rule{};
    std::string out; // golden file to write
};

/// Measures a new case and returns its golden record (not yet written).
Golden record(const RecordOptions& opt, ReferenceCache& cache, const std::string& table_cache);

/// The options of an existing golden case, for re-recording it in place.
RecordOptions record_options(const Golden& g);

struct CheckOptions {
    unsigned jobs = 0; // 0: all cores
    std::string table_cache;
    EngineHook engine_hook{}; // test-only, see EngineHook
};

/// Re-runs every case. Bad input (scene missing or invalid, unknown
/// method) throws InputError naming the golden file and key; a failed run
/// is reported as regressed.
std::vector<CaseResult> check(const std::vector<Golden>& cases, ReferenceCache& cache,
                              const CheckOptions& opt);

// --- reports (regress_report.cpp) ---

struct Tally {
    int ok = 0, improved = 0, regressed = 0, stale = 0;
};
Tally tally(const std::vector<CaseResult>& results);
/// Terminal table: one line per case, and one per figure outside its band
/// (every figure with `verbose`), then a summary line.
std::string table_text(const std::vector<CaseResult>& results, bool verbose);
/// JUnit-style XML: one testcase per golden case; regressed = failure,
/// stale = skipped.
std::string junit_xml(const std::vector<CaseResult>& results);
/// Every case with every figure (old, band, new, status) as JSON.
std::string report_json(const std::vector<CaseResult>& results);

} // namespace demlab::studies::regress
