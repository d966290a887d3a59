// libFuzzer target: the table-file reader (common/table_file_io.cpp) either
// returns a table it has checked or throws InputError. Anything else (a
// crash, another exception, a sanitizer report) is a bug, and so is a table
// it accepts that breaks what its readers in dem/ rely on: grids the size
// of their axes, a curve of >= 4 increasing samples, lookups inside the
// arrays.
//
// The reader takes a path: the input is written to an in-memory file
// (memfd) and read back through /proc/self/fd, so no disk is touched.
#include "common/errors.hpp"
#include "common/table_file.hpp"

#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <string>

namespace {

using namespace demlab::table;

const std::string& memfile(const std::uint8_t* data, std::size_t size) {
    static const int fd = memfd_create("fuzz_table_file", 0);
    static const std::string path = "/proc/self/fd/" + std::to_string(fd);
    if (fd < 0 || ftruncate(fd, 0) != 0) std::abort();
    std::size_t done = 0;
    while (done < size) {
        const ssize_t n = pwrite(fd, data + done, size - done, static_cast<off_t>(done));
        if (n <= 0) std::abort();
        done += static_cast<std::size_t>(n);
    }
    return path;
}

void check(const Curve& c) {
    const std::size_t n = c.t.size();
    if (n < 4 || c.x.size() != n || c.v.size() != n || c.z.size() != n) std::abort();
    for (std::size_t i = 1; i < n; ++i)
        if (!(c.t[i] > c.t[i - 1])) std::abort();
    // What the curve lookups do: the segment is inside the arrays.
    for (double t : {-1.0, 0.0, 0.5 * c.t.back(), c.t.back(), 2 * c.t.back()}) {
        if (curve_segment(c, t) + 1 >= n) std::abort();
        (void)curve_state(c, t);
    }
}

void check(const Grid& g) {
    const std::size_t n = static_cast<std::size_t>(g.x.n) * static_cast<std::size_t>(g.v.n);
    if (g.x.n < 4 || g.v.n < 4 || g.dv.size() != n || g.dx.size() != n) std::abort();
    // Interpolation at the grid's corners and centre reads inside the arrays.
    for (double u : {0.0, 0.5, 1.0})
        for (double w : {0.0, 0.5, 1.0}) {
            const double x = g.x_of(g.x.lo + u * (g.x.hi() - g.x.lo));
            const double v = g.v_of(g.v.lo + w * (g.v.hi() - g.v.lo));
            (void)interpolate(g, x, v);
        }
}

void check(const MotionTable& t) {
    check(t.contact);
    check(t.onset);
    check(t.curve);
    if (t.x_sep.size() != static_cast<std::size_t>(t.contact.v.n)) std::abort();
    for (double x : {0.0, 0.5 * t.x_max, t.x_max})
        for (double v : {-t.v_max, 0.0, t.v_max})
            (void)table_covers(t, x, v);
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string& path = memfile(data, size);
    try {
        (void)describe(path); // any kind, checked fully
    } catch (const demlab::InputError&) {
    }
    try {
        check(read_motion_table(path));
    } catch (const demlab::InputError&) {
    }
    try {
        check(read_curve(path));
    } catch (const demlab::InputError&) {
    }
    return 0;
}
