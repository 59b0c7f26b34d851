// Point cloud files (PLY ASCII / binary both endians with mixed scalar types and extra elements,
// XYZ), their round trips, every bad-file error, and depth back-projection against closed form.
#include <lumis/core/error.hpp>
#include <lumis/core/geometry/plane_detection.hpp>
#include <lumis/core/geometry/point_cloud.hpp>
#include "support/temp_dir.hpp"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>

namespace {

void writeFile(const std::string& path, const std::string& bytes)
{
    std::ofstream(path, std::ios::binary) << bytes;
}

template <typename T> void put(std::string& out, T v, bool big)
{
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if (big != (std::endian::native == std::endian::big)) std::reverse(b, b + sizeof(T));
    out.append(b, sizeof(T));
}

// Expects readPointCloud(path) to throw a lumis::Error naming the file and containing `what`.
void expectError(const std::string& path, const std::string& what)
{
    try {
        lumis::readPointCloud(path);
        ADD_FAILURE() << "no error for " << path;
    } catch (const lumis::Error& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find(path), std::string::npos) << msg;
        EXPECT_NE(msg.find(what), std::string::npos) << msg;
    }
}

lumis::PointCloud sampleCloud()
{
    lumis::PointCloud c;
    c.sensor = {0.25, -1.5, 1.75};
    for (int i = 0; i < 50; ++i) {
        c.points.emplace_back(0.1 * i, -0.37 * i + 1e-9, 1.0 / (i + 1));
        c.normals.push_back(glm::normalize(glm::dvec3(1.0, i, 2.0)));
        c.colors.emplace_back(static_cast<float>(i) / 49.0f, 0.5f, 1.0f - static_cast<float>(i) / 49.0f);
    }
    return c;
}

TEST(PointCloud, BinaryPlyRoundTripKeepsPointsNormalsColoursSensor)
{
    lumis::test::TempDir dir;
    const lumis::PointCloud c = sampleCloud();
    lumis::writePointCloud(dir.file("c.ply"), c);
    lumis::PointCloudReport rep;
    const lumis::PointCloud r = lumis::readPointCloud(dir.file("c.ply"), &rep);
    ASSERT_EQ(r.size(), c.size());
    EXPECT_EQ(rep.read, 50);
    EXPECT_EQ(rep.skipped_nonfinite, 0);
    EXPECT_EQ(r.sensor, c.sensor);
    ASSERT_EQ(r.normals.size(), c.size());
    ASSERT_EQ(r.colors.size(), c.size());
    for (std::size_t i = 0; i < c.size(); ++i) {
        EXPECT_EQ(r.points[i], c.points[i]); // doubles: exact
        EXPECT_LT(glm::length(r.normals[i] - c.normals[i]), 1e-6);
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(r.colors[i][k], c.colors[i][k], 0.01f); // 8-bit sRGB
    }
}

TEST(PointCloud, XyzRoundTripIsExact)
{
    lumis::test::TempDir dir;
    lumis::PointCloud c = sampleCloud();
    c.colors.clear();
    lumis::writePointCloud(dir.file("c.xyz"), c);
    const lumis::PointCloud r = lumis::readPointCloud(dir.file("c.xyz"));
    ASSERT_EQ(r.size(), c.size());
    EXPECT_EQ(r.sensor, c.sensor);
    for (std::size_t i = 0; i < c.size(); ++i) {
        EXPECT_EQ(r.points[i], c.points[i]);
        EXPECT_LT(glm::length(r.normals[i] - c.normals[i]), 1e-12);
    }
    c.normals.clear(); // 3 columns
    lumis::writePointCloud(dir.file("p.xyz"), c);
    EXPECT_TRUE(lumis::readPointCloud(dir.file("p.xyz")).normals.empty());
}

