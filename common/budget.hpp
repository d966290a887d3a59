// Resource budgets: every count derived from user numbers (steps, samples,
// sweep points, repeats) is computed here in checked arithmetic and bounded
// before anything is allocated, so a tiny step or sample interval is refused
// with a message (exit 2) instead of overflowing a cast or running out of
// memory. Budgets and their flags: docs/robustness.md "Resource budgets and
// blow-ups".
#pragma once
#include <cstdint>
#include <string>
#include <string_view>

namespace demlab {

/// Largest count any budgeted quantity may have (2^62): far beyond every
/// budget, and small enough that count * small factor cannot overflow.
inline constexpr std::int64_t max_count = std::int64_t{1} << 62;

/// Default of --max-steps: 1e9 steps. At step_seconds_per_contact the
/// default allows a one-contact run of ~20 s and refuses a mistyped step
/// (1e-19 s) at once.
inline constexpr std::int64_t default_max_steps = 1'000'000'000;

/// Points of one study sweep at most (each point is a run).
inline constexpr int max_study_points = 100'000;
/// Free steps before the impact of a Danby point at most (a point runs ~3x as many steps).
inline constexpr int max_free_steps = 1'000'000;
/// Wall-time repeats per point at most.
inline constexpr int max_repeats = 1000;

/// Time an engine step is assumed to cost, per contact (for estimates in
/// messages; bench_engine's figures are in docs/schemes.md).
inline constexpr double step_seconds_per_contact = 20e-9;

/// ceil(span / step) (less 1e-9, so that an exact multiple is not rounded
/// up), checked: `what` names the quantity in the message. Throws InputError
/// when span / step is not finite, negative, or above max_count.
std::int64_t count_of(double span, double step, std::string_view what);

/// A count given as a double (e.g. a product of counts), checked the same way.
std::int64_t checked_count(double n, std::string_view what);

/// Physical memory of the machine in bytes (sysconf); 0 when unknown.
double physical_memory_bytes();
/// The memory budget when none is given: half of physical memory (8 GB when unknown).
double default_max_memory_bytes();
/// `given` if > 0, else the default.
double memory_budget(double given_bytes);

/// Estimated bytes for `samples` samples of `bodies` bodies: the stored
/// trajectory (t, x, v) plus its CSV text.
double trajectory_bytes(std::int64_t samples, std::size_t bodies, int dimension);

/// Refuses (InputError) `samples` samples of `bodies` bodies when their
/// estimated memory exceeds `max_bytes` (0: the default budget). `source`
/// names where the sample interval came from ("--sample 1e-30 s" or
/// "FILE: sample_interval = 1e-12 s").
void check_trajectory_memory(std::int64_t samples, std::size_t bodies, int dimension,
                             double max_bytes, const std::string& source);

/// Bytes as "1.5 GB" for messages.
std::string gigabytes(double bytes);

} // namespace demlab
