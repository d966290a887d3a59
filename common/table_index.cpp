#include "common/table_index.hpp"

#include "common/errors.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <utility>

namespace demlab::table {

namespace {

// Catmull-Rom weights as polynomials in s (table::stencil): W[k][a] is the
// coefficient of s^a in the weight of the stencil's node k, for the first
// cell (i = 0), an interior one and the last (i = n - 2), whose missing node
// is the quadratic extrapolation of its three neighbours.
using Weights = std::array<std::array<double, 4>, 4>;
constexpr std::array<double, 4> wm{0, -0.5, 1, -0.5}, w0{1, 0, -2.5, 1.5}, w1{0, 0.5, 2, -1.5},
    w2{0, 0, -0.5, 0.5};
constexpr std::array<double, 4> lin(double p, const std::array<double, 4>& a, double q,
                                    const std::array<double, 4>& b) {
    return {p * a[0] + q * b[0], p * a[1] + q * b[1], p * a[2] + q * b[2], p * a[3] + q * b[3]};
}
constexpr Weights first_cell{lin(1, w0, 3, wm), lin(1, w1, -3, wm), lin(1, w2, 1, wm),
                             std::array<double, 4>{}};
constexpr Weights interior_cell{wm, w0, w1, w2};
constexpr Weights last_cell{std::array<double, 4>{}, lin(1, wm, 1, w2), lin(1, w0, -3, w2),
                            lin(1, w1, 3, w2)};

// The stencil's first node and weights of cell i on an axis of n nodes.
std::pair<int, const Weights*> stencil_of(int i, int n) {
    if (i == 0) return {0, &first_cell};
    if (i == n - 2) return {n - 4, &last_cell};
    return {i - 1, &interior_cell};
}

} // namespace

GridIndex::NodeAxis GridIndex::node_axis(const Axis& a, double scale, double power, bool scaled) {
    // Grid::u_of divides by the scale at every power, w_of not at power 1.
    NodeAxis n;
    if (power == 1) {
        n.p = 1;
        n.k = 1 / ((scaled ? scale : 1.0) * a.step);
        n.c = -a.lo / a.step;
    } else if (a.lo == 0 && (power == 2 || power == 4)) {
        n.p = static_cast<int>(power);
        n.k = 1 / (scale * std::pow(a.step, power));
    }
    return n;
}

void GridIndex::index_x_cells() {
    const int n = axes_.x.n, p = x_.p;
    auto bits = [](double y) {
        std::int64_t b;
        std::memcpy(&b, &y, sizeof b);
        return b;
    };
    auto value = [](std::int64_t b) {
        double y;
        std::memcpy(&y, &b, sizeof y);
        return y;
    };
    // The edges, by the same roots as the lookup: from i^p, stepped to the
    // smallest double whose root is at least i (root_p is monotonic).
    edge_.assign(static_cast<std::size_t>(n), std::numeric_limits<double>::infinity());
    edge_[0] = 0;
    for (int i = 1; i <= n - 2; ++i) {
        double y = std::pow(static_cast<double>(i), p);
        while (root_p(y, p) < i)
            y = std::nextafter(y, std::numeric_limits<double>::infinity());
        for (double below = std::nextafter(y, 0.0); root_p(below, p) >= i;
             below = std::nextafter(y, 0.0))
            y = below;
        edge_[static_cast<std::size_t>(i)] = y;
    }
    auto cell_of = [&](double y) { // the number of edges 1 ... n - 2 at or below y
        return static_cast<int>(std::upper_bound(edge_.begin() + 1, edge_.end() - 1, y) -
                                (edge_.begin() + 1));
    };
    // The fewest leading mantissa bits for which no bucket holds two edges,
    // up to twice the largest y of a state inside the grid.
    const double y_top = 2 * axes_.x_scale * x_.k;
    for (int m = 0; m <= 30; ++m) {
        shift_ = 52 - m;
        base_ = (bits(edge_[1]) >> shift_) - 1; // bucket 0 lies below the first edge
        const std::int64_t last = (bits(y_top) >> shift_) - base_;
        if (last >= (std::int64_t{1} << 24)) break;
        bucket_.assign(static_cast<std::size_t>(last + 1), 0);
        bool ok = true;
        for (std::int64_t b = 0; b <= last && ok; ++b) {
            const std::int64_t lo = (b + base_) << shift_;
            const int j = cell_of(value(lo));
            bucket_[static_cast<std::size_t>(b)] = j;
            ok = cell_of(value(lo + (std::int64_t{1} << shift_) - 1)) <= j + 1;
        }
        if (ok) return;
    }
    throw InputError(fmt::format("motion table: the contact grid's x axis ({} nodes) is too fine "
                                 "for the lookup's cell index",
                                 n));
}

GridIndex::GridIndex(const Grid& g)
    : axes_(g), x_(node_axis(g.x, g.x_scale, g.x_power, true)),
      v_(node_axis(g.v, g.v_scale, g.v_power, false)) {
    axes_.dv.clear();
    axes_.dx.clear();
    axes_.dv.shrink_to_fit();
    axes_.dx.shrink_to_fit();
    const int nx = g.x.n, nv = g.v.n;
    if (nx < 4 || nv < 4 || g.dv.size() != static_cast<std::size_t>(nx) * nv ||
        g.dx.size() != g.dv.size())
        throw InputError("motion table: a grid needs at least 4 x 4 nodes and one value each");
    cells_x_ = static_cast<std::size_t>(nx - 1);
    const std::size_t cells = cells_x_ * static_cast<std::size_t>(nv - 1);
    store_.assign(32 * cells + 8, 0.0);
    const auto addr = reinterpret_cast<std::uintptr_t>(store_.data());
    off_ = ((64 - addr % 64) % 64) / sizeof(double);
    // Separable: along x per node row first (A[row][a], the s^a coefficient
    // of the row's cubic in the cell), then along v.
    std::vector<double> ax(static_cast<std::size_t>(nv) * 8);
    for (int ix = 0; ix + 1 < nx; ++ix) {
        const auto [bx, Wx] = stencil_of(ix, nx);
        for (int row = 0; row < nv; ++row)
            for (int a = 0; a < 4; ++a) {
                double dv = 0, dx = 0;
                for (int ii = 0; ii < 4; ++ii) {
                    const std::size_t node = g.index(bx + ii, row);
                    dv += (*Wx)[ii][a] * g.dv[node];
                    dx += (*Wx)[ii][a] * g.dx[node];
                }
                ax[static_cast<std::size_t>(row) * 8 + 2 * a] = dv;
                ax[static_cast<std::size_t>(row) * 8 + 2 * a + 1] = dx;
            }
        for (int iv = 0; iv + 1 < nv; ++iv) {
            const auto [bv, Wv] = stencil_of(iv, nv);
            double* c = store_.data() + off_ + 32 * (static_cast<std::size_t>(iv) * cells_x_ + ix);
            for (int b = 0; b < 4; ++b)
                for (int k = 0; k < 8; ++k) { // (a, dv|dx)
                    double sum = 0;
                    for (int jj = 0; jj < 4; ++jj)
                        sum += (*Wv)[jj][b] * ax[static_cast<std::size_t>(bv + jj) * 8 + k];
                    c[8 * b + k] = sum;
                }
        }
    }
    if (x_.p == 2 || x_.p == 4) index_x_cells();
}

void index_table(MotionTable& t) {
    t.index = std::make_shared<const MotionIndex>(t);
}

MotionIndex::MotionIndex(const MotionTable& t)
    : contact_(t.contact), onset_(t.onset), x_max_(t.contact.x_scale), v_lo_(t.contact.v.lo),
      v_hi_(t.contact.v.hi()) {
    const Grid& g = t.contact;
    if (g.v_power != 1)
        throw InputError("motion table: the contact grid's rate axis must be uniform in v "
                         "(v_power 1)");
    if (!contact_.plain_v()) // contact_cell relies on it
        throw InputError("motion table: the contact grid's rate axis must be uniform in v");
    if (t.x_sep.size() != static_cast<std::size_t>(g.v.n))
        throw InputError("motion table: one separation edge per rate node expected");
    // table_covers: with first = x_of(max(0, u at node (bx - margin))) for
    // the stencil's first x node bx, the state is covered unless some rate
    // row of its stencil has a strip edge e > 0 with !(first > e). first
    // grows with bx (x_of increasing), and bx with the cell ix, so on each
    // row of cells the covered ones are those from the first one past the
    // largest edge of the stencil's rows.
    const int nx = g.x.n, nv = g.v.n;
    first_.assign(static_cast<std::size_t>(nv - 1), nx);
    for (int iv = 0; iv + 1 < nv; ++iv) {
        const int bv = stencil_of(iv, nv).first;
        double e = 0; // the largest strip edge > 0 on the stencil's rows
        for (int j = 0; j < 4; ++j)
            e = std::max(e, t.x_sep[static_cast<std::size_t>(bv + j)]);
        int ix = 0;
        if (e > 0)
            while (ix + 1 < nx &&
                   !(g.x_of(std::max(0.0, g.x.at(stencil_of(ix, nx).first - t.margin))) > e))
                ++ix;
        if (e > 0 && ix + 1 == nx) ix = nx; // no cell of the row is covered
        first_[static_cast<std::size_t>(iv)] = ix;
    }
}

} // namespace demlab::table
