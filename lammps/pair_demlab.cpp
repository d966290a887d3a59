// pair_style demlab (pair_demlab.hpp).
#include "lammps/pair_demlab.hpp"

#include "common/errors.hpp"
#include "common/law_registry.hpp"
#include "dem/granular_forces.hpp"
#include "lammps/pair_law.hpp"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "neigh_list.h"
#include "neighbor.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <string>

namespace demlab::lammps {

using namespace LAMMPS_NS;

PairDemlab::PairDemlab(LAMMPS* lmp) : Pair(lmp) {
    single_enable = 0;
    restartinfo = 0;
    one_coeff = 0;
    manybody_flag = 0;
}

PairDemlab::~PairDemlab() {
    if (allocated) {
        memory->destroy(setflag);
        memory->destroy(cutsq);
    }
}

std::size_t PairDemlab::index(int i, int j) const {
    return static_cast<std::size_t>(i) * static_cast<std::size_t>(atom->ntypes + 1) +
           static_cast<std::size_t>(j);
}

void PairDemlab::allocate() {
    allocated = 1;
    const int n = atom->ntypes;
    memory->create(setflag, n + 1, n + 1, "pair:setflag");
    memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
    for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j)
            setflag[i][j] = 0, cutsq[i][j] = 0;
    laws_.assign(static_cast<std::size_t>((n + 1) * (n + 1)), Law{});
}

void PairDemlab::settings(int narg, char** arg) {
    if (narg != 0)
        error->all(FLERR, fmt::format("pair_style demlab takes no arguments (got '{}'): the law "
                                      "of each type pair is given by pair_coeff",
                                      arg[0]));
}

void PairDemlab::coeff(int narg, char** arg) {
    if (narg < 3)
        error->all(FLERR, std::string("pair_style demlab: pair_coeff expects I J LAW [PARAM "
                                      "VALUE]... (e.g. pair_coeff * * hertz k 1e9)"));
    if (!allocated) allocate();
    int ilo = 0, ihi = 0, jlo = 0, jhi = 0;
    utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
    utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);
    const std::vector<std::string> words(arg + 2, arg + narg);
    if (table_word(words) < words.size()) {
        coeff_table(ilo, ihi, jlo, jhi, words,
                    fmt::format("pair_style demlab: pair_coeff {} {}", arg[0], arg[1]));
        return;
    }
    force_pairs_ = true;
    PairLaw pl;
    try {
        pl = parse_pair_law(words);
    } catch (const std::exception& e) {
        error->all(FLERR, std::string(e.what()));
    }
    if (pl.target_restitution && comm->me == 0)
        utils::logmesg(lmp,
                       fmt::format("pair_style demlab: pair_coeff {} {}: restitution {} at "
                                   "{} m/s calibrated by the reference solver: {} "
                                   "(achieved {:.12g})\n",
                                   arg[0], arg[1], *pl.target_restitution, pl.calibration_speed,
                                   pair_law_words(pl.law), pl.achieved_restitution));
    int count = 0;
    for (int i = ilo; i <= ihi; ++i)
        for (int j = std::max(jlo, i); j <= jhi; ++j) {
            laws_[index(i, j)] = laws_[index(j, i)] = pl.law;
            setflag[i][j] = 1;
            ++count;
        }
    if (count == 0)
        error->all(FLERR, fmt::format("pair_style demlab: pair_coeff {} {} names no type pair "
                                      "(give I <= J)",
                                      arg[0], arg[1]));
}

