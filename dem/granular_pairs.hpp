// The contact-set layer of a many-body run: the pairs of the current
// Verlet list (and the body-wall pairs), each with one state slot, sorted by
// key. A list rebuild makes a new sorted key array; `carry` moves the state
// of every pair that stays into its new slot by one merge of the two sorted
// arrays (no hashing: O(old + new)), and pairs that are new start from the
// default state. The force loop reads and writes state by slot.
//
// The state today is the episode track (granular_track.hpp); tangential
// history joins it as another array.
#pragma once
#include "dem/neighbour.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace demlab::dem {

/// The state one pair carries across steps and rebuilds: its open contact
/// episode, if any, and its squared centre distance (or, for a wall, the
/// overlap) at the last evaluation, from which an onset is interpolated.
struct PairTrack {
    double onset = std::numeric_limits<double>::quiet_NaN(); // NaN: no open episode
    double impact = 0;                                       // overlap rate at onset
    double best = 0, t_best = 0;                             // largest overlap so far and when
    double last = std::numeric_limits<double>::quiet_NaN();  // last evaluation (see above)
    bool open() const { return !std::isnan(onset); }
};

inline std::uint64_t sort_key(const Candidate& c) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(c.i)) << 32) |
           static_cast<std::uint32_t>(c.j);
}
inline std::uint64_t sort_key(const WallCandidate& c) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(c.body)) << 32) |
           static_cast<std::uint32_t>(c.wall);
}

/// Pairs of one kind (body-body or body-wall) with their rule and state.
template <class Key>
struct PairSet {
    std::vector<Key> keys;          // sorted by sort_key
    std::vector<std::uint8_t> rule; // the contact rule of each pair (empty: rule 0 for all)
    std::vector<PairTrack> track;   // one state slot per pair
    std::size_t size() const { return keys.size(); }

    /// Replaces the pairs by `next` (sorted, with its rules), keeping the
    /// state of each pair present in both.
    void carry(std::vector<Key>& next, std::vector<std::uint8_t>& next_rule) {
        std::vector<PairTrack> nt(next.size());
        std::size_t o = 0;
        for (std::size_t k = 0; k < next.size(); ++k) {
            const std::uint64_t want = sort_key(next[k]);
            while (o < keys.size() && sort_key(keys[o]) < want)
                ++o;
            if (o < keys.size() && sort_key(keys[o]) == want) nt[k] = track[o];
        }
        keys.swap(next);
        rule.swap(next_rule);
        track.swap(nt);
    }

    std::size_t bytes() const {
        return keys.capacity() * sizeof(Key) + rule.capacity() +
               track.capacity() * sizeof(PairTrack);
    }
};

} // namespace demlab::dem
