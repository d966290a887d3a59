// `demlab export lammps` and `demlab import lammps` on bad input: a scene
// LAMMPS cannot run as exported (fixed body, friction, an undeclared pair),
// a step that does not divide the sample interval, a dump that is not the
// scene's. Each exits 2 naming the flag or file and what was expected.
// (The LAMMPS side's errors: tests/lammps/bad_input.py.)
#include "bad_input.hpp"

#include <catch2/catch.hpp>

#include <string>

using demlab::test::expect_bad_input;
using demlab::test::source_path;

TEST_CASE("bad flags: export lammps") {
    expect_bad_input(
        {
            {"export lammps {scene} -o {out}", {"--dt", "required"}},
            {"export lammps {scene} -o {out} --dt -1", {"--dt", "> 0", "-1"}},
            {"export lammps {scene} -o {out} --dt 1e-6 --skin -1", {"--skin", ">= 0", "-1"}},
            {"export lammps {bounce} -o {out} --dt 3e-6",
             {"--dt 3e-06", "sample interval", "whole number of steps"}},
            {"export lammps {scene} -o {out} --dt 1e-6", {"body 'q' is fixed", "use a wall"}},
            {"export lammps {undeclared} -o {out} --dt 1e-5",
             {"bodies 'a' and 'c' have no [[contact]]", "every pair of bodies"}},
            {"export lammps {frictional} -o {out} --dt 1e-5", {"friction", "frictionless"}},
            {"export lammps {missing} -o {out} --dt 1e-5", {"{missing}", "no such scene file"}},
            {"export nosuch {scene}", {"A subcommand is required"}},
        },
        {{"{bounce}", source_path("data/scenes/peer_hertz_bounce.toml")},
         {"{undeclared}", source_path("tests/data/lammps/undeclared_pair.toml")},
         {"{frictional}", source_path("tests/data/lammps/frictional.toml")}});
}

TEST_CASE("bad flags: import lammps") {
    const std::string im = "import lammps ";
    const std::string tail = " --scene {bounce} --dt 1e-6 -o {out}";
    expect_bad_input(
        {
            {im + "{missing}" + tail, {"{missing}", "cannot open the LAMMPS dump"}},
            {im + "{no_vx}" + tail, {"{no_vx}:9", "no column 'vx'"}},
            {im + "{two}" + tail, {"{two}:4", "2 atoms", "has 1 bodies"}},
            {im + "{number}" + tail, {"{number}:10", "finite number", "'abc'"}},
            {im + "{id}" + tail, {"{id}:10", "atom id 7", "1..1 once"}},
            {im + "{scene}" + tail, {"{scene}:1", "ITEM: TIMESTEP"}},
            {im + "{no_vx} --scene {bounce} --dt 0 -o {out}", {"--dt", "> 0"}},
            {im + "{no_vx} --dt 1e-6 -o {out}", {"--scene", "required"}},
        },
        {{"{bounce}", source_path("data/scenes/peer_hertz_bounce.toml")},
         {"{no_vx}", source_path("tests/data/lammps/no_vx.lammpstrj")},
         {"{two}", source_path("tests/data/lammps/two_atoms.lammpstrj")},
         {"{number}", source_path("tests/data/lammps/bad_number.lammpstrj")},
         {"{id}", source_path("tests/data/lammps/bad_id.lammpstrj")}});
}
