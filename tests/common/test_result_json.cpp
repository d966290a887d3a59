// The one JSON codec of a Result (common/result_json.hpp): every field
// round-trips bit for bit through the text, and a missing or garbled entry
// is an InputError naming the file and the key.
#include "common/errors.hpp"
#include "common/result_json.hpp"

#include <catch2/catch.hpp>

#include <bit>
#include <cstdint>
#include <limits>
#include <random>
#include <string>

using namespace demlab;
using nlohmann::json;

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

bool same(double a, double b) {
    return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b) ||
           (std::isnan(a) && std::isnan(b));
}

// A Result with every field away from its default, and doubles that are
// hard to print: thirds, subnormals, -0, extremes, infinities and NaN.
Result full_result() {
    Result r;
    Trajectory& t = r.trajectory;
    t.dimension = 2;
    t.ids = {"ball", "floor"};
    std::mt19937_64 bits(15);
    auto any_double = [&] {
        double d;
        do
            d = std::bit_cast<double>(bits());
        while (!std::isfinite(d));
        return d;
    };
    const double hard[] = {
        1.0 / 3,  -0.0, 5e-324, 2.2250738585072009e-308, std::numeric_limits<double>::max(),
        0.1 + 0.2};
    for (int s = 0; s < 4; ++s)
        t.push(s * 0.1 + 1.0 / 3,
               {Vec3(any_double(), hard[s], any_double()), Vec3(hard[s + 1], -inf, inf)},
               {Vec3(any_double(), any_double(), demlab::nan),
                Vec3(hard[s + 2], any_double(), 1e300)});
    Episode open;
    open.pair = {2, 0, true};
    open.onset = 0.125 + 1e-17;
    open.max_overlap = any_double();
    open.t_max_overlap = 1.0 / 7;
    open.impact_speed = 3.0;
    Episode closed{{1, 0, false}, 0.1, 0.2000000000000001, 1e-9 / 3, 0.15, 2.5, 1.25, inf};
    r.episodes = {closed, open};
    r.events = {{0.1, EventKind::onset, closed.pair},
                {0.15, EventKind::max_overlap, closed.pair},
                {0.2000000000000001, EventKind::separation, closed.pair},
                {0.125 + 1e-17, EventKind::onset, open.pair}};
    r.cost = {.wall_s = 0.0123456789012345678,
              .steps = 123456789012L,
              .force_evals = 2345678901234L,
              .rhs_evals = 345678901L,
              .jacobian_evals = 4567L};
    return r;
}

void require_equal(const Result& a, const Result& b) {
    const Trajectory &ta = a.trajectory, &tb = b.trajectory;
    CHECK(ta.dimension == tb.dimension);
    CHECK(ta.ids == tb.ids);
    REQUIRE(ta.t.size() == tb.t.size());
    for (std::size_t i = 0; i < ta.t.size(); ++i)
        CHECK(same(ta.t[i], tb.t[i]));
    REQUIRE(ta.x.size() == tb.x.size());
    REQUIRE(ta.v.size() == tb.v.size());
    for (std::size_t i = 0; i < ta.x.size(); ++i)
        for (int k = 0; k < 3; ++k) {
            INFO("state " << i << " component " << k);
            CHECK(same(ta.x[i][k], tb.x[i][k]));
            CHECK(same(ta.v[i][k], tb.v[i][k]));
        }
    REQUIRE(a.episodes.size() == b.episodes.size());
    for (std::size_t i = 0; i < a.episodes.size(); ++i) {
        const Episode &e = a.episodes[i], &f = b.episodes[i];
        INFO("episode " << i);
        CHECK((e.pair.a == f.pair.a && e.pair.b == f.pair.b && e.pair.wall == f.pair.wall));
        CHECK(same(e.onset, f.onset));
        CHECK(same(e.separation, f.separation));
        CHECK(same(e.max_overlap, f.max_overlap));
        CHECK(same(e.t_max_overlap, f.t_max_overlap));
        CHECK(same(e.impact_speed, f.impact_speed));
        CHECK(same(e.rebound_speed, f.rebound_speed));
        CHECK(same(e.restitution, f.restitution));
    }
    REQUIRE(a.events.size() == b.events.size());
    for (std::size_t i = 0; i < a.events.size(); ++i) {
        CHECK(same(a.events[i].t, b.events[i].t));
        CHECK(a.events[i].kind == b.events[i].kind);
        const PairKey &p = a.events[i].pair, &q = b.events[i].pair;
        CHECK((p.a == q.a && p.b == q.b && p.wall == q.wall));
    }
    CHECK(same(a.cost.wall_s, b.cost.wall_s));
    CHECK(a.cost.steps == b.cost.steps);
    CHECK(a.cost.force_evals == b.cost.force_evals);
    CHECK(a.cost.rhs_evals == b.cost.rhs_evals);
    CHECK(a.cost.jacobian_evals == b.cost.jacobian_evals);
}

} // namespace

