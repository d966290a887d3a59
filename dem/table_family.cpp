#include "dem/table_family.hpp"

namespace demlab::dem {

FamilyLookup::FamilyLookup(std::shared_ptr<const table::CurveFamily> family, double k_over_m,
                           bool tracking)
    : f_(std::move(family)), km_(k_over_m), alpha_(f_->curves.front().form.alpha),
      tracking_(tracking) {
    members_.reserve(f_->curves.size());
    for (const table::Curve& c : f_->curves)
        members_.emplace_back(std::shared_ptr<const table::Curve>(f_, &c), km_);
}

TableStep FamilyLookup::step(double x, double v, double h, double& v_imp) const {
    if (!track_impact(x, v, h, km_, alpha_, v_imp)) return {{}, TableStep::free_motion};
    return tracking_ ? step_tracked(x, v, h, v_imp) : step_at(x, v, h, v_imp);
}

TableStep FamilyLookup::step_tracked(double x, double v, double h, double& v_imp) const {
    if (v_imp > f_->v_max) return {{}, TableStep::off_family};
    const int n = static_cast<int>(members_.size());
    table::Stencil s = table::stencil(f_->node_of(v_imp), n);
    TableStep r[4];
    double v0[4];
    for (int j = 0; j < 4; ++j) {
        r[j] = members_[static_cast<std::size_t>(s.b + j)].step(x, v, h, v0[j]);
        if (r[j].status == TableStep::off_curve) return r[j];
        if (r[j].status != TableStep::ok) return step_at(x, v, h, v_imp); // a member is over
    }
    for (int it = 0; it < 4; ++it) {
        double V = 0;
        for (int j = 0; j < 4; ++j)
            V += s.w[j] * v0[j];
        if (!(V > 0 && V <= f_->v_max)) break;
        const table::Stencil s2 = table::stencil(f_->node_of(V), n);
        v_imp = V;
        if (s2.b != s.b) break; // the fixed point lies in another cell: the next step's
        const bool same = s2.w[0] == s.w[0] && s2.w[1] == s.w[1] && s2.w[2] == s.w[2];
        s = s2;
        if (same) break;
    }
    TableStep out{{}, TableStep::ok};
    for (int j = 0; j < 4; ++j) {
        out.inc.dv += s.w[j] * r[j].inc.dv;
        out.inc.dx += s.w[j] * r[j].inc.dx;
    }
    return out;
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
