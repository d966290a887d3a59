// The many-body run (granular.hpp): the checks of the options and the choice
// of law type; each law's run (its end rule, periodicity and scheme family,
// granular_typed.hpp) is compiled in a translation unit of its own.
#include "dem/granular.hpp"

#include "common/errors.hpp"
#include "common/sample_budget.hpp"
#include "dem/granular_run.hpp"
#include "dem/schemes.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

namespace demlab::dem {
namespace granular_detail {

double lowest_gravity_energy(const Scene& scene, const Bodies& B) {
    if (!scene.box || scene.gravity.isZero()) return scene.gravity.isZero() ? 0.0 : NAN;
    double per_mass = 0;
    for (int a = 0; a < 3; ++a) {
        const double g = scene.gravity[a];
        if (g == 0) continue;
        if (scene.box->periodic[static_cast<std::size_t>(a)]) return NAN;
        per_mass -= g * (g > 0 ? scene.box->max[a] : scene.box->min[a]);
    }
    double m = 0;
    for (int k = 0; k < B.nfree; ++k)
        m += B.m[static_cast<std::size_t>(k)];
    return m * per_mass;
}

NeighbourSettings search_settings(const Scene& scene, const ManyOptions& opt) {
    NeighbourSettings ns;
    ns.dimension = scene.dimension;
    ns.skin = skin_of(scene, opt);
    ns.box = scene.box;
    if (opt.max_memory > 0) ns.memory_budget = static_cast<std::size_t>(opt.max_memory);
    return ns;
}

} // namespace granular_detail

std::string bodies_in_contact(const BodyNames& names, const Bodies& B, const ContactLayer& C,
                              std::size_t most) {
    std::vector<std::int32_t> ids;
    for (std::size_t k = 0; k < C.pairs.size(); ++k)
        if (C.pairs.open(k))
            ids.push_back(B.id[static_cast<std::size_t>(C.pairs.keys[k].i)]),
                ids.push_back(B.id[static_cast<std::size_t>(C.pairs.keys[k].j)]);
    for (std::size_t k = 0; k < C.walls.size(); ++k)
        if (C.walls.open(k)) ids.push_back(B.id[static_cast<std::size_t>(C.walls.keys[k].body)]);
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    if (ids.empty()) return "none";
    std::string s;
    for (std::size_t k = 0; k < std::min(most, ids.size()); ++k)
        s += (k ? ", " : "") + names[static_cast<std::size_t>(ids[k])];
    if (ids.size() > most) s += fmt::format(" and {} more", ids.size() - most);
    return s;
}

std::string friction_refusal(const Scene& scene, const std::string& method) {
    if (!scene.frictional()) return {};
    const SchemeEntry* entry = find_entry(method);
    if (entry && std::holds_alternative<TableMethod>(entry->coefficients))
        return fmt::format("--method {}: a frictional many-body scene ({}) is not served by the "
                           "table methods: a table holds the normal contact alone (run it with "
                           "verlet or se)",
                           method, scene.source);
    if (!entry || std::holds_alternative<const KickDriftKick*>(entry->coefficients)) return {};
    if (std::holds_alternative<Bdf>(entry->coefficients))
        return fmt::format("--method {}: a frictional many-body scene ({}) is not served by the "
                           "backward differences: their Newton solve needs the Jacobian of the "
                           "tangential forces, springs and torques, which the engine does not "
                           "build (run it with verlet, se, rk4, abm4 or gear; docs/friction.md)",
                           method, scene.source);
    for (const ContactRule& r : scene.rules)
        if (r.friction.rolling_mu > 0)
            return fmt::format(
                "--method {}: rolling resistance ({}: rolling_mu = {:g}) runs with the "
                "splitting schemes (verlet, se) alone: its torque is capped at what stops the "
                "rotation within one step, a rule of the fixed step that is not a rate a "
                "generic scheme can integrate (docs/friction.md)",
                method, r.where, r.friction.rolling_mu);
    return {};
}

std::string many_body_refusal(const std::string& method) {
    const SchemeEntry* entry = find_entry(method);
    if (!entry) return fmt::format("--method {}: not a scheme of the registry", method);
    return {};
}

ManyResult run_many(const Scene& scene, const ManyOptions& opt, const SampleSink& sink) {
    if (!scene.detected)
        throw InputError(
            fmt::format("{}: not a many-body scene (it has no [[fill]])", scene.source));
    if (const std::string why = many_body_refusal(opt.method); !why.empty()) throw InputError(why);
    if (const std::string why = friction_refusal(scene, opt.method); !why.empty())
        throw InputError(why);
    const auto* kdk = std::get_if<const KickDriftKick*>(&find_entry(opt.method)->coefficients);
    if (!kdk) // the generic families and the table methods take one law per rule
        if (const std::string why = per_pair_refusal(scene, "--method " + opt.method); !why.empty())
            throw InputError(why);
    if (!(std::isfinite(opt.dt) && opt.dt > 0))
        throw InputError(fmt::format("--dt: expected a time step > 0 s, got {}", opt.dt));
    if (opt.dt > scene.end_time)
        throw InputError(fmt::format("--dt: {} s exceeds the scene's end_time {} s ({})", opt.dt,
                                     scene.end_time, scene.source));
    if (opt.threads < 1 || opt.threads > 1024)
        throw InputError(fmt::format("--threads: expected 1 to 1024, got {}", opt.threads));
    if (!(opt.skin >= 0) || !std::isfinite(opt.skin))
        throw InputError(fmt::format("--skin: expected a length >= 0 m, got {}", opt.skin));
    const std::int64_t steps = count_of(scene.end_time, opt.dt, "--dt (steps to end_time)");
    if (steps > opt.max_steps)
        throw InputError(fmt::format("--dt {:g} s: {} steps to end_time {:g} s exceed the step "
                                     "budget of {} (--max-steps)",
                                     opt.dt, steps, scene.end_time, opt.max_steps));
    const double sdt = opt.sample_dt > 0 ? opt.sample_dt : scene.sample_dt;
    if (opt.keep_trajectory)
        check_sample_memory(scene.end_time, sdt, scene.bodies.size(), scene.dimension,
                            opt.max_memory,
                            opt.sample_dt > 0 ? fmt::format("--sample {:g} s", sdt)
                                              : fmt::format("{}: sample_interval", scene.source));
    const RuleTables rt = rule_tables(scene);
    const Coefficients& coef = find_entry(opt.method)->coefficients;
    const Law law = scene.rules.empty() ? Law{Linear{}} : scene.rules.front().law;
    const bool force_end = std::visit([](const auto& l) { return l.end == EndRule::force; }, law);
    const bool periodic = scene.box && scene.box->any_periodic();
    const long n = static_cast<long>(steps);
    if (rt.per_pair)
        return granular_detail::run_per_pair(scene, opt, sink, rt, **kdk, n, force_end);
    return std::visit(
        [&](const auto& l) {
            using W = std::decay_t<decltype(l)>;
            return granular_detail::run_law<W>(scene, opt, sink, rt, coef, n, force_end, periodic);
        },
        law);
}

ManyResult run_many(Scene&& scene, const ManyOptions& opt, const SampleSink& sink) {
    ManyOptions own = opt;
    own.release_bodies = &scene.bodies;
    return run_many(static_cast<const Scene&>(scene), own, sink);
}

} // namespace demlab::dem
