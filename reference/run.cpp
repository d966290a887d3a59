#include "reference/run.hpp"

#include "reference/integrator.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

namespace demlab::reference::detail {

namespace {

// Weighted max norm in place of CVODE's weighted RMS norm (see
// docs/reference-solver.md: every component meets its tolerance, however
// many components stay at rest).
sunrealtype max_norm(N_Vector x, N_Vector w) {
    const double* a = N_VGetArrayPointer(x);
    const double* b = N_VGetArrayPointer(w);
    double m = 0;
    for (sunindextype i = 0, n = N_VGetLength(x); i < n; ++i)
        m = std::max(m, std::abs(a[i] * b[i]));
    return m;
}

class Run {
public:
    Run(const Scene& scene, const Options& opt, const Hooks& hooks)
        : scene_(scene), opt_(opt), hooks_(hooks),
          model_(scene), where_{
                             [this] { return t_base_ + (active_ ? active_->current_time() : 0.0); },
                             [this] { return model_.in_contact(); }, nullptr},
          ctx_(where_), y_(model_.size(), ctx_.get(), where_),
          yd_(model_.size(), ctx_.get(), where_), atol_(model_.size(), ctx_.get(), where_),
          info_(2 * model_.pairs.size()), dir_(2 * model_.pairs.size()) {
        if (opt.max_norm) y_.get()->ops->nvwrmsnorm = max_norm; // CVODE clones y: all its vectors
        for (Pair& p : model_.pairs)
            p.arm = free_arm();
    }

    Result go(Diagnostics* diag);

private:
    bool want_bdf() const;
    Arm free_arm() const { return opt_.closest_approach_roots ? Arm::closest : Arm::none; }
    Integrator& integrator(bool bdf);
    void on_roots(double tau);
    void begin(int i, double t);
    void end(int i, double t);
    void record_sample(double t);
    void event(double t, EventKind kind, int pair);

