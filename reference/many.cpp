// reference::solve_many (many.hpp): the window loop of the many-body
// reference. Each window: positions from the anchors (closed-form flight),
// candidate pairs, components, the window length from the components'
// energies, then one Cluster (many_cluster.hpp) per component that has or
// may get a contact; everything else flies on. docs/many-reference.md.
#include "reference/many.hpp"

#include "common/errors.hpp"
#include "common/sample_budget.hpp"
#include "common/scene_builder.hpp"
#include "reference/many_budget.hpp"
#include "reference/many_cluster.hpp"
#include "reference/many_flight.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <numeric>

namespace demlab::reference {

Law calibrate_unit_pair(const Law& law, double e, double speed, const Options& opt,
                        Calibration* out) {
    const Scene pair = SceneBuilder("unit-pair-calibration")
                           .end_time(1.0)
                           .sample_dt(1.0)
                           .body("a", 1.0, 1.0, Vec3(0, 2.5, 0), Vec3(0, -speed / 2, 0))
                           .body("b", 1.0, 1.0, Vec3(0, 0, 0), Vec3(0, speed / 2, 0))
                           .contact("a", "b", law)
                           .target(e, speed)
                           .build();
    std::vector<Calibration> cals;
    const Scene done = calibrate(pair, opt, &cals);
    if (out && !cals.empty()) *out = cals.front();
    return done.contacts.front().law;
}

Scene calibrate_rules(Scene s, const Options& opt, std::vector<RuleCalibration>* record) {
    for (ContactRule& rule : s.rules) {
        if (!rule.target_restitution) continue;
        Calibration c;
        rule.law = calibrate_unit_pair(rule.law, *rule.target_restitution,
                                       rule.calibration_speed.value_or(1.0), opt, &c);
        rule.target_restitution.reset();
        if (record) record->push_back({rule.where, c});
    }
    return s;
}

namespace {
using detail::Candidate;
using detail::Cluster;
using detail::ClusterPair;
using detail::OpenContact;

struct UnionFind {
    std::vector<int> up;
    explicit UnionFind(int n) : up(static_cast<std::size_t>(n)) {
        std::iota(up.begin(), up.end(), 0);
    }
    int find(int i) {
        while (up[i] != i)
            i = up[i] = up[up[i]];
        return i;
    }
    void join(int a, int b) { up[find(a)] = find(b); }
};

struct WallCandidate {
    int body, wall, rule;
};

class ManyRun {
public:
    ManyRun(const Scene& scene, const ManyOptions& opt)
        : scene_(scene), opt_(opt),
          n_(static_cast<int>(scene.bodies.size())), shared_{scene, opt_.base, res_, counts_, 1.0} {
        G_ = static_cast<int>(scene.groups.size()) + 1;
        pair_rule_.assign(static_cast<std::size_t>(G_ * G_), -1);
        wall_rule_.assign(scene.walls.size() * static_cast<std::size_t>(G_), -1);
        for (int r = 0; r < static_cast<int>(scene.rules.size()); ++r) {
            const ContactRule& rule = scene.rules[r];
            if (rule.kind == ContactRule::Kind::body_pairs) {
                for (int ga = -1; ga < G_ - 1; ++ga)
                    for (int gb = -1; gb < G_ - 1; ++gb)
                        if (rule.covers(ga, gb)) pair_rule_[(ga + 1) * G_ + gb + 1] = r;
            } else {
                for (int gr = -1; gr < G_ - 1; ++gr)
                    if (rule.group_a < 0 || rule.group_a == gr)
                        wall_rule_[rule.wall * G_ + gr + 1] = r;
            }
        }
        double rmin = std::numeric_limits<double>::infinity(), rmax = 0, vmax = 0;
        for (const Body& b : scene.bodies) {
            rmin = std::min(rmin, b.radius);
            rmax = std::max(rmax, b.radius);
            vmax = std::max(vmax, b.v.norm());
            xa_.push_back(b.x);
            va_.push_back(b.fixed() ? Vec3::Zero() : b.v);
            ga_.push_back(b.fixed() ? Vec3::Zero() : scene.gravity);
            wa_.push_back(b.fixed() ? Vec3::Zero() : b.w);
        }
        frictional_ = scene.frictional();
        counts_.frictional = frictional_;
        ta_.assign(static_cast<std::size_t>(n_), 0.0);
        // 0.05 r_min: the components of a bouncing bed are then the bodies
        // that collide, not the ~all of a bed within 0.2 R of each other
        // (5.6x on bed125; the gas costs the same: docs/many-reference.md).
        skin_ = opt.skin > 0 ? opt.skin : 0.05 * rmin;
        counts_.skin = skin_;
        // The velocity tolerance scale of the few-body reference (tolerance_scales).
        shared_.speed_scale = std::max(vmax, std::sqrt(scene.gravity.norm() * 2 * rmax));
        if (!(shared_.speed_scale > 0)) shared_.speed_scale = 1;
        shared_.stick_speed = opt.stick_speed * shared_.speed_scale;
    }

