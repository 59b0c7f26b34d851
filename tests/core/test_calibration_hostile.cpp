// Hostile calibration files and camera frames (issue 11): deep nesting, overflowing sizes, the
// texts OpenCV's FileStorage parser hung or crashed on, and JPEGs that declare more than they hold
// get an Error, never a crash, a hang or a huge allocation.
#include <lumis/core/capture/dual_fisheye.hpp>
#include <lumis/core/capture/detail/frame_decode.hpp>
#include <lumis/core/tracking/detail/calibration_file.hpp>
#include <lumis/core/tracking/camera_intrinsics.hpp>
#include "support/error_text.hpp"
#include "support/temp_dir.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

namespace {

using lumis::test::contains;
using lumis::test::errorOf;

std::string writeFile(const lumis::test::TempDir& dir, const std::string& name, const std::string& text)
{
    const std::string path = (dir.path() / name).string();
    std::ofstream(path, std::ios::binary) << text;
    return path;
}

std::string repeat(const std::string& s, int n)
{
    std::string out;
    for (int i = 0; i < n; ++i)
        out += s;
    return out;
}

TEST(HostileCalibration, DeeplyNestedFilesAreRefusedWithoutRecursion)
{
    lumis::test::TempDir dir;
    std::string block;
    for (int level = 0; level < 200; ++level)
        block += std::string(static_cast<std::size_t>(2 * level), ' ') + "k:\n";
    const std::string files[] = {
        writeFile(dir, "flow.yml", "%YAML:1.0\ncamera_matrix: " + repeat("[", 200000) + repeat("]", 200000) + "\n"),
        writeFile(dir, "deep.json", "{\"camera_matrix\": " + repeat("{\"a\":", 100000) + "1" + repeat("}", 100000) + "}"),
        writeFile(dir, "block.yml", "%YAML:1.0\n" + block),
        writeFile(dir, "deep.xml", "<?xml version=\"1.0\"?>\n<opencv_storage>" + repeat("<a>", 100000) + "</opencv_storage>"),
    };
    for (const std::string& path : files) {
        const std::string intrinsics = errorOf([&] { lumis::readCameraIntrinsics(path); });
        EXPECT_TRUE(contains(intrinsics, path) && contains(intrinsics, "kMaxCalibrationNesting")) << intrinsics;
        const std::string fisheye = errorOf([&] { lumis::readDualFisheyeCalibration(path); });
        EXPECT_TRUE(contains(fisheye, path) && contains(fisheye, "kMaxCalibrationNesting")) << fisheye;
    }
}

TEST(HostileCalibration, OversizedAndSpecialFilesAreRefused)
{
    lumis::test::TempDir dir;
    const std::string big = writeFile(dir, "big.yml", "%YAML:1.0\n# " + std::string(lumis::kMaxCalibrationFileBytes, 'x') + "\n");
    EXPECT_THROW(lumis::readCameraIntrinsics(big), lumis::Error);
    EXPECT_THROW(lumis::readCameraIntrinsics(dir.path().string()), lumis::Error);
    EXPECT_THROW(lumis::readDualFisheyeCalibration("/dev/zero"), lumis::Error);
}

TEST(HostileCalibration, RowsTimesColsDoesNotOverflow)
{
    lumis::test::TempDir dir;
    // 65536 × 65537 overflows an int to 65536: the 65536-number list below used to pass.
    const std::string path = writeFile(dir, "ros.yml", "%YAML:1.0\nimage_width: 640\nimage_height: 480\n"
                                                       "camera_matrix:\n  rows: 65536\n  cols: 65537\n  data: [" +
                                                           repeat("1, ", 65535) + "1]\n");
    const std::string error = errorOf([&] { lumis::readCameraIntrinsics(path); });
    EXPECT_TRUE(contains(error, "65536x65537")) << error;
    const std::string negative = writeFile(dir, "neg.yml", "%YAML:1.0\nimage_width: 640\nimage_height: 480\n"
                                                           "camera_matrix:\n  rows: -3\n  cols: -3\n  data: [1, 2, 3, 4, 5, 6, 7, 8, 9]\n");
    EXPECT_TRUE(contains(errorOf([&] { lumis::readCameraIntrinsics(negative); }), "at least 1"));
}

// Found by fuzzing (fuzz/regressions/intrinsics, dual_fisheye): OpenCV threw cv::Exception or
// std::length_error past the loader, crashed on a NUL byte or a broken XML prolog, never returned
// on some YAML, or allocated rows × cols before reading 'data'. lumis' own parser reads them now.
TEST(HostileCalibration, FilesOfTheWrongShapeAreErrorsNamingTheFile)
{
    lumis::test::TempDir dir;
    const std::string sequence = writeFile(dir, "seq.yml", "%YAML:1.0\n- 1\n");
    const std::string seq_error = errorOf([&] { lumis::readCameraIntrinsics(sequence); });
    EXPECT_TRUE(contains(seq_error, "seq.yml': line 2: the top level is a sequence, not a map of keys")) << seq_error;
    const std::string lens_sequence = writeFile(dir, "lens.yml", "%YAML:1.0\n- radius: 300\n");
    const std::string lens_error = errorOf([&] { lumis::readDualFisheyeCalibration(lens_sequence); });
    EXPECT_TRUE(contains(lens_error, "lens.yml")) << lens_error;

    constexpr char kNulXml[] = "<?xml version=\0\0\"1.0\"?>\n<opencv_storage>\n";
    const std::string nul = writeFile(dir, "nul.xml", std::string(kNulXml, sizeof kNulXml - 1));
    const std::string nul_error = errorOf([&] { lumis::readCameraIntrinsics(nul); });
    EXPECT_TRUE(contains(nul_error, "nul.xml': line 1: a NUL byte at offset 14")) << nul_error;
    EXPECT_TRUE(contains(errorOf([&] { lumis::readDualFisheyeCalibration(nul); }), "NUL byte"));

    // OpenCV's XML parser crashed on this prolog (SEGV, minimised from a fuzz find).
    const std::string prolog = writeFile(dir, "prolog.xml", "<?xml veron=\rd1.0\"?c>");
    const std::string prolog_error = errorOf([&] { lumis::readDualFisheyeCalibration(prolog); });
    EXPECT_TRUE(contains(prolog_error, "prolog.xml': line 1: the prolog attribute 'veron' is not read")) << prolog_error;
    EXPECT_TRUE(contains(prolog_error, "(not a readable XML calibration file)")) << prolog_error;

    // OpenCV's YAML parser never returned on this 177-byte file (minimised): one document only.
    const std::string hang = writeFile(dir, "hang.yml", "%YAML:1.0\n---%:1\n--,-\nr");
    const std::string hang_error = errorOf([&] { lumis::readCameraIntrinsics(hang); });
    EXPECT_TRUE(contains(hang_error, "line 2: '---' must stand alone")) << hang_error;
    EXPECT_TRUE(contains(errorOf([&] { lumis::readDualFisheyeCalibration(hang); }), "hang.yml"));
    const std::string second = writeFile(dir, "two.yml", "%YAML:1.0\n---\nimage_width: 640\n---\nimage_width: 1\n");
    EXPECT_TRUE(contains(errorOf([&] { lumis::readCameraIntrinsics(second); }), "line 4: a second YAML document"));
    const std::string directive = writeFile(dir, "dir.yml", "image_width: 640\n%YAML:1.0\n");
    EXPECT_TRUE(contains(errorOf([&] { lumis::readCameraIntrinsics(directive); }), "line 2: a '%' directive after"));

    // Nor on this one (331 bytes found by fuzzing, minimised): a line that dedents to a column no
    // open block has. Dedents that land on an open level, and sequences at their key's column, read.
    const std::string dedent = writeFile(dir, "dedent.yml", "%YAML:1.0\n g: 9\nab:  -\nc: 1");
    const std::string dedent_error = errorOf([&] { lumis::readDualFisheyeCalibration(dedent); });
    EXPECT_TRUE(contains(dedent_error, "dedent.yml': line 3: indented 0 spaces, which matches no enclosing block level"))
        << dedent_error;
    // And a block line that is neither a key nor an entry: "ab  -" above, "   pp --" in another find.
    const std::string bare = writeFile(dir, "bare.yml", "%YAML:1.0\nk:\n   pp --\n");
    const std::string bare_error = errorOf([&] { lumis::readCameraIntrinsics(bare); });
    EXPECT_TRUE(contains(bare_error, "bare.yml': line 3: neither 'key: value' nor a '- ' entry")) << bare_error;
    const std::string half = writeFile(dir, "half.yml", "%YAML:1.0\na:\n    b: 1\n  c: 2\n");
    EXPECT_TRUE(contains(errorOf([&] { lumis::readCameraIntrinsics(half); }), "line 4: indented 2 spaces"));
    const std::string good = writeFile(dir, "good.yml", "%YAML:1.0\n---\nimage_width: 640\nlist:\n- 1\n- 2\n"
                                                        "m:\n  - a: 1\n    b: 2\n  - [ 3,\n 4 ]\nimage_height: 480\n");
    const std::string good_error = errorOf([&] { lumis::readCameraIntrinsics(good); });
    EXPECT_FALSE(contains(good_error, "block level")) << good_error;
    EXPECT_TRUE(contains(good_error, "good.yml")) << good_error; // it reads, then lacks camera_matrix

    const std::string huge = writeFile(dir, "huge.yml", "%YAML:1.0\nimage_width: 640\nimage_height: 480\n"
                                                        "camera_matrix: !!opencv-matrix\n   rows: 65536\n   cols: 65536\n"
                                                        "   dt: d\n   data: [ 500., 0., 320., 0., 500., 240., 0., 0., 1. ]\n");
    const std::string huge_error = errorOf([&] { lumis::readCameraIntrinsics(huge); });
    EXPECT_TRUE(contains(huge_error, "huge.yml: line 4: 'camera_matrix' declares 65536x65536 but holds 9 numbers")) << huge_error;
}

lumis::Frame mjpegFrame(const std::string& bytes, int width, int height)
{
    lumis::Frame frame;
    frame.format = lumis::PixelFormat::Mjpeg;
    frame.width = width;
    frame.height = height;
    frame.data = cv::Mat(1, static_cast<int>(bytes.size()), CV_8UC1);
    std::copy(bytes.begin(), bytes.end(), frame.data.ptr<char>());
    return frame;
}

TEST(HostileFrames, MjpegDeclaringAHugeImageIsRefusedBeforeDecoding)
{
    // SOI, SOF0 declaring 65535 × 65535 with 3 components, SOS, two bytes of scan, EOI.
    const std::string jpeg = std::string("\xFF\xD8", 2) +
                             std::string("\xFF\xC0\x00\x11\x08\xFF\xFF\xFF\xFF\x03\x01\x22\x00\x02\x11\x01\x03\x11\x01", 19) +
                             std::string("\xFF\xDA\x00\x0C\x03\x01\x00\x02\x11\x03\x11\x00\x3F\x00", 14) +
                             std::string("\x12\x34\xFF\xD9", 4);
    cv::Mat rgb;
    const std::string error = errorOf([&] { lumis::decodeToRgb8(mjpegFrame(jpeg, 64, 48), rgb); });
    EXPECT_TRUE(contains(error, "65535x65535, not the negotiated 64x48")) << error;
    // No start-of-frame at all.
    const std::string no_frame = std::string("\xFF\xD8", 2) + std::string("\xFF\xDA\x00\x0C\x03\x01\x00\x02\x11\x03\x11\x00\x3F\x00", 14) +
                                 std::string("\x12\x34\xFF\xD9", 4);
    EXPECT_TRUE(contains(errorOf([&] { lumis::decodeToRgb8(mjpegFrame(no_frame, 64, 48), rgb); }), "start-of-frame"));
    // Every truncation of the huge one is an Error too.
    for (std::size_t n = 0; n < jpeg.size(); ++n)
        EXPECT_THROW(lumis::decodeToRgb8(mjpegFrame(jpeg.substr(0, n) + std::string(n == 0 ? 1 : 0, '\0'), 64, 48), rgb),
                     lumis::Error)
            << n;
}

TEST(HostileFrames, YuyvOfTheWrongSizeIsAnError)
{
    lumis::Frame frame;
    frame.format = lumis::PixelFormat::Yuyv;
    frame.width = 64;
    frame.height = 48;
    frame.data = cv::Mat(47, 64, CV_8UC2, cv::Scalar(0, 0));
    cv::Mat rgb;
    EXPECT_THROW(lumis::decodeToRgb8(frame, rgb), lumis::Error);
    frame.width = 63;
    frame.data = cv::Mat(48, 63, CV_8UC2, cv::Scalar(0, 0));
    EXPECT_THROW(lumis::decodeToRgb8(frame, rgb), lumis::Error);
}

} // namespace
