#include "reference/many_flight.hpp"

#include "common/errors.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

namespace demlab::reference::detail {

namespace {

// A touch within this fraction of R counts: the tests decide which
// components are integrated, and integrating one too many costs little.
constexpr double touch_margin = 1e-9;

struct Grid {
    std::array<int, 3> n{1, 1, 1};
    Vec3 lo = Vec3::Zero(), h = Vec3::Ones();
    int cell_of(const Vec3& p, int dim) const {
        int c = 0;
        for (int k = dim - 1; k >= 0; --k) {
            int q = static_cast<int>(std::floor((p[k] - lo[k]) / h[k]));
            q = std::clamp(q, 0, n[k] - 1);
            c = c * n[k] + q;
        }
        return c;
    }
};

} // namespace

Vec3 image_offset(const Scene& scene, const Candidate& c) {
    Vec3 o = Vec3::Zero();
    if (!scene.box) return o;
    for (int k = 0; k < 3; ++k)
        o[k] = c.shift[k] * (scene.box->max[k] - scene.box->min[k]);
    return o;
}

std::vector<Candidate> candidate_pairs(const Scene& scene, const std::vector<Vec3>& x,
                                       double skin) {
    const int nb = static_cast<int>(x.size()), dim = scene.dimension;
    std::vector<Candidate> out;
    if (nb < 2) return out;
    double rmax = 0;
    for (const Body& b : scene.bodies)
        rmax = std::max(rmax, b.radius);
    const double reach = 2 * rmax + skin;
    std::array<bool, 3> per{false, false, false};
    Vec3 lo = x[0], hi = x[0];
    for (const Vec3& p : x)
        lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    if (scene.box) {
        for (int k = 0; k < dim; ++k) {
            per[k] = scene.box->periodic[k];
            if (per[k]) lo[k] = scene.box->min[k], hi[k] = scene.box->max[k];
            if (per[k] && !(hi[k] - lo[k] > 2 * reach))
                throw InputError(fmt::format(
                    "{}: key 'periodic': axis {} of the box is {} m long, not longer than twice "
                    "the contact range 2 r_max + skin = {} m (the many-body reference needs one "
                    "image of each pair within reach)",
                    scene.source, "xyz"[k], hi[k] - lo[k], reach));
        }
    }
    Grid g;
    long cells = 1;
    for (int k = 0; k < dim; ++k) {
        const double L = std::max(hi[k] - lo[k], reach);
        g.n[k] = std::max(1, static_cast<int>(std::floor(L / reach)));
        g.lo[k] = lo[k];
        g.h[k] = per[k] ? (hi[k] - lo[k]) / g.n[k] : L / g.n[k];
        cells *= g.n[k];
    }
    // A sparse domain: coarser cells (a cell holds a few bodies at least).
    while (cells > 4L * nb + 64) {
        cells = 1;
        for (int k = 0; k < dim; ++k) {
            const double L = g.h[k] * g.n[k];
            g.n[k] = std::max(1, g.n[k] / 2);
            g.h[k] = L / g.n[k];
            cells *= g.n[k];
        }
    }
    // Counting sort of the bodies by cell.
    std::vector<int> cell(nb), start(cells + 1, 0), order(nb);
    for (int i = 0; i < nb; ++i)
        ++start[(cell[i] = g.cell_of(x[i], dim)) + 1];
    for (long c = 0; c < cells; ++c)
        start[c + 1] += start[c];
    {
        std::vector<int> fill(start.begin(), start.end() - 1);
        for (int i = 0; i < nb; ++i)
            order[fill[cell[i]]++] = i;
    }
    Vec3 L = Vec3::Zero();
    if (scene.box) L = scene.box->max - scene.box->min;
    std::vector<int> near;
    for (int i = 0; i < nb; ++i) {
        // The distinct cells around i's (periodic axes wrap; an axis of one or
        // two cells lists each once).
        std::array<int, 3> q{0, 0, 0};
        for (int c = cell[i], k = 0; k < dim; ++k)
            q[k] = c % g.n[k], c /= g.n[k];
        near.clear();
        const int oz = dim == 3 ? 1 : 0;
        for (int dz = -oz; dz <= oz; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    const int d[3] = {dx, dy, dz};
                    int c = 0;
                    bool ok = true;
                    for (int k = dim - 1; k >= 0 && ok; --k) {
                        int r = q[k] + d[k];
                        if (per[k])
                            r = (r % g.n[k] + g.n[k]) % g.n[k];
                        else if (r < 0 || r >= g.n[k])
                            ok = false;
                        c = c * g.n[k] + r;
                    }
                    if (ok && std::find(near.begin(), near.end(), c) == near.end())
                        near.push_back(c);
                }
        const Body& A = scene.bodies[i];
        for (int c : near)
            for (int s = start[c]; s < start[c + 1]; ++s) {
                const int j = order[s];
                if (j <= i) continue;
                const Body& B = scene.bodies[j];
                if (A.fixed() && B.fixed()) continue;
                Candidate cand{i, j, {0, 0, 0}};
                Vec3 d = x[j] - x[i];
                for (int k = 0; k < dim; ++k)
                    if (per[k]) {
                        const double m = -std::round(d[k] / L[k]);
                        cand.shift[k] = static_cast<std::int8_t>(m);
                        d[k] += m * L[k];
                    }
                const double R = A.radius + B.radius + skin;
                if (d.squaredNorm() < R * R) out.push_back(cand);
            }
    }
    std::sort(out.begin(), out.end(), [](const Candidate& a, const Candidate& b) {
        return a.i != b.i ? a.i < b.i : a.j < b.j;
    });
    return out;
}

bool pair_may_touch(const Vec3& d, const Vec3& dv, const Vec3& da, double R, double T) {
    const double Rt = R * (1 + touch_margin);
    if (da.squaredNorm() > 0) // a fixed body: bound the approach by speeds
        return d.norm() - dv.norm() * T - 0.5 * da.norm() * T * T <= Rt;
    const double vv = dv.squaredNorm();
    double t = vv > 0 ? -d.dot(dv) / vv : 0.0;
    t = std::clamp(t, 0.0, T);
    return (d + t * dv).norm() <= Rt;
}

bool wall_may_touch(double s, double vn, double an, double r, double T) {
    const double rt = r * (1 + touch_margin);
    auto at = [&](double t) { return s + vn * t + 0.5 * an * t * t; };
    double m = std::min(at(0), at(T));
    if (an != 0) {
        const double tv = -vn / an;
        if (tv > 0 && tv < T) m = std::min(m, at(tv));
    }
    return m <= rt;
}

} // namespace demlab::reference::detail
