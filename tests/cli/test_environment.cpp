// When the environment fails demlab: standard output that cannot be written
// (a full disk: /dev/full) is exit 2 with the reason, never exit 0; thread
// counts above the machine's are capped with a note; threads that cannot be
// created (a memory limit) leave the work to the threads that run.
#include "support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <unistd.h>
#include <vector>

namespace fs = std::filesystem;
using demlab::test::run_demlab;
using demlab::test::slurp;
using demlab::test::source_path;

namespace {

// Runs `sh -c SCRIPT` with demlab's path as $DEMLAB; exit status and stderr.
demlab::test::CommandResult shell(const std::string& script) {
    const fs::path err =
        fs::temp_directory_path() / ("demlab-test-env-" + std::to_string(::getpid()) + ".err");
    const std::string cmd =
        "DEMLAB='" + std::string(DEMLAB_EXE) + "' sh -c '" + script + "' 2>" + err.string();
    const int st = std::system(cmd.c_str());
    demlab::test::CommandResult r{WIFEXITED(st) ? WEXITSTATUS(st) : -1, slurp(err.string())};
    fs::remove(err);
    return r;
}

} // namespace

TEST_CASE("environment: a failed write to standard output is exit 2, not 0") {
    const std::string scene = source_path("data/scenes/danby_elastic.toml");
    for (const std::string& args :
         std::vector<std::string>{"laws", "scene check " + scene, "--help", "run --help"}) {
        const auto r = shell("\"$DEMLAB\" " + args + " > /dev/full");
        INFO(args << "\n" << r.output);
        CHECK(r.status == 2);
        CHECK(r.output.find("demlab: error: writing to standard output failed: No space left on "
                            "device") != std::string::npos);
        // The same command to a working stdout is fine.
        CHECK(shell("\"$DEMLAB\" " + args + " > /dev/null").status == 0);
    }
}

TEST_CASE("environment: --threads above 4 x the hardware threads is capped with a note") {
    const unsigned cap = 4 * std::max(1u, std::thread::hardware_concurrency());
    const fs::path out =
        fs::temp_directory_path() / ("demlab-test-env-cap-" + std::to_string(::getpid()));
    const auto r = run_demlab("study danby --quick --sweep nfm --methods verlet --threads " +
                              std::to_string(cap + 1) + " -o " + out.string());
    INFO(r.output);
    CHECK(r.status == 0);
    CHECK(r.output.find("--threads " + std::to_string(cap + 1) + ": using " + std::to_string(cap) +
                        " threads, the maximum") != std::string::npos);
    CHECK(fs::exists(out / "fits.json"));
    fs::remove_all(out);
}

TEST_CASE("environment: threads that cannot be created leave the jobs to those running") {
    // With 1 GB thread stacks (glibc sizes a thread's stack by the stack
    // limit) under a 2.5 GB address-space limit only two or three threads
    // fit, and the heap keeps room to spare whatever the executable's size
    // (a 30 MB limit with 8 MB stacks left the heap of two threads' jobs to
    // the size of the binary): before, std::thread's std::system_error ended
    // in "terminate called" (exit 134); now the threads started take every
    // job.
#if defined(__SANITIZE_ADDRESS__)
    constexpr bool asan = true;
#elif defined(__has_feature)
    constexpr bool asan = __has_feature(address_sanitizer);
#else
    constexpr bool asan = false;
#endif
    if (asan) {
        // AddressSanitizer reserves terabytes of shadow address space at
        // start-up, so no ASan build starts under an address-space limit.
        WARN("skipped under AddressSanitizer: the address-space limit stops the process itself");
        return;
    }
    const unsigned want = std::min(8u, 4 * std::max(1u, std::thread::hardware_concurrency()));
    const fs::path out =
        fs::temp_directory_path() / ("demlab-test-env-limit-" + std::to_string(::getpid()));
    const fs::path free_out = out.string() + "-free";
    const std::string study = "study danby --quick --sweep nfm --methods verlet --threads " +
                              std::to_string(want) + " -o ";
    REQUIRE(run_demlab(study + free_out.string()).status == 0);
    const auto r = shell("ulimit -s 1000000; ulimit -v 2500000; \"$DEMLAB\" " + study +
                         out.string() + " >/dev/null");
    INFO(r.output);
    CHECK(r.status == 0);
    CHECK(r.output.find("terminate") == std::string::npos);
    CHECK(r.output.find(" of " + std::to_string(want) + " threads (") != std::string::npos);
    CHECK(r.output.find("going on with") != std::string::npos);
    // Every point computed, as without the limit.
    const std::string points = slurp((out / "points.csv").string());
    const std::string free_points = slurp((free_out / "points.csv").string());
    CHECK(std::count(points.begin(), points.end(), '\n') ==
          std::count(free_points.begin(), free_points.end(), '\n'));
    CHECK(std::count(points.begin(), points.end(), '\n') - 1 ==
          static_cast<long>(points.find(",ok\n") == std::string::npos ? -1 : [&] {
              long n = 0;
              for (std::size_t at = 0; (at = points.find(",ok\n", at)) != std::string::npos; ++at)
                  ++n;
              return n;
          }()));
    fs::remove_all(out);
    fs::remove_all(free_out);
}
