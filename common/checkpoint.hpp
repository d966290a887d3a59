// Checkpoint files (checkpoint.bin): a versioned binary container of the
// state a run needs to continue bit for bit, written atomically.
//
// Layout: the magic "DEMLABCK", a little-endian uint32 format version, the
// uint64 length of the payload, its FNV-1a 64 digest, the payload. The
// payload is a sequence of values written by ByteWriter and read back in
// the same order by ByteReader: integers and doubles as their raw 8 bytes
// (so every bit survives), strings and arrays with a uint64 length before
// them. Reading checks the magic, the version, the length and the digest,
// and every read checks the bytes left: a truncated or altered file is an
// InputError naming it, never a run continued from garbage.
#pragma once
#include "common/vec.hpp"

#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

namespace demlab {

inline constexpr std::uint32_t checkpoint_version = 1;

class ByteWriter {
public:
    template <class T>
    requires std::is_trivially_copyable_v<T>
    void put(const T& v) { bytes_.append(reinterpret_cast<const char*>(&v), sizeof(T)); }
    void put(const std::string& s) {
        put<std::uint64_t>(s.size());
        bytes_.append(s);
    }
    template <class T>
    requires std::is_trivially_copyable_v<T>
    void put(const std::vector<T>& v) {
        put<std::uint64_t>(v.size());
        bytes_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
    }
    void put(const std::vector<Vec3>& v) {
        put<std::uint64_t>(v.size());
        for (const Vec3& x : v)
            put(x.x()), put(x.y()), put(x.z());
    }
    const std::string& bytes() const { return bytes_; }

private:
    std::string bytes_;
};

class ByteReader {
public:
    /// `what` names the source in errors (the file's path).
    ByteReader(std::string bytes, std::string what)
        : bytes_(std::move(bytes)), what_(std::move(what)) {}
    template <class T>
    requires std::is_trivially_copyable_v<T>
    void get(T& v) {
        need(sizeof(T));
        std::memcpy(&v, bytes_.data() + at_, sizeof(T));
        at_ += sizeof(T);
    }
    template <class T>
    T get() {
        T v{};
        get(v);
        return v;
    }
    void get(std::string& s) {
        const std::size_t n = count(1);
        s.assign(bytes_.data() + at_, n);
        at_ += n;
    }
    template <class T>
    requires std::is_trivially_copyable_v<T>
    void get(std::vector<T>& v) {
        const std::size_t n = count(sizeof(T));
        v.resize(n);
        if (n) std::memcpy(v.data(), bytes_.data() + at_, n * sizeof(T));
        at_ += n * sizeof(T);
    }
    void get(std::vector<Vec3>& v) {
        const std::size_t n = count(3 * sizeof(double));
        v.resize(n);
        for (Vec3& x : v)
            get(x.x()), get(x.y()), get(x.z());
    }
    /// A vector that must keep its size (arrays sized by the scene).
    template <class V>
    void get_sized(V& v, const char* name) {
        const std::size_t want = v.size();
        get(v);
        if (v.size() != want) mismatch(name);
    }
    bool done() const { return at_ == bytes_.size(); }
    [[noreturn]] void mismatch(const std::string& what) const;

private:
    std::size_t count(std::size_t elem) {
        const auto n = get<std::uint64_t>();
        if (elem && n > (bytes_.size() - at_) / elem) truncated();
        return static_cast<std::size_t>(n);
    }
    void need(std::size_t n) const {
        if (bytes_.size() - at_ < n) truncated();
    }
    [[noreturn]] void truncated() const;

    std::string bytes_;
    std::string what_;
    std::size_t at_ = 0;
};

/// Writes the payload as a checkpoint file at `path`, atomically (a
/// temporary next to it, then rename).
void write_checkpoint(const std::string& path, const std::string& payload);

/// The payload of the checkpoint file at `path`; InputError naming the file
/// when it is missing, not a checkpoint, of another version, truncated or
/// altered.
ByteReader read_checkpoint(const std::string& path);

} // namespace demlab
