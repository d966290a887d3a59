// The Chung & Ooi study's pieces: every test's curve passes its checks on a
// few points, an engine's final states are measured exactly as the
// reference's (the path the fixed-step schemes will join by), and the
// outputs name each check with its tolerance and status.
#include "studies/chung_ooi.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

using namespace demlab;
namespace co = demlab::studies::chung_ooi;

TEST_CASE("chung-ooi: every test passes its checks on 3 points a curve") {
    const int test = GENERATE(1, 2, 3, 4, 5, 6, 7, 8);
    CAPTURE(test);
    for (const co::Case& c : co::cases(test, 3)) {
        CAPTURE(c.material.name);
        const co::Curve curve = co::reference_curve(c, 1e-13);
        REQUIRE(curve.rows.size() == c.points.size());
        for (std::size_t i = 0; i < curve.rows.size(); ++i) {
            const co::Row& r = curve.rows[i];
            CAPTURE(r.x, r.check, r.error, r.tolerance, r.events);
            CHECK(r.pass);
            CHECK(r.tolerance > 0);
            // The damping gives the restitution asked for; two spheres
            // depart from it by the coupling of the turning normal.
            const bool pair = c.points[i].problem.b.has_value();
            CHECK(std::abs(r.q.en - c.points[i].target_restitution) <= (pair ? 1e-3 : 1e-9));
        }
    }
}

TEST_CASE("chung-ooi: the damping found for a restitution gives it") {
    for (double e : {0.3, 0.98}) {
        const double a = co::tsuji_damping_for(e);
        reference::oblique::Problem p;
        p.a = {0.01, 0.05, 0, {0, 0.01}, {0, -2}, 0};
        p.law = Tsuji{3e8, a, EndRule::force};
        CHECK(std::abs(reference::oblique::solve(p).restitution() - e) <= 1e-12);
    }
}

TEST_CASE("chung-ooi: an engine's final states are measured as the reference's") {
    const co::Case c = co::cases(7, 2).front();
    const co::Curve curve = co::reference_curve(c, 1e-13);
    for (std::size_t i = 0; i < c.points.size(); ++i) {
        const co::Quantities q = co::quantities(c.points[i], curve.rows[i].ref.after);
        const co::Quantities& r = curve.rows[i].q;
        CHECK(std::abs(q.en - r.en) <= 1e-12);
        CHECK(std::abs(q.spin - r.spin) <= 1e-12 * std::abs(r.spin));
        CHECK(std::abs(q.vt - r.vt) <= 1e-10 * std::abs(r.vt) + 1e-15);
    }
}

TEST_CASE("chung-ooi: outputs name each check, its tolerance and status") {
    const auto dir = std::filesystem::temp_directory_path() / "demlab-test-chung-ooi";
    std::filesystem::remove_all(dir);
    co::Options o;
    o.out_dir = dir.string();
    o.tests = {4};
    o.points = 4;
    o.plot = false;
    const co::StudyResult r = co::run_study(o);
    CHECK(r.pass());
    std::ifstream in(dir / "chung-ooi.json");
    const auto j = nlohmann::json::parse(in);
    CHECK(j["pass"] == true);
    REQUIRE(j["tests"].size() == 1);
    const auto& curve = j["tests"][0]["curves"][0];
    CHECK(curve["points"] == 4);
    for (const auto& [name, k] : curve["checks"].items()) {
        CAPTURE(name);
        CHECK(k["tolerance"].get<double>() > 0);
        CHECK(k["max_error"].get<double>() <= k["tolerance"].get<double>());
        CHECK(k["failed"] == 0);
    }
    std::ifstream csv(dir / "test-4.csv");
    std::string header;
    std::getline(csv, header);
    CHECK(header.rfind("test,material,x,check,status,error,tolerance", 0) == 0);
    std::filesystem::remove_all(dir);
}

TEST_CASE("chung-ooi: the engine on every test converges to the reference as dt falls") {
    // verlet at t_c/50 against t_c/400 on each test's last curve. Elastic
    // normal contacts converge fast (the restitution's error falls ~400x:
    // the symmetric Hertz pulse); damped ones whose force ends at zero
    // (tsuji, force end rule) converge slowly, since the force-zero end
    // falls inside a step (3-5x here); the tangential restitution, the spin
    // and the rebound angle fall at least by the step's ratio (8x), 40-250x
    // measured (docs/friction.md, "Chung & Ooi in the engine").
    const int test = GENERATE(1, 3, 4, 5, 6, 7, 8);
    CAPTURE(test);
    const co::Case c = co::cases(test, 2).back();
    const bool damped = std::any_of(c.points.begin(), c.points.end(),
                                    [](const co::Point& p) { return p.target_restitution < 1; });
    const co::Curve curve = co::reference_curve(c, 1e-13);
    const co::EngineError coarse = co::engine_error(curve, co::engine_curve(curve, "verlet", 50));
    const co::EngineError fine = co::engine_error(curve, co::engine_curve(curve, "verlet", 400));
    CAPTURE(damped, coarse.en, fine.en, coarse.et, fine.et, coarse.spin, fine.spin, coarse.angle,
            fine.angle);
    CHECK(coarse.en < 1e-3);
    CHECK(fine.en <= coarse.en / (damped ? 2 : 64));
    CHECK(fine.et <= coarse.et / 8);
    CHECK(fine.spin <= coarse.spin / 8);
    CHECK(fine.angle <= coarse.angle / 8 + 1e-13);
    CHECK(fine.angle < 1e-3); // degrees
}

TEST_CASE("chung-ooi: engine curves reach the outputs with their errors") {
    const auto dir = std::filesystem::temp_directory_path() / "demlab-test-chung-ooi-engine";
    std::filesystem::remove_all(dir);
    co::Options o;
    o.out_dir = dir.string();
    o.tests = {4};
    o.points = 3;
    o.plot = false;
    o.engine_methods = {"verlet", "se"};
    o.engine_steps = {50};
    const co::StudyResult r = co::run_study(o);
    REQUIRE(r.engines.size() == 2 * r.curves.size());
    std::ifstream in(dir / "chung-ooi.json");
    const auto j = nlohmann::json::parse(in);
    REQUIRE(j.at("engines").size() == r.engines.size());
    for (const auto& e : j.at("engines")) {
        CHECK(e.at("steps_per_contact") == 50);
        CHECK(e.at("max_error").at("restitution").get<double>() >= 0);
        CHECK(e.at("max_error").at("restitution").get<double>() < 0.05);
    }
    CHECK(std::filesystem::exists(dir / "engines.csv"));
}
