// `demlab reference` on many-body scenes (cli/reference_many.cpp): the files
// the many-body engine writes (trajectory.csv and events.csv up to 64
// bodies, energy.csv, summary.json with "bodies" and "contact_statistics",
// no "contacts" above 64 bodies), checked by shared/tools/check-output when
// it is there; and the flags it refuses on such scenes.
#include "../support.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <unistd.h>
#include <vector>

namespace fs = std::filesystem;
using demlab::test::run_demlab;
using demlab::test::source_path;

namespace {
std::string fresh_dir(const std::string& tag) {
    fs::path p = fs::temp_directory_path() /
                 ("demlab-test-many-reference-" + tag + "-" + std::to_string(::getpid()));
    fs::remove_all(p);
    return p.string();
}
// shared/tools/check-output beside the repository, when it is there (0: kept).
int check_output(const std::string& dir) {
    const fs::path tool = fs::path(DEMLAB_SOURCE_DIR) / ".." / "shared" / "tools" / "check-output";
    if (!fs::exists(tool)) return 0;
    return std::system(("python3 " + tool.string() + " " + dir + " > /dev/null").c_str());
}
} // namespace

TEST_CASE("demlab reference on a many-body scene writes the many-body files") {
    SECTION("27 bodies: every episode, trajectory and events") {
        const std::string dir = fresh_dir("box27");
        const auto r =
            run_demlab("reference " + source_path("tests/data/many/box27.toml") + " -o " + dir);
        INFO(r.output);
        REQUIRE(r.status == 0);
        for (const char* f : {"trajectory.csv", "events.csv", "energy.csv", "summary.json"})
            CHECK(fs::exists(fs::path(dir) / f));
        const auto j = nlohmann::json::parse(demlab::test::slurp(dir + "/summary.json"));
        CHECK(j["bodies"] == 27);
        CHECK(j["contacts"].size() > 100);
        CHECK(j["contact_statistics"]["count"].get<long>() +
                  j["contact_statistics"]["open_at_end"].get<long>() ==
              static_cast<long>(j["contacts"].size()));
        CHECK(demlab::test::slurp(dir + "/energy.csv")
                  .rfind("t,kinetic,gravity,elastic,dissipated,contacts\n", 0) == 0);
        CHECK(check_output(dir) == 0);
        fs::remove_all(dir);
    }
    SECTION("80 bodies: contact statistics, no trajectory") {
        const std::string dir = fresh_dir("gas80");
        const auto r =
            run_demlab("reference " + source_path("tests/data/many/small_gas.toml") + " -o " + dir);
        INFO(r.output);
        REQUIRE(r.status == 0);
        CHECK_FALSE(fs::exists(fs::path(dir) / "trajectory.csv"));
        const auto j = nlohmann::json::parse(demlab::test::slurp(dir + "/summary.json"));
        CHECK(j["bodies"] == 80);
        CHECK_FALSE(j.contains("contacts"));
        CHECK(j["contact_statistics"]["count"].get<long>() > 10);
        CHECK(check_output(dir) == 0);
        fs::remove_all(dir);
    }
}

