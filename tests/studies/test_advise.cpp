// `demlab advise` (studies/advise.hpp, docs/advise.md): the advised step
// reaches the target on the scene itself, checked here against the scene's
// reference independently of the command's own check; a tighter target
// never gives a coarser step or a cheaper advice; the LIGGGHTS time-step
// criteria against values worked out by hand from their definitions; the
// command's files.
#include "common/closed_forms.hpp"
#include "common/score.hpp"
#include "dem/engine.hpp"
#include "reference/solver.hpp"
#include "studies/advise.hpp"
#include "support.hpp"

#include <catch2/catch.hpp>
#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;
namespace adv = demlab::studies::advise;
using demlab::test::source_path;

namespace {

adv::AdviseOptions quick(double target) {
    adv::AdviseOptions o;
    o.target = target;
    o.methods = {"verlet", "rk4", "gear", "ab2"};
    o.verbose = false;
    o.threads = 2;
    return o;
}

// The largest per-episode error (the advice's measure) of `method` at dt on
// the scene, against the scene's own reference, without advise's check.
double scene_error(const demlab::Scene& input, const std::string& method, double dt) {
    const demlab::reference::Options ro;
    demlab::Scene scene = demlab::reference::calibrate(input, ro);
    const demlab::Result ref = demlab::reference::solve(scene, ro);
    demlab::dem::Options eo;
    eo.method = method;
    eo.dt = dt;
    const demlab::Result run = demlab::dem::run(scene, eo);
    const demlab::Errors e = demlab::score(run, ref);
    REQUIRE(e.episodes_matched == e.episodes_reference);
    REQUIRE(e.episodes_run == e.episodes_reference);
    return std::max(e.restitution_rel, e.max_overlap_rel);
}

} // namespace

TEST_CASE("advise: the advised step reaches the target on the scene against its reference",
          "[advise]") {
    for (const char* file : {"data/scenes/danby_damped.toml", "data/scenes/zhang_whiten_1.toml"}) {
        const demlab::Scene scene = demlab::read_scene(source_path(file));
        for (double target : {1e-2, 1e-3}) {
            INFO(file << " target " << target);
            const adv::AdviseResult r = adv::run_advise(scene, quick(target));
            REQUIRE(r.best);
            const adv::MethodAdvice& b = r.methods[*r.best];
            INFO(b.method << " dt " << b.dt);
            CHECK(b.worst_error <= target);
            // The single contacts alone: within twice the target on the
            // scene (later episodes inherit earlier rebound errors).
            const double single = scene_error(scene, b.method, b.dt);
            CHECK(single <= 2 * target);
            REQUIRE(!r.checks.empty());
            CHECK(r.checks.front().error == Approx(single).epsilon(1e-12));
            // The advice as checked on the scene meets the target there.
            std::string method = b.method;
            double dt = b.dt;
            if (r.refined.tried) {
                REQUIRE(r.refined.check.status == "ok");
                CHECK(r.refined.cost_rate >= b.cost_rate); // never cheaper than the miss
                method = r.refined.method;
                dt = r.refined.dt;
            } else {
                CHECK(r.checks.front().status == "ok");
            }
            INFO("checked on the scene: " << method << " dt " << dt);
            CHECK(scene_error(scene, method, dt) <= target);
        }
    }
}

TEST_CASE("advise: a tighter target gives a smaller or equal step and a costlier advice",
          "[advise]") {
    const demlab::Scene scene = demlab::read_scene(source_path("data/scenes/zhang_whiten_1.toml"));
    adv::AdviseOptions loose = quick(1e-2), tight = quick(1e-4);
    loose.check_scene = tight.check_scene = false;
    const adv::AdviseResult a = adv::run_advise(scene, loose);
    const adv::AdviseResult b = adv::run_advise(scene, tight);
    REQUIRE(a.best);
    REQUIRE(b.best);
    CHECK(b.methods[*b.best].cost_rate >= a.methods[*a.best].cost_rate);
    REQUIRE(a.methods.size() == b.methods.size());
    for (std::size_t i = 0; i < a.methods.size(); ++i) {
        INFO(a.methods[i].method);
        if (std::isfinite(b.methods[i].dt)) {
            REQUIRE(std::isfinite(a.methods[i].dt));
            CHECK(b.methods[i].dt <= a.methods[i].dt);
        }
    }
    // the step serves every quantile: no quantile's error above the target
    for (const adv::Point& p : b.points)
        if (p.method == b.methods[*b.best].method && p.dt == b.methods[*b.best].dt) {
            CHECK(p.outcome.ok());
            CHECK(p.error <= 1e-4);
        }
}

