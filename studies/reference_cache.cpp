// The reference cache (reference_cache.hpp).
#include "studies/reference_cache.hpp"

#include "common/errors.hpp"
#include "common/hash.hpp"
#include "common/output.hpp"
#include "common/result_json.hpp"
#include "demlab_version.hpp"
#include "studies/regress.hpp"

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace demlab::studies {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;
constexpr int cache_format = 3;

Json to_json(const CachedReference& d, const std::string& key) {
    Json cal = Json::array();
    for (const auto& [contact, damping] : d.calibrated)
        cal.push_back({{"contact", contact}, {"damping", result_json::number(damping)}});
    return {{"format", cache_format},
            {"key", key},
            {"calibrated", cal},
            {"result", result_json::encode(d.result)},
            {"tight", d.tight ? result_json::encode(*d.tight) : Json()}};
}

CachedReference from_json(const Json& j, const std::string& file) {
    CachedReference d;
    if (!j.contains("calibrated") || !j["calibrated"].is_array())
        throw InputError(fmt::format("{}: key 'calibrated': missing or not an array", file));
    const Json& cal = j["calibrated"];
    for (std::size_t i = 0; i < cal.size(); ++i) {
        const std::string where = fmt::format("calibrated[{}].", i);
        if (!cal[i].is_object() || !cal[i].contains("contact") ||
            !cal[i]["contact"].is_number_integer())
            throw InputError(
                fmt::format("{}: key '{}contact': missing or not a whole number", file, where));
        d.calibrated.emplace_back(cal[i]["contact"].get<int>(),
                                  result_json::number_at(cal[i], "damping", file, where));
    }
    if (!j.contains("result")) throw InputError(fmt::format("{}: key 'result': missing", file));
    d.result = result_json::decode(j["result"], file);
    if (!j.contains("tight")) throw InputError(fmt::format("{}: key 'tight': missing", file));
    if (!j["tight"].is_null()) d.tight = result_json::decode(j["tight"], file);
    return d;
}

} // namespace

CachedReference solve_reference(const Scene& scene, const reference::Options& opt, bool tight) {
    CachedReference d;
    std::vector<reference::Calibration> report;
    const Scene cal = reference::calibrate(scene, opt, &report);
    for (const auto& c : report)
        d.calibrated.emplace_back(c.contact, c.damping);
    d.result = reference::solve(cal, opt);
    if (tight) {
        reference::Options t = opt;
        t.rtol *= 0.01;
        t.atol *= 0.01;
        d.tight = reference::solve(cal, t);
    }
    return d;
}

std::string ReferenceCache::key(const Scene& scene, const reference::Options& o, bool tight) {
    std::string text = fmt::format(
        "reference-cache {} demlab {} solver {} scene={} definition={} rtol={} atol={} method={} "
        "sample_dt={} max_steps={} max_events={} closest_approach_roots={} max_norm={} "
        "accuracy={} inaccuracy={} refine_roots={} tight={}",
        cache_format, version, reference::solver_revision, scene.hash,
        regress::definition_hash(scene), o.rtol, o.atol, static_cast<int>(o.method), o.sample_dt,
        o.max_steps, o.max_events, o.closest_approach_roots, o.max_norm, o.accuracy,
        static_cast<int>(o.inaccuracy), o.refine_roots, tight);
    for (const regress::ContactRecord& c : regress::contact_records(scene))
        text += " | " + c.parameters;
    return fnv1a_hex(text);
}

std::shared_ptr<const CachedReference> ReferenceCache::load(const std::string& k) const {
    if (dir_.empty()) return nullptr;
    const std::string file = (fs::path(dir_) / (k + ".json")).string();
    std::ifstream in(file, std::ios::binary);
    if (!in) return nullptr;
    std::ostringstream text;
    text << in.rdbuf();
    Json j;
    try {
        j = Json::parse(text.str());
    } catch (const Json::exception&) {
        return nullptr; // not a cache file: solved again and overwritten
    }
    if (!j.is_object() || j.value("format", 0) != cache_format || j.value("key", "") != k)
        return nullptr; // another format or key
    return std::make_shared<const CachedReference>(from_json(j, file));
}

std::shared_ptr<const CachedReference>
ReferenceCache::get(const Scene& scene, const reference::Options& opt, bool tight, bool* solved) {
    const std::string k = key(scene, opt, tight);
    std::promise<std::shared_ptr<const CachedReference>> promise;
    std::shared_future<std::shared_ptr<const CachedReference>> pending;
    bool mine = false;
    {
        std::lock_guard lock(mutex_);
        auto it = memory_.find(k);
        if (it != memory_.end()) {
            pending = it->second; // solved, or being solved by another thread
        } else {
            pending = promise.get_future().share();
            memory_.emplace(k, pending);
            mine = true;
        }
    }
    if (solved) *solved = false;
    if (!mine) return pending.get();
    try {
        auto found = load(k);
        if (!found) {
            found = std::make_shared<const CachedReference>(solve_reference(scene, opt, tight));
            if (!dir_.empty()) {
                std::error_code ec;
                fs::create_directories(dir_, ec);
                write_file_atomic((fs::path(dir_) / (k + ".json")).string(),
                                  to_json(*found, k).dump());
            }
            ++computed_;
            if (solved) *solved = true;
        }
        promise.set_value(found);
        return found;
    } catch (...) {
        promise.set_exception(std::current_exception());
        throw;
    }
}

} // namespace demlab::studies
