// The search of `demlab advise` (studies/advise.hpp): every method over one
// ladder of steps shared by all quantiles, dt_k = t_c,min / 2^(k/4) from two
// steps per collision of the hardest quantile down to
// --max-steps-per-contact; a method's step is the coarsest rung at which
// every quantile meets the target and the next two finer rungs do too (an
// error curve may cross zero at one coarse step); the advice is the method
// whose step costs least per simulated second.
#include "studies/advise.hpp"
#include "common/errors.hpp"
#include "dem/engine.hpp"
#include "dem/granular.hpp"
#include "studies/sweep.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace demlab::studies::advise {
namespace {

std::vector<std::string> chosen_methods(const Scene& scene, const AdviseOptions& opt) {
    std::vector<std::string> out;
    if (opt.methods.empty()) {
        for (const dem::SchemeInfo& s : dem::schemes())
            out.emplace_back(s.name);
        // The curve methods build one curve per contact type (0.04 s); the
        // motion tables, one table per step, take seconds each: asked for only.
        if (!scene.detected)
            for (const char* m : {"table-curve", "table-curve-strang"})
                out.emplace_back(m);
    } else {
        for (const std::string& m : opt.methods)
            if (!dem::find_scheme(m))
                throw InputError(fmt::format("--methods: unknown method '{}' (expected one of {})",
                                             m, dem::scheme_names()));
        out = opt.methods;
    }
    if (!scene.detected) return out;
    std::vector<std::string> kept; // the many-body engine's own refusals
    for (const std::string& m : out) {
        std::string why = dem::many_body_refusal(m);
        if (why.empty()) why = dem::friction_refusal(scene, m);
        if (why.empty())
            kept.push_back(m);
        else if (!opt.methods.empty())
            throw InputError(why);
    }
    return kept;
}

void check_options(const AdviseOptions& opt) {
    if (!(opt.target > 0) || !std::isfinite(opt.target))
        throw InputError(
            fmt::format("--target-error: expected a finite number > 0, got {}", opt.target));
    if (!(opt.pilot_budget >= 0) || !std::isfinite(opt.pilot_budget))
        throw InputError(fmt::format("--pilot-budget: expected a finite number >= 0 "
                                     "(particle-steps), got {}",
                                     opt.pilot_budget));
    if (!(opt.max_steps_per_contact >= 4 && opt.max_steps_per_contact <= 1e6))
        throw InputError(fmt::format("--max-steps-per-contact: expected a number in [4, 1e+06], "
                                     "got {}",
                                     opt.max_steps_per_contact));
    for (auto [flag, f] : {std::pair{"--rayleigh-fraction", opt.rayleigh_fraction},
                           {"--hertz-fraction", opt.hertz_fraction}})
        if (!(f > 0 && f <= 1))
            throw InputError(fmt::format("{}: expected a number in (0, 1], got {}", flag, f));
    if (opt.poisson_ratio && !(*opt.poisson_ratio > -1 && *opt.poisson_ratio < 0.5))
        throw InputError(fmt::format("--poisson-ratio: expected a number in (-1, 0.5), got {}",
                                     *opt.poisson_ratio));
}

// One method down the ladder (its points appended to `points`).
MethodAdvice scan(const std::string& method, const std::vector<SingleContact>& contacts,
                  const Population& pop, double t_min, const AdviseOptions& opt,
                  std::vector<Point>& points) {
    MethodAdvice a;
    a.method = method;
    const int last = static_cast<int>(std::floor(4 * std::log2(opt.max_steps_per_contact)));
    int run = 0; // consecutive rungs meeting the target
    MethodAdvice candidate;
    for (int k = 4; k <= last && run < 3; ++k) {
        const double dt = t_min / std::exp2(k / 4.0);
        double worst = 0, evals = 0;
        std::string hardest;
        bool ok = true;
        for (std::size_t q = 0; q < contacts.size(); ++q) {
            if (!contacts[q].failure.empty()) continue;
            Point p = run_single(contacts[q], method, dt, opt.measure);
            p.quantile = q;
            ok = ok && p.outcome.ok();
            if (p.outcome.ok() && p.error >= worst)
                worst = p.error, hardest = pop.quantiles[q].label;
            if (p.outcome.ok()) evals = std::max(evals, p.evals_per_step);
            const bool unsupported = p.outcome.status == PointStatus::unsupported;
            if (unsupported) a.refused = p.outcome.message;
            points.push_back(std::move(p));
            if (unsupported) return a; // the method refuses the contact at every step
        }
        if (ok && !(worst >= a.best_error)) {
            a.best_error = worst;
            a.best_error_dt = dt;
            a.best_error_cost_rate = evals / dt;
            a.hardest = hardest;
        }
        if (ok && worst <= opt.target) {
            if (run++ == 0) {
                candidate.dt = dt;
                candidate.worst_error = worst;
                candidate.evals_per_step = evals;
                candidate.hardest = hardest;
            }
        } else {
            run = 0;
        }
    }
    if (run > 0) { // met at the last one or two rungs too: accepted unconfirmed
        a.dt = candidate.dt;
        a.worst_error = candidate.worst_error;
        a.evals_per_step = candidate.evals_per_step;
        a.cost_rate = candidate.evals_per_step / candidate.dt;
        a.hardest = candidate.hardest;
    }
    return a;
}

} // namespace

