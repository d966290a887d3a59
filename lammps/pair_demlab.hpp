// pair_style demlab: demlab's normal contact laws (common/laws.hpp) as a
// LAMMPS granular pair style (atom_style sphere), so that a bed too large
// for one machine runs under LAMMPS's domain decomposition with the force
// demlab computes, operation for operation (docs/lammps.md).
//
//   pair_style demlab
//   pair_coeff I J LAW PARAM VALUE ... [end overlap|force] [restitution E [speed V]]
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
#pragma once
#include "common/laws.hpp"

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

    static LAMMPS_NS::Pair* creator(LAMMPS_NS::LAMMPS* lmp) { return new PairDemlab(lmp); }

private:
    void allocate();
    std::size_t index(int i, int j) const;
    template <class L, bool ForceEnd, bool Newton>
    void loop(const std::vector<L>& laws, int eflag);
    template <bool Newton>
    void loop_mixed(int eflag);

    std::vector<Law> laws_;       // by index(i, j), both orders
    std::vector<double> max_rad_; // largest radius of each type, at init
    law_tables<Law>::type typed_; // laws_ as one type, when they share it
    bool force_end_ = false;      // the shared end rule (typed_ set)
};

} // namespace demlab::lammps
