// Rolling resistance in the hybrid model (hybrid.hpp): the dt -> 0 limit of
// the engine's rolling torque (dem/granular_friction.hpp, `rolling`: on a a
// torque of magnitude rolling_mu R* Fn against the relative angular
// velocity w = w_a - w_b with its twist about n removed, w_t, capped at what
// stops w_t within the step; b takes minus it). Per contact with
// rolling_mu > 0, L = rolling_mu R* Fn:
//   rolling  M = -L w_t/|w_t|   while |w_t| > 0
//   stuck    w_t = 0, held by the torque M needed (|M| <= L)
// The engine's cap is the stuck mode's fixed-step form: below the limit its
// torque is |w_t|/(q dt), which keeps |w_t| at O(dt), so as dt -> 0 w_t is
// held at 0 by whatever torque that takes. Holding w_t = P w (P = 1 - n n)
// at 0 while n turns: d/dt (P w) = P w' - (dn/dt n + n dn/dt) w, and with
// P w = 0, w = wn n, this is P w' - wn dn/dt (dn/dt . n = 0): the stuck
// contacts' torques M_k (in their tangent planes) solve
//   P_k (alpha_a - alpha_b) = wn_k dn_k/dt,   alpha_c = (torques on c)/I_c,
// a linear system over the stuck contacts that share moving bodies (walls
// and fixed bodies have 1/I = 0). Where it is singular (redundant
// constraints: two spheres stuck on a floor and to each other leave one
// common twist free, so their six equations have rank 5) the torques are
// not unique; the choice is the least sum q_k |M_k|^2 (q_k the pair's summed
// 1/I), the engine's: its torques are -P_k w/(q_k dt), so they lie in the
// range of D^-1 J (D = diag q, J the constraints), which is the D-weighted
// least-norm solution of the equations they balance.
//
// Rolling -> stuck is |w_t| reaching 0, in 3-D without a sign change (as
// the dashpot's slip, hybrid_friction.cpp): the root is w_t . re -
// roll_stop, re the direction the rolling began along, roll_stop =
// stick_speed / R* (a stated smoothing; a step that passes the stop still
// changes its sign). Stuck -> rolling is L - |M| + guard falling through 0
// (guard 1e-13 of the contact's torque scale); the rolling then starts
// from w_t = 0 along re = -M/|M| (where w_t goes when the torque is
// capped), its stop root armed only once w_t . re passes 2 roll_stop, or
// back to stuck if it falls below -roll_stop (the torque then exceeds the
// need: a contact at its limit whose w_t the others hold at 0 stays rolling
// with its torque at the limit). Near w_t = 0 the direction w_t/|w_t| is
// stiff (rate L q/|w_t|): the torque is along w_t + roll_blend re, the
// blend at 1e-3 of the contact's half period times L q (a stated
// smoothing: exact while w_t is along re, the direction off by at most
// roll_blend/|w_t| else). At every restart the stuck contacts' w_t is
// projected to 0 by the least-norm impulse (CVODE's integration of the
// constraint's derivative drifts), stuck contacts whose needed torque is at
// the limit are released (together: ties of a symmetric scene), and the
// rotational energy the projection changes is added to W_t, the tangential
// work, which holds the rolling torques' work too (M . w_t, 0 while
// stuck). Derivation and measurements: docs/many-reference.md, "Rolling
// resistance".
#include "reference/hybrid.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

