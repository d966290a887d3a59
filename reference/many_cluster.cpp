#include "reference/many_cluster.hpp"

#include "common/closed_forms.hpp"
#include "common/errors.hpp"
#include "common/pair_values.hpp"
#include "reference/integrator.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

namespace demlab::reference::detail {

namespace {

// The sub-scene of a cluster: its bodies (scene ids, state at t0), every
// wall of the scene (so that wall indices stay the scene's), one declared
// contact per candidate pair with its rule's law.
Scene sub_scene(const Scene& scene, const std::vector<int>& bodies, const std::vector<Vec3>& x,
                const std::vector<Vec3>& v, const std::vector<Vec3>& w,
                const std::vector<ClusterPair>& pairs) {
    Scene s;
    s.name = scene.name;
    s.source = scene.source;
    s.dimension = scene.dimension;
    s.end_time = scene.end_time;
    s.sample_dt = scene.sample_dt;
    s.gravity = scene.gravity;
    s.walls = scene.walls;
    for (std::size_t k = 0; k < bodies.size(); ++k) {
        Body b = scene.bodies[static_cast<std::size_t>(bodies[k])];
        b.x = x[k];
        b.v = v[k];
        if (!w.empty()) b.w = w[k];
        s.bodies.push_back(std::move(b));
    }
    for (const ClusterPair& p : pairs) {
        Contact c;
        c.a = p.a;
        c.b = p.b;
        c.b_is_wall = p.wall;
        c.law = scene.rules[static_cast<std::size_t>(p.rule)].law;
        c.friction = scene.rules[static_cast<std::size_t>(p.rule)].friction;
        const PairValues pv = pair_values(s, c.key());
        c.m_eff = pv.m_eff;
        c.r_eff = pv.r_eff;
        s.contacts.push_back(c);
    }
    return s;
}
} // namespace

struct Cluster::Impl {
    Impl(ManyShared& sh, std::vector<int> b, const std::vector<Vec3>& x, const std::vector<Vec3>& v,
         const std::vector<Vec3>& w, const std::vector<ClusterPair>& pairs)
        : shared(sh), bodies(std::move(b)), sub(sub_scene(sh.scene, bodies, x, v, w, pairs)),
          model(sub), where{[this] { return t_base + (integ ? integ->current_time() : 0.0); },
                            [this] { return model.in_contact(); }, nullptr,
                            [this] { return t_base; }},
          ctx(where), y(model.size(), ctx.get(), where), yd(model.size(), ctx.get(), where),
          atol(model.size(), ctx.get(), where), info(static_cast<std::size_t>(model.root_count())),
          dir(info.size()), g(info.size()), decided(model.pairs.size()) {
        y.get()->ops->nvwrmsnorm = sun::weighted_max_norm;
        model.speed_scale = sh.speed_scale;
        model.stick_speed = sh.stick_speed;
        for (std::size_t i = 0; i < pairs.size(); ++i) {
            Pair& p = model.pairs[i];
            p.arm = Arm::closest;
            if (!p.wall && !pairs[i].open) {
                p.D = pairs[i].D;
                p.Dn = p.D.norm();
                p.x0 = p.R - p.Dn;
            }
            if (const OpenContact* o = pairs[i].open) {
                p.mode = Mode::contact;
                p.x0 = o->x0;
                if (!p.wall) p.D = o->D, p.Dn = o->D.norm();
                p.arm = o->arm;
                p.episode = o->episode;
                p.overlap_scale = o->overlap_scale;
                p.s0 = o->s;
                p.slide = o->slide;
                p.e = o->e;
                p.guard_force = o->guard_force;
                p.guard_speed = o->guard_speed;
                p.slip_floor = o->slip_floor;
                p.stop_speed = o->stop_speed;
                p.roll = o->roll;
                p.re = o->re;
                p.roll_stop = o->roll_stop;
                p.guard_torque = o->guard_torque;
                p.roll_blend = o->roll_blend;
                p.roll_armed = o->roll_armed;
            }
        }
    }

    PairKey global(int i) const {
        const Pair& p = model.pairs[static_cast<std::size_t>(i)];
        return {bodies[static_cast<std::size_t>(p.a)],
                p.wall ? p.b : bodies[static_cast<std::size_t>(p.b)], p.wall};
    }
    std::string name(int i) const { return shared.scene.pair_name(global(i)); }

