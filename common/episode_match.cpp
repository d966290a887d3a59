// Episodes matched by pair and onset (episode_match.hpp).
#include "common/episode_match.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace demlab {
namespace {

using ByPair = std::map<PairKey, std::vector<std::size_t>>;

// Completed episodes per pair, each list by onset; open ones counted.
ByPair by_pair(const std::vector<Episode>& eps, int& open) {
    ByPair m;
    for (std::size_t i = 0; i < eps.size(); ++i) {
        if (!std::isfinite(eps[i].separation)) {
            ++open;
            continue;
        }
        m[eps[i].pair].push_back(i);
    }
    for (auto& [key, list] : m)
        std::stable_sort(list.begin(), list.end(),
                         [&](std::size_t a, std::size_t b) { return eps[a].onset < eps[b].onset; });
    return m;
}

bool overlap(const Episode& a, const Episode& b) {
    return a.onset <= b.separation && b.onset <= a.separation;
}

} // namespace

EpisodeMatch match_episodes(const std::vector<Episode>& run, const std::vector<Episode>& ref) {
    EpisodeMatch m;
    const ByPair a = by_pair(run, m.open_run);
    const ByPair b = by_pair(ref, m.open_reference);
    for (const auto& [key, rs] : b) {
        const auto found = a.find(key);
        if (found == a.end()) {
            m.unmatched_reference += static_cast<int>(rs.size());
            continue;
        }
        const auto& us = found->second;
        // Two sweeps along time: match when the intervals overlap, else drop
        // the one that ends first (it can overlap nothing later on the other
        // side, whose onsets only grow).
        std::size_t i = 0, j = 0;
        while (i < us.size() && j < rs.size()) {
            const Episode& u = run[us[i]];
            const Episode& r = ref[rs[j]];
            if (overlap(u, r)) {
                m.pairs.emplace_back(us[i], rs[j]);
                ++i, ++j;
            } else if (u.separation < r.onset) {
                ++m.unmatched_run, ++i;
            } else {
                ++m.unmatched_reference, ++j;
            }
        }
        m.unmatched_run += static_cast<int>(us.size() - i);
        m.unmatched_reference += static_cast<int>(rs.size() - j);
    }
    for (const auto& [key, us] : a)
        if (!b.count(key)) m.unmatched_run += static_cast<int>(us.size());
    std::sort(m.pairs.begin(), m.pairs.end(), [&](const auto& x, const auto& y) {
        return ref[x.second].onset < ref[y.second].onset;
    });
    return m;
}

} // namespace demlab
