// The budget of the many-body reference (ManyOptions::max_minutes): the
// run's cost estimated from its counts (CVODE steps x cluster bodies, and
// windows x bodies for the candidate grid), not from the wall clock, so
// that whether a scene fits does not depend on the machine's load and the
// same run stops at the same place every time. It stops when the estimate
// reaches the budget, or earlier when the cost rate of the recent run
// (over at least end_time / 200) projects past it: a settling bed that
// lands, or a dense packing, says so within its first expensive part
// instead of running for hours. docs/many-reference.md, "Refusals and
// budgets".
#pragma once
#include "common/errors.hpp"
#include "reference/many.hpp"

#include <fmt/core.h>

#include <string>
#include <vector>

namespace demlab::reference::detail {

class ManyBudget {
public:
    // Seconds on the project's 2-core VM at real-time priority (chrt -f
    // 50, an idle core): per CVODE step of a cluster, per step and body of
    // it, per body and window (closed-form flight, candidate grid). Fitted
    // on a gas, a bouncing bed, both with whole components, and a dense
    // stack (within 6 %), and on the free fall of settled_bed.toml
    // (docs/many-reference.md, "The budget").
    static constexpr double s_step = 1.36e-6;
    static constexpr double s_body_step = 0.49e-6;
    static constexpr double s_body_window = 0.68e-6;
    // A frictional scene's steps cost 1.7x (spins, springs and works in the
    // state, four roots a pair, a second right-hand side for the roots of
    // slipping contacts): fitted on box27f, a gas and a bed of 125 with
    // friction, 1.52-1.81 (docs/many-reference.md, "Friction").
    static constexpr double friction_step_factor = 1.7;

    static double minutes(const ManyCounts& c) {
        const double f = c.frictional ? friction_step_factor : 1.0;
        return (f * (s_step * c.steps + s_body_step * c.body_steps) +
                s_body_window * c.body_windows) /
               60;
    }

    ManyBudget(double max_minutes, double end_time, std::string source)
        : max_(max_minutes), end_(end_time), source_(std::move(source)) {
        marks_.push_back({0.0, 0.0});
    }

    /// After a window ending at T: throws InputError naming --max-minutes
    /// when the estimate at T, or the projection to end_time, exceeds it.
    void check(double T, const ManyCounts& c) {
        if (!(max_ > 0)) return;
        const double spent = minutes(c);
        if (T >= marks_.back().t + end_ / 200) marks_.push_back({T, spent});
        double rate = 0; // minutes per simulated second, recently
        if (marks_.size() >= 2) {
            const Mark& m = marks_[marks_.size() - 2];
            if (T > m.t) rate = (spent - m.cost) / (T - m.t);
        }
        const double projected = spent + rate * (end_ - T);
        if (!(spent >= max_ || projected > max_)) return;
        const double fits = rate > 0 ? T + (max_ - spent) / rate : T;
        throw InputError(fmt::format(
            "--max-minutes: the many-body reference of {} would cost about {:.3g} minutes on "
            "the project's machine at its recent cost rate (estimated from its counts: {:.3g} "
            "minutes by t = {:.6g} s of end_time {} s, then {:.3g} minutes per simulated "
            "second; a bed that is still settling only gets dearer), over the budget of {} "
            "minutes; give a larger --max-minutes, a shorter end_time (at most about {:.3g} s "
            "fits), or fewer bodies (the cost grows with CVODE steps x the bodies of clusters "
            "in contact: docs/many-reference.md); --max-events bounds the contact events",
            source_, projected, spent, T, end_, rate, max_, fits));
    }

private:
    struct Mark {
        double t, cost;
    };
    double max_, end_;
    std::string source_;
    std::vector<Mark> marks_;
};

} // namespace demlab::reference::detail