TEST(PointCloud, AnUnknownSensorStaysUnknownThroughAFile)
{
    lumis::test::TempDir dir;
    lumis::PointCloud c = sampleCloud();
    c.sensor_known = true;
    for (const char* name : {"known.ply", "known.xyz"}) {
        lumis::writePointCloud(dir.file(name), c);
        EXPECT_TRUE(lumis::readPointCloud(dir.file(name)).sensor_known) << name;
    }
    c.sensor_known = false; // saved and read back, it must not become a sensor at (0, 0, 0)
    for (const char* name : {"unknown.ply", "unknown.xyz"}) {
        lumis::writePointCloud(dir.file(name), c);
        EXPECT_FALSE(lumis::readPointCloud(dir.file(name)).sensor_known) << name;
    }
}

TEST(PointCloud, AsciiPlySkipsOtherPropertiesAndElementsAndCountsNaN)
{
    lumis::test::TempDir dir;
    writeFile(dir.file("a.ply"), "ply\r\nformat ascii 1.0\ncomment made by hand\nelement camera 1\n"
                                 "property float f\nelement vertex 4\nproperty float intensity\n"
                                 "property list uchar int tags\nproperty double x\nproperty float y\n"
                                 "property int z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
                                 "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                                 "500\n"
                                 "0.5 2 7 8 1.5 2.5 3 255 0 0\n"
                                 "\n"
                                 "0.1 0 -1 -2 -3 255 255 255\n"
                                 "0.2 1 9 nan 1 2 0 0 0\n"
                                 "0.3 0 4 5 6 0 0 255\n"
                                 "3 0 1 2\n");
    lumis::PointCloudReport rep;
    const lumis::PointCloud c = lumis::readPointCloud(dir.file("a.ply"), &rep);
    ASSERT_EQ(c.size(), 3u);
    EXPECT_EQ(rep.read, 3);
    EXPECT_EQ(rep.skipped_nonfinite, 1);
    EXPECT_EQ(c.points[0], glm::dvec3(1.5, 2.5, 3));
    EXPECT_EQ(c.points[1], glm::dvec3(-1, -2, -3));
    EXPECT_EQ(c.points[2], glm::dvec3(4, 5, 6));
    ASSERT_EQ(c.colors.size(), 3u);
    EXPECT_EQ(c.colors[0], glm::vec3(1, 0, 0));
    EXPECT_EQ(c.colors[2], glm::vec3(0, 0, 1));
    EXPECT_TRUE(c.normals.empty());
}

// Binary PLY with a face element before the vertices, mixed scalar types, big or little endian.
std::string binaryPly(bool big)
{
    std::string s = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
                    " 1.0\nelement face 2\nproperty list uchar uint vertex_indices\nproperty short flags\n"
                    "element vertex 3\nproperty float x\nproperty double y\nproperty short z\n"
                    "property float nx\nproperty float ny\nproperty float nz\nproperty ushort red\n"
                    "property ushort green\nproperty ushort blue\nproperty char extra\nend_header\n";
    for (int f = 0; f < 2; ++f) {
        put<std::uint8_t>(s, 3, big);
        for (std::uint32_t k = 0; k < 3; ++k) put<std::uint32_t>(s, k, big);
        put<std::int16_t>(s, -7, big);
    }
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float xs[] = {1.25f, -2.5f, nan};
    for (int i = 0; i < 3; ++i) {
        put<float>(s, xs[i], big);
        put<double>(s, 0.1 * i, big);
        put<std::int16_t>(s, static_cast<std::int16_t>(-300 + i), big);
        put<float>(s, 0.0f, big), put<float>(s, 0.0f, big), put<float>(s, 2.0f, big); // normalised on read
        put<std::uint16_t>(s, 65535, big), put<std::uint16_t>(s, 0, big), put<std::uint16_t>(s, 0, big);
        put<std::int8_t>(s, -1, big);
    }
    return s;
}

