#pragma once
// Checks the glTF loader makes before a byte reaches tinygltf (docs/reliability.md): how deeply
// the JSON nests (tinygltf and nlohmann recurse once per level), whether an asset's URI stays in
// the asset's folder.
#include <lumis/core/io/detail/json_nesting.hpp>

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace lumis {

// jsonNestingDepth (the JSON depth check) is in lumis/core/io/detail/json_nesting.hpp.

// Where a file an asset refers to lives: `candidate` (already joined to the asset's folder) if
// its weakly canonical path, symbolic links resolved, lies inside `asset_folder`; nothing when
// it escapes (through "..", an absolute path or a link).
std::optional<std::string> insideFolder(const std::string& asset_folder, const std::string& candidate);

// The pixel size an image declares is read by readImageDimensions (lumis/core/image/image_header.hpp).

} // namespace lumis
