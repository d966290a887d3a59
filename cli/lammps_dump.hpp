// A LAMMPS dump (`dump custom ... id x y z vx vy vz`, sorted or not) read
// back as a demlab trajectory of the scene it was exported from (`demlab
// import lammps`, docs/lammps.md): atom i is the scene's body i.
#pragma once
#include "common/scene.hpp"
#include "common/trajectory.hpp"

#include <string>

namespace demlab::cli {

/// Every snapshot of the dump at t = step * dt, bodies in scene order, on
/// periodic axes wrapped into the scene's box (as demlab's samples are).
/// InputError naming the file, line and what was expected: a missing
/// column, an atom count or id that is not the scene's, a bad number.
Trajectory read_lammps_dump(const std::string& path, const Scene& scene, double dt);

} // namespace demlab::cli
