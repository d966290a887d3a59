// The normalised single-contact curves of the table method
// (reference/table_curve.cpp): closed forms, monotonic z, interpolation
// error checked independently, unsupported laws refused.
#include "common/closed_forms.hpp"
#include "common/errors.hpp"
#include "reference/table_builder.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <string>

using namespace demlab;

namespace {
// The figure docs/table-method.md states for every curve.
constexpr double stated_interp_error = 1e-8;

void require_monotonic(const table::Curve& c) {
    for (std::size_t i = 1; i < c.t.size(); ++i) {
        REQUIRE(c.z[i] <= c.z[i - 1]);
        REQUIRE(c.form.phase(c.x[i], c.v[i]) > c.form.phase(c.x[i - 1], c.v[i - 1]));
    }
}
} // namespace

TEST_CASE("tsuji curves: restitution exp(-pi a / sqrt(5 - a^2)), z monotonic, interpolation "
          "error below the stated figure") {
    for (double a : {0.0, 0.4, 0.9, 1.5}) {
        CAPTURE(a);
        const table::Curve c = reference::build_curve(table::NormalForm{1.5, 0.25, 1.0, a});
        REQUIRE(c.ended);
        CHECK(c.restitution() == Approx(closed_form::tsuji_restitution_claim(a)).epsilon(1e-9));
        CHECK(c.z.front() == 1.0);
        CHECK(c.z.back() == Approx(-1.0).margin(1e-12));
        require_monotonic(c);
        CHECK(c.interp_error < stated_interp_error);
        const double independent = reference::check_curve(c, 3000);
        CHECK(independent < stated_interp_error);
        CHECK(independent <= 2 * c.interp_error);
    }
}

TEST_CASE("hertz curve: the elastic maximum overlap and collision time of Danby's appendix") {
    const table::Normalisation n = table::normalise(Hertz{1e5}, 2.0);
    const table::Curve c = reference::build_curve(n.form);
    // Normalised: m = k = v0 = 1.
    CHECK(c.x_peak == Approx(closed_form::power_max_overlap(1, 1, 1.5, 1)).epsilon(1e-11));
    CHECK(c.t_end() == Approx(closed_form::power_collision_time(1, 1, 1.5, 1)).epsilon(1e-10));
    CHECK(c.restitution() == Approx(1.0).epsilon(1e-10));
    require_monotonic(c);
}

TEST_CASE("linear curves: both end rules against the closed forms (Schwager & Poeschel)") {
    const double m = 40, k = 2000;
    for (double zeta : {0.1, 0.5, 0.9})
        for (EndRule end : {EndRule::overlap, EndRule::force}) {
            CAPTURE(zeta, table::to_string(end));
            const double c_dash = 2 * zeta * std::sqrt(m * k);
            const Law law = Linear{k, c_dash, end};
            const table::Curve c = reference::build_curve(law, m);
            REQUIRE(c.form.lambda == Approx(2 * zeta));
            CHECK(c.restitution() ==
                  Approx(closed_form::linear_restitution(m, k, c_dash, end)).epsilon(1e-9));
            // Normalised duration: t_c * sqrt(k/m).
            CHECK(c.t_end() ==
                  Approx(closed_form::linear_duration(m, k, c_dash, end) * std::sqrt(k / m))
                      .epsilon(1e-9));
            require_monotonic(c);
            CHECK(reference::check_curve(c, 2000) < stated_interp_error);
        }
}

TEST_CASE("normal forms: general with tsuji's exponents is tsuji; speed-dependent laws refused "
          "by name") {
    const double m = 40, k = 2000, a = 0.4;
    const table::Normalisation g =
        table::normalise(General{k, 1.5, a * std::sqrt(m * k), 0.25, 1.0}, m);
    CHECK(g.form.lambda == Approx(a).epsilon(1e-14));
    CHECK(g.form.alpha == 1.5);
    CHECK(g.k_over_m == Approx(k / m));
    // L = (m v0^2 / k)^(2/5) and back.
    CHECK(g.length(3.0) == Approx(std::pow(m * 9 / k, 0.4)));
    CHECK(g.speed_from_length(g.length(3.0)) == Approx(3.0).epsilon(1e-14));

    auto message = [&](const Law& law) {
        try {
            table::normalise(law, m);
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string("accepted");
    };
    // One curve cannot serve a law whose normalised damping keeps the
    // impact speed (a family does: normalise_family, test_table_speed.cpp).
    const std::string kk = message(KuwabaraKono{k, 10});
    CHECK(kk.find("'kuwabara-kono' is not supported here by the table method") !=
          std::string::npos);
    CHECK(kk.find("v0^0.2") != std::string::npos);
    const std::string gen = message(General{k, 1.5, 10, 0.5, 1});
    CHECK(gen.find("'general'") != std::string::npos);
    CHECK(gen.find("depends on the impact speed") != std::string::npos);
    const table::Normalisation f = table::normalise_family(KuwabaraKono{k, 10}, m);
    CHECK(f.exponent == Approx(0.2));
    CHECK(f.form.lambda == Approx(10 / (std::pow(m, 0.4) * std::pow(k, 0.6))));
    CHECK(f.lambda_at(32.0) == Approx(2 * f.form.lambda));
    CHECK(message(PowerLaw{k, 1.5}) == "accepted");
    CHECK(message(Hertz{k}) == "accepted");
}

TEST_CASE("z not monotonic (attractive total force): refused naming the law and parameters") {
    // tsuji: z turns back once a^2 > 5; linear: once zeta > 1 (overdamped).
    for (auto [name, law] : {std::pair<std::string, Law>{"tsuji", Tsuji{2000, 2.5}},
                             {"linear", Linear{2000, 2 * 1.2 * std::sqrt(40 * 2000.0)}}}) {
        CAPTURE(name);
        try {
            reference::build_curve(law, 40);
            FAIL("accepted a curve whose z is not monotonic");
        } catch (const InputError& e) {
            const std::string s = e.what();
            CHECK(s.find("law '" + name + "'") != std::string::npos);
            CHECK(s.find("not monotonic") != std::string::npos);
            CHECK(s.find("k = 2000") != std::string::npos);
        }
    }
    // Just below the tsuji limit it is monotonic and still ends.
    const table::Curve c = reference::build_curve(Tsuji{2000, 2.2}, 40);
    CHECK(c.ended);
    require_monotonic(c);
}
