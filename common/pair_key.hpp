// A contact's identity: the two bodies it joins (or a body and a wall).
// Results name their episodes and events by it, never by a position in a
// list, so the same pair has the same key whether the pairs were declared
// by the scene or found by a neighbour search, and whatever their order.
#pragma once
#include <algorithm>
#include <cstdint>

namespace demlab {

/// Body a against body b, or against wall b when `wall`. a and b index
/// Scene::bodies (Scene::walls for a wall): a scene's bodies keep their
/// indices for the whole run. (a, b) keeps the orientation the pair was
/// resolved with (the normal points from b towards a, and outputs write a
/// first); id() and == ignore it. The law is not part of the key: a pair
/// whose law changes keeps its key and its state slot.
struct PairKey {
    int a = -1;
    int b = -1;
    bool wall = false;

    /// The same for (a, b) and (b, a), distinct for every other pair
    /// (indices are non-negative ints: lo in bits 33..63, hi in 1..32).
    std::uint64_t id() const {
        const int lo = wall ? a : std::min(a, b), hi = wall ? b : std::max(a, b);
        return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(lo)) << 33) |
               (static_cast<std::uint64_t>(static_cast<std::uint32_t>(hi)) << 1) |
               static_cast<std::uint64_t>(wall);
    }
    friend bool operator==(const PairKey& x, const PairKey& y) { return x.id() == y.id(); }
    /// Orders by id(): a map keyed by PairKey iterates the same way for every
    /// orientation of its pairs.
    friend bool operator<(const PairKey& x, const PairKey& y) { return x.id() < y.id(); }
};

} // namespace demlab
