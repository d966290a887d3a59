#include "studies/danby_golden.hpp"

#include "common/errors.hpp"

#include <fmt/core.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace demlab::studies::danby {
namespace {

std::string key(const std::string& method, const std::string& kind, double nfm) {
    return fmt::format("{} {} N_FM={}", method, kind, nfm);
}

bool within(double now, double golden, const GoldenTolerance& t) {
    if (!std::isfinite(now) || !std::isfinite(golden))
        return std::isfinite(now) == std::isfinite(golden);
    return std::abs(now - golden) <= std::max(t.relative * std::abs(golden), t.absolute);
}

nlohmann::json jnum(double x) {
    return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json();
}
double from(const nlohmann::json& j) {
    return j.is_number() ? j.get<double>() : nan;
}

} // namespace

SweepResult run_golden(const SweepOptions& opt) {
    SweepResult r;
    r.sweep = Sweep::dt;
    r.cases = standard_cases(opt);
    for (const auto& m : resolve_methods(opt.methods))
        for (std::size_t c = 0; c < r.cases.size(); ++c)
            for (double nfm : {0.0, 0.5}) {
                Point p;
                p.method = m;
                p.nominal_order = dem::find_scheme(m)->order;
                p.case_index = static_cast<int>(c);
                p.a = golden_resolution;
                p.nfm = nfm;
                r.points.push_back(p);
            }
    run_points(r, opt);
    return r;
}

nlohmann::json golden_json(const SweepResult& r, const GoldenTolerance& tol) {
    nlohmann::json j;
    j["description"] =
        "Danby (2013) binary collision: error of every classic scheme at resolution a = 50 "
        "(dt = t_c/50), elastic Hertz and damped Kuwabara-Kono (e = 0.8), N_FM = 0 and 0.5. "
        "epsilon = (x_max,num - x_max,exact)/delta_max; restitution_error = e_num - e_exact.";
    j["regenerate"] = "demlab study danby --write-golden data/golden/danby_a50.json";
    j["resolution"] = golden_resolution;
    j["tolerance"] = {{"relative", tol.relative},
                      {"absolute", tol.absolute},
                      {"band", "|now - golden| <= max(relative * |golden|, absolute)"},
                      {"why", "docs/danby-reproduction.md, section 'Accuracy regression'"}};
    j["points"] = nlohmann::json::array();
    for (const Point& p : r.points) {
        const Case& c = r.cases[p.case_index];
        j["points"].push_back({{"scheme", p.method},
                               {"case", c.collision.kind()},
                               {"n_fm", p.nfm},
                               {"epsilon", jnum(p.ok() ? p.epsilon : nan)},
                               {"restitution_error", jnum(p.ok() ? p.restitution_error : nan)},
                               {"status", p.ok() ? "ok" : "failed: " + p.outcome.message}});
    }
    return j;
}

std::vector<std::string> check_golden(const nlohmann::json& golden, const SweepResult& r) {
    std::vector<std::string> bad;
    GoldenTolerance tol;
    try {
        tol.relative = golden.at("tolerance").at("relative").get<double>();
        tol.absolute = golden.at("tolerance").at("absolute").get<double>();
    } catch (const nlohmann::json::exception&) {
        return {"golden file has no tolerance.relative / tolerance.absolute"};
    }
    std::map<std::string, const nlohmann::json*> stored;
    for (const auto& g : golden.at("points"))
        stored[key(g.at("scheme").get<std::string>(), g.at("case").get<std::string>(),
                   g.at("n_fm").get<double>())] = &g;
    std::set<std::string> seen, methods;
    for (const Point& p : r.points) {
        const std::string k = key(p.method, r.cases[p.case_index].collision.kind(), p.nfm);
        methods.insert(p.method);
        seen.insert(k);
        auto it = stored.find(k);
        if (it == stored.end()) {
            bad.push_back(k + ": not in the golden file (regenerate it)");
            continue;
        }
        const double eps = p.ok() ? p.epsilon : nan;
        const double de = p.ok() ? p.restitution_error : nan;
        const double g_eps = from(it->second->at("epsilon"));
        const double g_de = from(it->second->at("restitution_error"));
        if (!within(eps, g_eps, tol))
            bad.push_back(fmt::format("{}: epsilon {:.10g}, golden {:.10g}{}", k, eps, g_eps,
                                      p.ok() ? "" : " (" + p.outcome.message + ")"));
        if (!within(de, g_de, tol))
            bad.push_back(
                fmt::format("{}: restitution error {:.10g}, golden {:.10g}", k, de, g_de));
    }
    for (const auto& [k, g] : stored) {
        if (seen.count(k)) continue;
        const std::string m = g->at("scheme").get<std::string>();
        if (!dem::find_scheme(m))
            bad.push_back(k + ": in the golden file but the engine has no such scheme");
        else if (methods.count(m))
            bad.push_back(k + ": in the golden file but not computed");
    }
    return bad;
}

nlohmann::json read_golden(const std::string& path) {
    if (std::filesystem::is_directory(path))
        throw InputError(fmt::format(
            "{}: is a folder; expected a golden file (JSON) written by --write-golden", path));
    std::ifstream in(path);
    if (!in) throw InputError(fmt::format("{}: cannot read the golden file", path));
    std::stringstream ss;
    ss << in.rdbuf();
    try {
        return nlohmann::json::parse(ss.str());
    } catch (const nlohmann::json::exception& e) {
        throw InputError(fmt::format("{}: not valid JSON: {}", path, e.what()));
    }
}

} // namespace demlab::studies::danby
