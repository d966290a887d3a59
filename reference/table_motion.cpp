// The 2-D "new motion table" (Zhang & Whiten 1998, section 5): one-step
// increments on an overlap x rate grid, and on an onset grid (fraction of
// the step in contact x rate), refined until the measured interpolation
// error meets the requested accuracy.
//
// Refinement: a grid with cx 2^lx x cv 2^lv cells is checked against the
// grid with twice as many cells along each axis, whose new nodes are the
// old cells' edge midpoints and centres; the integrated values there are
// compared with the bicubic interpolant of the coarse grid (the one dem/
// uses). The axis whose midpoints miss is halved, and the check repeats.
// Values are cached by position, so every node is integrated once.
#include "common/errors.hpp"
#include "common/table_index.hpp"
#include "reference/table_builder.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <unordered_map>

namespace demlab::reference {

namespace {

using table::Grid;
using table::MotionTable;

/// Step results on a dyadic family of grids, u in [0, 1] x [vlo, vhi]:
/// node (i, j) of level (lx, lv) is (u = i / (cx 2^lx), vlo + ...), at the
/// overlap x = xscale u^xpower (Grid). Cached by position, so refinement
/// reuses every node computed.
class DyadicGrid {
public:
    using Fn = std::function<StepResult(double, double)>;
    /// vpower != 1: the rate axis is w in [0, 1], v = vhi w^vpower (vlo must be 0).
    DyadicGrid(double xscale, double xpower, int cx, double vlo, double vhi, int cv, Fn f,
               double vpower = 1)
        : xscale_(xscale), xpower_(xpower), vlo_(vlo), vhi_(vhi), vpower_(vpower), cx_(cx), cv_(cv),
          f_(std::move(f)) {}

    int nx(int lx) const { return (cx_ << lx) + 1; }
    int nv(int lv) const { return (cv_ << lv) + 1; }
    double u(int lx, int i) const { return static_cast<double>(i) / (cx_ << lx); }
    double x(int lx, int i) const { return xscale_ * std::pow(u(lx, i), xpower_); }
    double w(int lv, int j) const {
        const double r = static_cast<double>(j) / (cv_ << lv);
        return vpower_ == 1 ? vlo_ + (vhi_ - vlo_) * r : r;
    }
    double v(int lv, int j) const {
        return vpower_ == 1 ? w(lv, j) : vhi_ * std::pow(w(lv, j), vpower_);
    }
    long nodes(int lx, int lv) const { return static_cast<long>(nx(lx)) * nv(lv); }

    StepResult at(int lx, int i, int lv, int j) {
        const std::uint64_t key = (static_cast<std::uint64_t>(i) << (top - lx)) << 32 |
                                  (static_cast<std::uint64_t>(j) << (top - lv));
        auto it = cache_.find(key);
        if (it != cache_.end()) return it->second;
        const StepResult r = f_(x(lx, i), v(lv, j));
        cache_.emplace(key, r);
        return r;
    }

