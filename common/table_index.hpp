// Constant-time lookups in a motion table's grids (the hot half of
// table_motion.hpp). What the search-free lookup needs is computed once when
// a table is loaded, never stored in the file:
//  - per grid cell, the 16 coefficients of its bicubic Catmull-Rom
//    polynomial in the cell's local coordinates, for dv and dx as (dv, dx)
//    pairs: a lookup finds the cell by arithmetic (no search) and evaluates
//    by Horner's rule, 2-wide, with no stencil weights to form; the end
//    cells' third-order stencils are in their coefficients;
//  - for the power x axes (p = 2, 4), the cell edges and a bucket index
//    over the overlap's floating-point bits (root_cell), so that the
//    contact grid's cell, hence the coefficients' loads, need not wait for
//    the axis' square roots;
//  - for the contact grid, the coverage test of table_covers as one
//    integer per row of cells: the first cell whose stencil's nodes, less
//    the margin, lie clear of the separation strip on all 4 of its rate
//    rows. A state is covered when its cell is at least that: one load and
//    one compare instead of a power and a loop over the rows.
// The cells and the coverage decision are exactly those of the search-based
// functions of common/table_file.hpp; the values equal interpolate's
// up to rounding (tests/dem/test_table_index.cpp, on random and edge
// states). The file format is unchanged. Memory: 256 bytes per cell, 16
// times the nodes' (docs/table-method.md).
#pragma once
#include "common/table_file.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace demlab::table {

/// The cell of a state in a grid: node indices (ix, iv) of its lower corner
/// (clamped to the grid as table::stencil clamps them) and the local
/// coordinates s, r in node units (in [0, 1] inside the grid; outside, the
/// end cell's polynomial continues, as the clamped stencil does).
struct GridCell {
    int ix, iv;
    double s, r;
};

/// One grid's coordinates and, per cell, the coefficients of its bicubic
/// (Catmull-Rom) polynomial in (s, r) for dv and dx together.
class GridIndex {
public:
    GridIndex() = default;
    explicit GridIndex(const Grid& g);
    // Moves keep the buffer and its alignment; a copy would not.
    GridIndex(GridIndex&&) = default;
    GridIndex& operator=(GridIndex&&) = default;
    GridIndex(const GridIndex&) = delete;
    GridIndex& operator=(const GridIndex&) = delete;

    /// The cell of (x, v): the node positions interpolate computes.
    GridCell cell(double x, double v) const {
        const double u = node(x_, x, true), w = node(v_, v, false);
        const int ix = clamp_cell(u, axes_.x.n), iv = clamp_cell(w, axes_.v.n);
        return {ix, iv, u - ix, w - iv};
    }
    /// cell(x, v) for a grid whose rate axis is plain v (the contact grid,
    /// which MotionIndex checks) and a state with x >= 0 and v >= the axis'
    /// lower end (MotionIndex::inside): the same value, without the test of
    /// the rate axis' kind and of a negative node on the hot path (u and w
    /// are then > -1, which truncates to 0 as the clamp would).
    /// On a power axis (p = 2, 4) the cell's x index comes from the node
    /// index (root_cell), not from the roots, so the coefficients' loads
    /// need not wait for the two square roots, which only give s.
    GridCell cell_plain_v(double x, double v) const {
        const double w = v * v_.k + v_.c;
        const int iv = clamp_top(w, axes_.v.n);
        if (x_.p == 4 || x_.p == 2) {
            const double y = x * x_.k;
            const int ix = root_cell(y);
            const double u = x_.p == 4 ? root(root(y)) : root(y);
            return {ix, iv, u - ix, w - iv};
        }
        const double u = node(x_, x, true);
        const int ix = clamp_top(u, axes_.x.n);
        return {ix, iv, u - ix, w - iv};
    }
    /// min(trunc(root_p(y)), n - 2) for y = x k >= 0 of a state with x <= the
    /// axis' scale, without computing the root: the bucket of y's exponent
    /// and leading mantissa bits holds the cell of its lowest value, and a
    /// bucket holds at most one cell edge, so one compare with the next
    /// edge (the smallest y whose root reaches it) decides.
    int root_cell(double y) const {
        std::int64_t b;
        std::memcpy(&b, &y, sizeof b);
        b = (b >> shift_) - base_;
        const int j = bucket_[static_cast<std::size_t>(b < 0 ? 0 : b)];
        return j + (y >= edge_[static_cast<std::size_t>(j) + 1]);
    }
    bool plain_v() const { return v_.p == 1; }
    /// The cell's polynomial at (s, r): interpolate's value up to
    /// rounding ((dv, dx) as a pair). Horner in r per power of s first, then
    /// in s: r comes from v at once, s from the x axis' roots, which are the
    /// longest part of the lookup's dependency chain, so only the last three
    /// Horner levels wait for them.
    Increment interpolate(const GridCell& c) const {
        using v2 = double __attribute__((vector_size(16)));
        const double* p =
            store_.data() + off_ + 32 * (static_cast<std::size_t>(c.iv) * cells_x_ + c.ix);
        auto at = [p](int k) {
            v2 q;
            std::memcpy(&q, p + 2 * k, sizeof q);
            return q;
        };
        v2 row[4];
        for (int a = 0; a < 4; ++a)
            row[a] = ((at(12 + a) * c.r + at(8 + a)) * c.r + at(4 + a)) * c.r + at(a);
        const v2 r = ((row[3] * c.s + row[2]) * c.s + row[1]) * c.s + row[0];
        return {r[0], r[1]};
    }
    Increment interpolate(double x, double v) const { return interpolate(cell(x, v)); }
    const Grid& axes() const { return axes_; } // coordinates only (no values)

private:
    /// An axis in node units without divisions: for the grids' power axes
    /// from 0 (u = (y / scale)^(1/p), p = 2 or 4), u / step = root_p(y k)
    /// with k = 1 / (scale step^p); for a plain axis (p = 1), y k + c. Other
    /// axes (not built by demlab) through Grid's u_of / w_of.
    struct NodeAxis {
        int p = 0; // 1, 2, 4; 0: general
        double k = 0, c = 0;
    };
    static NodeAxis node_axis(const Axis& a, double scale, double power, bool scaled);
    /// root_p(y): the node coordinate of a power axis (p = 2, 4).
    static double root_p(double y, int p) { return p == 4 ? root(root(y)) : root(y); }
    /// Builds edge_ and bucket_ for the x axis (p = 2, 4).
    void index_x_cells();
    double node(const NodeAxis& n, double y, bool x_axis) const {
        switch (n.p) {
        case 1:
            return y * n.k + n.c;
        case 2:
            return root(y * n.k);
        case 4:
            return root(root(y * n.k));
        default:
            return x_axis ? (axes_.u_of(y) - axes_.x.lo) / axes_.x.step
                          : (axes_.w_of(y) - axes_.v.lo) / axes_.v.step;
        }
    }

