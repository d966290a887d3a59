// The scene ids of a many-body run's bodies, held without the scene's body
// list: a `[[fill]]` names its bodies PREFIX0, PREFIX1, ..., so a run of
// consecutive bodies whose ids count up by one under one prefix is stored
// as that prefix and its first number; any other id is stored as it is.
// The engine names bodies only in its error messages, and a run that owns
// its scene frees the body list once the engine has its own arrays
// (dem::run_many(Scene&&)), which at 10^5 bodies is 128 B a body.
#pragma once
#include "common/scene.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace demlab::dem {

class BodyNames {
public:
    BodyNames() = default;
    explicit BodyNames(const std::vector<Body>& bodies);

    /// The id of scene body i (i < size()).
    std::string operator[](std::size_t i) const;
    std::size_t size() const { return size_; }
    /// Heap bytes held.
    std::size_t bytes() const;

private:
    struct Run {
        std::size_t start = 0; // scene index of the run's first body
        std::string prefix;    // the whole id when number < 0
        long long number = -1; // the first body's number
    };
    std::vector<Run> runs_; // by start
    std::size_t size_ = 0;
};

} // namespace demlab::dem