TEST(PointCloud, BinaryPlyBothEndiansMixedTypes)
{
    lumis::test::TempDir dir;
    for (const bool big : {false, true}) {
        writeFile(dir.file("b.ply"), binaryPly(big));
        lumis::PointCloudReport rep;
        const lumis::PointCloud c = lumis::readPointCloud(dir.file("b.ply"), &rep);
        ASSERT_EQ(c.size(), 2u) << big;
        EXPECT_EQ(rep.skipped_nonfinite, 1);
        EXPECT_EQ(c.points[0], glm::dvec3(1.25, 0.0, -300));
        EXPECT_EQ(c.points[1], glm::dvec3(-2.5, 0.1, -299));
        EXPECT_EQ(c.normals[1], glm::dvec3(0, 0, 1));
        EXPECT_EQ(c.colors[1], glm::vec3(1, 0, 0));
    }
}

TEST(PointCloud, BadFilesNameTheFileAndTheProblem)
{
    lumis::test::TempDir dir;
    const std::string head = "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n";
    struct Case {
        const char* name;
        std::string text;
        const char* what;
    };
    const Case cases[] = {
        {"unknown_format.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n", "unknown format"},
        {"no_format.ply", "ply\nelement vertex 0\nproperty float x\nend_header\n", "no format"},
        {"bad_type.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty flaot x\nend_header\n", "line 4"},
        {"orphan.ply", "ply\nformat ascii 1.0\nproperty float x\nend_header\n", "property before any element"},
        {"bad_count.ply", "ply\nformat ascii 1.0\nelement vertex -3\nend_header\n", "bad element"},
        {"keyword.ply", "ply\nformat ascii 1.0\nvertices 3\nend_header\n", "unknown keyword"},
        {"no_end.ply", head + "property float z\n", "end_header"},
        {"no_vertex.ply", "ply\nformat ascii 1.0\nelement face 0\nend_header\n", "no 'vertex' element"},
        {"no_z.ply", head + "end_header\n1 2\n3 4\n", "no property 'z'"},
        {"list_x.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty list uchar float x\nproperty float y\n"
                       "property float z\nend_header\n1 5 2 3\n",
         "'x' is a list"},
        {"short_ascii.ply", head + "property float z\nend_header\n1 2 3\n", "element 'vertex' declares 2 items of at least 6 bytes"},
        {"short_ascii_long.ply", head + "property float z\nend_header\n1.000000 2.000000 3.000000\n",
         "truncated data: element 'vertex' ends after 1 of 2"},
        {"bad_value.ply", head + "property float z\nend_header\n1 2 3\n1 two 3\n", "line 9: bad or missing value for vertex property 'y'"},
        {"short_binary.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\n"
                             "property float y\nproperty float z\nend_header\n" + std::string(20, '\0'),
         "declares 2 items of at least 12 bytes, more than the 20 bytes left"},
        {"four.xyz", "# comment\n1 2 3\n\n1 2 3 4\n", "line 4: expected 3"},
        {"mixed.xyz", "1 2 3\n1 2 3 0 0 1\n", "line 2: 6 numbers, earlier lines had 3"},
        {"word.xyz", "1 2 3\n1 x 3\n", "line 2: 'x' is not a number"},
        {"unknown.pcd", "VERSION .7\n", "neither a PLY"},
    };
    for (const Case& c : cases) {
        writeFile(dir.file(c.name), c.text);
        SCOPED_TRACE(c.name);
        expectError(dir.file(c.name), c.what);
    }
    expectError(dir.file("missing.ply"), "no such file");
    EXPECT_THROW(lumis::writePointCloud(dir.file("c.pcd"), sampleCloud()), lumis::Error);
    lumis::PointCloud bad = sampleCloud();
    bad.normals.pop_back();
    EXPECT_THROW(lumis::writePointCloud(dir.file("c.ply"), bad), lumis::Error);
    EXPECT_THROW(lumis::writePointCloud(dir.path().string() + "/no/such/dir/c.ply", sampleCloud()), lumis::Error);

    // XYZ: NaN lines are skipped and counted, comments and blank lines ignored.
    writeFile(dir.file("nan.xyz"), "# x y z\n1 2 3 # trailing\nnan 0 0\n4, 5, 6\n0 inf 0\n");
    lumis::PointCloudReport rep;
    const lumis::PointCloud c = lumis::readPointCloud(dir.file("nan.xyz"), &rep);
    ASSERT_EQ(c.size(), 2u);
    EXPECT_EQ(rep.skipped_nonfinite, 2);
    EXPECT_EQ(c.points[1], glm::dvec3(4, 5, 6));
}

