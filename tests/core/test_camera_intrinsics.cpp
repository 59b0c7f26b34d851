// Camera intrinsics files: round trips through YAML, JSON and XML, the forms OpenCV's calibration
// sample and ROS write, every error naming the file and the key; and scaledTo.
#include <lumis/core/error.hpp>
#include <lumis/core/tracking/camera_intrinsics.hpp>
#include "support/marker_scene.hpp"
#include "support/temp_dir.hpp"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace {

using lumis::test::TempDir;
using lumis::test::marker_scene::testIntrinsics;

void writeText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

// What OpenCV's calibration sample (samples/cpp/calibration.cpp) writes, extra keys included.
const char* kOpenCvSampleYaml = R"(%YAML:1.0
---
calibration_time: "Tue 02 Jan 2024 10:00:00 UTC"
nframes: 25
image_width: 1280
image_height: 720
board_width: 9
board_height: 6
square_size: 2.5000000000000001e-02
flags: 0
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 9.8512e+02, 0., 6.3871e+02, 0., 9.8633e+02, 3.5522e+02, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 5
   cols: 1
   dt: d
   data: [ -1.2e-01, 8.5e-02, 1.0e-04, -2.0e-04, -3.1e-02 ]
avg_reprojection_error: 3.1e-01
)";

TEST(CameraIntrinsics, ReadsWhatOpenCvsCalibrationSampleWrites)
{
    TempDir dir;
    writeText(dir.file("calib.yml"), kOpenCvSampleYaml);
    const lumis::CameraIntrinsics c = lumis::readCameraIntrinsics(dir.file("calib.yml"));
    EXPECT_EQ(c.width, 1280);
    EXPECT_EQ(c.height, 720);
    EXPECT_DOUBLE_EQ(c.fx(), 985.12);
    EXPECT_DOUBLE_EQ(c.fy(), 986.33);
    EXPECT_DOUBLE_EQ(c.cx(), 638.71);
    EXPECT_DOUBLE_EQ(c.cy(), 355.22);
    ASSERT_EQ(c.distortion.size(), 5u);
    EXPECT_DOUBLE_EQ(c.distortion[0], -0.12);
    EXPECT_DOUBLE_EQ(c.distortion[4], -0.031);
}

TEST(CameraIntrinsics, ReadsKAndDListsAndRosStyleMatrices)
{
    TempDir dir;
    writeText(dir.file("kd.yaml"), "%YAML:1.0\nimage_width: 640\nimage_height: 480\n"
                                   "K: [ 500, 0, 319.5, 0, 501, 239.5, 0, 0, 1 ]\nD: [ 0.1, -0.2, 0, 0 ]\n");
    const lumis::CameraIntrinsics kd = lumis::readCameraIntrinsics(dir.file("kd.yaml"));
    EXPECT_DOUBLE_EQ(kd.fy(), 501);
    EXPECT_DOUBLE_EQ(kd.cx(), 319.5);
    EXPECT_EQ(kd.distortion, (std::vector<double>{0.1, -0.2, 0, 0}));

    writeText(dir.file("ros.yaml"), "%YAML:1.0\nimage_width: 640\nimage_height: 480\ncamera_name: cam\n"
                                    "camera_matrix:\n  rows: 3\n  cols: 3\n  data: [500, 0, 320, 0, 500, 240, 0, 0, 1]\n"
                                    "distortion_model: plumb_bob\n"
                                    "distortion_coefficients:\n  rows: 1\n  cols: 5\n  data: [0.1, -0.2, 0, 0, 0]\n");
    const lumis::CameraIntrinsics ros = lumis::readCameraIntrinsics(dir.file("ros.yaml"));
    EXPECT_DOUBLE_EQ(ros.cy(), 240);
    EXPECT_EQ(ros.distortion.size(), 5u);

    writeText(dir.file("none.yml"), "%YAML:1.0\nimage_width: 640\nimage_height: 480\nK: [500, 0, 320, 0, 500, 240, 0, 0, 1]\n");
    EXPECT_TRUE(lumis::readCameraIntrinsics(dir.file("none.yml")).distortion.empty()); // none = no distortion
}

