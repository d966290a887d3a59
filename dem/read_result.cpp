// Reading an output folder back into a Result (read_result.hpp).
#include "dem/read_result.hpp"

#include "common/errors.hpp"
#include "common/result_json.hpp"

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace demlab::dem {
namespace fs = std::filesystem;
namespace {

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    if (!in)
        throw InputError(fmt::format("{}: cannot read (expected a solver output folder with "
                                     "trajectory.csv and summary.json)",
                                     p.string()));
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

std::vector<std::string> split(const std::string& line) {
    std::vector<std::string> f;
    std::string cur;
    std::istringstream ss(line);
    while (std::getline(ss, cur, ','))
        f.push_back(cur);
    return f;
}

} // namespace

Trajectory read_trajectory(const std::string& path, const Scene& scene) {
    const fs::path file(path);
    std::istringstream in(slurp(file));
    std::string line;
    if (!std::getline(in, line))
        throw InputError(fmt::format("{}: empty (expected a header line)", file.string()));
    const std::vector<std::string> header = split(line);
    const int d = scene.dimension;
    const char* axes[] = {"x", "y", "z"};
    std::vector<std::string> expected{"t"};
    for (const auto& b : scene.bodies) {
        for (int k = 0; k < d; ++k)
            expected.push_back(b.id + "." + axes[k]);
        for (int k = 0; k < d; ++k)
            expected.push_back(b.id + ".v" + axes[k]);
    }
    if (header != expected) {
        std::string want;
        for (const auto& e : expected)
            want += (want.empty() ? "" : ",") + e;
        throw InputError(fmt::format("{}: header \"{}\" does not match the scene's bodies "
                                     "(expected \"{}\")",
                                     file.string(), line, want));
    }
    Trajectory tr;
    tr.dimension = d;
    for (const auto& b : scene.bodies)
        tr.ids.push_back(b.id);
    std::vector<Vec3> xs(scene.bodies.size()), vs(scene.bodies.size());
    long row = 1;
    while (std::getline(in, line)) {
        ++row;
        if (line.empty()) continue;
        const std::vector<std::string> f = split(line);
        if (f.size() != expected.size())
            throw InputError(fmt::format("{}:{}: {} fields, expected {}", file.string(), row,
                                         f.size(), expected.size()));
        std::vector<double> v(f.size());
        for (std::size_t i = 0; i < f.size(); ++i) {
            try {
                std::size_t used = 0;
                v[i] = std::stod(f[i], &used);
                if (used != f[i].size()) throw std::invalid_argument(f[i]);
            } catch (const std::exception&) {
                throw InputError(fmt::format("{}:{}: column {} (\"{}\"): expected a number",
                                             file.string(), row, expected[i], f[i]));
            }
        }
        std::size_t c = 1;
        for (std::size_t b = 0; b < scene.bodies.size(); ++b) {
            xs[b] = vs[b] = Vec3::Zero();
            for (int k = 0; k < d; ++k)
                xs[b][k] = v[c++];
            for (int k = 0; k < d; ++k)
                vs[b][k] = v[c++];
        }
        tr.push(v[0], xs, vs);
    }
    return tr;
}

namespace {

// The declared contact between the bodies (or body and wall) with these ids.
int contact_of(const Scene& scene, const std::string& a, const std::string& b) {
    for (std::size_t i = 0; i < scene.contacts.size(); ++i) {
        const PairKey k = scene.contacts[i].key();
        const std::string& ia = scene.id_a(k);
        const std::string& ib = scene.id_b(k);
        if ((ia == a && ib == b) || (ia == b && ib == a)) return static_cast<int>(i);
    }
    return -1;
}

} // namespace

nlohmann::json read_summary(const std::string& dir) {
    const fs::path file = fs::path(dir) / "summary.json";
    try {
        return nlohmann::json::parse(slurp(file));
    } catch (const nlohmann::json::exception& e) {
        throw InputError(fmt::format("{}: not valid JSON ({})", file.string(), e.what()));
    }
}

Result read_result(const std::string& dir, const Scene& scene) {
    const nlohmann::json summary = read_summary(dir);
    const std::string sfile = (fs::path(dir) / "summary.json").string();
    if (summary.contains("scene") && summary["scene"].contains("hash") && !scene.hash.empty()) {
        const auto& h = summary["scene"]["hash"];
        if (h.is_string() && h.get<std::string>() != scene.hash)
            throw InputError(fmt::format("{}: written for another version of the scene (hash {}, "
                                         "{} has {}); recompute the reference",
                                         sfile, h.get<std::string>(), scene.source, scene.hash));
    }
    Result r;
    r.trajectory = read_trajectory((fs::path(dir) / "trajectory.csv").string(), scene);
    if (!summary.contains("contacts") || !summary["contacts"].is_array())
        throw InputError(fmt::format("{}: expected a \"contacts\" array", sfile));
    const auto& contacts = summary["contacts"];
    for (std::size_t i = 0; i < contacts.size(); ++i) {
        const auto& c = contacts[i];
        const std::string where = fmt::format("contacts[{}].", i);
        std::vector<std::string> pair;
        try {
            pair = c.at("pair").get<std::vector<std::string>>();
        } catch (const nlohmann::json::exception& e) {
            throw InputError(
                fmt::format("{}: key '{}pair': expected [a, b] ({})", sfile, where, e.what()));
        }
        const int idx = pair.size() == 2 ? contact_of(scene, pair[0], pair[1]) : -1;
        if (idx < 0)
            throw InputError(fmt::format("{}: contact pair {} is not a contact of {}", sfile,
                                         c.at("pair").dump(), scene.source));
        Episode e;
        e.pair = scene.contacts[static_cast<std::size_t>(idx)].key();
        result_json::read_episode_fields(c, e, sfile, where); // the Result codec's keys
        r.episodes.push_back(e);
    }
    if (summary.contains("cost") && summary["cost"].is_object()) {
        // the contract names only some of the cost keys: the others default to 0
        const auto& c = summary["cost"];
        auto count = [&](const char* key) {
            return c.contains(key) && c[key].is_number_integer() ? c[key].get<long>() : 0L;
        };
        r.cost.wall_s =
            c.contains("wall_s") ? result_json::number_at(c, "wall_s", sfile, "cost.") : 0.0;
        r.cost.steps = count("steps");
        r.cost.force_evals = count("force_evals");
        r.cost.rhs_evals = count("rhs_evals");
        r.cost.jacobian_evals = count("jacobian_evals");
    }
    return r;
}

} // namespace demlab::dem
