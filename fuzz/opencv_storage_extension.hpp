#pragma once
// The extension OpenCV's FileStorage expects for a file's content: YAML, JSON or XML.
#include "fuzz_input.hpp"

namespace lumis::fuzz {

inline std::string_view fileStorageExtension(const std::uint8_t* data, std::size_t size)
{
    std::size_t i = 0;
    while (i < size && (data[i] == ' ' || data[i] == '\n' || data[i] == '\r' || data[i] == '\t'))
        ++i;
    if (i < size && data[i] == '{')
        return ".json";
    if (i < size && data[i] == '<')
        return ".xml";
    return ".yml";
}

} // namespace lumis::fuzz
