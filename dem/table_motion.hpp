// The table method's 2-D "new motion table" step (Zhang & Whiten 1998,
// section 5): the contact-only change of (v, x) over one table step read by
// bicubic interpolation, with the normalised curve (table_curve.hpp) for the
// states the grid does not serve:
//  - approaching states that touch within the step: the onset grid (sigma =
//    fraction of the step in contact);
//  - states in contact inside the grid and clear of the separation strip:
//    the contact grid;
//  - the separation strip (the contact ends within the step) and any state
//    outside the grid (faster or deeper than it covers): the curve, which
//    is exact for every impact speed. Outside-grid uses are counted
//    (`outside`) so the run can say so: never a silent extrapolation.
// A step h that is a multiple of the table step applies the table that
// many times (composition of the contact-only motion); a remainder r is the
// table step's increment scaled as a constant force would scale it
// (dv r/dt, dx (r/dt)^2): their "linear interpolation", which their Fig. 9
// shows to lose accuracy, hence the warning for h < dt.
// Grid lookups go through MotionIndex (table_index.hpp): constant time, no
// search, the same values as table::interpolate and table::table_covers.
#pragma once
#include "common/table_index.hpp"
#include "dem/table_curve.hpp"
#include "dem/table_family.hpp"

#include <memory>

namespace demlab::dem {

class MotionLookup {
public:
    /// h: the run's step, which step(x, v) advances by (0: the table step).
    /// tracking: the family fallback keeps the impact speed consistent with
    /// the state (FamilyLookup::step_tracked; the many-body kernel).
    explicit MotionLookup(std::shared_ptr<const table::MotionTable> t, double h = 0,
                          bool tracking = false);
    /// One table step from (x, v): the grids inline, the curve out of line.
    TableStep table_step(double x, double v) const {
        const double h = t_->dt;
        if (x <= 0) {
            if (v <= 0 || x + v * h <= 0) return {{}, TableStep::free_motion};
            if (v > t_->v_max) return from_curve(x, v);
            return {index_->onset().interpolate(1 + x / (v * h), v), TableStep::ok};
        }
        if (index_->inside(x, v)) {
            const table::GridCell c = index_->contact_cell(x, v);
            if (index_->covered(c)) return {index_->contact().interpolate(c), TableStep::ok};
        }
        return from_curve(x, v);
    }
    /// The contact-only change over h (repeats and remainder).
    TableStep step(double x, double v, double h) const;
    /// The same over the step given to the constructor (its repeats found once).
    TableStep step(double x, double v) const {
        return single_ ? table_step(x, v) : repeated(x, v, repeats_, rest_, h_);
    }
    /// A run with a speed-dependent law (TableStepper with Speed = true): the
    /// same steps, with the contact's impact speed v_imp kept by
    /// track_impact and the family (table_family.hpp) for the fallback. A
    /// speed-free table's contact steps as step(x, v). h: as for step(x, v).
    TableStep speed_step(double x, double v, double /*h*/, double& v_imp) const {
        if (!family_) return step(x, v);
        return single_ ? speed_table_step(x, v, v_imp)
                       : speed_repeated(x, v, repeats_, rest_, h_, v_imp);
    }
    const table::MotionTable& table() const { return *t_; }
    long outside() const { return outside_; }
    long from_curve() const { return from_curve_; }

private:
    TableStep from_curve(double x, double v) const;
    TableStep repeated(double x, double v, long n, double f, double h) const;
    TableStep speed_table_step(double x, double v, double& v_imp) const;
    TableStep speed_repeated(double x, double v, long n, double f, double h, double& v_imp) const;
    TableStep from_family(double x, double v, double& v_imp) const;

    std::shared_ptr<const table::MotionTable> t_;
    std::shared_ptr<const table::MotionIndex> index_;
    CurveLookup curve_;
    std::unique_ptr<const FamilyLookup> family_; // speed-dependent laws only
    long repeats_ = 1;
    double rest_ = 0, h_ = 0;
    bool single_ = true, tracking_ = false;
    mutable long outside_ = 0, from_curve_ = 0;
};

} // namespace demlab::dem
