// A quick trade-off run on a small scene writes every documented file and
// key (docs/tradeoff.md); bad flags exit 2.
#include "common/closed_forms.hpp"
#include "support.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace fs = std::filesystem;
using demlab::test::run_demlab;
using demlab::test::source_path;

using demlab::test::slurp;

namespace {
fs::path fresh_dir(const std::string& name) {
    fs::path d = fs::temp_directory_path() / ("demlab-test-" + name);
    fs::remove_all(d);
    return d;
}

// tradeoff.csv as rows of fields, and the index of a header's column (the
// header's size when absent).
struct Csv {
    std::vector<std::string> head;
    std::vector<std::vector<std::string>> rows;
    std::size_t col(const char* name) const {
        return static_cast<std::size_t>(std::find(head.begin(), head.end(), name) - head.begin());
    }
};

Csv read_csv(const fs::path& path) {
    auto split = [](const std::string& l) {
        std::vector<std::string> f;
        std::stringstream ss(l);
        for (std::string x; std::getline(ss, x, ',');)
            f.push_back(x);
        return f;
    };
    std::istringstream in(slurp(path));
    Csv t;
    std::string line;
    if (std::getline(in, line)) t.head = split(line);
    while (std::getline(in, line))
        t.rows.push_back(split(line));
    return t;
}
} // namespace

TEST_CASE("tradeoff --quick on danby_elastic writes every documented file and key", "[tradeoff]") {
    const fs::path dir = fresh_dir("tradeoff-quick");
    const std::string cmd = "tradeoff " + source_path("data/scenes/danby_elastic.toml") + " -o " +
                            dir.string() + " --methods verlet,rk4,fe --quick --threads 2";
    auto r = run_demlab(cmd);
    INFO(r.output);
    REQUIRE(r.status == 0);
    for (const char* f : {"tradeoff.csv", "tradeoff.json", "tradeoff.png.dat", "tradeoff.png.gp",
                          "reference-cache", "reference/summary.json"})
        CHECK(fs::exists(dir / f));

    const std::string csv = slurp(dir / "tradeoff.csv");
    const std::string header = csv.substr(0, csv.find('\n'));
    for (const char* col : {"method", "dt", "steps_per_collision", "status", "measure", "error",
                            "max_position", "force_evals", "cost", "wall_s", "on_front"})
        CHECK(header.find(col) != std::string::npos);
    for (const char* bad : {",nan,", ",inf,", ",-inf,", ",nan\n"})
        CHECK(csv.find(bad) == std::string::npos);

    const auto j = nlohmann::json::parse(slurp(dir / "tradeoff.json"));
    for (const char* key :
         {"scene", "measure", "cost_measure", "collision_time_estimate", "reference", "points",
          "failed_points", "front", "front_wall", "targets", "methods", "timing"})
        CHECK(j.contains(key));
    CHECK(j["scene"] == "danby_elastic");
    CHECK(j["measure"] == "overlap"); // one elastic collision: the documented default
    CHECK(j["reference"]["cached"] == false);
    CHECK(j["reference"]["cost"].get<double>() > 0);
    REQUIRE(j["targets"].size() == 5);
    for (const auto& t : j["targets"]) {
        CHECK(t.contains("target"));
        CHECK(t.contains("best"));
        CHECK(t.contains("runner_up"));
        CHECK(t.contains("cost_ratio"));
        if (!t["best"].is_null() && !t["runner_up"].is_null())
            CHECK(t["cost_ratio"].get<double>() >= 1.0);
    }
    REQUIRE(j["methods"].size() == 3);
    for (const auto& m : j["methods"]) {
        CHECK(m.contains("first_failure_dt"));
        CHECK(m.contains("coarsest_ok_dt"));
        CHECK(m["points"].get<int>() >= 1);
    }
    // The front is ordered by cost with strictly falling error.
    const auto& front = j["front"];
    REQUIRE(front.size() >= 1);
    for (std::size_t i = 1; i < front.size(); ++i) {
        CHECK(front[i]["cost"].get<double>() >= front[i - 1]["cost"].get<double>());
        CHECK(front[i]["error"].get<double>() < front[i - 1]["error"].get<double>());
    }
    // rk4 gains accuracy as the step falls: its finest point beats its coarsest.
    double first = -1, last = -1;
    std::istringstream lines(csv);
    std::string line;
    std::getline(lines, line);
    while (std::getline(lines, line))
        if (line.rfind("rk4,", 0) == 0 && line.find(",ok,") != std::string::npos) {
            std::vector<std::string> f;
            std::stringstream ls(line);
            std::string cell;
            while (std::getline(ls, cell, ','))
                f.push_back(cell);
            const double e = std::stod(f.at(5));
            if (first < 0) first = e;
            last = e;
        }
    REQUIRE(first > 0);
    CHECK(last < first);

    // A second run reuses the cached reference.
    auto again = run_demlab(cmd);
    REQUIRE(again.status == 0);
    const auto j2 = nlohmann::json::parse(slurp(dir / "tradeoff.json"));
    CHECK(j2["reference"]["cached"] == true);
    CHECK(j2["front"].size() == j["front"].size());
    fs::remove_all(dir);
}

