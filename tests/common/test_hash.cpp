// The one hash (common/hash.hpp) against the published FNV-1a 64 test
// vectors, and its users: scene hash, table checksum.
#include "common/hash.hpp"
#include "common/scene.hpp"

#include <catch2/catch.hpp>

#include <string>

using namespace demlab;

TEST_CASE("fnv1a64 matches the published FNV-1a 64 test vectors") {
    struct Vector {
        const char* text;
        std::uint64_t digest;
    };
    // from the FNV reference test suite (Fowler, Noll, Vo)
    const Vector vectors[] = {{"", 0xcbf29ce484222325ull},
                              {"a", 0xaf63dc4c8601ec8cull},
                              {"b", 0xaf63df4c8601f1a5ull},
                              {"foo", 0xdcb27518fed9d577ull},
                              {"foobar", 0x85944171f73967e8ull}};
    for (const Vector& v : vectors) {
        INFO(v.text);
        CHECK(fnv1a64(v.text) == v.digest);
    }
    CHECK(fnv1a_hex("") == "cbf29ce484222325");
    CHECK(fnv1a_hex("a") == "af63dc4c8601ec8c");
    CHECK(fnv1a_hex("foobar") == "85944171f73967e8");
    CHECK(hex64(0x0123456789abcdefull) == "0123456789abcdef");
    CHECK(hex64(0) == "0000000000000000");
}

TEST_CASE("fnv1a64 continues a digest over pieces and hashes bytes, not characters") {
    const std::string whole = "foobar";
    CHECK(fnv1a64(whole.data() + 3, 3, fnv1a64(whole.data(), 3)) == fnv1a64(whole));
    const std::string bytes("\x00\xff\x80", 3); // NUL and high bytes count as bytes
    CHECK(fnv1a64(bytes) != fnv1a64(std::string_view("\xff\x80")));
    CHECK(fnv1a64(bytes.data(), bytes.size()) == fnv1a64(std::string_view(bytes)));
}

TEST_CASE("the scene hash is the one hash of the scene text") {
    const std::string text = "[scene]\ndimension = 2\nend_time = 1.0\nsample_interval = 0.01\n"
                             "[[body]]\nid = \"A\"\nmass = 1\nradius = 0.1\n"
                             "position = [0, 0]\n";
    CHECK(parse_scene(text, "h.toml").hash == fnv1a_hex(text));
}
