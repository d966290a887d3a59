#include "dem/body_names.hpp"

#include <algorithm>
#include <cctype>

namespace demlab::dem {
namespace {

// id = prefix + a decimal number without leading zeros (or "0"): the
// number, and the prefix's length; -1 when the id ends otherwise.
long long trailing_number(const std::string& id, std::size_t& prefix_len) {
    std::size_t k = id.size();
    while (k > 0 && std::isdigit(static_cast<unsigned char>(id[k - 1])))
        --k;
    const std::size_t digits = id.size() - k;
    if (digits == 0 || digits > 15 || (digits > 1 && id[k] == '0')) return -1;
    prefix_len = k;
    return std::stoll(id.substr(k));
}

} // namespace

BodyNames::BodyNames(const std::vector<Body>& bodies) : size_(bodies.size()) {
    for (std::size_t i = 0; i < bodies.size(); ++i) {
        const std::string& id = bodies[i].id;
        std::size_t plen = 0;
        const long long num = trailing_number(id, plen);
        if (num >= 0 && !runs_.empty()) {
            const Run& last = runs_.back();
            if (last.number >= 0 && last.number + static_cast<long long>(i - last.start) == num &&
                id.compare(0, plen, last.prefix) == 0 && last.prefix.size() == plen)
                continue; // extends the run
        }
        if (num >= 0)
            runs_.push_back({i, id.substr(0, plen), num});
        else
            runs_.push_back({i, id, -1});
    }
}

std::string BodyNames::operator[](std::size_t i) const {
    const auto it = std::upper_bound(runs_.begin(), runs_.end(), i,
                                     [](std::size_t v, const Run& r) { return v < r.start; });
    const Run& r = *(it - 1);
    if (r.number < 0) return r.prefix;
    return r.prefix + std::to_string(r.number + static_cast<long long>(i - r.start));
}

std::size_t BodyNames::bytes() const {
    std::size_t s = runs_.capacity() * sizeof(Run);
    for (const Run& r : runs_)
        s += r.prefix.capacity() > 15 ? r.prefix.capacity() : 0;
    return s;
}

} // namespace demlab::dem
