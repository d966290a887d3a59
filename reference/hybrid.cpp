#include "reference/hybrid.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace demlab::reference::detail {

namespace {
constexpr double eps = std::numeric_limits<double>::epsilon();
} // namespace

Model::Model(const Scene& scene)
    : scene_(scene), dim_(scene.dimension), nb_(static_cast<int>(scene.bodies.size())),
      gravity_(scene.gravity) {
    for (const Body& b : scene.bodies) {
        inv_m_.push_back(b.fixed() ? 0.0 : 1.0 / b.mass);
        inv_i_.push_back(b.fixed() ? 0.0 : 1.0 / (0.4 * b.mass * b.radius * b.radius));
        moves_.push_back(b.fixed() ? 0 : 1);
        X_.push_back(b.x);
    }
    for (std::size_t i = 0; i < scene.contacts.size(); ++i) {
        const Contact& c = scene.contacts[i];
        Pair p;
        p.contact = static_cast<int>(i);
        p.a = c.a;
        p.b = c.b;
        p.wall = c.b_is_wall;
        const Body& A = scene.bodies[c.a];
        p.m = c.m_eff;
        p.end = end_rule(c.law);
        p.fr = c.friction;
        frictional_ = frictional_ || c.friction.active();
        if (c.friction.active() && c.friction.rolling_mu > 0) {
            rolling_ = true;
            rolling_pairs_.push_back(static_cast<int>(i));
        }
        p.r_eff = c.r_eff;
        if (p.wall) {
            const Wall& w = scene.walls[c.b];
            p.R = A.radius;
            p.wn = w.normal;
            p.wp = w.point;
            p.finite = std::isfinite(w.half_width);
            p.half_width = w.half_width;
            p.x0 = p.R - (A.x - w.point).dot(w.normal);
        } else {
            const Body& B = scene.bodies[c.b];
            p.R = A.radius + B.radius;
            p.D = A.x - B.x;
            p.Dn = p.D.norm();
            p.x0 = p.R - p.Dn;
        }
        p.q = inv_i_[c.a] + (p.wall ? 0.0 : inv_i_[c.b]);
        p.force_scale =
            p.R / std::visit([&](const auto& l) { return std::abs(l.elastic(p.R)); }, c.law);
        pairs.push_back(p);
        laws_.push_back(c.law);
        std::visit(
            [&](const auto& l) {
                auto& bucket = std::get<Bucket<std::decay_t<decltype(l)>>>(buckets_);
                slot_.push_back(static_cast<int>(bucket.pairs.size()));
                bucket.pairs.push_back(static_cast<int>(i));
                bucket.laws.push_back(l);
            },
            c.law);
    }
    if (rolling_) roll_m_.assign(pairs.size(), Vec3::Zero());
}

template <class F>
void Model::each(F&& f) const {
    std::apply(
        [&](const auto&... bucket) {
            auto run = [&](const auto& b) {
                for (std::size_t j = 0; j < b.pairs.size(); ++j)
                    f(b.pairs[j], pairs[b.pairs[j]], b.laws[j]);
            };
            (run(bucket), ...);
        },
        buckets_);
}

void Model::set_law(int pair, const Law& law) {
    laws_[pair] = law;
    std::visit(
        [&](const auto& l) {
            auto& bucket = std::get<Bucket<std::decay_t<decltype(l)>>>(buckets_);
            bucket.laws.at(slot_[pair]) = l;
        },
        law);
    Pair& p = pairs[pair];
    p.force_scale = p.R / std::visit([&](const auto& l) { return std::abs(l.elastic(p.R)); }, law);
}

void Model::initial_state(double* y) const {
    for (int i = 0; i < nb_; ++i) {
        const Body& b = scene_.bodies[i];
        for (int k = 0; k < dim_; ++k) {
            y[i * dim_ + k] = 0;
            y[(nb_ + i) * dim_ + k] = b.v[k];
        }
    }
    if (!frictional_) return;
    for (int i = 0; i < nb_; ++i)
        for (int k = 0; k < 3; ++k)
            y[ow() + 3 * i + k] = scene_.bodies[i].w[k];
    for (std::size_t i = 0; i < pairs.size(); ++i)
        for (int k = 0; k < 3; ++k)
            y[os() + 3 * static_cast<long>(i) + k] = pairs[i].s0[k];
    y[oe()] = y[oe() + 1] = 0;
}

namespace {
// |D + du| - |D| without cancellation: (2 D.du + du.du) / (|D + du| + |D|).
double distance_change(const Vec3& D, double Dn, const Vec3& du, double r) {
    const double s = r + Dn;
    return s > 0 ? (2 * D.dot(du) + du.squaredNorm()) / s : 0.0;
}
} // namespace

