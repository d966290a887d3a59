// The words of `pair_coeff I J LAW key value ...` for pair_style demlab,
// turned into a demlab law (common/laws.hpp) through the one law registry
// (common/law_registry.hpp), with no LAMMPS type: the pair style turns the
// InputError of a bad word into a LAMMPS error, and `demlab export lammps`
// writes what this reads (pair_law_words).
//
//   LAW [PARAM VALUE]... [end overlap|force] [restitution E [speed V]]
//
// PARAM: every parameter of the law by its registry name (`demlab laws`);
// those with a default may be left out. `restitution E` replaces the damping
// parameter by the value that gives restitution E, calibrated by demlab's
// reference solver exactly as `demlab run` calibrates a detected rule: for
// tsuji only, whose restitution depends on its damping alone (not on the
// pair's mass, stiffness or impact speed), so one value serves every pair
// of the two types.
#pragma once
#include "common/laws.hpp"

#include <optional>
#include <span>
#include <string>

namespace demlab::lammps {

struct PairLaw {
    Law law;
    std::optional<double> target_restitution{}; // `restitution E` (already calibrated into law)
    double achieved_restitution = 0;            // by the reference, at the calibration speed
    double calibration_speed = 1.0;             // m/s
};

/// Parses the words after the two type ranges; throws InputError naming
/// the keyword and what was expected. Calibrates a target restitution.
PairLaw parse_pair_law(std::span<const std::string> words);

/// The words parse_pair_law reads back to the same law (17 significant
/// digits): LAW PARAM VALUE ... [end force].
std::string pair_law_words(const Law& law);

} // namespace demlab::lammps
