// The population of a scene's contacts (studies/advise.hpp): one contact
// type per kind of declared pair or per detected rule, the extremes of the
// masses and radii each covers, the impact speeds of the pilot run
// (advise_pilot.cpp) and the scene's own free-flight estimate, and from
// those the quantiles the single contacts are run at.
#include "common/closed_forms.hpp"
#include "common/errors.hpp"
#include "common/geometry.hpp"
#include "common/impact_estimate.hpp"
#include "common/law_registry.hpp"
#include "reference/many.hpp"
#include "studies/advise_detail.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace demlab::studies::advise {
namespace {

using detail::no_type;

// A movable body's mass and radius extremes over the bodies a side covers.
struct Side {
    double m_min = infinite_mass, r_at_m_min = 0, m_max = 0, r_at_m_max = 0;
    double r_min = infinite_mass, r_max = 0;
    double speed_max = 0;
    double high = -infinite_mass, low = infinite_mass; // extent against gravity
    int count = 0;
    void add(const Body& b, const Vec3& up) {
        if (b.fixed()) return;
        ++count;
        if (b.mass < m_min) m_min = b.mass, r_at_m_min = b.radius;
        if (b.mass > m_max) m_max = b.mass, r_at_m_max = b.radius;
        r_min = std::min(r_min, b.radius);
        r_max = std::max(r_max, b.radius);
        speed_max = std::max(speed_max, b.v.norm());
        high = std::max(high, b.x.dot(up));
        low = std::min(low, b.x.dot(up));
    }
};

MassPair make_pair(std::string label, double ma, double ra, double mb, double rb, bool wall) {
    MassPair p{std::move(label), ma, ra, mb, rb, 0, 0};
    p.m_eff = wall ? ma : effective_mass(ma, mb);
    p.r_eff = wall ? ra : effective_radius(ra, rb);
    return p;
}

void set_material(ContactType& t, const Scene& s, int material) {
    if (material < 0) return;
    const Material& m = s.materials[static_cast<std::size_t>(material)];
    t.youngs_modulus = m.youngs_modulus;
    t.poisson_ratio = m.poisson_ratio;
    t.density = m.density;
}

// Two contacts of one kind: the same law, bodies and gravity along the normal
// (their single contacts would be the same).
bool same_law(const Law& a, const Law& b) {
    const auto end = [](const Law& l) {
        return std::visit([](const auto& x) { return x.end; }, l);
    };
    return law_name(a) == law_name(b) && law_params(a) == law_params(b) && end(a) == end(b);
}

bool same_kind(const ContactType& a, const ContactType& b) {
    const MassPair &p = a.pairs.front(), &q = b.pairs.front();
    return a.wall == b.wall && same_law(a.law, b.law) && a.gravity_normal == b.gravity_normal &&
           p.m_a == q.m_a && p.r_a == q.r_a && p.m_b == q.m_b && p.r_b == q.r_b && a.note == b.note;
}

// Declared pairs: one type per kind of pair (named after its first pairs),
// the pair's own bodies; `index` gets each contact's type.
std::vector<ContactType> declared_types(const Scene& s, std::vector<std::size_t>& index) {
    std::vector<ContactType> out;
    std::vector<int> named; // pairs named in each type's name so far
    for (const Contact& c : s.contacts) {
        ContactType t;
        t.name = s.pair_name(c.key());
        t.law = c.law;
        t.wall = c.b_is_wall;
        const Body* A = &s.bodies[static_cast<std::size_t>(c.a)];
        const Body* B = c.b_is_wall ? nullptr : &s.bodies[static_cast<std::size_t>(c.b)];
        if (B && A->fixed()) std::swap(A, B); // A moves
        if (c.b_is_wall) {
            t.gravity_normal = -s.gravity.dot(s.walls[static_cast<std::size_t>(c.b)].normal);
            t.pairs.push_back(make_pair(t.name, A->mass, A->radius, 0, 0, true));
        } else {
            if (B->fixed()) {
                const Vec3 d = A->x - B->x;
                t.gravity_normal = d.norm() > 0 ? -s.gravity.dot(d.normalized()) : 0;
            }
            t.pairs.push_back(make_pair(t.name, A->mass, A->radius, B->mass, B->radius, false));
        }
        set_material(t, s, A->material);
        if (c.friction.active()) t.note = "friction left out: the single contact is head-on";
        const ImpactEstimate e = estimate_impact(s, c);
        t.speed_estimate = e.speed;
        t.estimate_how = e.how;
        const auto same = std::find_if(out.begin(), out.end(),
                                       [&](const ContactType& o) { return same_kind(o, t); });
        if (same == out.end()) {
            index.push_back(out.size());
            named.push_back(1);
            out.push_back(std::move(t));
            continue;
        }
        const auto i = static_cast<std::size_t>(same - out.begin());
        index.push_back(i);
        if (++named[i] <= 3) same->name += ", " + t.name;
        if (named[i] == 4) same->name += ", ...";
        if (t.speed_estimate > same->speed_estimate) {
            same->speed_estimate = t.speed_estimate;
            same->estimate_how = t.estimate_how;
        }
    }
    return out;
}

// Detected rules: the lightest and the heaviest pair each covers, the speed
// bound of free flight (initial speeds plus the fall over the bodies' extent).
std::vector<ContactType> rule_types(const Scene& s, std::vector<std::size_t>& index) {
    const double g = s.gravity.norm();
    const Vec3 up = g > 0 ? Vec3(-s.gravity / g) : Vec3::UnitZ();
    std::vector<ContactType> out;
    for (const ContactRule& r : s.rules) {
        const bool wall = r.kind == ContactRule::Kind::bodies_with_wall;
        Side a, b;
        int material = -1;
        for (const Body& body : s.bodies) {
            const auto in = [&](int want) { return want < 0 || want == body.group; };
            if (in(r.group_a)) a.add(body, up), material = material < 0 ? body.material : material;
            if (!wall && in(r.group_b)) b.add(body, up);
        }
        index.push_back(a.count == 0 || (!wall && b.count == 0) ? no_type : out.size());
        if (index.back() == no_type) continue;
        ContactType t;
        t.law = r.law;
        t.wall = wall;
        set_material(t, s, material);
        if (r.friction.active()) t.note = "friction left out: the single contact is head-on";
        double fall = 0;
        if (wall) {
            const Wall& w = s.walls[static_cast<std::size_t>(r.wall)];
            t.name = "bodies-wall " + w.id;
            t.gravity_normal = -s.gravity.dot(w.normal);
            double h = 0;
            for (const Body& body : s.bodies)
                if (r.group_a < 0 || r.group_a == body.group)
                    h = std::max(h, (body.x - w.point).dot(w.normal) - body.radius);
            if (t.gravity_normal > 0) fall = std::sqrt(2 * t.gravity_normal * h);
            t.speed_estimate = a.speed_max + fall;
            t.pairs.push_back(make_pair("lightest", a.m_min, a.r_at_m_min, 0, 0, true));
            if (a.m_max != a.m_min)
                t.pairs.push_back(make_pair("heaviest", a.m_max, a.r_at_m_max, 0, 0, true));
        } else {
            t.name = "body pairs";
            const double h = std::max(a.high, b.high) - std::min(a.low, b.low);
            if (g > 0) fall = std::sqrt(2 * g * std::max(h, 0.0));
            t.speed_estimate = a.speed_max + b.speed_max + fall;
            t.pairs.push_back(
                make_pair("lightest", a.m_min, a.r_at_m_min, b.m_min, b.r_at_m_min, false));
            if (a.m_max != a.m_min || b.m_max != b.m_min)
                t.pairs.push_back(
                    make_pair("heaviest", a.m_max, a.r_at_m_max, b.m_max, b.r_at_m_max, false));
        }
        t.rule = r.where;
        t.estimate_how =
            fmt::format("free flight: the largest initial speeds plus a fall of {:.3g} "
                        "m/s over the bodies' extent, other contacts ignored",
                        fall);
        out.push_back(std::move(t));
    }
    return out;
}

// Below this many pilot impacts of a type, its extremes join the quantiles.
constexpr std::size_t few_impacts = 20;

double quantile_of(const std::vector<double>& sorted, double q) {
    const double at = q * static_cast<double>(sorted.size() - 1);
    const auto lo = static_cast<std::size_t>(std::floor(at));
    const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
    return sorted[lo] + (at - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

} // namespace

Population collect_population(const Scene& input, const AdviseOptions& opt) {
    if (input.contacts.empty() && input.rules.empty())
        throw InputError(fmt::format("{}: no [[contact]] (pairs or rules): the scene has no "
                                     "contacts to advise a step for",
                                     input.source));
    Population pop;
    pop.scene = input.detected ? reference::calibrate_rules(input, opt.reference)
                               : reference::calibrate(input, opt.reference);
    for (Contact& c : pop.scene.contacts)
        c.target_restitution.reset(); // calibrated: later solves need not calibrate again
    const Scene& scene = pop.scene;
    std::vector<std::size_t> index; // per contact or rule, its type
    pop.types = scene.detected ? rule_types(scene, index) : declared_types(scene, index);
    if (pop.types.empty())
        throw InputError(fmt::format("{}: [[contact]]: no rule covers any movable body: the "
                                     "scene has no contacts to advise a step for",
                                     input.source));
    pop.pilot = detail::pilot_run(scene, pop.types, index, opt);
    for (std::size_t ti = 0; ti < pop.types.size(); ++ti) {
        const ContactType& t = pop.types[ti];
        std::vector<std::pair<std::string, double>> speeds;
        if (!t.speeds.empty()) {
            // With few impacts the 5 and 95 % quantiles interpolate between a
            // handful of values: the extremes serve as well.
            const bool few = t.speeds.size() < few_impacts;
            std::vector<std::pair<const char*, double>> qs = {
                {"p5", 0.05}, {"p50", 0.5}, {"p95", 0.95}};
            if (few) qs = {{"min", 0.0}, {"p5", 0.05}, {"p50", 0.5}, {"p95", 0.95}, {"max", 1.0}};
            for (auto [label, q] : qs) {
                const double v = quantile_of(t.speeds, q);
                if (!speeds.empty() && std::abs(v - speeds.back().second) <= 1e-12 * v)
                    speeds.back().first += std::string("/") + label;
                else
                    speeds.emplace_back(label, v);
            }
        } else if (t.speed_estimate > 0) {
            speeds.emplace_back("estimate", t.speed_estimate);
        }
        for (std::size_t pi = 0; pi < t.pairs.size(); ++pi)
            for (const auto& [label, v] : speeds)
                pop.quantiles.push_back(
                    {ti, pi, label, v,
                     closed_form::estimated_collision_time(t.law, t.pairs[pi].m_eff, v)});
    }
    if (pop.quantiles.empty())
        throw InputError(fmt::format("{}: no contact of the scene has an impact speed: neither "
                                     "the pilot run ({}) nor free flight from t = 0 brings a "
                                     "pair together (raise --pilot-budget)",
                                     input.source, pop.pilot.budget));
    return pop;
}

} // namespace demlab::studies::advise
