// The one cache of reference solutions (the trade-off tool's and the
// regression checker's): per process in memory, and in a folder of JSON
// files (the Result codec, common/result_json.hpp), one per key. The key
// covers the scene (its file hash, its parsed definition and every law),
// every reference::Options field, reference::solver_revision and the demlab
// version, so a stale entry is never served.
#pragma once
#include "common/scene.hpp"
#include "common/trajectory.hpp"
#include "reference/solver.hpp"

#include <atomic>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace demlab::studies {

/// A scene's reference: the calibrated damping of its target-restitution
/// contacts, the result at the requested options and, when asked for, the
/// same calibrated scene solved at tolerances 100 times tighter (from
/// which regress estimates the reference's own error).
struct CachedReference {
    std::vector<std::pair<int, double>> calibrated; // contact index, damping value
    Result result;
    std::optional<Result> tight;
};

/// Calibrates the scene, solves it and (with `tight`) solves it again at
/// rtol / 100, atol / 100. Throws NumericalError on solver failure.
CachedReference solve_reference(const Scene& scene, const reference::Options& opt, bool tight);

/// Thread-safe: a key asked for by several threads is solved once, the
/// others wait. Empty `dir`: memory only.
class ReferenceCache {
public:
    explicit ReferenceCache(std::string dir = {}) : dir_(std::move(dir)) {}
    /// The reference of the scene at these options; `solved` (if given)
    /// tells whether this call solved it (not found in memory or on disk).
    /// A cache file of the right key with a missing or garbled entry throws
    /// InputError naming the file and the key; a file that is not JSON or
    /// of another format or key is solved again and overwritten.
    std::shared_ptr<const CachedReference> get(const Scene& scene, const reference::Options& opt,
                                               bool tight, bool* solved = nullptr);
    static std::string key(const Scene& scene, const reference::Options& opt, bool tight);
    /// How many references this cache solved.
    int computed() const { return computed_; }
    const std::string& dir() const { return dir_; }

private:
    std::shared_ptr<const CachedReference> load(const std::string& key) const;
    std::string dir_;
    std::mutex mutex_;
    std::map<std::string, std::shared_future<std::shared_ptr<const CachedReference>>> memory_;
    std::atomic<int> computed_{0};
};

} // namespace demlab::studies
