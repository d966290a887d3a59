#include "dem/table_index.hpp"

#include "common/errors.hpp"

#include <algorithm>

namespace demlab::dem {

GridIndex::GridIndex(const table::Grid& g) : axes_(g) {
    axes_.dv.clear();
    axes_.dx.clear();
    axes_.dv.shrink_to_fit();
    axes_.dx.shrink_to_fit();
    pairs_.resize(2 * g.dv.size());
    for (std::size_t k = 0; k < g.dv.size(); ++k) {
        pairs_[2 * k] = g.dv[k];
        pairs_[2 * k + 1] = g.dx[k];
    }
}

MotionIndex::MotionIndex(const table::MotionTable& t)
    : contact_(t.contact), onset_(t.onset), x_max_(t.contact.x_scale), v_lo_(t.contact.v.lo),
      v_hi_(t.contact.v.hi()) {
    const table::Grid& g = t.contact;
    if (g.v_power != 1)
        throw InputError("motion table: the contact grid's rate axis must be uniform in v "
                         "(v_power 1)");
    // table_covers: with first = x_of(max(0, u at node (bx - margin))), the
    // state is covered unless some rate row of its stencil has a strip edge
    // e > 0 with !(first > e). first grows with bx (x_of increasing), so per rate stencil
    // the covered bases are those from the first one past the largest edge.
    const int nx = g.x.n, nv = g.v.n;
    std::vector<double> first_x(static_cast<std::size_t>(nx));
    for (int bx = 0; bx < nx; ++bx)
        first_x[static_cast<std::size_t>(bx)] = g.x_of(std::max(0.0, g.x.at(bx - t.margin)));
    first_.assign(static_cast<std::size_t>(std::max(nv - 3, 0)), nx);
    for (int bv = 0; bv + 3 < nv; ++bv) {
        double e = 0; // the largest strip edge > 0 on the stencil's rows
        for (int j = 0; j < 4; ++j)
            e = std::max(e, t.x_sep[static_cast<std::size_t>(bv + j)]);
        int b = 0;
        if (e > 0)
            while (b < nx && !(first_x[static_cast<std::size_t>(b)] > e))
                ++b;
        first_[static_cast<std::size_t>(bv)] = b;
    }
}

} // namespace demlab::dem