TEST_CASE("result_json: every field of a Result round-trips bit for bit through the text") {
    const Result r = full_result();
    const std::string text = result_json::encode(r).dump();
    const Result back = result_json::decode(json::parse(text), "cache.json");
    require_equal(r, back);
    // and the text is stable: encoding the decoded result gives the same text
    CHECK(result_json::encode(back).dump() == text);
}

TEST_CASE("result_json: 10^4 random doubles round-trip exactly") {
    std::mt19937_64 bits(1);
    for (int i = 0; i < 10000; ++i) {
        const double d = std::bit_cast<double>(bits());
        const json j = json::parse(json::array({result_json::number(d)}).dump());
        INFO(d);
        REQUIRE(same(result_json::number_at(json{{"x", j[0]}}, "x", "f", ""), d));
    }
    CHECK(result_json::number(demlab::nan).is_null());
    CHECK(result_json::number(inf) == "inf");
    CHECK(result_json::number(-inf) == "-inf");
}

TEST_CASE("result_json: a missing or garbled entry is an InputError naming the file and key") {
    const json good = result_json::encode(full_result());
    REQUIRE_NOTHROW(result_json::decode(good, "cache.json"));
    struct Case {
        const char* pointer; // JSON pointer of the entry to break
        bool erase;          // erase it, or set it to a string
        const char* key;     // the key the message names
    };
    const Case cases[] = {
        {"/cost/jacobian_evals", true, "cost.jacobian_evals"},
        {"/cost/steps", false, "cost.steps"},
        {"/episodes/1/restitution", true, "episodes[1].restitution"},
        {"/episodes/0/onset", false, "episodes[0].onset"},
        {"/episodes/0/pair", true, "episodes[0].pair"},
        {"/episodes/0/pair/a", false, "episodes[0].pair.a"},
        {"/episodes/1/pair/wall", false, "episodes[1].pair.wall"},
        {"/events/0/pair/b", true, "events[0].pair.b"},
        {"/events/2/kind", false, "events[2].kind"},
        {"/events/3/t", true, "events[3].t"},
        {"/trajectory/t", true, "trajectory.t"},
        {"/trajectory/x/3", false, "trajectory.x[3]"},
        {"/trajectory/dimension", false, "trajectory.dimension"},
        {"/trajectory/ids/0", false, "trajectory"}, // ids and states disagree in size
        {"/trajectory", true, "trajectory"},
        {"/events", false, "events"},
    };
    for (const Case& c : cases) {
        INFO(c.pointer);
        json bad = good;
        const json::json_pointer p(c.pointer);
        if (c.erase)
            bad[p.parent_pointer()].erase(p.back());
        else if (std::string(c.pointer) == "/trajectory/ids/0")
            bad[p.parent_pointer()].erase(0);
        else
            bad[p] = "garbled";
        CHECK_THROWS_AS(result_json::decode(bad, "cache.json"), InputError);
        CHECK_THROWS_WITH(result_json::decode(bad, "cache.json"),
                          Catch::Contains("cache.json: key '") &&
                              Catch::Contains(std::string("'") + c.key));
    }
}
