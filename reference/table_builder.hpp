// Builders of the Zhang & Whiten (1998) tables (common/table_file.hpp), by
// accurate CVODE integration. dem/ reads the results through table files or
// through a builder function the command line hands to dem::run.
#pragma once
#include "common/table_file.hpp"

#include <memory>
#include <string>

namespace demlab::reference {

struct CurveOptions {
    double rtol = 1e-13;                // CVODE relative tolerance
    double target_interp_error = 1e-10; // max |interpolant - integration| of x* and v*
    double t_limit = 0;                 // stop if the contact has not ended (0: 100 t*_elastic)
    std::string label;                  // the law and parameters, for messages
};

/// The normalised single-contact solution of `form`, sampled where needed
/// so that the cubic Hermite interpolant between samples stays within
/// target_interp_error (the measured figure is stored in the curve).
/// Throws InputError naming `label` when z is not monotonic over the
/// contact (the lookup by z needs a one-to-one z -> t*), NumericalError on a
/// CVODE failure.
table::Curve build_curve(const table::NormalForm& form, const CurveOptions& opt = {});

/// The curve of a scene contact's law (normalise + build_curve).
table::Curve build_curve(const Law& law, double m_eff, const CurveOptions& opt = {});

/// The default number of lambda nodes of a family (docs/table-method.md
/// section 8: the restitution's interpolation error against the spacing).
inline constexpr int default_lambda_nodes = 17;

/// The family of normalised curves of a speed-dependent law (kuwabara-kono,
/// general with damping exponent e > 0) for impact speeds up to v_max:
/// `nodes` curves, lambda uniform on [0, lambda(v_max)]. InputError for a
/// speed-free law (one curve serves it), fewer than 4 nodes, v_max <= 0, or
/// a member whose z is not monotonic (named with its lambda and speed).
table::CurveFamily build_curve_family(const Law& law, double m_eff, double v_max,
                                      int nodes = default_lambda_nodes,
                                      const CurveOptions& opt = {});

/// Largest |interpolant - CVODE solution| of x* and v* over `probes` times
/// spread over the contact (an independent check of the stored figure).
double check_curve(const table::Curve& c, int probes, double rtol = 1e-12);

struct MotionSpec {
    Law law;
    double m_eff = 0;
    double dt = 0;            // table step, s
    double v_max = 0;         // largest overlap rate covered, m/s
    double x_max = 0;         // largest overlap covered, m (0: elastic overlap at 1.1 v_max)
    double accuracy = 1e-6;   // target: max interpolation error / max |entry|, for dv and dx
    long max_nodes = 1 << 19; // cap on the grid nodes (both grids); stop refining there
    double rtol = 1e-12;      // CVODE relative tolerance of the one-step integrations
    // A fixed grid instead of refinement (e.g. the paper's dx 0.05, dv 1):
    // spacing of the contact grid's overlap and rate axes (0: refine).
    double grid_dx = 0, grid_dv = 0;
    // Speed-dependent laws: curves of the fallback's family, which covers
    // impact speeds up to 2 v_max (states outside the grid included).
    int lambda_nodes = default_lambda_nodes;
};

/// The 2-D "new motion table" for one contact type and step: grids refined
/// (doubling) until the interpolation error measured at the midpoints and
/// centres of every cell meets spec.accuracy, or max_nodes is reached (the
/// achieved figure is stored either way). Includes the law's curve.
table::MotionTable build_motion_table(const MotionSpec& spec);

/// One step of the contact-only relative motion from (x, v) over h, by
/// CVODE (onset and separation inside the step included): {dv, dx} with
/// dx = x(h) - x - v h (the function the table stores), and whether the
/// contact ended inside the step.
using table::Increment;
struct StepResult {
    Increment inc;
    bool ended = false;
};
class StepIntegrator {
public:
    StepIntegrator(const Law& law, double m_eff, double rtol, double dv_scale);
    ~StepIntegrator();
    StepIntegrator(const StepIntegrator&) = delete;
    StepIntegrator& operator=(const StepIntegrator&) = delete;
    StepResult step(double x, double v, double h);
    long integrations() const { return count_; }

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    long count_ = 0;
};

} // namespace demlab::reference
