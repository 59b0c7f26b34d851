#include "scene/gltf/gltf_input_checks.hpp"

#include <algorithm>
#include <cstring>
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

namespace {

std::uint32_t bigEndian(const unsigned char* p, int bytes) {
    std::uint32_t value = 0;
    for (int k = 0; k < bytes; ++k) value = value << 8 | p[k];
    return value;
}

std::optional<DeclaredImageSize> jpegSize(const unsigned char* bytes, std::size_t size) {
    std::size_t at = 2; // after SOI
    while (at + 4 <= size) {
        if (bytes[at] != 0xFF) return std::nullopt;
        const unsigned char marker = bytes[at + 1];
        if (marker == 0xFF) { // fill byte
            ++at;
            continue;
        }
        if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD8)) { // no length field
            at += 2;
            continue;
        }
        const std::size_t length = bigEndian(bytes + at + 2, 2);
        if (length < 2) return std::nullopt;
        const bool start_of_frame = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
        if (start_of_frame) {
            if (at + 9 > size) return std::nullopt;
            return DeclaredImageSize{bigEndian(bytes + at + 7, 2), bigEndian(bytes + at + 5, 2)};
        }
        if (marker == 0xDA || marker == 0xD9) return std::nullopt; // scan data before any frame header
        at += 2 + length;
    }
    return std::nullopt;
}

} // namespace

std::optional<DeclaredImageSize> declaredImageSize(const unsigned char* bytes, std::size_t size) {
    static const unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
    if (size >= 24 && std::memcmp(bytes, kPng, 8) == 0 && std::memcmp(bytes + 12, "IHDR", 4) == 0) {
        return DeclaredImageSize{bigEndian(bytes + 16, 4), bigEndian(bytes + 20, 4)};
    }
    if (size >= 4 && bytes[0] == 0xFF && bytes[1] == 0xD8) return jpegSize(bytes, size);
    return std::nullopt;
}

} // namespace lumis
