// What cv::FileStorage writes, lumis' own parser reads to the same tree OpenCV reads back (YAML,
// XML, JSON), so the writers' files keep working now that OpenCV no longer parses calibration
// files; and every saved fuzz find is a quick Error that names the file and the line.
#include <lumis/core/capture/dual_fisheye.hpp>
#include <lumis/core/io/detail/calibration_text.hpp>
#include <lumis/core/tracking/camera_intrinsics.hpp>
#include <lumis/core/tracking/detail/calibration_file.hpp>
#include "support/error_text.hpp"
#include "support/temp_dir.hpp"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

namespace {

using lumis::CalibrationNode;
using lumis::test::contains;
using lumis::test::errorOf;

std::string readText(const std::string& path)
{
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Compares lumis' tree with OpenCV's FileNode for the same text, describing the first difference
// (test-only recursion: the files here nest 4 levels).
std::string difference(const CalibrationNode& mine, const cv::FileNode& theirs, const std::string& where)
{
    if (theirs.isInt())
        return mine.isInt() && mine.integer() == static_cast<int>(theirs) ? "" : where + ": not the integer OpenCV reads";
    if (theirs.isReal()) {
        const double v = theirs.real();
        return mine.isReal() && (sameBits(mine.real(), v) || (std::isnan(v) && std::isnan(mine.real())))
                   ? ""
                   : where + ": not the real OpenCV reads";
    }
    if (theirs.isString())
        return mine.isString() && mine.string() == theirs.string() ? "" : where + ": not the string '" + theirs.string() + "'";
    if (theirs.isSeq()) {
        if (!mine.isSeq() || mine.size() != theirs.size())
            return where + ": not a sequence of " + std::to_string(theirs.size());
        for (std::size_t i = 0; i < theirs.size(); ++i)
            if (std::string d = difference(mine[i], theirs[static_cast<int>(i)], where + "[" + std::to_string(i) + "]"); !d.empty())
                return d;
        return "";
    }
    if (theirs.isMap()) {
        if (!mine.isMap())
            return where + ": not a map";
        std::size_t keys = 0;
        for (const cv::FileNode& child : theirs) {
            if (child.name() == "type_id") // a key in OpenCV's JSON, the tag in lumis' tree
                continue;
            ++keys;
            if (std::string d = difference(mine[child.name()], child, where + "." + child.name()); !d.empty())
                return d;
        }
        return mine.size() == keys ? "" : where + ": " + std::to_string(mine.size()) + " keys, OpenCV reads " + std::to_string(keys);
    }
    return where + ": a node type the test does not know";
}

TEST(CalibrationRoundTrip, WhatFileStorageWritesReadsToTheTreeOpenCvReads)
{
    lumis::test::TempDir dir;
    for (const char* ext : {".yml", ".xml", ".json"}) {
        const std::string path = dir.file(std::string("all") + ext);
        {
            cv::FileStorage fs(path, cv::FileStorage::WRITE);
            fs << "int" << -42 << "zero" << 0 << "third" << 1.0 / 3.0 << "tiny" << 1e-300 << "big" << 1.7e308;
            fs << "whole_real" << 10.0 << "negative" << -0.0625 << "nan" << std::numeric_limits<double>::quiet_NaN();
            fs << "word" << "equidistant" << "words" << "Tue 02 Jan 2024 10:00:00 UTC";
            fs << "marks" << "a<b&c\"d'e #f: g, [h] {i}" << "number_text" << "12" << "unicode" << "\xc3\xa9t\xc3\xa9";
            fs << "K" << cv::Mat(cv::Matx33d(1000.0 / 3, 0.25, 641.3, 0, 1002, 357.8, 0, 0, 1));
            fs << "F" << cv::Mat(cv::Matx22f(0.1f, 0.2f, 0.3f, 0.4f));
            fs << "I" << cv::Mat(cv::Matx<int, 1, 3>(1, -2, 3));
            fs << "D" << cv::Mat(std::vector<double>{-0.123456789012345, 0.0876, 1e-5, -2e-4, -0.03});
            fs << "list" << "[" << 1 << 2.5 << "three" << "[" << 4 << "]" << "{" << "five" << 5 << "}" << "]";
            fs << "map" << "{" << "inner" << "{" << "deep" << 1 << "}" << "items" << "[" << "{" << "a" << 1 << "}" << "{" << "a" << 2 << "}" << "]" << "}";
            fs.release();
        }
        const std::string text = readText(path);
        const CalibrationNode mine = lumis::parseCalibrationText(text, lumis::kMaxCalibrationNesting);
        const cv::FileStorage theirs(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
        EXPECT_EQ(difference(mine, theirs.root(), ext), "") << text;
        EXPECT_EQ(mine["K"].tag(), "opencv-matrix") << ext;
        EXPECT_EQ(mine["D"]["dt"].string(), "d") << ext;
        EXPECT_EQ(mine["word"].tag(), "") << ext;
    }
}

TEST(CalibrationRoundTrip, BothWritersReadBackExactlyInEveryFormat)
{
    lumis::test::TempDir dir;
    lumis::CameraIntrinsics c;
    c.K = cv::Matx33d(1000.0 / 3, 0.25, 641.3, 0, 1002.0 / 7, 357.8, 0, 0, 1);
    c.distortion = {-0.123456789012345, 0.0876, 1e-5, -2e-4, -0.03};
    c.width = 1280;
    c.height = 720;
    lumis::DualFisheyeCalibration f = lumis::defaultThetaS(1280, 720);
    f.lens[0].centre_x = 958.123456789;
    f.lens[1].roll_deg = -90.375;
    f.blend_band_deg = 7.5;
    for (const char* ext : {".yml", ".yaml", ".xml", ".json"}) {
        const std::string intrinsics = dir.file(std::string("k") + ext);
        lumis::writeCameraIntrinsics(intrinsics, c);
        const lumis::CameraIntrinsics k = lumis::readCameraIntrinsics(intrinsics);
        EXPECT_EQ(k.K, c.K) << ext;
        EXPECT_EQ(k.distortion, c.distortion) << ext;
        EXPECT_EQ(k.width, 1280) << ext;
        const std::string fisheye = dir.file(std::string("f") + ext);
        lumis::writeDualFisheyeCalibration(fisheye, f);
        const lumis::DualFisheyeCalibration back = lumis::readDualFisheyeCalibration(fisheye);
        EXPECT_EQ(back.width, f.width) << ext;
        EXPECT_EQ(back.blend_band_deg, f.blend_band_deg) << ext;
        for (std::size_t i = 0; i < 2; ++i) {
            const lumis::FisheyeLens &a = back.lens[i], &b = f.lens[i];
            EXPECT_TRUE(a.centre_x == b.centre_x && a.centre_y == b.centre_y && a.radius == b.radius && a.fov_deg == b.fov_deg &&
                        a.yaw_deg == b.yaw_deg && a.pitch_deg == b.pitch_deg && a.roll_deg == b.roll_deg)
                << ext << " lens " << i;
        }
    }
}

// Every input fuzzing ever found (fuzz/regressions/), through the reader it was found with: an
// Error naming the file and a line, in well under a second (OpenCV hung, crashed or threw).
TEST(CalibrationRoundTrip, EverySavedFuzzFindIsAQuickErrorNamingTheFileAndLine)
{
    const std::filesystem::path regressions = std::filesystem::path(LUMIS_DATA_DIR).parent_path() / "fuzz" / "regressions";
    int inputs = 0;
    for (const char* target : {"intrinsics", "dual_fisheye"}) {
        ASSERT_TRUE(std::filesystem::is_directory(regressions / target)) << regressions / target;
        for (const auto& entry : std::filesystem::directory_iterator(regressions / target)) {
            const std::string path = entry.path().string();
            const auto start = std::chrono::steady_clock::now();
            const std::string error = std::string(target) == "intrinsics"
                                          ? errorOf([&] { lumis::readCameraIntrinsics(path); })
                                          : errorOf([&] { lumis::readDualFisheyeCalibration(path); });
            const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            EXPECT_TRUE(contains(error, path) && contains(error, "line ")) << error;
            std::printf("[ regression ] %s: %.1f ms\n", path.c_str(), seconds * 1e3); // timed, never asserted
            ++inputs;
        }
    }
    EXPECT_GE(inputs, 18); // 14 before this parser, plus the XML crash and YAML hang, in both folders
}

// Near the size limit, every shape of file parses (a flow list of 3·10^5 items on one line, 10^5
// keys, nested elements repeated). The times are printed, not asserted (0.07–0.5 s each in
// Release; quadratic parsing took seconds, and the fuzz targets' 10 s limit catches that).
TEST(CalibrationRoundTrip, FilesNearTheSizeLimitParseQuickly)
{
    std::string one_line = "data: [ 1";
    while (one_line.size() < 1000000)
        one_line += ", 1";
    one_line += " ]\n";
    std::string keys, maps, xml_list = "<opencv_storage><data>", xml_elements = "<opencv_storage>", json = "{ \"d\": [ 1";
    for (int i = 0; keys.size() < 1000000; ++i)
        keys += "key_" + std::to_string(i) + ": " + std::to_string(i) + ".5\n";
    maps = "list:\n";
    for (int i = 0; maps.size() < 1000000; ++i)
        maps += "   -\n      a: " + std::to_string(i) + "\n      b: 'x'\n";
    while (xml_list.size() < 1000000)
        xml_list += " 1.5";
    xml_list += "</data></opencv_storage>";
    const std::string nest = std::string("<a>") + "<b>\n<c>1 2</c>\n</b></a>\n";
    for (int i = 0; xml_elements.size() < 1000000; ++i)
        xml_elements += "<e" + std::to_string(i) + ">" + nest + "</e" + std::to_string(i) + ">\n";
    xml_elements += "</opencv_storage>";
    while (json.size() < 1000000)
        json += ", 1";
    json += " ] }";
    for (const std::string* text : {&one_line, &keys, &maps, &xml_list, &xml_elements, &json}) {
        const auto start = std::chrono::steady_clock::now();
        const CalibrationNode root = lumis::parseCalibrationText(*text, lumis::kMaxCalibrationNesting);
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        EXPECT_TRUE(root.isMap());
        EXPECT_GT(root.size() + root[std::size_t{0}].size(), 1000u) << text->substr(0, 40);
        const std::string start_text = text->substr(0, std::min<std::size_t>(24, text->find_first_of("\n:")));
        std::printf("[ parse ] %zu bytes starting '%s': %.0f ms\n", text->size(), start_text.c_str(), seconds * 1e3);
    }
}

} // namespace
