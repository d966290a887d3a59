#include "reference/table_ode.hpp"

#include "common/errors.hpp"

#include <fmt/core.h>

#include <cmath>

namespace demlab::reference::tables {

Ode2::Ode2(Accel accel, std::vector<Root> roots, double rtol, double atol_y, double atol_w,
           std::string what)
    : accel_(std::move(accel)), roots_(std::move(roots)), rtol_(rtol), atol_y_(atol_y),
      atol_w_(atol_w),
      what_(std::move(what)), where_{[this] { return t_; }, [this] { return what_; }, nullptr, {}},
      ctx_(where_), y_(2, ctx_.get(), where_), atol_(2, ctx_.get(), where_),
      nls_(sun::NonlinearSolver::FixedPoint{}, y_, ctx_.get(), where_),
      cvode_(CV_ADAMS, ctx_.get(), where_) {
    y_.data()[0] = 0;
    y_.data()[1] = 0;
    atol_.data()[0] = atol_y;
    atol_.data()[1] = atol_w;
    where_.detail = cvode_.text(); // CVODE's own text joins messages (never printed)
    void* m = cvode_.get();
    sun::check(CVodeInit(m, rhs, 0.0, y_.get()), "CVodeInit", where_);
    sun::check(CVodeSetUserData(m, this), "CVodeSetUserData", where_);
    sun::check(CVodeSVtolerances(m, rtol_, atol_.get()), "CVodeSVtolerances", where_);
    sun::check(CVodeSetNonlinearSolver(m, nls_.get()), "CVodeSetNonlinearSolver", where_);
    sun::check(CVodeSetMaxNumSteps(m, 1'000'000), "CVodeSetMaxNumSteps", where_);
    sun::check(CVodeSetMaxOrd(m, 12), "CVodeSetMaxOrd", where_);
    if (!roots_.empty()) {
        sun::check(CVodeRootInit(m, static_cast<int>(roots_.size()), groot), "CVodeRootInit",
                   where_);
        std::vector<int> dir;
        for (const Root& r : roots_)
            dir.push_back(r.direction);
        sun::check(CVodeSetRootDirection(m, dir.data()), "CVodeSetRootDirection", where_);
    }
}

void Ode2::reset(double t0, double y0, double w0, double atol_y, double atol_w) {
    t_ = t0;
    y_.data()[0] = y0;
    y_.data()[1] = w0;
    atol_y_ = atol_y;
    atol_w_ = atol_w;
    atol_.data()[0] = atol_y;
    atol_.data()[1] = atol_w;
    void* m = cvode_.get();
    sun::check(CVodeReInit(m, t0, y_.get()), "CVodeReInit", where_);
    sun::check(CVodeSVtolerances(m, rtol_, atol_.get()), "CVodeSVtolerances", where_);
}

Ode2::State Ode2::advance(double tout) {
    State s;
    void* m = cvode_.get();
    if (tout == t_) return {t_, y_.data()[0], y_.data()[1], -1};
    sun::check(CVodeSetStopTime(m, tout), "CVodeSetStopTime", where_);
    double t = t_;
    const int flag = sun::check(CVode(m, tout, y_.get(), &t, CV_NORMAL), "CVode", where_);
    t_ = t;
    s.t = t;
    s.y = y_.data()[0];
    s.w = y_.data()[1];
    if (!std::isfinite(s.y) || !std::isfinite(s.w))
        sun::fail(NumericalKind::non_finite_state,
                  fmt::format("non-finite state integrating {}", what_), where_);
    if (flag == CV_ROOT_RETURN) {
        std::vector<int> found(roots_.size());
        sun::check(CVodeGetRootInfo(m, found.data()), "CVodeGetRootInfo", where_);
        for (std::size_t i = 0; i < found.size(); ++i)
            if (found[i] != 0) {
                s.root = static_cast<int>(i);
                break;
            }
    }
    return s;
}

long Ode2::rhs_evals() const {
    long n = 0;
    CVodeGetNumRhsEvals(cvode_.get(), &n);
    return n;
}

int Ode2::rhs(double t, N_Vector y, N_Vector ydot, void* self) {
    auto* o = static_cast<Ode2*>(self);
    const double* p = N_VGetArrayPointer(y);
    double* d = N_VGetArrayPointer(ydot);
    d[0] = p[1];
    d[1] = o->accel_(t, p[0], p[1]);
    return std::isfinite(d[1]) ? 0 : 1; // recoverable: CVODE retries a smaller step
}

int Ode2::groot(double t, N_Vector y, double* g, void* self) {
    auto* o = static_cast<Ode2*>(self);
    const double* p = N_VGetArrayPointer(y);
    for (std::size_t i = 0; i < o->roots_.size(); ++i)
        g[i] = o->roots_[i].g(t, p[0], p[1]);
    return 0;
}

} // namespace demlab::reference::tables
