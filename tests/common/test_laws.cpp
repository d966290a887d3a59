// Contact laws (common/laws.hpp) through the registry: the elastic force is
// dU/dx, the derivatives are those of the force, the nonlinear laws start
// from zero force, and the sign-preserving extension is continuous.
#include "common/law_registry.hpp"
#include "common/laws.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <string>
#include <vector>

using namespace demlab;

namespace {
// One instance of every registered law with non-trivial parameters.
std::vector<std::pair<std::string, Law>> sample_laws() {
    const std::map<std::string, double> values = {{"k", 2.0e4},   {"c", 35.0},   {"a", 0.4},
                                                  {"alpha", 1.7}, {"beta", 0.5}, {"gamma", 1.2}};
    std::vector<std::pair<std::string, Law>> out;
    for (const LawInfo& info : law_registry()) {
        std::map<std::string, double> p;
        for (const ParamSpec& s : info.params)
            p[std::string(s.name)] = values.at(std::string(s.name));
        out.emplace_back(std::string(info.name), info.make(p, EndRule::overlap));
    }
    return out;
}
const double m = 0.25;
} // namespace

TEST_CASE("elastic force is dU/dx (central differences) for every law") {
    for (const auto& [name, law] : sample_laws()) {
        CAPTURE(name);
        std::visit(
            [](const auto& l) {
                for (double x : {1e-3, 0.02, 0.3, 1.0}) {
                    double h = 1e-5 * x;
                    double dU = (l.energy(x + h) - l.energy(x - h)) / (2 * h);
                    CHECK(dU == Approx(l.elastic(x)).epsilon(1e-8));
                    CHECK(l.force(x, 0.0, m) == Approx(l.elastic(x)).epsilon(1e-14));
                }
            },
            law);
    }
}

TEST_CASE("dforce_dx and dforce_dv are the force's derivatives") {
    for (const auto& [name, law] : sample_laws()) {
        CAPTURE(name);
        std::visit(
            [](const auto& l) {
                for (double x : {1e-3, 0.05, 0.8})
                    for (double v : {-2.0, 0.7, 3.0}) {
                        double hx = 1e-6 * x, hv = 1e-6 * std::abs(v);
                        double fx = (l.force(x + hx, v, m) - l.force(x - hx, v, m)) / (2 * hx);
                        double fv = (l.force(x, v + hv, m) - l.force(x, v - hv, m)) / (2 * hv);
                        CHECK(l.dforce_dx(x, v, m) == Approx(fx).epsilon(1e-6));
                        CHECK(l.dforce_dv(x, v, m) == Approx(fv).epsilon(1e-6).margin(1e-9));
                    }
            },
            law);
    }
}

TEST_CASE("nonlinear laws give zero force at zero overlap") {
    for (const auto& [name, law] : sample_laws()) {
        CAPTURE(name);
        if (name == "linear") {
            // the dashpot jumps at onset: F(0, v) = c v, F(0, 0) = 0
            CHECK(std::get<Linear>(law).force(0, 2.0, m) == Approx(70.0));
            CHECK(std::get<Linear>(law).force(0, 0, m) == 0);
            continue;
        }
        std::visit(
            [](const auto& l) {
                CHECK(l.force(0.0, 0.0, m) == 0);
                CHECK(l.elastic(0.0) == 0);
                CHECK(l.energy(0.0) == 0);
                // every damping term carries a positive power of x: no jump at onset
                CHECK(l.force(0.0, 3.0, m) == 0);
                CHECK(l.force(0.0, -3.0, m) == 0);
            },
            law);
    }
}

TEST_CASE("spow extension: odd, continuous through zero, exact for x > 0") {
    for (double p : {0.25, 0.5, 1.5, 2.5}) {
        CHECK(spow(4.0, p) == Approx(std::pow(4.0, p)));
        CHECK(spow(-4.0, p) == Approx(-std::pow(4.0, p)));
        CHECK(std::abs(spow(1e-12, p) - spow(-1e-12, p)) < 1e-2);
        CHECK(spow(0.0, p) == 0);
    }
    for (const auto& [name, law] : sample_laws()) {
        CAPTURE(name);
        std::visit(
            [](const auto& l) {
                // the force is continuous at x = 0 from both sides and finite beyond it
                double eps = 1e-14;
                CHECK(std::abs(l.force(eps, 0.5, m) - l.force(-eps, 0.5, m)) < 1e-2);
                CHECK(l.elastic(-0.01) == Approx(-l.elastic(0.01)));
                CHECK(l.energy(-0.01) == Approx(l.energy(0.01)));
                CHECK(std::isfinite(l.force(-0.01, -1.0, m)));
            },
            law);
    }
}

TEST_CASE("spow15, spow025, spow05 (square roots) agree with pow to 2 ulp and are odd") {
    // The Tsuji and Kuwabara-Kono forces use these instead of pow; they must
    // be as accurate. Swept over 1e-300 .. 3e200 (where x^1.5 is finite), a
    // point per decade, both signs.
    const auto ulps = [](double a, double b) {
        return std::abs(a - b) / (std::nextafter(std::abs(b), INFINITY) - std::abs(b));
    };
    double worst15 = 0, worst025 = 0, worst05 = 0;
    for (int i = 0; i <= 500; ++i) {
        const double x = std::pow(10.0, -300.0 + i) * (1.0 + 0.37 * (i % 7));
        CAPTURE(x);
        worst15 = std::max(worst15, ulps(spow15(x), std::pow(x, 1.5)));
        worst025 = std::max(worst025, ulps(spow025(x), std::pow(x, 0.25)));
        worst05 = std::max(worst05, ulps(spow05(x), std::pow(x, 0.5)));
        CHECK(spow15(-x) == -spow15(x));
        CHECK(spow025(-x) == -spow025(x));
        CHECK(spow05(-x) == -spow05(x));
    }
    INFO("worst ulps: 1.5 " << worst15 << ", 0.25 " << worst025 << ", 0.5 " << worst05);
    CHECK(worst15 <= 2);
    CHECK(worst025 <= 2);
    CHECK(worst05 <= 2);
    CHECK(spow15(0.0) == 0);
    CHECK(spow025(0.0) == 0);
}
