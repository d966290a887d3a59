// One CVODE integrator (Adams with fixed-point iteration, or BDF with a
// dense Newton solve) on the hybrid model, owning its SUNDIALS handles.
// Local time: every (re)start is at t = 0; the solver keeps the offset.
#pragma once
#include "reference/hybrid.hpp"
#include "reference/sundials.hpp"

#include <optional>
#include <string>

namespace demlab::reference::detail {

struct Counts {
    long steps = 0;
    long root_evals = 0;
};

class Integrator {
public:
    /// y0 (at local time 0) also fixes the problem size; atol per component.
    Integrator(bool bdf, Model& model, const sun::Vector& y0, const sun::Vector& atol, double rtol,
               long max_steps, SUNContext ctx, const sun::Where& where);
    Integrator(const Integrator&) = delete;
    Integrator& operator=(const Integrator&) = delete;

    bool bdf() const { return bdf_; }
    /// Restart at local time 0 from y (CVodeReInit); counters are harvested first.
    void restart(const sun::Vector& y);
    /// CVode in CV_NORMAL mode: CV_SUCCESS at tout, or CV_ROOT_RETURN at *t.
    int advance(double tout, const sun::Vector& y, double* t);
    /// rootsfound of the last CV_ROOT_RETURN (2 per pair).
    void roots_found(int* info);
    void set_directions(int* dir);
    /// New absolute tolerances (CVodeSVtolerances; the vector is copied).
    void set_tolerances(double rtol, const sun::Vector& atol);
    /// Local time reached by CVODE (for messages after a failure).
    double current_time() const;
    /// Steps and root evaluations since the last harvest.
    Counts harvest();

private:
    bool bdf_;
    int nroots_;
    sun::Where where_here_; // where_ plus CVODE's text (sun::Cvode::text)
    std::optional<sun::DenseMatrix> matrix_;
    std::optional<sun::LinearSolver> linsol_;
    std::optional<sun::NonlinearSolver> nonlinsol_;
    sun::Cvode mem_; // declared last: freed first
    Counts seen_;    // CVODE's counters at the last harvest (ReInit zeroes them)
    Counts pending_; // harvested before a ReInit, not yet reported
};

} // namespace demlab::reference::detail
