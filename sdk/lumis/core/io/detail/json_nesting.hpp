#pragma once
// How deeply JSON text nests, found before it is parsed: JSON parsers (nlohmann, tinygltf)
// recurse once per level, so 200 000 '[' would overflow their stack (docs/reliability.md).
#include <cstddef>
#include <string_view>

namespace lumis {

// The deepest nesting of arrays and objects in `json` (0 for a scalar), found by scanning the
// text once without recursion; brackets inside strings (with their escapes) do not count.
// Stops early and returns a value above `stop_above` as soon as the depth passes it.
std::size_t jsonNestingDepth(std::string_view json, std::size_t stop_above);

} // namespace lumis
