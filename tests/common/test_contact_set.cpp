// The contact set (common/contact_set.hpp): pairs named by their bodies,
// one state slot each, kept across inserts, removals and rebuilds.
#include "common/contact_set.hpp"
#include "common/scene.hpp"
#include "common/scene_builder.hpp"

#include <catch2/catch.hpp>

#include <string>
#include <vector>

using namespace demlab;

namespace {
struct History {
    double spring = 0; // stands for per-pair state such as a tangential spring
};
struct Count {
    int steps = 0;
};
using Set = ContactSet<History, Count>;
} // namespace

TEST_CASE("A pair key names the pair whatever its orientation", "[contact-set]") {
    const PairKey ab{0, 1, false}, ba{1, 0, false}, aw{0, 1, true}, ac{0, 2, false};
    CHECK(ab == ba);
    CHECK(ab.id() == ba.id());
    CHECK_FALSE(ab == aw); // body 1 and wall 1 are different partners
    CHECK_FALSE(ab == ac);
    CHECK_FALSE(PairKey{1, 0, true} == aw); // a wall pair is body first, never swapped
    // the largest indices stay distinct
    const int big = 2147483647;
    CHECK_FALSE(PairKey{big - 1, big, false} == PairKey{big - 2, big, false});
    CHECK_FALSE(PairKey{big, big, true} == PairKey{big - 1, big, true});
}

TEST_CASE("The contact set finds, inserts and removes pairs by key", "[contact-set]") {
    Set s;
    CHECK(s.find({0, 1, false}) == -1);
    const int p = s.insert({0, 1, false});
    const int q = s.insert({2, 0, true});
    const int r = s.insert({3, 1, false});
    CHECK((p == 0 && q == 1 && r == 2));
    CHECK(s.insert({1, 0, false}) == p); // present already: same slot, state untouched
    CHECK(s.size() == 3);
    s.state<History>(p).spring = 1.5;
    s.state<History>(r).spring = 3.5;
    s.state<Count>(r).steps = 7;
    CHECK(s.find({1, 3, false}) == r);

    REQUIRE(s.remove({0, 1, false}));
    CHECK_FALSE(s.remove({0, 1, false}));
    CHECK(s.size() == 2);
    CHECK(s.find({0, 1, false}) == -1);
    // the last pair moved into the freed slot with its state
    const int r2 = s.find({3, 1, false});
    REQUIRE(r2 >= 0);
    CHECK(s.key(r2) == PairKey{3, 1, false});
    CHECK(s.state<History>(r2).spring == 3.5);
    CHECK(s.state<Count>(r2).steps == 7);
    CHECK(s.find({2, 0, true}) == q);
    // a pair inserted again starts afresh
    const int p2 = s.insert({0, 1, false});
    CHECK(s.state<History>(p2).spring == 0);
}

TEST_CASE("Rebuilding the contact set keeps the state of the pairs that stay", "[contact-set]") {
    const std::vector<PairKey> first{{0, 1, false}, {0, 2, false}, {1, 0, true}};
    Set s(first);
    for (int i = 0; i < s.size(); ++i) {
        s.state<History>(i).spring = 10.0 + i;
        s.state<Count>(i).steps = i + 1;
    }
    // a neighbour list rebuilt: (0,2) gone, (2,1) new, the others reordered
    // and one given the other way round
    const std::vector<PairKey> second{{1, 2, false}, {1, 0, true}, {1, 0, false}};
    s.rebuild(second);
    REQUIRE(s.size() == 3);
    for (int i = 0; i < 3; ++i)
        CHECK(s.key(i) == second[static_cast<std::size_t>(i)]);
    CHECK(s.state<History>(0).spring == 0); // new
    CHECK(s.state<Count>(0).steps == 0);
    CHECK(s.state<History>(1).spring == 12); // was slot 2
    CHECK(s.state<Count>(1).steps == 3);
    CHECK(s.state<History>(2).spring == 10); // was slot 0
    CHECK(s.key(2).a == 1);                  // takes the orientation given now
    CHECK(s.find({0, 2, false}) == -1);
    CHECK(s.find({0, 1, false}) == 2);

    const std::vector<PairKey> twice{{0, 1, false}, {1, 0, false}};
    CHECK_THROWS_AS(s.rebuild(twice), std::invalid_argument);
}

TEST_CASE("A scene's declared pairs are its contacts in order", "[contact-set]") {
    const Law law = Linear{1000, 0, EndRule::overlap};
    const Scene sc = SceneBuilder("pairs")
                         .body("A", 1, 0.1, Vec3(0, 1, 0))
                         .body("B", 1, 0.1, Vec3(1, 1, 0))
                         .body("C", 1, 0.1, Vec3(2, 1, 0))
                         .wall("floor", Vec3::Zero())
                         .contact("C", "B", law)
                         .contact("floor", "A", law)
                         .build();
    const std::vector<PairKey> keys = declared_pairs(sc);
    REQUIRE(keys.size() == 2);
    CHECK(keys[0] == PairKey{1, 2, false});
    CHECK(sc.pair_name(keys[0]) == "C-B"); // as resolved: a first
    CHECK(sc.pair_name(keys[1]) == "A-floor");
    CHECK(contact_index(sc, {1, 2, false}) == 0);
    CHECK(contact_index(sc, {0, 0, true}) == 1);
    CHECK(contact_index(sc, {0, 0, false}) == -1);
    CHECK(contact_index(sc, {0, 1, false}) == -1);
}
