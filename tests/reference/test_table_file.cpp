// Table files (common/table_file_io.cpp): round trip, every corrupt-file
// case refused with the file and what was expected named.
#include "common/errors.hpp"
#include "common/hash.hpp"
#include "common/table_file.hpp"
#include "reference/table_builder.hpp"

#include "support.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

using namespace demlab;
namespace fs = std::filesystem;

using demlab::test::slurp;

namespace {

// A small table on a fixed grid: quick to build, every part present.
const table::MotionTable& small_table() {
    static const table::MotionTable t = [] {
        reference::MotionSpec s{Tsuji{2000, 0.4}, 40, 0.02, 5};
        s.grid_dx = 0.1;
        s.grid_dv = 1;
        return reference::build_motion_table(s);
    }();
    return t;
}

std::string temp_path(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / "demlab-test-table-file";
    fs::create_directories(dir);
    return (dir / name).string();
}

void spit(const std::string& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::uint64_t header_length(const std::string& b) {
    std::uint64_t h = 0;
    std::memcpy(&h, b.data() + 16, 8);
    return h;
}

/// The file with its header JSON edited (length field kept consistent).
std::string edit_header(const std::string& b, const std::function<void(nlohmann::json&)>& f) {
    const std::uint64_t hl = header_length(b);
    nlohmann::json h = nlohmann::json::parse(b.substr(24, hl));
    f(h);
    const std::string text = h.dump();
    std::string out = b.substr(0, 24);
    const std::uint64_t n = text.size();
    std::memcpy(out.data() + 16, &n, 8);
    return out + text + b.substr(24 + hl);
}

void require_refused(const std::string& bytes, const std::string& expect, const char* label) {
    INFO(label);
    const std::string path = temp_path(std::string(label) + ".dlt");
    spit(path, bytes);
    try {
        table::read_motion_table(path);
        FAIL("a corrupt table file was accepted");
    } catch (const InputError& e) {
        const std::string msg = e.what();
        INFO(msg);
        CHECK(msg.find(path) != std::string::npos);
        CHECK(msg.find(expect) != std::string::npos);
    }
}

} // namespace

TEST_CASE("motion table file: round trip keeps every value exactly") {
    const table::MotionTable& t = small_table();
    const std::string path = temp_path("roundtrip.dlt");
    table::write_motion_table(path, t);
    const table::MotionTable r = table::read_motion_table(path);
    CHECK(r.id.law == "tsuji");
    CHECK(table::mismatch(r.id, t.id).empty());
    CHECK(r.dt == t.dt);
    CHECK(r.v_max == t.v_max);
    CHECK(r.x_max == t.x_max);
    CHECK(r.contact.dv == t.contact.dv);
    CHECK(r.contact.dx == t.contact.dx);
    CHECK(r.onset.dv == t.onset.dv);
    CHECK(r.x_sep == t.x_sep);
    CHECK(r.curve.t == t.curve.t);
    CHECK(r.curve.z == t.curve.z);
    CHECK(r.accuracy() == t.accuracy());
    CHECK(r.build_seconds == t.build_seconds);
    // The header describes it (table show).
    const std::string d = table::describe(path);
    CHECK(d.find("\"law\": \"tsuji\"") != std::string::npos);
    CHECK(d.find("\"dt\": 0.02") != std::string::npos);
    // A curve file too.
    const std::string cpath = temp_path("curve.dlt");
    table::write_curve(cpath, t.curve);
    const table::Curve c = table::read_curve(cpath);
    CHECK(c.x == t.curve.x);
    CHECK(c.restitution() == t.curve.restitution());
}

TEST_CASE("corrupt table files are refused naming the file and what was expected") {
    const std::string path = temp_path("good.dlt");
    table::write_motion_table(path, small_table());
    const std::string good = slurp(path);
    const std::uint64_t hl = header_length(good);

    try {
        table::read_motion_table(temp_path("missing.dlt"));
        FAIL("a missing file was accepted");
    } catch (const InputError& e) {
        CHECK(std::string(e.what()).find("cannot be opened") != std::string::npos);
    }
    require_refused(good.substr(0, 10), "truncated", "short_prefix");
    std::string magic = good;
    magic[0] = 'X';
    require_refused(magic, "expected magic 'DEMLABTB'", "magic");
    std::string version = good;
    version[8] = 1; // the format before the checksum fix
    require_refused(version, "format version 1, expected 3", "version");
    require_refused(version, "wrong FNV-1a offset basis", "version_why");
    // the refusal gives the command that rebuilds this table
    require_refused(version, "`demlab table build --law tsuji --a 0.4 --k 2000", "version_cmd");
    require_refused(version, "--dt 0.02", "version_dt");
    std::string newer = good;
    newer[8] = 4;
    require_refused(newer, "format version 4, expected 3: written by a newer demlab", "newer");
    std::string hlen = good;
    const std::uint64_t huge = good.size();
    std::memcpy(hlen.data() + 16, &huge, 8);
    require_refused(hlen, "truncated: header of", "header_length");
    std::string json = good;
    json[24] = '#';
    require_refused(json, "not valid JSON", "json");
    require_refused(good.substr(0, good.size() - 8), "truncated", "short_data");
    require_refused(good + "12345678", "trailing data", "long_data");
    // the checksum is the one FNV-1a 64 (common/hash.hpp) of the data bytes
    const auto header = nlohmann::json::parse(good.substr(24, hl));
    CHECK(header.at("checksum_fnv1a64") == fnv1a_hex(std::string_view(good).substr(24 + hl)));
    std::string flip = good;
    flip[24 + hl + 100] ^= 0x40;
    require_refused(flip, "checksum", "checksum");
    require_refused(edit_header(good, [](nlohmann::json& h) { h.erase("dt"); }),
                    "header key 'dt' missing", "missing_key");
    require_refused(edit_header(good, [](nlohmann::json& h) { h["dt"] = -1; }),
                    "'dt' = -1, expected > 0", "bad_value");
    require_refused(edit_header(good, [](nlohmann::json& h) { h["contact"]["x"]["n"] = 7; }),
                    "the header's grid needs", "grid_size");
    require_refused(edit_header(good, [](nlohmann::json& h) { h["end"] = "sometimes"; }),
                    "expected 'overlap' or 'force'", "end_rule");
    // A curve file where a motion table is expected, and the reverse.
    const std::string cpath = temp_path("curve_as_motion.dlt");
    table::write_curve(cpath, small_table().curve);
    require_refused(slurp(cpath), "holds a 'curve' table, expected a 'motion' table", "kind");
    try {
        table::read_curve(path);
        FAIL("a motion table was read as a curve");
    } catch (const InputError& e) {
        CHECK(std::string(e.what()).find("expected a 'curve' table") != std::string::npos);
    }
}

TEST_CASE("a curve family round-trips through curve and motion table files (format 3)") {
    // Kuwabara-Kono (lambda ∝ v0^(1/5)): a family of 4 curves to 2 m/s.
    const Law kk = KuwabaraKono{1e5, 16.7};
    const double m = 4.18879e-3;
    const table::CurveFamily f = reference::build_curve_family(kk, m, 2.0, 4);
    REQUIRE(f.curves.size() == 4);
    CHECK(f.curves.front().form.lambda == 0);
    CHECK(f.curves.back().form.lambda == Approx(f.lambda_max()));
    CHECK(f.node_of(2.0) == Approx(3));
    CHECK(f.curves.front().restitution() > f.curves.back().restitution());
    const std::string path = temp_path("family.dlt");
    table::write_curve(path, f.curves.back(), &f);
    table::CurveFamily back;
    const table::Curve c = table::read_curve(path, &back);
    CHECK(c.t == f.curves.back().t);
    REQUIRE(back.curves.size() == 4);
    CHECK(back.exponent == f.exponent);
    CHECK(back.lambda_unit == f.lambda_unit);
    CHECK(back.v_max == 2.0);
    for (std::size_t j = 0; j < 4; ++j) {
        CHECK(back.curves[j].form.lambda == f.curves[j].form.lambda);
        CHECK(back.curves[j].v == f.curves[j].v);
    }
    // A single curve's file has no family.
    const std::string one = temp_path("one.dlt");
    table::write_curve(one, small_table().curve);
    table::CurveFamily none;
    table::read_curve(one, &none);
    CHECK(none.empty());
    // A member whose lambda is off the grid is refused.
    spit(temp_path("bad_family.dlt"), edit_header(slurp(path), [](nlohmann::json& h) {
             h["family"]["curves"][1]["normal_form"]["lambda"] = 0.5;
         }));
    CHECK_THROWS_WITH(table::read_curve(temp_path("bad_family.dlt"), &back),
                      Catch::Contains("family curve 1 has lambda 0.5"));
    // A motion table of the law carries its family (to twice its v_max).
    reference::MotionSpec s{kk, m, 2e-5, 2.0};
    s.grid_dx = 2e-4;
    s.grid_dv = 0.5;
    s.lambda_nodes = 4;
    const table::MotionTable t = reference::build_motion_table(s);
    CHECK(t.family.v_max == 4.0);
    const std::string mpath = temp_path("motion_family.dlt");
    table::write_motion_table(mpath, t);
    const table::MotionTable tb = table::read_motion_table(mpath);
    REQUIRE(tb.family.curves.size() == 4);
    CHECK(tb.family.curves[3].x == t.family.curves[3].x);
    CHECK(tb.curve.t == t.family.curves[3].t);
}