Kin Model::kin(const Pair& p, const double* y) const {
    const Vec3 ua = load(u(y, p.a));
    const Vec3 va = load(v(y, p.a));
    if (p.wall) return {p.x0 - ua.dot(p.wn), -va.dot(p.wn), p.wn};
    const Vec3 du = ua - load(u(y, p.b));
    const Vec3 d = p.D + du;
    const double r = d.norm();
    const Vec3 n = r > 0 ? Vec3(d / r) : Vec3(Vec3::UnitY());
    return {p.x0 - distance_change(p.D, p.Dn, du, r), -(va - load(v(y, p.b))).dot(n), n};
}

Kin Model::kinematics(int pair, const double* y) const {
    return kin(pairs[pair], y);
}

double Model::lateral(const Pair& p, const double* y, double* rate) const {
    Vec3 q = X_[p.a] + load(u(y, p.a)) - p.wp;
    q -= q.dot(p.wn) * p.wn;
    const double s = q.norm();
    if (rate) *rate = s > 0 ? q.dot(load(v(y, p.a))) / s : 0.0;
    return s;
}

int Model::rhs(const double* y, double* yd) {
    ++rhs_evals;
    const int nd = nb_ * dim_;
    for (int j = 0; j < nd; ++j)
        yd[j] = y[nd + j];
    for (int i = 0; i < nb_; ++i)
        for (int k = 0; k < dim_; ++k)
            yd[nd + i * dim_ + k] = moves_[i] ? gravity_[k] : 0.0;
    bool finite = true;
    each([&](int, const Pair& p, const auto& law) {
        if (p.mode != Mode::contact) return;
        const Kin c = kin(p, y);
        past_root += c.x < 0;
        ++force_evals;
        const double F = law.force(c.x, c.v, p.m);
        if (!std::isfinite(F)) {
            finite = false;
            failure = fmt::format("non-finite contact force {} at overlap {} m, rate {} m/s", F,
                                  c.x, c.v);
            return;
        }
        double* aa = yd + nd + p.a * dim_;
        for (int k = 0; k < dim_; ++k)
            aa[k] += F * inv_m_[p.a] * c.n[k];
        if (!p.wall) {
            double* ab = yd + nd + p.b * dim_;
            for (int k = 0; k < dim_; ++k)
                ab[k] -= F * inv_m_[p.b] * c.n[k];
        }
    });
    if (finite && frictional_) friction_rhs(y, yd);
    if (finite && rolling_) rolling_rhs(y, yd);
    return finite ? 0 : -1;
}

template <class L>
double Model::engagement(const Pair& p, const L& law, const double* y) const {
    const Kin c = kin(p, y);
    double e = c.x;
    if (p.end == EndRule::force) e = std::min(e, law.force(c.x, c.v, p.m) * p.force_scale);
    if (p.finite) e = std::min(e, p.half_width - lateral(p, y, nullptr));
    return e;
}

void Model::roots(const double* y, double* g) {
    each([&](int i, const Pair& p, const auto& law) {
        g[2 * i] = engagement(p, law, y) - p.guard;
        g[2 * i + 1] = p.arm == Arm::none ? 1.0 : kin(p, y).v - p.rate_guard;
    });
    if (frictional_) friction_roots(y, g + 2 * pairs.size());
    if (rolling_) rolling_roots(y, g + 4 * pairs.size());
}

int Model::guard_boundaries(const double* y) {
    // The rounding band is the one decide() uses (8 eps of the part's
    // length); 2x it puts the root function outside the band, so that the
    // state at its crossing is decided the new way.
    int n = 0;
    each([&](int i, const Pair& c, const auto& law) {
        Pair& p = pairs[i];
        const double e = engagement(c, law, y);
        const double tol = 8 * eps * (p.finite ? std::max(p.R, p.half_width) : p.R);
        const bool wrong_side = p.mode == Mode::free ? e >= 0 : e <= 0;
        // An overlap already moving to its side (a free pair separating, a
        // contact closing: the state just after a separation or an onset
        // root) leaves the band by itself: no guard, results unchanged.
        const Kin k = kin(c, y);
        const bool leaving = e == k.x && (p.mode == Mode::free ? k.v < 0 : k.v > 0);
        p.guard = std::abs(e) <= tol && wrong_side && !leaving
                      ? (p.mode == Mode::free ? 2 : -2) * tol
                      : 0.0;
        n += p.guard != 0;
    });
    return n;
}