void PairDemlab::init_style() {
    if (!atom->radius_flag || !atom->rmass_flag)
        error->all(FLERR, fmt::format("pair_style demlab requires per-atom radius and mass "
                                      "(atom_style sphere), but atom_style is {}",
                                      atom->atom_style));
    const int n = atom->ntypes;
    bool damped = false;
    for (int i = 1; i <= n; ++i)
        for (int j = i; j <= n; ++j)
            if (setflag[i][j] && is_damped(laws_[index(i, j)])) damped = true;
    if (damped && !comm->ghost_velocity)
        error->all(FLERR, std::string("pair_style demlab: a damped law depends on the velocities "
                                      "of the atoms of other processors: add comm_modify vel "
                                      "yes"));
    if (!table_of_.empty()) init_tables();
    // The largest radius of each type now: the cutoff of a type pair.
    std::vector<double> local(static_cast<std::size_t>(n + 1), 0.0);
    for (int k = 0; k < atom->nlocal; ++k) {
        double& r = local[static_cast<std::size_t>(atom->type[k])];
        r = std::max(r, atom->radius[k]);
    }
    max_rad_.assign(local.size(), 0.0);
    MPI_Allreduce(local.data(), max_rad_.data(), n + 1, MPI_DOUBLE, MPI_MAX, world);

    // One law type and end rule for every set pair: the typed loop.
    const Law* first = nullptr;
    bool uniform = true;
    for (int i = 1; i <= n; ++i)
        for (int j = i; j <= n; ++j) {
            if (!setflag[i][j]) continue;
            const Law& l = laws_[index(i, j)];
            if (!first) first = &l;
            if (l.index() != first->index() || end_rule(l) != end_rule(*first)) uniform = false;
        }
    typed_ = std::monostate{};
    if (uniform && first) {
        force_end_ = end_rule(*first) == EndRule::force;
        std::visit(
            [&](const auto& l0) {
                using L = std::decay_t<decltype(l0)>;
                std::vector<L> t(laws_.size(), l0);
                for (std::size_t k = 0; k < laws_.size(); ++k)
                    if (const L* l = std::get_if<L>(&laws_[k])) t[k] = *l;
                typed_ = std::move(t);
            },
            *first);
    }
    neighbor->request(this, instance_me);
}

double PairDemlab::init_one(int i, int j) {
    if (!setflag[i][j])
        error->all(FLERR, fmt::format("pair_style demlab: no pair_coeff for atom types {} {} "
                                      "(demlab laws are not mixed: give pair_coeff {} {} LAW ...)",
                                      i, j, std::min(i, j), std::max(i, j)));
    return max_rad_[static_cast<std::size_t>(i)] + max_rad_[static_cast<std::size_t>(j)] + reach_;
}

// The force of one touching pair, as dem::pair_contact computes it.
template <class L, bool ForceEnd>
[[gnu::always_inline]] inline bool
pair_force(const L& law, const double* xi, const double* xj, const double* vi, const double* vj,
           double ri, double rj, double mi, double mj, double& fx, double& fy, double& fz,
           double& ov, double& dx, double& dy, double& dz) {
    dx = xi[0] - xj[0], dy = xi[1] - xj[1], dz = xi[2] - xj[2];
    const double d2 = dx * dx + dy * dy + dz * dz;
    const double R = ri + rj;
    if (!(d2 < R * R)) return false;
    const double dist = std::sqrt(d2), inv = 1 / dist;
    const double nx = dx * inv, ny = dy * inv, nz = dz * inv;
    ov = R - dist;
    const double rate = -((vi[0] - vj[0]) * nx + (vi[1] - vj[1]) * ny + (vi[2] - vj[2]) * nz);
    const double m = 1.0 / (1.0 / mi + 1.0 / mj);
    double F = law.force(ov, rate, m);
    if constexpr (ForceEnd) F = std::max(F, 0.0);
    fx = F * nx, fy = F * ny, fz = F * nz;
    return true;
}

