// Writes a small VTK series for tests/vtk/read_back.py: two frames of bodies
// with values that use every bit of a double (a frame without and one with
// angular velocity), and expected.txt with each value as a hex float so the
// script can compare exactly.
#include "common/vtk.hpp"

#include <fmt/core.h>

#include <cstdio>
#include <random>
#include <string>
#include <vector>

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: vtk_write_sample DIR\n");
        return 2;
    }
    const std::string dir = argv[1];
    std::mt19937_64 rng(7);
    auto value = [&] { // a full-mantissa double of either sign, magnitude up to ~1e3
        return (static_cast<double>(rng() >> 11) * 0x1.0p-53 - 0.5) * 2048.0;
    };
    demlab::VtkSeries series(dir);
    std::string expected;
    const double times[] = {0.0, 0.1 + 1e-17, 1.0 / 3.0};
    const std::size_t counts[] = {5, 17, 1};
    for (int frame = 0; frame < 3; ++frame) {
        const std::size_t n = counts[frame];
        std::vector<demlab::Vec3> x(n), v(n), w(frame == 1 ? n : 0);
        std::vector<double> r(n);
        for (std::size_t i = 0; i < n; ++i) {
            x[i] = {value(), value(), value()};
            v[i] = {value(), value(), value()};
            r[i] = std::abs(value()) * 1e-6;
            if (!w.empty()) w[i] = {value(), value(), value()};
        }
        series.write({times[frame], x, v, r, w});
        expected += fmt::format("frame {:a} {} {}\n", times[frame], n, w.empty() ? 0 : 1);
        for (std::size_t i = 0; i < n; ++i) {
            expected += fmt::format("{:a} {:a} {:a} {:a} {:a} {:a} {:a}", x[i][0], x[i][1], x[i][2],
                                    r[i], v[i][0], v[i][1], v[i][2]);
            if (!w.empty()) expected += fmt::format(" {:a} {:a} {:a}", w[i][0], w[i][1], w[i][2]);
            expected += "\n";
        }
    }
    std::FILE* f = std::fopen((dir + "/expected.txt").c_str(), "w");
    if (f == nullptr || std::fputs(expected.c_str(), f) < 0 || std::fclose(f) != 0) return 1;
    return 0;
}