int Model::guard_passed_approaches(const double* y, const double* yd) {
    // A free pair restarted at its closest approach has an overlap rate of
    // rounding noise (a dot product of speeds ~1 m/s), whose sign may flip
    // within CVODE's first step. Its rate root, waiting for + to -, then
    // fires again at a local time below the resolution of the absolute
    // time, and the restart there starts from the same state: an endless
    // loop (measured on granular_gas.toml, docs/many-reference.md). Offset
    // below 0, the root cannot fire for the approach being passed; a later
    // approach fires as before (its rate rises above 2x the noise).
    int n = 0;
    for (int i = 0; i < static_cast<int>(pairs.size()); ++i) {
        Pair& p = pairs[i];
        p.rate_guard = 0;
        if (p.mode != Mode::free || p.arm != Arm::closest) continue;
        const double speeds = load(v(y, p.a)).norm() + (p.wall ? 0.0 : load(v(y, p.b)).norm());
        const double tol = 8 * eps * speeds;
        if (std::abs(kin(p, y).v) <= tol && overlap_accel(i, y, yd) < 0) {
            p.rate_guard = 2 * tol;
            ++n;
        }
    }
    return n;
}

void Model::directions(int* dir) const {
    for (std::size_t i = 0; i < pairs.size(); ++i) {
        const Pair& p = pairs[i];
        dir[2 * i] = p.mode == Mode::contact ? -1 : 1;
        dir[2 * i + 1] = p.arm == Arm::min ? 1 : p.arm == Arm::none ? 0 : -1;
    }
    if (frictional_) friction_directions(dir + 2 * pairs.size());
    for (std::size_t i = 0; rolling_ && i < pairs.size(); ++i)
        dir[4 * pairs.size() + i] = pairs[i].roll == Roll::rolling && !pairs[i].roll_armed ? 1 : -1;
}

double Model::overlap_accel(int pair, const double* y, const double* yd) const {
    // Second derivative of the overlap: -n . (relative acceleration) minus
    // the centripetal part of a turning normal (body pairs only).
    const Pair& p = pairs[pair];
    if (p.wall) return -p.wn.dot(load(v(yd, p.a)));
    const Kin c = kin(p, y);
    const Vec3 dv = load(v(y, p.a)) - load(v(y, p.b));
    const Vec3 da = load(v(yd, p.a)) - load(v(yd, p.b));
    const double vn = dv.dot(c.n);
    return -c.n.dot(da) - (dv.squaredNorm() - vn * vn) / (p.R - c.x);
}

int Model::parts(int pair, const double* y, const double* yd, Part* out) const {
    const Pair& p = pairs[pair];
    const Kin c = kin(p, y);
    const double xdd = overlap_accel(pair, y, yd);
    int n = 0;
    const double tol = 8 * eps * p.R;
    out[n++] = {c.x, c.v, xdd, tol};
    if (p.end == EndRule::force) {
        std::visit(
            [&](const auto& l) {
                const double F = l.force(c.x, c.v, p.m);
                const double dF =
                    l.dforce_dx(c.x, c.v, p.m) * c.v + l.dforce_dv(c.x, c.v, p.m) * xdd;
                out[n++] = {F * p.force_scale, dF * p.force_scale, 0.0, tol};
            },
            laws_[pair]);
    }
    if (p.finite) {
        double rate = 0;
        const double s = lateral(p, y, &rate);
        out[n++] = {p.half_width - s, -rate, 0.0, 8 * eps * p.half_width};
    }
    return n;
}

Mode Model::decide(int pair, const double* y, const double* yd, bool* boundary) const {
    Part ps[3];
    const int n = parts(pair, y, yd, ps);
    bool on = true;
    *boundary = false;
    for (int j = 0; j < n; ++j) {
        const Part& q = ps[j];
        if (q.value < -q.tol) return Mode::free;
        if (q.value > q.tol) continue;
        *boundary = true;
        const double trend = q.rate != 0 ? q.rate : q.accel;
        if (!(trend > 0)) on = false;
    }
    return on ? Mode::contact : Mode::free;
}

double Model::since_crossing(int pair, const double* y, const double* yd) const {
    // The engagement is the smallest part; linearised, it crossed 0 at
    // value / rate before now (> 0 for a crossing in the past).
    Part ps[3];
    const int n = parts(pair, y, yd, ps);
    const Part* q = &ps[0];
    for (int j = 1; j < n; ++j)
        if (ps[j].value < q->value) q = &ps[j];
    return q->rate != 0 ? q->value / q->rate : std::numeric_limits<double>::quiet_NaN();
}

