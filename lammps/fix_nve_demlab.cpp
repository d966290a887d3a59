// fix nve/demlab (fix_nve_demlab.hpp).
#include "lammps/fix_nve_demlab.hpp"

#include "atom.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "update.h"

#include <fmt/format.h>

#include <string>

namespace demlab::lammps {

using namespace LAMMPS_NS;
using namespace FixConst;

FixNVEDemlab::FixNVEDemlab(LAMMPS* lmp, int narg, char** arg) : Fix(lmp, narg, arg) {
    if (narg != 3)
        error->all(FLERR, fmt::format("fix nve/demlab takes no arguments (fix ID group "
                                      "nve/demlab), got '{}'",
                                      arg[3]));
    if (!atom->rmass_flag)
        error->all(FLERR, fmt::format("fix nve/demlab requires per-atom mass (atom_style "
                                      "sphere), but atom_style is {}",
                                      atom->atom_style));
    time_integrate = 1;
    maxexchange = 3;
    grow_arrays(atom->nmax);
    atom->add_callback(Atom::GROW);
}

FixNVEDemlab::~FixNVEDemlab() {
    atom->delete_callback(id, Atom::GROW);
    memory->destroy(vhalf_);
}

int FixNVEDemlab::setmask() {
    return INITIAL_INTEGRATE | FINAL_INTEGRATE;
}

void FixNVEDemlab::init() {
    dtv_ = update->dt;
    dtf_ = 0.5 * update->dt * force->ftm2v;
}

void FixNVEDemlab::initial_integrate(int /*vflag*/) {
    double** x = atom->x;
    double** v = atom->v;
    double** f = atom->f;
    const double* rmass = atom->rmass;
    const int* mask = atom->mask;
    for (int i = 0; i < atom->nlocal; ++i) {
        if (!(mask[i] & groupbit)) continue;
        const double dtfm = dtf_ / rmass[i];
        for (int k = 0; k < 3; ++k) {
            v[i][k] += dtfm * f[i][k];
            x[i][k] += dtv_ * v[i][k];
            vhalf_[i][k] = v[i][k];
            v[i][k] += dtfm * f[i][k]; // the predicted velocity the forces see
        }
    }
}

void FixNVEDemlab::final_integrate() {
    double** v = atom->v;
    double** f = atom->f;
    const double* rmass = atom->rmass;
    const int* mask = atom->mask;
    for (int i = 0; i < atom->nlocal; ++i) {
        if (!(mask[i] & groupbit)) continue;
        const double dtfm = dtf_ / rmass[i];
        for (int k = 0; k < 3; ++k)
            v[i][k] = vhalf_[i][k] + dtfm * f[i][k];
    }
}

void FixNVEDemlab::grow_arrays(int nmax) {
    memory->grow(vhalf_, nmax, 3, "nve/demlab:vhalf");
}

void FixNVEDemlab::copy_arrays(int i, int j, int /*delflag*/) {
    for (int k = 0; k < 3; ++k)
        vhalf_[j][k] = vhalf_[i][k];
}

int FixNVEDemlab::pack_exchange(int i, double* buf) {
    for (int k = 0; k < 3; ++k)
        buf[k] = vhalf_[i][k];
    return 3;
}

int FixNVEDemlab::unpack_exchange(int nlocal, double* buf) {
    for (int k = 0; k < 3; ++k)
        vhalf_[nlocal][k] = buf[k];
    return 3;
}

double FixNVEDemlab::memory_usage() {
    return 3.0 * atom->nmax * sizeof(double);
}

} // namespace demlab::lammps
