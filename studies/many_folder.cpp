// Many-body folders read back (many_folder.hpp).
#include "studies/many_folder.hpp"

#include "common/errors.hpp"
#include "dem/read_result.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>

namespace demlab::studies {
namespace fs = std::filesystem;
namespace {

std::vector<std::string> split(const std::string& line) {
    std::vector<std::string> f;
    std::string cur;
    std::istringstream ss(line);
    while (std::getline(ss, cur, ','))
        f.push_back(cur);
    if (!line.empty() && line.back() == ',') f.emplace_back();
    return f;
}

// The rows of a CSV file with the header; InputError naming the file.
std::vector<std::vector<std::string>> rows_of(const fs::path& file, std::string& header,
                                              const std::string& missing) {
    std::ifstream in(file);
    if (!in) throw InputError(fmt::format("{}: cannot read ({})", file.string(), missing));
    if (!std::getline(in, header))
        throw InputError(fmt::format("{}: empty (expected a header line)", file.string()));
    std::vector<std::vector<std::string>> rows;
    std::string line;
    while (std::getline(in, line))
        if (!line.empty()) rows.push_back(split(line));
    return rows;
}

double number(const std::string& text, const fs::path& file, std::size_t row,
              const std::string& column) {
    if (text.empty()) return nan;
    try {
        std::size_t used = 0;
        const double v = std::stod(text, &used);
        if (used == text.size()) return v;
    } catch (const std::exception&) {
    }
    throw InputError(fmt::format("{}:{}: column {} (\"{}\"): expected a number", file.string(),
                                 row + 2, column, text));
}

ManySeries read_energy(const fs::path& file) {
    std::string head;
    const auto rows = rows_of(file, head, "expected the energy.csv of a many-body output");
    const std::vector<std::string> names = split(head);
    std::map<std::string, std::size_t> col;
    for (std::size_t k = 0; k < names.size(); ++k)
        col[names[k]] = k;
    for (const char* need : {"t", "kinetic", "dissipated"})
        if (!col.count(need))
            throw InputError(
                fmt::format("{}: header \"{}\" has no column '{}'", file.string(), head, need));
    ManySeries s;
    for (std::size_t r = 0; r < rows.size(); ++r) {
        if (rows[r].size() != names.size())
            throw InputError(fmt::format("{}:{}: {} fields, expected {}", file.string(), r + 2,
                                         rows[r].size(), names.size()));
        auto at = [&](const char* c) { return number(rows[r][col[c]], file, r, c); };
        s.t.push_back(at("t"));
        s.kinetic.push_back(at("kinetic"));
        s.dissipated.push_back(at("dissipated"));
        s.contacts.push_back(col.count("contacts") ? at("contacts") : 0.0);
    }
    return s;
}

std::vector<Episode> read_episodes(const fs::path& file, const Scene& scene) {
    std::string head;
    const auto rows = rows_of(file, head,
                              "expected the episodes.csv that `demlab reference` and `demlab run` "
                              "write for many-body scenes; solve the reference again");
    const std::string want =
        "a,b,onset,separation,max_overlap,t_max_overlap,impact_speed,rebound_speed,restitution";
    if (head != want)
        throw InputError(
            fmt::format("{}: header \"{}\" (expected \"{}\")", file.string(), head, want));
    std::map<std::string, int> body, wall;
    for (std::size_t i = 0; i < scene.bodies.size(); ++i)
        body[scene.bodies[i].id] = static_cast<int>(i);
    for (std::size_t i = 0; i < scene.walls.size(); ++i)
        wall[scene.walls[i].id] = static_cast<int>(i);
    const std::vector<std::string> cols = split(want);
    std::vector<Episode> eps;
    for (std::size_t r = 0; r < rows.size(); ++r) {
        const auto& f = rows[r];
        if (f.size() != cols.size())
            throw InputError(fmt::format("{}:{}: {} fields, expected {}", file.string(), r + 2,
                                         f.size(), cols.size()));
        Episode e;
        const auto a = body.find(f[0]);
        const auto b = body.find(f[1]);
        const auto w = wall.find(f[1]);
        if (a == body.end() || (b == body.end() && w == wall.end()))
            throw InputError(fmt::format("{}:{}: pair {}-{} is not of bodies (and walls) of {}",
                                         file.string(), r + 2, f[0], f[1], scene.source));
        e.pair = b != body.end() ? PairKey{a->second, b->second, false}
                                 : PairKey{a->second, w->second, true};
        double* out[] = {&e.onset,        &e.separation,    &e.max_overlap, &e.t_max_overlap,
                         &e.impact_speed, &e.rebound_speed, &e.restitution};
        for (std::size_t k = 2; k < cols.size(); ++k)
            *out[k - 2] = number(f[k], file, r, cols[k]);
        eps.push_back(e);
    }
    return eps;
}

} // namespace

std::string episodes_csv(const Scene& scene, const std::vector<Episode>& eps) {
    std::string s =
        "a,b,onset,separation,max_overlap,t_max_overlap,impact_speed,rebound_speed,restitution\n";
    auto num = [](double x) { return std::isfinite(x) ? fmt::format("{}", x) : std::string(); };
    for (const Episode& e : eps)
        fmt::format_to(std::back_inserter(s), "{},{},{},{},{},{},{},{},{}\n", scene.id_a(e.pair),
                       scene.id_b(e.pair), num(e.onset), num(e.separation), num(e.max_overlap),
                       num(e.t_max_overlap), num(e.impact_speed), num(e.rebound_speed),
                       num(e.restitution));
    return s;
}

ManyFolder read_many_folder(const std::string& dir, const Scene& scene) {
    ManyFolder f;
    f.summary = dem::read_summary(dir);
    const std::string sfile = (fs::path(dir) / "summary.json").string();
    const auto& sc = f.summary.contains("scene") ? f.summary["scene"] : nlohmann::json();
    if (sc.contains("hash") && sc["hash"].is_string() &&
        sc["hash"].get<std::string>() != scene.hash)
        throw InputError(fmt::format(
            "{}: written for another scene (or another version of it: hash {}, {} has {}); "
            "solve the reference of this scene with `demlab reference {}`",
            sfile, sc["hash"].get<std::string>(), scene.source, scene.hash, scene.source));
    if (!f.summary.contains("bodies") || !f.summary["bodies"].is_number_integer() ||
        f.summary["bodies"].get<std::size_t>() != scene.bodies.size())
        throw InputError(fmt::format("{}: expected \"bodies\": {} (a many-body output of {})",
                                     sfile, scene.bodies.size(), scene.source));
    const fs::path traj = fs::path(dir) / "trajectory.csv";
    if (!fs::exists(traj))
        throw InputError(fmt::format(
            "{}: missing; many-body folders have one up to 64 bodies, above that only with "
            "`--trajectory csv` (`demlab reference {} --trajectory csv -o {}`)",
            traj.string(), scene.source, dir));
    f.record.result.trajectory = dem::read_trajectory(traj.string(), scene);
    f.record.result.episodes = read_episodes(fs::path(dir) / "episodes.csv", scene);
    f.record.energy = read_energy(fs::path(dir) / "energy.csv");
    if (f.summary.contains("cost") && f.summary["cost"].is_object()) {
        const auto& c = f.summary["cost"];
        auto get = [&](const char* k) {
            return c.contains(k) && c[k].is_number() ? c[k].get<double>() : 0.0;
        };
        f.record.result.cost.wall_s = get("wall_s");
        f.record.result.cost.steps = static_cast<long>(get("steps"));
        f.record.result.cost.rhs_evals = static_cast<long>(get("rhs_evals"));
        f.record.result.cost.force_evals = static_cast<long>(get("force_evals"));
    }
    return f;
}

} // namespace demlab::studies
