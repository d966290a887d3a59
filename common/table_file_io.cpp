// Table files (table_file.hpp): layout
//   bytes 0-7    magic "DEMLABTB"
//   bytes 8-11   format version, uint32 little-endian
//   bytes 12-15  zero
//   bytes 16-23  header length H, uint64 little-endian
//   bytes 24..   header: H bytes of JSON (everything that describes the table,
//                the arrays' names and lengths, the data checksum)
//   then         the arrays in header order, little-endian IEEE doubles
// The reader checks every one of these and throws InputError naming the
// file and what it expected.
#include "common/errors.hpp"
#include "common/hash.hpp"
#include "common/output.hpp"
#include "common/table_file.hpp"
#include "common/table_index.hpp"

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace demlab::table {

static_assert(std::endian::native == std::endian::little, "table files assume little-endian");

namespace {

using nlohmann::json;
constexpr std::size_t prefix_bytes = 24;

std::string checksum(const char* p, std::size_t n) {
    return hex64(fnv1a64(p, n));
}

// How to rebuild an old file: the `demlab table build` line of a motion
// table, from its header when that can be read; else the general form.
std::string rebuild_hint(const std::string& path, const std::string& bytes) {
    std::string generic = fmt::format("`demlab table build --law LAW --PARAM VALUE... --mass M "
                                      "--dt DT -o {}` (add --curve for a curve), or delete it "
                                      "from the table cache, where runs rebuild it",
                                      path);
    try {
        std::uint64_t hl = 0;
        std::memcpy(&hl, bytes.data() + 16, 8);
        if (hl > bytes.size() - prefix_bytes) return generic;
        const json h = json::parse(bytes.begin() + prefix_bytes,
                                   bytes.begin() + static_cast<std::ptrdiff_t>(prefix_bytes + hl));
        if (h.at("kind") != "motion") return generic;
        std::string cmd = "demlab table build --law " + h.at("law").get<std::string>();
        for (const auto& [name, value] : h.at("params").items())
            cmd += fmt::format(" --{} {}", name, value.get<double>());
        if (h.at("end") != "overlap") cmd += " --end " + h.at("end").get<std::string>();
        cmd += fmt::format(" --mass {} --dt {} --vmax {} -o {}", h.at("m_eff").get<double>(),
                           h.at("dt").get<double>(), h.at("v_max").get<double>(), path);
        return "`" + cmd + "` (with the --accuracy or --grid-dx/--grid-dv it was built with)";
    } catch (const std::exception&) {
        return generic;
    }
}

json form_json(const NormalForm& f) {
    return {{"alpha", f.alpha},
            {"beta", f.beta},
            {"gamma", f.gamma},
            {"lambda", f.lambda},
            {"end", to_string(f.end)}};
}
json curve_json(const Curve& c) {
    return {{"normal_form", form_json(c.form)},
            {"samples", c.t.size()},
            {"ended", c.ended},
            {"t_end", c.t.empty() ? 0.0 : c.t.back()},
            {"restitution", c.ended ? -c.v.back() : 0.0},
            {"t_peak", c.t_peak},
            {"x_peak", c.x_peak},
            {"rtol", c.rtol},
            {"interp_error", c.interp_error},
            {"build_seconds", c.build_seconds}};
}
json axis_json(const Axis& a) {
    return {{"lo", a.lo}, {"step", a.step}, {"n", a.n}};
}
json grid_json(const Grid& g) {
    return {{"x", axis_json(g.x)},
            {"v", axis_json(g.v)},
            {"x_scale", g.x_scale},
            {"x_power", g.x_power},
            {"v_scale", g.v_scale},
            {"v_power", g.v_power},
            {"axis_note", "axes are u = (x / x_scale)^(1 / x_power), w = (v / v_scale)^(1 / "
                          "v_power) (v_power 1: w = v)"}};
}

struct Arrays {
    std::vector<std::pair<std::string, const std::vector<double>*>> list;
    void add(std::string name, const std::vector<double>& v) { list.emplace_back(name, &v); }
};

void write_file(const std::string& path, json header, const Arrays& arrays) {
    std::string data;
    json names = json::array();
    for (const auto& [name, v] : arrays.list) {
        names.push_back({{"name", name}, {"count", v->size()}});
        data.append(reinterpret_cast<const char*>(v->data()), v->size() * sizeof(double));
    }
    header["arrays"] = names;
    header["data_bytes"] = data.size();
    header["checksum_fnv1a64"] = checksum(data.data(), data.size());
    const std::string h = header.dump(1);
    std::string out(prefix_bytes, '\0');
    std::memcpy(out.data(), file_magic.data(), 8);
    const std::uint32_t version = format_version;
    std::memcpy(out.data() + 8, &version, 4);
    const std::uint64_t hl = h.size();
    std::memcpy(out.data() + 16, &hl, 8);
    out += h;
    out += data;
    write_file_atomic(path, out);
}

/// A table file read and checked: its header and its named arrays.
class Reader {
public:
    Reader(const std::string& path, std::string_view kind) : path_(path) {
        std::error_code ec;
        if (std::filesystem::is_directory(path, ec))
            fail("is a folder, expected a table file written by `demlab table build`");
        std::ifstream in(path, std::ios::binary);
        if (!in) fail("cannot be opened (expected a table file written by `demlab table build`)");
        std::ostringstream ss;
        ss << in.rdbuf();
        const std::string bytes = ss.str();
        if (bytes.size() < prefix_bytes)
            fail(fmt::format("truncated: {} bytes, expected at least {} (magic, version, header "
                             "length)",
                             bytes.size(), prefix_bytes));
        if (std::string_view(bytes.data(), 8) != file_magic)
            fail(fmt::format("not a demlab table file: expected magic '{}' in the first 8 bytes",
                             file_magic));
        std::uint32_t version = 0;
        std::memcpy(&version, bytes.data() + 8, 4);
        if (version < static_cast<std::uint32_t>(oldest_read_version))
            fail(fmt::format("format version {}, expected {}: an older format ({}); rebuild it "
                             "with {}",
                             version, format_version, old_format_note, rebuild_hint(path, bytes)));
        if (version > static_cast<std::uint32_t>(format_version))
            fail(fmt::format("format version {}, expected {}: written by a newer demlab (rebuild "
                             "it with this one's `demlab table build`)",
                             version, format_version));
        std::uint64_t hl = 0;
        std::memcpy(&hl, bytes.data() + 16, 8);
        if (hl > bytes.size() - prefix_bytes)
            fail(fmt::format("truncated: header of {} bytes announced, {} bytes follow", hl,
                             bytes.size() - prefix_bytes));
        try {
            header_ = json::parse(bytes.begin() + prefix_bytes,
                                  bytes.begin() + static_cast<std::ptrdiff_t>(prefix_bytes + hl));
        } catch (const json::exception& e) {
            fail(fmt::format("header is not valid JSON ({})", e.what()));
        }
        if (!header_.is_object()) fail("header is not a JSON object");
        const std::string k = text("kind");
        if (kind.empty() ? (k != "curve" && k != "motion") : k != kind)
            fail(fmt::format("holds a '{}' table, expected a '{}' table", k,
                             kind.empty() ? "curve' or 'motion" : kind));
        if (const double hv = number("format_version"); hv != version)
            fail(fmt::format("header key 'format_version' = {}, expected {} like the version "
                             "field (file edited or corrupted)",
                             hv, version));
        version_ = static_cast<int>(version);
        const char* data = bytes.data() + prefix_bytes + hl;
        const std::size_t have = bytes.size() - prefix_bytes - hl;
        const std::size_t expect = whole("data_bytes");
        if (have != expect)
            fail(fmt::format("{}: {} data bytes, header announces {}",
                             have < expect ? "truncated" : "trailing data", have, expect));
        if (checksum(data, have) != text("checksum_fnv1a64"))
            fail("data checksum does not match the header (file corrupted)");
        if (!header_.contains("arrays") || !header_["arrays"].is_array())
            fail("header key 'arrays' missing or not a list");
        std::size_t off = 0;
        for (const json& a : header_["arrays"]) {
            if (!a.is_object() || !a.contains("name") || !a.contains("count") ||
                !a["name"].is_string() || !a["count"].is_number_unsigned())
                fail("header 'arrays' entry is not {name, count}");
            const std::size_t n = a["count"].get<std::size_t>();
            if (n > (have - off) / sizeof(double))
                fail(fmt::format("array '{}' runs past the data", a["name"].get<std::string>()));
            std::vector<double> v(n);
            std::memcpy(v.data(), data + off, n * sizeof(double));
            off += n * sizeof(double);
            for (double d : v)
                if (!std::isfinite(d))
                    fail(fmt::format("array '{}' holds a non-finite value",
                                     a["name"].get<std::string>()));
            arrays_.emplace_back(a["name"].get<std::string>(), std::move(v));
        }
        if (off != have) fail("the arrays do not fill the data exactly");
    }

    [[noreturn]] void fail(const std::string& what) const {
        throw InputError(fmt::format("table file '{}': {}", path_, what));
    }
    const json& node(const json& j, std::string_view key, std::string_view where) const {
        if (!j.is_object() || !j.contains(key))
            fail(fmt::format("header key '{}{}' missing", where, key));
        return j[std::string(key)];
    }
    double number(std::string_view key, const json* j = nullptr,
                  std::string_view where = "") const {
        const json& n = node(j ? *j : header_, key, where);
        if (!n.is_number() || !std::isfinite(n.get<double>()))
            fail(fmt::format("header key '{}{}' is not a finite number", where, key));
        return n.get<double>();
    }
    /// A count: a whole number in [0, 2^53], checked before it is cast.
    std::size_t whole(std::string_view key, const json* j = nullptr,
                      std::string_view where = "") const {
        const double d = number(key, j, where);
        if (!(d >= 0 && d <= 0x1p53 && d == std::floor(d)))
            fail(
                fmt::format("header key '{}{}' = {}, expected a whole number >= 0", where, key, d));
        return static_cast<std::size_t>(d);
    }
    double positive(std::string_view key, const json* j = nullptr,
                    std::string_view where = "") const {
        const double d = number(key, j, where);
        if (!(d > 0)) fail(fmt::format("header key '{}{}' = {}, expected > 0", where, key, d));
        return d;
    }
    std::string text(std::string_view key, const json* j = nullptr,
                     std::string_view where = "") const {
        const json& n = node(j ? *j : header_, key, where);
        if (!n.is_string()) fail(fmt::format("header key '{}{}' is not a string", where, key));
        return n.get<std::string>();
    }
    bool flag(std::string_view key, const json& j, std::string_view where) const {
        const json& n = node(j, key, where);
        if (!n.is_boolean()) fail(fmt::format("header key '{}{}' is not true/false", where, key));
        return n.get<bool>();
    }
    EndRule end(const json& j, std::string_view where) const {
        const std::string e = text("end", &j, where);
        if (e == "overlap") return EndRule::overlap;
        if (e == "force") return EndRule::force;
        fail(fmt::format("header key '{}end' = '{}', expected 'overlap' or 'force'", where, e));
    }
    std::vector<double> take(const std::string& name, std::size_t count) {
        for (auto& [n, v] : arrays_)
            if (n == name) {
                if (v.size() != count)
                    fail(fmt::format("array '{}' has {} values, the header's grid needs {}", name,
                                     v.size(), count));
                return std::move(v);
            }
        fail(fmt::format("array '{}' missing", name));
    }
    const json& header() const { return header_; }
    int version() const { return version_; }

    NormalForm form(const json& j, std::string_view where) const {
        NormalForm f;
        f.alpha = positive("alpha", &j, where);
        f.beta = number("beta", &j, where);
        f.gamma = number("gamma", &j, where);
        f.lambda = number("lambda", &j, where);
        f.end = end(j, where);
        if (f.lambda < 0) fail(fmt::format("header key '{}lambda' < 0", where));
        return f;
    }
    Curve curve(const json& j, std::string_view where, const std::string& prefix) {
        Curve c;
        c.form = form(node(j, "normal_form", where), std::string(where) + "normal_form.");
        const std::size_t count = whole("samples", &j, where);
        if (count < 4)
            fail(
                fmt::format("header key '{}samples' = {}, expected an integer >= 4", where, count));
        c.ended = flag("ended", j, where);
        c.t_peak = number("t_peak", &j, where);
        c.x_peak = number("x_peak", &j, where);
        c.rtol = number("rtol", &j, where);
        c.interp_error = number("interp_error", &j, where);
        c.build_seconds = number("build_seconds", &j, where);
        c.t = take(prefix + "t", count);
        c.x = take(prefix + "x", count);
        c.v = take(prefix + "v", count);
        c.z = take(prefix + "z", count);
        if (c.t.front() != 0 || c.x.front() != 0 || c.v.front() != 1)
            fail("curve does not start at t = 0, x = 0, v = 1");
        for (std::size_t i = 1; i < count; ++i)
            if (!(c.t[i] > c.t[i - 1]))
                fail(fmt::format("curve times not increasing at sample {}", i));
        return c;
    }
    Axis axis(const json& j, std::string_view where) const {
        Axis a;
        a.lo = number("lo", &j, where);
        a.step = positive("step", &j, where);
        const double n = number("n", &j, where);
        if (n < 4 || n > 1e7 || n != std::floor(n))
            fail(fmt::format("header key '{}n' = {}, expected an integer >= 4", where, n));
        a.n = static_cast<int>(n);
        return a;
    }
    Grid grid(std::string_view name) {
        const json& g = node(header_, name, "");
        const std::string w = std::string(name) + ".";
        Grid out;
        out.x = axis(node(g, "x", w), w + "x.");
        out.v = axis(node(g, "v", w), w + "v.");
        out.x_scale = positive("x_scale", &g, w);
        out.x_power = positive("x_power", &g, w);
        out.v_scale = positive("v_scale", &g, w);
        out.v_power = positive("v_power", &g, w);
        const std::size_t count = static_cast<std::size_t>(out.x.n) * out.v.n;
        out.dv = take(std::string(name) + ".dv", count);
        out.dx = take(std::string(name) + ".dx", count);
        return out;
    }

private:
    std::string path_;
    json header_;
    int version_ = 0;
    std::vector<std::pair<std::string, std::vector<double>>> arrays_;
};

// The family's header ("family": exponent, lambda_unit, v_max, one curve
// header per member) and its arrays "family.J.t" ... added to `a`.
json family_json(const CurveFamily& f, Arrays& a) {
    json curves = json::array();
    for (std::size_t j = 0; j < f.curves.size(); ++j) {
        const Curve& c = f.curves[j];
        curves.push_back(curve_json(c));
        const std::string p = fmt::format("family.{}.", j);
        a.add(p + "t", c.t), a.add(p + "x", c.x), a.add(p + "v", c.v), a.add(p + "z", c.z);
    }
    return {{"exponent", f.exponent},
            {"lambda_unit", f.lambda_unit},
            {"v_max", f.v_max},
            {"lambda_note", "curve j has lambda = j lambda_unit v_max^exponent / (n - 1); a "
                            "contact's lambda = lambda_unit v0^exponent, v0 its impact speed"},
            {"curves", curves}};
}

// The family of a version 3 file, if its header has one (else empty).
CurveFamily read_family(Reader& r) {
    CurveFamily f;
    if (r.version() < 3 || !r.header().contains("family")) return f;
    const json& h = r.node(r.header(), "family", "");
    f.exponent = r.positive("exponent", &h, "family.");
    f.lambda_unit = r.positive("lambda_unit", &h, "family.");
    f.v_max = r.positive("v_max", &h, "family.");
    const json& cs = r.node(h, "curves", "family.");
    if (!cs.is_array() || cs.size() < 4)
        r.fail("header key 'family.curves' is not a list of at least 4 curves");
    for (std::size_t j = 0; j < cs.size(); ++j) {
        const std::string p = fmt::format("family.{}.", j);
        f.curves.push_back(r.curve(cs[j], "family.curves[" + std::to_string(j) + "].", p));
        const double want =
            f.lambda_max() * static_cast<double>(j) / static_cast<double>(cs.size() - 1);
        const double have = f.curves.back().form.lambda;
        if (!(std::abs(have - want) <= 1e-12 * f.lambda_max()))
            r.fail(
                fmt::format("family curve {} has lambda {}, the grid's node is {}", j, have, want));
    }
    return f;
}

} // namespace

void write_curve(const std::string& path, const Curve& c, const CurveFamily* family) {
    json h = curve_json(c);
    h["kind"] = "curve";
    h["format_version"] = format_version;
    Arrays a;
    a.add("t", c.t), a.add("x", c.x), a.add("v", c.v), a.add("z", c.z);
    if (family && !family->empty()) h["family"] = family_json(*family, a);
    write_file(path, h, a);
}

Curve read_curve(const std::string& path, CurveFamily* family) {
    Reader r(path, "curve");
    Curve c = r.curve(r.header(), "", "");
    if (family) *family = read_family(r);
    return c;
}

void write_motion_table(const std::string& path, const MotionTable& t) {
    json params = json::object();
    for (const auto& [n, v] : t.id.params)
        params[n] = v;
    json h = {{"kind", "motion"},
              {"format_version", format_version},
              {"law", t.id.law},
              {"params", params},
              {"end", to_string(t.id.end)},
              {"m_eff", t.id.m_eff},
              {"dt", t.dt},
              {"v_max", t.v_max},
              {"x_max", t.x_max},
              {"contact", grid_json(t.contact)},
              {"onset", grid_json(t.onset)},
              {"margin", t.margin},
              {"requested_accuracy", t.requested_accuracy},
              {"accuracy", t.accuracy()},
              {"err_dv", t.err_dv},
              {"err_dx", t.err_dx},
              {"scale_dv", t.scale_dv},
              {"scale_dx", t.scale_dx},
              {"build_seconds", t.build_seconds},
              {"integrations", t.integrations},
              {"curve", curve_json(t.curve)}};
    Arrays a;
    a.add("contact.dv", t.contact.dv), a.add("contact.dx", t.contact.dx);
    a.add("contact.x_sep", t.x_sep);
    a.add("onset.dv", t.onset.dv), a.add("onset.dx", t.onset.dx);
    a.add("curve.t", t.curve.t), a.add("curve.x", t.curve.x), a.add("curve.v", t.curve.v);
    a.add("curve.z", t.curve.z);
    if (!t.family.empty()) h["family"] = family_json(t.family, a);
    write_file(path, h, a);
}

MotionTable read_motion_table(const std::string& path) {
    Reader r(path, "motion");
    const json& h = r.header();
    MotionTable t;
    t.id.law = r.text("law");
    const json& params = r.node(h, "params", "");
    if (!params.is_object()) r.fail("header key 'params' is not an object");
    for (const auto& [name, value] : params.items())
        t.id.params.emplace_back(name, r.number(name, &params, "params."));
    t.id.end = r.end(h, "");
    t.id.m_eff = r.positive("m_eff");
    t.dt = r.positive("dt");
    t.v_max = r.positive("v_max");
    t.x_max = r.positive("x_max");
    t.contact = r.grid("contact");
    t.x_sep = r.take("contact.x_sep", static_cast<std::size_t>(t.contact.v.n));
    t.onset = r.grid("onset");
    t.requested_accuracy = r.number("requested_accuracy");
    t.err_dv = r.number("err_dv");
    t.err_dx = r.number("err_dx");
    t.scale_dv = r.positive("scale_dv");
    t.scale_dx = r.positive("scale_dx");
    t.build_seconds = r.number("build_seconds");
    t.integrations = static_cast<long>(r.whole("integrations"));
    t.curve = r.curve(r.node(h, "curve", ""), "curve.", "curve.");
    t.family = read_family(r);
    const double m = r.number("margin");
    if (m < 0 || m > 64 || m != std::floor(m))
        r.fail(fmt::format("header key 'margin' = {}, expected an integer in [0, 64]", m));
    t.margin = static_cast<int>(m);
    const double tol = 1e-9 * t.v_max;
    auto unit = [](const Axis& a) { return a.lo == 0 && std::abs(a.hi() - 1) <= 1e-12; };
    if (std::abs(t.contact.v.lo + t.v_max) > tol || std::abs(t.contact.v.hi() - t.v_max) > tol ||
        !unit(t.contact.x) || t.contact.x_scale != t.x_max)
        r.fail("contact grid does not span x in [0, x_max], v in [-v_max, v_max]");
    if (!unit(t.onset.x) || t.onset.x_scale != 1 || t.contact.v_power != 1 ||
        (t.onset.v_power == 1 ? t.onset.v.lo != 0 || std::abs(t.onset.v.hi() - t.v_max) > tol
                              : !unit(t.onset.v) || t.onset.v_scale != t.v_max))
        r.fail("onset grid does not span sigma in [0, 1], v in [0, v_max]");
    for (double e : t.x_sep)
        if (e < 0) r.fail("array 'contact.x_sep' holds a negative overlap");
    try {
        index_table(t);
    } catch (const InputError& e) {
        throw InputError(fmt::format("{}: {}", path, e.what()));
    }
    return t;
}

std::string describe(const std::string& path) {
    // Any kind, read and checked fully, so a corrupt file is refused here too.
    Reader r(path, "");
    if (r.text("kind") == "motion")
        read_motion_table(path);
    else
        read_curve(path);
    return r.header().dump(2);
}

} // namespace demlab::table
