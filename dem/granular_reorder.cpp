// Bodies sorted in memory again (granular_reorder.hpp).
#include "dem/granular_reorder.hpp"

#include <algorithm>
#include <numeric>

namespace demlab::dem {
namespace {

// The pairs of one kind re-sorted by key with their rule and state.
template <class Key>
void resort(PairSet<Key>& s) {
    std::vector<std::size_t> p(s.size());
    std::iota(p.begin(), p.end(), std::size_t{0});
    std::sort(p.begin(), p.end(), [&](std::size_t a, std::size_t b) {
        return sort_key(s.keys[a]) < sort_key(s.keys[b]);
    });
    const auto apply = [&](auto& v) {
        if (v.empty()) return;
        auto old = v;
        for (std::size_t k = 0; k < p.size(); ++k)
            v[k] = old[p[k]];
    };
    apply(s.keys), apply(s.rule), apply(s.last), apply(s.episode),
        apply(s.impact); // the pool is by slot
}

} // namespace

std::vector<std::int32_t> reorder_bodies(const Scene& scene, Bodies& B, ContactLayer& C) {
    const auto nf = static_cast<std::size_t>(B.nfree);
    double rmax = 0;
    for (std::size_t k = 0; k < nf; ++k)
        rmax = std::max(rmax, B.r[k]);
    const SpheresView free{
        std::span<const double>(B.x.data(), nf), std::span<const double>(B.y.data(), nf),
        std::span<const double>(B.z.data(), nf), std::span<const double>(B.r.data(), nf)};
    std::vector<std::int32_t> order = locality_order(free, scene.dimension, 2 * rmax);
    for (auto* a : B.arrays())
        permute_front(*a, order);
    if (B.rotates()) { // a record a body
        permute_front(B.acc, order, Bodies::acc_stride);
        permute_front(B.kin, order, Bodies::kin_stride);
    }
    permute_front(B.id, order);
    permute_front(B.group, order);

    std::vector<std::int32_t> now(static_cast<std::size_t>(B.n)); // old index -> new
    std::iota(now.begin(), now.end(), 0);
    for (std::size_t k = 0; k < nf; ++k)
        now[static_cast<std::size_t>(order[k])] = static_cast<std::int32_t>(k);
    for (Candidate& c : C.pairs.keys) {
        c.i = now[static_cast<std::size_t>(c.i)];
        c.j = now[static_cast<std::size_t>(c.j)];
        if (c.i > c.j) { // x_i - x_j - image L keeps its value with i, j and the image turned
            std::swap(c.i, c.j);
            for (auto& m : c.image)
                m = static_cast<std::int8_t>(-m);
            // the spring is i's displacement relative to j: it turns too
            const std::int32_t slot =
                C.pairs.episode[static_cast<std::size_t>(&c - C.pairs.keys.data())];
            if (C.pairs.springs && slot >= 0) {
                Spring& sp = C.pairs.spring[static_cast<std::size_t>(slot)];
                sp = {-sp.x, -sp.y, -sp.z};
            }
        }
    }
    for (WallCandidate& c : C.walls.keys)
        c.body = now[static_cast<std::size_t>(c.body)];
    resort(C.pairs);
    resort(C.walls);
    return order;
}

} // namespace demlab::dem
