// pair_style demlab's table contacts (pair_demlab.hpp): `pair_coeff I J
// [LAW ...] table FILE`, and the pass over the neighbour list that gives
// each touching (or touching within the step) pair's table increment to
// fix table/demlab: the many-body table kernel's pass (dem/granular_table_loop.hpp,
// TableLoop::pass, the paper's method without -strang), operation for
// operation, on LAMMPS's half list.
#include "common/errors.hpp"
#include "lammps/fix_table_demlab.hpp"
#include "lammps/pair_demlab.hpp"
#include "lammps/pair_law.hpp"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "modify.h"
#include "neigh_list.h"
#include "update.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <optional>
#include <span>
#include <string>

namespace demlab::lammps {

using namespace LAMMPS_NS;

void PairDemlab::coeff_table(int ilo, int ihi, int jlo, int jhi,
                             const std::vector<std::string>& words, const std::string& where) {
    const std::span<const std::string> all(words);
    const std::size_t k = table_word(all);
    if (k + 2 != words.size())
        error->all(FLERR, fmt::format("{}: keyword 'table' expects one file name (table FILE, "
                                      "the last words of pair_coeff), got {} word(s) after it",
                                      where, words.size() - k - 1));
    TableContact tc;
    try {
        std::optional<Law> given;
        if (k > 0) given = parse_pair_law(all.first(k)).law;
        tc = read_table_contact(where, words[k + 1], given);
    } catch (const std::exception& e) {
        error->all(FLERR, std::string(e.what()));
    }
    if (table_of_.empty()) table_of_.assign(laws_.size(), -1);
    contacts_.push_back(std::move(tc));
    const int c = static_cast<int>(contacts_.size()) - 1;
    int count = 0;
    for (int i = ilo; i <= ihi; ++i)
        for (int j = std::max(jlo, i); j <= jhi; ++j) {
            laws_[index(i, j)] = laws_[index(j, i)] = contacts_.back().law;
            table_of_[index(i, j)] = table_of_[index(j, i)] = c;
            setflag[i][j] = 1;
            ++count;
        }
    if (count == 0) error->all(FLERR, fmt::format("{} names no type pair (give I <= J)", where));
}

void PairDemlab::init_tables() {
    if (force_pairs_)
        error->all(FLERR, std::string("pair_style demlab: pair_coeff: table pairs and force "
                                      "pairs cannot be mixed (a table pair gives the table "
                                      "method's increments, not a force): give every type pair "
                                      "a table (pair_coeff I J [LAW ...] table FILE)"));
    const int n = atom->ntypes;
    for (int i = 1; i <= n; ++i)
        for (int j = i; j <= n; ++j)
            if (!setflag[i][j])
                error->all(FLERR, fmt::format("pair_style demlab: no pair_coeff for atom types {} "
                                              "{} (expected a table for every type pair: "
                                              "pair_coeff {} {} [LAW ...] table FILE)",
                                              i, j, i, j));
    if (!comm->ghost_velocity)
        error->all(FLERR, std::string("pair_style demlab: a table contact's rate depends on the "
                                      "velocities of the atoms of other processors: add "
                                      "comm_modify vel yes"));
    const int f = modify->find_fix_by_style("^table/demlab$");
    if (f < 0)
        error->all(FLERR, std::string("pair_style demlab: table pairs expect fix table/demlab as "
                                      "the integrator (it applies the increments the tables "
                                      "give); found none (fix ID all table/demlab)"));
    fix_ = dynamic_cast<FixTableDemlab*>(modify->fix[f]);

    // The masses of each type now (every rank's atoms): a table serves one
    // effective mass, or a polydisperse type pair scaled onto it.
    std::vector<double> lo(static_cast<std::size_t>(n + 1), std::numeric_limits<double>::max());
    std::vector<double> hi(static_cast<std::size_t>(n + 1), 0.0);
    for (int a = 0; a < atom->nlocal; ++a) {
        const auto t = static_cast<std::size_t>(atom->type[a]);
        lo[t] = std::min(lo[t], atom->rmass[a]), hi[t] = std::max(hi[t], atom->rmass[a]);
    }
    std::vector<double> glo(lo.size()), ghi(hi.size()), count(lo.size(), 0.0), gcount(lo.size());
    for (int a = 0; a < atom->nlocal; ++a)
        count[static_cast<std::size_t>(atom->type[a])] += 1;
    MPI_Allreduce(lo.data(), glo.data(), n + 1, MPI_DOUBLE, MPI_MIN, world);
    MPI_Allreduce(hi.data(), ghi.data(), n + 1, MPI_DOUBLE, MPI_MAX, world);
    MPI_Allreduce(count.data(), gcount.data(), n + 1, MPI_DOUBLE, MPI_SUM, world);

    std::string warnings;
    double vmax = 0;
    for (TableContact& tc : contacts_) {
        const std::string w = prepare_lookup(tc, update->dt);
        if (!w.empty() && warnings.find(w) == std::string::npos) warnings += w + "\n";
        vmax = std::max(vmax, tc.table->v_max);
        if (!tc.table->family.empty()) speed_ = true;
    }
    served_.assign(laws_.size(), Served{});
    for (int i = 1; i <= n; ++i)
        for (int j = i; j <= n; ++j) {
            const TableContact& tc = contacts_[static_cast<std::size_t>(table_of_[index(i, j)])];
            const auto a = static_cast<std::size_t>(i), b = static_cast<std::size_t>(j);
            double m_lo = 0, m_hi = 0;
            // no pair of these types (a type of one atom has no pair of its own)
            if (gcount[a] > 0 && gcount[b] > 0 && (i != j || gcount[a] > 1))
                m_lo = 1.0 / (1.0 / glo[a] + 1.0 / glo[b]),
                m_hi = 1.0 / (1.0 / ghi[a] + 1.0 / ghi[b]);
            try {
                served_[index(i, j)] = served_[index(j, i)] =
                    serve(fmt::format("pair_style demlab: pair_coeff {} {}", i, j), tc, m_lo, m_hi);
            } catch (const std::exception& e) {
                error->all(FLERR, std::string(e.what()));
            }
        }
    if (!warnings.empty() && comm->me == 0) error->warning(FLERR, "pair_style demlab: " + warnings);
    // Pairs that touch within the next step must be in the list: the cutoff
    // reaches a table's fastest approach over one step beyond contact.
    reach_ = 2 * vmax * update->dt;
}

template <bool Newton, bool Speed>
void PairDemlab::table_loop() {
    double** x = atom->x;
    double** v = atom->v;
    const double* radius = atom->radius;
    const double* rmass = atom->rmass;
    const int* type = atom->type;
    const int nlocal = atom->nlocal;
    const std::size_t stride = static_cast<std::size_t>(atom->ntypes + 1);
    const double h = update->dt;
    double** s = fix_->sums();
    FixTableDemlab& fix = *fix_;
    const tagint* tag = atom->tag;
    for (int ii = 0; ii < list->inum; ++ii) {
        const int i = list->ilist[ii];
        const int* jlist = list->firstneigh[i];
        const std::size_t row = static_cast<std::size_t>(type[i]) * stride;
        for (int jj = 0; jj < list->numneigh[i]; ++jj) {
            const int j = jlist[jj] & NEIGHMASK;
            const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
            const double d2 = dx * dx + dy * dy + dz * dz;
            const double R = radius[i] + radius[j];
            const double wx = v[i][0] - v[j][0], wy = v[i][1] - v[j][1], wz = v[i][2] - v[j][2];
            const double wd = wx * dx + wy * dy + wz * dz;
            const bool touching = d2 < R * R;
            if (!touching && !(wd < 0)) continue; // apart and not approaching: free flight
            const double dist = std::sqrt(d2), inv = 1 / dist;
            const double nx = dx * inv, ny = dy * inv, nz = dz * inv;
            const double ov = R - dist, rate = -wd * inv;
            if (!touching && !(rate > 0 && ov + rate * h > 0)) continue;
            const double ai = 1.0 / rmass[i], aj = 1.0 / rmass[j];
            const double m = 1.0 / (ai + aj);
            const Served& sv = served_[row + static_cast<std::size_t>(type[j])];
            double dv, dxc, v_imp = 0;
            dem::TableStep::Status st;
            if constexpr (Speed) {
                // the contact's impact speed, kept on both atoms: i's list
                v_imp = fix.impact(i, static_cast<double>(tag[j]));
                st = increment_speed(sv, ov, rate, h, v_imp, dv, dxc);
            } else {
                st = increment(sv, m, ov, rate, dv, dxc);
            }
            if (st == dem::TableStep::off_curve || st == dem::TableStep::off_family) [[unlikely]]
                off_table(i, j, ov, rate, v_imp, st == dem::TableStep::off_family);
            if (st != dem::TableStep::ok) continue;
            if constexpr (Speed) {
                fix.record(i, static_cast<double>(tag[j]), v_imp);
                if (Newton || j < nlocal) fix.record(j, static_cast<double>(tag[i]), v_imp);
            }
            const double fv = -m * dv, fx = -m * dxc;
            double* si = s[i];
            si[0] += (fv * ai) * nx, si[1] += (fv * ai) * ny, si[2] += (fv * ai) * nz;
            si[3] += (fx * ai) * nx, si[4] += (fx * ai) * ny, si[5] += (fx * ai) * nz;
            if (Newton || j < nlocal) {
                double* sj = s[j];
                sj[0] -= (fv * aj) * nx, sj[1] -= (fv * aj) * ny, sj[2] -= (fv * aj) * nz;
                sj[3] -= (fx * aj) * nx, sj[4] -= (fx * aj) * ny, sj[5] -= (fx * aj) * nz;
            }
        }
    }
    if (Newton) fix_->reverse();
}

template void PairDemlab::table_loop<true, false>();
template void PairDemlab::table_loop<false, false>();
template void PairDemlab::table_loop<true, true>();
template void PairDemlab::table_loop<false, true>();

void PairDemlab::off_table(int i, int j, double x, double v, double v_imp, bool family) {
    const double t =
        update->atime + static_cast<double>(update->ntimestep - update->atimestep) * update->dt;
    if (family)
        error->one(FLERR, fmt::format("pair_style demlab: table method at step {} (t = {} s), "
                                      "atoms {} and {}: impact speed {} m/s is beyond the impact "
                                      "speeds the table's family of curves covers (rebuild it "
                                      "with a larger --vmax)",
                                      update->ntimestep, t, atom->tag[i], atom->tag[j], v_imp));
    error->one(FLERR, fmt::format("pair_style demlab: table method at step {} (t = {} s), atoms "
                                  "{} and {}: overlap {} m, rate {} m/s lies past the end of a "
                                  "normalised curve whose contact never ended",
                                  update->ntimestep, t, atom->tag[i], atom->tag[j], x, v));
}

} // namespace demlab::lammps