    void event(double t, EventKind kind, int i) {
        shared.result.events.push_back({t, kind, global(i)});
        if (++shared.counts.events > shared.opt.max_events)
            throw InputError(fmt::format(
                "--max-events: the reference of {} reached {} contact events at t = {:.9g} s "
                "(of end_time {} s); give a larger --max-events, or a shorter end_time (the cost "
                "grows with the collisions: docs/many-reference.md)",
                shared.scene.source, shared.opt.max_events, t, shared.scene.end_time));
    }

    void set_tolerances() {
        model.tolerance_scales(atol.data());
        // positions by the model's lengths, velocities by the scene's
        // speed scale, the friction block (spins, springs, works) by the
        // model's scales of it
        const long half = model.bodies() * model.dimension();
        for (long j = 0; j < model.size(); ++j)
            atol.data()[j] =
                shared.opt.atol * (j < half || j >= 2 * half ? atol.data()[j] : shared.speed_scale);
        if (integ) integ->set_tolerances(shared.opt.rtol, atol);
    }

    void begin(int i, double t) {
        Pair& p = model.pairs[static_cast<std::size_t>(i)];
        const Kin k = model.kinematics(i, y.data());
        Episode e;
        e.pair = global(i);
        e.onset = t;
        e.impact_speed = k.v;
        p.episode = static_cast<int>(shared.result.episodes.size());
        shared.result.episodes.push_back(e);
        p.mode = Mode::contact;
        p.overlap_scale = model.overlap_estimate(i, std::max(k.v, 0.0));
        p.arm = Arm::max;
        p.persistent = false;
        if (model.frictional())
            model.spring_onset(i, y.data(),
                               1e-9 * closed_form::estimated_collision_time(model.law(i), p.m,
                                                                            std::max(k.v, 1e-300)));
        if (model.rolling()) model.roll_onset(i, y.data());
        event(t, EventKind::onset, i);
    }

    void end(int i, double t) {
        Pair& p = model.pairs[static_cast<std::size_t>(i)];
        const Kin k = model.kinematics(i, y.data());
        Episode& e = shared.result.episodes.at(static_cast<std::size_t>(p.episode));
        e.separation = t;
        e.rebound_speed = -k.v;
        e.restitution = e.rebound_speed / e.impact_speed;
        p.mode = Mode::free;
        p.arm = Arm::closest;
        p.episode = -1;
        if (model.frictional()) model.spring_drop(i, y.data());
        if (model.rolling()) model.roll_drop(i);
        event(t, EventKind::separation, i);
    }

    void on_roots(double tau);
    void run(double t0, double t1);
    void advance_to(double t1);

