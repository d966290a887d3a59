// The trade-off tool's reference: solved once per output folder and cached
// there as JSON (numbers round-trip exactly), keyed by what determines it.
#include "common/errors.hpp"
#include "common/output.hpp"
#include "studies/tradeoff_detail.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace demlab::studies::tradeoff_detail {
namespace {

using nlohmann::json;

json cache_key(const Scene& s, const reference::Options& o) {
    return {{"scene_hash", s.hash},
            {"rtol", o.rtol},
            {"atol", o.atol},
            {"method", static_cast<int>(o.method)},
            {"max_norm", o.max_norm},
            {"sample_dt", o.sample_dt},
            // a newer solver's references (and their cost) replace an older one's
            {"solver_revision", reference::solver_revision},
            {"format", 1}};
}

json vecs(const std::vector<Vec3>& v) {
    json a = json::array();
    for (const Vec3& p : v)
        a.push_back({p[0], p[1], p[2]});
    return a;
}

// JSON null (from a NaN) back to NaN.
double num(const json& j) {
    return j.is_null() ? nan : j.get<double>();
}

json to_json(const Result& r) {
    json eps = json::array();
    for (const Episode& e : r.episodes)
        eps.push_back({e.contact, e.onset, e.separation, e.max_overlap, e.t_max_overlap,
                       e.impact_speed, e.rebound_speed, e.restitution});
    json evs = json::array();
    for (const Event& e : r.events)
        evs.push_back({e.t, static_cast<int>(e.kind), e.contact});
    const Trajectory& t = r.trajectory;
    return {{"dimension", t.dimension},
            {"ids", t.ids},
            {"t", t.t},
            {"x", vecs(t.x)},
            {"v", vecs(t.v)},
            {"episodes", eps},
            {"events", evs},
            {"cost",
             {{"wall_s", r.cost.wall_s},
              {"steps", r.cost.steps},
              {"force_evals", r.cost.force_evals},
              {"rhs_evals", r.cost.rhs_evals}}}};
}

Result from_json(const json& j) {
    Result r;
    Trajectory& t = r.trajectory;
    t.dimension = j.at("dimension").get<int>();
    t.ids = j.at("ids").get<std::vector<std::string>>();
    t.t = j.at("t").get<std::vector<double>>();
    for (const json& p : j.at("x"))
        t.x.emplace_back(num(p[0]), num(p[1]), num(p[2]));
    for (const json& p : j.at("v"))
        t.v.emplace_back(num(p[0]), num(p[1]), num(p[2]));
    if (t.x.size() != t.t.size() * t.ids.size() || t.v.size() != t.x.size())
        throw InputError("sizes of t, x and v disagree");
    for (const json& e : j.at("episodes")) {
        Episode ep;
        ep.contact = e[0].get<int>();
        ep.onset = num(e[1]);
        ep.separation = num(e[2]);
        ep.max_overlap = num(e[3]);
        ep.t_max_overlap = num(e[4]);
        ep.impact_speed = num(e[5]);
        ep.rebound_speed = num(e[6]);
        ep.restitution = num(e[7]);
        r.episodes.push_back(ep);
    }
    for (const json& e : j.at("events"))
        r.events.push_back({num(e[0]), static_cast<EventKind>(e[1].get<int>()), e[2].get<int>()});
    const json& c = j.at("cost");
    r.cost.wall_s = num(c.at("wall_s"));
    r.cost.steps = c.at("steps").get<long>();
    r.cost.force_evals = c.at("force_evals").get<long>();
    r.cost.rhs_evals = c.at("rhs_evals").get<long>();
    return r;
}

} // namespace

Result cached_reference(const Scene& scene, const reference::Options& opt, const std::string& dir,
                        bool* cached) {
    namespace fs = std::filesystem;
    const std::string file = (fs::path(dir) / "reference-cache.json").string();
    const json key = cache_key(scene, opt);
    if (fs::exists(file)) {
        try {
            std::ifstream in(file);
            json j = json::parse(in);
            if (j.at("key") == key) {
                if (cached) *cached = true;
                return from_json(j.at("result"));
            }
        } catch (const std::exception&) {
            // A damaged or foreign cache is solved again and overwritten.
        }
    }
    Result ref = reference::solve(scene, opt);
    json j = {{"key", key}, {"result", to_json(ref)}};
    write_file_atomic(file, j.dump());
    write_result((fs::path(dir) / "reference").string(), scene, ref, summary_json(scene, ref));
    if (cached) *cached = false;
    return ref;
}

} // namespace demlab::studies::tradeoff_detail