// A camera at C = (0, −3, 1.5) looking along +Y (image x = world X, image y = world −Z).
lumis::PinholeCamera wallCamera()
{
    lumis::PinholeCamera cam;
    cam.fx = cam.fy = 100;
    cam.cx = 31.5, cam.cy = 23.5;
    cam.width = 64, cam.height = 48;
    cam.rotation = glm::dmat3(glm::dvec3(1, 0, 0), glm::dvec3(0, 0, 1), glm::dvec3(0, -1, 0)); // columns
    const glm::dvec3 centre(0, -3, 1.5);
    cam.translation = -(cam.rotation * centre);
    return cam;
}

TEST(PointCloud, DepthBackProjectionMatchesClosedForm)
{
    const lumis::PinholeCamera cam = wallCamera();
    cv::Mat depth(48, 64, CV_32FC1, cv::Scalar(3.0f)); // the wall y = 0, seen head-on
    depth.at<float>(0, 0) = 0.0f;
    depth.at<float>(0, 1) = std::numeric_limits<float>::quiet_NaN();
    depth.at<float>(0, 2) = std::numeric_limits<float>::infinity();
    lumis::PointCloudReport rep;
    const lumis::PointCloud c = lumis::pointsFromDepth(depth, cam, 1, &rep);
    EXPECT_EQ(c.size(), 48u * 64u - 3u);
    EXPECT_EQ(rep.skipped_nonfinite, 2);
    EXPECT_LT(glm::length(c.sensor - glm::dvec3(0, -3, 1.5)), 1e-12);
    for (std::size_t i = 0; i < c.size(); ++i) {
        const int pixel = static_cast<int>(i) + 3;
        const int u = pixel % 64, v = pixel / 64;
        const glm::dvec3 expected((u - 31.5) / 100 * 3, 0.0, 1.5 - (v - 23.5) / 100 * 3);
        ASSERT_LT(glm::length(c.points[i] - expected), 1e-9) << u << "," << v;
    }
    // Millimetres, with stride: the same points.
    cv::Mat mm(48, 64, CV_16UC1, cv::Scalar(3000));
    const lumis::PointCloud s = lumis::pointsFromDepth(mm, cam, 2);
    ASSERT_EQ(s.size(), 24u * 32u);
    EXPECT_LT(glm::length(s.points[33] - glm::dvec3((2 - 31.5) * 0.03, 0.0, 1.5 - (2 - 23.5) * 0.03)), 1e-9);
    // The back-projected wall is one vertical plane facing the camera.
    const std::vector<lumis::Plane> planes = lumis::detectPlanes(c);
    ASSERT_EQ(planes.size(), 1u);
    EXPECT_EQ(planes[0].type, lumis::PlaneType::Vertical);
    EXPECT_NEAR(planes[0].normal.y, -1.0, 1e-9);
    EXPECT_NEAR(planes[0].offset, 0.0, 1e-9);

    EXPECT_THROW(lumis::pointsFromDepth(cv::Mat(), cam), lumis::Error);
    EXPECT_THROW(lumis::pointsFromDepth(cv::Mat(48, 64, CV_8UC1), cam), lumis::Error);
    EXPECT_THROW(lumis::pointsFromDepth(cv::Mat(10, 10, CV_32FC1), cam), lumis::Error);
    EXPECT_THROW(lumis::pointsFromDepth(depth, cam, 0), lumis::Error);
    lumis::PinholeCamera no_focal = cam;
    no_focal.fx = 0;
    EXPECT_THROW(lumis::pointsFromDepth(depth, no_focal), lumis::Error);
}

} // namespace
