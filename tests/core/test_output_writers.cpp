// The writers replace their files atomically and report every failure: under a file-size limit
// (RLIMIT_FSIZE, with SIGXFSZ ignored as `lumis` does) each one throws an Error naming the file
// and leaves the old file byte for byte; a device is refused, never written to.
#include <lumis/core/error.hpp>
#include <lumis/core/geometry/mesh.hpp>
#include <lumis/core/geometry/point_cloud.hpp>
#include <lumis/core/image/image_io.hpp>

#include "support/error_text.hpp"
#include "support/file_size_limit.hpp"
#include "support/temp_dir.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <fstream>
#include <string>

namespace {

using lumis::test::contains;
using lumis::test::errorOf;
using lumis::test::fileBytes;

lumis::Mesh tetrahedron()
{
    lumis::Mesh m;
    m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    return m;
}

// The same tetrahedron, subdivided into many more vertices: a file larger than the old one.
lumis::Mesh bigMesh(int n)
{
    lumis::Mesh m;
    for (int y = 0; y <= n; ++y)
        for (int x = 0; x <= n; ++x)
            m.vertices.push_back({x, y, 0.001 * x * y});
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            const int a = y * (n + 1) + x;
            m.triangles.push_back({a, a + 1, a + n + 2});
            m.triangles.push_back({a, a + n + 2, a + n + 1});
        }
    return m;
}

std::size_t filesIn(const std::filesystem::path& folder)
{
    return static_cast<std::size_t>(std::distance(std::filesystem::directory_iterator(folder), std::filesystem::directory_iterator()));
}

TEST(OutputWriters, MeshUnderAFileSizeLimitKeepsTheOldFile)
{
    const lumis::test::TempDir dir;
    for (const std::string name : {"m.ply", "m.obj"}) {
        const std::string path = dir.file(name);
        lumis::writeMesh(path, tetrahedron());
        const std::string old = fileBytes(path);
        ASSERT_FALSE(old.empty());
        std::string message;
        {
            const lumis::test::FileSizeLimit limit(old.size() + 16);
            message = errorOf([&] { lumis::writeMesh(path, bigMesh(40)); });
        }
        EXPECT_TRUE(contains(message, path)) << message;
        EXPECT_EQ(fileBytes(path), old) << name << ": the old mesh must survive a failed write";
        EXPECT_EQ(lumis::readMesh(path).vertices.size(), 4u);
    }
    EXPECT_EQ(filesIn(dir.path()), 2u) << "no temporary file may be left behind";
}

TEST(OutputWriters, PointCloudUnderAFileSizeLimitKeepsTheOldFile)
{
    const lumis::test::TempDir dir;
    const std::string path = dir.file("c.ply");
    lumis::PointCloud small, big;
    small.points = {{0, 0, 0}, {1, 0, 0}};
    for (int k = 0; k < 5000; ++k)
        big.points.push_back({k, 0, 0});
    lumis::writePointCloud(path, small);
    const std::string old = fileBytes(path);
    std::string message;
    {
        const lumis::test::FileSizeLimit limit(old.size() + 16);
        message = errorOf([&] { lumis::writePointCloud(path, big); });
    }
    EXPECT_TRUE(contains(message, path)) << message;
    EXPECT_EQ(fileBytes(path), old);
    EXPECT_EQ(filesIn(dir.path()), 1u);
}

TEST(OutputWriters, ImageUnderAFileSizeLimitKeepsTheOldFile)
{
    const lumis::test::TempDir dir;
    const std::string path = dir.file("frame.png");
    lumis::writeLinearImage(path, cv::Mat(4, 4, CV_32FC3, cv::Scalar::all(0.5)));
    const std::string old = fileBytes(path);
    cv::Mat noise(256, 256, CV_32FC3);
    cv::randu(noise, 0.0f, 1.0f); // incompressible: far larger than the old file
    std::string message;
    {
        const lumis::test::FileSizeLimit limit(old.size() + 16);
        message = errorOf([&] { lumis::writeLinearImage(path, noise); });
    }
    EXPECT_TRUE(contains(message, path)) << message;
    EXPECT_EQ(fileBytes(path), old);
    EXPECT_EQ(filesIn(dir.path()), 1u);
}

TEST(OutputWriters, DevicesAreRefusedNotWritten)
{
    // /dev/full accepts an open and fails every write: it must be refused as not a regular file.
    const std::string message = errorOf([] { lumis::writeLinearImage("/dev/full", cv::Mat(4, 4, CV_32FC3, cv::Scalar::all(0.5))); });
    EXPECT_TRUE(contains(message, "/dev/full")) << message;
}

TEST(OutputWriters, ExrIsEncodedInMemoryAndRoundTrips)
{
    // OpenCV 4.6 encodes EXR through imencode (via its own temporary file): the bytes decode to
    // the same floats, values above 1 included.
    cv::Mat hdr(3, 5, CV_32FC3);
    cv::randu(hdr, 0.0f, 1000.0f);
    const std::string bytes = lumis::encodeLinearImage("x.exr", hdr);
    ASSERT_GT(bytes.size(), 4u);
    EXPECT_EQ(bytes.substr(0, 4), std::string("\x76\x2f\x31\x01", 4)); // the OpenEXR magic number
    const cv::Mat bgr = cv::imdecode(cv::Mat(1, static_cast<int>(bytes.size()), CV_8UC1, const_cast<char*>(bytes.data())),
                                     cv::IMREAD_UNCHANGED);
    ASSERT_EQ(bgr.type(), CV_32FC3);
    for (int y = 0; y < hdr.rows; ++y)
        for (int x = 0; x < hdr.cols; ++x)
            for (int c = 0; c < 3; ++c)
                EXPECT_NEAR(bgr.at<cv::Vec3f>(y, x)[2 - c], hdr.at<cv::Vec3f>(y, x)[c], 1e-3 * hdr.at<cv::Vec3f>(y, x)[c] + 1e-6);
    EXPECT_TRUE(contains(errorOf([&] { (void)lumis::encodeLinearImage("x.tga", hdr); }), "x.tga"));
}

} // namespace
