// The JSON codec of a Result (result_json.hpp).
#include "common/result_json.hpp"

#include "common/errors.hpp"

#include <fmt/core.h>

#include <cmath>
#include <limits>

namespace demlab::result_json {
namespace {

using nlohmann::json;

[[noreturn]] void fail(const std::string& file, const std::string& key, const std::string& what) {
    throw InputError(fmt::format("{}: key '{}': {}", file, key, what));
}

const json& at(const json& j, const std::string& key, const std::string& file,
               const std::string& where) {
    if (!j.is_object()) fail(file, where.empty() ? key : where, "expected an object");
    const auto it = j.find(key);
    if (it == j.end()) fail(file, where + key, "missing");
    return *it;
}

double to_double(const json& v, const std::string& file, const std::string& key) {
    if (v.is_null()) return std::numeric_limits<double>::quiet_NaN();
    if (v.is_number()) return v.get<double>();
    if (v.is_string()) {
        const std::string& s = v.get_ref<const std::string&>();
        if (s == "inf") return std::numeric_limits<double>::infinity();
        if (s == "-inf") return -std::numeric_limits<double>::infinity();
    }
    fail(
        file, key,
        fmt::format("{} is not a number (expected a number, null, \"inf\" or \"-inf\")", v.dump()));
}

long whole_at(const json& j, const std::string& key, const std::string& file,
              const std::string& where) {
    const json& v = at(j, key, file, where);
    if (!v.is_number_integer()) fail(file, where + key, v.dump() + " is not a whole number");
    return v.get<long>();
}

const json& array_at(const json& j, const std::string& key, const std::string& file,
                     const std::string& where) {
    const json& v = at(j, key, file, where);
    if (!v.is_array()) fail(file, where + key, "expected an array");
    return v;
}

// A pair as {"a": i, "b": j, "wall": bool} (body indices of the scene).
json pair_json(const PairKey& k) {
    return {{"a", k.a}, {"b", k.b}, {"wall", k.wall}};
}

PairKey read_pair(const json& j, const std::string& file, const std::string& where) {
    const json& p = at(j, "pair", file, where);
    const std::string w = where + "pair.";
    PairKey k;
    const long a = whole_at(p, "a", file, w), b = whole_at(p, "b", file, w);
    if (a < 0 || b < 0 || a > std::numeric_limits<int>::max() ||
        b > std::numeric_limits<int>::max())
        fail(file, w + (a < 0 || a > std::numeric_limits<int>::max() ? "a" : "b"),
             "expected an index >= 0");
    k.a = static_cast<int>(a), k.b = static_cast<int>(b);
    const json& wall = at(p, "wall", file, w);
    if (!wall.is_boolean()) fail(file, w + "wall", wall.dump() + " is not true or false");
    k.wall = wall.get<bool>();
    return k;
}

json vecs(const std::vector<Vec3>& v) {
    json a = json::array();
    for (const Vec3& p : v)
        a.push_back({number(p[0]), number(p[1]), number(p[2])});
    return a;
}

std::vector<Vec3> read_vecs(const json& a, const std::string& file, const std::string& key) {
    std::vector<Vec3> out;
    out.reserve(a.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
        const std::string k = fmt::format("{}[{}]", key, i);
        if (!a[i].is_array() || a[i].size() != 3) fail(file, k, "expected [x, y, z]");
        out.emplace_back(to_double(a[i][0], file, k), to_double(a[i][1], file, k),
                         to_double(a[i][2], file, k));
    }
    return out;
}

EventKind event_kind(const json& v, const std::string& file, const std::string& key) {
    for (EventKind k : {EventKind::onset, EventKind::max_overlap, EventKind::separation})
        if (v.is_string() && v.get_ref<const std::string&>() == to_string(k)) return k;
    fail(file, key, v.dump() + " is not onset, max_overlap or separation");
}

} // namespace

json number(double x) {
    if (std::isnan(x)) return json();
    if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
    return x;
}

json episode_fields(const Episode& e) {
    return {{"onset", number(e.onset)},
            {"separation", number(e.separation)},
            {"max_overlap", number(e.max_overlap)},
            {"t_max_overlap", number(e.t_max_overlap)},
            {"impact_speed", number(e.impact_speed)},
            {"rebound_speed", number(e.rebound_speed)},
            {"restitution", number(e.restitution)}};
}

json cost_fields(const Cost& c) {
    return {{"wall_s", number(c.wall_s)},
            {"steps", c.steps},
            {"force_evals", c.force_evals},
            {"rhs_evals", c.rhs_evals},
            {"jacobian_evals", c.jacobian_evals}};
}

json encode(const Result& r) {
    const Trajectory& t = r.trajectory;
    json ts = json::array();
    for (double x : t.t)
        ts.push_back(number(x));
    json eps = json::array();
    for (const Episode& e : r.episodes) {
        json ej = episode_fields(e);
        ej["pair"] = pair_json(e.pair);
        eps.push_back(std::move(ej));
    }
    json evs = json::array();
    for (const Event& e : r.events)
        evs.push_back(
            {{"t", number(e.t)}, {"kind", to_string(e.kind)}, {"pair", pair_json(e.pair)}});
    return {{"trajectory",
             {{"dimension", t.dimension},
              {"ids", t.ids},
              {"t", ts},
              {"x", vecs(t.x)},
              {"v", vecs(t.v)}}},
            {"episodes", eps},
            {"events", evs},
            {"cost", cost_fields(r.cost)}};
}

double number_at(const json& j, const std::string& key, const std::string& file,
                 const std::string& where) {
    return to_double(at(j, key, file, where), file, where + key);
}

void read_episode_fields(const json& j, Episode& e, const std::string& file,
                         const std::string& where) {
    e.onset = number_at(j, "onset", file, where);
    e.separation = number_at(j, "separation", file, where);
    e.max_overlap = number_at(j, "max_overlap", file, where);
    e.t_max_overlap = number_at(j, "t_max_overlap", file, where);
    e.impact_speed = number_at(j, "impact_speed", file, where);
    e.rebound_speed = number_at(j, "rebound_speed", file, where);
    e.restitution = number_at(j, "restitution", file, where);
}

Cost read_cost(const json& j, const std::string& file, const std::string& where) {
    Cost c;
    c.wall_s = number_at(j, "wall_s", file, where);
    c.steps = whole_at(j, "steps", file, where);
    c.force_evals = whole_at(j, "force_evals", file, where);
    c.rhs_evals = whole_at(j, "rhs_evals", file, where);
    c.jacobian_evals = whole_at(j, "jacobian_evals", file, where);
    return c;
}

Result decode(const json& j, const std::string& file) {
    Result r;
    const json& tj = at(j, "trajectory", file, "");
    Trajectory& t = r.trajectory;
    const json& dim = at(tj, "dimension", file, "trajectory.");
    if (!dim.is_number_integer() || dim.get<int>() < 1 || dim.get<int>() > 3)
        fail(file, "trajectory.dimension", dim.dump() + " is not 1, 2 or 3");
    t.dimension = dim.get<int>();
    for (const json& id : array_at(tj, "ids", file, "trajectory.")) {
        if (!id.is_string()) fail(file, "trajectory.ids", id.dump() + " is not a string");
        t.ids.push_back(id.get<std::string>());
    }
    const json& ts = array_at(tj, "t", file, "trajectory.");
    for (std::size_t i = 0; i < ts.size(); ++i)
        t.t.push_back(to_double(ts[i], file, fmt::format("trajectory.t[{}]", i)));
    t.x = read_vecs(array_at(tj, "x", file, "trajectory."), file, "trajectory.x");
    t.v = read_vecs(array_at(tj, "v", file, "trajectory."), file, "trajectory.v");
    if (t.x.size() != t.t.size() * t.ids.size() || t.v.size() != t.x.size())
        fail(file, "trajectory",
             fmt::format("{} samples of {} bodies need {} states each in x and v; x has {}, v {}",
                         t.t.size(), t.ids.size(), t.t.size() * t.ids.size(), t.x.size(),
                         t.v.size()));
    const json& eps = array_at(j, "episodes", file, "");
    for (std::size_t i = 0; i < eps.size(); ++i) {
        const std::string where = fmt::format("episodes[{}].", i);
        Episode e;
        e.pair = read_pair(eps[i], file, where);
        read_episode_fields(eps[i], e, file, where);
        r.episodes.push_back(e);
    }
    const json& evs = array_at(j, "events", file, "");
    for (std::size_t i = 0; i < evs.size(); ++i) {
        const std::string where = fmt::format("events[{}].", i);
        Event e;
        e.t = number_at(evs[i], "t", file, where);
        e.kind = event_kind(at(evs[i], "kind", file, where), file, where + "kind");
        e.pair = read_pair(evs[i], file, where);
        r.events.push_back(e);
    }
    r.cost = read_cost(at(j, "cost", file, ""), file, "cost.");
    return r;
}

} // namespace demlab::result_json
