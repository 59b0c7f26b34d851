#pragma once
// Checks the glTF loader makes before a byte reaches tinygltf (docs/reliability.md): how deeply
// the JSON nests (tinygltf and nlohmann recurse once per level), whether an asset's URI stays in
// the asset's folder, and the pixel size a PNG or JPEG header declares (before stb decodes it).
#include "core/io/json_nesting.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace lumis {

// jsonNestingDepth (the JSON depth check) is in core/io/json_nesting.hpp.

// Where a file an asset refers to lives: `candidate` (already joined to the asset's folder) if
// its weakly canonical path, symbolic links resolved, lies inside `asset_folder`; nothing when
// it escapes (through "..", an absolute path or a link).
std::optional<std::string> insideFolder(const std::string& asset_folder, const std::string& candidate);

struct DeclaredImageSize {
    std::uint32_t width = 0;
    std::uint32_t height = 0;
};

// The size in a PNG (IHDR) or JPEG (SOFn) header; nothing for other or unreadable formats.
std::optional<DeclaredImageSize> declaredImageSize(const unsigned char* bytes, std::size_t size);

} // namespace lumis
