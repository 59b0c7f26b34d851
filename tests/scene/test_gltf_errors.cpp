// Broken glTF input: missing, truncated, random and renumbered files, accessors and views past
// their ends, bad indices, node cycles and missing buffers all give lumis::Error naming the file.
#include <lumis/core/error.hpp>
#include <lumis/scene/gltf/gltf_loader.hpp>
#include "support/gltf_test_assets.hpp"
#include "support/temp_dir.hpp"

#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

using namespace lumis::test;

// Loading `path` must throw lumis::Error whose message names the file (and `detail`, if given).
void expectErrorNaming(const fs::path& path, const std::string& detail = "") {
    try {
        lumis::loadGltf(path.string());
        ADD_FAILURE() << "no error for " << path;
    } catch (const lumis::Error& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find(path.filename().string()), std::string::npos) << message;
        if (!detail.empty()) {
            EXPECT_NE(message.find(detail), std::string::npos) << message;
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Broken input: lumis::Error naming the file, never a crash or an out-of-bounds read.

TEST(GltfLoaderErrors, MissingFile) {
    TempDir dir;
    expectErrorNaming(dir / "nowhere.glb", "does not exist");
}

TEST(GltfLoaderErrors, GlbTruncatedToHalf) {
    std::vector<char> bytes = readBytes(modelPath("sphere.glb"));
    ASSERT_GT(bytes.size(), 1000u);
    bytes.resize(bytes.size() / 2);
    TempDir dir;
    writeBytes(dir / "half_sphere.glb", bytes);
    expectErrorNaming(dir / "half_sphere.glb", "truncated");
}

TEST(GltfLoaderErrors, RandomBytesAsGlbAndAsGltf) {
    std::mt19937 random(1234);
    std::vector<char> bytes(4096);
    for (char& b : bytes) b = static_cast<char>(random() & 0xffu);
    TempDir dir;
    writeBytes(dir / "noise.glb", bytes);
    writeBytes(dir / "noise.gltf", bytes);
    expectErrorNaming(dir / "noise.glb");
    expectErrorNaming(dir / "noise.gltf");
    // Random bytes behind a valid GLB header and JSON chunk length.
    std::memcpy(bytes.data(), "glTF", 4);
    writeBytes(dir / "noise_magic.glb", bytes);
    expectErrorNaming(dir / "noise_magic.glb");
}

TEST(GltfLoaderErrors, AccessorPastTheEndOfItsBufferView) {
    TriangleAsset asset;
    asset.position_count = 100;
    TempDir dir;
    writeText(dir / "long_accessor.gltf", asset.json());
    expectErrorNaming(dir / "long_accessor.gltf", "accessor 0");
}

TEST(GltfLoaderErrors, BufferViewPastTheEndOfItsBuffer) {
    TriangleAsset asset;
    asset.view0_length = 1000;
    asset.position_count = 80;
    TempDir dir;
    writeText(dir / "long_view.gltf", asset.json());
    expectErrorNaming(dir / "long_view.gltf", "past the end of its buffer");
}

TEST(GltfLoaderErrors, IndexOutOfRange) {
    TriangleAsset asset;
    asset.last_index = 7;
    TempDir dir;
    writeText(dir / "bad_index.gltf", asset.json());
    expectErrorNaming(dir / "bad_index.gltf", "index 2 is 7");
}

TEST(GltfLoaderErrors, NodeCycleAndMissingChild) {
    TriangleAsset cycle;
    cycle.child_children = R"(, "children": [0])";
    TempDir dir;
    writeText(dir / "cycle.gltf", cycle.json());
    expectErrorNaming(dir / "cycle.gltf", "cycle");
    TriangleAsset dangling;
    dangling.child_children = R"(, "children": [42])";
    writeText(dir / "dangling.gltf", dangling.json());
    expectErrorNaming(dir / "dangling.gltf", "node 42");
}

TEST(GltfLoaderErrors, MissingExternalBuffer) {
    const std::string json = R"({"asset": {"version": "2.0"}, "scenes": [{"nodes": []}],
  "buffers": [{"byteLength": 64, "uri": "absent.bin"}]})";
    TempDir dir;
    writeText(dir / "external.gltf", json);
    expectErrorNaming(dir / "external.gltf", "absent.bin");
}

// Digits of the JSON chunk changed at random keep the JSON valid but point offsets, counts,
// indices and strides anywhere: each file must load or throw lumis::Error (run under ASan, this
// is also the out-of-bounds check).
TEST(GltfLoaderErrors, RandomlyRenumberedFilesLoadOrThrowLumisError) {
    const std::vector<char> original = readBytes(modelPath("torus.glb"));
    std::uint32_t json_length = 0;
    std::memcpy(&json_length, original.data() + 12, 4);
    ASSERT_LT(20 + json_length, original.size());
    std::vector<std::size_t> digits;
    for (std::size_t i = 20; i < 20 + json_length; ++i) {
        if (original[i] >= '0' && original[i] <= '9') digits.push_back(i);
    }
    std::mt19937 random(42);
    TempDir dir;
    int errors = 0;
    for (int trial = 0; trial < 300; ++trial) {
        std::vector<char> bytes = original;
        for (int k = 0; k < 1 + trial % 3; ++k) {
            bytes[digits[random() % digits.size()]] = static_cast<char>('0' + random() % 10);
        }
        writeBytes(dir / "renumbered.glb", bytes);
        try {
            lumis::loadGltf((dir / "renumbered.glb").string());
        } catch (const lumis::Error&) {
            ++errors;
        }
    }
    EXPECT_GT(errors, 30); // most changes hit lengths, offsets or counts
}

} // namespace
