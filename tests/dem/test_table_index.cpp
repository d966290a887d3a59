// The constant-time motion-table lookup (dem/table_index.hpp) against the
// search-based functions it replaces in the stepper (table::table_covers,
// table::interpolate, common/table_file.hpp): the same coverage decision, the
// same stencils and bit-identical increments, on random states inside and
// outside both grids, at every cell's centre, on the nodes and the grid's
// edges; and the lookup's stored repeats equal to the step given each call.
#include "dem/table_index.hpp"
#include "dem/table_motion.hpp"
#include "reference/table_builder.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <random>
#include <vector>

using namespace demlab;

namespace {

constexpr double m = 40, k = 2000, a = 0.4;

std::shared_ptr<const table::MotionTable> example_table() {
    static const auto t = [] {
        reference::MotionSpec spec{Tsuji{k, a}, m, 0.02, 6.0};
        spec.accuracy = 1e-3;
        return std::make_shared<const table::MotionTable>(reference::build_motion_table(spec));
    }();
    return t;
}

bool same_stencil(const table::Stencil& p, const table::Stencil& q) {
    return p.b == q.b && p.w[0] == q.w[0] && p.w[1] == q.w[1] && p.w[2] == q.w[2] &&
           p.w[3] == q.w[3];
}

// One contact-grid state: the index decides as table_covers does and, where
// it serves, interpolates exactly as table::interpolate. Returns whether covered.
bool check_contact_state(const table::MotionTable& t, const dem::MotionIndex& ix, double x,
                         double v) {
    const bool old = table::table_covers(t, x, v);
    bool now = ix.inside(x, v);
    if (now) {
        const dem::GridCell c = ix.contact().cell(x, v);
        const table::Grid& g = t.contact;
        CHECK(same_stencil(c.sx, table::stencil((g.u_of(x) - g.x.lo) / g.x.step, g.x.n)));
        CHECK(same_stencil(c.sv, table::stencil((v - g.v.lo) / g.v.step, g.v.n)));
        now = ix.covered(c);
        if (now) {
            const table::Increment p = ix.contact().interpolate(c);
            const table::Increment q = table::interpolate(g, x, v);
            CHECK(p.dv == q.dv);
            CHECK(p.dx == q.dx);
        }
    }
    INFO("x = " << x << ", v = " << v);
    CHECK(now == old);
    return old;
}

} // namespace

TEST_CASE("table index: coverage and contact-grid increments equal the search's, random "
          "states in and out of range") {
    const auto t = example_table();
    const dem::MotionIndex ix(*t);
    std::mt19937_64 rng(19);
    std::uniform_real_distribution<double> ux(-0.05, 1.2), uv(-1.3, 1.3);
    long covered = 0, refused = 0;
    for (int n = 0; n < 20000; ++n) {
        const double x = t->x_max * ux(rng), v = t->v_max * uv(rng);
        if (x <= 0) continue; // the onset grid's states (below)
        (check_contact_state(*t, ix, x, v) ? covered : refused)++;
    }
    // Both outcomes occur (the strip and the outside are refused).
    CHECK(covered > 1000);
    CHECK(refused > 1000);
}

TEST_CASE("table index: every cell's centre, every node and the grid's edges") {
    const auto t = example_table();
    const dem::MotionIndex ix(*t);
    const table::Grid& g = t->contact;
    std::vector<double> xs, vs;
    for (int i = 0; i < g.x.n; ++i) {
        xs.push_back(g.x_of(g.x.at(i)));
        if (i + 1 < g.x.n) xs.push_back(g.x_of(g.x.at(i) + 0.5 * g.x.step));
    }
    for (int j = 0; j < g.v.n; ++j) {
        vs.push_back(g.v.at(j));
        if (j + 1 < g.v.n) vs.push_back(g.v.at(j) + 0.5 * g.v.step);
    }
    // Just outside: overlap past x_max, rates past +-v_max, the smallest overlaps.
    for (double x : {std::nextafter(g.x_scale, 2 * g.x_scale), 1e-300, 4.9e-324})
        xs.push_back(x);
    for (double v : {std::nextafter(g.v.hi(), 1e9), std::nextafter(g.v.lo, -1e9)})
        vs.push_back(v);
    long n = 0;
    for (double x : xs)
        for (double v : vs)
            if (x > 0) check_contact_state(*t, ix, x, v), ++n;
    CHECK(n > 1000);
    // NaN is neither inside nor covered, as with table_covers.
    CHECK_FALSE(ix.inside(std::nan(""), 0.0));
    CHECK_FALSE(table::table_covers(*t, std::nan(""), 0.0));
}

TEST_CASE("table index: onset-grid increments equal table::interpolate, edges included") {
    // The stepper reads the onset grid for sigma in [0, 1] (touching within
    // the step) and 0 < v <= v_max (faster: the curve).
    const auto t = example_table();
    const dem::MotionIndex ix(*t);
    const table::Grid& g = t->onset;
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> us(0.0, 1.0), uv(0.0, 1.0);
    std::vector<std::pair<double, double>> states;
    for (int n = 0; n < 5000; ++n)
        states.emplace_back(us(rng), t->v_max * uv(rng));
    for (double sigma : {0.0, 1.0, 0.5})
        for (double v : {4.9e-324, 1e-12, t->v_max, g.v_of(g.v.at(1))})
            states.emplace_back(sigma, v);
    for (const auto& [sigma, v] : states) {
        const table::Increment p = ix.onset().interpolate(sigma, v);
        const table::Increment q = table::interpolate(g, sigma, v);
        INFO("sigma = " << sigma << ", v = " << v);
        CHECK(p.dv == q.dv);
        CHECK(p.dx == q.dx);
    }
}

TEST_CASE("motion lookup: the run's step given once equals the step given each call") {
    const auto t = example_table();
    const double dt = t->dt;
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> ux(-0.3, 1.1), uv(-1.1, 1.1);
    for (double h : {dt, 3 * dt, 2.5 * dt, 0.4 * dt}) {
        const dem::MotionLookup once(t, h), each(t);
        for (int n = 0; n < 500; ++n) {
            const double x = t->x_max * ux(rng), v = t->v_max * uv(rng);
            const dem::TableStep p = once.step(x, v), q = each.step(x, v, h);
            INFO("h = " << h << ", x = " << x << ", v = " << v);
            CHECK(p.status == q.status);
            CHECK(p.inc.dv == q.inc.dv);
            CHECK(p.inc.dx == q.inc.dx);
        }
    }
}
