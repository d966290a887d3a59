// fix table/demlab (fix_table_demlab.hpp).
#include "lammps/fix_table_demlab.hpp"

#include "lammps/fix_wall_demlab.hpp"
#include "lammps/pair_demlab.hpp"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "update.h"

#include <fmt/format.h>

#include <algorithm>
#include <string>

namespace demlab::lammps {

using namespace LAMMPS_NS;
using namespace FixConst;

FixTableDemlab::FixTableDemlab(LAMMPS* lmp, int narg, char** arg) : Fix(lmp, narg, arg) {
    if (narg != 3)
        error->all(FLERR, fmt::format("fix table/demlab takes no arguments (fix ID group "
                                      "table/demlab), got '{}'",
                                      arg[3]));
    if (!atom->rmass_flag || !atom->radius_flag)
        error->all(FLERR, fmt::format("fix table/demlab requires per-atom radius and mass "
                                      "(atom_style sphere), but atom_style is {}",
                                      atom->atom_style));
    time_integrate = 1;
    comm_reverse = 6;
    create_attribute = 1; // set_arrays for atoms created later
    // The contact lists' migration (only used, and only allocated, when
    // init finds a speed-dependent table: state_). Registered here: this
    // LAMMPS's Atom::add_callback takes the fix being constructed.
    maxexchange = 1 + 2 * max_partners;
    atom->add_callback(Atom::GROW);
}

FixTableDemlab::~FixTableDemlab() {
    atom->delete_callback(id, Atom::GROW);
    memory->destroy(sums_);
    memory->destroy(ncurrent_);
    memory->destroy(current_);
    memory->destroy(nfresh_);
    memory->destroy(fresh_);
}

int FixTableDemlab::setmask() {
    return INITIAL_INTEGRATE | PRE_FORCE | POST_RUN;
}

void FixTableDemlab::init() {
    dtv_ = update->dt;
    auto* pair = dynamic_cast<PairDemlab*>(force->pair_match("demlab", 1));
    if (!pair || !pair->tables())
        error->all(FLERR, std::string("fix table/demlab: expected pair_style demlab with table "
                                      "pairs (pair_coeff I J [LAW ...] table FILE): this fix "
                                      "steps the table method's increments, and other pair "
                                      "styles give forces (use fix nve/demlab for those)"));
    bool speed = pair->speed_dependent();
    for (int k = 0; k < modify->nfix; ++k)
        if (const auto* w = dynamic_cast<const FixWallDemlab*>(modify->fix[k]))
            speed = speed || w->speed_dependent();
    if (!speed || state_) return;
    state_ = true;
    comm_reverse = 1 + 2 * max_partners; // before comm->init, which sizes its buffers
    grow_arrays(atom->nmax);
    std::fill(ncurrent_, ncurrent_ + atom->nmax, 0);
}

void FixTableDemlab::setup_pre_force(int vflag) {
    pre_force(vflag);
}

void FixTableDemlab::pre_force(int /*vflag*/) {
    if (atom->nmax > nmax_) {
        nmax_ = atom->nmax;
        memory->destroy(sums_);
        memory->create(sums_, nmax_, 6, "table/demlab:sums");
    }
    const int nall = atom->nlocal + atom->nghost;
    if (nall > 0) std::fill(sums_[0], sums_[0] + 6 * static_cast<std::size_t>(nall), 0.0);
    if (!state_) return;
    if (atom->nmax > nfresh_max_) {
        nfresh_max_ = atom->nmax;
        memory->destroy(nfresh_);
        memory->destroy(fresh_);
        memory->create(nfresh_, nfresh_max_, "table/demlab:nfresh");
        memory->create(fresh_, nfresh_max_, 2 * max_partners, "table/demlab:fresh");
    }
    std::fill(nfresh_, nfresh_ + nall, 0);
}

void FixTableDemlab::initial_integrate(int /*vflag*/) {
    double** x = atom->x;
    double** v = atom->v;
    double** f = atom->f;
    const double* rmass = atom->rmass;
    const int* mask = atom->mask;
    if (state_) promote(); // the last force computation's contacts, before atoms move
    const double h = dtv_, half = 0.5 * h * h, ftm2v = force->ftm2v;
    // demlab: X += V h + dX_c + g h^2/2, V += dV_c + g h (dem/granular_table_loop.hpp,
    // update), with a = f/m in place of g
    for (int i = 0; i < atom->nlocal; ++i) {
        if (!(mask[i] & groupbit)) continue;
        const double* s = sums_[i];
        for (int k = 0; k < 3; ++k) {
            const double a = ftm2v * f[i][k] / rmass[i];
            x[i][k] += v[i][k] * h + s[3 + k] + half * a;
            v[i][k] += s[k] + h * a;
        }
    }
}

void FixTableDemlab::post_run() {
    if (state_) promote(); // a following run's setup reads the last step's contacts
}

void FixTableDemlab::promote() {
    for (int i = 0; i < atom->nlocal; ++i) {
        ncurrent_[i] = nfresh_[i];
        std::copy(fresh_[i], fresh_[i] + 2 * nfresh_[i], current_[i]);
    }
}

void FixTableDemlab::too_many(int i) {
    error->one(FLERR, fmt::format("fix table/demlab: atom {} is in contact with more than {} "
                                  "partners (spheres and walls) at once; the contact lists "
                                  "hold {} per atom",
                                  atom->tag[i], max_partners, max_partners));
}

void FixTableDemlab::reverse() {
    comm->reverse_comm_fix(this, 6);
    if (!state_) return;
    comm_lists_ = 1;
    comm->reverse_comm_fix(this, 1 + 2 * max_partners);
    comm_lists_ = 0;
}

int FixTableDemlab::pack_reverse_comm(int n, int first, double* buf) {
    int m = 0;
    if (comm_lists_) {
        for (int i = first; i < first + n; ++i) {
            buf[m++] = nfresh_[i];
            for (int k = 0; k < 2 * nfresh_[i]; ++k)
                buf[m++] = fresh_[i][k];
        }
        return m;
    }
    for (int i = first; i < first + n; ++i)
        for (int k = 0; k < 6; ++k)
            buf[m++] = sums_[i][k];
    return m;
}

void FixTableDemlab::unpack_reverse_comm(int n, int* list, double* buf) {
    int m = 0;
    if (comm_lists_) {
        for (int i = 0; i < n; ++i) {
            const int count = static_cast<int>(buf[m++]);
            for (int k = 0; k < count; ++k, m += 2)
                record(list[i], buf[m], buf[m + 1]);
        }
        return;
    }
    for (int i = 0; i < n; ++i)
        for (int k = 0; k < 6; ++k)
            sums_[list[i]][k] += buf[m++];
}

void FixTableDemlab::grow_arrays(int nmax) {
    if (!state_) return;
    memory->grow(ncurrent_, nmax, "table/demlab:ncurrent");
    memory->grow(current_, nmax, 2 * max_partners, "table/demlab:current");
}

void FixTableDemlab::copy_arrays(int i, int j, int /*delflag*/) {
    if (!state_) return;
    ncurrent_[j] = ncurrent_[i];
    std::copy(current_[i], current_[i] + 2 * ncurrent_[i], current_[j]);
}

void FixTableDemlab::set_arrays(int i) {
    if (state_) ncurrent_[i] = 0; // an atom created during the run: no contacts yet
}

int FixTableDemlab::pack_exchange(int i, double* buf) {
    if (!state_) return 0;
    buf[0] = ncurrent_[i];
    std::copy(current_[i], current_[i] + 2 * ncurrent_[i], buf + 1);
    return 1 + 2 * ncurrent_[i];
}

int FixTableDemlab::unpack_exchange(int nlocal, double* buf) {
    if (!state_) return 0;
    ncurrent_[nlocal] = static_cast<int>(buf[0]);
    std::copy(buf + 1, buf + 1 + 2 * ncurrent_[nlocal], current_[nlocal]);
    return 1 + 2 * ncurrent_[nlocal];
}

double FixTableDemlab::memory_usage() {
    double b = 6.0 * nmax_ * sizeof(double);
    if (state_)
        b += (atom->nmax + nfresh_max_) * (sizeof(int) + 2.0 * max_partners * sizeof(double));
    return b;
}

} // namespace demlab::lammps