TEST(CameraIntrinsics, RoundTripsThroughYamlJsonAndXmlExactly)
{
    TempDir dir;
    lumis::CameraIntrinsics c = testIntrinsics();
    c.K(0, 0) = 1000.0 / 3.0; // not representable in short decimals
    c.K(0, 1) = 0.25;         // skew survives too
    c.distortion = {-0.123456789012345, 0.0876, 1e-5, -2e-4, -0.03, 0.001, 0.002, 0.003};
    for (const char* name : {"c.yml", "c.yaml", "c.json", "c.xml", "C.JSON"}) {
        lumis::writeCameraIntrinsics(dir.file(name), c);
        const lumis::CameraIntrinsics back = lumis::readCameraIntrinsics(dir.file(name));
        EXPECT_EQ(back.K, c.K) << name;
        EXPECT_EQ(back.distortion, c.distortion) << name;
        EXPECT_EQ(back.width, c.width) << name;
        EXPECT_EQ(back.height, c.height) << name;
    }
    std::ifstream json(dir.file("c.json"));
    const std::string text((std::istreambuf_iterator<char>(json)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("\"camera_matrix\""), std::string::npos);
    EXPECT_NE(text.find("\"distortion_coefficients\""), std::string::npos);
    c.distortion.clear(); // written without the key, read back as none
    lumis::writeCameraIntrinsics(dir.file("nodist.yml"), c);
    EXPECT_TRUE(lumis::readCameraIntrinsics(dir.file("nodist.yml")).distortion.empty());
}

// The message names the file and what is wrong in it.
void expectReadError(const std::string& path, const std::vector<std::string>& needles)
{
    try {
        lumis::readCameraIntrinsics(path);
        ADD_FAILURE() << path << ": no error";
    } catch (const lumis::Error& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find(path), std::string::npos) << message;
        for (const std::string& n : needles)
            EXPECT_NE(message.find(n), std::string::npos) << "'" << n << "' not in: " << message;
    }
}

TEST(CameraIntrinsics, EveryBadFileIsALumisErrorNamingTheFileAndKey)
{
    TempDir dir;
    const std::string head = "%YAML:1.0\nimage_width: 640\nimage_height: 480\n";
    const std::string dist = "distortion_coefficients: [0.1, 0, 0, 0, 0]\n";
    struct Case {
        const char* name;
        std::string text;
        std::vector<std::string> needles;
    };
    const std::vector<Case> cases = {
        {"garbage.yml", "%YAML:1.0\ncamera_matrix: [ 1, 2\n", {"not a readable"}},
        {"no_k.yml", head + dist, {"camera_matrix"}},
        {"k_2x3.yml", head + "camera_matrix: !!opencv-matrix\n  rows: 2\n  cols: 3\n  dt: d\n  data: [1,0,0,0,1,0]\n",
         {"camera_matrix", "2x3", "3x3"}},
        {"k_8.yml", head + "K: [500, 0, 320, 0, 500, 240, 0, 0]\n", {"K", "3x3"}},
        {"k_text.yml", head + "camera_matrix: \"pinhole\"\n", {"camera_matrix"}},
        {"k_word.yml", head + "camera_matrix: [500, 0, 320, 0, fx, 240, 0, 0, 1]\n", {"camera_matrix", "not a number"}},
        {"fx_neg.yml", head + "camera_matrix: [-500, 0, 320, 0, 500, 240, 0, 0, 1]\n", {"focal length"}},
        {"fy_zero.yml", head + "camera_matrix: [500, 0, 320, 0, 0, 240, 0, 0, 1]\n", {"focal length"}},
        {"k_nan.yml", head + "camera_matrix: [500, 0, .Nan, 0, 500, 240, 0, 0, 1]\n", {"camera_matrix", "non-finite"}},
        {"k_transposed.yml", head + "camera_matrix: [500, 0, 0, 0, 500, 0, 320, 240, 1]\n", {"camera_matrix", "transposed"}},
        {"d_3.yml", head + "K: [500, 0, 320, 0, 500, 240, 0, 0, 1]\nD: [0.1, 0.2, 0.3]\n", {"distortion_coefficients", "3"}},
        {"d_nan.yml", head + "K: [500, 0, 320, 0, 500, 240, 0, 0, 1]\nD: [0.1, .Nan, 0, 0, 0]\n", {"distortion_coefficients"}},
        {"d_2d.yml", head + "K: [500, 0, 320, 0, 500, 240, 0, 0, 1]\n"
                     "D: !!opencv-matrix\n  rows: 2\n  cols: 2\n  dt: d\n  data: [0,0,0,0]\n", {"D", "one row"}},
        {"no_width.yml", "%YAML:1.0\nimage_height: 480\nK: [500, 0, 320, 0, 500, 240, 0, 0, 1]\n", {"image_width"}},
        {"height_0.yml", "%YAML:1.0\nimage_width: 640\nimage_height: 0\nK: [500, 0, 320, 0, 500, 240, 0, 0, 1]\n",
         {"image_height"}},
        {"width_frac.yml", "%YAML:1.0\nimage_width: 640.5\nimage_height: 480\nK: [500, 0, 320, 0, 500, 240, 0, 0, 1]\n",
         {"image_width"}},
        {"bad.json", "{ \"image_width\": 640, \"image_height\": 480, \"camera_matrix\": [1, 2, 3] }", {"camera_matrix", "3x3"}},
    };
    for (const Case& c : cases) {
        writeText(dir.file(c.name), c.text);
        SCOPED_TRACE(c.name);
        expectReadError(dir.file(c.name), c.needles);
    }
    expectReadError(dir.file("missing.yml"), {"calibration file", "no such file"});
    expectReadError(dir.path().string(), {"calibration file", "directory"});

    EXPECT_THROW(lumis::writeCameraIntrinsics(dir.file("c.txt"), testIntrinsics()), lumis::Error);
    EXPECT_THROW(lumis::writeCameraIntrinsics(dir.file("no/such/dir/c.yml"), testIntrinsics()), lumis::Error);
    lumis::CameraIntrinsics invalid = testIntrinsics();
    invalid.width = 0;
    EXPECT_THROW(lumis::writeCameraIntrinsics(dir.file("c.yml"), invalid), lumis::Error);
}

