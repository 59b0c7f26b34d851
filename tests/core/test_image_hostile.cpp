// Hostile image files, cube sizes and sequence patterns (issue 11): each is refused with an
// Error that names the file and the limit, before any large allocation.
#include <lumis/core/capture/file_sources.hpp>
#include <lumis/core/environment/cube_map_builder.hpp>
#include <lumis/core/image/image_header.hpp>
#include <lumis/core/image/image_io.hpp>
#include "support/error_text.hpp"
#include "support/temp_dir.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <fstream>
#include <string>

namespace {

using lumis::test::contains;
using lumis::test::errorOf;

void writeFile(const std::string& path, const std::string& bytes)
{
    std::ofstream(path, std::ios::binary) << bytes;
}

std::string bigEndian(std::uint32_t v)
{
    return {static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8), static_cast<char>(v)};
}

// A PNG signature and IHDR chunk declaring `w` × `h` (8-bit RGB), then nothing else.
std::string pngHeader(std::uint32_t w, std::uint32_t h)
{
    return std::string("\x89PNG\r\n\x1a\n", 8) + bigEndian(13) + "IHDR" + bigEndian(w) + bigEndian(h) +
           std::string("\x08\x02\x00\x00\x00", 5) + bigEndian(0);
}

TEST(HostileImage, PngDeclaringFourGigapixelsIsRefusedFromItsHeader)
{
    lumis::test::TempDir dir;
    const std::string path = (dir.path() / "huge.png").string();
    writeFile(path, pngHeader(46340, 23170));
    const std::string error = errorOf([&] { lumis::readLinearImage(path); });
    EXPECT_TRUE(contains(error, path)) << error;
    EXPECT_TRUE(contains(error, "46340x23170")) << error;
    EXPECT_TRUE(contains(error, "kMaxImagePixels")) << error;
    EXPECT_TRUE(contains(errorOf([&] { lumis::loadPanorama(path); }), "kMaxImagePixels"));
    EXPECT_TRUE(contains(errorOf([&] { lumis::readImageFrame(path); }), "kMaxImagePixels"));
}

TEST(HostileImage, SeventyThreeByteRadianceHeaderIsRefused)
{
    lumis::test::TempDir dir;
    const std::string path = (dir.path() / "huge.hdr").string();
    const std::string header = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\nEXPOSURE=1.0\n\n-Y 46340 +X 92680\n";
    writeFile(path, header);
    const std::string error = errorOf([&] { lumis::readLinearImage(path); });
    EXPECT_TRUE(contains(error, "92680x46340")) << error;
    EXPECT_TRUE(contains(error, "kMaxImagePixels")) << error;
}

TEST(HostileImage, HeadersOfEveryFormatAreParsed)
{
    const std::string p = "x";
    const auto dims = [&](const std::string& bytes) {
        const lumis::ImageDimensions d = lumis::readImageDimensions(bytes, p);
        return std::to_string(d.width) + "x" + std::to_string(d.height);
    };
    EXPECT_EQ(dims(pngHeader(7, 3)), "7x3");
    EXPECT_EQ(dims("#?RGBE\n\n+X 9 -Y 4\n"), "9x4");
    EXPECT_EQ(dims("P6\n# comment\n 12 5\n255\n"), "12x5");
    EXPECT_EQ(dims("PF\n3 2\n-1.0\n"), "3x2");
    // JPEG: SOI, an APP0 segment, then SOF0 with height 0x0102 and width 0x0304.
    EXPECT_EQ(dims(std::string("\xFF\xD8\xFF\xE0\x00\x04\x00\x00\xFF\xC0\x00\x11\x08\x01\x02\x03\x04\x03", 18)), "772x258");
    // Every real encoder OpenCV has: the header agrees with what it decodes.
    lumis::test::TempDir dir;
    const cv::Mat image(5, 10, CV_8UC3, cv::Scalar(1, 2, 3));
    for (const char* ext : {".png", ".jpg", ".bmp", ".tif", ".ppm", ".hdr", ".exr"}) {
        const std::string path = (dir.path() / (std::string("a") + ext)).string();
        cv::Mat written = image;
        if (std::string(ext) == ".hdr" || std::string(ext) == ".exr")
            image.convertTo(written, CV_32FC3);
        ASSERT_TRUE(cv::imwrite(path, written)) << ext;
        const lumis::LinearImage read = lumis::readLinearImage(path);
        EXPECT_EQ(read.rgb.cols, 10) << ext;
        EXPECT_EQ(read.rgb.rows, 5) << ext;
        EXPECT_EQ(read.rgb.type(), CV_32FC3) << ext;
    }
}

