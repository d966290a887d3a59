// The fixed-step time loop, written once for every (system, stepper) pair.
//
// Step n ends at t_n = n dt (a product, never a running sum); the run takes
// ceil(end_time/dt) steps, so the last may end past end_time. Per step:
// advance, blow-up check (non-finite state -> NumericalError naming time and
// bodies), episode tracking, restart of the scheme's history when asked,
// samples, observer. At contact changes, every 2^14 steps and at the end
// (never per step): the energy/rebound check (blowup.hpp) and the progress
// line. The step count is checked against Options::max_steps by run().
//
// Samples: at the times of sample_times(). A sample time that is a step time
// (within 1e-9 dt) is that step's state, exactly; one that falls inside a
// step is the cubic Hermite interpolant of positions and velocities at the
// two ends of the step (position error O(dt^4)). So when dt divides the
// sample interval no interpolation happens at all.
#pragma once
#include "dem/blowup.hpp"
#include "dem/engine.hpp"
#include "dem/episodes.hpp"
#include "dem/stepper.hpp"

#include "common/errors.hpp"

#include <fmt/core.h>

#include <chrono>
#include <cmath>

namespace demlab::dem {

struct RunSetup {
    const Scene* scene;
    const Options* opt;
    std::string method;
    double dt;
    std::vector<double> samples;  // empty: no trajectory
    const StepObserver* observer; // may be null
};

namespace detail {
void put_sample(Trajectory& tr, const std::vector<int>& scene_index, double t,
                const std::vector<Vec3>& x, const std::vector<Vec3>& v);
void put_interpolated(Trajectory& tr, const std::vector<int>& scene_index, double t, double t0,
                      double dt, const State& s0, const State& s1);
[[noreturn]] void throw_blow_up(const RunSetup& rs, long step, double t,
                                const std::vector<std::string>& ids, const State& s, int nfree);
[[noreturn]] void throw_newton(const RunSetup& rs, long step, double t, const NewtonFailure& f,
                               const std::string& bodies);
long step_count(double end_time, double dt);

/// The progress line of a long run on stderr (only when it is a terminal):
/// percent done and the time left, at most once a second, after 2 s.
class Progress {
public:
    Progress(bool wanted, const std::string& method);
    ~Progress();
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;
    void tick(long n, long nsteps);

private:
    bool on_;
    std::string method_;
    std::chrono::steady_clock::time_point start_, last_;
    bool shown_ = false;
};
} // namespace detail

template <class Sys, class St>
Result drive(const Sys& sys, St& stepper, State& s, const RunSetup& rs) {
    const auto t_start = std::chrono::steady_clock::now();
    Result out;
    const double dt = rs.dt;
    const long nsteps = detail::step_count(rs.scene->end_time, dt);
    const double eps = 1e-9 * dt;
    const bool restart = rs.opt->restart == Restart::contact_change;
    const int nf = sys.nfree;

    Trajectory& tr = out.trajectory;
    tr.dimension = rs.scene->dimension;
    for (const auto& b : rs.scene->bodies)
        tr.ids.push_back(b.id);
    std::size_t next = 0; // next sample
    const auto& st = rs.samples;
    State prev = s;

    std::vector<Vec3> ox, ov; // observer's scene-ordered copies
    auto observe = [&](long n, double t) {
        if (!rs.observer) return;
        ox.resize(s.x.size());
        ov.resize(s.v.size());
        for (std::size_t i = 0; i < s.x.size(); ++i) {
            ox[static_cast<std::size_t>(sys.scene_index[i])] = s.x[i];
            ov[static_cast<std::size_t>(sys.scene_index[i])] = s.v[i];
        }
        (*rs.observer)(StepView{n, t, ox, ov});
    };

    BlowUpMonitor monitor(*rs.scene, sys.scene_index, s, rs.method, dt, rs.opt->blow_up);
    detail::Progress progress(rs.opt->progress, rs.method);
    constexpr long every = (1L << 14) - 1; // cold checks every 2^14 steps

    EpisodeTracker tracker(sys.keys, dt, &out);
    tracker.begin_step();
    sys.track(s.x.data(), s.v.data(), 0.0, tracker);
    while (next < st.size() && st[next] <= eps)
        detail::put_sample(tr, sys.scene_index, st[next++], s.x, s.v);
    observe(0, 0.0);
    stepper.reset(sys, s);

    for (long n = 1; n <= nsteps; ++n) {
        const double t = static_cast<double>(n) * dt;
        const bool inside = next < st.size() && st[next] < t - eps;
        if (inside) prev = s;
        try {
            stepper.step(sys, s, dt);
        } catch (const NewtonFailure& f) {
            detail::throw_newton(rs, n, t, f, sys.bodies_in_contact(f.x.data(), f.v.data()));
        }
        double sum = 0;
        for (int b = 0; b < nf; ++b)
            sum += s.x[b].sum() + s.v[b].sum();
        if (!std::isfinite(sum)) detail::throw_blow_up(rs, n, t, sys.ids, s, nf);

        tracker.begin_step();
        sys.track(s.x.data(), s.v.data(), t, tracker);
        if (tracker.changed()) {
            if (restart) stepper.reset(sys, s);
            monitor.check(n, t, s, out);
        }
        if ((n & every) == 0) [[unlikely]] {
            monitor.check(n, t, s, out);
            progress.tick(n, nsteps);
        }

        while (next < st.size() && st[next] <= t + eps) {
            if (std::abs(st[next] - t) <= eps)
                detail::put_sample(tr, sys.scene_index, st[next], s.x, s.v);
            else
                detail::put_interpolated(tr, sys.scene_index, st[next], t - dt, dt, prev, s);
            ++next;
        }
        observe(n, t);
    }
    tracker.finish();
    monitor.check(nsteps, static_cast<double>(nsteps) * dt, s, out);
    out.cost.steps = nsteps;
    out.cost.rhs_evals = sys.rhs_evals;
    out.cost.force_evals = sys.rhs_evals * static_cast<long>(sys.keys.size());
    out.cost.jacobian_evals = sys.jacobian_evals;
    out.cost.wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    return out;
}

} // namespace demlab::dem
