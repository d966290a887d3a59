// The table methods for laws whose normalised damping depends on the impact
// speed v0 (kuwabara-kono, lambda ∝ v0^(1/5); general with e > 0): one
// normalised curve per node of a lambda grid (table::CurveFamily), a
// contact's lambda fixed by its impact speed, its step the Catmull-Rom
// combination of the steps on the (up to) 4 curves around that lambda
// (table::stencil, third order at the grid's ends). Each member's step is
// CurveLookup's (table_curve.hpp): phase -> t*, v0 from the state, advance.
//
// The impact speed is the one piece of state a contact keeps: the
// stepper holds it per contact (TableStepper with Speed = true) and
// track_impact maintains it: the rate of the approaching state that touches
// within the step (free flight up to onset, so that rate is the impact
// speed exactly); cleared when the pair is apart; for a contact found open
// without an onset (overlapping at the start of a run) the elastic speed of
// its state, sqrt(v^2 + 2/(alpha+1) (k/m) x^(alpha+1)) (docs/table-method.md
// section 8). A contact faster than the family covers is a NumericalError
// (off_family), never an extrapolation.
#pragma once
#include "dem/table_curve.hpp"

#include <cmath>
#include <memory>
#include <vector>

namespace demlab::dem {

/// Updates a contact's impact speed from its state at the step's start;
/// false when the pair is apart and does not touch within h.
inline bool track_impact(double x, double v, double h, double k_over_m, double alpha,
                         double& v_imp) {
    if (x <= 0) {
        if (v <= 0 || x + v * h <= 0) {
            v_imp = 0;
            return false;
        }
        v_imp = v;
        return true;
    }
    if (!(v_imp > 0))
        v_imp = std::sqrt(v * v + 2 / (alpha + 1) * k_over_m * std::pow(x, alpha + 1));
    return true;
}

class FamilyLookup {
public:
    /// tracking: step() keeps the contact's impact speed consistent with its
    /// state (step_tracked) instead of the onset's (the many-body kernel,
    /// whose contacts other contacts and the normal's turning perturb).
    FamilyLookup(std::shared_ptr<const table::CurveFamily> family, double k_over_m,
                 bool tracking = false);
    /// The contact-only change over h from (x, v) of a contact whose impact
    /// speed is v_imp (updated: track_impact). off_family: v_imp is beyond
    /// the family's v_max; off_curve as CurveLookup's.
    TableStep step(double x, double v, double h, double& v_imp) const;
    /// The same for a contact whose impact speed is known (not updated).
    TableStep step_at(double x, double v, double h, double v_imp) const;
    /// The same from the impact speed v_imp as a first guess, which it
    /// replaces by the speed consistent with the state: on member j the state
    /// implies an impact speed v0_j (CurveLookup::step), and the contact's is
    /// the fixed point v = V(lambda(v)), V the Catmull-Rom combination of the
    /// v0_j over lambda. Solved on the stencil of the guess (the members'
    /// steps do not depend on lambda, only their weights do), at most 4
    /// iterates; a fixed point in another cell of the grid is taken by the
    /// next step. With no perturbation the state stays on its curve and the
    /// fixed point is the onset's speed; with one (the normal's turning, other
    /// contacts, gravity) the onset's lambda is no longer the contact's and
    /// the damping read would be wrong by a factor that does not shrink with
    /// the step (docs/table-method.md, section 8, "at scale").
    TableStep step_tracked(double x, double v, double h, double& v_imp) const;
    const table::CurveFamily& family() const { return *f_; }
    double k_over_m() const { return km_; }
    double alpha() const { return alpha_; }

private:
    std::shared_ptr<const table::CurveFamily> f_;
    std::vector<CurveLookup> members_;
    double km_, alpha_;
    bool tracking_ = false;
};

/// The curve methods' lookup in a run with a speed-dependent law: a
/// contact's family, or its one curve for a speed-free law of the same run.
struct SpeedCurveLookup {
    const CurveLookup* plain = nullptr;
    const FamilyLookup* family = nullptr;
    TableStep speed_step(double x, double v, double h, double& v_imp) const {
        return family ? family->step(x, v, h, v_imp) : plain->step(x, v, h);
    }
};

} // namespace demlab::dem