    Result go(ManyReport* report);

private:
    int pair_rule(int i, int j) const {
        return pair_rule_[(scene_.bodies[i].group + 1) * G_ + scene_.bodies[j].group + 1];
    }
    const ContactRule& rule_of(const PairKey& k) const {
        const int g = scene_.bodies[k.a].group + 1;
        const int r = k.wall ? wall_rule_[k.b * G_ + g] : pair_rule(k.a, k.b);
        return scene_.rules[static_cast<std::size_t>(r)];
    }
    const Law& law_of(const PairKey& k) const { return rule_of(k).law; }
    // The energy an open contact stores: its law's, and its spring's.
    double stored(const PairKey& key, const OpenContact& c) const {
        const double x0 = c.x0;
        double e = std::visit([x0](const auto& l) { return l.energy(x0); }, law_of(key));
        const Friction& fr = rule_of(key).friction;
        if (fr.active()) e += 0.5 * fr.stiffness(x0) * c.s.squaredNorm();
        return e;
    }
    // A body's kinetic energy, spin included.
    double kinetic(int i) const {
        const Body& b = scene_.bodies[i];
        if (b.fixed()) return 0;
        return 0.5 * b.mass * v_[i].squaredNorm() +
               (frictional_ ? 0.2 * b.mass * b.radius * b.radius * wa_[i].squaredNorm() : 0.0);
    }
    // Friction lets a Mindlin spring gain energy while the contact loads
    // (1/2 kt'(x) v |s|^2, at most about mu^2 of the normal elastic energy)
    // and spin turn into translation: the windows' energy bounds take
    // twice the energy (docs/many-reference.md, "Friction").
    double energy_factor() const { return frictional_ ? 2.0 : 1.0; }
    void positions(double T);
    double window(double T, double t_next);
    void sample(double t);
    void check_travel(int i, double T, double t1) const;
    void split(const std::vector<Candidate>& cands, double W, UnionFind& uf) const;

