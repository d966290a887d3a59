// `demlab reference` when the solver cannot deliver its stated accuracy: a
// contact of 3.4e-6 s after 100 s of flight (alpha 1/2 at 1e-3 m/s), whose
// duration two absolute times in double precision resolve to 6.5e-9 only.
// By default an error (exit 3, no summary.json), naming the contact and the
// way out; with --inaccuracy warn the result, with the warning on stderr and
// in summary.json.
#include "support.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using demlab::test::run_demlab;
using demlab::test::slurp;

namespace {

// Danby's sphere (r = 0.01 m, m = 4.18879e-3 kg) against a wall, k = 1e5,
// alpha 1/2, 0.1 m from the wall at 1e-3 m/s: impact at t = 100 s.
const char* scene = R"([scene]
name = "short_contact_late"
dimension = 2
end_time = 100.00001
sample_interval = 50.0

[[body]]
id = "ball"
mass = 4.18879e-3
radius = 0.01
position = [0.11, 0.0]
velocity = [-1e-3, 0.0]

[[wall]]
id = "floor"
point = [0.0, 0.0]
normal = [1.0, 0.0]

[[contact]]
pair = ["ball", "floor"]
law = "power"
k = 1e5
alpha = 0.5
)";

// Each test case has its own folder: ctest runs the cases of this file in
// parallel processes.
fs::path write_scene(const std::string& tag) {
    const fs::path d = fs::temp_directory_path() /
                       ("demlab-test-inaccuracy-" + tag + "-" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    std::ofstream(d / "scene.toml") << scene;
    return d;
}

} // namespace

TEST_CASE("reference: a duration below the stated accuracy is an error unless --inaccuracy warn") {
    const fs::path d = write_scene("duration");
    const std::string sc = (d / "scene.toml").string();

    const auto err = run_demlab("reference " + sc + " -o " + (d / "strict").string());
    INFO(err.output);
    CHECK(err.status == 3);
    CHECK_THAT(err.output, Contains("contact ball-floor") && Contains("resolved only to") &&
                               Contains("--inaccuracy warn"));
    CHECK_FALSE(fs::exists(d / "strict" / "summary.json"));

    const auto ok =
        run_demlab("reference " + sc + " --inaccuracy warn -o " + (d / "warn").string());
    INFO(ok.output);
    REQUIRE(ok.status == 0);
    CHECK_THAT(ok.output, Contains("warning: contact ball-floor"));
    const auto s = nlohmann::json::parse(slurp((d / "warn" / "summary.json").string()));
    const auto& w = s.at("solver").at("diagnostics").at("warnings");
    REQUIRE(w.size() == 1);
    CHECK_THAT(w[0].get<std::string>(), Contains("ball-floor") && Contains("resolved only to"));
    CHECK(s.at("contacts").size() == 1);

    const auto bad = run_demlab("reference " + sc + " --inaccuracy maybe");
    CHECK(bad.status == 2);
    CHECK_THAT(bad.output, Contains("--inaccuracy"));
}

TEST_CASE("reference: an rtol looser than the default is an error unless --inaccuracy warn") {
    const fs::path d = write_scene("rtol");
    const std::string sc = demlab::test::source_path("data/scenes/danby_elastic.toml");

    const auto err = run_demlab("reference " + sc + " --rtol 1e-6 -o " + (d / "strict").string());
    INFO(err.output);
    CHECK(err.status == 2);
    CHECK_THAT(err.output,
               Contains("--rtol 1e-06 is looser than 1e-13") && Contains("--inaccuracy warn"));
    CHECK_FALSE(fs::exists(d / "strict"));

    const auto ok = run_demlab("reference " + sc + " --rtol 1e-6 --inaccuracy warn -o " +
                               (d / "warn").string());
    INFO(ok.output);
    REQUIRE(ok.status == 0);
    CHECK_THAT(ok.output, Contains("warning: --rtol 1e-06 is looser"));
    const auto s = nlohmann::json::parse(slurp((d / "warn" / "summary.json").string()));
    CHECK(s.at("solver").at("rtol").get<double>() == 1e-6);
    const auto& w = s.at("solver").at("diagnostics").at("warnings");
    REQUIRE(w.size() >= 1);
    CHECK_THAT(w[0].get<std::string>(), Contains("--rtol 1e-06") && Contains("1e-10"));

    // The default and tighter tolerances carry no such warning.
    const auto tight =
        run_demlab("reference " + sc + " --rtol 1e-14 --atol 1e-16 -o " + (d / "tight").string());
    INFO(tight.output);
    REQUIRE(tight.status == 0);
    CHECK(tight.output.find("warning") == std::string::npos);
    fs::remove_all(d);
}
