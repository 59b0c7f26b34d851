// Hostile glTF (issue 11): files of a few hundred bytes that asked for gigabytes, wrote past a
// heap array, recursed 200 000 levels, walked 2^30 node paths or read /etc/passwd. Each now gives
// a lumis::Error naming the file and the limit, at once.
#include <lumis/core/error.hpp>
#include <lumis/core/image/image_header.hpp>
#include <lumis/scene/gltf/detail/gltf_input_checks.hpp>
#include <lumis/scene/gltf/gltf_loader.hpp>
#include "support/error_text.hpp"
#include "support/gltf_test_assets.hpp"
#include "support/temp_dir.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <sys/stat.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

using namespace lumis::test;

// Writes `json` as `name` in `dir` and returns the loader's error message.
std::string loadError(const TempDir& dir, const std::string& name, const std::string& json,
                      const lumis::GltfLoadOptions& options = {}) {
    writeText(dir / name, json);
    return errorOf([&] { lumis::loadGltf((dir / name).string(), options); });
}

// `json` as the JSON chunk of a GLB (no binary chunk).
std::vector<char> glbOf(std::string json) {
    while (json.size() % 4 != 0) json += ' ';
    const auto le = [](std::vector<char>& out, std::uint32_t v) {
        for (int k = 0; k < 4; ++k) out.push_back(static_cast<char>((v >> (8 * k)) & 0xffu));
    };
    std::vector<char> bytes = {'g', 'l', 'T', 'F'};
    le(bytes, 2);
    le(bytes, static_cast<std::uint32_t>(20 + json.size()));
    le(bytes, static_cast<std::uint32_t>(json.size()));
    bytes.insert(bytes.end(), {'J', 'S', 'O', 'N'});
    bytes.insert(bytes.end(), json.begin(), json.end());
    return bytes;
}

// ---------------------------------------------------------------------------------------------
// Accessors without a bufferView ("all zeros") had no bound at all.

TEST(GltfHostile, ZeroAccessorCountAbove32BitsIsRefusedNotTruncated) {
    // 2^32 + 1 elements: the array was sized by static_cast<unsigned>(count) = 1 and then
    // written 2^32 + 1 times (a heap-buffer-overflow write).
    TempDir dir;
    const std::string message = loadError(dir, "huge_count.gltf", zeroAccessorAsset((std::uint64_t{1} << 32) + 1));
    EXPECT_TRUE(contains(message, "huge_count.gltf")) << message;
    EXPECT_TRUE(contains(message, "4294967297 elements")) << message;
    EXPECT_TRUE(contains(message, "limit of " + std::to_string(lumis::kMaxGltfVerticesPerPrimitive))) << message;
}

TEST(GltfHostile, ZeroAccessorOf300MillionVerticesIsRefused) {
    // Was 3.5 GB and 21 s of zeros.
    TempDir dir;
    const std::string message = loadError(dir, "zeros.gltf", zeroAccessorAsset(300'000'000));
    EXPECT_TRUE(contains(message, "POSITION (accessor 0) has 300000000 elements")) << message;
}

TEST(GltfHostile, ZeroIndexAccessorIsRefused) {
    // tinygltf itself wants a bufferView for indices; an index count is then bounded by its bytes.
    TempDir dir;
    const std::string message = loadError(dir, "zero_indices.gltf", zeroAccessorAsset(3, std::uint64_t{1} << 40));
    EXPECT_TRUE(contains(message, "zero_indices.gltf")) << message;
}

TEST(GltfHostile, SmallZeroAccessorStillLoads) {
    TempDir dir;
    writeText(dir / "three_zeros.gltf", zeroAccessorAsset(3));
    osg::ref_ptr<osg::Node> root = lumis::loadGltf((dir / "three_zeros.gltf").string());
    const std::vector<PlacedGeometry> all = geometriesOf(*root);
    ASSERT_EQ(all.size(), 1u);
    EXPECT_EQ(arrayAs<osg::Vec3Array>(all[0].geometry->getVertexArray()).size(), 3u);
}

TEST(GltfHostile, ManyPrimitivesUnderThePerPrimitiveLimitAreBoundedInAll) {
    // Three primitives of 2^24 zero vertices each: every one is allowed, together they are not,
    // and the file is refused before the first is converted.
    std::string json = zeroAccessorAsset(lumis::kMaxGltfVerticesPerPrimitive);
    const std::string one = R"({"attributes": {"POSITION": 0}})";
    json.replace(json.find(one), one.size(), one + ", " + one + ", " + one);
    TempDir dir;
    const std::string message = loadError(dir, "many.gltf", json);
    EXPECT_TRUE(contains(message, "vertices in all")) << message;
}