    const Scene& scene_;
    ManyOptions opt_;
    int n_;
    Result res_;
    ManyCounts counts_;
    detail::ManyShared shared_;
    int G_ = 1;
    std::vector<int> pair_rule_, wall_rule_;
    double skin_ = 0;
    // Anchors: body i flies in closed form from (ta, xa, va) under ga.
    std::vector<double> ta_;
    std::vector<Vec3> xa_, va_, ga_;
    std::vector<Vec3> wa_; // spins: constant in flight
    bool frictional_ = false;
    std::vector<Vec3> x_, v_; // the state at the current time
    std::map<PairKey, OpenContact> open_;
    // The clusters of the last window, by their first body.
    struct Live {
        std::vector<int> bodies;
        std::vector<ClusterPair> pairs;
        std::unique_ptr<Cluster> cluster;
    };
    std::map<int, std::unique_ptr<Live>> live_;
    static bool same_pairs(const std::vector<ClusterPair>& a, const std::vector<ClusterPair>& b) {
        if (a.size() != b.size()) return false;
        for (std::size_t k = 0; k < a.size(); ++k)
            if (!a[k].same(b[k])) return false;
        return true;
    }
    std::vector<ManyEnergy> energy_;
    double e0_ = std::numeric_limits<double>::quiet_NaN();
};

// The state of every body at T from its anchor; bodies outside a periodic
// axis are moved in by whole box lengths, anchor included.
void ManyRun::positions(double T) {
    x_.resize(static_cast<std::size_t>(n_));
    v_.resize(static_cast<std::size_t>(n_));
    for (int i = 0; i < n_; ++i) {
        const double dt = T - ta_[i];
        x_[i] = detail::flight_x(xa_[i], va_[i], ga_[i], dt);
        v_[i] = detail::flight_v(va_[i], ga_[i], dt);
        if (!scene_.box) continue;
        for (int k = 0; k < scene_.dimension; ++k) {
            if (!scene_.box->periodic[k]) {
                const double lo = scene_.box->min[k], hi = scene_.box->max[k];
                if (!(x_[i][k] >= lo && x_[i][k] <= hi))
                    throw NumericalError(
                        NumericalKind::left_domain,
                        fmt::format("at t = {:.9g} s body {} left the box through its {} {} face "
                                    "({} = {:.9g} m, the box spans [{:.9g}, {:.9g}] m; no wall "
                                    "holds it in)",
                                    T, scene_.bodies[i].id, "xyz"[k], x_[i][k] < lo ? "min" : "max",
                                    "xyz"[k], x_[i][k], lo, hi));
                continue;
            }
            const double lo = scene_.box->min[k], L = scene_.box->max[k] - lo;
            const double m = std::floor((x_[i][k] - lo) / L);
            if (m != 0) x_[i][k] -= m * L, xa_[i][k] -= m * L;
        }
    }
}

// A safety net under the window's energy bound: a body of a cluster that
// ended the window more than skin / 2 from where it started may have met a
// body the window did not watch.
void ManyRun::check_travel(int i, double T, double t1) const {
    Vec3 d = xa_[i] - x_[i];
    if (scene_.box)
        for (int k = 0; k < scene_.dimension; ++k)
            if (scene_.box->periodic[k]) {
                const double L = scene_.box->max[k] - scene_.box->min[k];
                d[k] -= L * std::round(d[k] / L);
            }
    if (!(d.norm() <= 0.5 * skin_))
        throw NumericalError(
            NumericalKind::energy_growth,
            fmt::format("at t = {:.9g} s body {} moved {:.6g} m in the window from t = {:.9g} s, "
                        "more than half the skin {:.6g} m: the window's energy bound did not "
                        "hold (energy gained in a contact?)",
                        t1, scene_.bodies[i].id, d.norm(), T, skin_));
}

void ManyRun::sample(double t) {
    ManyEnergy e;
    e.t = t;
    for (int i = 0; i < n_; ++i) {
        const Body& b = scene_.bodies[i];
        if (b.fixed()) continue;
        e.kinetic += 0.5 * b.mass * v_[i].squaredNorm();
        if (frictional_) e.rotational += 0.2 * b.mass * b.radius * b.radius * wa_[i].squaredNorm();
        e.gravity -= b.mass * scene_.gravity.dot(x_[i]);
    }
    for (const auto& [key, c] : open_) {
        e.elastic += stored(key, c);
        ++e.contacts;
    }
    const double total = e.kinetic + e.rotational + e.gravity + e.elastic;
    if (std::isnan(e0_)) e0_ = total;
    e.dissipated = e0_ - total;
    energy_.push_back(e);
    if (opt_.keep_trajectory) res_.trajectory.push(t, x_, v_);
}

// The components of the candidate graph split into parts that cannot touch
// each other within the window W: the bodies joined by open contacts, and
// two parts joined while a candidate pair between them has a gap that the
// parts' speed bounds could close in W. A part's mechanical energy does
// not grow while it touches no other part (walls are fixed, dampers only
// take energy), so a body of part p has at most its kinetic and elastic
// energy E plus gravity's work M g u W over a displacement u W: speed at
// most u = a + sqrt(a^2 + 2 E / m_min), a = M g W / m_min, the root of
// u^2 = 2 (E + M g u W) / m_min. If the first touch between two parts
// came at t* < T + W, each would have moved at most u W by then, less
// than the gap: so none comes. u <= skin / (2 W) (the window's bound
// for the whole component), so the window's own guarantee is kept.
// Joining only grows the bounds, so the loop ends; uf becomes the parts.
void ManyRun::split(const std::vector<Candidate>& cands, double W, UnionFind& uf) const {
    UnionFind parts(n_);
    for (const auto& [key, c] : open_)
        if (!key.wall) parts.join(key.a, key.b);
    const double g = scene_.gravity.norm();
    std::vector<double> gap(cands.size());
    for (std::size_t q = 0; q < cands.size(); ++q) {
        const Candidate& c = cands[q];
        const Vec3 d = x_[c.i] - (x_[c.j] + detail::image_offset(scene_, c));
        gap[q] = d.norm() - (scene_.bodies[c.i].radius + scene_.bodies[c.j].radius);
    }
    std::vector<double> E(static_cast<std::size_t>(n_)), M(E.size()), mmin(E.size()), u(E.size());
    for (bool joined = true; joined;) {
        std::fill(E.begin(), E.end(), 0.0);
        std::fill(M.begin(), M.end(), 0.0);
        std::fill(mmin.begin(), mmin.end(), std::numeric_limits<double>::infinity());
        for (int i = 0; i < n_; ++i) {
            const Body& b = scene_.bodies[i];
            if (b.fixed()) continue;
            const int r = parts.find(i);
            E[r] += energy_factor() * kinetic(i);
            M[r] += b.mass;
            mmin[r] = std::min(mmin[r], b.mass);
        }
        for (const auto& [key, c] : open_)
            E[parts.find(key.a)] += energy_factor() * stored(key, c);
        for (int r = 0; r < n_; ++r) {
            if (!(M[r] > 0)) {
                u[r] = 0;
                continue;
            }
            const double a = M[r] * g * W / mmin[r];
            u[r] = a + std::sqrt(a * a + 2 * E[r] / mmin[r]);
        }
        joined = false;
        for (std::size_t q = 0; q < cands.size(); ++q) {
            const int p = parts.find(cands[q].i), r = parts.find(cands[q].j);
            if (p == r) continue;
            // 1e-9 of the radii, as pair_may_touch: rounding of the gap.
            const double R = scene_.bodies[cands[q].i].radius + scene_.bodies[cands[q].j].radius;
            if (gap[q] <= (u[p] + u[r]) * W * (1 + 1e-9) + 1e-9 * R) {
                parts.join(p, r);
                joined = true;
            }
        }
    }
    uf = std::move(parts);
}

// One window from T (the state in x_, v_) to at most t_next; returns its end.
double ManyRun::window(double T, double t_next) {
    ++counts_.windows;
    counts_.body_windows += n_;
    std::vector<Candidate> cands;
    for (const Candidate& c : detail::candidate_pairs(scene_, x_, skin_))
        if (pair_rule(c.i, c.j) >= 0) cands.push_back(c);
    std::vector<WallCandidate> walls;
    for (int i = 0; i < n_; ++i) {
        const Body& b = scene_.bodies[i];
        if (b.fixed()) continue;
        for (int w = 0; w < static_cast<int>(scene_.walls.size()); ++w) {
            const int r = wall_rule_[w * G_ + b.group + 1];
            if (r < 0) continue;
            const Wall& wl = scene_.walls[w];
            if ((x_[i] - wl.point).dot(wl.normal) < b.radius + skin_) walls.push_back({i, w, r});
        }
    }
    UnionFind uf(n_);
    for (const Candidate& c : cands)
        uf.join(c.i, c.j);
    // The window: no body moves more than skin / 2. Within a component
    // the kinetic energy of a body is at most the component's kinetic
    // and elastic energy plus the work of gravity over skin / 2 per body
    // (walls do no work, damping only takes energy), which bounds its
    // speed; components do not touch while every body stays within
    // skin / 2 of where it started.
    const double g = scene_.gravity.norm();
    std::vector<double> E(static_cast<std::size_t>(n_), 0.0), M(E),
        mmin(E.size(), std::numeric_limits<double>::infinity());
    for (int i = 0; i < n_; ++i) {
        const Body& b = scene_.bodies[i];
        if (b.fixed()) continue;
        const int r = uf.find(i);
        E[r] += energy_factor() * kinetic(i);
        M[r] += b.mass;
        mmin[r] = std::min(mmin[r], b.mass);
    }
    for (const auto& [key, c] : open_)
        E[uf.find(key.a)] += energy_factor() * stored(key, c);
    double span = std::numeric_limits<double>::infinity();
    for (int r = 0; r < n_; ++r) {
        if (!(M[r] > 0)) continue;
        const double u = std::sqrt(2 * (E[r] + M[r] * g * skin_ / 2) / mmin[r]);
        if (u > 0) span = std::min(span, skin_ / (2 * u));
    }
    const double t1 = std::min(T + span, t_next);
    if (!(t1 > T))
        throw InputError(fmt::format("{}: the many-body reference cannot advance at t = {:.9g} "
                                     "s (window {:.3g} s); give a larger --skin",
                                     scene_.source, T, span));
    if (counts_.windows > 20 * opt_.base.max_events)
        throw InputError(fmt::format(
            "--max-events: the reference of {} needed more than {} windows by t = {:.9g} s "
            "(of end_time {} s; windows of {:.3g} s); give a larger --max-events or --skin, "
            "or a shorter end_time (docs/many-reference.md)",
            scene_.source, 20 * opt_.base.max_events, T, scene_.end_time, span));
    const double W = t1 - T;
    if (opt_.split) split(cands, W, uf);
    // Which components are integrated: an open contact, or a candidate pair
    // whose closed-form flight touches within the window.
    std::vector<char> active(static_cast<std::size_t>(n_), 0);
    for (const auto& [key, c] : open_)
        active[uf.find(key.a)] = 1;
    for (const Candidate& c : cands) {
        const int r = uf.find(c.i);
        if (active[r] || uf.find(c.j) != r) continue;
        const Vec3 d = x_[c.i] - (x_[c.j] + detail::image_offset(scene_, c));
        const double R = scene_.bodies[c.i].radius + scene_.bodies[c.j].radius;
        if (detail::pair_may_touch(d, v_[c.i] - v_[c.j], ga_[c.i] - ga_[c.j], R, W)) active[r] = 1;
    }
    for (const WallCandidate& w : walls) {
        const int r = uf.find(w.body);
        if (active[r]) continue;
        const Wall& wl = scene_.walls[w.wall];
        if (detail::wall_may_touch((x_[w.body] - wl.point).dot(wl.normal),
                                   v_[w.body].dot(wl.normal), ga_[w.body].dot(wl.normal),
                                   scene_.bodies[w.body].radius, W))
            active[r] = 1;
    }
    // The members and pairs of each active component, in index order.
    std::vector<int> comp(static_cast<std::size_t>(n_), -1), local(static_cast<std::size_t>(n_));
    std::vector<std::vector<int>> members;
    for (int i = 0; i < n_; ++i) {
        const int r = uf.find(i);
        if (!active[r]) continue;
        if (comp[r] < 0) comp[r] = static_cast<int>(members.size()), members.emplace_back();
        local[i] = static_cast<int>(members[comp[r]].size());
        members[comp[r]].push_back(i);
    }
    std::vector<std::vector<ClusterPair>> pairs(members.size());
    for (const Candidate& c : cands) {
        const int k = comp[uf.find(c.i)];
        if (k < 0 || uf.find(c.j) != uf.find(c.i)) continue; // across parts: cannot touch
        const auto it = open_.find(PairKey{c.i, c.j, false});
        pairs[k].push_back({local[c.i], local[c.j], false, pair_rule(c.i, c.j),
                            it == open_.end() ? nullptr : &it->second,
                            x_[c.i] - (x_[c.j] + detail::image_offset(scene_, c))});
    }
    for (const WallCandidate& w : walls) {
        const int k = comp[uf.find(w.body)];
        if (k < 0) continue;
        const auto it = open_.find(PairKey{w.body, w.wall, true});
        pairs[k].push_back(
            {local[w.body], w.wall, true, w.rule, it == open_.end() ? nullptr : &it->second});
    }
    std::vector<OpenContact> opened;
    std::map<int, std::unique_ptr<Live>> next;
    for (std::size_t k = 0; k < members.size(); ++k) {
        const std::vector<int>& m = members[k];
        std::vector<Vec3> xs, vs, ws;
        for (const int i : m) {
            xs.push_back(x_[i]), vs.push_back(v_[i]);
            if (frictional_) ws.push_back(wa_[i]);
        }
        // The cluster of the last window goes on when it has the same
        // bodies and pairs (its CVODE keeps its step size and order);
        // otherwise a new one starts from the state at T.
        std::unique_ptr<Live> keep;
        if (const auto it = live_.find(m[0]); it != live_.end() && it->second->bodies == m &&
                                              same_pairs(it->second->pairs, pairs[k])) {
            keep = std::move(it->second);
            ++counts_.continued;
        } else {
            keep = std::make_unique<Live>(
                Live{m, pairs[k], std::make_unique<Cluster>(shared_, m, xs, vs, ws, pairs[k])});
        }
        Cluster& cl = *keep->cluster;
        cl.run(T, t1);
        next[m[0]] = std::move(keep);
        ++counts_.clusters;
        counts_.cluster_bodies += static_cast<long>(m.size());
        counts_.largest_cluster = std::max(counts_.largest_cluster, static_cast<long>(m.size()));
        for (std::size_t q = 0; q < m.size(); ++q) {
            const int i = m[q];
            ta_[i] = t1;
            xa_[i] = cl.position(static_cast<int>(q));
            va_[i] = cl.velocity(static_cast<int>(q));
            if (frictional_) wa_[i] = cl.spin(static_cast<int>(q));
            check_travel(i, T, t1);
        }
        for (const ClusterPair& p : pairs[k])
            if (p.open) open_.erase(p.open->key);
        for (const OpenContact& c : cl.open_contacts())
            opened.push_back(c);
    }
    for (const OpenContact& c : opened)
        open_[c.key] = c;
    live_ = std::move(next);
    return t1;
}

Result ManyRun::go(ManyReport* report) {
    const auto wall0 = std::chrono::steady_clock::now();
    const double dt = opt_.base.sample_dt > 0 ? opt_.base.sample_dt : scene_.sample_dt;
    check_sample_memory(scene_.end_time, opt_.keep_trajectory ? dt : scene_.end_time,
                        opt_.keep_trajectory ? scene_.bodies.size() : 1, scene_.dimension,
                        opt_.base.max_memory, fmt::format("{}: sample_interval", scene_.source));
    const std::vector<double> samples = sample_times(scene_.end_time, dt);
    res_.trajectory.dimension = scene_.dimension;
    for (const Body& b : scene_.bodies)
        res_.trajectory.ids.push_back(b.id);
    double T = 0;
    positions(T);
    sample(T);
    detail::ManyBudget budget(opt_.max_minutes, scene_.end_time, scene_.source);
    for (std::size_t s = 1; s < samples.size();) {
        const double t1 = window(T, samples[s]);
        T = t1;
        budget.check(T, counts_);
        positions(T);
        if (T == samples[s]) sample(samples[s++]);
    }
    // Events in time order; episodes by onset (then by pair).
    std::stable_sort(res_.events.begin(), res_.events.end(),
                     [](const Event& a, const Event& b) { return a.t < b.t; });
    std::stable_sort(res_.episodes.begin(), res_.episodes.end(),
                     [](const Episode& a, const Episode& b) {
                         return a.onset != b.onset ? a.onset < b.onset : a.pair < b.pair;
                     });
    res_.cost.wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    if (report) {
        report->energy = energy_;
        report->counts = counts_;
        report->open = static_cast<long>(open_.size());
        report->episodes = static_cast<long>(res_.episodes.size()) - report->open;
        if (frictional_) report->spin = wa_;
        report->work_normal = shared_.work_normal;
        report->work_tangential = shared_.work_tangential;
    }
    if (!opt_.keep_episodes) res_.episodes.clear(), res_.events.clear();
    return std::move(res_);
}

// The parts of the model the many-body reference solves only through a
// stated smoothing whose accuracy is below its 1e-10 (run under
// --inaccuracy warn only): the tangential dashpot's slip -> stick, and the
// rolling torque's direction near w_t = 0. One sentence each, with the
// measured accuracy (docs/many-reference.md).
std::vector<std::string> smoothing_warnings(const Scene& scene, const ManyOptions& opt) {
    const ContactRule* dashpot = nullptr; // the first rule with a tangential dashpot
    const ContactRule* rolling = nullptr; // the first rule with rolling resistance
    int dashpots = 0, rollings = 0;
    for (const ContactRule& r : scene.rules) {
        if (!r.friction.active()) continue;
        if (r.friction.damping > 0 && dashpots++ == 0) dashpot = &r;
        if (r.friction.rolling_mu > 0 && rollings++ == 0) rolling = &r;
    }
    const auto more = [](int n) {
        return n > 1 ? fmt::format(" (and {} more rules)", n - 1) : std::string();
    };
    std::vector<std::string> why;
    if (dashpot != nullptr)
        why.push_back(fmt::format(
            "{}{}: key 'tangential_damping': the many-body reference ends a dashpot's slip with "
            "a stated smoothing (slip stops at |u| = {:g} of the speed scale, along the slip's "
            "own direction: docs/many-reference.md, \"The tangential dashpot\"), whose accuracy "
            "is established on single impacts and short runs only: on "
            "tests/data/many/small_gas_friction.toml it reproduces itself to about 2e-6 m in "
            "rtol, and fixed steps do not converge to it (verlet 4e-5 m at every dt from 2e-7 "
            "to 2.5e-8 s: after a stop on an unloading contact the train of truncations has "
            "no dt -> 0 limit, a rebound moving by up to 1e-3 of the impact speed), on "
            "tests/data/many/box27f_dashpot.toml to about 3e-7 m; not the reference's 1e-10)",
            dashpot->where, more(dashpots), opt.stick_speed));
    if (rolling != nullptr)
        why.push_back(fmt::format(
            "{}{}: key 'rolling_mu': the many-body reference turns a rolling torque's direction "
            "with a stated smoothing (along w_t + roll_blend re, roll_blend from 1e-3 of the "
            "contact's half period: docs/many-reference.md, \"Rolling resistance\"), whose "
            "effect is first order in it: on tests/data/many/box27f_rolling.toml the end state "
            "moves by 5.1e-8 m when it is halved and by 1.0e-7 m when it is doubled, so the "
            "reference is accurate to about 1e-7 m there, not to its 1e-10",
            rolling->where, more(rollings)));
    return why;
}

} // namespace

Result solve_many(const Scene& scene, const ManyOptions& opt, ManyReport* report) {
    if (const std::string why = per_pair_refusal(scene, "the many-body reference (one law per "
                                                        "rule)");
        !why.empty())
        throw InputError(why);
    const std::vector<std::string> smoothed = smoothing_warnings(scene, opt);
    if (!smoothed.empty() && opt.base.inaccuracy == Inaccuracy::error)
        throw InputError(smoothed.front() +
                         (smoothed.size() > 1 ? "; and " + smoothed.back() : std::string()) +
                         "; `--inaccuracy warn` (demlab reference, tradeoff, advise) accepts "
                         "it with this as a warning");
    if (report != nullptr)
        report->warnings.insert(report->warnings.end(), smoothed.begin(), smoothed.end());
    const Scene s = calibrate_rules(scene, opt.base);
    ManyRun run(s, opt);
    return run.go(report);
}

} // namespace demlab::reference
