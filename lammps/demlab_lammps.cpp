// demlab-lammps: LAMMPS with demlab's styles registered. Debian's LAMMPS
// has no plugin loader, so this driver is `lmp` (the same command line:
// -in FILE, -log, -var, ...) with pair_style demlab, fix nve/demlab,
// fix table/demlab and fix wall/demlab added to the style maps before the input is read
// (docs/lammps.md).
#include "lammps/fix_nve_demlab.hpp"
#include "lammps/fix_table_demlab.hpp"
#include "lammps/fix_wall_demlab.hpp"
#include "lammps/pair_demlab.hpp"

#include "force.h"
#include "input.h"
#include "lammps.h"
#include "modify.h"

#include <mpi.h>

int main(int argc, char** argv) {
    MPI_Init(&argc, &argv);
    {
        auto* lmp = new LAMMPS_NS::LAMMPS(argc, argv, MPI_COMM_WORLD);
        (*lmp->force->pair_map)["demlab"] = &demlab::lammps::PairDemlab::creator;
        (*lmp->modify->fix_map)["nve/demlab"] = &demlab::lammps::FixNVEDemlab::creator;
        (*lmp->modify->fix_map)["table/demlab"] = &demlab::lammps::FixTableDemlab::creator;
        (*lmp->modify->fix_map)["wall/demlab"] = &demlab::lammps::FixWallDemlab::creator;
        lmp->input->file();
        delete lmp;
    }
    MPI_Barrier(MPI_COMM_WORLD);
    MPI_Finalize();
    return 0;
}
