// pair_style demlab: demlab's normal contact laws (common/laws.hpp) as a
// LAMMPS granular pair style (atom_style sphere), so that a bed too large
// for one machine runs under LAMMPS's domain decomposition with the force
// demlab computes, operation for operation (docs/lammps.md).
//
//   pair_style demlab
//   pair_coeff I J LAW PARAM VALUE ... [end overlap|force] [restitution E [speed V]]
//   pair_coeff I J [LAW PARAM VALUE ...] table FILE
//
// The words after the types are read by lammps/pair_law.hpp. The force of
// a touching pair (distance < r_i + r_j) is the law's F(overlap, rate, m*)
// along the line of centres, m* = 1 / (1/m_i + 1/m_j), rate = the approach
// speed: the many-body engine's pair_contact (dem/granular_forces.hpp),
// with its form of each law (dem::many_law). Frictionless: no torque, no
// tangential history, so the pair needs LAMMPS's plain half neighbour list
// (this LAMMPS's liblammps-dev does not ship neigh_request.h, so a radius-
// sized list cannot be asked for; the cutoff of types I J is the sum of
// their largest radii, taken at init).
//
// With `table FILE` a type pair is a table contact (lammps/table_contact.hpp,
// pair_demlab_table.cpp): the pair gives no force but the contact's
// increments of the table method to fix table/demlab, which steps the
// atoms. Every type pair is then a table pair (the two kinds do not mix).
#pragma once
#include "common/laws.hpp"
#include "lammps/table_contact.hpp"

#include "pair.h"

#include <variant>
#include <vector>

namespace demlab::lammps {

/// One vector per law type, or none (monostate) when the pairs mix types.
template <class V>
struct law_tables;
template <class... Ls>
struct law_tables<std::variant<Ls...>> {
    using type = std::variant<std::monostate, std::vector<Ls>...>;
};

class PairDemlab : public LAMMPS_NS::Pair {
public:
    explicit PairDemlab(LAMMPS_NS::LAMMPS* lmp);
    ~PairDemlab() override;
    void compute(int eflag, int vflag) override;
    void settings(int narg, char** arg) override;
    void coeff(int narg, char** arg) override;
    void init_style() override;
    double init_one(int i, int j) override;

    /// Whether the type pairs are table contacts (fix table/demlab checks).
    bool tables() const { return !table_of_.empty(); }
    /// Whether a table's law has a speed-dependent restitution (its
    /// contacts keep their impact speed in fix table/demlab), at init.
    bool speed_dependent() const { return speed_; }

    static LAMMPS_NS::Pair* creator(LAMMPS_NS::LAMMPS* lmp) { return new PairDemlab(lmp); }

private:
    void allocate();
    std::size_t index(int i, int j) const;
    template <class L, bool ForceEnd, bool Newton>
    void loop(const std::vector<L>& laws, int eflag);
    template <bool Newton>
    void loop_mixed(int eflag);
    // pair_demlab_table.cpp
    void coeff_table(int ilo, int ihi, int jlo, int jhi, const std::vector<std::string>& words,
                     const std::string& where);
    void init_tables();
    template <bool Newton, bool Speed>
    void table_loop();
    [[noreturn, gnu::cold]] void off_table(int i, int j, double x, double v, double v_imp,
                                           bool family);

    std::vector<Law> laws_;       // by index(i, j), both orders
    std::vector<double> max_rad_; // largest radius of each type, at init
    law_tables<Law>::type typed_; // laws_ as one type, when they share it
    bool force_end_ = false;      // the shared end rule (typed_ set)
    bool force_pairs_ = false;    // a pair_coeff without table was given
    // Table contacts: the files read (one entry per pair_coeff), the entry
    // of each type pair by index(i, j) (-1: none), and how each is served
    // (init_tables: the lookups for the run's step, the masses' scaling).
    std::vector<TableContact> contacts_;
    std::vector<int> table_of_;
    std::vector<Served> served_;
    class FixTableDemlab* fix_ = nullptr;
    double reach_ = 0;   // m: added to the cutoffs, the approach within a step
    bool speed_ = false; // a table carries a curve family (speed-dependent law)
};

} // namespace demlab::lammps
