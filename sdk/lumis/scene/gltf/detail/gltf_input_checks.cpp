#include <lumis/scene/gltf/detail/gltf_input_checks.hpp>

#include <algorithm>
#include <filesystem>
#include <system_error>

namespace lumis {

std::optional<std::string> insideFolder(const std::string& asset_folder, const std::string& candidate) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::path folder = fs::weakly_canonical(fs::absolute(asset_folder.empty() ? "." : asset_folder, ec), ec);
    if (ec) return std::nullopt;
    const fs::path file = fs::weakly_canonical(fs::absolute(candidate, ec), ec);
    if (ec) return std::nullopt;
    // Component-wise prefix test: "/a/bc" is not inside "/a/b".
    auto f = folder.begin(), p = file.begin();
    for (; f != folder.end(); ++f, ++p) {
        if (f->empty()) continue; // a trailing separator gives an empty last component
        if (p == file.end() || *f != *p) return std::nullopt;
    }
    if (p == file.end()) return std::nullopt; // the folder itself is not a file in it
    return file.string();
}

} // namespace lumis
