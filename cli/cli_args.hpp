#pragma once
// Small helpers shared by the lumis subcommands' argument parsing.
#include <cstdio>
#include <exception>
#include <string>

namespace lumis::cli {

inline bool parseNumber(const std::string& text, double& value)
{
    try {
        std::size_t used = 0;
        value = std::stod(text, &used);
        return used == text.size();
    } catch (const std::exception&) {
        return false;
    }
}

inline bool parseWholeNumber(const std::string& text, int& value)
{
    double v = 0.0;
    if (!parseNumber(text, v) || v < 0 || v > 1e9 || v != static_cast<int>(v))
        return false;
    value = static_cast<int>(v);
    return true;
}

// Prints "lumis COMMAND: message" and the usage text to stderr; returns the usage exit code 2.
inline int usageError(const char* command, const std::string& message, const char* usage)
{
    std::fprintf(stderr, "lumis %s: %s\n%s", command, message.c_str(), usage);
    return 2;
}

} // namespace lumis::cli
