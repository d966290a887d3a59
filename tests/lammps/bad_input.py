#!/usr/bin/env python3
"""Bad input to demlab's LAMMPS styles (docs/lammps.md): each case is a
small LAMMPS input with one defect; demlab-lammps must stop with a LAMMPS
error (`ERROR: ...`, a non-zero exit status) whose message names the
style, the keyword and what was expected. `bad_input.py --list` prints the
case names (one ctest entry each); `bad_input.py EXE CASE WORKDIR` runs one."""
import os
import subprocess
import sys

BASE = {
    "style": "atom_style sphere",
    "create": "create_atoms 1 single -0.0015 0 0\ncreate_atoms 1 single 0.0015 0 0\n"
              "set atom 1 diameter 0.002 density 2500 vx 1.0\n"
              "set atom 2 diameter 0.002 density 2500 vx -1.0",
    "comm": "comm_modify vel yes",
    "pair": "pair_style demlab",
    "coeff": "pair_coeff * * tsuji k 819072.5 a 0.07",
    "fix": "fix 1 all nve/demlab",
}

# name: (overrides of BASE, words the error message must contain)
CASES = {
    "unknown law": ({"coeff": "pair_coeff * * hertzz k 1e6"},
                    ["pair_style demlab", "unknown law 'hertzz'", "hertz", "tsuji"]),
    "missing parameter": ({"coeff": "pair_coeff * * hertz"},
                          ["pair_style demlab", "pair_coeff hertz", "missing keyword 'k'",
                           "N/m^1.5"]),
    "unknown keyword": ({"coeff": "pair_coeff * * hertz k 1e6 alpha 2"},
                        ["pair_style demlab", "unknown keyword 'alpha'", "expected one of k"]),
    "not a number": ({"coeff": "pair_coeff * * hertz k 1e6x"},
                     ["pair_style demlab", "keyword 'k'", "finite number", "'1e6x'"]),
    "negative stiffness": ({"coeff": "pair_coeff * * hertz k -1"},
                           ["pair_style demlab", "keyword 'k'", "> 0"]),
    "value missing": ({"coeff": "pair_coeff * * hertz k"},
                      ["pair_style demlab", "keyword 'k' needs a value"]),
    "restitution for a law other than tsuji": (
        {"coeff": "pair_coeff * * kuwabara-kono k 1e6 restitution 0.9"},
        ["pair_style demlab", "keyword 'restitution'", "tsuji only"]),
    "restitution and damping both": (
        {"coeff": "pair_coeff * * tsuji k 1e6 a 0.1 restitution 0.9"},
        ["pair_style demlab", "either 'a' or 'restitution'"]),
    "restitution out of range": ({"coeff": "pair_coeff * * tsuji k 1e6 restitution 1.5"},
                                 ["pair_style demlab", "keyword 'restitution'", "(0, 1)"]),
    "bad end rule": ({"coeff": "pair_coeff * * hertz k 1e6 end never"},
                     ["pair_style demlab", "keyword 'end'", "overlap or force"]),
    "atom_style without radius": (
        {"style": "atom_style atomic",
         "create": "create_atoms 1 single -0.0015 0 0\ncreate_atoms 1 single 0.0015 0 0\n"
                   "mass 1 1e-5",
         "fix": "fix 1 all nve"},
        ["pair_style demlab", "per-atom radius and mass", "atom_style sphere",
         "atom_style is atomic"]),
    "damped law without ghost velocities": (
        {"comm": ""}, ["pair_style demlab", "comm_modify vel yes"]),
    "arguments to pair_style": ({"pair": "pair_style demlab 2.0"},
                                ["pair_style demlab takes no arguments", "'2.0'"]),
    "type pair without pair_coeff": (
        {"create": BASE["create"] + "\nset atom 2 type 2",
         "coeff": "pair_coeff 1 1 hertz k 1e6\npair_coeff 2 2 hertz k 1e6"},
        ["pair_style demlab", "no pair_coeff for atom types 1 2"]),
    "wall with an unknown law": (
        {"fix": "fix 1 all nve/demlab\nfix w all wall/demlab 0 0 -0.005 0 0 1 hooke k 1"},
        ["fix wall/demlab", "unknown law 'hooke'"]),
    "wall normal not of unit length": (
        {"fix": "fix 1 all nve/demlab\nfix w all wall/demlab 0 0 -0.005 0 0 2 hertz k 1e6"},
        ["fix wall/demlab", "normal", "length 1"]),
    "wall missing parameter": (
        {"fix": "fix 1 all nve/demlab\nfix w all wall/demlab 0 0 -0.005 0 0 1 tsuji a 0.1"},
        ["fix wall/demlab", "missing keyword 'k'"]),
    "nve/demlab with arguments": ({"fix": "fix 1 all nve/demlab 1"},
                                  ["fix nve/demlab takes no arguments"]),
}


def script(over):
    v = dict(BASE, **over)
    ntypes = 2 if "set atom 2 type 2" in v["create"] else 1
    return "\n".join([
        "units si", v["style"], "boundary f f f",
        "region box block -0.01 0.01 -0.01 0.01 -0.01 0.01",
        f"create_box {ntypes} box", v["create"], v["comm"], v["pair"], v["coeff"],
        "neighbor 0.0002 bin", v["fix"], "timestep 1e-6", "run 10", ""])


def main():
    if sys.argv[1:] == ["--list"]:
        print(";".join(CASES))
        return 0
    exe, name, work = sys.argv[1:4]
    exe, work = os.path.abspath(exe), os.path.abspath(work)
    over, words = CASES[name]
    os.makedirs(work, exist_ok=True)
    path = os.path.join(work, "in." + name.replace(" ", "_").replace("/", "_"))
    with open(path, "w") as f:
        f.write(script(over))
    p = subprocess.run([exe, "-in", path, "-log", "none"], capture_output=True, text=True,
                       cwd=work)
    out = p.stdout + p.stderr
    errors = [line for line in out.splitlines() if line.startswith("ERROR")]
    if p.returncode == 0 or not errors:
        print(f"{name}: expected a LAMMPS error, got exit {p.returncode}:\n{out[-2000:]}")
        return 1
    missing = [w for w in words if w not in errors[0]]
    if missing:
        print(f"{name}: the error does not say {missing}:\n{errors[0]}")
        return 1
    print(f"{name}: {errors[0]}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
