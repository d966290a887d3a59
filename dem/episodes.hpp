// Contact episodes and events at step resolution.
//
// Every step, each declared pair is observed at the step's state (overlap,
// rate and, for end rule "force", the law's unclamped force):
// - active: overlap > 0 within the wall's extent, and for end rule "force"
//   also F > 0 (the pair is apart once the force would pull);
// - onset / separation where the overlap crosses zero: the pair moves
//   freely on the outer side of the crossing, so the crossing is the root of
//   the free-flight parabola x + r tau + a tau^2/2 through the last free step
//   (onset: the step before; separation: the step after, its acceleration
//   a = the rate difference to the step after that; at onset the difference
//   to the step before), exact for a constant relative acceleration such as
//   gravity's. Interpolating across the contact side instead would carry the
//   force's jump or kink at the crossing into the times and speeds. When no
//   root lies within the step, the root of the cubic Hermite interpolant of
//   the overlap between the two steps is used;
// - separation where the force reaches zero with the overlap still positive
//   (end rule "force"), and onset where it turns positive: the root of the
//   linear interpolant of the force between the two steps;
// - at the step time when only the wall-extent test changed;
// - impact / rebound speed: the overlap rate at that time, from the same
//   parabola (or interpolant);
// - maximum overlap: Danby et al. (2013): the vertex of the parabola through
//   the overlap at the step of largest overlap and its two neighbours (the
//   neighbours may lie outside the episode: the overlap is geometric); the
//   step value itself when the three are not concave or a neighbour is
//   missing (episode open at the start or at the end of the run).
#pragma once
#include "common/contact_set.hpp"
#include "common/trajectory.hpp"
#include "dem/system.hpp"

#include <limits>
#include <span>
#include <vector>

namespace demlab::dem {

class EpisodeTracker {
public:
    /// One track per pair, slot i = pairs[i] (the system's keys).
    EpisodeTracker(std::span<const PairKey> pairs, double dt, Result* out);

    /// Before observing the pairs at a new step.
    void begin_step() { changed_ = false; }
    bool active(int slot) const { return set_.state<Track>(slot).active; }
    /// Did any pair start or end at the step just observed?
    bool changed() const { return changed_; }

    void observe(int slot, double t, PairObservation k, double force, bool active) {
        Track& tr = set_.state<Track>(slot);
        if (tr.closing) complete_close(tr, &k, active);
        if (tr.pending) {
            tr.next = k.overlap;
            tr.pending = false;
        }
        if (active && !tr.active) open(tr, set_.key(slot), t, k, force);
        if (active && k.overlap > tr.best) {
            tr.best = k.overlap;
            tr.best_t = t;
            tr.prev_of_best = tr.seen ? tr.overlap : nan;
            tr.next = nan;
            tr.pending = true;
        }
        if (!active && tr.active) close(tr, t, k, force);
        tr.active2 = tr.active;
        tr.rate2 = tr.rate;
        tr.active = active;
        tr.seen = true;
        tr.overlap = k.overlap;
        tr.rate = k.rate;
        tr.force = force;
        tr.in_range = k.in_range;
    }

    /// Ends the run: open episodes keep separation = NaN; events sorted.
    void finish();

private:
    struct Track {
        bool seen = false;
        bool active = false;
        // the previous step, and the rate and status of the one before
        double overlap = nan, rate = nan, force = nan;
        bool in_range = true;
        double rate2 = nan;
        bool active2 = false;
        // the open episode
        int episode = -1;
        double best = -std::numeric_limits<double>::infinity(), best_t = nan, prev_of_best = nan,
               next = nan;
        bool pending = false;
        // a separation by overlap waiting for the next step's rate
        bool closing = false;
        double close_t = nan, close_overlap = nan, close_rate = nan;
        double fallback_t = nan, fallback_rate = nan; // Hermite, if no free root
    };
    void open(Track& tr, const PairKey& pair, double t, PairObservation k, double force);
    void close(Track& tr, double t, PairObservation k, double force);
    void complete_close(Track& tr, const PairObservation* next, bool next_active);
    void end_episode(Track& tr, double t_sep, double rate);
    void set_max(Track& tr, Episode& ep);

    ContactSet<Track> set_; // the pairs, one track each
    double dt_;
    Result* out_;
    bool changed_ = false;
};

/// Root in [0, 1] of the cubic Hermite interpolant with values y0 <= 0 < y1
/// (or y0 > 0 >= y1) and slopes m0, m1 (per unit of the interval).
double hermite_root(double y0, double m0, double y1, double m1);

} // namespace demlab::dem
