// Which tables a many-body scene needs (granular_table.hpp): one per law
// shape, the rules' effective masses and the rate each table must cover.
#include "common/errors.hpp"
#include "common/geometry.hpp"
#include "common/law_registry.hpp"
#include "dem/granular_setup.hpp"
#include "dem/granular_table.hpp"
#include "dem/table_run.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace demlab::dem {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

struct Range {
    double lo = inf, hi = 0;
    void add(double m) { lo = std::min(lo, m), hi = std::max(hi, m); }
    bool empty() const { return !(lo <= hi); }
};

// The speed a body can reach from its own energy: its speed and a fall
// across the box along gravity (or over the whole run without a box).
double speed_bound(const Scene& scene, const Body& b) {
    const double v = b.v.norm(), g = scene.gravity.norm();
    if (g == 0) return v;
    if (!scene.box) return v + g * scene.end_time;
    const Vec3 len = scene.box->max - scene.box->min;
    double drop = 0;
    for (int a = 0; a < 3; ++a)
        if (scene.gravity[a] != 0) {
            if (scene.box->periodic[static_cast<std::size_t>(a)]) return v + g * scene.end_time;
            drop += len[a] * std::abs(scene.gravity[a]) / g;
        }
    return std::sqrt(v * v + 2 * g * drop);
}

// The elastic exponent, and whether the normal form is free of the mass
// (so that pairs of any effective mass share one table by scaling).
struct Shape {
    double alpha = 1.5;
    bool mass_free = false;
};
Shape shape_of(const Law& law) {
    return std::visit(
        [](const auto& l) -> Shape {
            using L = std::decay_t<decltype(l)>;
            // kuwabara-kono too: k x^1.5 + c x^0.5 v with x = l x', v = l v',
            // l = (m/m_ref)^2, is (m/m_ref) times the same law at m_ref, so
            // the scaled pair is that of m_ref, its impact speed scaled too
            // (lambda(m, v0) = lambda(m_ref, v0 / l))
            if constexpr (std::is_same_v<L, Tsuji> || std::is_same_v<L, Hertz> ||
                          std::is_same_v<L, KuwabaraKono>)
                return {1.5, true};
            else if constexpr (std::is_same_v<L, PowerLaw>)
                return {l.alpha, l.alpha != 1};
            else if constexpr (std::is_same_v<L, General>)
                return {l.alpha, l.c == 0 && l.alpha != 1};
            else
                return {1.0, false};
        },
        law);
}

bool same_law(const Law& a, const Law& b) {
    if (a.index() != b.index() || end_rule(a) != end_rule(b)) return false;
    return law_params(a) == law_params(b);
}

} // namespace

ManyTablePlan many_table_plan(const Scene& scene, const std::string& method) {
    // one table per law shape: a rule whose parameters vary per pair has none
    if (const std::string why = per_pair_refusal(scene, "--method " + method); !why.empty())
        throw InputError(why);
    const RuleTables rt = rule_tables(scene);
    // masses of the bodies by group (free ones; a fixed body's pairs have
    // the other body's mass), and each group's largest speed
    const std::size_t G = scene.groups.size() + 1;
    std::vector<Range> mass(G);
    std::vector<bool> has_fixed(G, false);
    std::vector<double> speed(G, 0.0);
    for (const Body& b : scene.bodies) {
        const auto g = static_cast<std::size_t>(b.group + 1);
        if (b.fixed())
            has_fixed[g] = true;
        else
            mass[g].add(b.mass);
        speed[g] = std::max(speed[g], speed_bound(scene, b));
    }
    const auto side = [&](int want, Range& r, bool& fixed, double& v) {
        for (std::size_t g = 0; g < G; ++g)
            if (want < 0 || static_cast<int>(g) == want + 1) {
                if (!mass[g].empty()) r.add(mass[g].lo), r.add(mass[g].hi);
                fixed = fixed || has_fixed[g];
                v = std::max(v, speed[g]);
            }
    };
    ManyTablePlan plan;
    const auto place = [&](int r, bool wall) {
        const ContactRule& rule = scene.rules[static_cast<std::size_t>(r)];
        if (rule.friction.active())
            throw InputError(fmt::format(
                "{}: --method {}: friction (mu = {}) is not served by the table methods: a "
                "table holds the normal contact alone (run it with verlet or se)",
                rule.where, method, rule.friction.mu));
        // a law without a table: its own message (speed-dependent laws are
        // served by a curve family, the contact's impact speed kept per pair)
        try {
            (void)table::normalise_family(rule.law, 1.0);
        } catch (const InputError& e) {
            throw InputError(fmt::format("{}: --method {}: {}", rule.where, method, e.what()));
        }
        Range ra, rb;
        bool fa = false, fb = false;
        double va = 0, vb = 0;
        side(rule.group_a, ra, fa, va);
        Range m;
        double v;
        if (wall) {
            m = ra, v = 1.25 * va;
        } else {
            side(rule.group_b, rb, fb, vb);
            if (!ra.empty() && !rb.empty())
                m.add(effective_mass(ra.lo, rb.lo)), m.add(effective_mass(ra.hi, rb.hi));
            if (fa && !rb.empty()) m.add(rb.lo), m.add(rb.hi);
            if (fb && !ra.empty()) m.add(ra.lo), m.add(ra.hi);
            v = 1.25 * (va + vb);
        }
        if (m.empty()) return -1; // covers no pair that moves
        const Shape sh = shape_of(rule.law);
        ManyTableGroup g{rule.law, m.lo, 0.0, v, rule.where};
        if (m.lo != m.hi) {
            if (!sh.mass_free)
                throw InputError(fmt::format(
                    "{}: --method {}: its pairs' effective masses range from {:.6g} to {:.6g} kg, "
                    "and the normalised form of law '{}' depends on the effective mass, so one "
                    "table cannot serve them; polydisperse pairs need a law whose normal form is "
                    "free of it (tsuji, hertz, power with alpha != 1)",
                    rule.where, method, m.lo, m.hi, law_name(rule.law)));
            g.m_ref = std::sqrt(m.lo * m.hi);
            g.power = 1 / (sh.alpha - 1);
            // the lightest pair's states scale up by (m_ref / m_lo)^power
            g.v_max = v * std::pow(g.m_ref / m.lo, g.power);
        }
        for (std::size_t k = 0; k < plan.groups.size(); ++k) {
            ManyTableGroup& h = plan.groups[k];
            if (same_law(h.law, g.law) && h.m_ref == g.m_ref && h.power == g.power) {
                h.v_max = std::max(h.v_max, g.v_max);
                h.rules += "; " + g.rules;
                return static_cast<int>(k);
            }
        }
        plan.groups.push_back(g);
        return static_cast<int>(plan.groups.size() - 1);
    };
    for (const int r : rt.body_rules)
        plan.body_group.push_back(place(r, false));
    for (const int r : rt.wall_rules)
        plan.wall_group.push_back(place(r, true));
    for (ManyTableGroup& g : plan.groups)
        g.v_max = std::max(g.v_max, 1e-6); // a scene at rest still needs a table
    return plan;
}