TEST_CASE("tradeoff: bad flags exit 2 naming the flag", "[tradeoff]") {
    const std::string scene = source_path("data/scenes/danby_elastic.toml");
    const fs::path dir = fresh_dir("tradeoff-bad");
    auto r = run_demlab("tradeoff " + scene + " -o " + dir.string() + " --methods nosuch --quick");
    CHECK(r.status == 2);
    CHECK(r.output.find("--methods") != std::string::npos);
    r = run_demlab("tradeoff " + scene + " -o " + dir.string() + " --target-error -1 --quick");
    CHECK(r.status == 2);
    CHECK(r.output.find("--target-error") != std::string::npos);
    r = run_demlab("tradeoff " + scene + " --measure speed");
    CHECK(r.status == 2);
    fs::remove_all(dir);
}

TEST_CASE("tradeoff sets the cheapest table method against the cheapest classic scheme per target",
          "[tradeoff]") {
    const fs::path dir = fresh_dir("tradeoff-table");
    const std::string cmd =
        "tradeoff " + source_path("data/scenes/zhang_whiten_1.toml") + " -o " + dir.string() +
        " --methods verlet,table-curve-strang --max-rungs 7 --repeats 1 --threads 2 "
        "--target-error 1e-2";
    auto r = run_demlab(cmd);
    INFO(r.output);
    REQUIRE(r.status == 0);
    const auto j = nlohmann::json::parse(slurp(dir / "tradeoff.json"));
    REQUIRE(j["targets"].size() == 1);
    const auto& tv = j["targets"][0]["table_vs_classic"];
    REQUIRE(tv["table"].is_object());
    REQUIRE(tv["classic"].is_object());
    CHECK(tv["table"]["method"] == "table-curve-strang");
    CHECK(tv["classic"]["method"] == "verlet");
    for (const auto* side : {"table", "classic"})
        CHECK(tv[side]["error"].get<double>() <= 1e-2);
    CHECK(tv["ratio_evals"].get<double>() ==
          Approx(tv["classic"]["cost"].get<double>() / tv["table"]["cost"].get<double>()));
    // Every ok point of each family meeting the target (tradeoff.csv) costs
    // at least as much as the one chosen.
    const Csv csv = read_csv(dir / "tradeoff.csv");
    const auto& head = csv.head;
    auto col = [&](const char* name) { return csv.col(name); };
    const std::size_t im = col("method"), is = col("status"), ie = col("error"), ic = col("cost");
    REQUIRE(ic < head.size());
    int checked = 0;
    for (const auto& f : csv.rows) {
        if (f.size() <= std::max({im, is, ie, ic}) || f[is] != "ok" || f[ie].empty()) continue;
        if (!(std::stod(f[ie]) <= 1e-2)) continue;
        const bool table = f[im].rfind("table", 0) == 0;
        CHECK(std::stod(f[ic]) >= tv[table ? "table" : "classic"]["cost"].get<double>());
        ++checked;
    }
    CHECK(checked >= 2);
}

// Issue 19, item 4: past the reference's cost the ladders go on, and
// `equal_accuracy` sets each method's cost interpolated to the target. On
// Zhang & Whiten's example 1 the table method (the curve variant with the
// gravity split: no motion table to build) reaches 1e-3 of the largest
// overlap with several times fewer evaluations than velocity Verlet
// (measured 8x with the motion table, docs/zhang-whiten-reproduction.md).
TEST_CASE("tradeoff --past-reference: the table method reaches 1e-3 on Zhang-Whiten 1 with "
          "fewer evaluations than verlet, costs interpolated to the target",
          "[tradeoff]") {
    const fs::path dir = fresh_dir("tradeoff-equal");
    const std::string cmd =
        "tradeoff " + source_path("data/scenes/zhang_whiten_1.toml") + " -o " + dir.string() +
        " --methods verlet,table-curve-strang --max-rungs 12 --repeats 1 --threads 2 "
        "--target-error 1e-3 --past-reference";
    auto r = run_demlab(cmd);
    INFO(r.output);
    REQUIRE(r.status == 0);
    const auto j = nlohmann::json::parse(slurp(dir / "tradeoff.json"));
    REQUIRE(j["equal_accuracy"].size() == 1);
    const auto& e = j["equal_accuracy"][0];
    REQUIRE(e["table_by_evals"].is_object());
    REQUIRE(e["classic_by_evals"].is_object());
    CHECK(e["table_by_evals"]["method"] == "table-curve-strang");
    CHECK(e["classic_by_evals"]["method"] == "verlet");
    const double ratio = e["ratio_evals"].get<double>();
    CHECK(ratio == Approx(e["classic_by_evals"]["cost"].get<double>() /
                          e["table_by_evals"]["cost"].get<double>()));
    CHECK(ratio > 4);
    // each interpolated cost lies within its bracket's measured costs
    // (tradeoff.json points: the front holds both methods' ok points only in
    // part, so read the ladder back from tradeoff.csv)
    const Csv csv = read_csv(dir / "tradeoff.csv");
    const auto& head = csv.head;
    auto col = [&](const char* name) { return csv.col(name); };
    const std::size_t im = col("method"), idt = col("dt"), ic = col("cost");
    REQUIRE(ic < head.size());
    int bracketed = 0;
    for (const auto& f : csv.rows) {
        if (f.size() <= std::max({im, idt, ic})) continue;
        for (const auto* side : {"table_by_evals", "classic_by_evals"}) {
            const auto& s = e[side];
            if (f[im] != s["method"].get<std::string>()) continue;
            const double dt = std::stod(f[idt]), cost = std::stod(f[ic]);
            if (dt == s["dt_coarse"].get<double>()) {
                CHECK(cost <= s["cost"].get<double>());
                ++bracketed;
            }
            if (dt == s["dt_fine"].get<double>()) {
                CHECK(cost >= s["cost"].get<double>());
                ++bracketed;
            }
        }
    }
    CHECK(bracketed == 4);
    fs::remove_all(dir);
}