TEST(GltfHostile, AccessorOffsetsNearSizeMaxDoNotWrapAround) {
    // byteOffset + count · stride overflows 64 bits if computed naively.
    TriangleAsset asset;
    std::string json = asset.json();
    const std::string view = R"("bufferView": 0, "componentType": 5126, "count": 3,)";
    json.replace(json.find(view), view.size(),
                 R"("bufferView": 0, "byteOffset": 18446744073709551600, "componentType": 5126, "count": 3,)");
    TempDir dir;
    const std::string message = loadError(dir, "wrap.gltf", json);
    EXPECT_TRUE(contains(message, "wrap.gltf")) << message;
}

// ---------------------------------------------------------------------------------------------
// The node hierarchy: glTF allows one parent per node.

TEST(GltfHostile, NodeWithTwoParentsIsRefusedNamingIt) {
    // 30 levels of two nodes sharing both children: 2^30 paths, an endless cull before.
    TempDir dir;
    const std::string message = loadError(dir, "shared.gltf", sharedNodesAsset(30));
    EXPECT_TRUE(contains(message, "shared.gltf")) << message;
    EXPECT_TRUE(contains(message, "node 2 'L1_0' has two parents (nodes 0 and 1)")) << message;
}

TEST(GltfHostile, SceneRootThatIsAlsoAChildIsRefused) {
    TriangleAsset asset;
    std::string json = asset.json();
    const std::string roots = R"("nodes": [0, 2])";
    json.replace(json.find(roots), roots.size(), R"("nodes": [0, 1, 2])");
    TempDir dir;
    const std::string message = loadError(dir, "root_child.gltf", json);
    EXPECT_TRUE(contains(message, "node 1 is a root of the scene but also a child of node 0")) << message;
    json.replace(json.find(R"("nodes": [0, 1, 2])"), 18, R"("nodes": [0, 2, 2])");
    const std::string twice = loadError(dir, "twice.gltf", json);
    EXPECT_TRUE(contains(twice, "lists node 2 twice")) << twice;
}

TEST(GltfHostile, HierarchyDeeperThanTheLimitIsRefused) {
    TempDir dir;
    const std::string message = loadError(dir, "chain.gltf", nodeChainAsset(lumis::kMaxGltfNodeDepth + 1));
    EXPECT_TRUE(contains(message, "deeper than the limit of " + std::to_string(lumis::kMaxGltfNodeDepth))) << message;
    writeText(dir / "chain_ok.gltf", nodeChainAsset(lumis::kMaxGltfNodeDepth));
    EXPECT_NO_THROW(lumis::loadGltf((dir / "chain_ok.gltf").string()));
}

// ---------------------------------------------------------------------------------------------
// JSON nesting: tinygltf recursed once per level of `extras` (200 000 levels overflowed the stack).