AdviseResult run_advise(const Scene& scene, const AdviseOptions& opt) {
    check_options(opt);
    // its single contacts take one law per rule
    if (const std::string why = per_pair_refusal(scene, "demlab advise"); !why.empty())
        throw InputError(why);
    const std::vector<std::string> methods = chosen_methods(scene, opt);
    auto say = [&](const std::string& s) {
        if (opt.verbose) fmt::print(stderr, "advise: {}\n", s);
    };
    AdviseResult r;
    r.scene = scene.name;
    r.scene_file = scene.source;
    r.scene_hash = scene.hash;
    r.options = opt;
    say("the population of contacts (pilot run)");
    r.population = collect_population(scene, opt);
    const Population& pop = r.population;

    say(fmt::format("{} single contacts against the reference", pop.quantiles.size()));
    std::vector<SingleContact> contacts(pop.quantiles.size());
    parallel_for(
        contacts.size(),
        [&](std::size_t i) {
            const Quantile& q = pop.quantiles[i];
            const ContactType& t = pop.types[q.type];
            contacts[i] =
                single_contact(t, t.pairs[q.pair], q.speed, scene.dimension, opt.reference);
        },
        "advise single contacts", opt.threads);
    for (const SingleContact& c : contacts)
        r.left_out.push_back(c.failure);
    r.hardest_collision_time = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < contacts.size(); ++i)
        if (contacts[i].failure.empty())
            r.hardest_collision_time =
                std::min(r.hardest_collision_time, pop.quantiles[i].collision_time);
    if (!std::isfinite(r.hardest_collision_time))
        throw InputError(fmt::format("{}: no quantile of the population gives a contact that "
                                     "ends ({}): nothing to advise a step for",
                                     scene.source, contacts.front().failure));
    r.tc95 = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < contacts.size(); ++i) {
        const std::string& l = pop.quantiles[i].label;
        if (contacts[i].failure.empty() && (l.find("p95") != std::string::npos || l == "estimate"))
            r.tc95 = std::min(r.tc95, pop.quantiles[i].collision_time);
    }

    say(fmt::format("{} methods down the ladder to {:g} steps per contact", methods.size(),
                    opt.max_steps_per_contact));
    std::vector<std::vector<Point>> per_method(methods.size());
    r.methods.resize(methods.size());
    parallel_for(
        methods.size(),
        [&](std::size_t i) {
            r.methods[i] =
                scan(methods[i], contacts, pop, r.hardest_collision_time, opt, per_method[i]);
        },
        "advise ladder", opt.threads);
    for (auto& v : per_method)
        for (auto& p : v)
            r.points.push_back(std::move(p));
    for (std::size_t i = 0; i < r.methods.size(); ++i)
        if (std::isfinite(r.methods[i].cost_rate) &&
            (!r.best || r.methods[i].cost_rate < r.methods[*r.best].cost_rate))
            r.best = i;
    if (!r.best) {
        const MethodAdvice* b = nullptr;
        for (const MethodAdvice& m : r.methods)
            if (std::isfinite(m.best_error) && (!b || m.best_error < b->best_error)) b = &m;
        if (!b)
            throw InputError(fmt::format("--target-error {:g}: no method gives a usable point on "
                                         "any quantile of {} (every run failed)",
                                         opt.target, scene.source));
        throw InputError(fmt::format(
            "--target-error {:g}: no method reaches it within {:g} steps per contact "
            "(--max-steps-per-contact); the best reachable is {:.3g} ({} error, {} at dt = "
            "{:.4g} s, {:.4g} evaluations per contact per simulated second)",
            opt.target, opt.max_steps_per_contact, b->best_error, to_string(opt.measure), b->method,
            b->best_error_dt, b->best_error_cost_rate));
    }
    say("the usual rules");
    r.rules = usual_rules(scene, pop, contacts, opt, r.tc95);
    if (opt.check_scene) {
        say("the check on the scene itself");
        const MethodAdvice& b = r.methods[*r.best];
        r.reference = scene_reference(pop.scene, opt);
        r.checks.push_back(
            check_on_scene(pop.scene, r.reference, b.method, b.dt, opt, &r.advised_run));
        if (r.checks.front().status == "misses")
            r.refined = refine_on_scene(pop.scene, r.reference, r.methods, opt, &r.advised_run);
        if (r.reference.available)
            for (const Rule& rule : r.rules)
                if (std::isfinite(rule.dt))
                    r.checks.push_back(
                        check_on_scene(pop.scene, r.reference, "verlet", rule.dt, opt));
    }
    return r;
}

} // namespace demlab::studies::advise
