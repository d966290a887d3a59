#include "studies/sweep.hpp"

#include "common/errors.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <mutex>
#include <system_error>
#include <thread>
#include <unistd.h>
#include <vector>

namespace demlab::studies {
namespace {

class Progress {
public:
    Progress(std::string label, std::size_t total)
        : label_(std::move(label)), total_(total), tty_(::isatty(STDERR_FILENO) == 1),
          start_(std::chrono::steady_clock::now()) {}
    void tick(std::size_t done) {
        if (!tty_) return;
        std::lock_guard lock(mutex_);
        const double s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
        const double rate = s > 0 ? static_cast<double>(done) / s : 0;
        const double left = rate > 0 ? static_cast<double>(total_ - done) / rate : 0;
        fmt::print(stderr, "\r{}: {}/{}  {:.1f}/s  {:.0f} s left   ", label_, done, total_, rate,
                   left);
        if (done == total_) fmt::print(stderr, "\n");
        std::fflush(stderr);
    }

private:
    std::string label_;
    std::size_t total_;
    bool tty_;
    std::chrono::steady_clock::time_point start_;
    std::mutex mutex_;
};

} // namespace

unsigned max_threads() {
    return 4 * std::max(1u, std::thread::hardware_concurrency());
}

unsigned checked_threads(unsigned requested, const std::string& flag) {
    const unsigned cap = max_threads();
    if (requested > threads_refused_above)
        throw InputError(fmt::format("{}: {} threads is more than demlab accepts (at most {}; "
                                     "{} is useful here: 4 x {} hardware threads)",
                                     flag, requested, threads_refused_above, cap, cap / 4));
    if (requested <= cap) return requested;
    fmt::print(stderr,
               "demlab: note: {} {}: using {} threads, the maximum (4 x {} hardware "
               "threads)\n",
               flag, requested, cap, cap / 4);
    return cap;
}

void parallel_for(std::size_t n, const std::function<void(std::size_t)>& job,
                  const std::string& label, unsigned threads) {
    if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
    threads = static_cast<unsigned>(std::min<std::size_t>(std::min(threads, max_threads()), n));
    Progress progress(label, n);
    std::atomic<std::size_t> next{0}, done{0};
    std::atomic<bool> failed{false};
    std::exception_ptr error;
    std::mutex error_mutex;
    auto worker = [&] {
        for (std::size_t i; !failed && (i = next++) < n;) {
            try {
                job(i);
            } catch (...) {
                std::lock_guard lock(error_mutex);
                if (!error) error = std::current_exception();
                failed = true;
            }
            progress.tick(++done);
        }
    };
    std::vector<std::thread> pool;
    pool.reserve(threads);
    for (unsigned t = 1; t < threads; ++t) {
        try {
            pool.emplace_back(worker);
        } catch (const std::system_error& e) {
            // Out of memory for a stack, or of processes: the threads already
            // running (and this one) take all the jobs.
            fmt::print(stderr,
                       "demlab: note: {}: started {} of {} threads ({}); going on with {}\n", label,
                       t, threads, e.what(), t);
            break;
        }
    }
    worker();
    for (auto& t : pool)
        t.join();
    if (error) std::rethrow_exception(error);
}

} // namespace demlab::studies
