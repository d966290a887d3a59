// --max-steps N and --max-memory GB, the resource budgets of the commands
// that run scenes (common/budget.hpp; docs/robustness.md).
#pragma once
#include "common/budget.hpp"
#include "common/errors.hpp"

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <cmath>
#include <cstdint>

namespace demlab::cli {

struct BudgetFlags {
    double max_steps = static_cast<double>(default_max_steps);
    double max_memory_gb = 0; // 0: half the machine's memory

    /// Checked --max-steps.
    std::int64_t steps() const {
        if (!(max_steps >= 1 && max_steps <= static_cast<double>(max_count)))
            throw InputError(fmt::format("--max-steps: expected a count from 1 to {:.3g}, got {}",
                                         static_cast<double>(max_count), max_steps));
        return static_cast<std::int64_t>(max_steps);
    }
    /// Checked --max-memory in bytes (0: the default budget).
    double memory_bytes() const {
        if (!(std::isfinite(max_memory_gb) && max_memory_gb >= 0))
            throw InputError(fmt::format("--max-memory: expected gigabytes > 0 (or 0 for half "
                                         "the machine's memory), got {}",
                                         max_memory_gb));
        return max_memory_gb * 1e9;
    }
};

inline void add_budget_flags(CLI::App* cmd, BudgetFlags& f, bool steps) {
    if (steps)
        cmd->add_option("--max-steps", f.max_steps,
                        "step budget: refuse a run of more steps (a step costs ~20 ns per "
                        "contact)")
            ->capture_default_str();
    cmd->add_option("--max-memory", f.max_memory_gb,
                    "memory budget for the trajectory, GB (0 or left out: half of physical "
                    "memory)");
}

} // namespace demlab::cli
