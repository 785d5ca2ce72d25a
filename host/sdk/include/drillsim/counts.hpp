// Counts derived from real numbers (steps = duration / dt, outputs per interval, elements per length, cycles).
// A typo such as dt = 2e-40 for 2e-4 must be refused, not turned into a garbage integer by a cast: a count is
// accepted only if it is at least one, whole within a relative 1e-9, and small enough to count (at most
// max_count, 2^53 by default: beyond it doubles no longer hold every integer, and no run finishes anyway).
#pragma once

#include <cstdint>
#include <string>

namespace drillsim {

inline constexpr std::uint64_t max_exact_count = std::uint64_t{1} << 53;

/// total / step as a whole number. Throws ParameterError at `key` (with `what`, e.g. "duration / dt") unless
/// total / step is finite, >= 1, within 1e-9 (relative) of an integer and <= max_count.
std::uint64_t whole_count(double total, double step, const std::string& key, const std::string& what,
                          std::uint64_t max_count = max_exact_count);

/// round(total / step) with the same checks except wholeness: for counts a solver rounds on purpose (the
/// number of elements of a length, stored outputs of a duration). Throws ParameterError at `key`.
std::uint64_t rounded_count(double total, double step, const std::string& key, const std::string& what,
                            std::uint64_t max_count = max_exact_count);

/// `count` x `size` without overflow; throws ParameterError at `key` naming both when the product does not fit.
std::uint64_t checked_product(std::uint64_t count, std::uint64_t size, const std::string& key, const std::string& what);

}  // namespace drillsim
