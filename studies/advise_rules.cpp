// The usual rules beside the advice (studies/advise.hpp), each with velocity
// Verlet as DEM codes run it:
//  - dt = t_c/50, t_c the elastic closed-form collision time at the 95 %
//    impact speed of the hardest contact type (Hertz's for k x^1.5 laws);
//  - LIGGGHTS' `fix check/timestep/gran` (its documentation, cited in
//    docs/advise.md): the Rayleigh time dt_r = pi r sqrt(rho/G) / (0.1631 nu
//    + 0.8766) and the Hertz time dt_h = 2.87 (m_eff^2 / (r_eff Y_eff^2
//    v_max))^0.2; the fix warns when dt exceeds fraction_r dt_r or
//    fraction_h dt_h, and the rule here is dt = that fraction of each.
#include "common/law_registry.hpp"
#include "studies/advise.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace demlab::studies::advise {

double rayleigh_time(double radius, double density, double shear_modulus, double poisson) {
    return std::numbers::pi * radius * std::sqrt(density / shear_modulus) /
           (0.1631 * poisson + 0.8766);
}

double hertz_time(double m_eff, double r_eff, double y_eff, double v_max) {
    return 2.87 * std::pow(m_eff * m_eff / (r_eff * y_eff * y_eff * v_max), 0.2);
}

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

// Y* of a law whose elastic part is k x^1.5 (k = 4/3 Y* sqrt(R*)); NaN otherwise.
double y_star(const Law& law, double r_eff) {
    double k = nan, alpha = 1.5;
    for (const auto& [name, value] : law_params(law)) {
        if (name == "k") k = value;
        if (name == "alpha") alpha = value;
    }
    if (law_name(law) == "linear" || alpha != 1.5 || !(k > 0)) return nan;
    return 0.75 * k / std::sqrt(r_eff);
}

void score_rule(Rule& rule, const std::vector<SingleContact>& contacts, const AdviseOptions& opt) {
    rule.errors.assign(contacts.size(), nan);
    if (!std::isfinite(rule.dt)) return;
    rule.worst_error = 0;
    for (std::size_t q = 0; q < contacts.size(); ++q) {
        if (!contacts[q].failure.empty()) continue;
        const Point p = run_single(contacts[q], "verlet", rule.dt, opt.measure);
        if (p.outcome.ok()) {
            rule.errors[q] = p.error;
            rule.worst_error = std::max(rule.worst_error, p.error);
        } else {
            rule.worst_error = inf;
            rule.failure = fmt::format("{}: {}", status_name(p.outcome), p.outcome.message);
        }
    }
}

Rule rayleigh_rule(const Scene& scene, const Population& pop, const AdviseOptions& opt) {
    Rule rule;
    rule.name = "Rayleigh";
    rule.fraction = opt.rayleigh_fraction;
    // Y* of the first k x^1.5 type, for the moduli when no material gives them
    double ystar = nan;
    for (const ContactType& t : pop.types)
        if (std::isnan(ystar)) ystar = y_star(t.law, t.pairs.front().r_eff);
    double best = inf, r_at = 0, rho_at = 0, g_at = 0, nu_at = 0;
    std::string source;
    for (const Body& b : scene.bodies) {
        if (b.fixed()) continue;
        double E = nan, nu = nan,
               rho = b.mass / (4.0 / 3.0 * std::numbers::pi * std::pow(b.radius, 3));
        if (b.material >= 0) {
            const Material& m = scene.materials[static_cast<std::size_t>(b.material)];
            E = m.youngs_modulus;
            nu = m.poisson_ratio;
            source = "the bodies' [[material]]";
        } else if (opt.poisson_ratio && std::isfinite(ystar)) {
            nu = *opt.poisson_ratio;
            E = 2 * (1 - nu * nu) * ystar; // like spheres: 1/Y* = 2 (1 - nu^2) / E
            source = fmt::format("E = 2 (1 - nu^2) Y* from the law's k (Y* = {:.4g} Pa) and "
                                 "--poisson-ratio {:g}",
                                 ystar, nu);
        }
        if (!std::isfinite(E)) continue;
        const double G = E / (2 * (1 + nu));
        const double t = rayleigh_time(b.radius, rho, G, nu);
        if (t < best) best = t, r_at = b.radius, rho_at = rho, g_at = G, nu_at = nu;
    }
    if (!std::isfinite(best)) {
        rule.not_applicable =
            std::isfinite(ystar)
                ? "no [[material]] gives Poisson's ratio and the shear modulus: pass "
                  "--poisson-ratio NU to derive them from the law's stiffness"
                : "no [[material]], and no k x^1.5 law to derive Young's modulus from";
        return rule;
    }
    rule.time = best;
    rule.dt = rule.fraction * best;
    rule.definition = fmt::format("pi r sqrt(rho/G)/(0.1631 nu + 0.8766), r = {:.4g} m, rho = "
                                  "{:.4g} kg/m^3 (mass over the sphere's volume), G = {:.4g} Pa, "
                                  "nu = {:g} ({})",
                                  r_at, rho_at, g_at, nu_at, source);
    return rule;
}

Rule hertz_rule(const Population& pop, const AdviseOptions& opt) {
    Rule rule;
    rule.name = "Hertz";
    rule.fraction = opt.hertz_fraction;
    double v_max = 0;
    for (const ContactType& t : pop.types)
        v_max = std::max(v_max, t.speeds.empty() ? t.speed_estimate : t.speeds.back());
    double best = inf;
    std::string at;
    for (const ContactType& t : pop.types)
        for (const MassPair& p : t.pairs) {
            const double y = y_star(t.law, p.r_eff);
            if (!std::isfinite(y) || !(v_max > 0)) continue;
            const double h = hertz_time(p.m_eff, p.r_eff, y, v_max);
            if (h < best) {
                best = h;
                at = fmt::format("m_eff = {:.4g} kg, r_eff = {:.4g} m, Y_eff = {:.4g} Pa (3k / (4 "
                                 "sqrt(r_eff))) of {} ({})",
                                 p.m_eff, p.r_eff, y, t.name, p.label);
            }
        }
    if (!std::isfinite(best)) {
        rule.not_applicable = "no contact law with an elastic part k x^1.5 (Hertz)";
        return rule;
    }
    rule.time = best;
    rule.dt = rule.fraction * best;
    rule.definition = fmt::format("2.87 (m_eff^2 / (r_eff Y_eff^2 v_max))^0.2, {}, v_max = {:.4g} "
                                  "m/s (the population's largest impact speed)",
                                  at, v_max);
    return rule;
}

} // namespace

std::vector<Rule> usual_rules(const Scene& scene, const Population& pop,
                              const std::vector<SingleContact>& contacts, const AdviseOptions& opt,
                              double tc95) {
    std::vector<Rule> rules;
    Rule tc;
    tc.name = "t_c/50";
    tc.time = tc95;
    tc.fraction = 1.0 / 50;
    tc.dt = tc95 / 50;
    tc.definition = "t_c: the elastic closed-form collision time (Hertz's for k x^1.5 laws) at "
                    "the 95 % impact speed (or the estimate), smallest over the contact types "
                    "and mass pairs";
    rules.push_back(tc);
    rules.push_back(rayleigh_rule(scene, pop, opt));
    rules.push_back(hertz_rule(pop, opt));
    for (Rule& r : rules)
        score_rule(r, contacts, opt);
    return rules;
}

} // namespace demlab::studies::advise
