#pragma once
// JSON for the command line's stdout and files. nlohmann::json prints NaN and infinities as
// `null`, which a reader would take for "no value": every number is checked first, and a
// non-finite one is an Error naming where it is (the core reports saturated values as finite
// numbers and counts them, so reaching this is a bug worth a loud failure, never a silent null).
#include <lumis/core/error.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <string>
#include <string_view>

namespace lumis::cli {

namespace detail {
inline void requireFiniteNumbers(const nlohmann::json& j, const std::string& where, std::string_view what)
{
    if (j.is_number_float()) {
        const double v = j.get<double>();
        if (!std::isfinite(v))
            throw Error(std::string(what) + ": the value at " + where + " is " + (std::isnan(v) ? "NaN" : "infinite") +
                        "; lumis does not print it as null");
    } else if (j.is_array()) {
        for (std::size_t k = 0; k < j.size(); ++k)
            requireFiniteNumbers(j[k], where + "[" + std::to_string(k) + "]", what);
    } else if (j.is_object()) {
        for (auto it = j.begin(); it != j.end(); ++it)
            requireFiniteNumbers(it.value(), where + "." + it.key(), what);
    }
}
} // namespace detail

// `j` as text (indent as nlohmann's dump), or an Error when a number in it is NaN or infinite.
// `what` names the output in the message ("the light estimate", "lumis sh --json").
inline std::string dumpFiniteJson(const nlohmann::json& j, int indent, std::string_view what)
{
    detail::requireFiniteNumbers(j, "$", what);
    return j.dump(indent);
}

} // namespace lumis::cli