template <class L, bool ForceEnd, bool Newton>
void PairDemlab::loop(const std::vector<L>& laws, int eflag) {
    double** x = atom->x;
    double** v = atom->v;
    double** f = atom->f;
    const double* radius = atom->radius;
    const double* rmass = atom->rmass;
    const int* type = atom->type;
    const int nlocal = atom->nlocal;
    const std::size_t stride = static_cast<std::size_t>(atom->ntypes + 1);
    for (int ii = 0; ii < list->inum; ++ii) {
        const int i = list->ilist[ii];
        const int* jlist = list->firstneigh[i];
        const std::size_t row = static_cast<std::size_t>(type[i]) * stride;
        for (int jj = 0; jj < list->numneigh[i]; ++jj) {
            const int j = jlist[jj] & NEIGHMASK;
            const auto& law = dem::many_law(laws[row + static_cast<std::size_t>(type[j])]);
            double fx, fy, fz, ov, dx, dy, dz;
            if (!pair_force<std::decay_t<decltype(law)>, ForceEnd>(
                    law, x[i], x[j], v[i], v[j], radius[i], radius[j], rmass[i], rmass[j], fx, fy,
                    fz, ov, dx, dy, dz))
                continue;
            f[i][0] += fx, f[i][1] += fy, f[i][2] += fz;
            if (Newton || j < nlocal) f[j][0] -= fx, f[j][1] -= fy, f[j][2] -= fz;
            if (evflag)
                ev_tally_xyz(i, j, nlocal, Newton, eflag ? law.energy(ov) : 0.0, 0.0, fx, fy, fz,
                             dx, dy, dz);
        }
    }
}

// Type pairs of different law types or end rules: the law resolved per pair.
template <bool Newton>
void PairDemlab::loop_mixed(int eflag) {
    const std::size_t stride = static_cast<std::size_t>(atom->ntypes + 1);
    for (int ii = 0; ii < list->inum; ++ii) {
        const int i = list->ilist[ii];
        for (int jj = 0; jj < list->numneigh[i]; ++jj) {
            const int j = list->firstneigh[i][jj] & NEIGHMASK;
            const Law& l = laws_[static_cast<std::size_t>(atom->type[i]) * stride +
                                 static_cast<std::size_t>(atom->type[j])];
            std::visit(
                [&](const auto& law0) {
                    const auto& law = dem::many_law(law0);
                    double fx, fy, fz, ov, dx, dy, dz;
                    const double *xi = atom->x[i], *xj = atom->x[j];
                    const double *vi = atom->v[i], *vj = atom->v[j];
                    const double ri = atom->radius[i], rj = atom->radius[j];
                    const double mi = atom->rmass[i], mj = atom->rmass[j];
                    using K = std::decay_t<decltype(law)>;
                    const bool touching =
                        law0.end == EndRule::force
                            ? pair_force<K, true>(law, xi, xj, vi, vj, ri, rj, mi, mj, fx, fy, fz,
                                                  ov, dx, dy, dz)
                            : pair_force<K, false>(law, xi, xj, vi, vj, ri, rj, mi, mj, fx, fy, fz,
                                                   ov, dx, dy, dz);
                    if (!touching) return;
                    double** f = atom->f;
                    f[i][0] += fx, f[i][1] += fy, f[i][2] += fz;
                    if (Newton || j < atom->nlocal) f[j][0] -= fx, f[j][1] -= fy, f[j][2] -= fz;
                    if (evflag)
                        ev_tally_xyz(i, j, atom->nlocal, Newton, eflag ? law.energy(ov) : 0.0, 0.0,
                                     fx, fy, fz, dx, dy, dz);
                },
                l);
        }
    }
}

void PairDemlab::compute(int eflag, int vflag) {
    ev_init(eflag, vflag);
    const bool newton = force->newton_pair != 0;
    if (!table_of_.empty()) {
        if (speed_) {
            if (newton)
                table_loop<true, true>();
            else
                table_loop<false, true>();
        } else if (newton) {
            table_loop<true, false>();
        } else {
            table_loop<false, false>();
        }
        return;
    }
    std::visit(
        [&](const auto& t) {
            using T = std::decay_t<decltype(t)>;
            if constexpr (std::is_same_v<T, std::monostate>) {
                if (newton)
                    loop_mixed<true>(eflag);
                else
                    loop_mixed<false>(eflag);
            } else {
                using L = typename T::value_type;
                if (force_end_) {
                    if (newton)
                        loop<L, true, true>(t, eflag);
                    else
                        loop<L, true, false>(t, eflag);
                } else {
                    if (newton)
                        loop<L, false, true>(t, eflag);
                    else
                        loop<L, false, false>(t, eflag);
                }
            }
        },
        typed_);
    if (vflag_fdotr) virial_fdotr_compute();
}

} // namespace demlab::lammps
