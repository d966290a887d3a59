// Checked counts and the memory budget (budget.hpp).
#include "common/budget.hpp"
#include "common/sample_budget.hpp"

#include "common/errors.hpp"

#include <fmt/core.h>

#include <cmath>
#include <unistd.h>

namespace demlab {

std::int64_t checked_count(double n, std::string_view what) {
    if (!std::isfinite(n) || n < 0 || n > static_cast<double>(max_count))
        throw InputError(fmt::format("{}: {:.3g} is not a count this machine can run (expected a "
                                     "whole number from 0 to {:.3g})",
                                     what, n, static_cast<double>(max_count)));
    return static_cast<std::int64_t>(n);
}

std::int64_t count_of(double span, double step, std::string_view what) {
    if (!(std::isfinite(span) && std::isfinite(step) && step > 0 && span >= 0))
        throw InputError(fmt::format("{}: {:g} / {:g} is not a finite count", what, span, step));
    return checked_count(std::ceil(span / step - 1e-9), what);
}

double physical_memory_bytes() {
    const long pages = ::sysconf(_SC_PHYS_PAGES), size = ::sysconf(_SC_PAGE_SIZE);
    if (pages <= 0 || size <= 0) return 0;
    return static_cast<double>(pages) * static_cast<double>(size);
}

double default_max_memory_bytes() {
    const double p = physical_memory_bytes();
    return p > 0 ? 0.5 * p : 8e9;
}

double memory_budget(double given_bytes) {
    return given_bytes > 0 ? given_bytes : default_max_memory_bytes();
}

double trajectory_bytes(std::int64_t samples, std::size_t bodies, int dimension) {
    // stored: t (8 B) and x, v (2 x 3 doubles) per body; CSV: ~25 characters
    // per number (17 digits, exponent, separator) for t and 2 d per body.
    const double b = static_cast<double>(bodies);
    const double per_sample = 8 + 48 * b + 25 * (1 + 2 * dimension * b);
    return static_cast<double>(samples) * per_sample;
}

std::string gigabytes(double bytes) {
    return fmt::format("{:.3g} GB", bytes / 1e9);
}

namespace {
void refuse_over_budget(double samples, std::size_t bodies, int dimension, double max_bytes,
                        const std::string& source) {
    const double need = samples * trajectory_bytes(1, bodies, dimension);
    const double budget = memory_budget(max_bytes);
    if (need <= budget) {
        (void)checked_count(samples, source);
        return;
    }
    throw InputError(fmt::format(
        "{}: {:.6g} samples of {} bodies need an estimated {} (trajectory and its CSV), more than "
        "the memory budget of {} ({}; give a larger sample interval, or raise the budget with "
        "--max-memory GB)",
        source, samples, bodies, gigabytes(need), gigabytes(budget),
        max_bytes > 0 ? "--max-memory"
                      : fmt::format("default: half of the machine's {}",
                                    gigabytes(physical_memory_bytes()))));
}

} // namespace

void check_trajectory_memory(std::int64_t samples, std::size_t bodies, int dimension,
                             double max_bytes, const std::string& source) {
    refuse_over_budget(static_cast<double>(samples), bodies, dimension, max_bytes, source);
}

void check_sample_memory(double end_time, double sample_dt, std::size_t bodies, int dimension,
                         double max_bytes, const std::string& source) {
    if (!(std::isfinite(end_time) && std::isfinite(sample_dt) && sample_dt > 0 && end_time >= 0))
        throw InputError(fmt::format("{}: expected a sample interval > 0 s", source));
    // k * sample_dt below end_time, then end_time itself (sample_times)
    refuse_over_budget(std::ceil(end_time / sample_dt - 1e-9) + 1, bodies, dimension, max_bytes,
                       source);
}

} // namespace demlab
