// The cold parts of the time loop: samples, step count, error messages.
#include "dem/driver.hpp"

#include "common/budget.hpp"

#include <cmath>
#include <cstdio>
#include <unistd.h>

namespace demlab::dem {

namespace detail {

long step_count(double end_time, double dt) {
    return count_of(end_time, dt, "--dt (steps to end_time)");
}

Progress::Progress(bool wanted, const std::string& method)
    : on_(wanted && ::isatty(STDERR_FILENO) == 1), method_(method),
      start_(std::chrono::steady_clock::now()), last_(start_) {}

Progress::~Progress() {
    if (shown_) std::fputs("\r\033[K", stderr); // clear the line
}

void Progress::tick(long n, long nsteps) {
    if (!on_) return;
    const auto now = std::chrono::steady_clock::now();
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    if (elapsed < 2 || std::chrono::duration<double>(now - last_).count() < 1) return;
    last_ = now;
    shown_ = true;
    const double done = static_cast<double>(n) / static_cast<double>(nsteps);
    fmt::print(stderr, "\r\033[K{}: {:.1f}% (step {} of {}), {:.0f} s left", method_, 100 * done, n,
               nsteps, elapsed * (1 - done) / done);
    std::fflush(stderr);
}

void put_sample(Trajectory& tr, const std::vector<int>& scene_index, double t,
                const std::vector<Vec3>& x, const std::vector<Vec3>& v) {
    const std::size_t n = x.size(), base = tr.x.size();
    tr.t.push_back(t);
    tr.x.resize(base + n);
    tr.v.resize(base + n);
    for (std::size_t i = 0; i < n; ++i) {
        const auto j = base + static_cast<std::size_t>(scene_index[i]);
        tr.x[j] = x[i];
        tr.v[j] = v[i];
    }
}

void put_interpolated(Trajectory& tr, const std::vector<int>& scene_index, double t, double t0,
                      double dt, const State& s0, const State& s1) {
    const double s = (t - t0) / dt, s2 = s * s, s3 = s2 * s;
    const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2,
                 h11 = s3 - s2;
    const double d00 = 6 * s2 - 6 * s, d10 = 3 * s2 - 4 * s + 1, d01 = -6 * s2 + 6 * s,
                 d11 = 3 * s2 - 2 * s;
    // Straight into the trajectory, as put_sample stores a sample: no
    // temporaries (two allocations per sample were half of a short run's
    // cost, e.g. a 159-step run of Zhang & Whiten's example 1).
    const std::size_t n = s0.x.size(), base = tr.x.size();
    tr.t.push_back(t);
    tr.x.resize(base + n);
    tr.v.resize(base + n);
    for (std::size_t i = 0; i < n; ++i) {
        const auto j = base + static_cast<std::size_t>(scene_index[i]);
        tr.x[j] = h00 * s0.x[i] + h10 * dt * s0.v[i] + h01 * s1.x[i] + h11 * dt * s1.v[i];
        tr.v[j] = (d00 * s0.x[i] + d01 * s1.x[i]) / dt + d10 * s0.v[i] + d11 * s1.v[i];
    }
}

void throw_blow_up(const RunSetup& rs, long step, double t, const std::vector<std::string>& ids,
                   const State& s, int nfree) {
    std::string bodies;
    // The check sums the components, so it also fires when they are finite
    // but their sum overflows (|x| or |v| near 1e308): name those bodies.
    for (int b = 0; b < nfree; ++b)
        if (!std::isfinite(s.x[b].sum() + s.v[b].sum()))
            bodies += (bodies.empty() ? "" : ", ") + ids[static_cast<std::size_t>(b)];
    if (bodies.empty()) // only the sum over bodies overflowed
        for (int b = 0; b < nfree; ++b)
            bodies += (bodies.empty() ? "" : ", ") + ids[static_cast<std::size_t>(b)];
    throw NumericalError(
        NumericalKind::blow_up,
        fmt::format(
            "{}: blow-up: non-finite position or velocity at t = {:.9g} s (step {}, dt = {:g} s) "
            "in bodies {}; the step is too large for the contact stiffness or the scheme is "
            "unstable here (try a smaller --dt)",
            rs.method, t, step, rs.dt, bodies));
}

void throw_newton(const RunSetup& rs, long step, double t, const NewtonFailure& f,
                  const std::string& bodies) {
    throw NumericalError(
        NumericalKind::newton,
        fmt::format(
            "{}: Newton's method did not converge in step {} (ending at t = {:.9g} s, dt = {:g} "
            "s): "
            "{} iterations, last update {:.3g} m/s, needed <= {:.3g} m/s (newton_tol = {:g}); "
            "bodies in contact: {}",
            rs.method, step, t, rs.dt, f.iterations, f.update, f.tolerance, rs.opt->newton_tol,
            bodies));
}

} // namespace detail
} // namespace demlab::dem
