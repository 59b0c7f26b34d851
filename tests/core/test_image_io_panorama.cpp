// Images as panoramas: clip levels by source, makePanorama's checks, the errors a user can act on
// (missing, empty, corrupt, wrong shape, unwritable), and the real calibration panorama.
#include <lumis/core/error.hpp>
#include <lumis/core/image/image_io.hpp>
#include <lumis/core/image/panorama.hpp>
#include <lumis/core/sphere/equirect.hpp>
#include "support/image_test_files.hpp"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

using namespace lumis::test;

// Runs `fn`, expects a lumis::Error whose message contains every one of `needles`.
void expectErrorMentioning(const std::function<void()>& fn,
                           std::initializer_list<std::string> needles)
{
    try {
        fn();
        ADD_FAILURE() << "expected lumis::Error, nothing was thrown";
    } catch (const lumis::Error& e) {
        const std::string what = e.what();
        for (const std::string& n : needles)
            EXPECT_NE(what.find(n), std::string::npos)
                << "message \"" << what << "\" does not mention \"" << n << "\"";
    } catch (const std::exception& e) {
        ADD_FAILURE() << "expected lumis::Error, got another exception: " << e.what();
    }
}

// --- Panoramas and clip levels ---------------------------------------------------------------

TEST_F(ImageIo, LoadPanoramaClipLevelFollowsTheSource)
{
    const cv::Mat img = makePattern(16, 8, 0.0f, 4.0f, 5);
    const std::string png8 = dir.file("pano8.png");
    const std::string png16 = dir.file("pano16.png");
    const std::string exr = dir.file("pano.exr");
    const std::string hdr = dir.file("pano.hdr");
    lumis::writeLinearImage(png8, img);
    lumis::writeLinearImage(png16, img, true);
    lumis::writeLinearImage(exr, img);
    lumis::writeLinearImage(hdr, img);

    for (const std::string& ldr : {png8, png16}) {
        const lumis::Panorama p = lumis::loadPanorama(ldr);
        EXPECT_EQ(p.clip_level, 1.0f) << ldr;
        EXPECT_TRUE(p.isLowDynamicRange()) << ldr;
        EXPECT_EQ(p.source, ldr);
        EXPECT_EQ(p.width(), 16);
        EXPECT_EQ(p.height(), 8);
        EXPECT_EQ(p.rgb.type(), CV_32FC3);
    }
    for (const std::string& hdr_path : {exr, hdr}) {
        const lumis::Panorama p = lumis::loadPanorama(hdr_path);
        EXPECT_EQ(p.clip_level, std::numeric_limits<float>::infinity()) << hdr_path;
        EXPECT_FALSE(p.isLowDynamicRange()) << hdr_path;
        EXPECT_EQ(p.width(), 16);
        EXPECT_EQ(p.height(), 8);
    }
}

TEST(MakePanorama, AcceptsTwoToOneFloatAndKeepsItsArguments)
{
    const lumis::Panorama p = lumis::makePanorama(cv::Mat(3, 6, CV_32FC3, cv::Scalar(1, 2, 3)), "mem", 2.5f);
    EXPECT_EQ(p.width(), 6);
    EXPECT_EQ(p.height(), 3);
    EXPECT_EQ(p.clip_level, 2.5f);
    EXPECT_EQ(p.source, "mem");
    EXPECT_TRUE(p.isLowDynamicRange());
    EXPECT_FALSE(lumis::makePanorama(cv::Mat(1, 2, CV_32FC3), "x").isLowDynamicRange());
}

