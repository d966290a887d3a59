// The one reference cache (studies/reference_cache.hpp): what it stores
// reads back bit for bit, its key separates what changes a reference, and
// a damaged file is either solved again (not JSON) or refused naming the
// file and key (an entry missing or garbled).
#include "common/errors.hpp"
#include "common/result_json.hpp"
#include "studies/reference_cache.hpp"
#include "support.hpp"

#include <catch2/catch.hpp>
#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <unistd.h>

using namespace demlab;
using namespace demlab::studies;
namespace fs = std::filesystem;

using demlab::test::slurp;

namespace {

// A fresh folder for one test case, removed at its end.
struct Folder {
    fs::path path;
    explicit Folder(const std::string& name)
        : path(fs::temp_directory_path() / fmt::format("demlab-refcache-{}-{}", ::getpid(), name)) {
        fs::remove_all(path);
        fs::create_directories(path);
    }
    ~Folder() { fs::remove_all(path); }
};

// Two contacts, one with a restitution target (calibrated in the cache).
Scene pair_scene() {
    return read_scene(test::source_path("tests/data/regress/tiny_pair.toml"));
}

} // namespace

TEST_CASE("reference cache: a stored reference reads back equal, calibration included") {
    const Folder folder("roundtrip");
    const fs::path& dir = folder.path;
    const Scene scene = pair_scene();
    const reference::Options opt;
    ReferenceCache first(dir.string());
    bool solved = false;
    const auto a = first.get(scene, opt, true, &solved);
    CHECK(solved);
    REQUIRE(a->tight);
    REQUIRE(a->calibrated.size() == 1);
    CHECK(a->calibrated[0].second > 0);
    CHECK(first.get(scene, opt, true, &solved) == a); // memory
    CHECK_FALSE(solved);

    ReferenceCache second(dir.string());
    const auto b = second.get(scene, opt, true, &solved);
    CHECK_FALSE(solved);
    CHECK(second.computed() == 0);
    CHECK(b->calibrated == a->calibrated);
    // the codec's text of both is the same: every field equal, bit for bit
    CHECK(result_json::encode(b->result).dump() == result_json::encode(a->result).dump());
    CHECK(result_json::encode(*b->tight).dump() == result_json::encode(*a->tight).dump());
    CHECK(b->result.cost.rhs_evals == a->result.cost.rhs_evals);
}

TEST_CASE("reference cache: the key separates scene, laws, options and the tight repeat") {
    const Scene scene = pair_scene();
    const reference::Options opt;
    const std::string k = ReferenceCache::key(scene, opt, true);
    CHECK(k.size() == 16);
    CHECK(ReferenceCache::key(scene, opt, true) == k);
    CHECK(ReferenceCache::key(scene, opt, false) != k);
    reference::Options o = opt;
    o.rtol *= 2;
    CHECK(ReferenceCache::key(scene, o, true) != k);
    o = opt;
    o.method = reference::Method::bdf;
    CHECK(ReferenceCache::key(scene, o, true) != k);
    o = opt;
    o.max_norm = false;
    CHECK(ReferenceCache::key(scene, o, true) != k);
    Scene edited = scene; // a law changed in code: same file hash
    std::visit([](auto& l) { l.k *= 1.5; }, edited.contacts[0].law);
    CHECK(ReferenceCache::key(edited, opt, true) != k);
    Scene text = scene;
    text.hash = "0000000000000000";
    CHECK(ReferenceCache::key(text, opt, true) != k);
}

TEST_CASE("reference cache: a damaged file is solved again or refused naming file and key") {
    const Folder folder("damaged");
    const fs::path& dir = folder.path;
    const Scene scene = pair_scene();
    const reference::Options opt;
    const std::string k = ReferenceCache::key(scene, opt, false);
    const fs::path file = dir / (k + ".json");
    ReferenceCache(dir.string()).get(scene, opt, false);
    REQUIRE(fs::exists(file));
    const std::string good = slurp(file);

    // not JSON (e.g. written by something else): solved again and overwritten
    std::ofstream(file, std::ios::binary) << good.substr(0, good.size() / 2);
    ReferenceCache again(dir.string());
    bool solved = false;
    again.get(scene, opt, false, &solved);
    CHECK(solved);
    CHECK(nlohmann::json::parse(slurp(file))["key"] == k);

    // its own key with an entry missing or garbled: refused, not a crash
    struct Case {
        const char* pointer;
        const char* key;
    };
    for (const Case& c : {Case{"/result/cost/jacobian_evals", "cost.jacobian_evals"},
                          Case{"/result/episodes/0/max_overlap", "episodes[0].max_overlap"},
                          Case{"/calibrated/0/damping", "calibrated[0].damping"}}) {
        INFO(c.pointer);
        nlohmann::json j = nlohmann::json::parse(good);
        const nlohmann::json::json_pointer p(c.pointer);
        j[p.parent_pointer()].erase(p.back());
        std::ofstream(file, std::ios::binary | std::ios::trunc) << j.dump();
        ReferenceCache cache(dir.string());
        try {
            cache.get(scene, opt, false);
            FAIL("a garbled cache file was accepted");
        } catch (const InputError& e) {
            CHECK_THAT(e.what(), Catch::Contains(file.string()) &&
                                     Catch::Contains(std::string("'") + c.key + "'"));
        }
    }
}
