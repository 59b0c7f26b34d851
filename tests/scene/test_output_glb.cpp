// writeMeshGlb replaces its file atomically and refuses what glTF cannot hold: under a file-size
// limit (SIGXFSZ ignored, as `lumis` does) it throws naming the file and the old .glb stays byte
// for byte; a NaN vertex is refused instead of writing `null` bounds.
#include <lumis/scene/gltf/gltf_mesh_writer.hpp>

#include "support/error_text.hpp"
#include "support/file_size_limit.hpp"
#include "support/temp_dir.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <limits>
#include <string>

namespace {

using lumis::test::contains;
using lumis::test::errorOf;
using lumis::test::fileBytes;

lumis::Mesh grid(int n)
{
    lumis::Mesh m;
    for (int y = 0; y <= n; ++y)
        for (int x = 0; x <= n; ++x)
            m.vertices.push_back({x, y, 0.0});
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            const int a = y * (n + 1) + x;
            m.triangles.push_back({a, a + 1, a + n + 2});
            m.triangles.push_back({a, a + n + 2, a + n + 1});
        }
    return m;
}

TEST(OutputGlb, AFailedWriteKeepsTheOldFile)
{
    const lumis::test::TempDir dir;
    const std::string path = dir.file("mesh.glb");
    lumis::writeMeshGlb(path, grid(1));
    const std::string old = fileBytes(path);
    ASSERT_EQ(old.substr(0, 4), "glTF");

    std::string message;
    {
        const lumis::test::FileSizeLimit limit(old.size() + 16);
        message = errorOf([&] { lumis::writeMeshGlb(path, grid(50)); });
    }

    EXPECT_TRUE(contains(message, path)) << message;
    EXPECT_EQ(fileBytes(path), old);
}

TEST(OutputGlb, NonFiniteVerticesAreRefused)
{
    const lumis::test::TempDir dir;
    lumis::Mesh m = grid(1);
    m.vertices[2].z = std::numeric_limits<double>::quiet_NaN();
    const std::string path = dir.file("nan.glb");
    EXPECT_TRUE(contains(errorOf([&] { lumis::writeMeshGlb(path, m); }), path));
    m.vertices[2].z = 1e300; // finite, but no float holds it
    EXPECT_TRUE(contains(errorOf([&] { lumis::writeMeshGlb(path, m); }), "float range"));
    EXPECT_FALSE(std::ifstream(path).good()) << "nothing is written for a refused mesh";
}

} // namespace
