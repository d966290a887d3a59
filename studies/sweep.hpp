// Sweeps (studies, tradeoff, regress) run their independent points on all
// cores and show progress on a terminal: count, rate, time left. Quiet
// when stderr is not a terminal.
#pragma once
#include <cstddef>
#include <functional>
#include <string>

namespace demlab::studies {

/// The most threads a sweep starts: 4 x the hardware threads. The jobs are
/// CPU-bound, so more threads than cores only add stacks and switching; 4x
/// leaves room for a machine whose core count is under-reported.
unsigned max_threads();

/// A --threads (or --jobs) value above this is refused as absurd (exit 2).
inline constexpr unsigned threads_refused_above = 1024;

/// The thread count to use for the value of `flag`: 0 stays 0 (all cores);
/// above threads_refused_above an InputError naming the flag, the value and
/// the maximum; above max_threads() max_threads(), with a note on stderr.
unsigned checked_threads(unsigned requested, const std::string& flag);

/// Calls job(i) for i in [0, n) on `threads` threads (0: all cores), at most
/// max_threads() and at most n (a thread without a job does nothing).
/// A thread that cannot be created (std::system_error: out of memory or of
/// processes) is reported on stderr and the jobs run on the threads already
/// started, at least the calling one. Each job must write only its own slot
/// of the caller's results. The first exception thrown by a job is rethrown
/// after every thread has stopped (remaining jobs are skipped).
void parallel_for(std::size_t n, const std::function<void(std::size_t)>& job,
                  const std::string& label, unsigned threads = 0);

} // namespace demlab::studies