    ManyShared& shared;
    std::vector<int> bodies;
    Scene sub;
    Model model;
    double t_base = 0;
    sun::Where where;
    sun::Context ctx;
    sun::Vector y, yd, atol;
    std::unique_ptr<Integrator> integ; // after the context and vectors: freed before them
    std::vector<int> info, dir;
    std::vector<double> g;
    std::vector<Mode> decided;
    long rhs_seen = 0, force_seen = 0;
    double work_seen[2] = {0, 0};
};

// Run::on_roots of the few-body reference (reference/run.cpp), with Adams
// throughout: every pair's mode from the state, one Newton step back to a
// single crossing, the maximum refined, a restart for mode changes and for
// root functions stuck at 0.
void Cluster::Impl::on_roots(double tau) {
    ManyCounts& c = shared.counts;
    ++c.root_returns;
    integ->roots_found(info.data());
    model.rhs(y.data(), yd.data());
    const int np = static_cast<int>(model.pairs.size());
    int changed = 0, last = -1;
    for (int i = 0; i < np; ++i) {
        bool boundary = false;
        decided[i] = model.decide(i, y.data(), yd.data(), &boundary);
        if (decided[i] != model.pairs[i].mode) ++changed, last = i;
    }
    if (changed == 1 && shared.opt.refine_roots) {
        const double dt = model.since_crossing(last, y.data(), yd.data());
        if (dt > 0 && dt <= 1e-6 * tau) {
            for (long j = 0; j < model.size(); ++j)
                y.data()[j] -= dt * yd.data()[j];
            tau -= dt;
            ++c.refined_roots;
        }
    }
    const double t = t_base + tau;
    bool restart = false;
    for (int i = 0; i < np; ++i) {
        Pair& p = model.pairs[i];
        if (decided[i] != p.mode) {
            restart = true;
            if (decided[i] == Mode::contact)
                begin(i, t);
            else
                end(i, t);
            continue;
        }
        if (info[2 * i + 1] == 0 || p.arm != Arm::max) continue;
        const Kin k = model.kinematics(i, y.data());
        Episode& e = shared.result.episodes.at(static_cast<std::size_t>(p.episode));
        e.max_overlap = k.x;
        e.t_max_overlap = t;
        const double a = model.overlap_accel(i, y.data(), yd.data());
        if (shared.opt.refine_roots && a < 0 && std::abs(k.v / a) <= 1e-6 * tau) {
            e.max_overlap = k.x - k.v * k.v / (2 * a);
            e.t_max_overlap = t - k.v / a;
            ++c.refined_roots;
        }
        if (!p.wall && e.max_overlap >= 0.99 * p.R)
            sun::fail(NumericalKind::overlap_limit,
                      fmt::format("contact {}: the overlap {:.6g} m reached the sum of the radii "
                                  "{:.6g} m (the centres pass each other)",
                                  name(i), e.max_overlap, p.R),
                      where);
        p.arm = Arm::none;
        event(t, EventKind::max_overlap, i);
    }
    // Friction: mode switches of contacts that stay in contact (the few
    // switches of reference/oblique; each restarts, as there).
    for (int i = 0; i < np && model.frictional(); ++i) {
        Pair& p = model.pairs[i];
        if (p.mode != Mode::contact || decided[i] != p.mode || !p.fr.active()) continue;
        if (info[2 * np + 2 * i + 1] != 0) {
            model.force_zero(i, y.data());
        } else if (info[2 * np + 2 * i] != 0) {
            if (p.slide == Slide::stick)
                model.stick_limit(i, y.data());
            else if (p.slide == Slide::slip)
                model.slip_end(i, y.data());
        } else {
            continue;
        }
        ++c.friction_switches;
        restart = true;
    }
    // Rolling resistance: rolling -> stuck, stuck -> rolling (hybrid_rolling.cpp).
    for (int i = 0; i < np && model.rolling(); ++i) {
        Pair& p = model.pairs[i];
        if (p.mode != Mode::contact || decided[i] != p.mode || p.roll == Roll::none ||
            info[4 * np + i] == 0)
            continue;
        model.roll_switch(i, y.data());
        ++c.friction_switches;
        restart = true;
    }
    if (!restart) {
        model.roots(y.data(), g.data());
        for (int i = 0; i < np && !restart; ++i) {
            const Pair& p = model.pairs[i];
            bool stuck = g[2 * i] == 0;
            if (g[2 * i + 1] == 0) {
                const double a = model.overlap_accel(i, y.data(), yd.data());
                const double speeds = model.velocity(y.data(), p.a).norm() +
                                      (p.wall ? 0.0 : model.velocity(y.data(), p.b).norm());
                stuck = stuck || 25 * tau * std::abs(a) <= speeds;
            }
            if (stuck) restart = true, ++c.zero_root_restarts;
        }
    }
    if (restart) {
        if (model.rolling()) c.friction_switches += model.roll_restart(y.data());
        model.rebase(y.data());
        t_base = t;
        c.guarded_boundaries += model.guard_boundaries(y.data());
        c.guarded_rates += model.guard_passed_approaches(y.data(), yd.data());
        integ->restart(y);
        set_tolerances();
        ++c.restarts;
    }
    model.directions(dir.data());
    integ->set_directions(dir.data());
}

void Cluster::Impl::run(double t0, double t1) {
    if (integ) { // a cluster continued from the last window: same CVODE
        advance_to(t1);
        return;
    }
    t_base = t0;
    model.initial_state(y.data());
    model.rhs(y.data(), yd.data());
    // Pairs not carried in contact: their mode from the state, as at the
    // start of a few-body solve (a pair that touches exactly at t0).
    for (int i = 0; i < static_cast<int>(model.pairs.size()); ++i) {
        if (model.pairs[i].mode == Mode::contact) continue;
        bool boundary = false;
        if (model.decide(i, y.data(), yd.data(), &boundary) == Mode::contact) begin(i, t0);
    }
    if (model.rolling()) shared.counts.friction_switches += model.roll_restart(y.data());
    shared.counts.guarded_boundaries += model.guard_boundaries(y.data());
    set_tolerances();
    integ = std::make_unique<Integrator>(false, model, y, atol, shared.opt.rtol,
                                         shared.opt.max_steps, ctx.get(), where);
    model.directions(dir.data());
    integ->set_directions(dir.data());
    advance_to(t1);
}

// To t1 (absolute), every root on the way; y then holds the state at t1.
void Cluster::Impl::advance_to(double t1) {
    for (;;) {
        const double tout = t1 - t_base;
        if (!(tout > 0)) break;
        double tau = 0;
        if (integ->advance(tout, y, &tau) != CV_ROOT_RETURN) break;
        on_roots(tau);
    }
    for (int i = 0; i < model.bodies(); ++i)
        if (!model.position(y.data(), i).allFinite() || !model.velocity(y.data(), i).allFinite())
            sun::fail(NumericalKind::non_finite_state,
                      fmt::format("non-finite state of body {}", sub.bodies[i].id), where);
    const long steps = integ->harvest().steps;
    shared.result.cost.steps += steps;
    shared.counts.steps += static_cast<double>(steps);
    shared.counts.body_steps += static_cast<double>(steps) * model.bodies();
    if (model.frictional()) {
        shared.work_normal += model.work_normal(y.data()) - work_seen[0];
        shared.work_tangential += model.work_tangential(y.data()) - work_seen[1];
        work_seen[0] = model.work_normal(y.data());
        work_seen[1] = model.work_tangential(y.data());
    }
    shared.result.cost.rhs_evals += model.rhs_evals - rhs_seen;
    shared.result.cost.force_evals += model.force_evals - force_seen;
    rhs_seen = model.rhs_evals;
    force_seen = model.force_evals;
}

Cluster::Cluster(ManyShared& shared, std::vector<int> bodies, const std::vector<Vec3>& x,
                 const std::vector<Vec3>& v, const std::vector<Vec3>& w,
                 const std::vector<ClusterPair>& pairs)
    : impl_(std::make_unique<Impl>(shared, std::move(bodies), x, v, w, pairs)) {}
Cluster::~Cluster() = default;

void Cluster::run(double t0, double t1) {
    impl_->run(t0, t1);
}
Vec3 Cluster::position(int k) const {
    return impl_->model.position(impl_->y.data(), k);
}
Vec3 Cluster::velocity(int k) const {
    return impl_->model.velocity(impl_->y.data(), k);
}
Vec3 Cluster::spin(int k) const {
    return impl_->model.spin(impl_->y.data(), k);
}

std::vector<OpenContact> Cluster::open_contacts() const {
    std::vector<OpenContact> out;
    const Model& m = impl_->model;
    const double* y = impl_->y.data();
    for (int i = 0; i < static_cast<int>(m.pairs.size()); ++i) {
        const Pair& p = m.pairs[i];
        if (p.mode != Mode::contact) continue;
        // The relative position and overlap now (the bases of the last
        // restart moved by the displacements since, without cancellation).
        const Kin k = m.kinematics(i, y);
        const int dim = m.dimension();
        Vec3 D = p.D;
        for (int q = 0; q < dim && !p.wall; ++q)
            D[q] += y[p.a * dim + q] - y[p.b * dim + q];
        OpenContact o{impl_->global(i), D, k.x, p.arm, p.episode, p.overlap_scale};
        if (m.frictional()) {
            o.s = m.spring_now(i, y);
            o.slide = p.slide;
            o.e = p.e;
            o.guard_force = p.guard_force;
            o.guard_speed = p.guard_speed;
            o.slip_floor = p.slip_floor;
            o.stop_speed = p.stop_speed;
            o.roll = p.roll;
            o.re = p.re;
            o.roll_stop = p.roll_stop;
            o.guard_torque = p.guard_torque;
            o.roll_blend = p.roll_blend;
            o.roll_armed = p.roll_armed;
        }
        out.push_back(o);
    }
    return out;
}

} // namespace demlab::reference::detail
