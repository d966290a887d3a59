// Checks of option values shared by the commands, with messages that print
// numbers as the user would write them ("[1e-09, 0.1]", not CLI11's
// "0.000000 to 0.100000").
#pragma once
#include <CLI/CLI.hpp>

namespace demlab::cli {

/// Accepts a number in [lo, hi]; otherwise "OPTION: expected a number in
/// [lo, hi], got V" (numbers printed with %g). Text that is not a number is
/// left to the option's conversion, which names the type expected.
CLI::Validator in_range(double lo, double hi);

} // namespace demlab::cli
