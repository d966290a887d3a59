#!/usr/bin/env python3
"""Bad input to demlab's LAMMPS styles (docs/lammps.md): each case is a
small LAMMPS input with one defect; demlab-lammps must stop with a LAMMPS
error (`ERROR: ...`, a non-zero exit status) whose message names the
style, the keyword and what was expected. `bad_input.py --list` prints the
case names (one ctest entry each); `bad_input.py EXE CASE WORKDIR` runs one.
The table cases read the small tables `bad_input.py --tables DEMLAB WORKDIR`
builds into WORKDIR/tables (a ctest fixture, once): {T} in a case is that
folder."""
import math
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

# The pair of BASE: two spheres of diameter 2 mm and density 2500 kg/m^3.
MASS = 2500.0 * (4.0 * math.pi / 3.0 * 0.001 ** 3)
M_EFF = 1.0 / (1.0 / MASS + 1.0 / MASS)
# name: the `demlab table build` words of each table of the table cases
TABLES = {
    "tsuji": f"--law tsuji --k 819072.5 --a 0.07 --mass {M_EFF!r}",
    "hertz": f"--law hertz --k 819072.5 --mass {M_EFF!r}",
    "tsuji-heavy": f"--law tsuji --k 819072.5 --a 0.07 --mass {2 * M_EFF!r}",
    "linear-heavy": f"--law linear --k 1000 --c 0.01 --mass {2 * M_EFF!r}",
}
TABLE = {"fix": "fix 1 all table/demlab"}
COEFF = "pair_coeff * * tsuji k 819072.5 a 0.07 table {T}/"

CASES.update({
    "table: missing file": (
        dict(TABLE, coeff=COEFF + "none.dlt"),
        ["pair_style demlab: pair_coeff * *", "keyword 'table'", "motion table file",
         "none.dlt"]),
    "table: corrupt file": (
        dict(TABLE, coeff=COEFF + "corrupt.dlt"),
        ["pair_style demlab: pair_coeff * *", "keyword 'table'", "corrupt.dlt", "checksum"]),
    "table: truncated file": (
        dict(TABLE, coeff=COEFF + "truncated.dlt"),
        ["pair_style demlab: pair_coeff * *", "keyword 'table'", "truncated.dlt"]),
    "table: a curve file": (
        dict(TABLE, coeff=COEFF + "curve.dlt"),
        ["pair_style demlab: pair_coeff * *", "keyword 'table'", "curve.dlt", "motion"]),
    "table: law does not match": (
        dict(TABLE, coeff=COEFF + "hertz.dlt"),
        ["pair_style demlab: pair_coeff * *", "hertz.dlt", "another law",
         "law: table 'hertz', given 'tsuji'"]),
    "table: parameter does not match": (
        dict(TABLE, coeff="pair_coeff * * tsuji k 819072.5 a 0.08 table {T}/tsuji.dlt"),
        ["pair_style demlab: pair_coeff * *", "parameter a: table 0.07, given 0.08"]),
    "table: mass does not match": (
        dict(TABLE, coeff="pair_coeff * * table {T}/tsuji-heavy.dlt"),
        ["pair_style demlab: pair_coeff 1 1", "tsuji-heavy.dlt", "expected pairs whose "
         "effective masses span the table's", "5.235987755982"]),
    "table: mass does not match, law keeps the mass": (
        dict(TABLE, coeff="pair_coeff * * table {T}/linear-heavy.dlt"),
        ["pair_style demlab: pair_coeff 1 1", "linear-heavy.dlt", "expected pairs of the "
         "table's effective mass", "law 'linear' depends on the effective mass"]),
    "table: words after the file": (
        dict(TABLE, coeff=COEFF + "tsuji.dlt extra"),
        ["pair_style demlab: pair_coeff * *", "keyword 'table' expects one file name"]),
    "table: without fix table/demlab": (
        {"coeff": COEFF + "tsuji.dlt"},
        ["pair_style demlab", "table pairs expect fix table/demlab"]),
    "table: fix table/demlab without table pairs": (
        TABLE, ["fix table/demlab", "expected pair_style demlab with table pairs"]),
    "table: table and force pairs mixed": (
        dict(TABLE, create=BASE["create"] + "\nset atom 2 type 2",
             coeff="pair_coeff 1 1 table {T}/tsuji.dlt\npair_coeff 1 2 tsuji k 819072.5 a 0.07"
                   "\npair_coeff 2 2 table {T}/tsuji.dlt"),
        ["pair_style demlab", "table pairs and force pairs cannot be mixed"]),
    "table: wall table of another law": (
        dict(TABLE, coeff=COEFF + "tsuji.dlt",
             fix="fix 1 all table/demlab\nfix w all wall/demlab 0 0 -0.005 0 0 1 tsuji k 1e6 "
                 "a 0.07 table {T}/tsuji.dlt"),
        ["fix wall/demlab", "tsuji.dlt", "parameter k: table 819072.5, given 1"]),
    "table: without ghost velocities": (
        dict(TABLE, coeff="pair_coeff * * table {T}/hertz.dlt", comm=""),
        ["pair_style demlab", "table contact's rate", "comm_modify vel yes"]),
})


def build_tables(demlab, work):
    """The tables of the table cases, in WORKDIR/tables (ctest fixture)."""
    out = os.path.join(os.path.abspath(work), "tables")
    os.makedirs(out, exist_ok=True)
    for name, words in TABLES.items():
        cmd = [demlab, "table", "build"] + words.split() + [
            "--dt", "1e-6", "--vmax", "3", "--accuracy", "1e-3", "-o",
            os.path.join(out, name + ".dlt")]
        p = subprocess.run(cmd, capture_output=True, text=True)
        if p.returncode != 0:
            print(" ".join(cmd), "->", p.returncode, p.stdout, p.stderr)
            return 1
    cmd = [demlab, "table", "build"] + TABLES["tsuji"].split() + [
        "--curve", "-o", os.path.join(out, "curve.dlt")]
    if subprocess.run(cmd, capture_output=True).returncode != 0:
        print(" ".join(cmd), "failed")
        return 1
    data = bytearray(open(os.path.join(out, "tsuji.dlt"), "rb").read())
    data[-20] ^= 0x55  # one byte of the data: the checksum no longer holds
    open(os.path.join(out, "corrupt.dlt"), "wb").write(bytes(data))
    open(os.path.join(out, "truncated.dlt"), "wb").write(bytes(data[:len(data) // 2]))
    print(f"tables in {out}: {', '.join(TABLES)}, curve, corrupt, truncated")
    return 0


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
    if sys.argv[1] == "--tables":
        return build_tables(sys.argv[2], sys.argv[3])
    exe, name, work = sys.argv[1:4]
    exe, work = os.path.abspath(exe), os.path.abspath(work)
    over, words = CASES[name]
    tables = os.path.join(work, "tables")
    over = {k: v.replace("{T}", tables) for k, v in over.items()}
    os.makedirs(work, exist_ok=True)
    path = os.path.join(work, "in." + name.replace(" ", "_").replace("/", "_").replace(":", ""))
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