std::vector<std::string> check_many_tables(const ManyTablePlan& plan, const table::TableSet& ts,
                                           bool curve, double dt) {
    const char* method = curve ? "table-curve" : "table";
    const std::size_t n = plan.groups.size();
    if ((curve ? ts.kind != table::TableSet::Kind::curve
               : ts.kind != table::TableSet::Kind::motion) ||
        (curve ? ts.curves.size() : ts.motion.size()) != n)
        throw InputError(fmt::format("--method {}: the tables given do not match the scene's {} "
                                     "law shapes (expected {} {})",
                                     method, n, n, curve ? "curves" : "motion tables"));
    std::vector<std::string> warnings;
    for (std::size_t i = 0; i < n; ++i) {
        const ManyTableGroup& g = plan.groups[i];
        const table::Normalisation norm = table::normalise_family(g.law, g.m_ref);
        const table::CurveFamily* family =
            curve && i < ts.families.size() ? ts.families[i].get() : nullptr;
        if (curve) {
            if (!ts.curves[i]) throw InputError("--method table-curve: no curve for " + g.rules);
            if (norm.speed_free() == (family != nullptr))
                throw InputError(fmt::format(
                    "the curve for {} {}", g.rules,
                    family ? "holds a family of curves, but its law is speed-free"
                           : "is a single curve, but its law's damping depends on the impact "
                             "speed and needs a family of curves"));
            const table::NormalForm want = norm.form;
            const table::NormalForm& have =
                family ? family->curves.front().form : ts.curves[i]->form;
            const auto near = [](double a, double b) {
                return std::abs(a - b) <= 1e-12 * std::abs(b);
            };
            if (have.alpha != want.alpha || have.end != want.end ||
                (family ? !near(family->lambda_unit, want.lambda) ||
                              !near(family->exponent, norm.exponent)
                        : have.lambda != want.lambda) ||
                (want.lambda != 0 && (have.beta != want.beta || have.gamma != want.gamma)))
                throw InputError(
                    fmt::format("the curve for {} does not match its normal form", g.rules));
            continue;
        }
        if (!ts.motion[i]) throw InputError("--method table: no table for " + g.rules);
        const table::MotionTable& t = *ts.motion[i];
        std::string m = table::mismatch(t.id, table::identify(g.law, g.m_ref));
        if (m.empty() && norm.speed_free() != t.family.empty())
            m = norm.speed_free() ? "the table holds a curve family, the law is speed-free"
                                  : "the table has no curve family, which the law's "
                                    "speed-dependent damping needs";
        if (!(std::abs(t.dt - ts.table_dt) <= 1e-12 * ts.table_dt))
            m += fmt::format("{}step: table {} s, the run asked for {} s", m.empty() ? "" : "; ",
                             t.dt, ts.table_dt);
        if (!m.empty())
            throw InputError(fmt::format("the table for {} does not match: {}", g.rules, m));
        const double q = dt / t.dt;
        if (q < 1 - 1e-9)
            warnings.push_back(fmt::format(
                "{}: the step {} s is smaller than the table step {} s (Zhang & Whiten 1998, "
                "Fig. 9: accuracy is lost)",
                g.rules, dt, t.dt));
        else if (std::abs(q - std::round(q)) > 1e-9)
            warnings.push_back(fmt::format("{}: the step {} s is not a whole multiple of the "
                                           "table step {} s; the remainder is interpolated",
                                           g.rules, dt, t.dt));
    }
    return warnings;
}

} // namespace demlab::dem