TEST(GltfHostile, DeeplyNestedExtrasAreRefusedBeforeParsing) {
    TempDir dir;
    const std::string message = loadError(dir, "deep.gltf", deepExtrasAsset(200'000));
    EXPECT_TRUE(contains(message, "deep.gltf")) << message;
    EXPECT_TRUE(contains(message, "limit of " + std::to_string(lumis::kMaxGltfJsonDepth) + " levels")) << message;

    writeBytes(dir / "deep.glb", glbOf(deepExtrasAsset(200'000)));
    const std::string glb = errorOf([&] { lumis::loadGltf((dir / "deep.glb").string()); });
    EXPECT_TRUE(contains(glb, "deep.glb")) << glb;
    EXPECT_TRUE(contains(glb, "levels")) << glb;

    // Within the limit it loads (the asset object and scenes take two levels).
    writeText(dir / "shallow.gltf", deepExtrasAsset(lumis::kMaxGltfJsonDepth - 2));
    EXPECT_NO_THROW(lumis::loadGltf((dir / "shallow.gltf").string()));
}


// ---------------------------------------------------------------------------------------------
// URIs stay in the asset's folder.

TEST(GltfHostile, BufferUriOutsideTheAssetFolderIsRefused) {
    TempDir dir;
    fs::create_directories(dir / "asset");
    writeBytes(dir / "outside.bin", triangleBufferBytes());
    const std::string message = loadError(dir, "asset/up.gltf", externalBufferAsset("../outside.bin"));
    EXPECT_TRUE(contains(message, "up.gltf")) << message;
    EXPECT_TRUE(contains(message, "outside the asset's folder")) << message;
    EXPECT_TRUE(contains(message, "allow_outside_asset_folder")) << message;

    lumis::GltfLoadOptions allowed;
    allowed.allow_outside_asset_folder = true;
    EXPECT_NO_THROW(lumis::loadGltf((dir / "asset/up.gltf").string(), allowed));
}

TEST(GltfHostile, AbsoluteAndDeepParentUrisAreRefused) {
    TempDir dir;
    for (const std::string uri : {"/etc/passwd", "../../../../../../../../etc/passwd"}) {
        const std::string message = loadError(dir, "passwd.gltf", externalBufferAsset(uri, 10));
        EXPECT_TRUE(contains(message, "passwd.gltf")) << uri << ": " << message;
        EXPECT_FALSE(contains(message, "root:")) << message; // nothing of the file is quoted
        EXPECT_EQ(message.find("(no lumis::Error)"), std::string::npos) << uri;
    }
}

TEST(GltfHostile, LinkOutOfTheAssetFolderIsRefused) {
    TempDir dir;
    fs::create_directories(dir / "asset");
    writeBytes(dir / "secret.bin", triangleBufferBytes());
    fs::create_symlink(dir / "secret.bin", dir / "asset/linked.bin");
    const std::string message = loadError(dir, "asset/link.gltf", externalBufferAsset("linked.bin"));
    EXPECT_TRUE(contains(message, "outside the asset's folder")) << message;
}

TEST(GltfHostile, BufferInASubfolderAndDataUrisStillLoad) {
    TempDir dir;
    fs::create_directories(dir / "buffers");
    writeBytes(dir / "buffers/triangle.bin", triangleBufferBytes());
    writeText(dir / "sub.gltf", externalBufferAsset("buffers/triangle.bin"));
    osg::ref_ptr<osg::Node> root = lumis::loadGltf((dir / "sub.gltf").string());
    EXPECT_EQ(geometriesOf(*root).size(), 1u);
    writeText(dir / "data.gltf", TriangleAsset{}.json());
    EXPECT_NO_THROW(lumis::loadGltf((dir / "data.gltf").string()));
}

TEST(GltfHostile, FifoAndDeviceBuffersAreRefusedWithoutBlocking) {
    TempDir dir;
    ASSERT_EQ(::mkfifo((dir / "pipe.bin").c_str(), 0600), 0);
    const std::string fifo = loadError(dir, "fifo.gltf", externalBufferAsset("pipe.bin"));
    EXPECT_TRUE(contains(fifo, "FIFO")) << fifo;
    lumis::GltfLoadOptions allowed;
    allowed.allow_outside_asset_folder = true;
    const std::string device = loadError(dir, "device.gltf", externalBufferAsset("/dev/zero", 1 << 20), allowed);
    EXPECT_TRUE(contains(device, "device")) << device;
    // The glTF file itself.
    const std::string self = errorOf([&] { lumis::loadGltf((dir / "pipe.bin").string()); });
    EXPECT_TRUE(contains(self, "FIFO")) << self;
}

// ---------------------------------------------------------------------------------------------
// Images: the size a header declares is checked before stb allocates it.

TEST(GltfHostile, ImageDeclaringTooManyPixelsIsRefusedBeforeDecoding) {
    // 46340 × 23170 RGBA: 4.3 GB asked for by 33 bytes.
    const std::string uri = "data:image/png;base64," + base64(pngHeader(46340, 23170));
    TempDir dir;
    const std::string message = loadError(dir, "big_image.gltf", texturedAsset(uri));
    EXPECT_TRUE(contains(message, "big_image.gltf")) << message;
    EXPECT_TRUE(contains(message, "image 0 declares 46340x23170 pixels")) << message;
}

TEST(GltfHostile, ImageInABufferViewPastItsBufferIsRefusedBeforeItIsRead) {
    // tinygltf hands the image's bytes over without checking the view against the buffer.
    std::string json = texturedAsset("x.png");
    json.replace(json.find(R"({"uri": "x.png"})"), 16, R"({"bufferView": 1, "mimeType": "image/png"})");
    json.replace(json.find(R"({"buffer": 0, "byteLength": 36})"), 31,
                 R"({"buffer": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 30, "byteLength": 1000000})");
    TempDir dir;
    const std::string message = loadError(dir, "image_view.gltf", json);
    EXPECT_TRUE(contains(message, "image_view.gltf")) << message;
    EXPECT_TRUE(contains(message, "image 0 lies in bufferView 1, which runs past its buffer")) << message;
}

TEST(GltfHostile, ImagesTogetherPastTheTotalPixelLimitAreRefusedBeforeTheNextIsDecoded) {
    // Three real 64x64 PNGs (4096 px each) under a limit of 10000: the third is refused.
    std::vector<unsigned char> png;
    ASSERT_TRUE(cv::imencode(".png", cv::Mat(64, 64, CV_8UC4, cv::Scalar(10, 20, 30, 255)), png));
    const std::string uri = "data:image/png;base64," + base64(png);
    std::string json = texturedAsset(uri);
    const std::string one = R"({"uri": ")" + uri + R"("})";
    json.replace(json.find(one), one.size(), one + ", " + one + ", " + one);
    TempDir dir;
    lumis::GltfLoadOptions limited;
    limited.max_total_image_pixels = 10000;
    const std::string message = loadError(dir, "three_images.gltf", json, limited);
    EXPECT_TRUE(contains(message, "three_images.gltf")) << message;
    EXPECT_TRUE(contains(message, "image 2 brings the images' pixels to more than the limit of 10000 in all")) << message;
    limited.max_total_image_pixels = 3 * 4096;
    EXPECT_NO_THROW(lumis::loadGltf((dir / "three_images.gltf").string(), limited));
    EXPECT_EQ(lumis::GltfLoadOptions{}.max_total_image_pixels, lumis::kMaxGltfTotalImagePixels);
}

TEST(GltfHostile, ImageThatIsNeitherPngNorJpegIsRefused) {
    const std::vector<unsigned char> bmp = {'B', 'M', 0, 0, 0, 0, 0, 0, 0, 0, 54, 0, 0, 0};
    TempDir dir;
    const std::string message = loadError(dir, "bmp.gltf", texturedAsset("data:image/bmp;base64," + base64(bmp)));
    EXPECT_TRUE(contains(message, "neither PNG nor JPEG")) << message;
}

TEST(GltfHostile, ImageUriOutsideTheAssetFolderIsRefused) {
    TempDir dir;
    fs::create_directories(dir / "asset");
    const std::vector<unsigned char> png = pngHeader(1, 1);
    writeBytes(dir / "outside.png", {png.begin(), png.end()});
    const std::string message = loadError(dir, "asset/image_up.gltf", texturedAsset("../outside.png"));
    EXPECT_TRUE(contains(message, "outside the asset's folder")) << message;
}

TEST(GltfHostile, DeclaredImageSizeReadsPngAndJpegHeaders) {
    // The loader reads a glTF image's size with the SDK's header parser before stb decodes it.
    const auto dimensions = [](const std::vector<unsigned char>& bytes, std::size_t size) {
        return lumis::readImageDimensions({reinterpret_cast<const char*>(bytes.data()), size}, "image 0");
    };
    const std::vector<unsigned char> png = pngHeader(640, 480);
    const lumis::ImageDimensions png_size = dimensions(png, png.size());
    EXPECT_EQ(png_size.width, 640u);
    EXPECT_EQ(png_size.height, 480u);
    // SOI, an APP0 segment of 16 bytes, SOF0: precision 8, height 0x0102, width 0x0304.
    std::vector<unsigned char> jpeg = {0xFF, 0xD8, 0xFF, 0xE0, 0, 16};
    jpeg.resize(jpeg.size() + 14, 0);
    jpeg.insert(jpeg.end(), {0xFF, 0xC0, 0, 17, 8, 0x01, 0x02, 0x03, 0x04, 3});
    const lumis::ImageDimensions jpeg_size = dimensions(jpeg, jpeg.size());
    EXPECT_EQ(jpeg_size.width, 0x0304u);
    EXPECT_EQ(jpeg_size.height, 0x0102u);
    // A JPEG cut inside its segments has no size.
    EXPECT_THROW(dimensions(jpeg, 12), lumis::Error);
}

} // namespace
