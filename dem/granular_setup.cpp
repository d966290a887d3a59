// Setting up a many-body run (granular_setup.hpp).
#include "dem/granular_setup.hpp"

#include "common/errors.hpp"
#include "common/geometry.hpp"
#include "common/law_registry.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <variant>

namespace demlab::dem {

RuleTables rule_tables(const Scene& scene) {
    RuleTables t;
    t.group_count = static_cast<int>(scene.groups.size()) + 1;
    for (const ContactRule& rule : scene.rules)
        if (!rule.pairings.empty()) t.slots = static_cast<int>(scene.materials.size()) + 1;
    t.groups = t.group_count * t.slots;
    const auto G = static_cast<std::size_t>(t.groups);
    t.pair.assign(G * G, no_rule);
    t.wall.assign(scene.walls.size() * G, no_rule);
    // class c (shifted by one) -> its group and material
    const auto group_of = [&](int c1) { return c1 % t.group_count - 1; };
    const auto material_of = [&](int c1) { return c1 / t.group_count - 1; };
    const ContactRule* first = nullptr;
    for (std::size_t r = 0; r < scene.rules.size(); ++r) {
        const ContactRule& rule = scene.rules[r];
        if (!first) first = &rule;
        if (rule.law.index() != first->law.index())
            throw InputError(fmt::format(
                "{}: law \"{}\": a many-body scene takes one law type over all its rules "
                "(the first, {}, is \"{}\")",
                rule.where, law_name(rule.law), first->where, law_name(first->law)));
        const auto end = [](const Law& l) {
            return std::visit([](const auto& x) { return x.end; }, l);
        };
        if (end(rule.law) != end(first->law))
            throw InputError(fmt::format("{}: key 'end': a many-body scene takes one end rule over "
                                         "all its rules (the first, {}, differs)",
                                         rule.where, first->where));
        if (rule.target_restitution)
            throw InputError(fmt::format("{}: key 'restitution': the damping must be calibrated "
                                         "before the run (the command line does it)",
                                         rule.where));
        const bool body = rule.kind == ContactRule::Kind::body_pairs;
        std::vector<int>& rules = body ? t.body_rules : t.wall_rules;
        std::vector<int>& pairings = body ? t.body_pairing : t.wall_pairing;
        // the table value of the rule's pairing p (-1: its own law), made
        // at its first use
        std::vector<int> value(rule.pairings.size() + 1, -1);
        const auto value_of = [&](int p) {
            int& v = value[static_cast<std::size_t>(p + 1)];
            if (v >= 0) return static_cast<std::uint8_t>(v);
            if (rules.size() >= no_rule)
                throw InputError(fmt::format("{}: more than {} {} rules and material pairings",
                                             rule.where, static_cast<int>(no_rule),
                                             body ? "body-pair" : "wall"));
            v = static_cast<int>(rules.size());
            rules.push_back(static_cast<int>(r));
            pairings.push_back(p);
            (body ? t.body_model : t.wall_model).push_back(rule.model.has_value());
            return static_cast<std::uint8_t>(v);
        };
        // the pairing of materials ma, mb (-1: none; -2: not this rule's)
        const auto pairing = [&](int ma, int mb) {
            if (rule.pairings.empty()) return -1;
            for (std::size_t p = 0; p < rule.pairings.size(); ++p) {
                const MaterialPairing& q = rule.pairings[p].pairing;
                if (std::minmax(q.material_a, q.material_b) == std::minmax(ma, mb))
                    return static_cast<int>(p);
            }
            return -2; // not a pair of this rule's materials: the class pair has no body
        };
        if (body) {
            for (int a = 0; a < t.groups; ++a)
                for (int b = 0; b < t.groups; ++b) {
                    if (!rule.covers(group_of(a), group_of(b))) continue;
                    const int p = pairing(material_of(a), material_of(b));
                    if (p == -2) continue;
                    t.pair[static_cast<std::size_t>(a * t.groups + b)] = value_of(p);
                }
        } else {
            const int mw = scene.walls[static_cast<std::size_t>(rule.wall)].material;
            for (int a = 0; a < t.groups; ++a) {
                if (!(rule.group_a < 0 || rule.group_a == group_of(a))) continue;
                const int p = pairing(material_of(a), mw);
                if (p == -2) continue;
                t.wall[static_cast<std::size_t>(rule.wall * t.groups + a)] = value_of(p);
            }
        }
    }
    t.per_pair = scene.per_pair_rule() != nullptr;
    return t;
}

void pair_scales(const RuleTables& rules, const Bodies& B, ContactLayer& C) {
    if (!rules.per_pair) return;
    const auto of = [](const std::vector<std::uint8_t>& rule, std::size_t k) {
        return rule.empty() ? std::size_t{0} : static_cast<std::size_t>(rule[k]);
    };
    PairSet<Candidate>& P = C.pairs;
    P.scale.resize(P.size());
    for (std::size_t k = 0; k < P.size(); ++k) {
        const auto i = static_cast<std::size_t>(P.keys[k].i);
        const auto j = static_cast<std::size_t>(P.keys[k].j);
        // R* as common/pair_values derives it for a listed pair, so that
        // k = 4/3 E* sqrt(R*) has the bits of HertzMindlin::k()
        P.scale[k] =
            rules.body_model[of(P.rule, k)] ? std::sqrt(effective_radius(B.r[i], B.r[j])) : 1.0;
    }
    PairSet<WallCandidate>& W = C.walls;
    W.scale.resize(W.size());
    for (std::size_t k = 0; k < W.size(); ++k)
        W.scale[k] = rules.wall_model[of(W.rule, k)]
                         ? std::sqrt(B.r[static_cast<std::size_t>(W.keys[k].body)])
                         : 1.0;
}

Bodies arrange_bodies(const Scene& scene) {
    const int n = static_cast<int>(scene.bodies.size());
    double rmax = 0;
    for (const Body& b : scene.bodies)
        rmax = std::max(rmax, b.radius);
    // free bodies first, each part in Morton order of cells of one diameter
    std::vector<std::int32_t> order;
    order.reserve(static_cast<std::size_t>(n));
    for (int pass = 0; pass < 2; ++pass) {
        std::vector<std::int32_t> part;
        std::vector<double> x, y, z, r;
        for (int i = 0; i < n; ++i) {
            const Body& b = scene.bodies[static_cast<std::size_t>(i)];
            if (b.fixed() != (pass == 1)) continue;
            part.push_back(i);
            x.push_back(b.x.x());
            y.push_back(b.x.y());
            z.push_back(b.x.z());
            r.push_back(b.radius);
        }
        if (part.empty()) continue;
        const SpheresView view{x, y, z, r};
        for (std::int32_t k : locality_order(view, scene.dimension, 2 * rmax))
            order.push_back(part[static_cast<std::size_t>(k)]);
    }
    Bodies B;
    B.resize(n);
    for (int k = 0; k < n; ++k) {
        const auto u = static_cast<std::size_t>(k);
        const Body& b = scene.bodies[static_cast<std::size_t>(order[u])];
        if (!b.fixed()) ++B.nfree;
        B.id[u] = order[u];
        B.group[u] = b.group;
        B.x[u] = b.x.x(), B.y[u] = b.x.y(), B.z[u] = b.x.z();
        if (!b.fixed()) B.vx[u] = b.v.x(), B.vy[u] = b.v.y(), B.vz[u] = b.v.z();
        B.r[u] = b.radius;
        B.m[u] = b.mass;
        B.inv_m[u] = b.fixed() ? 0.0 : 1.0 / b.mass;
    }
    return B;
}

Walls wall_arrays(const Scene& scene) {
    Walls W;
    for (const Wall& w : scene.walls) {
        W.px.push_back(w.point.x()), W.py.push_back(w.point.y()), W.pz.push_back(w.point.z());
        W.nx.push_back(w.normal.x()), W.ny.push_back(w.normal.y()), W.nz.push_back(w.normal.z());
        W.hw2.push_back(std::isinf(w.half_width) ? std::numeric_limits<double>::infinity()
                                                 : w.half_width * w.half_width);
    }
    return W;
}

double skin_of(const Scene& scene, const ManyOptions& opt) {
    if (opt.skin > 0) return opt.skin;
    double rmin = std::numeric_limits<double>::infinity();
    for (const Body& b : scene.bodies)
        rmin = std::min(rmin, b.radius);
    return 0.2 * rmin;
}

void rebuild_contacts(const Scene& scene, const RuleTables& rules, NeighbourSearch& search,
                      const Bodies& B, double skin, ContactLayer& C, int threads) {
    const SpheresView view{B.x, B.y, B.z, B.r};
    search.build(view);
    // the search's list itself, filtered in place (no copy)
    std::vector<Candidate> keep;
    search.take_pairs(keep);
    std::vector<std::uint8_t> rule;
    const bool many_rules = rules.body_rules.size() > 1;
    if (many_rules) rule.reserve(keep.size());
    std::size_t kept = 0;
    for (std::size_t k = 0; k < keep.size(); ++k) {
        const Candidate c = keep[k];
        const auto i = static_cast<std::size_t>(c.i), j = static_cast<std::size_t>(c.j);
        if (B.inv_m[i] == 0 && B.inv_m[j] == 0) continue; // two fixed bodies
        const std::uint8_t r = rules.of_pair(B.group[i], B.group[j]);
        if (r == no_rule) continue;
        keep[kept++] = c;
        if (many_rules) rule.push_back(r);
    }
    keep.resize(kept);
    C.pairs.carry(keep, rule);
    std::vector<Candidate>().swap(keep); // the old keys, freed now

    std::vector<WallCandidate> wk;
    std::vector<std::uint8_t> wr;
    if (!rules.wall_rules.empty()) {
        const bool many_wall_rules = rules.wall_rules.size() > 1;
        for (const WallCandidate& c : wall_candidates(view, scene.walls, skin)) {
            const auto i = static_cast<std::size_t>(c.body);
            if (B.inv_m[i] == 0) continue;
            const std::uint8_t r = rules.of_wall(c.wall, B.group[i]);
            if (r == no_rule) continue;
            wk.push_back(c);
            if (many_wall_rules) wr.push_back(r);
        }
    }
    C.walls.carry(wk, wr);
    pair_scales(rules, B, C);
    if (threads > 1) index_layer(C, B.n, threads);
}

double wrapped(double p, double lo, double hi) {
    if (p >= lo && p < hi) return p;
    p -= (hi - lo) * std::floor((p - lo) / (hi - lo));
    return p >= hi ? lo : p; // rounding of the line above
}

void wrap_and_check(const Scene& scene, const BodyNames& names, Bodies& B, double t, bool wrap) {
    const Box* box = scene.box ? &*scene.box : nullptr;
    std::vector<double>* pos[3] = {&B.x, &B.y, &B.z};
    const char* axis[3] = {"x", "y", "z"};
    for (int k = 0; k < B.nfree; ++k) {
        const auto u = static_cast<std::size_t>(k);
        if (!(std::isfinite(B.x[u]) && std::isfinite(B.y[u]) && std::isfinite(B.z[u]) &&
              std::isfinite(B.vx[u]) && std::isfinite(B.vy[u]) && std::isfinite(B.vz[u])))
            throw NumericalError(
                NumericalKind::blow_up,
                fmt::format("at t = {:.9g} s the state of body {} is not finite (the step is too "
                            "large for its contacts)",
                            t, names[static_cast<std::size_t>(B.id[u])]));
        if (!box) continue;
        for (int a = 0; a < scene.dimension; ++a) {
            double& p = (*pos[a])[u];
            const double lo = box->min[a], hi = box->max[a];
            if (box->periodic[static_cast<std::size_t>(a)]) {
                if (wrap) p = wrapped(p, lo, hi);
            } else if (p < lo || p > hi) {
                throw NumericalError(
                    NumericalKind::left_domain,
                    fmt::format("at t = {:.9g} s body {} left the box through its {} {} face "
                                "({} = {:.6g} m, the box spans [{:.6g}, {:.6g}] m; no wall holds "
                                "it in)",
                                t, names[static_cast<std::size_t>(B.id[u])], axis[a],
                                p < lo ? "min" : "max", axis[a], p, lo, hi));
            }
        }
    }
}

void index_layer(ContactLayer& C, int n, int threads) {
    const auto T = static_cast<std::size_t>(std::max(threads, 1));
    C.part.resize(T + 1);
    for (std::size_t t = 0; t <= T; ++t)
        C.part[t] =
            static_cast<std::int32_t>(static_cast<std::int64_t>(n) * static_cast<std::int64_t>(t) /
                                      static_cast<std::int64_t>(T));
    const auto& keys = C.pairs.keys;
    const auto& wkeys = C.walls.keys;
    C.pair_start.resize(T + 1), C.wall_start.resize(T + 1), C.cross_start.resize(T + 1);
    C.cross.clear();
    for (std::size_t t = 0; t <= T; ++t) {
        const std::int32_t b = C.part[t];
        C.pair_start[t] =
            std::lower_bound(keys.begin(), keys.end(), b,
                             [](const Candidate& c, std::int32_t v) { return c.i < v; }) -
            keys.begin();
        C.wall_start[t] =
            std::lower_bound(wkeys.begin(), wkeys.end(), b,
                             [](const WallCandidate& c, std::int32_t v) { return c.body < v; }) -
            wkeys.begin();
    }
    for (std::size_t t = 0; t < T; ++t) {
        C.cross_start[t] = static_cast<std::int64_t>(C.cross.size());
        for (auto k = static_cast<std::size_t>(C.pair_start[t]);
             k < static_cast<std::size_t>(C.pair_start[t + 1]); ++k)
            if (keys[k].j >= C.part[t + 1]) C.cross.push_back(static_cast<std::int32_t>(k));
    }
    C.cross_start[T] = static_cast<std::int64_t>(C.cross.size());
    // incoming: cross pairs by second body, then list order (a stable sort
    // of the cross pairs, which are in list order, by second body)
    const std::size_t nc = C.cross.size();
    C.incoming.resize(nc);
    for (std::size_t q = 0; q < nc; ++q)
        C.incoming[q] = static_cast<std::int32_t>(q);
    std::stable_sort(C.incoming.begin(), C.incoming.end(), [&](std::int32_t a, std::int32_t b) {
        return keys[static_cast<std::size_t>(C.cross[static_cast<std::size_t>(a)])].j <
               keys[static_cast<std::size_t>(C.cross[static_cast<std::size_t>(b)])].j;
    });
    C.in_start.resize(T + 1);
    for (std::size_t t = 0; t <= T; ++t)
        C.in_start[t] =
            std::lower_bound(
                C.incoming.begin(), C.incoming.end(), C.part[t],
                [&](std::int32_t q, std::int32_t v) {
                    return keys[static_cast<std::size_t>(C.cross[static_cast<std::size_t>(q)])].j <
                           v;
                }) -
            C.incoming.begin();
    for (auto* v : {&C.fx, &C.fy, &C.fz})
        v->resize(nc);
    if (C.torques)
        for (auto* v : {&C.cx, &C.cy, &C.cz, &C.mx, &C.my, &C.mz})
            v->resize(nc);
    C.touch.resize(nc);
}

} // namespace demlab::dem
