// `demlab run MANYSCENE --reference DIR` (cli/run_many_score.cpp,
// common/score_many.hpp) on the 8-sphere gas of tests/data/many: scored
// against its own reference the errors are small and shrink at verlet's
// order with dt, every episode is matched, and the folder keeps the
// contract; a reference missing one episode leaves exactly one run episode
// unmatched; a reference of another scene, a step whose samples miss the
// reference's and a folder without trajectory.csv exit 2 naming what is
// wrong.
#include "../support.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

namespace fs = std::filesystem;
using demlab::test::run_demlab;
using demlab::test::slurp;
using demlab::test::source_path;

namespace {

std::string fresh_dir(const std::string& tag) {
    fs::path p = fs::temp_directory_path() /
                 ("demlab-test-many-score-" + tag + "-" + std::to_string(::getpid()));
    fs::remove_all(p);
    return p.string();
}

int check_output(const std::string& dir) {
    const fs::path tool = fs::path(DEMLAB_SOURCE_DIR) / ".." / "shared" / "tools" / "check-output";
    if (!fs::exists(tool)) return 0;
    return std::system(
        ("python3 " + tool.string() + " " + dir + " --kind run > /dev/null").c_str());
}

const std::string gas = source_path("tests/data/many/score_gas8.toml");
constexpr double sample = 0.000339703; // the scene's sample_interval

// The reference of the gas, solved once per process.
const std::string& reference_dir() {
    static const std::string dir = [] {
        const std::string d = fresh_dir("reference");
        const auto r = run_demlab("reference " + gas + " -o " + d);
        INFO(r.output);
        REQUIRE(r.status == 0);
        return d;
    }();
    return dir;
}

std::string fmt_run(const std::string& ref, int steps_per_sample, const std::string& out) {
    char dt[64];
    std::snprintf(dt, sizeof dt, "%.17g", sample / steps_per_sample);
    return "run " + gas + " --method verlet --dt " + dt + " -o " + out + " --reference " + ref;
}

// check: also shared/tools/check-output on the folder (a python start, ~0.3 s)
nlohmann::json scored_run(const std::string& ref, int steps_per_sample, const std::string& tag,
                          bool check = false) {
    const std::string out = fresh_dir(tag);
    const auto r = run_demlab(fmt_run(ref, steps_per_sample, out));
    INFO(r.output);
    REQUIRE(r.status == 0);
    if (check) CHECK(check_output(out) == 0);
    for (const char* f : {"error.csv", "episodes.csv", "summary.json"})
        CHECK(fs::exists(fs::path(out) / f));
    auto j = nlohmann::json::parse(slurp(out + "/summary.json"));
    j["csv"] = slurp(out + "/error.csv");
    fs::remove_all(out);
    return j;
}

} // namespace

TEST_CASE("many-body score: a run against its own reference has small errors that shrink at "
          "verlet's order") {
    const nlohmann::json a = scored_run(reference_dir(), 100, "coarse", true)["error"];
    const nlohmann::json b = scored_run(reference_dir(), 200, "fine")["error"];
    const double scale = a["against_time"]["overlap_scale"].get<double>();
    INFO(a.dump(1));
    // every episode of the reference matched, none left over on either side
    for (const auto& e : {a, b}) {
        CHECK(e["episodes"]["matched"].get<int>() == e["episodes_reference"].get<int>());
        CHECK(e["episodes"]["matched"].get<int>() > 10);
        CHECK(e["episodes"]["unmatched_run"] == 0);
        CHECK(e["episodes"]["unmatched_reference"] == 0);
        CHECK(e["against_time"]["common_samples"] == e["against_time"]["reference_samples"]);
    }
    // small: below a tenth of the overlap scale at 100 steps per sample
    CHECK(a["max_position"].get<double>() < 0.1 * scale);
    // second order: halving dt divides the errors by about 4
    const double rp = a["max_position"].get<double>() / b["max_position"].get<double>();
    const double rk = a["observables"]["kinetic_rel"].get<double>() /
                      b["observables"]["kinetic_rel"].get<double>();
    const double ro = a["episodes"]["max_overlap_rel"]["median"].get<double>() /
                      b["episodes"]["max_overlap_rel"]["median"].get<double>();
    CHECK(rp > 3);
    CHECK(rp < 8);
    CHECK(rk > 3);
    CHECK(ro > 3);
    // the error grows (a positive rate over the fitted range) and error.csv has every time
    CHECK(a["against_time"]["growth_rate"].get<double>() > 0);
    CHECK(a["against_time"]["growth_fit"]["points"].get<int>() >= 3);
}

TEST_CASE("many-body score: a reference missing one episode leaves one run episode unmatched") {
    const std::string ref = fresh_dir("missing-episode");
    fs::copy(reference_dir(), ref);
    // drop the third episode of the reference's episodes.csv
    std::string text = slurp(ref + "/episodes.csv"), out;
    std::size_t line = 0, pos = 0;
    while (pos < text.size()) {
        const std::size_t end = text.find('\n', pos);
        if (line++ != 3) out += text.substr(pos, end - pos + 1);
        pos = end + 1;
    }
    std::ofstream(ref + "/episodes.csv", std::ios::trunc) << out;
    const nlohmann::json e = scored_run(ref, 100, "missing")["error"];
    CHECK(e["episodes"]["unmatched_run"] == 1);
    CHECK(e["episodes"]["unmatched_reference"] == 0);
    CHECK(e["episodes"]["matched"].get<int>() == e["episodes_reference"].get<int>());
    fs::remove_all(ref);
}

TEST_CASE("many-body score: a reference folder that does not fit exits 2 naming why") {
    // another scene: the same gas with another seed
    const std::string other = fresh_dir("other-scene");
    fs::create_directories(other);
    std::string scene = slurp(gas);
    scene.replace(scene.find("seed = 7"), 8, "seed = 8");
    const std::string other_scene = other + "/gas8.toml";
    std::ofstream(other_scene) << scene;
    const std::string out = fresh_dir("refused");
    auto r = run_demlab("run " + other_scene + " --method verlet --dt 3.39703e-06 -o " + out +
                        " --reference " + reference_dir());
    CHECK(r.status == 2);
    CHECK(r.output.find("written for another scene") != std::string::npos);
    CHECK(r.output.find("summary.json") != std::string::npos);
    // a step whose samples are not the reference's
    r = run_demlab("run " + gas + " --method verlet --dt 3e-06 -o " + out + " --reference " +
                   reference_dir());
    CHECK(r.status == 2);
    CHECK(r.output.find("--dt 3e-06") != std::string::npos);
    CHECK(r.output.find("divides") != std::string::npos);
    // no trajectory.csv
    const std::string bare = other + "/bare";
    fs::copy(reference_dir(), bare);
    fs::remove(bare + "/trajectory.csv");
    r = run_demlab("run " + gas + " --method verlet --dt 3.39703e-06 -o " + out + " --reference " +
                   bare);
    CHECK(r.status == 2);
    CHECK(r.output.find("trajectory.csv") != std::string::npos);
    CHECK(r.output.find("--trajectory csv") != std::string::npos);
    CHECK_FALSE(fs::exists(out));
    fs::remove_all(other);
}
