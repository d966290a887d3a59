// The contact set: the pairs a solver evaluates, each with one state slot
// per kind of per-pair state, in structure-of-arrays form (one array of
// keys, one array per state type). It sits between the Scene and a solver's
// force loop: today it holds the scene's declared pairs (contact_set.cpp);
// a neighbour search inserts and removes pairs by key, and rebuild() keeps
// the state of every pair that stays, so per-pair history (episode tracking,
// tangential springs) survives list rebuilds.
//
// Slots are dense: slot i is keys()[i]. A force loop stores slot numbers in
// its pair items and reads state(slot) by index, never by key, so the set
// adds nothing to a step; keys are looked up only when the pairs change.
#pragma once
#include "common/pair_key.hpp"

#include <cstddef>
#include <span>
#include <stdexcept>
#include <tuple>
#include <unordered_map>
#include <vector>

namespace demlab {

struct Scene;

template <class... States>
class ContactSet {
public:
    ContactSet() = default;
    explicit ContactSet(std::span<const PairKey> keys) { rebuild(keys); }

    int size() const { return static_cast<int>(keys_.size()); }
    const std::vector<PairKey>& keys() const { return keys_; }
    const PairKey& key(int slot) const { return keys_[static_cast<std::size_t>(slot)]; }

    template <class S>
    S& state(int slot) {
        return std::get<std::vector<S>>(states_)[static_cast<std::size_t>(slot)];
    }
    template <class S>
    const S& state(int slot) const {
        return std::get<std::vector<S>>(states_)[static_cast<std::size_t>(slot)];
    }

    /// The slot of k, or -1 when the set does not hold it.
    int find(const PairKey& k) const {
        const auto it = index_.find(k.id());
        return it == index_.end() ? -1 : it->second;
    }

    /// The slot of k: its existing one, or a new last slot with default state.
    int insert(const PairKey& k) {
        const auto [it, fresh] = index_.try_emplace(k.id(), size());
        if (fresh) {
            keys_.push_back(k);
            std::apply([](auto&... v) { (v.emplace_back(), ...); }, states_);
        }
        return it->second;
    }

    /// Removes k with its state; the last pair moves into k's slot. False
    /// when the set does not hold k.
    bool remove(const PairKey& k) {
        const auto it = index_.find(k.id());
        if (it == index_.end()) return false;
        const auto s = static_cast<std::size_t>(it->second), last = keys_.size() - 1;
        index_.erase(it);
        if (s != last) {
            keys_[s] = keys_[last];
            std::apply([&](auto&... v) { ((v[s] = std::move(v[last])), ...); }, states_);
            index_[keys_[s].id()] = static_cast<int>(s);
        }
        keys_.pop_back();
        std::apply([](auto&... v) { (v.pop_back(), ...); }, states_);
        return true;
    }

    /// Makes the set exactly `keys`, slot i = keys[i]: a pair already held
    /// keeps its state (and the orientation it is given now), a new one
    /// starts with default state, a pair not in `keys` is dropped. Throws
    /// std::invalid_argument on a repeated pair.
    void rebuild(std::span<const PairKey> keys) {
        std::vector<PairKey> nk(keys.begin(), keys.end());
        std::tuple<std::vector<States>...> ns;
        std::apply([&](auto&... v) { (v.resize(nk.size()), ...); }, ns);
        std::unordered_map<std::uint64_t, int> ni;
        ni.reserve(nk.size());
        for (std::size_t i = 0; i < nk.size(); ++i) {
            if (!ni.try_emplace(nk[i].id(), static_cast<int>(i)).second)
                throw std::invalid_argument("ContactSet::rebuild: a pair given twice");
            const int old = find(nk[i]);
            if (old >= 0)
                move_state(ns, i, static_cast<std::size_t>(old),
                           std::index_sequence_for<States...>{});
        }
        keys_ = std::move(nk);
        states_ = std::move(ns);
        index_ = std::move(ni);
    }

private:
    template <std::size_t... I>
    void move_state(std::tuple<std::vector<States>...>& to, std::size_t i, std::size_t old,
                    std::index_sequence<I...>) {
        ((std::get<I>(to)[i] = std::move(std::get<I>(states_)[old])), ...);
    }

    std::vector<PairKey> keys_;
    std::tuple<std::vector<States>...> states_;
    std::unordered_map<std::uint64_t, int> index_;
};

/// The scene's declared pairs (Scene::contacts after resolution), in order:
/// slot i of a set built from them is Scene::contacts[i].
std::vector<PairKey> declared_pairs(const Scene& scene);

/// Index of the pair's entry in Scene::contacts, or -1.
int contact_index(const Scene& scene, const PairKey& k);

} // namespace demlab