TEST_CASE("demlab reference refuses on a many-body scene what it cannot do and names the flag") {
    const std::string gas = source_path("tests/data/many/small_gas.toml");
    const std::string dir = fresh_dir("bad");
    struct Case {
        std::string args, want;
    };
    for (const Case& c : {Case{"--method bdf", "--method bdf"}, Case{"--verify", "--verify"},
                          Case{"--max-events 20", "--max-events"},
                          Case{"--max-events 0", "--max-events"}, Case{"--skin -1", "--skin"},
                          Case{"--rtol 1e-9", "--rtol"}, Case{"--max-minutes 0", "--max-minutes"},
                          Case{"--max-minutes 1e-6", "a shorter end_time"}}) {
        const auto r = run_demlab("reference " + gas + " -o " + dir + " " + c.args);
        INFO(c.args << ": " << r.output);
        CHECK(r.status == 2);
        CHECK(r.output.find(c.want) != std::string::npos);
        CHECK_FALSE(fs::exists(fs::path(dir) / "summary.json"));
    }
    // the pile (rolling resistance, solved; a tangential dashpot, refused
    // without --inaccuracy warn), and with it over a small budget: refused
    // naming the flag and what fits (the cost rate of its first landings)
    const std::string pile = source_path("data/scenes/pile.toml");
    const auto f = run_demlab("reference " + pile + " -o " + dir);
    INFO(f.output);
    CHECK(f.status == 2);
    CHECK(f.output.find("'tangential_damping'") != std::string::npos);
    CHECK(f.output.find("'rolling_mu'") != std::string::npos);
    CHECK_FALSE(fs::exists(fs::path(dir) / "summary.json"));
    const auto b =
        run_demlab("reference " + pile + " -o " + dir + " --inaccuracy warn --max-minutes 0.01");
    INFO(b.output);
    CHECK(b.status == 2);
    CHECK(b.output.find("--max-minutes") != std::string::npos);
    CHECK(b.output.find("a shorter end_time") != std::string::npos);
    CHECK_FALSE(fs::exists(fs::path(dir) / "summary.json"));
}

TEST_CASE("demlab run --reference on a many-body scene with rolling resistance: the engine's "
          "error falls with the step") {
    // box27f_elastic with rolling_mu = 0.1 on every rule (5 ms): verlet at
    // four steps against the reference's rolling model (rolling, stuck;
    // reference/hybrid_rolling.cpp). The engine's capped torque converges to
    // it at first order: measured 3.03e-5, 1.66e-5, 8.81e-6, 4.53e-6 m
    // (falls 1.82, 1.89, 1.95; docs/many-reference.md, "Rolling
    // resistance"); a limit the engine does not have would stall it.
    const std::string scene = source_path("tests/data/many/box27f_rolling.toml");
    const std::string ref = fresh_dir("rolling-ref");
    // refused by default: the rolling direction's smoothing (about 1e-7 m
    // here) is below the reference's accuracy; accepted with a warning
    const auto refused = run_demlab("reference " + scene + " -o " + ref);
    CHECK(refused.status == 2);
    CHECK_THAT(refused.output, Catch::Contains("'rolling_mu'"));
    const auto r = run_demlab("reference " + scene + " -o " + ref + " --inaccuracy warn");
    INFO(r.output);
    REQUIRE(r.status == 0);
    const auto summary = nlohmann::json::parse(demlab::test::slurp(ref + "/summary.json"));
    REQUIRE(summary["solver"]["diagnostics"]["warnings"].size() == 1);
    CHECK_THAT(summary["solver"]["diagnostics"]["warnings"][0].get<std::string>(),
               Catch::Contains("'rolling_mu'"));
    std::vector<double> err;
    for (const std::string dt : {"5e-06", "2.5e-06", "1.25e-06", "6.25e-07"}) {
        const std::string dir = fresh_dir("rolling-run-" + dt);
        const auto v = run_demlab("run " + scene + " --method verlet --dt " + dt + " -o " + dir +
                                  " --reference " + ref);
        INFO(v.output);
        REQUIRE(v.status == 0);
        const auto j = nlohmann::json::parse(demlab::test::slurp(dir + "/summary.json"));
        err.push_back(j["error"]["final_position"].get<double>());
        fs::remove_all(dir);
    }
    fs::remove_all(ref);
    for (std::size_t k = 1; k < err.size(); ++k) {
        INFO("dt halving " << k << ": " << err[k - 1] << " -> " << err[k]);
        CHECK(err[k] < err[k - 1] / 1.7);
    }
    CHECK(err.back() < err.front() / 5.5);
}

