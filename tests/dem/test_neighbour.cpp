// The neighbour search against a brute-force O(N^2) list, exactly: mono- and
// polydisperse (radius ratio 10), 2-D and 3-D, every combination of periodic
// axes, bodies on and near the box's faces and corners; the rebuild
// criterion, the wall candidates, the reordering and the input errors.
#include "common/errors.hpp"
#include "dem/neighbour.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <random>
#include <string>

using namespace demlab;
using namespace demlab::dem;

namespace {

struct Bed {
    std::vector<double> x, y, z, r;
    SpheresView view() const { return {x, y, z, r}; }
};

double uniform(std::mt19937_64& g) {
    return static_cast<double>(g() >> 11) * 0x1.0p-53;
}

// n bodies in box; radii in [rmax / ratio, rmax] (log-uniform); a quarter of
// them on or within a skin of a face, an edge or a corner, and on periodic
// axes some up to two box lengths outside.
Bed random_bed(std::size_t n, int dim, const dem::Box& box, double rmax, double ratio, double skin,
               std::uint64_t seed) {
    std::mt19937_64 g(seed);
    Bed b;
    double* axes[3] = {nullptr, nullptr, nullptr};
    b.x.resize(n), b.y.resize(n), b.r.resize(n);
    if (dim == 3) b.z.resize(n);
    axes[0] = b.x.data(), axes[1] = b.y.data(), axes[2] = dim == 3 ? b.z.data() : nullptr;
    for (std::size_t i = 0; i < n; ++i) {
        b.r[i] = rmax * std::pow(ratio, -uniform(g));
        const int kind = static_cast<int>(g() % 8);
        for (int a = 0; a < dim; ++a) {
            const double lo = box.min[a], hi = box.max[a], len = hi - lo;
            double v = lo + len * uniform(g);
            if (kind == 1 || kind == 2) { // near a face, edge or corner (per axis)
                const int side = static_cast<int>(g() % 3);
                if (side == 0) v = lo + skin * uniform(g);
                if (side == 1) v = hi - skin * uniform(g);
            }
            if (kind == 3 && a == 0) v = g() % 2 ? lo : hi; // exactly on a face
            if (box.periodic[static_cast<std::size_t>(a)] && kind == 4)
                v += len * static_cast<double>(static_cast<int>(g() % 5) - 2);
            axes[a][i] = v;
        }
    }
    return b;
}

std::vector<Candidate> brute_force(const Bed& b, int dim, const dem::Box& box, double skin) {
    std::vector<Candidate> out;
    std::size_t ambiguous = 0;
    const std::size_t n = b.r.size();
    const Vec3 len = box.max - box.min;
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = i + 1; j < n; ++j) {
            const double cut = b.r[i] + b.r[j] + skin;
            const double d0[3] = {b.x[j] - b.x[i], b.y[j] - b.y[i],
                                  dim == 3 ? b.z[j] - b.z[i] : 0.0};
            int found = 0;
            Candidate c{static_cast<std::int32_t>(i), static_cast<std::int32_t>(j), {0, 0, 0}};
            // Around the nearest image on each periodic axis.
            int k0[3] = {0, 0, 0}, kr[3] = {0, 0, 0};
            for (int a = 0; a < 3; ++a)
                if (box.periodic[static_cast<std::size_t>(a)]) {
                    k0[a] = -static_cast<int>(std::lround(d0[a] / len[a]));
                    kr[a] = 1;
                }
            for (int a = k0[0] - kr[0]; a <= k0[0] + kr[0]; ++a)
                for (int bb = k0[1] - kr[1]; bb <= k0[1] + kr[1]; ++bb)
                    for (int cc = k0[2] - kr[2]; cc <= k0[2] + kr[2]; ++cc) {
                        const double dx = d0[0] + a * len[0], dy = d0[1] + bb * len[1],
                                     dz = d0[2] + cc * len[2];
                        if (dx * dx + dy * dy + dz * dz < cut * cut) {
                            ++found;
                            c.image = {static_cast<std::int8_t>(a), static_cast<std::int8_t>(bb),
                                       static_cast<std::int8_t>(cc)};
                        }
                    }
            if (found > 1) ++ambiguous; // the box is long enough for one image per pair
            if (found == 1) out.push_back(c);
        }
    REQUIRE(ambiguous == 0);
    return out;
}

std::string describe(const dem::Box& box, int dim, double ratio) {
    return std::to_string(dim) + "-D, ratio " + std::to_string(ratio) + ", periodic " +
           std::to_string(box.periodic[0]) + std::to_string(box.periodic[1]) +
           std::to_string(box.periodic[2]);
}

} // namespace

