#include "dem/table_family.hpp"

namespace demlab::dem {

FamilyLookup::FamilyLookup(std::shared_ptr<const table::CurveFamily> family, double k_over_m)
    : f_(std::move(family)), km_(k_over_m), alpha_(f_->curves.front().form.alpha) {
    members_.reserve(f_->curves.size());
    for (const table::Curve& c : f_->curves)
        members_.emplace_back(std::shared_ptr<const table::Curve>(f_, &c), km_);
}

TableStep FamilyLookup::step(double x, double v, double h, double& v_imp) const {
    if (!track_impact(x, v, h, km_, alpha_, v_imp)) return {{}, TableStep::free_motion};
    return step_at(x, v, h, v_imp);
}

TableStep FamilyLookup::step_at(double x, double v, double h, double v_imp) const {
    if (v_imp > f_->v_max) return {{}, TableStep::off_family};
    const table::Stencil s = table::stencil(f_->node_of(v_imp), static_cast<int>(members_.size()));
    TableStep out{{}, TableStep::free_motion};
    for (int j = 0; j < 4; ++j) {
        if (s.w[j] == 0) continue;
        const TableStep r = members_[static_cast<std::size_t>(s.b + j)].step(x, v, h);
        if (r.status == TableStep::off_curve) return r;
        if (r.status != TableStep::ok) continue; // this member's contact is over: no increment
        out.status = TableStep::ok;
        out.inc.dv += s.w[j] * r.inc.dv;
        out.inc.dx += s.w[j] * r.inc.dx;
    }
    return out;
}

} // namespace demlab::dem
