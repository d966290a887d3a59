#include "cli/option_checks.hpp"

#include <fmt/core.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace demlab::cli {

CLI::Validator in_range(double lo, double hi) {
    const std::string range = fmt::format("[{:g}, {:g}]", lo, hi);
    return CLI::Validator(
        [lo, hi, range](std::string& text) -> std::string {
            const char* begin = text.c_str();
            char* end = nullptr;
            errno = 0;
            const double v = std::strtod(begin, &end);
            if (end == begin || *end != '\0') return {}; // not a number: the conversion says so
            if (std::isnan(v) || v < lo || v > hi)
                return fmt::format("expected a number in {}, got {}", range, text);
            return {};
        },
        "in " + range, "in_range");
}

} // namespace demlab::cli
