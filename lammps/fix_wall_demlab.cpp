// fix wall/demlab (fix_wall_demlab.hpp).
#include "lammps/fix_wall_demlab.hpp"

#include "dem/granular_forces.hpp"
#include "lammps/pair_law.hpp"

#include "atom.h"
#include "comm.h"
#include "error.h"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

namespace demlab::lammps {

using namespace LAMMPS_NS;
using namespace FixConst;

FixWallDemlab::FixWallDemlab(LAMMPS* lmp, int narg, char** arg) : Fix(lmp, narg, arg) {
    if (narg < 10)
        error->all(FLERR, std::string("fix wall/demlab expects PX PY PZ NX NY NZ LAW [PARAM "
                                      "VALUE]... (e.g. fix floor all wall/demlab 0 0 0 0 0 1 "
                                      "hertz k 1e6)"));
    const char* names[] = {"PX", "PY", "PZ", "NX", "NY", "NZ"};
    for (int k = 0; k < 6; ++k) {
        errno = 0;
        char* end = nullptr;
        const double v = std::strtod(arg[3 + k], &end);
        if (*end != '\0' || errno == ERANGE || !std::isfinite(v))
            error->all(FLERR, fmt::format("fix wall/demlab: {} expects a finite number, got '{}'",
                                          names[k], arg[3 + k]));
        (k < 3 ? p_ : n_)[static_cast<std::size_t>(k % 3)] = v;
    }
    const double len = std::sqrt(n_[0] * n_[0] + n_[1] * n_[1] + n_[2] * n_[2]);
    if (!(std::abs(len - 1) < 1e-12))
        error->all(FLERR, fmt::format("fix wall/demlab: the normal NX NY NZ must have length 1 "
                                      "(to 1e-12), got length {:.17g}",
                                      len));
    try {
        law_ = parse_pair_law(std::vector<std::string>(arg + 9, arg + narg)).law;
    } catch (const std::exception& e) {
        std::string what = e.what();
        const std::string from = "pair_style demlab: pair_coeff";
        if (what.rfind(from, 0) == 0) what = "fix wall/demlab" + what.substr(from.size());
        error->all(FLERR, what);
    }
}

int FixWallDemlab::setmask() {
    return POST_FORCE;
}

void FixWallDemlab::init() {
    if (!atom->radius_flag || !atom->rmass_flag)
        error->all(FLERR, fmt::format("fix wall/demlab requires per-atom radius and mass "
                                      "(atom_style sphere), but atom_style is {}",
                                      atom->atom_style));
}

void FixWallDemlab::setup(int vflag) {
    post_force(vflag);
}

template <class L, bool ForceEnd>
void FixWallDemlab::apply(const L& law) {
    double** x = atom->x;
    double** v = atom->v;
    double** f = atom->f;
    const double* radius = atom->radius;
    const double* rmass = atom->rmass;
    const int* mask = atom->mask;
    const double nx = n_[0], ny = n_[1], nz = n_[2];
    for (int i = 0; i < atom->nlocal; ++i) {
        if (!(mask[i] & groupbit)) continue;
        const double ex = x[i][0] - p_[0], ey = x[i][1] - p_[1], ez = x[i][2] - p_[2];
        const double ov = radius[i] - (ex * nx + ey * ny + ez * nz);
        if (!(ov > 0)) continue;
        const double rate = -(v[i][0] * nx + v[i][1] * ny + v[i][2] * nz);
        double F = law.force(ov, rate, rmass[i]);
        if constexpr (ForceEnd) F = std::max(F, 0.0);
        f[i][0] += F * nx, f[i][1] += F * ny, f[i][2] += F * nz;
    }
}

void FixWallDemlab::post_force(int /*vflag*/) {
    std::visit(
        [&](const auto& l) {
            const auto& law = dem::many_law(l);
            if (l.end == EndRule::force)
                apply<std::decay_t<decltype(law)>, true>(law);
            else
                apply<std::decay_t<decltype(law)>, false>(law);
        },
        law_);
}

} // namespace demlab::lammps
