// The Pareto front and the cheapest choice per target on hand-made points.
#include "studies/pareto.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

using demlab::studies::ParetoPoint;
using namespace demlab::studies;

namespace {
const double inf = std::numeric_limits<double>::infinity();
const double qnan = std::numeric_limits<double>::quiet_NaN();
} // namespace

TEST_CASE("pareto front: dominated points left out, order by cost", "[pareto]") {
    //                 method  dt   error  cost
    std::vector<ParetoPoint> p = {
        {"a", 1, 1e-2, 10},  // 0 front
        {"a", 2, 1e-3, 100}, // 1 front
        {"b", 1, 5e-3, 50},  // 2 front (between 0 and 1)
        {"b", 2, 2e-3, 200}, // 3 dominated by 1 (cheaper and more accurate)
        {"c", 1, 1e-2, 20},  // 4 dominated by 0 (same error, dearer)
        {"c", 2, 1e-4, 100}, // 5 front: same cost as 1, smaller error -> 1 is dominated
        {"d", 1, 1e-1, 5},   // 6 front: cheapest of all
    };
    CHECK(pareto_front(p) == std::vector<std::size_t>{6, 0, 2, 5});
}

TEST_CASE("pareto front: exact ties keep the first point only", "[pareto]") {
    std::vector<ParetoPoint> p = {
        {"a", 1, 1e-3, 10},
        {"b", 1, 1e-3, 10}, // the same point again: not a second front entry
        {"c", 1, 1e-4, 30},
    };
    CHECK(pareto_front(p) == std::vector<std::size_t>{0, 2});
    std::swap(p[0], p[1]); // the first in input order is kept, whichever it is
    const auto f = pareto_front(p);
    REQUIRE(f.size() == 2);
    CHECK(p[f[0]].method == "b");
}

TEST_CASE("pareto front: failed and non-finite points excluded", "[pareto]") {
    std::vector<ParetoPoint> p = {
        {"a", 1, 1e-9, 1, true}, // failed: would dominate everything
        {"b", 1, qnan, 2},       // non-finite error
        {"c", 1, 1e-3, inf},     // non-finite cost
        {"d", 1, 1e-2, 0},       // zero cost is not a measured cost
        {"e", 1, 1e-2, 10},      {"f", 1, 1e-5, 40},
    };
    CHECK(pareto_front(p) == std::vector<std::size_t>{4, 5});
    CHECK_FALSE(usable(p[0]));
    CHECK(usable(p[4]));
    CHECK(pareto_front({}).empty());
}

TEST_CASE("cheapest per target and the runner-up of another method", "[pareto]") {
    std::vector<ParetoPoint> p = {
        {"rk4", 0.1, 1e-3, 40},        // 0
        {"rk4", 0.05, 1e-5, 80},       // 1
        {"verlet", 0.1, 5e-3, 10},     // 2
        {"verlet", 0.01, 5e-5, 100},   // 3
        {"verlet", 0.001, 5e-7, 1000}, // 4
        {"fe", 0.5, 1e-8, 1, true},    // 5 failed: never chosen
        {"gear", 0.1, 1e-3, 40},       // 6 ties with 0 in cost and error: 0 (first) wins
    };
    SECTION("loose target: the cheapest point meeting it") {
        Choice c = cheapest_for(p, 1e-2);
        REQUIRE(c.best);
        CHECK(*c.best == 2);
        REQUIRE(c.runner_up);
        CHECK(*c.runner_up == 0); // rk4 and gear tie; rk4 comes first
        CHECK(c.cost_ratio == Approx(4.0));
    }
    SECTION("tighter target: another method wins") {
        Choice c = cheapest_for(p, 1e-4);
        REQUIRE(c.best);
        CHECK(*c.best == 1);
        REQUIRE(c.runner_up);
        CHECK(*c.runner_up == 3);
        CHECK(c.cost_ratio == Approx(100.0 / 80.0));
    }
    SECTION("only one method reaches it: no runner-up") {
        Choice c = cheapest_for(p, 1e-6);
        REQUIRE(c.best);
        CHECK(*c.best == 4);
        CHECK_FALSE(c.runner_up);
        CHECK(std::isnan(c.cost_ratio));
    }
    SECTION("nobody reaches it (the failed point does not count)") {
        Choice c = cheapest_for(p, 1e-8);
        CHECK_FALSE(c.best);
        CHECK_FALSE(c.runner_up);
    }
    SECTION("a target met exactly counts") {
        Choice c = cheapest_for(p, 5e-3);
        REQUIRE(c.best);
        CHECK(*c.best == 2);
    }
    SECTION("cheapest of one method") {
        CHECK(cheapest_of(p, "verlet", 1e-4) == std::optional<std::size_t>(3));
        CHECK_FALSE(cheapest_of(p, "fe", 1.0));
        CHECK_FALSE(cheapest_of(p, "rk4", 1e-6));
    }
}

TEST_CASE("cost at equal accuracy: interpolated in log error - log cost along the ladder",
          "[pareto]") {
    //  a second-order method: error 1e-2, 1e-4 at cost 10, 100 (coarse to fine);
    //  a point of another method in between changes nothing
    std::vector<ParetoPoint> p = {
        {"a", 0.1, 1e-2, 10},
        {"b", 0.05, 1e-3, 7},
        {"a", 0.01, 1e-4, 100},
        {"a", 0.001, 1e-6, 1000},
    };
    const EqualAccuracy e = cost_at(p, "a", 1e-3); // halfway in log error: sqrt(10 * 100)
    CHECK(e.cost == Approx(std::sqrt(1000.0)).epsilon(1e-12));
    CHECK_FALSE(e.bound);
    CHECK(e.dt_coarse == 0.1);
    CHECK(e.dt_fine == 0.01);
    CHECK(cost_at(p, "a", 1e-4).cost == Approx(100)); // a measured point: its own cost
    // the coarsest point already meets it: its cost, marked as an upper bound
    const EqualAccuracy b = cost_at(p, "a", 0.05);
    CHECK(b.cost == 10);
    CHECK(b.bound);
    CHECK(std::isnan(cost_at(p, "a", 1e-7).cost)); // never reached: no extrapolation
    CHECK(std::isnan(cost_at(p, "c", 1e-2).cost)); // no such method
}

TEST_CASE("cost at equal accuracy: the first crossing in step order, failed points skipped",
          "[pareto]") {
    std::vector<ParetoPoint> p = {
        {"a", 0.001, 1e-5, 80},     // listed first but the finest step
        {"a", 0.1, 1e-1, 1},        //
        {"a", 0.05, 1e-9, 2, true}, // failed: not a crossing
        {"a", 0.01, 1e-3, 10},      // first to meet 2e-3, bracket with dt 0.1
        {"a", 0.005, 3e-3, 15},     // error up again (phase-modulated): not used
    };
    const EqualAccuracy e = cost_at(p, "a", 2e-3);
    CHECK(e.dt_coarse == 0.1);
    CHECK(e.dt_fine == 0.01);
    const double s = std::log(2e-3 / 1e-1) / std::log(1e-3 / 1e-1);
    CHECK(e.cost == Approx(std::exp(s * std::log(10.0))).epsilon(1e-12));
}