TEST_CASE("demlab run --reference on a frictional many-body scene: the engine's error falls with "
          "the step") {
    // 27 spheres in a box with friction on every pair and wall (Mindlin
    // springs, mu 0.3, elastic hertz), 5 ms; verlet at four steps and rk2
    // at three scored against the frictional many-body reference. Stick/slip switches
    // inside a step cost the fixed step an O(dt) part (docs/friction.md),
    // so the fall per halving is 2.3-3.5 rather than verlet's 4: measured
    // 1.14e-6, 3.29e-7, 1.22e-7, 4.29e-8 m (docs/many-reference.md,
    // "Friction"); a model the engine does not integrate would stall it.
    const std::string scene = source_path("tests/data/many/box27f_elastic.toml");
    const std::string ref = fresh_dir("friction-ref");
    const auto r = run_demlab("reference " + scene + " -o " + ref);
    INFO(r.output);
    REQUIRE(r.status == 0);
    const auto rj = nlohmann::json::parse(demlab::test::slurp(ref + "/summary.json"));
    CHECK(rj["solver"]["diagnostics"]["friction_switches"].get<long>() > 20);
    CHECK(check_output(ref) == 0);
    const auto errors = [&](const std::string& method, std::vector<std::string> steps) {
        std::vector<double> err;
        for (const std::string& dt : steps) {
            const std::string dir = fresh_dir("friction-run-" + method + dt);
            const auto v = run_demlab("run " + scene + " --method " + method + " --dt " + dt +
                                      " -o " + dir + " --reference " + ref);
            INFO(v.output);
            REQUIRE(v.status == 0);
            const auto j = nlohmann::json::parse(demlab::test::slurp(dir + "/summary.json"));
            err.push_back(j["error"]["final_position"].get<double>());
            fs::remove_all(dir);
        }
        return err;
    };
    const std::vector<double> err = errors("verlet", {"5e-06", "2.5e-06", "1.25e-06", "6.25e-07"});
    // rk2 integrates the springs as state at every stage: its second order
    // (measured falls 4.4 and 4.7; a first-order mismatch would give 2)
    const std::vector<double> rk2 = errors("rk2", {"2.5e-06", "1.25e-06", "6.25e-07"});
    for (std::size_t k = 1; k < rk2.size(); ++k) {
        INFO("rk2 halving " << k << ": " << rk2[k - 1] << " -> " << rk2[k]);
        CHECK(rk2[k] < rk2[k - 1] / 3);
    }
    fs::remove_all(ref);
    for (std::size_t k = 1; k < err.size(); ++k) {
        INFO("dt halving " << k << ": " << err[k - 1] << " -> " << err[k]);
        CHECK(err[k] < err[k - 1] / 2);
    }
    CHECK(err.back() < err.front() / 16);
}

TEST_CASE("demlab run --reference on a many-body scene with a tangential dashpot: the engine's "
          "error falls with the step") {
    // box27f_elastic with tangential_damping = 0.5 on every rule: verlet
    // converges to the dashpot's reference once dt w_t << damping (w_t =
    // sqrt(kt(x)/m) ~ 2.5e4 rad/s here, dt w_t 0.12 .. 0.016); measured
    // 4.14e-6, 2.14e-6, 8.40e-7, 3.92e-7 m (docs/many-reference.md, "The
    // tangential dashpot"; it flattens at 2.7e-7 m below 6.25e-7 s).
    const std::string scene = source_path("tests/data/many/box27f_dashpot.toml");
    const std::string ref = fresh_dir("dashpot-ref");
    const auto refused = run_demlab("reference " + scene + " -o " + ref);
    CHECK(refused.status == 2);
    CHECK_THAT(refused.output, Catch::Contains("'tangential_damping'"));
    const auto r = run_demlab("reference " + scene + " -o " + ref + " --inaccuracy warn");
    INFO(r.output);
    REQUIRE(r.status == 0);
    CHECK(check_output(ref) == 0);
    CHECK_THAT(r.output, Catch::Contains("warning:"));
    const auto summary = nlohmann::json::parse(demlab::test::slurp(ref + "/summary.json"));
    CHECK(summary["solver"]["diagnostics"]["warnings"].size() == 1);
    std::vector<double> err;
    for (const std::string dt : {"5e-06", "2.5e-06", "1.25e-06", "6.25e-07"}) {
        const std::string dir = fresh_dir("dashpot-run-" + dt);
        const auto v = run_demlab("run " + scene + " --method verlet --dt " + dt + " -o " + dir +
                                  " --reference " + ref);
        INFO(v.output);
        REQUIRE(v.status == 0);
        CHECK_THAT(v.output, Catch::Contains("warning: reference:"));
        const auto j = nlohmann::json::parse(demlab::test::slurp(dir + "/summary.json"));
        CHECK(j["error"]["reference_warnings"].size() == 1);
        err.push_back(j["error"]["final_position"].get<double>());
        fs::remove_all(dir);
    }
    fs::remove_all(ref);
    for (std::size_t k = 1; k < err.size(); ++k) {
        INFO("dt halving " << k << ": " << err[k - 1] << " -> " << err[k]);
        CHECK(err[k] < err[k - 1] / 1.8);
    }
    CHECK(err.back() < err.front() / 8);
}

