// fix wall/demlab: a plane wall with a demlab law, as the many-body engine's
// body-wall contact (dem::wall_contact): overlap r - (x - p).n, rate
// -v.n, the law at the atom's mass, the force along the normal.
//
//   fix ID group wall/demlab PX PY PZ NX NY NZ LAW PARAM VALUE ... [end ...] [restitution E ...]
//   fix ID group wall/demlab PX PY PZ NX NY NZ [LAW PARAM VALUE ...] table FILE
//
// P a point of the plane, N its unit normal (towards the atoms); the law
// words are pair_coeff's (pair_law.hpp). LAMMPS's own fix wall/gran takes
// LAMMPS's granular models only, so demlab's law needs its own fix.
// With `table FILE` the wall is a table contact (lammps/table_contact.hpp):
// it adds the many-body table kernel's wall increment (effective mass the
// atom's) to fix table/demlab's sums instead of a force.
#pragma once
#include "common/laws.hpp"
#include "lammps/table_contact.hpp"

#include "fix.h"

#include <array>
#include <optional>

namespace demlab::lammps {

class FixWallDemlab : public LAMMPS_NS::Fix {
public:
    FixWallDemlab(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg);
    int setmask() override;
    void init() override;
    void setup(int vflag) override;
    void post_force(int vflag) override;

    /// A table wall whose law's restitution depends on the impact speed.
    bool speed_dependent() const { return table_ && !table_->table->family.empty(); }

    static LAMMPS_NS::Fix* creator(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg) {
        return new FixWallDemlab(lmp, narg, arg);
    }

private:
    template <class L, bool ForceEnd>
    void apply(const L& law);
    void apply_table();
    void init_table();

    std::array<double, 3> p_{}, n_{};
    Law law_;
    std::optional<TableContact> table_; // a table wall
    Served served_;
    class FixTableDemlab* fix_ = nullptr;
    double key_ = 0; // the wall as a contact partner: -1 - its fix index
};

} // namespace demlab::lammps
