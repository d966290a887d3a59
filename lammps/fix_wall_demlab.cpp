// fix wall/demlab (fix_wall_demlab.hpp).
#include "lammps/fix_wall_demlab.hpp"

#include "dem/granular_forces.hpp"
#include "lammps/pair_law.hpp"

#include "lammps/fix_table_demlab.hpp"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "modify.h"
#include "update.h"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <limits>
#include <span>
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
        const std::vector<std::string> words(arg + 9, arg + narg);
        const std::size_t k = table_word(words);
        if (k == words.size()) {
            law_ = parse_pair_law(words).law;
        } else {
            if (k + 2 != words.size())
                error->all(FLERR, fmt::format("fix wall/demlab: keyword 'table' expects one file "
                                              "name (table FILE, the last words), got {} "
                                              "word(s) after it",
                                              words.size() - k - 1));
            std::optional<Law> given;
            if (k > 0) given = parse_pair_law(std::span<const std::string>(words).first(k)).law;
            table_ = read_table_contact("fix wall/demlab", words[k + 1], given);
            law_ = table_->law;
        }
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
    if (table_) init_table();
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
    if (table_) {
        apply_table();
        return;
    }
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

// The table wall: the many-body kernel's body-wall pass (dem/granular_table_loop.hpp,
// TableLoop::pass) on the group's atoms, an infinite plane.
void FixWallDemlab::init_table() {
    const int f = modify->find_fix_by_style("^table/demlab$");
    if (f < 0)
        error->all(FLERR, std::string("fix wall/demlab: a table wall expects fix table/demlab as "
                                      "the integrator (it applies the increments the tables "
                                      "give); found none (fix ID all table/demlab)"));
    fix_ = dynamic_cast<FixTableDemlab*>(modify->fix[f]);
    key_ = -1.0 - modify->find_fix(id);
    const std::string w = prepare_lookup(*table_, update->dt);
    if (!w.empty() && comm->me == 0) error->warning(FLERR, "fix wall/demlab: " + w);
    double lo = std::numeric_limits<double>::max(), hi = 0, glo = 0, ghi = 0;
    for (int i = 0; i < atom->nlocal; ++i)
        if (atom->mask[i] & groupbit)
            lo = std::min(lo, atom->rmass[i]), hi = std::max(hi, atom->rmass[i]);
    MPI_Allreduce(&lo, &glo, 1, MPI_DOUBLE, MPI_MIN, world);
    MPI_Allreduce(&hi, &ghi, 1, MPI_DOUBLE, MPI_MAX, world);
    try {
        served_ = serve("fix wall/demlab", *table_, ghi > 0 ? glo : 0.0, ghi);
    } catch (const std::exception& e) {
        error->all(FLERR, std::string(e.what()));
    }
}

void FixWallDemlab::apply_table() {
    double** x = atom->x;
    double** v = atom->v;
    double** s = fix_->sums();
    const double* radius = atom->radius;
    const double* rmass = atom->rmass;
    const int* mask = atom->mask;
    const double nx = n_[0], ny = n_[1], nz = n_[2], h = update->dt;
    const bool speed = speed_dependent();
    for (int i = 0; i < atom->nlocal; ++i) {
        if (!(mask[i] & groupbit)) continue;
        const double ex = x[i][0] - p_[0], ey = x[i][1] - p_[1], ez = x[i][2] - p_[2];
        const double ov = radius[i] - (ex * nx + ey * ny + ez * nz);
        const double rate = -(v[i][0] * nx + v[i][1] * ny + v[i][2] * nz);
        if (!(ov > 0) && !(rate > 0 && ov + rate * h > 0)) continue;
        const double m = rmass[i];
        double dv, dxc, v_imp = 0;
        dem::TableStep::Status st;
        if (speed) { // the contact's impact speed, kept in the atom's list
            v_imp = fix_->impact(i, key_);
            st = increment_speed(served_, ov, rate, h, v_imp, dv, dxc);
        } else {
            st = increment(served_, m, ov, rate, dv, dxc);
        }
        if (st == dem::TableStep::off_curve || st == dem::TableStep::off_family) [[unlikely]]
            error->one(FLERR, fmt::format("fix wall/demlab: table method at step {}, atom {}: "
                                          "overlap {} m, rate {} m/s, impact speed {} m/s: {}",
                                          update->ntimestep, atom->tag[i], ov, rate, v_imp,
                                          st == dem::TableStep::off_family
                                              ? "beyond the impact speeds the table's family "
                                                "of curves covers (rebuild it with a larger "
                                                "--vmax)"
                                              : "past the end of a normalised curve whose "
                                                "contact never ended"));
        if (st != dem::TableStep::ok) continue;
        if (speed) fix_->record(i, key_, v_imp);
        const double fv = -m * dv, fx = -m * dxc, ai = 1.0 / m;
        double* si = s[i];
        si[0] += (fv * ai) * nx, si[1] += (fv * ai) * ny, si[2] += (fv * ai) * nz;
        si[3] += (fx * ai) * nx, si[4] += (fx * ai) * ny, si[5] += (fx * ai) * nz;
    }
}

} // namespace demlab::lammps
