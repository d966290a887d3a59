// Fill placement (design.md, "Many bodies", [[fill]]): many bodies from one
// block, on a lattice or at random without overlap, deterministic by seed.
//
// Random numbers: std::mt19937_64, whose output sequence the C++ standard
// fixes, mapped to [0, 1) by hand (the top 53 bits times 2^-53). The
// standard library's distributions (uniform_real_distribution,
// generate_canonical) leave their algorithm to the implementation, so the
// same seed would give other bodies with another standard library.
#pragma once
#include "common/scene.hpp"
#include "common/vec.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace demlab {

enum class Arrangement { lattice, random };

struct FillSpec {
    std::string prefix;  // ids prefix0, prefix1, ...
    long long count = 0; // bodies wanted, >= 1
    Vec3 region_min = Vec3::Zero();
    Vec3 region_max = Vec3::Zero();
    Arrangement arrangement = Arrangement::lattice;
    double radius_min = 0;        // m; radius_min == radius_max: one radius
    double radius_max = 0;        // m; otherwise uniform in [min, max]
    double density = 0;           // kg/m^3: mass = 4/3 pi r^3 density (as [[body]])
    Vec3 velocity = Vec3::Zero(); // mean, m/s
    double velocity_spread = 0;   // each component uniform in mean +- spread
    std::uint64_t seed = 1;
    std::string group; // tag for contact rules (kept by the caller)
    int dimension = 3; // 2: z = 0, the region's z ignored
};

/// Random attempts per body before random placement gives up.
inline constexpr int fill_attempts_per_body = 2000;

/// Lattice spacing for bodies of radius up to r_max: 2 r_max plus a gap of
/// 1e-6 r_max, so neighbours never touch however the radii round.
inline double lattice_spacing(double r_max) {
    return 2 * r_max * (1 + 0.5e-6);
}

/// How many bodies the lattice of spec fits in its region.
long long lattice_capacity(const FillSpec& spec);

/// The bodies of a fill, ids prefix0.. in placement order. No two overlap
/// and each lies wholly inside the region. Throws InputError naming the
/// block (by prefix) and key for bad values, and when count does not fit:
/// lattice with the exact number that fits, random with how many were
/// placed before fill_attempts_per_body attempts failed for the next one.
std::vector<Body> fill_bodies(const FillSpec& spec);

/// [0, 1) from the top 53 bits of one draw (fixed across libraries).
inline double unit_draw(std::uint64_t bits) {
    return static_cast<double>(bits >> 11) * 0x1.0p-53;
}

} // namespace demlab
