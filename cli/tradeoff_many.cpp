// `demlab tradeoff MANYSCENE --measure M ...`: the many-body trade-off
// (studies/tradeoff_many.hpp) and its lines on stdout.
#include "cli/tradeoff_many.hpp"

#include "common/errors.hpp"
#include "studies/tradeoff_many_detail.hpp"

#include <fmt/core.h>

#include <cmath>

namespace demlab::cli {

void tradeoff_many(const Scene& scene, const studies::ManyTradeoffOptions& opt) {
    const studies::ManyTradeoffResult r = studies::run_many_tradeoff(scene, opt);
    int failed = 0;
    for (const auto& p : r.points)
        failed += !p.outcome.ok();
    const bool tangential = r.measure == studies::ManyMeasure::tangential;
    fmt::print("{}: {} points ({} failed), {} error, collision time {:.4g} s ({}); reference "
               "{:.3g} s, {} events{}\n",
               r.scene, r.points.size(), failed, studies::to_string(r.measure), r.collision_time,
               tangential ? "the frictional reference's contact" : "the reference's median episode",
               r.reference_wall_s, r.reference_events, r.reference_cached ? " (cached)" : "");
    for (const std::string& w : r.reference_warnings)
        fmt::print("  the reference was accepted with a warning (--inaccuracy warn): {}\n", w);
    for (const auto& c : r.choices) {
        const std::string who = studies::tradeoff_many_detail::cheaper(r, c);
        if (!c.best) {
            fmt::print("  target {:g}: no fixed-step point reaches it; the reference ({:.3g} s)\n",
                       c.target, r.reference_wall_s);
            continue;
        }
        const auto& p = r.points[*c.best];
        fmt::print("  target {:g}: {} dt {:.3g} s ({:.3g} steps/collision), error {:.3g}, {:.3g} "
                   "s: {} is cheaper (reference {:.3g} s)\n",
                   c.target, p.method, p.dt, p.steps_per_collision, p.error, p.wall_s, who,
                   r.reference_wall_s);
    }
    fmt::print("{}", studies::equal_accuracy_text(r.equal));
    if (!r.plot_message.empty()) fmt::print("  plot: {}\n", r.plot_message);
    fmt::print("  -> {}/tradeoff.csv, tradeoff.json, tradeoff.png\n", opt.out_dir);
}

} // namespace demlab::cli