TEST(HostileImage, TruncatedAndUnknownFilesAreRefused)
{
    lumis::test::TempDir dir;
    const std::string truncated = (dir.path() / "cut.png").string();
    writeFile(truncated, pngHeader(4, 2).substr(0, 20));
    EXPECT_TRUE(contains(errorOf([&] { lumis::readLinearImage(truncated); }), "corrupt PNG header"));
    const std::string zero = (dir.path() / "zero.png").string();
    writeFile(zero, pngHeader(0, 5));
    EXPECT_TRUE(contains(errorOf([&] { lumis::readLinearImage(zero); }), "empty image"));
    const std::string unknown = (dir.path() / "a.png").string();
    writeFile(unknown, "GIF89a and more");
    EXPECT_TRUE(contains(errorOf([&] { lumis::readLinearImage(unknown); }), "not a supported image format"));
    EXPECT_THROW(lumis::readLinearImage(dir.path().string()), lumis::Error); // a folder
    EXPECT_THROW(lumis::readLinearImage("/dev/zero"), lumis::Error);          // a device
}

TEST(HostileImage, FinitePixelsNearFloatMaxSurviveLoading)
{
    lumis::test::TempDir dir;
    const std::string path = (dir.path() / "bright.exr").string();
    cv::Mat image(4, 8, CV_32FC3, cv::Scalar(1, 2, 3));
    image.at<cv::Vec3f>(1, 1) = {3e38f, 3e38f, 3e38f};
    ASSERT_TRUE(cv::imwrite(path, image));
    const lumis::LinearImage read = lumis::readLinearImage(path);
    EXPECT_FLOAT_EQ(read.rgb.at<cv::Vec3f>(1, 1)[0], 3e38f);
    EXPECT_FLOAT_EQ(read.rgb.at<cv::Vec3f>(0, 0)[0], 3.0f); // B, G, R on disk → R, G, B
    EXPECT_FLOAT_EQ(read.rgb.at<cv::Vec3f>(0, 0)[2], 1.0f);
}

TEST(HostileCubeMap, FaceSizeAboveTheLimitIsRefused)
{
    lumis::CubeMapBuilder builder;
    lumis::CubeMap cube;
    const lumis::Panorama pano = lumis::makePanorama(cv::Mat(4, 8, CV_32FC3, cv::Scalar(1, 1, 1)), "tiny");
    const std::string error = errorOf([&] {
        builder.build(pano, lumis::kMaxCubeFaceSize + 1, lumis::CubeMapFormat::Float, cube);
    });
    EXPECT_TRUE(contains(error, std::to_string(lumis::kMaxCubeFaceSize))) << error;
    EXPECT_TRUE(cube.empty());
}

TEST(HostileCubeMap, FinitePixelsNearFloatMaxAreAveragedNotDropped)
{
    lumis::CubeMapBuilder builder;
    lumis::CubeMap cube;
    const lumis::Panorama pano = lumis::makePanorama(cv::Mat(64, 128, CV_32FC3, cv::Scalar(3e38, 3e38, 3e38)), "bright");
    builder.build(pano, 4, lumis::CubeMapFormat::Float, cube); // coarser than the source: area averages
    for (const cv::Mat& face : cube.faces)
        for (int r = 0; r < 4; ++r)
            for (int c = 0; c < 4; ++c)
                for (int k = 0; k < 3; ++k)
                    EXPECT_NEAR(face.at<cv::Vec3f>(r, c)[k] / 3e38, 1.0, 1e-5);
}

TEST(HostileSequence, WidePatternsAndExtraConversionsAreRefused)
{
    lumis::test::TempDir dir;
    for (const char* pattern : {"f%050d.png", "f%10d.png", "f%s.png", "f%d%d.png", "f%x.png", "f%.png", "f.png"}) {
        const std::string location = (dir.path() / pattern).string();
        const std::string error = errorOf([&] { lumis::ImageSequenceSource(location, 30.0); });
        EXPECT_TRUE(contains(error, "%0Nd")) << pattern << ": " << error;
    }
}

TEST(HostileSequence, PatternsAreFormattedExactlyAndStopAtTheFirstGap)
{
    lumis::test::TempDir dir;
    const cv::Mat pixel(1, 2, CV_8UC3, cv::Scalar(9, 9, 9));
    for (const char* name : {"f%_000000001.png", "f%_000000002.png", "f%_000000004.png"})
        ASSERT_TRUE(cv::imwrite((dir.path() / name).string(), pixel));
    const lumis::ImageSequenceSource source((dir.path() / "f%%_%09d.png").string(), 30.0);
    EXPECT_EQ(source.size(), 2u); // 1 and 2; 3 is missing, so 4 is not part of it
}

} // namespace
