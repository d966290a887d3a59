// The contact-set layer of a many-body run: the pairs of the current
// Verlet list (and the body-wall pairs), each with one state slot, sorted by
// key. A list rebuild makes a new sorted key array; `carry` moves the state
// of every pair that stays into its new slot by one merge of the two sorted
// arrays (no hashing: O(old + new)), and pairs that are new start from the
// default state. The force loop reads and writes state by slot.
//
// The state is split by how often it is read. Every pair carries its last
// evaluation (8 bytes) and the index of its open episode (4 bytes); the
// episode itself (onset, impact rate, largest overlap and its time: 32
// bytes) lives in a pool holding only the pairs in contact, about a quarter
// of the candidates of a settled bed. An evaluation that opens an episode
// writes it to its thread's log and marks the pair `opening`; `commit`
// (serial, after the evaluation) moves it into the pool and frees the pool
// slots of the episodes that ended, so the parallel loops never resize the
// pool. Tangential history joins the state as another array.
#pragma once
#include "dem/neighbour.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace demlab::dem {

/// An open contact episode: onset time, overlap rate at onset, largest
/// overlap so far and when.
struct OpenEpisode {
    double onset = 0, impact = 0, best = 0, t_best = 0;
};

/// A pair's episode index: a pool slot, or one of these.
inline constexpr std::int32_t no_episode = -1; // not in contact
inline constexpr std::int32_t opening = -2;    // opened by the last evaluation, in a log

/// A completed episode as the loop reports it (internal body indices), with
/// the pool slot it held.
struct Ended {
    std::int32_t a = 0, b = 0;
    bool wall = false;
    std::int32_t slot = 0;
    std::int32_t pair = 0; // its index in the set (the order the threads' logs are joined in)
    double onset = 0, separation = 0, impact = 0, rebound = 0, best = 0, t_best = 0;
};

/// The tangential spring of an open frictional contact: the relative
/// tangential displacement of the contact points (common/friction.hpp).
struct Spring {
    double x = 0, y = 0, z = 0;
};

/// An episode opened by an evaluation, waiting for `commit`.
struct Opened {
    std::size_t pair = 0;
    OpenEpisode ep;
};

/// What one thread's evaluations of one pair kind report. A frictional
/// run's opened episodes have their springs in `springs` (same index); a
/// frictionless run's log carries none.
struct TrackLog {
    std::vector<Ended> ended;
    std::vector<Opened> opened;
    std::vector<Spring> springs;
};