TEST_CASE("the neighbour list equals the brute-force list on random beds") {
    for (int dim : {2, 3})
        for (double ratio : {1.0, 10.0})
            for (int mask = 0; mask < (1 << dim); ++mask)
                for (std::uint64_t seed : {1u, 2u}) {
                    dem::Box box;
                    box.min = {-0.3, 0.1, 2.0};
                    box.max = {0.9, 1.0, 2.7};
                    if (dim == 2) box.min[2] = box.max[2] = 0;
                    for (int a = 0; a < dim; ++a)
                        box.periodic[static_cast<std::size_t>(a)] = (mask >> a) & 1;
                    const double rmax = 0.04, skin = 0.01;
                    const std::size_t n = dim == 3 ? 900 : 500;
                    const Bed bed = random_bed(n, dim, box, rmax, ratio, skin, seed);
                    NeighbourSettings set;
                    set.dimension = dim;
                    set.skin = skin;
                    set.box = box;
                    set.merge_sparse_levels = false; // every level, however sparse
                    NeighbourSearch search(set);
                    const auto want = brute_force(bed, dim, box, skin);
                    INFO(describe(box, dim, ratio) << ", seed " << seed);
                    const auto& got = search.build(bed.view());
                    REQUIRE(got.size() == want.size());
                    CHECK(got == want);
                    CHECK((search.stats().levels > 1) == (ratio > 1));
                    // So do the default grid and a single-level grid.
                    set.merge_sparse_levels = true;
                    CHECK(NeighbourSearch(set).build(bed.view()) == want);
                    set.max_levels = 1;
                    NeighbourSearch flat(set);
                    CHECK(flat.build(bed.view()) == want);
                    // A rebuild with the same object (buffers reused) agrees.
                    CHECK(search.build(bed.view()) == want);
                }
}

TEST_CASE("without a box the bodies' bounding box is used") {
    const dem::Box unit{{0, 0, 0}, {1, 1, 1}, {false, false, false}};
    const Bed bed = random_bed(700, 3, unit, 0.05, 3.0, 0.02, 9);
    NeighbourSettings set;
    set.skin = 0.02;
    NeighbourSearch search(set);
    CHECK(search.build(bed.view()) == brute_force(bed, 3, unit, 0.02));
    // All bodies on one plane: a zero-length axis.
    Bed flat = bed;
    std::fill(flat.z.begin(), flat.z.end(), 0.5);
    CHECK(search.build(flat.view()) == brute_force(flat, 3, unit, 0.02));
}

TEST_CASE("the rebuild criterion is a displacement of more than half the skin") {
    const dem::Box unit{{0, 0, 0}, {1, 1, 1}, {false, false, false}};
    for (int dim : {2, 3}) {
        Bed bed = random_bed(100, dim, unit, 0.01, 1.0, 0.0, 3);
        const Bed start = bed;
        const double skin = 0.004;
        CHECK_FALSE(needs_rebuild(bed.view(), start.x, start.y, start.z, skin));
        CHECK(max_displacement_sq(bed.view(), start.x, start.y, start.z) == 0);
        // Every body moves a little less than half the skin, diagonally.
        const double step = 0.49 * skin / std::sqrt(static_cast<double>(dim));
        for (std::size_t i = 0; i < 100; ++i) {
            bed.x[i] += step, bed.y[i] -= step;
            if (dim == 3) bed.z[i] += step;
        }
        CHECK_FALSE(needs_rebuild(bed.view(), start.x, start.y, start.z, skin));
        bed.y[57] -= 0.02 * skin; // one body past half the skin
        CHECK(needs_rebuild(bed.view(), start.x, start.y, start.z, skin));
        if (dim == 3)
            CHECK_THROWS_AS(max_displacement_sq(bed.view(), start.x, start.y, {}), InputError);
    }
}

TEST_CASE("wall candidates are the bodies within radius plus skin of a plane") {
    const std::vector<double> x = {0.5, 0.5, 0.5, 0.5, 3.0},
                              y = {0.1 + 0.0099, 0.1 + 0.0101, -0.2, 0.9, 0.1}, z = {0, 0, 0, 0, 0},
                              r = {0.1, 0.1, 0.1, 0.1, 0.1};
    Wall floor{"floor", {0, 0, 0}, {0, 1, 0}};
    Wall roof{"roof", {0, 1, 0}, {0, -1, 0}, 1.0};
    const std::vector<Wall> walls = {floor, roof};
    const auto got = wall_candidates({x, y, z, r}, walls, 0.01);
    // Body 1 is just beyond reach, body 2 behind the floor (penetrated),
    // body 4 beyond the roof's half width.
    const std::vector<WallCandidate> want = {{0, 0}, {2, 0}, {3, 1}, {4, 0}};
    CHECK(got == want);
}