    Grid grid(int lx, int lv) {
        Grid g;
        g.x = {0.0, 1.0 / (cx_ << lx), nx(lx)};
        g.v = vpower_ == 1 ? table::Axis{vlo_, (vhi_ - vlo_) / (cv_ << lv), nv(lv)}
                           : table::Axis{0.0, 1.0 / (cv_ << lv), nv(lv)};
        g.x_scale = xscale_;
        g.x_power = xpower_;
        g.v_scale = vpower_ == 1 ? 1.0 : vhi_;
        g.v_power = vpower_;
        g.dv.resize(static_cast<std::size_t>(nodes(lx, lv)));
        g.dx.resize(g.dv.size());
        for (int j = 0; j < g.v.n; ++j)
            for (int i = 0; i < g.x.n; ++i) {
                const Increment r = at(lx, i, lv, j).inc;
                g.dv[g.index(i, j)] = r.dv;
                g.dx[g.index(i, j)] = r.dx;
            }
        return g;
    }

private:
    static constexpr int top = 24; // finest level the keys can hold
    double xscale_, xpower_, vlo_, vhi_, vpower_;
    int cx_, cv_;
    Fn f_;
    std::unordered_map<std::uint64_t, StepResult> cache_;
};

struct Check {
    double along_x = 0, along_v = 0, centre = 0; // relative errors by node kind
    double err_dv = 0, err_dx = 0;               // absolute
    long skipped = 0;                            // check nodes the curve steps instead
    double max() const { return std::max({along_x, along_v, centre}); }
};

/// The grid of level (lx, lv) as the stepper will see it (x_sep per row).
using Assemble = std::function<MotionTable(int lx, int lv)>;

/// Interpolation error of level (lx, lv) at the new nodes of (lx+1, lv+1),
/// relative to the scales, over the states the grid serves.
Check check(DyadicGrid& d, const MotionTable& t, const Grid& g, int lx, int lv, double sdv,
            double sdx, bool strip) {
    Check c;
    for (int J = 0; J < d.nv(lv + 1); ++J)
        for (int I = 0; I < d.nx(lx + 1); ++I) {
            if (I % 2 == 0 && J % 2 == 0) continue;
            const double x = d.x(lx + 1, I), v = d.v(lv + 1, J);
            if (strip && !table::table_covers(t, x, v)) {
                ++c.skipped;
                continue;
            }
            const Increment exact = d.at(lx + 1, I, lv + 1, J).inc;
            const Increment r = table::interpolate(g, x, v);
            const double ev = std::abs(r.dv - exact.dv), ex = std::abs(r.dx - exact.dx);
            c.err_dv = std::max(c.err_dv, ev);
            c.err_dx = std::max(c.err_dx, ex);
            const double e = std::max(ev / sdv, ex / sdx);
            double& slot = I % 2 && J % 2 ? c.centre : (I % 2 ? c.along_x : c.along_v);
            slot = std::max(slot, e);
        }
    return c;
}

struct Refined {
    MotionTable table; // grid (and x_sep) of the accepted level
    Check check;
    double scale_dv, scale_dx; // the scales the check used
};

std::pair<double, double> grid_scales(DyadicGrid& d, int lx, int lv) {
    double sdv = 0, sdx = 0;
    for (int j = 0; j < d.nv(lv); ++j)
        for (int i = 0; i < d.nx(lx); ++i) {
            const Increment r = d.at(lx, i, lv, j).inc;
            sdv = std::max(sdv, std::abs(r.dv));
            sdx = std::max(sdx, std::abs(r.dx));
        }
    return {sdv, sdx};
}

/// Refines until the check meets `target` or the next check would exceed
/// max_nodes. fixed: check the level-0 grid only. scale_from: scales to use
/// (0: this grid's own, from its check nodes).
Refined refine(DyadicGrid& d, const Assemble& assemble, bool strip, double target, long max_nodes,
               bool fixed, std::pair<double, double> scale_from) {
    int lx = 0, lv = 0;
    for (;;) {
        const auto [sdv, sdx] = scale_from.first > 0 ? scale_from : grid_scales(d, lx + 1, lv + 1);
        MotionTable t = assemble(lx, lv);
        const Check c = check(d, t, t.contact, lx, lv, sdv, sdx, strip);
        if (fixed || c.max() <= target) return {std::move(t), c, sdv, sdx};
        const double tt = target / std::sqrt(2.0);
        int nlx = lx + (c.along_x > tt || (c.centre > target && c.along_x >= c.along_v));
        int nlv = lv + (c.along_v > tt || (c.centre > target && c.along_v > c.along_x));
        if (nlx == lx && nlv == lv) ++nlx, ++nlv;
        if (d.nodes(nlx + 1, nlv + 1) > max_nodes) return {std::move(t), c, sdv, sdx};
        lx = nlx, lv = nlv;
    }
}

[[noreturn]] void too_long(const MotionSpec& s, double x, double v) {
    throw InputError(fmt::format(
        "table step dt = {} s is too long for a motion table of law '{}' (m_eff = {} kg): a "
        "contact from overlap {} m, rate {} m/s ends within one step, which the 2-D table does "
        "not cover; use a step below about half the contact duration, or --method table-curve",
        s.dt, law_name(s.law), s.m_eff, x, v));
}

} // namespace

table::MotionTable build_motion_table(const MotionSpec& s) {
    const auto start = std::chrono::steady_clock::now();
    if (!(s.dt > 0) || !std::isfinite(s.dt))
        throw InputError(fmt::format("table step dt = {}: expected > 0", s.dt));
    if (!(s.v_max > 0) || !std::isfinite(s.v_max))
        throw InputError(fmt::format("table v_max = {}: expected > 0", s.v_max));
    if (!(s.accuracy > 0))
        throw InputError(fmt::format("table accuracy = {}: expected > 0", s.accuracy));
    const table::Normalisation n = table::normalise_family(s.law, s.m_eff);
    table::MotionTable t;
    t.id = table::identify(s.law, s.m_eff);
    t.dt = s.dt;
    t.v_max = s.v_max;
    t.requested_accuracy = s.accuracy;
    if (n.speed_free()) {
        t.curve = build_curve(s.law, s.m_eff);
    } else {
        t.family = build_curve_family(s.law, s.m_eff, 2 * s.v_max, s.lambda_nodes);
        t.curve = t.family.curves.back();
    }
    const double alpha = n.form.alpha;
    t.x_max = s.x_max > 0 ? s.x_max
                          : n.length(1.1 * s.v_max) * std::pow((alpha + 1) / 2, 1 / (alpha + 1));
    // Largest force per mass over the grid, for the integrator's absolute tolerance.
    const double f_max = std::visit(
        [&](const auto& l) { return std::abs(l.force(t.x_max, s.v_max, s.m_eff)) / s.m_eff; },
        s.law);
    // Integration error well below the interpolation error asked for.
    const double rtol = s.rtol > 0 ? s.rtol : std::clamp(1e-3 * s.accuracy, 1e-13, 1e-9);
    StepIntegrator step(s.law, s.m_eff, rtol, std::min(f_max * s.dt, s.v_max));

    const bool fixed = s.grid_dx > 0 || s.grid_dv > 0;
    if (fixed) { // the node count, before it is cast to int
        const double nx = s.grid_dx > 0 ? std::ceil(t.x_max / s.grid_dx) + 1 : 9;
        const double nv = s.grid_dv > 0 ? std::ceil(2 * s.v_max / s.grid_dv) + 1 : 17;
        if (!(nx * nv <= static_cast<double>(s.max_nodes)))
            throw InputError(fmt::format(
                "fixed grid spacing dx = {} m, dv = {} m/s needs {:.3g} x {:.3g} nodes for x <= "
                "{} m, |v| <= {} m/s, more than the cap of {}",
                s.grid_dx, s.grid_dv, nx, nv, t.x_max, s.v_max, s.max_nodes));
    }
    const int cx =
        s.grid_dx > 0 ? std::max(3, static_cast<int>(std::ceil(t.x_max / s.grid_dx))) : 8;
    const int cv =
        s.grid_dv > 0 ? std::max(3, static_cast<int>(std::ceil(2 * s.v_max / s.grid_dv))) : 16;
    if (s.grid_dx > 0) t.x_max = cx * s.grid_dx;
    // Fixed spacing (the paper's grid) is uniform in x; refined grids are
    // uniform in u = (x/x_max)^(1/d) (table_file.hpp, Grid).
    const double d = fixed ? 1.0 : table::singular_power(alpha, n.form.beta, n.form.lambda > 0);
    DyadicGrid contact(t.x_max, d, cx, -s.v_max, s.v_max, cv, [&](double x, double v) {
        const StepResult r = step.step(x, v, s.dt);
        if (r.ended && v >= 0) too_long(s, x, v);
        return r;
    });
    // Edge of the separation strip on rate row v: the overlap below which the
    // contact ends within the step (bisection on "ended", monotonic in x).
    std::unordered_map<double, double> edges;
    auto edge = [&](double v) {
        if (v >= 0) return 0.0;
        auto it = edges.find(v);
        if (it != edges.end()) return it->second;
        double lo = 0, hi = t.x_max;
        if (step.step(hi, v, s.dt).ended) {
            hi = t.x_max * 2; // the whole row separates within a step
        } else {
            for (int k = 0; k < 48; ++k) {
                const double mid = 0.5 * (lo + hi);
                (step.step(mid, v, s.dt).ended ? lo : hi) = mid;
            }
        }
        edges.emplace(v, hi);
        return hi;
    };
    auto assemble = [&](int lx, int lv) {
        MotionTable m;
        m.contact = contact.grid(lx, lv);
        m.margin = 2;
        for (int j = 0; j < m.contact.v.n; ++j)
            m.x_sep.push_back(edge(m.contact.v.at(j)));
        return m;
    };
    Refined rc = refine(contact, assemble, true, s.accuracy, s.max_nodes, fixed, {0.0, 0.0});
    t.contact = std::move(rc.table.contact);
    t.x_sep = std::move(rc.table.x_sep);
    t.margin = rc.table.margin;
    const double scale_dv = rc.scale_dv, scale_dx = rc.scale_dx;

    // At least 3 cells (4 nodes) on each axis: the Catmull-Rom stencil
    // reads 4 nodes (a coarse fixed grid can give 2 cells, and the stencil
    // would read past the array).
    DyadicGrid onset(
        1.0, d, 4, 0, s.v_max, fixed ? std::max(3, cv / 2 + 1) : 8,
        [&](double sigma, double v) {
            const double x = -(1 - sigma) * v * s.dt;
            const StepResult r = step.step(x, v, s.dt);
            if (r.ended) too_long(s, x, v);
            return r;
        },
        d);
    auto assemble_onset = [&](int lx, int lv) {
        MotionTable m;
        m.contact = onset.grid(lx, lv);
        return m;
    };
    Refined ro =
        refine(onset, assemble_onset, false, s.accuracy, s.max_nodes, fixed, {scale_dv, scale_dx});
    t.onset = std::move(ro.table.contact);
    t.scale_dv = scale_dv;
    t.scale_dx = scale_dx;
    t.err_dv = std::max(rc.check.err_dv, ro.check.err_dv);
    t.err_dx = std::max(rc.check.err_dx, ro.check.err_dx);
    t.integrations = step.integrations();
    t.build_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    table::index_table(t);
    return t;
}

} // namespace demlab::reference