    /// std::sqrt's value without its errno branch (the build keeps
    /// -fmath-errno, so std::sqrt tests its argument and may call libm):
    /// sqrtsd, correctly rounded like std::sqrt.
    static double root(double y) {
#if defined(__SSE2__)
        return _mm_cvtsd_f64(_mm_sqrt_sd(_mm_setzero_pd(), _mm_set_sd(y)));
#else
        return std::sqrt(y);
#endif
    }
    /// clamp_cell for u > -1 (truncation gives >= 0).
    static int clamp_top(double u, int n) {
        const int i = static_cast<int>(u);
        return i > n - 2 ? n - 2 : i;
    }
    /// table::stencil's cell: truncation, clamped to [0, n - 2].
    static int clamp_cell(double u, int n) {
        const int i = static_cast<int>(u);
        return i < 0 ? 0 : (i > n - 2 ? n - 2 : i);
    }

    Grid axes_; // dv, dx left empty
    NodeAxis x_, v_;
    std::size_t cells_x_ = 0;
    // Per cell (row by row of iv, then ix), 16 (dv, dx) pairs: the
    // coefficient of s^a r^b at pair 4 b + a, from store_[off_] (off_ makes
    // it 64-byte aligned, so one cell is 4 cache lines).
    std::vector<double> store_;
    std::size_t off_ = 0;
    // root_cell's index of the x axis (power axes): edge_[i] the smallest y
    // with root_p(y) >= i for i = 1 ... n - 2, edge_[n - 1] = infinity (the
    // clamp); bucket_[b] the cell of the lowest y whose bits, shifted right
    // by shift_, are b + base_ (buckets below the first: the first).
    std::vector<double> edge_;
    std::vector<int> bucket_;
    int shift_ = 0;
    std::int64_t base_ = 0;
};

/// A motion table's contact and onset grids with the coverage thresholds.
class MotionIndex {
public:
    MotionIndex() = default;
    /// Throws InputError when the contact grid's rate axis is not plain v
    /// (the coverage test assumes it, as table_covers does).
    explicit MotionIndex(const MotionTable& t);

    /// Whether the contact grid serves a state inside it (what
    /// table_covers decides), from its cell: ix at least the first
    /// covered cell of its rate row of cells.
    bool covered(const GridCell& c) const { return c.ix >= first_[c.iv]; }
    /// The contact grid's cell of a state inside it with x > 0 (contact().cell,
    /// its rate axis plain v).
    GridCell contact_cell(double x, double v) const { return contact_.cell_plain_v(x, v); }
    bool inside(double x, double v) const { return x <= x_max_ && v >= v_lo_ && v <= v_hi_; }
    const GridIndex& contact() const { return contact_; }
    const GridIndex& onset() const { return onset_; }
    /// first_[iv]: the smallest covered ix on cell row iv (x nodes count: none).
    const std::vector<int>& thresholds() const { return first_; }
    MotionIndex(MotionIndex&&) = default;
    MotionIndex& operator=(MotionIndex&&) = default;

private:
    GridIndex contact_, onset_;
    std::vector<int> first_;
    double x_max_ = 0, v_lo_ = 0, v_hi_ = 0;
};

/// Builds t.index from the table's grids, strip and margin (the file
/// reader and the builder call it; after changing those, call it again).
void index_table(MotionTable& t);

} // namespace demlab::table
