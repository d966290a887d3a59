// The reference on common starts (issue 14, item 3): lattices released
// from rest, pairs moving in lockstep and resting stacks. Their root
// functions are identically 0 (the overlap rate of two bodies in lockstep)
// or cross together; CVODE stopped with CV_ILL_INPUT ("Root found at and
// very near t") on the 3x3 lattice and lost the upper onset of the stack
// (reported 4 ms late, when the closest approach fired). Each scene must
// complete with every event once and in order, agree with the symmetry of
// the scene, and with the engine (verlet at a small step).
#include "common/scene.hpp"
#include "dem/engine.hpp"
#include "reference/solver.hpp"
#include "support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

using namespace demlab;

namespace {

Scene scene(const std::string& name) {
    return read_scene(test::source_path("tests/data/common-starts/" + name + ".toml"));
}

// Events in time order, and per contact the cycle onset, max, separation
// (each once per episode; the last episode may be open).
void check_events(const Result& r) {
    for (std::size_t i = 1; i < r.events.size(); ++i)
        CHECK(r.events[i - 1].t <= r.events[i].t);
    std::map<PairKey, EventKind> last;
    for (const Event& e : r.events) {
        const auto it = last.find(e.pair);
        const EventKind expected = it == last.end()                       ? EventKind::onset
                                   : it->second == EventKind::onset       ? EventKind::max_overlap
                                   : it->second == EventKind::max_overlap ? EventKind::separation
                                                                          : EventKind::onset;
        CAPTURE(e.t, e.pair.a, e.pair.b, to_string(e.kind));
        CHECK(e.kind == expected);
        last[e.pair] = e.kind;
    }
    for (const Episode& e : r.episodes) {
        CHECK(e.onset <= e.t_max_overlap);
        if (!std::isnan(e.separation)) CHECK(e.t_max_overlap <= e.separation);
    }
}

std::vector<Episode> of_contact(const Result& r, const PairKey& c) {
    std::vector<Episode> v;
    for (const Episode& e : r.episodes)
        if (e.pair == c) v.push_back(e);
    return v;
}

PairKey contact_index(const Scene& s, const std::string& a, const std::string& b) {
    for (const Contact& c : s.contacts)
        if (s.id_a(c.key()) == a && s.id_b(c.key()) == b) return c.key();
    FAIL("no contact " << a << "-" << b);
    return {};
}

// Episodes of two contacts that the scene's symmetry makes equal: equal
// counts, and times and overlaps equal to the solver's accuracy (the
// columns see bitwise equal forces, so in fact equal to rounding).
void check_same(const Result& r, const PairKey& c1, const PairKey& c2, double tc) {
    const auto a = of_contact(r, c1), b = of_contact(r, c2);
    REQUIRE(a.size() == b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
        CHECK(std::abs(a[i].onset - b[i].onset) <= 1e-10 * tc);
        CHECK(std::abs(a[i].t_max_overlap - b[i].t_max_overlap) <= 1e-10 * tc);
        CHECK(std::abs(a[i].max_overlap - b[i].max_overlap) <= 1e-10 * a[i].max_overlap);
    }
}

// Largest position difference over the common samples.
double max_position_difference(const Result& a, const Result& b) {
    double d = 0;
    const std::size_t n = std::min(a.trajectory.samples(), b.trajectory.samples());
    REQUIRE(n == a.trajectory.samples());
    for (std::size_t s = 0; s < n; ++s)
        for (std::size_t i = 0; i < a.trajectory.bodies(); ++i)
            d = std::max(d, (a.trajectory.pos(s, i) - b.trajectory.pos(s, i)).norm());
    return d;
}

Result verlet(const Scene& s, double dt) {
    dem::Options o;
    o.method = "verlet";
    o.dt = dt;
    return dem::run(s, o);
}

} // namespace

