// The pilot run of `demlab advise` (studies/advise_detail.hpp): the scene
// itself with velocity Verlet at a fiftieth of the smallest estimated
// collision time, cut to a particle-step budget, its episodes' impact
// speeds sorted into the contact types they belong to.
#include "common/closed_forms.hpp"
#include "common/errors.hpp"
#include "dem/engine.hpp"
#include "dem/granular.hpp"
#include "studies/advise_detail.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>

namespace demlab::studies::advise::detail {
namespace {

// Which type an episode of the pilot belongs to: its contact's, or the
// first rule's that covers it (index: per contact or rule, its type).
std::optional<std::size_t> type_of(const Scene& s, const std::vector<std::size_t>& index,
                                   const PairKey& k) {
    std::size_t i = 0;
    if (!s.detected) {
        while (i < s.contacts.size() && !(s.contacts[i].key() == k))
            ++i;
    } else {
        const int ga = s.bodies[static_cast<std::size_t>(k.a)].group;
        for (; i < s.rules.size(); ++i) {
            const ContactRule& r = s.rules[i];
            const bool wall = r.kind == ContactRule::Kind::bodies_with_wall;
            if (wall == k.wall &&
                (wall ? (r.wall == k.b && (r.group_a < 0 || r.group_a == ga))
                      : r.covers(ga, s.bodies[static_cast<std::size_t>(k.b)].group)))
                break;
        }
    }
    if (i >= index.size() || index[i] == no_type) return std::nullopt;
    return index[i];
}

double smallest_collision_time(const std::vector<ContactType>& types) {
    double tc = std::numeric_limits<double>::infinity();
    for (const ContactType& t : types)
        for (const MassPair& p : t.pairs)
            if (t.speed_estimate > 0)
                tc = std::min(
                    tc, closed_form::estimated_collision_time(t.law, p.m_eff, t.speed_estimate));
    return tc;
}

} // namespace

Pilot pilot_run(const Scene& scene, std::vector<ContactType>& types,
                const std::vector<std::size_t>& index, const AdviseOptions& opt) {
    Pilot p;
    const double tc = smallest_collision_time(types);
    long free = 0;
    for (const Body& b : scene.bodies)
        free += !b.fixed();
    if (!std::isfinite(tc) || free == 0) {
        p.budget = "no collision time estimate: no pilot run";
        return p;
    }
    p.dt = tc / 50;
    const double steps = std::min(std::floor(opt.pilot_budget / static_cast<double>(free)),
                                  std::floor(scene.end_time / p.dt));
    if (steps < 1) {
        p.budget = "the budget allows no step";
        return p;
    }
    p.steps = static_cast<long>(steps);
    p.end_time = static_cast<double>(p.steps) * p.dt;
    p.budget = fmt::format("{:g} particle-steps (--pilot-budget): {} steps of {} bodies, {:.4g} "
                           "of the scene's {:.4g} s",
                           opt.pilot_budget, p.steps, free, p.end_time, scene.end_time);
    Scene cut = scene;
    cut.end_time = p.end_time;
    cut.sample_dt = p.end_time;
    const auto start = std::chrono::steady_clock::now();
    std::vector<Episode> episodes;
    try {
        if (scene.detected) {
            dem::ManyOptions mo;
            mo.method = p.method;
            mo.dt = p.dt;
            mo.keep_episodes = true;
            episodes = dem::run_many(cut, mo).result.episodes;
        } else {
            dem::Options o;
            o.method = p.method;
            o.dt = p.dt;
            o.record_trajectory = false;
            episodes = dem::run(cut, o).episodes;
        }
    } catch (const NumericalError& e) {
        p.budget += fmt::format("; the pilot failed ({}), so only the estimates serve", e.what());
    }
    p.ran = true;
    p.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    for (const Episode& e : episodes) {
        if (!(e.impact_speed > 0) || !std::isfinite(e.impact_speed)) continue;
        if (auto i = type_of(scene, index, e.pair)) {
            types[*i].speeds.push_back(e.impact_speed);
            ++p.episodes;
        }
    }
    for (ContactType& t : types)
        std::sort(t.speeds.begin(), t.speeds.end());
    return p;
}

} // namespace demlab::studies::advise::detail
