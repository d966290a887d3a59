#include "reference/integrator.hpp"

#include <fmt/core.h>

namespace demlab::reference::detail {

namespace {
int rhs_cb(sunrealtype, N_Vector y, N_Vector yd, void* data) {
    return static_cast<Model*>(data)->rhs(N_VGetArrayPointer(y), N_VGetArrayPointer(yd));
}
int roots_cb(sunrealtype, N_Vector y, sunrealtype* g, void* data) {
    static_cast<Model*>(data)->roots(N_VGetArrayPointer(y), g);
    return 0;
}
} // namespace

Integrator::Integrator(bool bdf, Model& model, const sun::Vector& y0, const sun::Vector& atol,
                       double rtol, long max_steps, SUNContext ctx, const sun::Where& where)
    : bdf_(bdf), nroots_(model.root_count()), where_here_(where),
      mem_(bdf ? CV_BDF : CV_ADAMS, ctx, where) {
    // CVODE's messages are captured by sun::Cvode, never printed; the text
    // of the last error joins the exception message.
    where_here_.detail = mem_.text();
    const auto& w = where_here_;
    void* m = mem_.get();
    sun::check(CVodeInit(m, rhs_cb, 0.0, y0.get()), "CVodeInit", w);
    sun::check(CVodeSVtolerances(m, rtol, atol.get()), "CVodeSVtolerances", w);
    sun::check(CVodeSetUserData(m, &model), "CVodeSetUserData", w);
    sun::check(CVodeSetMaxNumSteps(m, max_steps), "CVodeSetMaxNumSteps", w);
    sun::check(CVodeSetMaxHnilWarns(m, -1), "CVodeSetMaxHnilWarns", w);
    if (bdf) {
        matrix_.emplace(y0.size(), ctx, w);
        linsol_.emplace(y0, *matrix_, ctx, w);
        nonlinsol_.emplace(sun::NonlinearSolver::Newton{}, y0, ctx, w);
        sun::check(CVodeSetLinearSolver(m, linsol_->get(), matrix_->get()), "CVodeSetLinearSolver",
                   w);
    } else {
        nonlinsol_.emplace(sun::NonlinearSolver::FixedPoint{}, y0, ctx, w);
    }
    sun::check(CVodeSetNonlinearSolver(m, nonlinsol_->get()), "CVodeSetNonlinearSolver", w);
    if (nroots_ > 0) {
        sun::check(CVodeRootInit(m, nroots_, roots_cb), "CVodeRootInit", w);
        sun::check(CVodeSetNoInactiveRootWarn(m), "CVodeSetNoInactiveRootWarn", w);
    }
}

void Integrator::restart(const sun::Vector& y) {
    const Counts c = harvest();
    pending_.steps += c.steps;
    pending_.root_evals += c.root_evals;
    sun::check(CVodeReInit(mem_.get(), 0.0, y.get()), "CVodeReInit", where_here_);
    seen_ = {};
}

int Integrator::advance(double tout, const sun::Vector& y, double* t) {
    mem_.clear_text();
    return sun::check(CVode(mem_.get(), tout, y.get(), t, CV_NORMAL), "CVode", where_here_);
}

void Integrator::roots_found(int* info) {
    if (nroots_ > 0)
        sun::check(CVodeGetRootInfo(mem_.get(), info), "CVodeGetRootInfo", where_here_);
}

void Integrator::set_directions(int* dir) {
    if (nroots_ > 0)
        sun::check(CVodeSetRootDirection(mem_.get(), dir), "CVodeSetRootDirection", where_here_);
}

void Integrator::set_tolerances(double rtol, const sun::Vector& atol) {
    sun::check(CVodeSVtolerances(mem_.get(), rtol, atol.get()), "CVodeSVtolerances", where_here_);
}

double Integrator::current_time() const {
    sunrealtype t = 0;
    CVodeGetCurrentTime(mem_.get(), &t);
    return t;
}

Counts Integrator::harvest() {
    long steps = 0, ge = 0;
    sun::check(CVodeGetNumSteps(mem_.get(), &steps), "CVodeGetNumSteps", where_here_);
    if (nroots_ > 0)
        sun::check(CVodeGetNumGEvals(mem_.get(), &ge), "CVodeGetNumGEvals", where_here_);
    Counts c{pending_.steps + steps - seen_.steps, pending_.root_evals + ge - seen_.root_evals};
    seen_ = {steps, ge};
    pending_ = {};
    return c;
}

} // namespace demlab::reference::detail
