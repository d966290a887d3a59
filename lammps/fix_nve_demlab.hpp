// fix nve/demlab: demlab's velocity Verlet (`--method verlet`,
// docs/schemes.md "Splitting") for the atoms of a group, so that a damped
// law sees the velocity demlab's forces see.
//
//   fix ID group nve/demlab
//
// LAMMPS's fix nve/sphere kicks and drifts in initial_integrate and the
// forces of the step are then computed with the half-step velocity
// v_{n+1/2}; demlab evaluates them with the predicted v_{n+1/2} + dt/2 a_n,
// which keeps the scheme second order with a dashpot. This fix does the
// same kick and drift, keeps v_{n+1/2} per atom (it travels with the atom
// between processors) and leaves the predicted velocity in v for the force
// computation (ghost atoms receive it with comm_modify vel yes); the
// closing kick starts again from v_{n+1/2}. For forces that ignore the
// velocity it is fix nve/sphere's step exactly (frictionless: no torque,
// the angular velocity is left alone).
#pragma once
#include "fix.h"

namespace demlab::lammps {

class FixNVEDemlab : public LAMMPS_NS::Fix {
public:
    FixNVEDemlab(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg);
    ~FixNVEDemlab() override;
    int setmask() override;
    void init() override;
    void initial_integrate(int vflag) override;
    void final_integrate() override;
    void grow_arrays(int nmax) override;
    void copy_arrays(int i, int j, int delflag) override;
    int pack_exchange(int i, double* buf) override;
    int unpack_exchange(int nlocal, double* buf) override;
    double memory_usage() override;

    static LAMMPS_NS::Fix* creator(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg) {
        return new FixNVEDemlab(lmp, narg, arg);
    }

private:
    double dtv_ = 0, dtf_ = 0;
    double** vhalf_ = nullptr; // v_{n+1/2} of each owned atom
};

} // namespace demlab::lammps
