// The curve's derived samples (table::SampleCache): computed once per loaded
// curve, on first use, shared by every lookup of it and by concurrent
// readers; a copy of the curve derives its own; the values are those
// derive_samples computes, so lookups step exactly as before.
#include "common/laws.hpp"
#include "common/table_file.hpp"
#include "dem/table_curve.hpp"
#include "reference/table_builder.hpp"

#include <catch2/catch.hpp>

#include <memory>
#include <thread>
#include <vector>

using namespace demlab;

TEST_CASE("a curve's phases and accelerations are derived once and shared by its lookups") {
    const Law law = Tsuji{2000, 0.4, EndRule::overlap};
    const double m = 40;
    auto curve = std::make_shared<const table::Curve>(reference::build_curve(law, m));
    const table::CurveSamples& d = curve->samples();
    CHECK(&curve->samples() == &d); // kept, not derived again
    const table::CurveSamples fresh = table::derive_samples(*curve);
    REQUIRE(d.phase.size() == curve->t.size());
    CHECK(d.phase == fresh.phase);
    CHECK(d.acc == fresh.acc);
    for (std::size_t i = 1; i < d.phase.size(); ++i)
        REQUIRE(d.phase[i] > d.phase[i - 1]); // what the phase search relies on

    // A copy (which a builder may change) starts without them.
    auto copy = std::make_shared<const table::Curve>(*curve);
    const std::vector<const table::CurveSamples*> seen = [&] {
        std::vector<const table::CurveSamples*> out(4);
        std::vector<std::thread> threads;
        for (std::size_t k = 0; k < out.size(); ++k)
            threads.emplace_back([&, k] { out[k] = &copy->samples(); });
        for (auto& t : threads)
            t.join();
        return out;
    }();
    for (const table::CurveSamples* p : seen)
        CHECK(p == seen.front()); // concurrent first uses derive one set
    CHECK(seen.front() != &d);
    CHECK(seen.front()->acc == d.acc);

    // Two lookups of one curve and one of its copy step identically.
    const double km = table::normalise(law, m).k_over_m;
    const dem::CurveLookup a(curve, km), b(curve, km), c(copy, km);
    for (double x : {1e-4, 3e-3, 2e-2})
        for (double v : {-3.0, -0.5, 0.7, 4.0}) {
            const dem::TableStep p = a.step(x, v, 0.01), q = b.step(x, v, 0.01),
                                 r = c.step(x, v, 0.01);
            CHECK(p.status == r.status);
            CHECK(p.inc.dv == q.inc.dv);
            CHECK(p.inc.dv == r.inc.dv);
            CHECK(p.inc.dx == r.inc.dx);
        }
}