TEST_CASE("common starts: a 3x3 lattice released from rest above a floor") {
    const Scene s = scene("lattice_3x3");
    reference::Report rep;
    const Result r = reference::solve(s, reference::Options{}, &rep); // threw CV_ILL_INPUT
    check_events(r);
    CHECK(rep.diagnostics.zero_root_restarts > 0); // the lockstep rates were met
    // The three columns are identical: their floor and vertical contacts
    // have identical episodes (names b<column><row>0).
    const double tc = 1e-3; // order of the Hertz contacts here (k 1e6, m 0.01, ~1 m/s)
    for (const char* row : {"0", "1"}) {
        const std::string up = row == std::string("0") ? "1" : "2";
        const PairKey c0 = contact_index(s, std::string("b0") + row + "0", "b0" + up + "0");
        for (const char* col : {"1", "2"})
            check_same(r, c0,
                       contact_index(s, std::string("b") + col + row + "0",
                                     std::string("b") + col + up + "0"),
                       tc);
    }
    const PairKey f0 = contact_index(s, "b000", "floor");
    REQUIRE_FALSE(of_contact(r, f0).empty());
    check_same(r, f0, contact_index(s, "b100", "floor"), tc);
    check_same(r, f0, contact_index(s, "b200", "floor"), tc);
    // The engine: verlet's error is O(dt^2) in flight and O(dt) at a
    // contact's onset (the step that first overlaps), a position error of
    // about v dt = 1e-6 m per contact at dt = 1e-6 s and 1 m/s; tens of
    // contacts before the end, so 1e-4 m (1% of a radius) is a bound with
    // margin that still catches a lost or doubled contact (a lost one
    // leaves the bodies passing through each other: centimetres).
    const Result e = verlet(s, 1e-6);
    CHECK(e.episodes.size() == r.episodes.size());
    CHECK(max_position_difference(r, e) <= 1e-4);
}

TEST_CASE("common starts: a 2x2x2 lattice released from rest above a floor") {
    const Scene s = scene("lattice_2x2x2");
    const Result r = reference::solve(s, reference::Options{});
    check_events(r);
    const PairKey f0 = contact_index(s, "b000", "floor");
    for (const char* b : {"b100", "b001", "b101"})
        check_same(r, f0, contact_index(s, b, "floor"), 1e-3);
    const Result e = verlet(s, 1e-6);
    CHECK(e.episodes.size() == r.episodes.size());
    CHECK(max_position_difference(r, e) <= 1e-4);
}

TEST_CASE("common starts: two bodies in lockstep with a contact declared between them") {
    const Scene s = scene("lockstep_pair");
    const Result r = reference::solve(s, reference::Options{});
    check_events(r);
    const PairKey ab = contact_index(s, "A", "B");
    CHECK(of_contact(r, ab).empty()); // they never touch
    const PairKey a = contact_index(s, "A", "floor"), b = contact_index(s, "B", "floor");
    REQUIRE(of_contact(r, a).size() == 1);
    check_same(r, a, b, 1e-3);
    const Result e = verlet(s, 1e-6);
    CHECK(e.episodes.size() == r.episodes.size());
    CHECK(max_position_difference(r, e) <= 1e-5);
}

TEST_CASE("common starts: a resting stack released exactly touching") {
    // Both overlaps start at 0 at rest; the upper pair's overlap, rate and
    // relative acceleration are all 0 (both fall freely until the floor
    // pushes): its engagement root starts at 0, which CVODE sets aside until
    // it is non-zero at a step end, so the onset was lost. Now it is guarded
    // (Pair::guard) and found within the first 1e-4 s.
    const Scene s = scene("resting_stack");
    reference::Report rep;
    const Result r = reference::solve(s, reference::Options{}, &rep);
    check_events(r);
    CHECK(rep.diagnostics.guarded_boundaries >= 1);
    const PairKey up = contact_index(s, "low", "high");
    const auto eps_up = of_contact(r, up);
    REQUIRE_FALSE(eps_up.empty());
    // The overlap grows like t^3.5 at first (below 1e-16 m for ~1e-5 s):
    // the onset is where it leaves the rounding band, early in the fall
    // of the first 4 ms it took before.
    CHECK(eps_up[0].onset < 1e-4);
    // The engine at 1e-6 s: bounded as for the lattices (few contacts).
    const Result e = verlet(s, 1e-6);
    CHECK(e.episodes.size() == r.episodes.size());
    CHECK(max_position_difference(r, e) <= 1e-5);
}

TEST_CASE("common starts: two bodies in lockstep and a third pair declared") {
    const Scene s = scene("lockstep_third_pair");
    reference::Report rep;
    const Result r = reference::solve(s, reference::Options{}, &rep); // threw CV_ILL_INPUT
    check_events(r);
    CHECK(rep.diagnostics.zero_root_restarts > 0);
    CHECK(of_contact(r, contact_index(s, "A", "B")).empty());
    REQUIRE(of_contact(r, contact_index(s, "A", "C")).size() == 1);
    const Result e = verlet(s, 1e-6);
    CHECK(e.episodes.size() == r.episodes.size());
    CHECK(max_position_difference(r, e) <= 1e-5);
}