namespace demlab::reference::detail {

namespace {
Vec3 cross(const Vec3& a, const Vec3& b) {
    return {a.y() * b.z() - a.z() * b.y(), a.z() * b.x() - a.x() * b.z(),
            a.x() * b.y() - a.y() * b.x()};
}
// A unit vector normal to n (n a unit vector).
Vec3 across(const Vec3& n) {
    const Vec3 axis = std::abs(n.x()) <= std::abs(n.y()) && std::abs(n.x()) <= std::abs(n.z())
                          ? Vec3::UnitX()
                      : std::abs(n.y()) <= std::abs(n.z()) ? Vec3::UnitY()
                                                           : Vec3::UnitZ();
    const Vec3 t = cross(n, axis);
    return t / t.norm();
}
int find(std::vector<int>& up, int i) {
    while (up[i] != i)
        i = up[i] = up[up[i]];
    return i;
}
} // namespace

Model::Rolling Model::rolling_state(int pair, const Tangent& t, const double* y) const {
    const Pair& p = pairs[pair];
    Rolling r;
    Vec3 w = spin(y, p.a);
    if (!p.wall) w -= spin(y, p.b);
    r.wn = w.dot(t.k.n);
    r.wt = w - r.wn * t.k.n;
    r.limit = p.fr.rolling_mu * p.r_eff * t.Fn;
    return r;
}

void Model::stuck_groups() {
    stuck_.clear();
    stuck_dirty_ = false;
    std::vector<int> up(static_cast<std::size_t>(nb_));
    std::iota(up.begin(), up.end(), 0);
    auto moving_b = [&](const Pair& p) { return !p.wall && inv_i_[p.b] > 0; };
    std::vector<int> stuck;
    for (int i : rolling_pairs_) {
        const Pair& p = pairs[i];
        if (p.mode != Mode::contact || p.roll != Roll::stuck) continue;
        stuck.push_back(i);
        if (inv_i_[p.a] > 0 && moving_b(p)) up[find(up, p.a)] = find(up, p.b);
    }
    std::vector<int> slot(static_cast<std::size_t>(nb_), -1);
    for (int i : stuck) {
        const Pair& p = pairs[i];
        const int root = find(up, inv_i_[p.a] > 0 ? p.a : p.b);
        if (slot[root] < 0) {
            slot[root] = static_cast<int>(stuck_.size());
            stuck_.emplace_back();
        }
        stuck_[slot[root]].push_back(i);
    }
}

void Model::stuck_solve(const std::vector<int>& group, const std::vector<Vec3>& n,
                        const std::vector<Vec3>& b, std::vector<Vec3>& M) const {
    const std::size_t K = group.size();
    M.resize(K);
    if (K == 1) { // P (M/I_a + M/I_b) = q M = b
        M[0] = b[0] / pairs[group[0]].q;
        return;
    }
    // In each contact's tangent basis (t1, t2), scaled by sqrt(q): G nu = c
    // with G's diagonal blocks the identity; the least |nu| is the least sum
    // q |M|^2. G_kj = A_kj t_k . t_j / sqrt(q_k q_j), A_kj = sum over the
    // moving bodies c of both of sign_k(c) sign_j(c) / I_c.
    std::vector<Vec3> t1(K), t2(K);
    std::vector<double> sq(K);
    for (std::size_t k = 0; k < K; ++k) {
        t1[k] = across(n[k]);
        t2[k] = cross(n[k], t1[k]);
        sq[k] = std::sqrt(pairs[group[k]].q);
    }
    auto sign = [&](const Pair& p, int c) {
        return c == p.a ? 1.0 : !p.wall && c == p.b ? -1.0 : 0.0;
    };
    const Eigen::Index N = static_cast<Eigen::Index>(2 * K);
    Eigen::MatrixXd G = Eigen::MatrixXd::Zero(N, N);
    Eigen::VectorXd c(N);
    for (std::size_t k = 0; k < K; ++k) {
        const Pair& pk = pairs[group[k]];
        c[2 * k] = t1[k].dot(b[k]) / sq[k];
        c[2 * k + 1] = t2[k].dot(b[k]) / sq[k];
        for (std::size_t j = 0; j < K; ++j) {
            const Pair& pj = pairs[group[j]];
            double A = sign(pj, pk.a) * inv_i_[pk.a];
            if (!pk.wall) A -= sign(pj, pk.b) * inv_i_[pk.b];
            if (A == 0) continue;
            A /= sq[k] * sq[j];
            G(2 * k, 2 * j) = A * t1[k].dot(t1[j]);
            G(2 * k, 2 * j + 1) = A * t1[k].dot(t2[j]);
            G(2 * k + 1, 2 * j) = A * t2[k].dot(t1[j]);
            G(2 * k + 1, 2 * j + 1) = A * t2[k].dot(t2[j]);
        }
    }
    // The least-norm solution through the eigenvectors of G (symmetric,
    // positive semi-definite): the directions of eigenvalues below 1e-10 of
    // the largest are the redundant combinations, left out.
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(G);
    const Eigen::VectorXd& lam = es.eigenvalues();
    const double floor = 1e-10 * std::max(lam[N - 1], 0.0);
    Eigen::VectorXd nu = Eigen::VectorXd::Zero(N);
    for (Eigen::Index e = 0; e < N; ++e)
        if (lam[e] > floor)
            nu += (es.eigenvectors().col(e).dot(c) / lam[e]) * es.eigenvectors().col(e);
    for (std::size_t k = 0; k < K; ++k)
        M[k] = (nu[2 * k] * t1[k] + nu[2 * k + 1] * t2[k]) / sq[k];
}

void Model::rolling_rhs(const double* y, double* yd) {
    if (stuck_dirty_) stuck_groups();
    auto apply = [&](const Pair& p, const Vec3& M) {
        for (int k = 0; k < 3; ++k)
            yd[ow() + 3 * p.a + k] += M[k] * inv_i_[p.a];
        if (!p.wall)
            for (int k = 0; k < 3; ++k)
                yd[ow() + 3 * p.b + k] -= M[k] * inv_i_[p.b];
    };
    for (int i : rolling_pairs_) {
        roll_m_[i] = Vec3::Zero();
        const Pair& p = pairs[i];
        if (p.mode != Mode::contact || p.roll != Roll::rolling) continue;
        const Tangent t = tangent(i, y);
        const Rolling r = rolling_state(i, t, y);
        const Vec3 re = p.re - p.re.dot(t.k.n) * t.k.n; // carried into the tangent plane
        const Vec3 d = r.wt + p.roll_blend * re;
        const double len = d.norm();
        const Vec3 M = -r.limit * (len > 0 ? Vec3(d / len) : re);
        roll_m_[i] = M;
        apply(p, M);
        yd[oe() + 1] += M.dot(r.wt); // (M . n = 0: the power on the bodies)
    }
    // The stuck groups after every other torque: their alpha's are the rest.
    std::vector<Vec3> n, b, M, wt;
    for (const std::vector<int>& group : stuck_) {
        n.clear(), b.clear(), wt.clear();
        for (int i : group) {
            const Pair& p = pairs[i];
            const Tangent t = tangent(i, y);
            const Rolling r = rolling_state(i, t, y);
            Vec3 alpha = load3(yd + ow() + 3 * p.a);
            if (!p.wall) alpha -= load3(yd + ow() + 3 * p.b);
            n.push_back(t.k.n);
            b.push_back(r.wn * t.ndot - (alpha - alpha.dot(t.k.n) * t.k.n));
            wt.push_back(r.wt);
        }
        stuck_solve(group, n, b, M);
        for (std::size_t k = 0; k < group.size(); ++k) {
            roll_m_[group[k]] = M[k];
            apply(pairs[group[k]], M[k]);
            yd[oe() + 1] += M[k].dot(wt[k]);
        }
    }
}

void Model::rolling_roots(const double* y, double* g) {
    for (std::size_t i = 0; i < pairs.size(); ++i)
        g[i] = 1.0;
    bool stuck = false; // a stuck root needs the torques of a right-hand side
    for (int i : rolling_pairs_)
        stuck = stuck || (pairs[i].mode == Mode::contact && pairs[i].roll == Roll::stuck);
    if (stuck) {
        scratch_.resize(static_cast<std::size_t>(size()));
        rhs(y, scratch_.data());
    }
    for (int i : rolling_pairs_) {
        const Pair& p = pairs[i];
        if (p.mode != Mode::contact || p.roll == Roll::none) continue;
        const Tangent t = tangent(i, y);
        const Rolling r = rolling_state(i, t, y);
        const double along = r.wt.dot(p.re), rs = p.roll_stop;
        // rolling: its stop (falling); started from stuck and not yet armed,
        // w_t . re leaving [-rs, 2 rs] either way (rising)
        g[i] = p.roll == Roll::stuck ? r.limit - roll_m_[i].norm() + p.guard_torque
               : p.roll_armed        ? along - rs
                                     : (along - 2 * rs) * (along + rs) / rs;
    }
}

void Model::roll_onset(int pair, const double* y) {
    Pair& p = pairs[pair];
    stuck_dirty_ = true;
    p.roll = Roll::none;
    if (!p.fr.active() || !(p.fr.rolling_mu > 0) || !(p.q > 0)) return;
    // the contact's scales at a tenth of its overlap scale (as the guards
    // of hybrid_friction.cpp): its force, and the half period of the
    // linearised contact there, tc = pi sqrt(m x / F)
    const double x = p.overlap_scale > 0 ? p.overlap_scale / 10 : p.R;
    const double F = std::visit([&](const auto& l) { return std::abs(l.elastic(x)); }, laws_[pair]);
    const double tc = F > 0 ? std::numbers::pi * std::sqrt(p.m * x / F) : 0.0;
    p.guard_torque = 1e-13 * p.fr.rolling_mu * p.r_eff * F;
    p.roll_stop = stick_speed / p.r_eff;
    // The blend: the rate at which the torque scale L turns w_t (L q) over
    // 1e-3 tc, so that the direction's stiffness L q / |w_t + blend re| is at
    // most 1e3 / tc; at least 10 roll_stop.
    p.roll_blend = std::max(10 * p.roll_stop, p.fr.rolling_mu * p.r_eff * F * p.q * 1e-3 * tc);
    const Rolling r = rolling_state(pair, tangent(pair, y), y);
    const double len = r.wt.norm();
    if (len > p.roll_stop) {
        p.roll = Roll::rolling;
        p.roll_armed = true;
        p.re = r.wt / len;
    } else {
        p.roll = Roll::stuck; // roll_restart projects it and releases it if it cannot hold
    }
}

void Model::roll_drop(int pair) {
    pairs[pair].roll = Roll::none;
    stuck_dirty_ = true;
}

void Model::start_rolling(int pair, const Vec3& dir) {
    // from w_t = 0 (stuck): the torque along -dir at once (the blend), the
    // stop root not armed until w_t . dir has left 0 (roll_roots)
    Pair& p = pairs[pair];
    p.roll = Roll::rolling;
    p.re = dir;
    p.roll_armed = false;
    stuck_dirty_ = true;
}

bool Model::roll_switch(int pair, double* y) {
    Pair& p = pairs[pair];
    if (p.roll == Roll::rolling) {
        const Rolling r = rolling_state(pair, tangent(pair, y), y);
        const double along = r.wt.dot(p.re), len = r.wt.norm();
        if (!p.roll_armed) { // started from stuck: w_t . re left [-roll_stop, 2 roll_stop]
            if (along > 0) {
                p.roll_armed = true; // rolling on along re: its stop root armed
                return false;
            }
            p.roll = Roll::stuck; // turned back: the torque exceeds the need
            stuck_dirty_ = true;
            return true;
        }
        if (len > 2 * p.roll_stop) { // w_t turned away from re: renew it, roll on
            p.re = r.wt / len;
            return false;
        }
        p.roll = Roll::stuck; // roll_restart projects w_t to 0
        stuck_dirty_ = true;
        return true;
    }
    if (p.roll != Roll::stuck) return false;
    // the torque needed reached the limit: roll where the capped torque
    // turns w_t, along -M/|M|
    scratch_.resize(static_cast<std::size_t>(size()));
    rhs(y, scratch_.data());
    const double m = roll_m_[pair].norm();
    if (!(m > 0)) return false;
    start_rolling(pair, -roll_m_[pair] / m);
    return true;
}

int Model::roll_restart(double* y) {
    if (!rolling_) return 0;
    stuck_dirty_ = true;
    scratch_.resize(static_cast<std::size_t>(size()));
    int released = 0;
    // First the stuck contacts' w_t to 0 (those just stopped too): the
    // least-norm impulses of the same system (P_k (dw_a - dw_b) = -w_t,k);
    // a contact released below then starts from w_t = 0, inside its
    // unarmed root's band.
    stuck_groups();
    std::vector<Vec3> n, b, J;
    for (const std::vector<int>& group : stuck_) {
        n.clear(), b.clear();
        for (int i : group) {
            const Tangent t = tangent(i, y);
            n.push_back(t.k.n);
            b.push_back(-rolling_state(i, t, y).wt);
        }
        stuck_solve(group, n, b, J);
        std::vector<int> touched;
        for (int i : group) {
            touched.push_back(pairs[i].a);
            if (!pairs[i].wall) touched.push_back(pairs[i].b);
        }
        std::sort(touched.begin(), touched.end());
        touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
        double E0 = 0, E1 = 0;
        for (int c : touched)
            if (inv_i_[c] > 0) E0 += 0.5 * spin(y, c).squaredNorm() / inv_i_[c];
        for (std::size_t k = 0; k < group.size(); ++k) {
            const Pair& p = pairs[group[k]];
            for (int q = 0; q < 3; ++q) {
                y[ow() + 3 * p.a + q] += inv_i_[p.a] * J[k][q];
                if (!p.wall) y[ow() + 3 * p.b + q] -= inv_i_[p.b] * J[k][q];
            }
        }
        for (int c : touched)
            if (inv_i_[c] > 0) E1 += 0.5 * spin(y, c).squaredNorm() / inv_i_[c];
        y[oe() + 1] += E1 - E0;
    }
    // Release the stuck contacts whose needed torque is at the limit
    // (within their guard: ties at rounding level, as a symmetric scene's,
    // go together), all at once, until none is (a release changes the
    // others' torques).
    std::vector<int> out;
    for (std::size_t pass = 0; pass < rolling_pairs_.size(); ++pass) {
        rhs(y, scratch_.data());
        out.clear();
        for (int i : rolling_pairs_) {
            const Pair& p = pairs[i];
            if (p.mode != Mode::contact || p.roll != Roll::stuck) continue;
            const double m = roll_m_[i].norm();
            if (m > 0 && rolling_state(i, tangent(i, y), y).limit - m <= p.guard_torque)
                out.push_back(i);
        }
        if (out.empty()) break;
        const std::vector<Vec3> dirs = [&] {
            std::vector<Vec3> d;
            for (int i : out)
                d.push_back(-roll_m_[i] / roll_m_[i].norm());
            return d;
        }();
        for (std::size_t k = 0; k < out.size(); ++k) {
            start_rolling(out[k], dirs[k]);
        }
        released += static_cast<int>(out.size());
    }
    return released;
}

} // namespace demlab::reference::detail