TEST_CASE("advise: LIGGGHTS' Rayleigh and Hertz times from their definitions", "[advise]") {
    // Glass-like sphere of settled_bed.toml: r = 1 mm, rho = 2500 kg/m^3,
    // E = 5e7 Pa, nu = 0.3, so G = E / (2 (1 + nu)) = 1.9230769e7 Pa.
    // By hand: sqrt(rho / G) = sqrt(1.3e-4) = 1.1401754e-2 s/m;
    // pi r sqrt(rho/G) = 3.5819667e-5 s; 0.1631 nu + 0.8766 = 0.92553;
    // dt_r = 3.5819667e-5 / 0.92553 = 3.8701790e-5 s.
    CHECK(adv::rayleigh_time(1e-3, 2500, 5e7 / 2.6, 0.3) == Approx(3.8701790e-5).epsilon(1e-7));
    // The Hertz time is Hertz's elastic contact duration with its constant
    // rounded (2.87 for 2.868): k = 4/3 Y* sqrt(r_eff), against the closed form.
    const double m = 5.236e-6, r = 5e-4, y = 2.747e7, v = 1.5;
    const double k = 4.0 / 3.0 * y * std::sqrt(r);
    const double exact = demlab::closed_form::power_collision_time(m, k, 1.5, v);
    CHECK(adv::hertz_time(m, r, y, v) == Approx(exact).epsilon(2e-3));
    CHECK(adv::hertz_time(m, r, y, v) != Approx(exact).epsilon(1e-4)); // 2.87, not 2.868
}

TEST_CASE("advise -o writes advise.json, advise.csv and the check's contract folders", "[advise]") {
    const fs::path dir = fs::temp_directory_path() / "demlab-test-advise";
    fs::remove_all(dir);
    const auto r = demlab::test::run_demlab(
        "advise " + source_path("data/scenes/danby_damped.toml") +
        " --methods verlet,rk4 --target-error 1e-3 --threads 2 -o " + dir.string());
    INFO(r.output);
    REQUIRE(r.status == 0);
    CHECK(r.output.find("advice: ") != std::string::npos);
    CHECK(r.output.find("t_c/50") != std::string::npos);
    std::ifstream in(dir / "advise.json");
    const nlohmann::json j = nlohmann::json::parse(in);
    for (const char* key : {"scene", "target_error", "measure", "pilot", "types", "quantiles",
                            "methods", "advice", "rules", "checks"})
        CHECK(j.contains(key));
    CHECK(j["rules"].size() == 3);
    CHECK(j["checks"][0]["status"] == "ok");
    CHECK(j["advice"]["worst_error"].get<double>() <= 1e-3);
    for (const char* f : {"advise.csv", "advise.txt", "check/reference/summary.json",
                          "check/run/summary.json", "check/run/trajectory.csv"})
        CHECK(fs::exists(dir / f));
    fs::remove_all(dir);
}

TEST_CASE("advise on a many-body scene: the scene-level check scores it against its reference",
          "[advise]") {
    const demlab::Scene scene = demlab::read_scene(source_path("tests/data/many/small_gas.toml"));
    adv::AdviseOptions o = quick(1e-2);
    o.pilot_budget = 1e5;
    const adv::AdviseResult r = adv::run_advise(scene, o);
    REQUIRE(r.best);
    CHECK(r.population.pilot.ran);
    // the polydisperse gas: lightest and heaviest pairs both served
    REQUIRE(r.population.types.size() == 1);
    CHECK(r.population.types[0].pairs.size() == 2);
    REQUIRE(r.reference.available);
    REQUIRE(r.checks.size() >= 2); // the advice, then each usual rule's step
    for (const adv::SceneCheck& c : r.checks) {
        INFO(c.method << " dt " << c.dt << ": " << c.status << " " << c.message);
        CHECK((c.status == "ok" || c.status == "misses"));
        CHECK(c.episodes_reference > 0);
        CHECK(std::isfinite(c.error));
    }
}

TEST_CASE("advise: declared pairs of one kind are one contact type with both pairs' impacts",
          "[advise]") {
    // Two equal balls hit two equal fixed balls at 2 and 4 m/s; a third
    // pair of another stiffness is a type of its own.
    std::string text = R"([scene]
name = "kinds"
dimension = 3
end_time = 0.01
sample_interval = 0.001
)";
    const auto ball = [](const char* id, double y, double v, bool fixed) {
        return fmt::format("[[body]]\nid = \"{}\"\n{}radius = 0.01\nposition = [{}, {}, 0.0]\n"
                           "velocity = [{}, 0.0, 0.0]\n",
                           id, fixed ? "fixed = true\n" : "density = 1000.0\n", fixed ? 0.03 : 0.0,
                           y, v);
    };
    const auto pair = [](const char* a, const char* b, double k) {
        return fmt::format("[[contact]]\npair = [\"{}\", \"{}\"]\nlaw = \"hertz\"\nk = {}\n", a, b,
                           k);
    };
    text += ball("a", 0, 2, false) + ball("b", 0, 0, true) + ball("c", 0.1, 4, false) +
            ball("d", 0.1, 0, true) + ball("e", 0.2, 3, false) + ball("f", 0.2, 0, true);
    text += pair("a", "b", 1e6) + pair("c", "d", 1e6) + pair("e", "f", 2e6);
    const demlab::Scene scene = demlab::parse_scene(text, "kinds.toml");
    adv::AdviseOptions o = quick(1e-3);
    const adv::Population pop = adv::collect_population(scene, o);
    REQUIRE(pop.types.size() == 2);
    CHECK(pop.types[0].name == "a-b, c-d");
    REQUIRE(pop.types[0].speeds.size() == 2);
    CHECK(pop.types[0].speeds.front() == Approx(2.0));
    CHECK(pop.types[0].speeds.back() == Approx(4.0));
    CHECK(pop.types[1].name == "e-f");
    REQUIRE(pop.types[1].speeds.size() == 1);
    CHECK(pop.types[1].speeds.front() == Approx(3.0));
}
