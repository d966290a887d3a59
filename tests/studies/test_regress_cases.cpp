// Regression cases end to end on tiny scenes (tests/data/regress/): record
// then check passes; a law changed in the engine only is a regression; a
// changed scene is stale; the command's exit statuses.
#include "studies/regress_run.hpp"
#include "support.hpp"

#include <catch2/catch.hpp>
#include <fmt/core.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

using namespace demlab;
using namespace demlab::studies::regress;
namespace fs = std::filesystem;

using demlab::test::slurp;

namespace {

// A fresh folder for one test case.
fs::path temp_dir(const std::string& name) {
    fs::path d = fs::temp_directory_path() / fmt::format("demlab-regress-{}-{}", ::getpid(), name);
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

void spit(const fs::path& p, const std::string& text) {
    std::ofstream(p, std::ios::binary) << text;
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
    auto at = s.find(from);
    REQUIRE(at != std::string::npos);
    return s.replace(at, from.size(), to);
}

std::string fixture(const std::string& name) {
    return test::source_path("tests/data/regress/" + name);
}

RecordOptions options(const std::string& scene, const std::string& method, double dt,
                      const fs::path& out) {
    RecordOptions o;
    o.scene = scene;
    o.method = method;
    o.dt = dt;
    o.out = out.string();
    return o;
}

const Figure& named(const Golden& g, const std::string& name) {
    for (const Figure& f : g.figures)
        if (f.name == name) return f;
    FAIL("no figure " << name);
    throw;
}

// Multiplies the stiffness of every contact of the scene by `factor`.
EngineHook stiffer(double factor) {
    return [factor](Scene& s) {
        for (Contact& c : s.contacts)
            std::visit([factor](auto& l) { l.k *= factor; }, c.law);
    };
}

} // namespace

TEST_CASE("regress: a recorded case checks ok, with real errors in real bands") {
    const fs::path dir = temp_dir("ok");
    ReferenceCache cache;
    Golden g =
        record(options(fixture("tiny_bounce.toml"), "verlet", 1e-3, dir / "c.json"), cache, "");
    write_golden(g);
    CHECK(fs::equivalent(g.scene_file(), fixture("tiny_bounce.toml")));
    const Figure& pos = named(g, "position.max");
    CHECK(pos.value > 0);
    CHECK(pos.reference_error < 1e-3 * pos.value); // the reference is far better than the run
    CHECK(pos.band.lo < pos.value);
    CHECK(pos.band.hi > pos.value);
    const Figure& overlap = named(g, "ball-floor#0.overlap");
    CHECK(overlap.value > 0);
    CHECK(named(g, "episodes.unmatched").value == 0);

    const Golden back = read_golden((dir / "c.json").string());
    const auto results = check({back}, cache, {});
    REQUIRE(results.size() == 1);
    CHECK(results[0].status == Status::ok);
    CHECK(results[0].figures.size() == g.figures.size());
    for (const auto& f : results[0].figures) {
        INFO(f.name);
        CHECK(f.status == Status::ok);
    }
    CHECK(cache.computed() == 1); // one reference for record and check
    fs::remove_all(dir);
}

TEST_CASE("regress: a restitution target is calibrated and recorded") {
    const fs::path dir = temp_dir("target");
    ReferenceCache cache((dir / "cache").string());
    const Golden g =
        record(options(fixture("tiny_pair.toml"), "rk4", 1e-4, dir / "p.json"), cache, "");
    REQUIRE(g.contacts.size() == 2);
    CHECK_FALSE(g.contacts[0].calibrated_damping);
    REQUIRE(g.contacts[1].calibrated_damping);
    CHECK(*g.contacts[1].calibrated_damping > 0);
    write_golden(g);
    // a second cache on the same folder reads the reference from disk
    ReferenceCache again((dir / "cache").string());
    const auto results = check({read_golden((dir / "p.json").string())}, again, {});
    CHECK(results[0].status == Status::ok);
    CHECK(again.computed() == 0);
    fs::remove_all(dir);
}

TEST_CASE("regress: a law perturbed in the engine only is caught as a regression") {
    const fs::path dir = temp_dir("perturbed");
    ReferenceCache cache;
    const Golden g =
        record(options(fixture("tiny_bounce.toml"), "rk4", 1e-3, dir / "c.json"), cache, "");
    CheckOptions same;
    same.engine_hook = stiffer(1.0); // the hook itself changes nothing
    CHECK(check({g}, cache, same)[0].status == Status::ok);

    CheckOptions bug;
    bug.engine_hook = stiffer(1.01); // a 1 % stiffness error in the engine's law
    const CaseResult r = check({g}, cache, bug)[0];
    CHECK(r.status == Status::regressed);
    bool overlap_regressed = false;
    for (const auto& f : r.figures)
        if (f.name == "ball-floor#0.overlap") overlap_regressed = f.status == Status::regressed;
    CHECK(overlap_regressed);
    fs::remove_all(dir);
}

TEST_CASE("regress: a scene changed after recording is stale, not compared") {
    const fs::path dir = temp_dir("stale");
    const std::string text = slurp(fixture("tiny_bounce.toml"));
    spit(dir / "scene.toml", text);
    ReferenceCache cache;
    const Golden g =
        record(options((dir / "scene.toml").string(), "se", 1e-3, dir / "c.json"), cache, "");
    CHECK(g.scene_path == "scene.toml");
    spit(dir / "scene.toml", replaced(text, "\nk = 1e4\n", "\nk = 1.2e4\n"));
    const CaseResult r = check({g}, cache, {})[0];
    CHECK(r.status == Status::stale);
    CHECK(r.figures.empty());
    REQUIRE_FALSE(r.notes.empty());
    CHECK_THAT(r.notes[0], Catch::Contains("law of contact ball-floor changed"));
    // a comment does not change the definition
    spit(dir / "scene.toml", "# edited\n" + text);
    CHECK(check({g}, cache, {})[0].status == Status::ok);
    fs::remove_all(dir);
}

TEST_CASE("regress (command): record, check, regressed, stale and bad files") {
    const fs::path dir = temp_dir("cli");
    const std::string cache = " --cache " + (dir / "cache").string();
    const std::string golden = (dir / "c.json").string();
    spit(dir / "scene.toml", slurp(fixture("tiny_bounce.toml")));
    auto r = test::run_demlab("regress record " + (dir / "scene.toml").string() +
                              " --method rk2 --dt 1e-3 -o " + golden + cache);
    INFO(r.output);
    REQUIRE(r.status == 0);
    CHECK_THAT(r.output, Catch::Contains("recorded"));

    r = test::run_demlab("regress check " + golden + cache + " --junit " +
                         (dir / "r.xml").string() + " --json " + (dir / "r.json").string());
    CHECK(r.status == 0);
    CHECK_THAT(r.output, Catch::Contains("1 case(s): 1 ok"));
    CHECK_THAT(slurp(dir / "r.xml"), Catch::Contains("tests=\"1\" failures=\"0\""));
    CHECK_THAT(slurp(dir / "r.json"), Catch::Contains("\"status\": \"ok\""));

    // a golden file whose recorded error was far lower: the new run regressed
    const std::string text = slurp(golden);
    const auto at = text.find("{\"name\":\"position.max\"");
    REQUIRE(at != std::string::npos);
    const auto eol = text.find('\n', at);
    std::string worse = text;
    worse.replace(at, eol - at,
                  "{\"name\":\"position.max\",\"unit\":\"m\",\"value\":1e-12,"
                  "\"reference_error\":0,\"band\":[0,2e-12]},");
    spit(dir / "low.json", worse);
    r = test::run_demlab("regress check " + (dir / "low.json").string() + " " + golden + cache);
    CHECK(r.status == 1);
    CHECK_THAT(r.output, Catch::Contains("REGRESSED  low.json") &&
                             Catch::Contains("2 case(s): 1 ok, 0 improved, 1 regressed"));

    // a bad file: exit 2 naming the file and the key
    spit(dir / "bad.json", replaced(text, "\"dt\":", "\"step\":"));
    r = test::run_demlab("regress check " + golden + " " + (dir / "bad.json").string() + cache);
    CHECK(r.status == 2);
    CHECK_THAT(r.output, Catch::Contains("bad.json: missing key 'dt'"));

    // stale: exit 0, or 1 with --fail-stale
    spit(dir / "scene.toml", replaced(slurp(dir / "scene.toml"), "mass = 1.0", "mass = 1.1"));
    r = test::run_demlab("regress check " + golden + cache);
    CHECK(r.status == 0);
    CHECK_THAT(r.output, Catch::Contains("stale") && Catch::Contains("1 stale"));
    r = test::run_demlab("regress check --fail-stale " + golden + cache);
    CHECK(r.status == 1);
    fs::remove_all(dir);
}