TEST_CASE("the locality order is a permutation that brings neighbours together") {
    for (int dim : {2, 3}) {
        const dem::Box unit{{0, 0, 0}, {1, 1, dim == 3 ? 1.0 : 0.0}, {false, false, false}};
        const Bed bed = random_bed(4000, dim, unit, 0.01, 2.0, 0.0, 5);
        const auto order = locality_order(bed.view(), dim, 0.02);
        auto sorted = order;
        std::sort(sorted.begin(), sorted.end());
        std::vector<std::int32_t> iota(order.size());
        std::iota(iota.begin(), iota.end(), 0);
        REQUIRE(sorted == iota);
        // Mean index distance of candidate pairs before and after.
        NeighbourSettings set;
        set.dimension = dim;
        set.skin = 0.005;
        NeighbourSearch search(set);
        const auto before = search.build(bed.view());
        Bed moved = bed;
        for (std::size_t k = 0; k < order.size(); ++k) {
            const auto o = static_cast<std::size_t>(order[k]);
            moved.x[k] = bed.x[o], moved.y[k] = bed.y[o], moved.r[k] = bed.r[o];
            if (dim == 3) moved.z[k] = bed.z[o];
        }
        const auto after = search.build(moved.view());
        REQUIRE(after.size() == before.size());
        auto spread = [](const std::vector<Candidate>& l) {
            double s = 0;
            for (const auto& c : l)
                s += c.j - c.i;
            return s / static_cast<double>(l.size());
        };
        INFO(dim << "-D: mean j - i before " << spread(before) << ", after " << spread(after));
        CHECK(spread(after) * 5 < spread(before));
    }
}

TEST_CASE("bad input to the neighbour search is an InputError naming the key") {
    struct Case {
        const char* what;
        std::function<void()> run;
        const char* message;
    };
    const std::vector<double> one = {0.5}, rad = {0.1}, nan = {NAN};
    const dem::Box box{{0, 0, 0}, {1, 1, 1}, {true, false, false}};
    auto build = [](NeighbourSettings s, std::vector<double> x, std::vector<double> r) {
        NeighbourSearch search(std::move(s));
        const std::vector<double> y(x.size(), 0.5), z(x.size(), 0.5);
        search.build({x, y, z, r});
    };
    const std::vector<Case> cases = {
        {"periodic axis too short",
         [&] {
             build({3, 0.2, box}, one, {0.15});
         },
         "`periodic`"},
        {"centre outside a non-periodic axis",
         [&] {
             NeighbourSearch s({3, 0.0, box});
             const std::vector<double> y = {1.2}, z = {0.5};
             s.build({one, y, z, rad});
         },
         "outside the `box`"},
        {"not finite",
         [&] {
             build({3, 0.0, box}, nan, rad);
         },
         "finite"},
        {"radius zero",
         [&] {
             build({3, 0.0, box}, one, {0.0});
         },
         "radius > 0"},
        {"dimension",
         [&] {
             NeighbourSearch s({4, 0.0, box});
         },
         "dimension"},
        {"negative skin",
         [&] {
             NeighbourSearch s({3, -1.0, box});
         },
         "skin"},
        {"empty box",
         [&] {
             NeighbourSearch s({3, 0.0, dem::Box{{0, 0, 0}, {1, 0, 1}}});
         },
         "`box`"},
        {"2-D periodic z",
         [&] {
             NeighbourSearch s({2, 0.0, dem::Box{{0, 0, 0}, {1, 1, 0}, {false, false, true}}});
         },
         "`periodic`"},
        {"memory budget",
         [&] {
             build({3, 0.0, box, 8, 1000}, std::vector<double>(100, 0.5),
                   std::vector<double>(100, 0.01));
         },
         "memory budget"},
        {"far outside a periodic box",
         [&] {
             build({3, 0.0, box}, {500.0}, rad);
         },
         "box lengths outside"},
    };
    for (const Case& c : cases) {
        INFO(c.what);
        bool threw = false;
        try {
            c.run();
        } catch (const InputError& e) {
            threw = true;
            CHECK_THAT(e.what(), Catch::Contains(c.message));
        }
        CHECK(threw);
    }
}
