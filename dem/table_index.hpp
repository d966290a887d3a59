// Constant-time lookups in a motion table's grids (the hot half of
// table_motion.hpp). What the search-free lookup needs is computed once when
// a table is loaded, never stored in the file:
//  - the node values of a grid interleaved as (dv, dx) pairs, so that one
//    bicubic interpolation reads 4 rows of 4 adjacent pairs (64 bytes each)
//    and adds both quantities in one 2-wide vector operation;
//  - for the contact grid, the coverage test of table::table_covers as one
//    integer per rate stencil: the first x stencil base whose nodes, less
//    the margin, lie clear of the separation strip on all 4 rate rows. The
//    state is covered when its x stencil base is at least that: one load and
//    one compare instead of a power and a loop over the rows.
// Both reproduce the search-based functions of common/table_file.hpp bit for
// bit (same stencils, same order of additions); tests/dem/test_table_index.cpp
// checks it on random and edge states. The file format is unchanged.
#pragma once
#include "common/table_file.hpp"

#include <cstring>
#include <vector>

namespace demlab::dem {

/// The two stencils of a state in a grid (its cell and weights).
struct GridCell {
    table::Stencil sx, sv;
};

/// One grid's coordinates and its node values as (dv, dx) pairs.
class GridIndex {
public:
    GridIndex() = default;
    explicit GridIndex(const table::Grid& g);

    /// The stencils at (x, v): those table::interpolate computes.
    GridCell cell(double x, double v) const {
        return {table::stencil((axes_.u_of(x) - axes_.x.lo) / axes_.x.step, axes_.x.n),
                table::stencil((axes_.w_of(v) - axes_.v.lo) / axes_.v.step, axes_.v.n)};
    }
    /// Bicubic interpolation on a cell: table::interpolate's sums, both
    /// quantities at once.
    table::Increment interpolate(const GridCell& c) const {
        using v2 = double __attribute__((vector_size(16)));
        v2 r = {0.0, 0.0};
        const double* base = pairs_.data();
        for (int j = 0; j < 4; ++j) {
            const double* p = base + 2 * axes_.index(c.sx.b, c.sv.b + j);
            v2 row = {0.0, 0.0};
            for (int i = 0; i < 4; ++i) {
                v2 q;
                std::memcpy(&q, p + 2 * i, sizeof q);
                row += c.sx.w[i] * q;
            }
            r += c.sv.w[j] * row;
        }
        return {r[0], r[1]};
    }
    table::Increment interpolate(double x, double v) const { return interpolate(cell(x, v)); }
    const table::Grid& axes() const { return axes_; } // coordinates only (no values)

private:
    table::Grid axes_; // dv, dx left empty
    std::vector<double> pairs_;
};

/// A motion table's contact and onset grids with the coverage thresholds.
class MotionIndex {
public:
    MotionIndex() = default;
    /// Throws InputError when the contact grid's rate axis is not plain v
    /// (the coverage test assumes it, as table_covers does).
    explicit MotionIndex(const table::MotionTable& t);

    /// The contact-grid cell of (x, v) when the grid serves it (what
    /// table::table_covers decides), else nullptr-like false.
    bool covered(const GridCell& c) const { return c.sx.b >= first_[c.sv.b]; }
    bool inside(double x, double v) const { return x <= x_max_ && v >= v_lo_ && v <= v_hi_; }
    const GridIndex& contact() const { return contact_; }
    const GridIndex& onset() const { return onset_; }
    /// first_[b]: smallest x stencil base covered for rate stencil base b
    /// (x nodes count: never).
    const std::vector<int>& thresholds() const { return first_; }

private:
    GridIndex contact_, onset_;
    std::vector<int> first_;
    double x_max_ = 0, v_lo_ = 0, v_hi_ = 0;
};

} // namespace demlab::dem
