#include <lumis/core/io/detail/json_nesting.hpp>

#include <algorithm>

namespace lumis {

std::size_t jsonNestingDepth(std::string_view json, std::size_t stop_above)
{
    std::size_t depth = 0, deepest = 0;
    bool in_string = false, escaped = false;
    for (const char c : json) {
        if (in_string) {
            if (escaped)
                escaped = false;
            else if (c == '\\')
                escaped = true;
            else if (c == '"')
                in_string = false;
            continue;
        }
        if (c == '"') {
            in_string = true;
        } else if (c == '[' || c == '{') {
            deepest = std::max(deepest, ++depth);
            if (deepest > stop_above)
                return deepest;
        } else if ((c == ']' || c == '}') && depth > 0) {
            --depth; // unbalanced closers are the parser's to report
        }
    }
    return deepest;
}

} // namespace lumis
