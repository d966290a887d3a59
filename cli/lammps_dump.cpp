// A LAMMPS dump read back as a trajectory (lammps_dump.hpp).
#include "cli/lammps_dump.hpp"

#include "common/errors.hpp"

#include <fmt/format.h>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

namespace demlab::cli {
namespace {

struct Reader {
    std::ifstream in;
    std::string path;
    long line = 0;
    std::string text;

    bool next() {
        if (!std::getline(in, text)) return false;
        ++line;
        return true;
    }
    [[noreturn]] void fail(const std::string& what) const {
        throw InputError(fmt::format("{}:{}: {}", path, line, what));
    }
    void expect(const std::string& item) {
        if (!next()) fail(fmt::format("the dump ends where '{}' was expected", item));
        if (text.rfind(item, 0) != 0) fail(fmt::format("expected '{}', got '{}'", item, text));
    }
    double number(const std::string& word) const {
        errno = 0;
        char* end = nullptr;
        const double v = std::strtod(word.c_str(), &end);
        if (word.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(v))
            fail(fmt::format("expected a finite number, got '{}'", word));
        return v;
    }
    long integer(const std::string& word) const {
        errno = 0;
        char* end = nullptr;
        const long v = std::strtol(word.c_str(), &end, 10);
        if (word.empty() || *end != '\0' || errno == ERANGE)
            fail(fmt::format("expected an integer, got '{}'", word));
        return v;
    }
};

std::vector<std::string> words(const std::string& s) {
    std::istringstream is(s);
    std::vector<std::string> w;
    for (std::string x; is >> x;)
        w.push_back(x);
    return w;
}

} // namespace

Trajectory read_lammps_dump(const std::string& path, const Scene& scene, double dt) {
    Reader r;
    r.path = path;
    r.in.open(path);
    if (!r.in) throw InputError(fmt::format("{}: cannot open the LAMMPS dump", path));
    const std::size_t n = scene.bodies.size();
    Trajectory tr;
    tr.dimension = scene.dimension;
    for (const Body& b : scene.bodies)
        tr.ids.push_back(b.id);
    const std::array<const char*, 6> wanted{"x", "y", "z", "vx", "vy", "vz"};
    while (r.next()) {
        if (r.text.empty()) continue;
        if (r.text.rfind("ITEM: TIMESTEP", 0) != 0)
            r.fail(fmt::format("expected 'ITEM: TIMESTEP', got '{}'", r.text));
        if (!r.next()) r.fail("the dump ends after 'ITEM: TIMESTEP'");
        const long step = r.integer(r.text);
        r.expect("ITEM: NUMBER OF ATOMS");
        if (!r.next()) r.fail("the dump ends after 'ITEM: NUMBER OF ATOMS'");
        const long count = r.integer(r.text);
        if (count != static_cast<long>(n))
            r.fail(fmt::format("{} atoms, but scene {} has {} bodies", count, scene.source, n));
        r.expect("ITEM: BOX BOUNDS");
        for (int k = 0; k < 3; ++k)
            if (!r.next()) r.fail("the dump ends inside 'ITEM: BOX BOUNDS'");
        r.expect("ITEM: ATOMS");
        const std::vector<std::string> cols = words(r.text.substr(11));
        int id_col = -1;
        std::array<int, 6> col{-1, -1, -1, -1, -1, -1};
        for (std::size_t c = 0; c < cols.size(); ++c) {
            if (cols[c] == "id") id_col = static_cast<int>(c);
            for (std::size_t k = 0; k < wanted.size(); ++k)
                if (cols[c] == wanted[k]) col[k] = static_cast<int>(c);
        }
        if (id_col < 0) r.fail("the ATOMS line has no column 'id'");
        for (std::size_t k = 0; k < wanted.size(); ++k)
            if (col[k] < 0)
                r.fail(fmt::format("the ATOMS line has no column '{}' (dump custom ... id x y z "
                                   "vx vy vz)",
                                   wanted[k]));
        std::vector<Vec3> xs(n), vs(n);
        std::vector<char> seen(n, 0);
        for (std::size_t a = 0; a < n; ++a) {
            if (!r.next()) r.fail(fmt::format("the dump ends after {} of {} atoms", a, n));
            const std::vector<std::string> w = words(r.text);
            if (w.size() != cols.size())
                r.fail(fmt::format("{} values, expected {} (the ATOMS columns)", w.size(),
                                   cols.size()));
            const long id = r.integer(w[static_cast<std::size_t>(id_col)]);
            if (id < 1 || id > static_cast<long>(n) || seen[static_cast<std::size_t>(id - 1)])
                r.fail(fmt::format("atom id {}: expected each of 1..{} once", id, n));
            const auto i = static_cast<std::size_t>(id - 1);
            seen[i] = 1;
            for (int k = 0; k < 3; ++k) {
                xs[i][k] = r.number(w[static_cast<std::size_t>(col[static_cast<std::size_t>(k)])]);
                vs[i][k] =
                    r.number(w[static_cast<std::size_t>(col[static_cast<std::size_t>(k + 3)])]);
            }
            if (scene.box)
                for (int k = 0; k < 3; ++k) {
                    if (!scene.box->periodic[static_cast<std::size_t>(k)]) continue;
                    const double lo = scene.box->min[k], len = scene.box->max[k] - lo;
                    xs[i][k] -= std::floor((xs[i][k] - lo) / len) * len;
                }
        }
        tr.push(static_cast<double>(step) * dt, xs, vs);
    }
    if (tr.samples() == 0)
        throw InputError(fmt::format("{}: the LAMMPS dump has no snapshot", path));
    return tr;
}

} // namespace demlab::cli
