// Bodies sorted in memory again from time to time, as LAMMPS's `atom_modify
// sort` and LIGGGHTS's default (every 1000 steps) do: a settling bed or a
// mixing gas carries bodies away from the Morton order they started in, and
// neighbours in space stop being neighbours in memory, so each pair's loads
// miss the cache more and more. At a list rebuild, at least
// ManyOptions::reorder_every steps after the last sort, the free bodies are
// put in the Morton order of their cells again (fixed bodies never move and
// keep their places); the contact set's pairs are renamed with them (i < j
// kept, the image turned with the pair, re-sorted by key with their state),
// so every pair keeps its state and no episode is cut.
#pragma once
#include "common/scene.hpp"
#include "dem/granular_system.hpp"

#include <cstdint>
#include <vector>

namespace demlab::dem {

/// Sorts the free bodies of B along the Morton curve of cells of one
/// diameter, permuting every per-body array, and renames the pairs of C.
/// Returns the permutation applied (order[k]: the old index of the body now
/// at k; the free part only), for whatever else holds per-body state.
std::vector<std::int32_t> reorder_bodies(const Scene& scene, Bodies& B, ContactLayer& C);

/// v[k] = old v[order[k]] for k < order.size(); with stride s, records of s
/// elements: record k = old record order[k].
template <class V>
void permute_front(V& v, const std::vector<std::int32_t>& order, std::size_t s = 1) {
    V old(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(s * order.size()));
    for (std::size_t k = 0; k < order.size(); ++k)
        for (std::size_t c = 0; c < s; ++c)
            v[s * k + c] = old[s * static_cast<std::size_t>(order[k]) + c];
}

} // namespace demlab::dem
