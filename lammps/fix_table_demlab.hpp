// fix table/demlab: the table method's step (Zhang & Whiten 1998, eqs.
// 15-16; demlab's `--method table`, docs/table-method.md) for the atoms of
// a group, with the contact increments that table pairs (pair_coeff ...
// table FILE) and table walls (fix wall/demlab ... table FILE) give.
//
//   fix ID group table/demlab
//
// Per step, from the state at its start (x_n, v_n): every contact's
// contact-only change of relative velocity and displacement (dV_c, dX_c),
// split by mass along its normal and summed on each atom, then
//     x_{n+1} = x_n + dt v_n + dX_c + dt^2/2 a,   v_{n+1} = v_n + dV_c + dt a,
// a = f/m the other forces (fix gravity's m g), held constant over the step.
// LAMMPS computes the step's pair terms after the communication of step n
// and before its end, so this fix applies them at the start of step n+1
// (initial_integrate), where the many-body kernel's update is; the dump of
// step n shows (x_n, v_n) as demlab's sample does.
//
// The sums live here, one row of 6 per owned and ghost atom, zeroed before
// each force computation (pre_force); a pair computed with a ghost atom
// (newton on) adds to the ghost's row and the reverse communication
// (reverse_comm) adds it to the owner's. Nothing of it outlives a step, so
// nothing migrates with the atoms.
//
// Per-contact state (only when a table's law has a speed-dependent
// restitution: kuwabara-kono, general with e != 0): each contact's impact
// speed, kept from its onset to its end (dem/table_family.hpp,
// track_impact). It lives here as a list per atom of (partner, impact speed)
// pairs, the partner an atom's tag (or -1 - the fix index of a wall), held
// by both atoms of a pair, so that whichever rank computes the pair next
// step, with whichever atom as the list's local atom, finds it on that
// local atom:
//  - `current` lists, of owned atoms: read by the step's lookups; they move
//    with their atom (grow_arrays, copy_arrays, pack_exchange,
//    unpack_exchange: a callback of Atom::GROW);
//  - `fresh` lists, of owned and ghost atoms: cleared before each force
//    computation, filled by the pairs and walls in contact (both atoms of a
//    pair: a ghost's through the reverse communication with newton on, the
//    other rank's own computation with newton off); a contact that ended is
//    simply not written;
//  - at the start of the next step (initial_integrate, before any atom
//    moves between ranks) and at the end of a run, fresh becomes current.
// No neighbour-list history (fix neigh/history, neigh_request.h) is needed.
#pragma once
#include "fix.h"

namespace demlab::lammps {

class FixTableDemlab : public LAMMPS_NS::Fix {
public:
    FixTableDemlab(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg);
    ~FixTableDemlab() override;
    int setmask() override;
    void init() override;
    void setup_pre_force(int vflag) override;
    void pre_force(int vflag) override;
    void initial_integrate(int vflag) override;
    void post_run() override;
    int pack_reverse_comm(int n, int first, double* buf) override;
    void unpack_reverse_comm(int n, int* list, double* buf) override;
    void grow_arrays(int nmax) override;
    void copy_arrays(int i, int j, int delflag) override;
    void set_arrays(int i) override;
    int pack_exchange(int i, double* buf) override;
    int unpack_exchange(int nlocal, double* buf) override;
    double memory_usage() override;

    /// Partners a contact list holds per atom.
    static constexpr int max_partners = 16;
    /// The impact speed of owned atom i's contact with `partner` (0: none).
    double impact(int i, double partner) const {
        const double* p = current_[i];
        for (int k = 0; k < ncurrent_[i]; ++k)
            if (p[2 * k] == partner) return p[2 * k + 1];
        return 0;
    }
    /// Writes the contact of atom i (owned or ghost) with `partner` for the next step.
    void record(int i, double partner, double v_imp) {
        if (nfresh_[i] == max_partners) [[unlikely]]
            too_many(i);
        double* p = fresh_[i] + 2 * nfresh_[i]++;
        p[0] = partner, p[1] = v_imp;
    }

    /// Row i: dV_c (x, y, z), then dX_c (x, y, z) of atom i (owned or ghost).
    double** sums() { return sums_; }
    /// Adds the ghosts' rows to their owners' (pairs computed with newton on).
    void reverse();

    static LAMMPS_NS::Fix* creator(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg) {
        return new FixTableDemlab(lmp, narg, arg);
    }

private:
    void promote(); // fresh -> current, owned atoms
    [[noreturn, gnu::cold]] void too_many(int i);

    double dtv_ = 0;
    double** sums_ = nullptr;
    int nmax_ = 0;
    // contact state (state_: a speed-dependent table is in use)
    bool state_ = false;
    int comm_lists_ = 0;         // reverse comm of the fresh lists
    int* ncurrent_ = nullptr;    // owned atoms, grown with atoms
    double** current_ = nullptr; // [atom][2 k]: partner, v_imp
    int* nfresh_ = nullptr;      // owned and ghost atoms
    double** fresh_ = nullptr;
    int nfresh_max_ = 0;
};

} // namespace demlab::lammps