TEST(MakePanorama, RejectsBadImagesWithClearMessages)
{
    expectErrorMentioning([] { lumis::makePanorama(cv::Mat(), "camera 0"); }, {"camera 0", "empty"});
    expectErrorMentioning([] { lumis::makePanorama(cv::Mat(4, 8, CV_8UC3), "eight_bit"); },
                          {"eight_bit", "CV_32FC3"});
    expectErrorMentioning([] { lumis::makePanorama(cv::Mat(4, 4, CV_32FC3), "square"); },
                          {"square", "4x4", "twice as wide"});
    expectErrorMentioning([] { lumis::makePanorama(cv::Mat(2, 8, CV_32FC3), "wide"); },
                          {"wide", "8x2", "twice as wide"});
    expectErrorMentioning([] { lumis::makePanorama(cv::Mat(4, 8, CV_32FC3), "neg", -1.0f); },
                          {"neg", "clip level"});
    expectErrorMentioning(
        [] { lumis::makePanorama(cv::Mat(4, 8, CV_32FC3), "nan", std::numeric_limits<float>::quiet_NaN()); },
        {"nan", "clip level"});
}

// --- Errors a user can act on ----------------------------------------------------------------

TEST_F(ImageIo, MissingFileNamesTheFile)
{
    const std::string path = dir.file("does_not_exist.exr");
    expectErrorMentioning([&] { lumis::readLinearImage(path); }, {path, "no such file"});
    expectErrorMentioning([&] { lumis::loadPanorama(path); }, {path, "no such file"});
}

TEST_F(ImageIo, EmptyFileNamesTheFile)
{
    const std::string path = dir.file("empty.png");
    writeBytes(path, {});
    ASSERT_TRUE(fs::exists(path));
    expectErrorMentioning([&] { lumis::readLinearImage(path); }, {path, "empty"});
    expectErrorMentioning([&] { lumis::loadPanorama(path); }, {path, "empty"});
}

TEST_F(ImageIo, DirectoryNamesTheDirectory)
{
    const std::string path = dir.file("a_folder.png");
    fs::create_directory(path);
    expectErrorMentioning([&] { lumis::readLinearImage(path); }, {path, "directory"});
    expectErrorMentioning([&] { lumis::loadPanorama(path); }, {path, "directory"});
}

TEST_F(ImageIo, CorruptFilesNameTheFileAndSaySo)
{
    std::mt19937 rng(6);
    std::vector<unsigned char> noise(4096);
    for (unsigned char& b : noise)
        b = static_cast<unsigned char>(rng() & 0xFFu);
    const std::string random_png = dir.file("random_bytes.png");
    const std::string random_exr = dir.file("random_bytes.exr");
    writeBytes(random_png, noise);
    writeBytes(random_exr, noise);

    // A valid PNG signature followed by garbage, and a real EXR cut short.
    std::vector<unsigned char> bad_png = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
    bad_png.insert(bad_png.end(), noise.begin(), noise.begin() + 64);
    const std::string truncated_png = dir.file("bad_signature.png");
    writeBytes(truncated_png, bad_png);

    std::ifstream src(LUMIS_DATA_DIR "/panoramas/calib_markers.exr", std::ios::binary);
    std::vector<unsigned char> exr_head(3000);
    src.read(reinterpret_cast<char*>(exr_head.data()), static_cast<std::streamsize>(exr_head.size()));
    ASSERT_EQ(src.gcount(), 3000);
    const std::string truncated_exr = dir.file("truncated.exr");
    writeBytes(truncated_exr, exr_head);

    for (const std::string& path : {random_png, random_exr, truncated_png, truncated_exr}) {
        SCOPED_TRACE(path);
        expectErrorMentioning([&] { lumis::readLinearImage(path); }, {path, "corrupt"});
        expectErrorMentioning([&] { lumis::loadPanorama(path); }, {path, "corrupt"});
    }
}

TEST_F(ImageIo, NonTwoToOnePanoramaIsRejected)
{
    const std::string path = dir.file("not_two_to_one.png");
    lumis::writeLinearImage(path, cv::Mat(4, 6, CV_32FC3, cv::Scalar(0.5f, 0.5f, 0.5f)));
    EXPECT_NO_THROW(lumis::readLinearImage(path)); // a fine image, just not a panorama
    expectErrorMentioning([&] { lumis::loadPanorama(path); }, {path, "6x4", "twice as wide"});
}