// --measure tangential: one oblique frictional impact (data/scenes/
// oblique_friction.toml, Chung & Ooi's test-4 sphere at 20 degrees) scored
// against the frictional reference by the rebound's tangential velocity
// and spin (docs/tradeoff.md, "The tangential measure").
TEST_CASE("tradeoff --measure tangential: a frictional impact's ladder against the frictional "
          "reference",
          "[tradeoff][friction]") {
    const fs::path dir = fresh_dir("tradeoff-tangential");
    const std::string scene = source_path("data/scenes/oblique_friction.toml");
    auto r = run_demlab("tradeoff " + scene + " -o " + dir.string() +
                        " --measure tangential --methods verlet,abm4 --max-rungs 7");
    INFO(r.output);
    REQUIRE(r.status == 0);
    CHECK(r.output.find("tangential error") != std::string::npos);

    // the collision time is the reference's contact: the sphere's normal
    // motion is Hertz's (a wall's tangential force does not change it)
    const auto j = nlohmann::json::parse(slurp(dir / "tradeoff.json"));
    CHECK(j["measure"] == "tangential");
    CHECK(j["reference"]["folder"].is_null());
    const double R = 0.0025, m = 4000 * 4.0 / 3.0 * M_PI * R * R * R;
    const double vn = 3.664801221065043, k = 26748319431.24626;
    CHECK(j["collision_time"].get<double>() ==
          Approx(demlab::closed_form::power_collision_time(m, k, 1.5, vn)).epsilon(1e-4));

    const Csv t = read_csv(dir / "tradeoff.csv");
    std::vector<std::pair<double, double>> verlet; // (steps per collision, error)
    int abm4 = 0;
    for (const auto& row : t.rows) {
        if (row.at(0) == "reference") continue;
        CHECK(row.at(t.col("measure")) == "tangential");
        if (row.at(t.col("status")) != "ok") continue;
        // the error is the larger of the tangential velocity's and the spin's
        const double e = std::stod(row.at(t.col("error")));
        const double vt = std::stod(row.at(t.col("tangential_velocity")));
        const double spin = std::stod(row.at(t.col("spin")));
        CHECK(e == std::max(vt, spin));
        CHECK(std::stod(row.at(t.col("normal_velocity"))) >= 0);
        if (row.at(0) == "verlet")
            verlet.emplace_back(std::stod(row.at(t.col("steps_per_collision"))), e);
        abm4 += row.at(0) == "abm4";
    }
    CHECK(abm4 >= 3);
    REQUIRE(verlet.size() == 7); // 2 ... 128 steps per collision
    // verlet converges: from 16 to 128 steps per collision by more than a
    // first-order fall (8; measured 43), to below 1e-4 of the impact speed
    CHECK(verlet[3].first == Approx(16).epsilon(0.01));
    CHECK(verlet[3].second / verlet[6].second > 16);
    CHECK(verlet[6].second < 1e-4);
    fs::remove_all(dir);

    // a frictionless scene, and a frictional one that is not one impact:
    // exit 2 naming --measure, before any folder is made
    for (const auto& [bad, why] :
         {std::pair{source_path("data/scenes/danby_elastic.toml"), "no contact has friction"},
          {source_path("tests/data/many/box27.toml"), "no contact has friction"},
          {source_path("data/scenes/pile.toml"), "contact rules, not one"}}) {
        auto b = run_demlab("tradeoff " + bad + " -o " + dir.string() + " --measure tangential");
        INFO(b.output);
        CHECK(b.status == 2);
        CHECK(b.output.find("--measure tangential") != std::string::npos);
        CHECK(b.output.find(why) != std::string::npos);
        CHECK_FALSE(fs::exists(dir));
    }
}
