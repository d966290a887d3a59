// A demlab scene as a LAMMPS input (`demlab export lammps`, docs/lammps.md):
// the input script and the data file that demlab-lammps (lammps/) runs with
// pair_style demlab, fix wall/demlab and fix nve/demlab, so that its
// trajectory is `demlab run SCENE --method verlet --dt DT`'s to rounding.
#pragma once
#include "common/scene.hpp"

#include <string>
#include <vector>

namespace demlab::cli {

/// The table method's export (`--method table`): the table file of each
/// rule, by Scene::rules index ("" for a rule that serves no moving pair),
/// or of each declared contact, by Scene::contacts index. The pairs and
/// walls then read `table FILE` and fix table/demlab steps.
struct LammpsTables {
    std::vector<std::string> rule_file, contact_file;
};

struct LammpsInput {
    std::string input; // in.lammps: reads data.lammps, writes dump.lammpstrj
    std::string data;  // data.lammps (atom_style sphere: ids 1..N in scene order)
    long steps = 0;
    long dump_every = 0; // steps between dumped samples
};

/// The scene (target restitutions already calibrated for declared contacts:
/// reference::calibrate) at step dt. skin: the neighbour skin, m (0: 0.1 of
/// the largest radius). Throws InputError naming what LAMMPS cannot express
/// (2-D, fixed bodies, friction, walls of finite width, pairs no contact
/// covers) or a dt that does not divide the sample interval. With `tables`
/// the table method's input.
LammpsInput lammps_input(const Scene& scene, double dt, double skin,
                         const LammpsTables* tables = nullptr);

} // namespace demlab::cli