TEST_CASE("demlab tradeoff and advise on a many-body scene with a tangential dashpot: refused "
          "unless --inaccuracy warn, then the reference's warning in their output") {
    const std::string scene = source_path("tests/data/many/small_gas_friction.toml");
    const std::string dir = fresh_dir("dashpot-tradeoff");
    const std::string tradeoff =
        "tradeoff " + scene + " --methods verlet --max-rungs 2 --quick -o " + dir;
    const auto refused = run_demlab(tradeoff);
    CHECK(refused.status == 2);
    CHECK_THAT(refused.output, Catch::Contains("'tangential_damping'"));
    CHECK_THAT(refused.output, Catch::Contains("--inaccuracy warn"));
    const auto r = run_demlab(tradeoff + " --inaccuracy warn");
    INFO(r.output);
    REQUIRE(r.status == 0);
    CHECK_THAT(r.output, Catch::Contains("accepted with a warning"));
    const auto j = nlohmann::json::parse(demlab::test::slurp(dir + "/tradeoff.json"));
    REQUIRE(j["reference"]["warnings"].size() == 1);
    CHECK_THAT(j["reference"]["warnings"][0].get<std::string>(),
               Catch::Contains("'tangential_damping'"));
    // the folder solved under warn is not reused without it: refused again
    const auto again = run_demlab(tradeoff);
    CHECK(again.status == 2);
    CHECK_THAT(again.output, Catch::Contains("'tangential_damping'"));
    // ... and is reused with it (cached), still carrying its warning
    const auto cached = run_demlab(tradeoff + " --inaccuracy warn");
    REQUIRE(cached.status == 0);
    CHECK_THAT(cached.output, Catch::Contains("(cached)"));
    CHECK_THAT(cached.output, Catch::Contains("accepted with a warning"));
    fs::remove_all(dir);
    // a declared-pairs scene has no many-body reference to accept
    const auto pairs =
        run_demlab("tradeoff " + source_path("data/scenes/danby_elastic.toml") +
                   " --quick --inaccuracy warn -o " + fresh_dir("dashpot-tradeoff-pairs"));
    CHECK(pairs.status == 2);
    CHECK_THAT(pairs.output, Catch::Contains("--inaccuracy: only for many-body scenes"));

    const std::string adir = fresh_dir("dashpot-advise");
    const std::string advise =
        "advise " + scene + " --pilot-budget 1e5 --methods verlet -o " + adir;
    const auto skipped = run_demlab(advise);
    INFO(skipped.output);
    REQUIRE(skipped.status == 0);
    CHECK_THAT(skipped.output, Catch::Contains("skipped"));
    CHECK_THAT(skipped.output, Catch::Contains("'tangential_damping'"));
    CHECK_THAT(skipped.output, !Catch::Contains("check/reference"));
    const auto checked = run_demlab(advise + " --inaccuracy warn");
    INFO(checked.output);
    REQUIRE(checked.status == 0);
    CHECK_THAT(checked.output, Catch::Contains("accepted with a warning"));
    const auto a = nlohmann::json::parse(demlab::test::slurp(adir + "/advise.json"));
    CHECK(a["check_reference_warnings"].size() == 1);
    REQUIRE(!a["checks"].empty());
    CHECK(a["checks"][0]["status"].get<std::string>() != "skipped");
    fs::remove_all(adir);
}