void Model::rebase(double* y) {
    for (Pair& p : pairs) {
        const Vec3 ua = load(u(y, p.a));
        if (p.wall) {
            p.x0 -= ua.dot(p.wn);
        } else {
            const Vec3 du = ua - load(u(y, p.b));
            p.x0 -= distance_change(p.D, p.Dn, du, (p.D + du).norm());
            p.D += du;
            p.Dn = p.D.norm();
        }
    }
    for (int i = 0; i < nb_; ++i) {
        X_[i] += load(u(y, i));
        for (int k = 0; k < dim_; ++k)
            y[i * dim_ + k] = 0;
    }
}

Vec3 Model::position(const double* y, int body) const {
    return X_[body] + load(u(y, body));
}
Vec3 Model::velocity(const double* y, int body) const {
    return load(v(y, body));
}

void Model::tolerance_scales(double* s) const {
    // Length of body i: the smallest contact radius it takes part in (its
    // own radius if none). Speed: the largest initial speed, or the speed
    // of a fall through the largest radius under gravity, whichever is
    // larger (1 m/s if both are 0).
    std::vector<double> len(nb_);
    double rmax = 0, vmax = 0;
    for (int i = 0; i < nb_; ++i) {
        len[i] = scene_.bodies[i].radius;
        vmax = std::max(vmax, scene_.bodies[i].v.norm());
    }
    for (const Pair& p : pairs) {
        const double L = p.mode == Mode::contact && p.overlap_scale > 0 ? p.overlap_scale : p.R;
        len[p.a] = std::min(len[p.a], L);
        if (!p.wall) len[p.b] = std::min(len[p.b], L);
        rmax = std::max(rmax, p.R);
    }
    double V = std::max(vmax, std::sqrt(gravity_.norm() * rmax));
    if (!(V > 0)) V = 1;
    for (int i = 0; i < nb_; ++i)
        for (int k = 0; k < dim_; ++k) {
            s[i * dim_ + k] = len[i];
            s[(nb_ + i) * dim_ + k] = V;
        }
    if (!frictional_) return;
    // Friction: a spin by speed_scale over the radius, a spring by its
    // pair's length (its overlap scale in contact), the works by the
    // kinetic energy of all bodies at speed_scale.
    double M = 0;
    for (int i = 0; i < nb_; ++i) {
        const Body& b = scene_.bodies[i];
        for (int k = 0; k < 3; ++k)
            s[ow() + 3 * i + k] = speed_scale / b.radius;
        if (!b.fixed()) M += b.mass;
    }
    for (std::size_t i = 0; i < pairs.size(); ++i) {
        const Pair& p = pairs[i];
        const double L = p.mode == Mode::contact && p.overlap_scale > 0 ? p.overlap_scale : p.R;
        for (int k = 0; k < 3; ++k)
            s[os() + 3 * static_cast<long>(i) + k] = L;
    }
    s[oe()] = s[oe() + 1] = M * speed_scale * speed_scale;
}

double Model::overlap_estimate(int pair, double speed) const {
    const Pair& p = pairs[pair];
    // Smallest x (bisection on a log scale, to 1%) with f(x) >= target,
    // f increasing; 0 when the target is 0 or not finite.
    auto solve = [&](auto f, double target) {
        if (!(target > 0) || !std::isfinite(target)) return 0.0;
        double lo = p.R, hi = p.R;
        for (int i = 0; i < 400 && f(lo) >= target; ++i)
            lo *= 0.5;
        for (int i = 0; i < 400 && f(hi) < target; ++i)
            hi *= 2;
        for (int i = 0; i < 60 && hi > 1.01 * lo; ++i) {
            const double mid = std::sqrt(lo * hi);
            (f(mid) >= target ? hi : lo) = mid;
        }
        return hi;
    };
    return std::visit(
        [&](const auto& l) {
            const double x_e =
                solve([&](double x) { return l.energy(x); }, 0.5 * p.m * speed * speed);
            const double x_s = solve([&](double x) { return l.elastic(x); }, p.m * gravity_.norm());
            // 10x: the tolerance needs the order of magnitude only, and a
            // damped law's maximum is below the elastic one; a tighter scale
            // costs more rhs evaluations (docs/reference-solver.md).
            const double x = std::min(10 * std::max(x_e, x_s), p.R);
            return x > 0 ? x : p.R;
        },
        laws_[pair]);
}

std::string Model::in_contact() const {
    std::string s;
    for (const Pair& p : pairs) {
        if (p.mode != Mode::contact) continue;
        if (!s.empty()) s += ", ";
        s += scene_.pair_name(p.key());
    }
    return s;
}

} // namespace demlab::reference::detail