/// A log vector cleared after its step; its memory returned when it is
/// much larger than the step needed (a lattice collapsing opens a third of
/// its pairs in one step, which no later step comes near).
template <class T>
void clear_log(std::vector<T>& v, std::size_t used) {
    if (v.capacity() > 4096 && v.capacity() > 8 * used)
        std::vector<T>().swap(v);
    else
        v.clear();
}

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
    // per pair: the squared centre distance (a wall: the overlap) at the
    // last evaluation, from which an onset is interpolated (NaN: none yet)
    std::vector<double> last;
    std::vector<std::int32_t> episode; // per pair: pool slot, no_episode or opening
    std::vector<OpenEpisode> pool;     // the open episodes
    std::vector<std::int32_t> free_slots;
    // a frictional run's tangential springs, by pool slot (with `springs`
    // set; empty in a frictionless run, which pays nothing for them)
    std::vector<Spring> spring;
    bool springs = false;
    // per pair, in a run whose stiffnesses vary per pair (PerPairTsuji):
    // the scale of its rule's k and kt, sqrt(R*) (1 for a rule of its own
    // law); recomputed from the radii with every new key array
    // (pair_scales), so neither carried nor saved. Empty in every other run.
    std::vector<double> scale;
    // per pair, in a table-method run of a law whose normalised damping
    // depends on the impact speed (with `impacts` set): the speed the
    // contact's curve family is read at, set by the lookup at the onset
    // step (x <= 0, touching within the step; the episode opens one step
    // later, at the first touching evaluation, so the pool cannot hold it)
    // and cleared while the pair is apart (dem/granular_table_loop.hpp).
    // Carried by key like `last`; empty in every other run.
    std::vector<double> impact;
    bool impacts = false;

    std::size_t size() const { return keys.size(); }
    bool open(std::size_t k) const { return episode[k] != no_episode; }

    /// Replaces the pairs by `next` (sorted, with its rules), keeping the
    /// state of each pair present in both. `next` receives the old keys.
    void carry(std::vector<Key>& next, std::vector<std::uint8_t>& next_rule) {
        std::vector<double> nl(next.size(), std::numeric_limits<double>::quiet_NaN());
        std::vector<std::int32_t> ne(next.size(), no_episode);
        std::vector<double> ni(impacts ? next.size() : 0, 0.0);
        std::size_t o = 0;
        for (std::size_t k = 0; k < next.size(); ++k) {
            const std::uint64_t want = sort_key(next[k]);
            for (; o < keys.size() && sort_key(keys[o]) < want; ++o)
                drop(o);
            if (o < keys.size() && sort_key(keys[o]) == want) {
                nl[k] = last[o];
                ne[k] = episode[o];
                if (impacts) ni[k] = impact[o];
                ++o;
            }
        }
        for (; o < keys.size(); ++o)
            drop(o);
        keys.swap(next);
        rule.swap(next_rule);
        last.swap(nl);
        episode.swap(ne);
        if (impacts) impact.swap(ni);
        compact();
    }

    /// After an evaluation: the ended episodes' slots freed and the opened
    /// ones moved into the pool, log by log in pair order.
    void commit(TrackLog& log) {
        for (const Ended& x : log.ended)
            free_slots.push_back(x.slot);
        const std::size_t n = log.opened.size();
        if (n > free_slots.size()) { // grow by a quarter, not double: the pool is most of the state
            const std::size_t need = pool.size() + n - free_slots.size();
            if (need > pool.capacity()) pool.reserve(std::max(need, pool.capacity() / 4 * 5));
        }
        for (std::size_t q = 0; q < n; ++q) {
            const Opened& op = log.opened[q];
            std::int32_t s;
            if (!free_slots.empty()) {
                s = free_slots.back();
                free_slots.pop_back();
            } else {
                s = static_cast<std::int32_t>(pool.size());
                pool.emplace_back();
            }
            pool[static_cast<std::size_t>(s)] = op.ep;
            if (springs) {
                spring.resize(pool.size());
                spring[static_cast<std::size_t>(s)] = log.springs[q];
            }
            episode[op.pair] = s;
        }
        clear_log(log.opened, n);
        clear_log(log.springs, n);
    }

    std::size_t bytes() const {
        return keys.capacity() * sizeof(Key) + rule.capacity() + last.capacity() * sizeof(double) +
               episode.capacity() * sizeof(std::int32_t) + pool.capacity() * sizeof(OpenEpisode) +
               free_slots.capacity() * sizeof(std::int32_t) + spring.capacity() * sizeof(Spring) +
               scale.capacity() * sizeof(double) + impact.capacity() * sizeof(double);
    }

private:
    // The pool rebuilt with the open episodes alone, in pair order, and a
    // quarter to spare: the pool holds the pairs in contact now, not the
    // most there ever were (a bed collapsing from a lattice touches three
    // times as many pairs as it keeps once settled).
    void compact() {
        std::size_t live = 0;
        for (const std::int32_t s : episode)
            live += s >= 0;
        std::vector<OpenEpisode> np;
        std::vector<Spring> ns;
        np.reserve(live + live / 4 + 16);
        if (springs) ns.reserve(np.capacity());
        for (std::int32_t& s : episode)
            if (s >= 0) {
                np.push_back(pool[static_cast<std::size_t>(s)]);
                if (springs) ns.push_back(spring[static_cast<std::size_t>(s)]);
                s = static_cast<std::int32_t>(np.size() - 1);
            }
        pool.swap(np);
        spring.swap(ns);
        std::vector<std::int32_t>().swap(free_slots);
    }

    // an old pair that left the list: its episode (if one was open; only a
    // body moving more than the skin in one step can leave so) is dropped
    void drop(std::size_t o) {
        if (episode[o] >= 0) free_slots.push_back(episode[o]);
    }
};

} // namespace demlab::dem
