// Scales the reference cannot resolve are refused before integrating
// (issue 14, item 6), and CVODE's own text in a failure states the real
// simulated time (item 7).
#include "common/errors.hpp"
#include "exact.hpp"
#include "reference/scales.hpp"
#include "reference/solver.hpp"
#include "reference/sundials.hpp"
#include "scenes.hpp"

#include <catch2/catch.hpp>

#include <regex>
#include <string>

using namespace demlab;

namespace {
const double m = test::sphere_mass(1000, 0.01);
constexpr double k = 1e5, u0 = 4.0;

std::string refusal(const Scene& s) {
    try {
        reference::solve(s, reference::Options{});
    } catch (const NumericalError& e) {
        return e.what();
    }
    return "";
}
} // namespace

TEST_CASE("scales: a contact too short or too shallow for double precision is refused") {
    const double tc = test::exact::power_duration(m, k, 1.5, u0);
    auto danby = [&](double mass, double stiff, double rq) {
        return test::two_spheres(PowerLaw{stiff, 1.5}, mass, 0.01, rq, u0, 0.01, 3 * tc, tc / 10);
    };
    REQUIRE(refusal(danby(m, k, 0.1)).empty()); // Danby's scene itself runs

    // mass 1e-300: t_c ~ 1e-122 s (the onset was reported 70 orders late)
    for (const Scene& s : {danby(1e-300, k, 0.1), danby(m, 1e300, 0.1)}) {
        const std::string what = refusal(s);
        CAPTURE(what);
        CHECK_THAT(what, Catch::Contains("contact p-q"));
        CHECK_THAT(what, Catch::Contains("collision time, about"));
        CHECK_THAT(what, Catch::Contains("below 1e-12 x end_time"));
        CHECK_THAT(what, Catch::Contains("before integrating"));
    }
    // The same contact between bodies of 1e10 m: the overlap 3.7e-3 m is
    // 3.7e-13 of the radius sum.
    const std::string what = refusal(danby(m, k, 1e10));
    CAPTURE(what);
    CHECK_THAT(what, Catch::Contains("contact p-q"));
    CHECK_THAT(what, Catch::Contains("maximum overlap, about 0.00"));
    CHECK_THAT(what, Catch::Contains("below 1e-12 x the contact's radius sum"));
}

TEST_CASE("scales: CVODE's text in a late failure states the real simulated time") {
    // A ball dropped onto a floor; CVODE is allowed few steps per call, so
    // it fails inside the contact, after the restart at the onset. CVODE's
    // own text counts time from that restart ("At t = 1.2e-05, mxstep
    // steps taken"); the message must state times after the onset only.
    const double g = 9.81, r = 0.01, drop = 0.04;
    const Scene s =
        test::ball_on_wall(Linear{1e4, 0.05}, 0.01, r, 0.0, drop, 0.2, 0.2, Vec3(0, -g, 0));
    const double onset = std::sqrt(2 * drop / g);
    bool late = false;
    for (long steps = 10; steps <= 5000 && !late; steps *= 2) {
        reference::Options opt;
        opt.max_steps = steps;
        std::string what;
        try {
            reference::solve(s, opt);
            break; // enough steps: no failure at all
        } catch (const NumericalError& e) {
            what = e.what();
        }
        std::smatch at;
        REQUIRE(std::regex_search(what, at, std::regex(R"( at t = ([-+0-9.e]+) s)")));
        if (std::stod(at[1].str()) <= onset) continue; // failed in the flight
        late = true;
        CAPTURE(what);
        CHECK_THAT(what, Catch::Contains("CV_TOO_MUCH_WORK"));
        CHECK_THAT(what, !Catch::Contains("At t = "));
        // Every time named, ours and CVODE's, is after the onset.
        const std::regex t_eq(R"(\bt = ([-+0-9.e]+))");
        int n = 0;
        for (std::sregex_iterator i(what.begin(), what.end(), t_eq), e; i != e; ++i, ++n)
            CHECK(std::stod((*i)[1].str()) > onset);
        CHECK(n >= 1);
    }
    CHECK(late);
}

TEST_CASE("scales: CVODE's local times are translated, its stale prefix dropped") {
    // The texts of CV_ERR_FAILURE and of CV_ILL_INPUT from cvRcheck2, as
    // CVODE 6.4 words them, 1.2 s after the last restart.
    using reference::sun::cvode_text;
    CHECK(cvode_text("CVode: At t = 0 and h = 1.05716e-162, the error test failed repeatedly or "
                     "with |h| = hmin.",
                     1.2) == "CVode: the error test failed repeatedly or with |h| = hmin. (step "
                             "size h = 1.05716e-162 s)");
    CHECK(cvode_text("cvRcheck2: Root found at and very near t = 0.00136929.", 1.2) ==
          "cvRcheck2: Root found at and very near t = 1.20136929 s.");
    CHECK(cvode_text("CVode: tout = 0.5 too close to t0 = 0 to start integration.", 1.2) ==
          "CVode: tout = 1.7 s too close to t0 = 1.2 s to start integration.");
}
