// Episode detection (definitions in episodes.hpp).
#include "dem/episodes.hpp"

#include <algorithm>
#include <cmath>

namespace demlab::dem {
namespace {

double hermite(double y0, double m0, double y1, double m1, double s) {
    const double s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * y0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * y1 +
           (s3 - s2) * m1;
}
double hermite_slope(double y0, double m0, double y1, double m1, double s) {
    const double s2 = s * s;
    return (6 * s2 - 6 * s) * y0 + (3 * s2 - 4 * s + 1) * m0 + (-6 * s2 + 6 * s) * y1 +
           (3 * s2 - 2 * s) * m1;
}

bool finite(double x) {
    return std::isfinite(x);
}

} // namespace

double hermite_root(double y0, double m0, double y1, double m1) {
    double lo = 0, hi = 1;
    const bool rising = y0 <= 0;
    for (int i = 0; i < 60; ++i) {
        const double mid = 0.5 * (lo + hi);
        const double p = hermite(y0, m0, y1, m1, mid);
        if ((p > 0) == rising)
            hi = mid;
        else
            lo = mid;
    }
    return 0.5 * (lo + hi);
}

EpisodeTracker::EpisodeTracker(std::span<const PairKey> pairs, double dt, Result* out)
    : set_(pairs), dt_(dt), out_(out) {}

namespace {

// Root tau in [lo, hi] of x0 + r tau + a tau^2 / 2 (the free-flight
// parabola); `first`: the smallest such root, else the largest.
bool free_root(double x0, double r, double a, double lo, double hi, bool first, double& tau) {
    const double slack = 1e-9 * (hi - lo);
    double roots[2];
    int n = 0;
    if (std::abs(a) * (hi - lo) <= 1e-12 * std::abs(r)) {
        if (r != 0) roots[n++] = -x0 / r;
    } else {
        const double disc = r * r - 2 * a * x0;
        if (disc < 0) return false;
        const double q = -0.5 * (r + std::copysign(std::sqrt(disc), r));
        roots[n++] = q / (0.5 * a);
        if (q != 0) roots[n++] = x0 / q;
    }
    bool found = false;
    for (int i = 0; i < n; ++i) {
        const double z = roots[i];
        if (!(z >= lo - slack && z <= hi + slack)) continue;
        if (!found || (first ? z < tau : z > tau)) tau = z;
        found = true;
    }
    if (found) tau = std::clamp(tau, lo, hi);
    return found;
}

} // namespace

void EpisodeTracker::open(Track& tr, const PairKey& pair, double t, PairObservation k,
                          double force) {
    changed_ = true;
    Episode ep;
    ep.pair = pair;
    if (!tr.seen) {
        ep.onset = t;
        ep.impact_speed = k.rate;
    } else {
        double s = 1, rate = k.rate; // s: fraction of the step [t - dt, t]
        if (tr.in_range && k.in_range && tr.overlap <= 0 && k.overlap > 0) {
            const double a = (!tr.active2 && finite(tr.rate2)) ? (tr.rate - tr.rate2) / dt_ : 0.0;
            double tau = 0;
            if (free_root(tr.overlap, tr.rate, a, 0, dt_, true, tau)) {
                s = tau / dt_;
                rate = tr.rate + a * tau;
            } else {
                const double m0 = tr.rate * dt_, m1 = k.rate * dt_;
                s = hermite_root(tr.overlap, m0, k.overlap, m1);
                rate = hermite_slope(tr.overlap, m0, k.overlap, m1, s) / dt_;
            }
        } else if (finite(force) && finite(tr.force) && tr.force <= 0 && force > 0) {
            s = tr.force / (tr.force - force);
            rate = tr.rate + s * (k.rate - tr.rate);
        }
        ep.onset = t - dt_ + s * dt_;
        ep.impact_speed = rate;
    }
    tr.episode = static_cast<int>(out_->episodes.size());
    tr.best = -std::numeric_limits<double>::infinity();
    tr.best_t = tr.prev_of_best = tr.next = nan;
    tr.pending = false;
    out_->events.push_back({ep.onset, EventKind::onset, pair});
    out_->episodes.push_back(ep);
}

void EpisodeTracker::set_max(Track& tr, Episode& ep) {
    const double y0 = tr.prev_of_best, y1 = tr.best, y2 = tr.next;
    ep.max_overlap = y1;
    ep.t_max_overlap = tr.best_t;
    if (finite(y0) && finite(y2)) {
        const double d = y0 - 2 * y1 + y2;
        if (d < 0) {
            const double s = (y0 - y2) / (2 * d); // in [-1/2, 1/2]: y1 is the largest
            // (y0 - y2)^2 / (8 d) written so that it cannot overflow for
            // overlaps beyond 1e154 (an unstable run before its blow-up).
            ep.max_overlap = y1 - (y0 - y2) * (0.25 * s);
            ep.t_max_overlap = tr.best_t + s * dt_;
        }
    }
    out_->events.push_back({ep.t_max_overlap, EventKind::max_overlap, ep.pair});
}

void EpisodeTracker::end_episode(Track& tr, double t_sep, double rate) {
    Episode& ep = out_->episodes[static_cast<std::size_t>(tr.episode)];
    ep.separation = t_sep;
    ep.rebound_speed = -rate;
    // A contact present at t = 0 at rest has no impact (speed 0): its
    // restitution is undefined (NaN), not the +-inf of rebound / 0.
    ep.restitution = ep.impact_speed > 0 ? ep.rebound_speed / ep.impact_speed : nan;
    out_->events.push_back({ep.separation, EventKind::separation, ep.pair});
    tr.episode = -1;
    tr.closing = false;
}

void EpisodeTracker::close(Track& tr, double t, PairObservation k, double force) {
    changed_ = true;
    set_max(tr, out_->episodes[static_cast<std::size_t>(tr.episode)]);
    if (finite(force) && finite(tr.force) && tr.force > 0 && force <= 0) {
        const double s = tr.force / (tr.force - force);
        end_episode(tr, t - dt_ + s * dt_, tr.rate + s * (k.rate - tr.rate));
    } else if (tr.in_range && k.in_range && tr.overlap > 0 && k.overlap <= 0) {
        // wait for the next step: the free flight after the crossing
        tr.closing = true;
        tr.close_t = t;
        tr.close_overlap = k.overlap;
        tr.close_rate = k.rate;
        const double m0 = tr.rate * dt_, m1 = k.rate * dt_;
        const double s = hermite_root(tr.overlap, m0, k.overlap, m1);
        tr.fallback_t = t - dt_ + s * dt_;
        tr.fallback_rate = hermite_slope(tr.overlap, m0, k.overlap, m1, s) / dt_;
    } else {
        end_episode(tr, t, k.rate);
    }
}

void EpisodeTracker::complete_close(Track& tr, const PairObservation* next, bool next_active) {
    const double a = (next && !next_active) ? (next->rate - tr.close_rate) / dt_ : 0.0;
    double tau = 0;
    if (free_root(tr.close_overlap, tr.close_rate, a, -dt_, 0, false, tau))
        end_episode(tr, tr.close_t + tau, tr.close_rate + a * tau);
    else
        end_episode(tr, tr.fallback_t, tr.fallback_rate);
}

void EpisodeTracker::finish() {
    for (int slot = 0; slot < set_.size(); ++slot) {
        Track& tr = set_.state<Track>(slot);
        if (tr.closing) complete_close(tr, nullptr, false);
        if (tr.episode >= 0) {
            tr.pending = false;
            set_max(tr, out_->episodes[static_cast<std::size_t>(tr.episode)]);
            tr.episode = -1;
        }
    }
    std::stable_sort(out_->events.begin(), out_->events.end(),
                     [](const Event& a, const Event& b) { return a.t < b.t; });
}

} // namespace demlab::dem
