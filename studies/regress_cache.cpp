// The reference cache of regression cases: one JSON file per scene
// definition and reference settings, so that repeated checks solve each
// reference once. A file that cannot be read back is recomputed.
#include "common/output.hpp"
#include "demlab_version.hpp"
#include "reference/solver.hpp"
#include "studies/regress_run.hpp"

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <future>
#include <sstream>

namespace demlab::studies::regress {
namespace {
using Json = nlohmann::json;
constexpr int cache_format = 1;

Json num(double x) {
    return std::isfinite(x) ? Json(x) : Json();
}
double dbl(const Json& j) {
    return j.is_null() ? nan : j.get<double>();
}

Json vecs(const std::vector<Vec3>& v) {
    Json a = Json::array();
    for (const Vec3& x : v)
        a.push_back({x[0], x[1], x[2]});
    return a;
}
std::vector<Vec3> vecs(const Json& a) {
    std::vector<Vec3> v;
    v.reserve(a.size());
    for (const Json& x : a)
        v.emplace_back(x.at(0).get<double>(), x.at(1).get<double>(), x.at(2).get<double>());
    return v;
}

Json to_json(const ReferenceData& d, const std::string& key) {
    Json j;
    j["format"] = cache_format;
    j["key"] = key;
    j["calibrated"] = d.calibrated;
    const Trajectory& t = d.result.trajectory;
    j["trajectory"] = {
        {"dimension", t.dimension}, {"ids", t.ids}, {"t", t.t}, {"x", vecs(t.x)}, {"v", vecs(t.v)}};
    Json eps = Json::array();
    for (const Episode& e : d.result.episodes)
        eps.push_back({e.contact, num(e.onset), num(e.separation), num(e.max_overlap),
                       num(e.t_max_overlap), num(e.impact_speed), num(e.rebound_speed),
                       num(e.restitution)});
    j["episodes"] = eps;
    Json ev = Json::array();
    for (const Event& e : d.result.events)
        ev.push_back({e.t, static_cast<int>(e.kind), e.contact});
    j["events"] = ev;
    const Cost& c = d.result.cost;
    j["cost"] = {c.wall_s, c.steps, c.force_evals, c.rhs_evals};
    Json err = Json::array();
    for (const Figure& f : d.error)
        err.push_back({f.name, num(f.value)});
    j["error"] = err;
    return j;
}

ReferenceData from_json(const Json& j) {
    ReferenceData d;
    d.calibrated = j.at("calibrated").get<std::vector<std::pair<int, double>>>();
    Trajectory& t = d.result.trajectory;
    const Json& tj = j.at("trajectory");
    t.dimension = tj.at("dimension").get<int>();
    t.ids = tj.at("ids").get<std::vector<std::string>>();
    t.t = tj.at("t").get<std::vector<double>>();
    t.x = vecs(tj.at("x"));
    t.v = vecs(tj.at("v"));
    if (t.x.size() != t.t.size() * t.ids.size() || t.v.size() != t.x.size())
        throw std::runtime_error("trajectory sizes disagree");
    for (const Json& e : j.at("episodes")) {
        Episode ep;
        ep.contact = e.at(0).get<int>();
        ep.onset = dbl(e.at(1));
        ep.separation = dbl(e.at(2));
        ep.max_overlap = dbl(e.at(3));
        ep.t_max_overlap = dbl(e.at(4));
        ep.impact_speed = dbl(e.at(5));
        ep.rebound_speed = dbl(e.at(6));
        ep.restitution = dbl(e.at(7));
        d.result.episodes.push_back(ep);
    }
    for (const Json& e : j.at("events"))
        d.result.events.push_back({e.at(0).get<double>(),
                                   static_cast<EventKind>(e.at(1).get<int>()), e.at(2).get<int>()});
    const Json& c = j.at("cost");
    d.result.cost = {c.at(0).get<double>(), c.at(1).get<long>(), c.at(2).get<long>(),
                     c.at(3).get<long>()};
    for (const Json& e : j.at("error")) {
        Figure f;
        f.name = e.at(0).get<std::string>();
        f.value = dbl(e.at(1));
        d.error.push_back(std::move(f));
    }
    return d;
}

} // namespace

std::string ReferenceCache::key(const Scene& scene, const ReferenceSettings& s) {
    std::string text =
        fmt::format("regress-cache {} demlab {} solver {} rtol={} atol={} scene={}", cache_format,
                    version, reference::solver_revision, s.rtol, s.atol, definition_hash(scene));
    for (const ContactRecord& c : contact_records(scene))
        text += " | " + c.parameters;
    return fnv1a_hex(text);
}

std::shared_ptr<const ReferenceData> ReferenceCache::load(const std::string& k) const {
    if (dir_.empty()) return nullptr;
    std::ifstream in(std::filesystem::path(dir_) / (k + ".json"), std::ios::binary);
    if (!in) return nullptr;
    try {
        std::ostringstream text;
        text << in.rdbuf();
        const Json j = Json::parse(text.str());
        if (j.at("format").get<int>() != cache_format || j.at("key") != k) return nullptr;
        return std::make_shared<const ReferenceData>(from_json(j));
    } catch (const std::exception&) {
        return nullptr; // unreadable: recomputed and overwritten
    }
}

std::shared_ptr<const ReferenceData> ReferenceCache::get(const Scene& scene,
                                                         const ReferenceSettings& s) {
    const std::string k = key(scene, s);
    std::promise<std::shared_ptr<const ReferenceData>> promise;
    std::shared_future<std::shared_ptr<const ReferenceData>> pending;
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
    if (!mine) return pending.get();
    try {
        auto found = load(k);
        if (!found) {
            found = std::make_shared<const ReferenceData>(compute_reference(scene, s));
            if (!dir_.empty()) {
                std::error_code ec;
                std::filesystem::create_directories(dir_, ec);
                write_file_atomic((std::filesystem::path(dir_) / (k + ".json")).string(),
                                  to_json(*found, k).dump());
            }
            ++computed_;
        }
        promise.set_value(found);
        return found;
    } catch (...) {
        promise.set_exception(std::current_exception());
        throw;
    }
}

} // namespace demlab::studies::regress