TEST_F(ImageIo, WriteErrorsNameTheFile)
{
    const cv::Mat ok(4, 8, CV_32FC3, cv::Scalar(0.5f, 0.5f, 0.5f));
    const std::string png = dir.file("out.png");
    expectErrorMentioning([&] { lumis::writeLinearImage(png, cv::Mat()); }, {png, "CV_32FC3"});
    expectErrorMentioning([&] { lumis::writeLinearImage(png, cv::Mat(4, 8, CV_8UC3)); }, {png, "CV_32FC3"});
    const std::string no_folder = dir.file("no/such/folder/out.exr");
    expectErrorMentioning([&] { lumis::writeLinearImage(no_folder, ok); }, {no_folder});
    const std::string unknown = dir.file("out.unknown_extension");
    expectErrorMentioning([&] { lumis::writeLinearImage(unknown, ok); }, {unknown});
    EXPECT_FALSE(fs::exists(png));
}

// --- The real calibration panorama (Blender render, see data/README.shared.md) ---------------

TEST(ImageIoData, CalibMarkersExrIsAnHdrPanoramaWithMarkersWhereExpected)
{
    const std::string path = LUMIS_DATA_DIR "/panoramas/calib_markers.exr";
    const lumis::Panorama p = lumis::loadPanorama(path);
    EXPECT_EQ(p.width(), 1024);
    EXPECT_EQ(p.height(), 512);
    EXPECT_EQ(p.rgb.type(), CV_32FC3);
    EXPECT_FALSE(p.isLowDynamicRange());
    EXPECT_EQ(p.clip_level, std::numeric_limits<float>::infinity());
    double max_value = 0.0;
    cv::minMaxLoc(p.rgb.reshape(1), nullptr, &max_value);
    EXPECT_GT(max_value, 1.0) << "HDR markers have radiance 10";

    // Markers of 1° radius at known lumis directions (direction_lumis in the JSON): the pixel
    // there must have the marker's colour, which checks the mapping and the channel order at once.
    struct Marker {
        const char* label;
        glm::dvec3 direction;
        cv::Vec3f colour;
    };
    const std::array<Marker, 5> markers = {{
        {"red (image centre, +Y)", {0.0, 1.0, 0.0}, {1, 0, 0}},
        {"green (u = 0.25, -X)", {-1.0, 0.0, 0.0}, {0, 1, 0}},
        {"blue (u = 0.75, +X)", {1.0, 0.0, 0.0}, {0, 0, 1}},
        {"cyan (near the seam)", {0.17101, -0.969846, 0.173648}, {0, 1, 1}},
        {"yellow (az -45, el -30)", {-0.612372, 0.612372, -0.5}, {1, 1, 0}},
    }};
    for (const Marker& m : markers) {
        const glm::dvec2 uv = lumis::equirect::uvFromDirection(m.direction);
        const int i = std::min(p.width() - 1, static_cast<int>(uv.x * p.width()));
        const int j = std::min(p.height() - 1, static_cast<int>(uv.y * p.height()));
        const cv::Vec3f v = rgbAt(p.rgb, i, j);
        for (int c = 0; c < 3; ++c) {
            if (m.colour[c] > 0.0f)
                EXPECT_GT(v[c], 2.0f) << m.label << " channel " << c;
            else
                EXPECT_LT(v[c], 0.5f) << m.label << " channel " << c;
        }
    }

    const lumis::Panorama ldr = lumis::loadPanorama(LUMIS_DATA_DIR "/panoramas/calib_markers.png");
    EXPECT_EQ(ldr.width(), 1024);
    EXPECT_EQ(ldr.height(), 512);
    EXPECT_TRUE(ldr.isLowDynamicRange());
    EXPECT_EQ(ldr.clip_level, 1.0f);
}

} // namespace
