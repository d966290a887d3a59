#include "dem/table_motion.hpp"

#include "common/errors.hpp"
#include "common/law_registry.hpp"

#include <cmath>
#include <map>

namespace demlab::dem {

namespace {
/// k/m of the table's contact, from its recorded law and parameters.
double table_k_over_m(const table::MotionTable& t) {
    const LawInfo* info = find_law(t.id.law);
    if (!info) throw InputError("table for unknown law '" + t.id.law + "'");
    std::map<std::string, double> p(t.id.params.begin(), t.id.params.end());
    return table::normalise_family(info->make(p, t.id.end), t.id.m_eff).k_over_m;
}
} // namespace

namespace {
/// A step h as n whole table steps dt and a fraction f of one.
std::pair<long, double> repeats_of(double h, double dt) {
    const double q = h / dt;
    const long n = std::lround(std::floor(q + 1e-9));
    double f = q - static_cast<double>(n);
    if (f < 1e-9) f = 0;
    return {n, f};
}
} // namespace

MotionLookup::MotionLookup(std::shared_ptr<const table::MotionTable> t, double h, bool tracking)
    : t_(std::move(t)),
      index_(t_->index ? t_->index : std::make_shared<const table::MotionIndex>(*t_)),
      curve_(std::shared_ptr<const table::Curve>(t_, &t_->curve), table_k_over_m(*t_)) {
    if (!t_->family.empty())
        family_ = std::make_unique<const FamilyLookup>(
            std::shared_ptr<const table::CurveFamily>(t_, &t_->family), curve_.k_over_m(),
            tracking);
    tracking_ = tracking;
    h_ = h > 0 ? h : t_->dt;
    const auto [n, f] = repeats_of(h_, t_->dt);
    repeats_ = n;
    rest_ = f;
    single_ = n == 1 && f == 0;
}

TableStep MotionLookup::from_curve(double x, double v) const {
    const table::MotionTable& t = *t_;
    if (x <= 0 || x > t.x_max || std::abs(v) > t.v_max)
        ++outside_;
    else
        ++from_curve_;
    return curve_.step(x, v, t.dt);
}

TableStep MotionLookup::step(double x, double v, double h) const {
    const auto [n, f] = repeats_of(h, t_->dt);
    if (n == 1 && f == 0) return table_step(x, v);
    return repeated(x, v, n, f, h);
}

TableStep MotionLookup::repeated(double x, double v, long n, double f, double h) const {
    const double dt = t_->dt;
    double xs = x, vs = v;
    bool any = false;
    for (long k = 0; k < n; ++k) {
        const TableStep s = table_step(xs, vs);
        if (s.status == TableStep::off_curve) return s;
        any = any || s.status == TableStep::ok;
        xs += vs * dt + s.inc.dx;
        vs += s.inc.dv;
    }
    if (f > 0) {
        const TableStep s = table_step(xs, vs);
        if (s.status == TableStep::off_curve) return s;
        any = any || s.status == TableStep::ok;
        xs += vs * f * dt + s.inc.dx * f * f;
        vs += s.inc.dv * f;
    }
    if (!any) return {{}, TableStep::free_motion};
    return {{vs - v, xs - x - v * h}, TableStep::ok};
}

TableStep MotionLookup::from_family(double x, double v, double& v_imp) const {
    const table::MotionTable& t = *t_;
    if (x <= 0 || x > t.x_max || std::abs(v) > t.v_max)
        ++outside_;
    else
        ++from_curve_;
    return tracking_ ? family_->step_tracked(x, v, t.dt, v_imp)
                     : family_->step_at(x, v, t.dt, v_imp);
}

// table_step with the impact speed kept (track_impact) and the family as
// the fallback; the grids are dimensional and serve any law as they are.
TableStep MotionLookup::speed_table_step(double x, double v, double& v_imp) const {
    const double h = t_->dt;
    if (!track_impact(x, v, h, family_->k_over_m(), family_->alpha(), v_imp))
        return {{}, TableStep::free_motion};
    if (x <= 0) {
        if (v > t_->v_max) return from_family(x, v, v_imp);
        return {index_->onset().interpolate(1 + x / (v * h), v), TableStep::ok};
    }
    if (index_->inside(x, v)) {
        const table::GridCell c = index_->contact_cell(x, v);
        if (index_->covered(c)) return {index_->contact().interpolate(c), TableStep::ok};
    }
    return from_family(x, v, v_imp);
}

TableStep MotionLookup::speed_repeated(double x, double v, long n, double f, double h,
                                       double& v_imp) const {
    const double dt = t_->dt;
    double xs = x, vs = v;
    bool any = false;
    for (long k = 0; k < n; ++k) {
        const TableStep s = speed_table_step(xs, vs, v_imp);
        if (s.status == TableStep::off_curve || s.status == TableStep::off_family) return s;
        any = any || s.status == TableStep::ok;
        xs += vs * dt + s.inc.dx;
        vs += s.inc.dv;
    }
    if (f > 0) {
        const TableStep s = speed_table_step(xs, vs, v_imp);
        if (s.status == TableStep::off_curve || s.status == TableStep::off_family) return s;
        any = any || s.status == TableStep::ok;
        xs += vs * f * dt + s.inc.dx * f * f;
        vs += s.inc.dv * f;
    }
    if (!any) return {{}, TableStep::free_motion};
    return {{vs - v, xs - x - v * h}, TableStep::ok};
}

} // namespace demlab::dem
