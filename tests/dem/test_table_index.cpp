// The constant-time motion-table lookup (dem/table_index.hpp) against the
// search-based functions it replaces in the stepper (table::table_covers,
// table::interpolate, common/table_file.hpp): the same coverage decision,
// the same cell (but within rounding of a cell edge) and the same increments
// up to rounding (the per-cell polynomials sum in another order, the node
// coordinates are multiplied where the search divides), on random states inside and outside
// both grids, at every cell's centre, on the nodes and the grid's edges;
// and the lookup's stored repeats equal to the step given each call.
#include "common/table_index.hpp"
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

// Rounding allowed between the cell polynomial and the stencil sums, as a
// fraction of the table's largest entry (measured: below 1e-15).
constexpr double rounding = 1e-14;
double worst = 0; // largest difference seen / scale, printed by the last case

long boundary = 0; // states whose cell differs from the search's (on a cell edge)

// The node coordinates agree with the search's (u, w: (u_of(x) - lo) / step)
// up to rounding (the index multiplies where the search divides), hence the
// same cell, except within rounding of a cell edge: returns false there.
bool check_cell(const table::GridCell& c, const table::Grid& g, double u, double w) {
    auto base = [](int i, int n) { return i == 0 ? 0 : (i == n - 2 ? n - 4 : i - 1); };
    auto at_edge = [](double y) {
        return std::abs(y - std::round(y)) <= 1e-12 * (1 + std::abs(y));
    };
    CHECK(std::abs(c.ix + c.s - u) <= 1e-13 * (1 + std::abs(u)));
    CHECK(std::abs(c.iv + c.r - w) <= 1e-13 * (1 + std::abs(w)));
    const bool same = base(c.ix, g.x.n) == table::stencil(u, g.x.n).b &&
                      base(c.iv, g.v.n) == table::stencil(w, g.v.n).b;
    if (!same) {
        ++boundary;
        CHECK((at_edge(u) || at_edge(w)));
    }
    return same;
}

void check_same(const table::Increment& p, const table::Increment& q, const table::MotionTable& t) {
    const double e =
        std::max(std::abs(p.dv - q.dv) / t.scale_dv, std::abs(p.dx - q.dx) / t.scale_dx);
    worst = std::max(worst, e);
    CHECK(e <= rounding);
}

// One contact-grid state: the index decides as table_covers does and, where
// it serves, interpolates exactly as table::interpolate. Returns whether covered.
bool check_contact_state(const table::MotionTable& t, const table::MotionIndex& ix, double x,
                         double v) {
    const bool old = table::table_covers(t, x, v);
    bool now = ix.inside(x, v);
    if (now) {
        const table::GridCell c = ix.contact().cell(x, v);
        // the stepper's contact_cell (rate axis known plain) is the same cell, bit for bit
        const table::GridCell d = ix.contact_cell(x, v);
        CHECK((d.ix == c.ix && d.iv == c.iv && d.s == c.s && d.r == c.r));
        const table::Grid& g = t.contact;
        const bool same =
            check_cell(c, g, (g.u_of(x) - g.x.lo) / g.x.step, (v - g.v.lo) / g.v.step);
        now = ix.covered(c);
        if (now) check_same(ix.contact().interpolate(c), table::interpolate(g, x, v), t);
        // On a cell edge either neighbour's decision is the search's up to rounding.
        if (!same) return old;
    }
    INFO("x = " << x << ", v = " << v);
    CHECK(now == old);
    return old;
}

} // namespace

TEST_CASE("table index: coverage and contact-grid increments equal the search's, random "
          "states in and out of range") {
    const auto t = example_table();
    const table::MotionIndex ix(*t);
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
    const table::MotionIndex ix(*t);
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

TEST_CASE("table index: the contact cell from the node index is the roots' cell, at every "
          "cell edge of power axes 2 and 4") {
    // cell_plain_v finds the x cell without the square roots (root_cell);
    // cell finds it by truncating the roots. Both must give the same cell
    // and local coordinates, bit for bit, on both sides of every edge, for
    // axes fine enough to need many mantissa bits in the node index.
    for (const double power : {2.0, 4.0})
        for (const int nx : {4, 129, 2049}) {
            table::Grid g;
            g.x = {0, 1.0 / (nx - 1), nx};
            g.v = {-2, 0.5, 9};
            g.x_scale = 3e-3, g.x_power = power;
            g.dv.assign(static_cast<std::size_t>(nx) * 9, 1.0);
            g.dx = g.dv;
            const table::GridIndex ix(g);
            long states = 0, crossings = 0;
            for (int i = 0; i < nx; ++i) {
                double x = g.x_of(g.x.at(i));
                for (int k = 0; k < 6; ++k)
                    x = std::nextafter(x, 0.0);
                int last = -1;
                for (int k = 0; k < 13; ++k, x = std::nextafter(x, 1.0)) {
                    if (!(x > 0 && x <= g.x_scale)) continue;
                    const table::GridCell c = ix.cell(x, 0.3), d = ix.cell_plain_v(x, 0.3);
                    INFO("power " << power << ", " << nx << " nodes, node " << i << ", x = " << x);
                    CHECK((d.ix == c.ix && d.iv == c.iv && d.s == c.s && d.r == c.r));
                    crossings += last >= 0 && c.ix != last;
                    last = c.ix;
                    ++states;
                }
            }
            // the states straddle the edges: the cell changes at every
            // interior node (none at the last, clamped)
            CHECK(states > 12 * (nx - 1));
            CHECK(crossings == nx - 2);
        }
}

TEST_CASE("table index: onset-grid increments equal table::interpolate, edges included") {
    // The stepper reads the onset grid for sigma in [0, 1] (touching within
    // the step) and 0 < v <= v_max (faster: the curve).
    const auto t = example_table();
    const table::MotionIndex ix(*t);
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
        INFO("sigma = " << sigma << ", v = " << v);
        const table::GridCell c = ix.onset().cell(sigma, v);
        (void)check_cell(c, g, (g.u_of(sigma) - g.x.lo) / g.x.step,
                         (g.w_of(v) - g.v.lo) / g.v.step);
        check_same(ix.onset().interpolate(c), table::interpolate(g, sigma, v), *t);
    }
    WARN("largest difference from table::interpolate: " << worst << " of the largest entry; "
                                                        << boundary << " states on a cell edge");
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
