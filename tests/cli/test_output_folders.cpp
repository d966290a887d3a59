// Output folders are always one run's: two runs into the same -o at once
// leave the files of one of them (output_folder.hpp), and an output path
// that cannot be a folder is bad input naming it.
#include "support.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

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

fs::path fresh(const std::string& name) {
    const fs::path d = fs::temp_directory_path() /
                       ("demlab-test-folders-" + name + "-" + std::to_string(::getpid()));
    fs::remove_all(d);
    return d;
}

// Arguments of one run: zhang_whiten_1 sampled every 1 ms (8001 rows), so
// that writing takes long enough for two runs to overlap.
std::string run_args(const std::string& method, const std::string& dt, const fs::path& out) {
    return "run " + source_path("data/scenes/zhang_whiten_1.toml") + " --method " + method +
           " --dt " + dt + " --sample 1e-3 -o " + out.string();
}

} // namespace

TEST_CASE("output folders: two runs into one -o at once leave one run's files") {
    const fs::path base = fresh("race");
    const fs::path solo_a = base / "a", solo_b = base / "b", shared = base / "shared";
    REQUIRE(run_demlab(run_args("verlet", "1e-4", solo_a)).status == 0);
    REQUIRE(run_demlab(run_args("rk4", "2e-4", solo_b)).status == 0);
    const std::string traj_a = slurp((solo_a / "trajectory.csv").string());
    const std::string traj_b = slurp((solo_b / "trajectory.csv").string());
    REQUIRE(traj_a != traj_b);
    const std::string exe = DEMLAB_EXE;
    for (int round = 0; round < 6; ++round) {
        // Both in the background, statuses collected in files.
        const std::string cmd =
            "(" + exe + " " + run_args("verlet", "1e-4", shared) + " >/dev/null 2>&1; echo $? > " +
            (base / "st_a").string() + ") & (" + exe + " " + run_args("rk4", "2e-4", shared) +
            " >/dev/null 2>&1; echo $? > " + (base / "st_b").string() + ") & wait";
        REQUIRE(std::system(cmd.c_str()) == 0);
        INFO("round " << round);
        CHECK(slurp((base / "st_a").string()) == "0\n");
        CHECK(slurp((base / "st_b").string()) == "0\n");
        const auto summary = nlohmann::json::parse(slurp((shared / "summary.json").string()));
        const std::string method = summary["scheme"]["method"];
        const std::string traj = slurp((shared / "trajectory.csv").string());
        const fs::path solo = method == "verlet" ? solo_a : solo_b;
        CHECK((method == "verlet" || method == "rk4"));
        CHECK(traj == (method == "verlet" ? traj_a : traj_b));
        CHECK(slurp((shared / "events.csv").string()) == slurp((solo / "events.csv").string()));
        // Nothing but the three files: no staging folder left beside or inside.
        int entries = 0;
        for (const auto& e : fs::directory_iterator(shared)) {
            CHECK(e.path().filename().string().find(".tmp") == std::string::npos);
            ++entries;
        }
        CHECK(entries == 3);
        for (const auto& e : fs::directory_iterator(base))
            CHECK(e.path().filename().string().find("shared.") == std::string::npos);
    }
    fs::remove_all(base);
}

TEST_CASE("output folders: an output path that is or lies under a file is bad input") {
    const fs::path base = fresh("file");
    fs::create_directories(base);
    const fs::path file = base / "plain-file";
    std::ofstream(file) << "not a folder\n";
    const std::string scene = source_path("data/scenes/danby_elastic.toml");
    struct Case {
        std::string args, fragment;
    };
    for (const Case& c : {
             Case{"run " + scene + " --method verlet --dt 1e-6 -o " + (file / "sub").string(),
                  file.string() + " is a file, not a folder"},
             Case{"run " + scene + " --method verlet --dt 1e-6 -o " + file.string(),
                  file.string() + ": is a file, not a folder"},
             Case{"reference " + scene + " -o " + (file / "sub" / "deeper").string(),
                  file.string() + " is a file, not a folder"},
             Case{"tradeoff " + scene + " --quick -o " + (file / "t").string(),
                  file.string() + " is a file, not a folder"},
         }) {
        const auto r = run_demlab(c.args);
        INFO(c.args << "\n" << r.output);
        CHECK(r.status == 2);
        CHECK(r.output.find(c.fragment) != std::string::npos);
        CHECK(r.output.find("-o ") != std::string::npos);
        CHECK(r.output.find("Success") == std::string::npos);
        CHECK(r.output.find("internal error") == std::string::npos);
    }
    CHECK(slurp(file.string()) == "not a folder\n");
    fs::remove_all(base);
}

TEST_CASE("output folders: a result folder holding other files is not replaced") {
    const fs::path dir = fresh("foreign");
    fs::create_directories(dir);
    std::ofstream(dir / "notes.txt") << "mine\n";
    const auto r = run_demlab("run " + source_path("data/scenes/danby_elastic.toml") +
                              " --method verlet --dt 1e-6 -o " + dir.string());
    INFO(r.output);
    CHECK(r.status == 2);
    CHECK(r.output.find("notes.txt") != std::string::npos);
    CHECK(r.output.find("new or empty folder") != std::string::npos);
    CHECK(slurp((dir / "notes.txt").string()) == "mine\n");
    CHECK_FALSE(fs::exists(dir / "summary.json"));
    // Staging folder removed after the refusal.
    for (const auto& e : fs::directory_iterator(dir.parent_path()))
        CHECK(e.path().filename().string().find(dir.filename().string() + ".tmp") ==
              std::string::npos);
    fs::remove_all(dir);
}
