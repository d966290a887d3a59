// Blow-ups that stay finite: a run whose energy grows past what the scene
// can supply, or whose contact rebounds faster than a passive law allows.
//
// Every bundled law is passive (elastic part conservative, damping >= 0), so
// kinetic + elastic energy at time t can be at most the initial kinetic +
// elastic energy plus the work gravity has done since (the drop in
// gravitational potential); and a contact's rebound speed at most its impact
// speed plus what gravity adds during the contact (|g| x duration; nothing
// for two bodies, which fall together), as long as neither body touches
// anything else (in a stack or a chain one contact feeds another, so there
// only the energy bound holds). A run past twice either bound (a
// generous margin: explicit schemes such as fe legitimately gain energy at
// coarse steps, and docs/stability.md measures how much) is a numerical
// failure, not a result.
//
// The check is cold: the time loop calls it at steps where a contact starts
// or ends, every 2^14 steps and at the end, never per step.
#pragma once
#include "common/scene.hpp"
#include "common/trajectory.hpp"
#include "dem/engine.hpp"
#include "dem/system.hpp"

#include <cstdint>
#include <string>
#include <unordered_set>
#include <vector>

namespace demlab::dem {

/// Mechanical energy of a state, bodies in internal order (scene_index maps them).
struct Energy {
    double kinetic = 0, potential = 0, elastic = 0; // J; potential of gravity, relative to x = 0
};
Energy energy_of(const Scene& scene, const std::vector<int>& scene_index, const State& s);

class BlowUpMonitor {
public:
    BlowUpMonitor(const Scene& scene, const std::vector<int>& scene_index, const State& s0,
                  std::string method, double dt, BlowUpCheck mode);
    /// Checks the state after step n (time t) and the episodes closed since
    /// the last call. On a failure: throws (error) or sets out.unstable
    /// (mark, first failure only; later calls return at once).
    void check(long n, double t, const State& s, Result& out);

private:
    void fail(std::string what, Result& out);
    const Scene& scene_;
    const std::vector<int>& index_;
    Energy e0_;
    std::string method_;
    double dt_;
    BlowUpCheck mode_;
    std::unordered_set<std::uint64_t> isolated_; // pairs (PairKey::id) whose bodies take part
                                                 // in no other contact
    std::size_t episodes_checked_ = 0;
    bool failed_ = false;
};

} // namespace demlab::dem
