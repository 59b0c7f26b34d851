#pragma once
// Checks on JSON text that come before and beside parsing it: a nesting-depth bound (a parser
// recurses once per level, so 200 000 '[' would overflow its stack) and the nearest known key,
// for an error that says what a misspelt key was meant to be.
#include <lumis/core/io/detail/json_nesting.hpp>

#include <span>
#include <string>
#include <string_view>

namespace lumis {

// jsonNestingDepth (the JSON depth check) is in lumis/core/io/detail/json_nesting.hpp.

// The entry of `known` with the smallest edit distance to `key`, or "" when none is close
// enough to be a likely misspelling (at most a third of the key's length, at least 1, at most 3).
std::string nearestKnownKey(std::string_view key, std::span<const std::string_view> known);

} // namespace lumis