    const Scene& scene_;
    Options opt_;
    const Hooks& hooks_;
    Model model_;
    Result res_;
    Diagnostics diag_;
    double t_base_ = 0;
    double bdf_since_ = 0;
    Integrator* active_ = nullptr;
    sun::Where where_;
    sun::Context ctx_;
    sun::Vector y_, yd_, atol_;
    std::unique_ptr<Integrator> adams_, bdf_;
    std::vector<int> info_, dir_;
    bool stop_ = false;
    std::vector<Vec3> xs_, vs_;
};

bool Run::want_bdf() const {
    switch (opt_.method) {
    case Method::adams:
        return false;
    case Method::bdf:
        return true;
    case Method::automatic:
        break;
    }
    for (const Pair& p : model_.pairs)
        if (p.mode == Mode::contact && p.persistent) return true;
    return false;
}

Integrator& Run::integrator(bool bdf) {
    auto& p = bdf ? bdf_ : adams_;
    if (!p)
        p = std::make_unique<Integrator>(bdf, model_, y_, atol_, opt_.rtol, opt_.max_steps,
                                         ctx_.get(), where_);
    return *p;
}

void Run::event(double t, EventKind kind, int pair) {
    res_.events.push_back({t, kind, model_.pairs[pair].contact});
    if (static_cast<long>(res_.events.size()) > opt_.max_events)
        sun::fail(fmt::format("more than {} contact events (chattering?)", opt_.max_events),
                  where_);
}

void Run::begin(int i, double t) {
    Pair& p = model_.pairs[i];
    const Kin k = model_.kinematics(i, y_.data());
    Episode e;
    e.contact = p.contact;
    e.onset = t;
    e.impact_speed = k.v;
    p.episode = static_cast<int>(res_.episodes.size());
    res_.episodes.push_back(e);
    p.mode = Mode::contact;
    p.arm = Arm::max;
    p.persistent = false;
    event(t, EventKind::onset, i);
    if (hooks_.on_onset) hooks_.on_onset(model_, i, t, k.v);
}

void Run::end(int i, double t) {
    Pair& p = model_.pairs[i];
    const Kin k = model_.kinematics(i, y_.data());
    Episode& e = res_.episodes.at(p.episode);
    e.separation = t;
    e.rebound_speed = -k.v;
    e.restitution = e.rebound_speed / e.impact_speed;
    p.mode = Mode::free;
    p.arm = free_arm();
    p.persistent = false;
    p.episode = -1;
    event(t, EventKind::separation, i);
    if (hooks_.stop_at_first_separation) stop_ = true;
}

void Run::on_roots(double tau) {
    ++diag_.root_returns;
    const double t = t_base_ + tau;
    active_->roots_found(info_.data());
    // Derivatives for decisions at a boundary (accelerations with the
    // current modes; a pair exactly at its boundary exerts no force).
    model_.rhs(y_.data(), yd_.data());
    bool restart = false;
    for (int i = 0; i < static_cast<int>(model_.pairs.size()); ++i) {
        Pair& p = model_.pairs[i];
        bool boundary = false;
        const Mode m = model_.decide(i, y_.data(), yd_.data(), &boundary);
        diag_.boundary_decisions += boundary;
        if (m != p.mode) {
            restart = true;
            if (m == Mode::contact)
                begin(i, t);
            else
                end(i, t);
            continue;
        }
        if (info_[2 * i + 1] == 0) continue;
        switch (p.arm) {
        case Arm::closest:
            ++diag_.closest_approach;
            break;
        case Arm::max: {
            const Kin k = model_.kinematics(i, y_.data());
            Episode& e = res_.episodes.at(p.episode);
            e.max_overlap = k.x;
            e.t_max_overlap = t;
            p.arm = opt_.method == Method::automatic ? Arm::min : Arm::none;
            event(t, EventKind::max_overlap, i);
            break;
        }
        case Arm::min:
            p.persistent = true;
            p.arm = Arm::none;
            ++diag_.persistent_contacts;
            break;
        case Arm::none:
            break;
        }
    }
    const bool bdf = want_bdf();
    if (bdf != active_->bdf()) {
        restart = true;
        ++diag_.method_switches;
        if (bdf)
            bdf_since_ = t;
        else
            diag_.bdf_time += t - bdf_since_;
    }
    if (restart) {
        model_.rebase(y_.data());
        t_base_ = t;
        active_ = &integrator(bdf);
        active_->restart(y_);
        ++diag_.restarts;
    }
    model_.directions(dir_.data());
    active_->set_directions(dir_.data());
    if (hooks_.done && hooks_.done()) stop_ = true;
}

void Run::record_sample(double t) {
    for (int i = 0; i < model_.bodies(); ++i) {
        xs_[i] = model_.position(y_.data(), i);
        vs_[i] = model_.velocity(y_.data(), i);
        if (!xs_[i].allFinite() || !vs_[i].allFinite())
            sun::fail(fmt::format("non-finite state of body {}", scene_.bodies[i].id), where_);
    }
    res_.trajectory.push(t, xs_, vs_);
}

Result Run::go(Diagnostics* diag) {
    const auto wall0 = std::chrono::steady_clock::now();
    const double dt = opt_.sample_dt > 0 ? opt_.sample_dt : scene_.sample_dt;
    const std::vector<double> samples = sample_times(scene_.end_time, dt);
    res_.trajectory.dimension = scene_.dimension;
    for (const Body& b : scene_.bodies)
        res_.trajectory.ids.push_back(b.id);
    xs_.resize(scene_.bodies.size());
    vs_.resize(scene_.bodies.size());

    model_.initial_state(y_.data());
    model_.tolerance_scales(atol_.data());
    for (long j = 0; j < model_.size(); ++j)
        atol_.data()[j] *= opt_.atol;
    // Initial modes from the state, exactly as after an event.
    model_.rhs(y_.data(), yd_.data());
    for (int i = 0; i < static_cast<int>(model_.pairs.size()); ++i) {
        bool boundary = false;
        if (model_.decide(i, y_.data(), yd_.data(), &boundary) == Mode::contact) begin(i, 0.0);
        diag_.boundary_decisions += boundary;
    }
    const bool bdf = want_bdf();
    active_ = &integrator(bdf);
    active_->restart(y_);
    model_.directions(dir_.data());
    active_->set_directions(dir_.data());
    record_sample(0.0);

    for (std::size_t s = 1; s < samples.size() && !stop_;) {
        const double tout = samples[s] - t_base_;
        if (tout <= 0) { // an event restart exactly at this sample time
            record_sample(samples[s++]);
            continue;
        }
        double tau = 0;
        if (active_->advance(tout, y_, &tau) == CV_ROOT_RETURN) {
            on_roots(tau);
            continue;
        }
        record_sample(samples[s++]);
    }

    if (active_->bdf()) diag_.bdf_time += (res_.trajectory.t.back() - bdf_since_);
    for (auto* p : {adams_.get(), bdf_.get()})
        if (p) res_.cost.steps += p->harvest().steps;
    res_.cost.rhs_evals = model_.rhs_evals;
    res_.cost.force_evals = model_.force_evals;
    diag_.rhs_past_root = model_.past_root;
    res_.cost.wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    if (diag) *diag = diag_;
    return std::move(res_);
}

} // namespace

Result integrate(const Scene& scene, const Options& opt, const Hooks& hooks, Diagnostics* diag) {
    Run run(scene, opt, hooks);
    return run.go(diag);
}

} // namespace demlab::reference::detail
