#pragma once
// A file extension matching the content (YAML, JSON or XML), as OpenCV's FileStorage wanted one;
// the readers now choose the format from the content, so this only keeps the names honest.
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
