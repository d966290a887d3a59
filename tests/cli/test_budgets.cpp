// Resource budgets and blow-ups that stay finite (docs/robustness.md
// "Resource budgets and blow-ups"): counts derived from user numbers are
// refused before anything is allocated (exit 2, naming the flag or scene
// key, the count and the estimate), and a run whose energy or rebound
// exceeds what a passive law allows is a numerical failure (exit 3) that
// `regress record` does not record.
#include "bad_input.hpp"

#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

using demlab::test::BadInput;
using demlab::test::expect_bad_input;
using demlab::test::fresh_path;
using demlab::test::run_demlab;
using demlab::test::slurp;
using demlab::test::source_path;

namespace {

// danby_elastic with one line replaced (a scene of the test's own).
std::string danby_with(const std::string& tag, const std::string& from, const std::string& to) {
    std::string text = slurp(source_path("data/scenes/danby_elastic.toml"));
    const auto at = text.find(from);
    REQUIRE(at != std::string::npos);
    text.replace(at, from.size(), to);
    const std::string path = fresh_path(tag) + ".toml";
    std::ofstream(path) << text;
    return path;
}

// A ball of mass 1e-300 kg against a Hertz wall: every step is coarse.
std::string feather_scene() {
    return danby_with("feather", "density = 1000.0", "mass = 1e-300");
}

} // namespace

TEST_CASE("budgets: step counts past the budget or a long are refused, naming the flag") {
    const double end_time = 2.929092899128e-3; // danby_elastic
    const auto count = [&](double dt) {
        return std::to_string(static_cast<long long>(std::ceil(end_time / dt - 1e-9)));
    };
    expect_bad_input({
        {"run {scene} -o {out} --method verlet --dt 1e-19",
         {"--dt", "--max-steps", count(1e-19), "step budget", "estimated"}},
        {"run {scene} -o {out} --method verlet --dt 1e-5 --max-steps 100",
         {"--dt", "--max-steps", count(1e-5), "step budget of 100"}},
        {"run {scene} -o {out} --method verlet --dt 1e-300",
         {"--dt", "not a count"}}, // 3e297 steps: past any 64-bit count
        {"run {scene} -o {out} --method verlet --dt 1e-5 --max-steps 0",
         {"--max-steps", "expected a count", "got 0"}},
        {"run {scene} -o {out} --method verlet --dt 1e-5 --max-steps nan", {"--max-steps", "nan"}},
        {"regress record {scene} --method verlet --dt 1e-19 -o {out} --no-cache",
         {"--dt", count(1e-19), "step budget"}},
    });
}

TEST_CASE("budgets: sample counts past the memory budget are refused at once") {
    const std::string tiny =
        danby_with("tiny-sample", "\nsample_interval = 1e-5\n", "\nsample_interval = 1e-12\n");
    const auto t0 = std::chrono::steady_clock::now();
    expect_bad_input(
        {
            {"run {scene} -o {out} --method verlet --dt 1e-5 --sample 1e-30",
             {"--sample 1e-30 s", "samples", "GB", "memory budget", "--max-memory"}},
            {"run {tiny} -o {out} --method verlet --dt 1e-5",
             {"{tiny}", "sample_interval = 1e-12 s", "GB", "memory budget"}},
            {"run {scene} -o {out} --method verlet --dt 1e-5 --sample 1e-7 --max-memory 1e-6",
             {"--sample 1e-07 s", "29292 samples", "memory budget of 1e-06 GB", "--max-memory"}},
            {"run {scene} -o {out} --method verlet --dt 1e-5 --max-memory -1",
             {"--max-memory", "-1"}},
            {"reference {scene} -o {out} --sample 1e-30", {"--sample 1e-30 s", "memory budget"}},
            {"reference {tiny} -o {out}", {"sample_interval = 1e-12 s", "memory budget"}},
        },
        {{"{tiny}", tiny}});
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    CHECK(s < 30); // refused before any sample is stored (no 2 GB, no bad_alloc)
    std::filesystem::remove(tiny);
}

TEST_CASE("budgets: a flag given as 0 is refused where 0 has no meaning") {
    expect_bad_input({
        {"run {scene} -o {out} --method verlet --dt 1e-5 --sample 0", {"--sample", "> 0", "got 0"}},
        {"reference {scene} -o {out} --sample 0", {"--sample", "> 0", "got 0"}},
        {"study danby --sweep dt --quick --points 0 -o {out}", {"--points", ">= 1", "got 0"}},
        {"tradeoff {scene} -o {out} --repeats 0", {"--repeats", ">= 1", "at most 1000", "got 0"}},
    });
}

TEST_CASE("budgets: study point counts past the budget are refused before any run") {
    expect_bad_input({
        {"study danby --sweep dt --points 200000 -o {out}", {"--points", "study budget"}},
        // 2 methods x 2 cases x 100000 N_FM values: 400000 points
        {"study danby --sweep nfm --points 100000 --methods fe,se -o {out}",
         {"400000 sweep points", "study budget of 100000"}},
        {"study danby --sweep dt --free-steps 2000000000 -o {out}",
         {"--free-steps", "1 to 1000000", "2000000000"}},
        {"tradeoff {scene} -o {out} --repeats 100000", {"--repeats", "100000"}},
    });
}

TEST_CASE("blow-ups: a feather-weight ball's finite blow-up is a numerical failure") {
    const std::string scene = feather_scene();
    const std::string out = fresh_path("feather-out");
    const auto r = run_demlab("run " + scene + " --method verlet --dt 1e-5 -o " + out);
    INFO(r.output);
    CHECK(r.status == 3);
    CHECK(r.output.find("blow-up") != std::string::npos);
    CHECK(r.output.find("t = ") != std::string::npos);
    CHECK((r.output.find("body p") != std::string::npos ||
           r.output.find("contact p-q") != std::string::npos)); // the bodies
    CHECK_FALSE(std::filesystem::exists(std::filesystem::path(out) / "summary.json"));
    std::filesystem::remove_all(out);
    std::filesystem::remove(scene);
}

TEST_CASE("blow-ups: regress record refuses a run that blows up") {
    // fe at two steps per collision gains energy without bound.
    const std::string out = fresh_path("record-out") + ".json";
    const auto r = run_demlab("regress record " + source_path("data/scenes/danby_elastic.toml") +
                              " --method fe --dt 1.3e-3 --no-cache -o " + out);
    INFO(r.output);
    CHECK(r.status == 3);
    CHECK(r.output.find("not recorded") != std::string::npos);
    CHECK(r.output.find("blow-up") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(out));
}
