// fix wall/demlab: a plane wall with a demlab law, as the many-body engine's
// body-wall contact (dem::wall_contact): overlap r - (x - p).n, rate
// -v.n, the law at the atom's mass, the force along the normal.
//
//   fix ID group wall/demlab PX PY PZ NX NY NZ LAW PARAM VALUE ... [end ...] [restitution E ...]
//
// P a point of the plane, N its unit normal (towards the atoms); the law
// words are pair_coeff's (pair_law.hpp). LAMMPS's own fix wall/gran takes
// LAMMPS's granular models only, so demlab's law needs its own fix.
#pragma once
#include "common/laws.hpp"

#include "fix.h"

#include <array>

namespace demlab::lammps {

class FixWallDemlab : public LAMMPS_NS::Fix {
public:
    FixWallDemlab(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg);
    int setmask() override;
    void init() override;
    void setup(int vflag) override;
    void post_force(int vflag) override;

    static LAMMPS_NS::Fix* creator(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg) {
        return new FixWallDemlab(lmp, narg, arg);
    }

private:
    template <class L, bool ForceEnd>
    void apply(const L& law);

    std::array<double, 3> p_{}, n_{};
    Law law_;
};

} // namespace demlab::lammps