TEST(CameraIntrinsics, ScaledToKeepsThePixelGridOfAResizedImage)
{
    lumis::CameraIntrinsics c = testIntrinsics();
    c.distortion = {0.1, -0.05, 0, 0, 0};
    const lumis::CameraIntrinsics half = c.scaledTo(640, 360);
    EXPECT_DOUBLE_EQ(half.fx(), 500);
    EXPECT_DOUBLE_EQ(half.fy(), 501);
    EXPECT_DOUBLE_EQ(half.cx(), (641.3 + 0.5) / 2 - 0.5); // edges at −½ and W − ½ scale, not centres
    EXPECT_DOUBLE_EQ(half.cy(), (357.8 + 0.5) / 2 - 0.5);
    EXPECT_EQ(half.width, 640);
    EXPECT_EQ(half.height, 360);
    EXPECT_EQ(half.distortion, c.distortion);
    // A point's pixel in the half-size image is where the 2×2 block holding it averages to.
    const cv::Vec3d x(0.3, -0.2, 1.7);
    const cv::Vec3d p = c.K * x, q = half.K * x;
    EXPECT_NEAR(q[0] / q[2], (p[0] / p[2] + 0.5) / 2 - 0.5, 1e-9);
    EXPECT_NEAR(q[1] / q[2], (p[1] / p[2] + 0.5) / 2 - 0.5, 1e-9);
    const lumis::CameraIntrinsics back = half.scaledTo(1280, 720);
    for (int i = 0; i < 9; ++i)
        EXPECT_NEAR(back.K.val[i], c.K.val[i], 1e-9);
    EXPECT_NO_THROW(c.scaledTo(1920, 1080));
    EXPECT_THROW(c.scaledTo(640, 480), lumis::Error); // 4:3 from 16:9: a crop, not a resize
    EXPECT_THROW(c.scaledTo(0, 360), lumis::Error);
    EXPECT_THROW(c.scaledTo(640, -1), lumis::Error);
}

} // namespace
