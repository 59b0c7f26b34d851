// Hostile mesh and point cloud files (issue 11): headers that declare more than the file can hold,
// element and list counts that once looped 2^40 times or reached a cast, OFF/OBJ/PLY files that
// crashed or hung OpenMesh's readers, special files — and a small deterministic mutation loop whose
// only claim is "a lumis::Error or a valid result, never a crash".
#include <lumis/core/error.hpp>
#include <lumis/core/geometry/mesh.hpp>
#include <lumis/core/geometry/point_cloud.hpp>
#include "support/temp_dir.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <random>
#include <string>

namespace lumis {
namespace {

void writeFile(const std::string& path, const std::string& bytes)
{
    std::ofstream(path, std::ios::binary) << bytes;
}

template <typename Call> void expectError(const std::string& path, const std::string& what, Call&& call)
{
    try {
        call();
        ADD_FAILURE() << "no error for " << path;
    } catch (const Error& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find(path), std::string::npos) << msg;
        EXPECT_NE(msg.find(what), std::string::npos) << msg << " [want: " << what << "]";
    }
}

void expectMeshError(const std::string& path, const std::string& what)
{
    expectError(path, what, [&] { readMesh(path); });
}

void expectCloudError(const std::string& path, const std::string& what)
{
    expectError(path, what, [&] { readPointCloud(path); });
}

// The invariants every mesh readMesh returns must hold.
void expectValidMesh(const Mesh& m)
{
    ASSERT_FALSE(m.vertices.empty());
    for (const glm::dvec3& v : m.vertices) ASSERT_TRUE(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z));
    const int n = static_cast<int>(m.vertices.size());
    for (const auto& t : m.triangles) {
        for (const int i : t) ASSERT_TRUE(i >= 0 && i < n);
        ASSERT_TRUE(t[0] != t[1] && t[1] != t[2] && t[0] != t[2]);
    }
    ASSERT_TRUE(m.normals.empty() || m.normals.size() == m.vertices.size());
}

const std::string kBinaryHead = "ply\nformat binary_little_endian 1.0\n";

TEST(GeometryHostileFiles, PlyCountsBeyondTheFileAreRefusedBeforeAnyAllocation)
{
    test::TempDir dir;
    // 2^40 vertices in a header of a few dozen bytes: refused from the header alone.
    const std::string huge = dir.file("huge.ply");
    writeFile(huge, kBinaryHead + "element vertex 1099511627776\nproperty float x\nproperty float y\n"
                                  "property float z\nend_header\n");
    expectCloudError(huge, "declares 1099511627776 items");
    expectMeshError(huge, "declares 1099511627776 items");
    // 20 vertices of 12 bytes with 120 bytes of data: the exact bound after end_header.
    const std::string big = dir.file("big.ply");
    writeFile(big, kBinaryHead + "element vertex 20\nproperty float x\nproperty float y\nproperty float z\n"
                                 "end_header\n" + std::string(120, '\0'));
    expectCloudError(big, "more than the 120 bytes left after the header");
    expectMeshError(big, "more than the 120 bytes left after the header");
    // 2^31 faces: the same bound counts list counts (1 byte each at least).
    const std::string faces = dir.file("faces.ply");
    writeFile(faces, kBinaryHead + "element vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
                                   "element face 2147483648\nproperty list uchar int vertex_indices\nend_header\n" +
                         std::string(12, '\0'));
    expectMeshError(faces, "element 'face' declares 2147483648 items");
    // Negative and non-numeric counts.
    const std::string negative = dir.file("negative.ply");
    writeFile(negative, "ply\nformat ascii 1.0\nelement vertex -2147483648\nproperty float x\nend_header\n");
    expectCloudError(negative, "bad element line");
    expectMeshError(negative, "bad element line");
    const std::string overflow = dir.file("overflow.ply");
    writeFile(overflow, "ply\nformat ascii 1.0\nelement vertex 99999999999999999999999\nproperty float x\nend_header\n");
    expectCloudError(overflow, "bad element line");
}

TEST(GeometryHostileFiles, PlyElementWithoutPropertiesIsRefusedNotLoopedOver)
{
    test::TempDir dir;
    // Once: a binary element with no properties and 2^40 items looped 2^40 times reading nothing.
    const std::string empty_element = dir.file("empty_element.ply");
    writeFile(empty_element, kBinaryHead + "element vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
                                           "element nothing 1099511627776\nend_header\n" + std::string(12, '\0'));
    expectCloudError(empty_element, "element 'nothing'");
    // A small count is refused too: there is nothing to read, and no size would bound it.
    const std::string small = dir.file("small.ply");
    writeFile(small, kBinaryHead + "element nothing 5\nelement vertex 1\nproperty float x\nproperty float y\n"
                                   "property float z\nend_header\n" + std::string(12, '\0'));
    expectCloudError(small, "element 'nothing' declares 5 items but no properties");
    expectMeshError(small, "element 'nothing' declares 5 items but no properties");
}

TEST(GeometryHostileFiles, PlyListCountsMustBeWholeNumbersTheDataHolds)
{
    test::TempDir dir;
    const std::string head = "ply\nformat ascii 1.0\nelement vertex 1\nproperty list uchar float tags\n"
                             "property float x\nproperty float y\nproperty float z\nend_header\n";
    const std::string huge = dir.file("list_1e300.ply");
    writeFile(huge, head + "1e300 1 2 3\n"); // once cast to size_t: undefined behaviour
    expectCloudError(huge, "list count '1e300'");
    const std::string fraction = dir.file("list_fraction.ply");
    writeFile(fraction, head + "0.5 1 2 3\n");
    expectCloudError(fraction, "list count '0.5'");
    const std::string negative = dir.file("list_negative.ply");
    writeFile(negative, head + "-1 1 2 3\n");
    expectCloudError(negative, "list count '-1'");
    const std::string longer = dir.file("list_longer.ply");
    writeFile(longer, head + "9 1 2 3\n"); // more items than the line holds
    expectCloudError(longer, "list count '9'");
    // Binary: a uint list count of 4·10^9 ints with 8 bytes of data is truncated data.
    std::string bin = kBinaryHead + "element vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
                                    "element face 1\nproperty list uint int vertex_indices\nend_header\n";
    bin += std::string(12, '\0');
    const std::uint32_t count = 4000000000u;
    bin.append(reinterpret_cast<const char*>(&count), 4);
    bin += std::string(8, '\0');
    const std::string trunc = dir.file("list_binary.ply");
    writeFile(trunc, bin);
    expectCloudError(trunc, "truncated data: element 'face' ends after 0 of 1");
    expectMeshError(trunc, "truncated data: element 'face' ends after 0 of 1");
}

TEST(GeometryHostileFiles, PlyMeshFacesAreChecked)
{
    test::TempDir dir;
    const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                             "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                             "0 0 0\n1 0 0\n0 1 0\n";
    const char* bad_faces[] = {"3 0 1 3\n", "3 0 1 -1\n", "3 0 1 1.5\n", "2 0 1\n"};
    const char* messages[] = {"vertex index 3", "vertex index -1", "vertex index 1.5", "at least 3"};
    for (int i = 0; i < 4; ++i) {
        const std::string path = dir.file("face" + std::to_string(i) + ".ply");
        writeFile(path, head + bad_faces[i]);
        SCOPED_TRACE(bad_faces[i]);
        expectMeshError(path, messages[i]);
    }
    const std::string repeated = dir.file("repeated.ply");
    writeFile(repeated, head + "4 0 1 1 2\n"); // a quad with a repeated corner: one real triangle
    const Mesh m = readMesh(repeated);
    expectValidMesh(m);
    EXPECT_EQ(m.triangles.size(), 1u);
    const std::string nan_vertex = dir.file("nan.ply");
    writeFile(nan_vertex, "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                          "property float z\nend_header\nnan 0 0\n");
    expectMeshError(nan_vertex, "NaN or infinite");
}

TEST(GeometryHostileFiles, OffCountsAndIndicesAreBounded)
{
    test::TempDir dir;
    struct Case {
        const char* name;
        std::string text;
        const char* what;
    };
    const Case cases[] = {
        {"billion.off", "OFF\n1000000000 1 0\n0 0 0\n", "declares 1000000000 vertices"},
        {"two31.off", "OFF\n3 2147483648 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "2147483648 faces"},
        {"negative.off", "OFF\n-3 1 0\n", "whole numbers >= 0"},
        {"huge_int.off", "OFF\n99999999999999999999999 1 0\n", "whole numbers >= 0"},
        {"no_counts.off", "OFF\n", "without the vertex and face counts"},
        {"binary.off", "OFF BINARY\n", "binary OFF"},
        {"not_off.off", "PLY\n3 1 0\n", "not an OFF header"},
        {"short_vertex.off", "OFF\n3 1 0\n0 0 0\n1     0\n0 1 0\n3 0 1 2\n", "a vertex needs 3 numbers"},
        {"word.off", "OFF\n3 1 0\n0 0 0\n1 x 0\n0 1 0\n3 0 1 2\n", "'x' is not a number"},
        {"index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n", "vertex index '7' is not in [0, 3)"},
        {"corner_count.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n300000 0 1 2\n", "corner count"},
        {"truncated.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "faces"},
        {"truncated_long.off", "OFF\n3 2 0\n0   0   0\n1   0   0\n0   1   0\n3 0 1 2\n", "1 of 2 faces"},
        {"far.off", "OFF\n3 1 0\n0 0 0\n1e308 0 0\n0 1 0\n3 0 1 2\n", "beyond"},
    };
    for (const Case& c : cases) {
        const std::string path = dir.file(c.name);
        writeFile(path, c.text);
        SCOPED_TRACE(c.name);
        expectMeshError(path, c.what);
    }
    // Comments, counts on the header line, COFF colours and a polygon.
    const std::string fine = dir.file("fine.off");
    writeFile(fine, "# made by hand\nCOFF 4 1 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n1 1 0 0 0 255 255\n"
                    "0 1 0 9 9 9 255 # a comment\n4 0 1 2 3 255 0 0\n");
    const Mesh m = readMesh(fine);
    expectValidMesh(m);
    EXPECT_EQ(m.triangles.size(), 2u);
}

TEST(GeometryHostileFiles, TheTightestValidFilesPassTheSizeBounds)
{
    // The bounds assume the shortest lines; a file that is exactly that short, without its last
    // newline, is still read.
    test::TempDir dir;
    const std::string off = dir.file("tight.off");
    writeFile(off, "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2");
    EXPECT_EQ(readMesh(off).triangles.size(), 1u);
    const std::string ply = dir.file("tight.ply");
    writeFile(ply, "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                   "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2");
    EXPECT_EQ(readMesh(ply).triangles.size(), 1u);
    EXPECT_EQ(readPointCloud(ply).size(), 3u);
    const std::string points = dir.file("tight_points.ply");
    writeFile(points, "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                      "end_header\n0 0 0\n1 0 0\n0 1 0");
    EXPECT_EQ(readPointCloud(points).size(), 3u);
    const std::string binary = dir.file("tight_binary.ply");
    writeFile(binary, kBinaryHead + "element vertex 1\nproperty uchar x\nproperty uchar y\nproperty uchar z\nend_header\n" +
                          std::string("\1\2\3"));
    const PointCloud c = readPointCloud(binary);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_EQ(c.points[0], glm::dvec3(1, 2, 3));
}

TEST(GeometryHostileFiles, ObjReferencesAreChecked)
{
    test::TempDir dir;
    const std::string missing = dir.file("missing.obj");
    writeFile(missing, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n");
    expectMeshError(missing, "vertex 4 does not exist");
    const std::string zero = dir.file("zero.obj");
    writeFile(zero, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n");
    expectMeshError(zero, "bad face reference '0'");
    const std::string behind = dir.file("behind.obj");
    writeFile(behind, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n");
    expectMeshError(behind, "bad face reference '-4'");
    const std::string normal = dir.file("normal.obj");
    writeFile(normal, "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//2\n");
    expectMeshError(normal, "normal 2 does not exist");
    const std::string words = dir.file("words.obj");
    writeFile(words, "v 0 zero 0\n");
    expectMeshError(words, "'zero' is not a number");
    // Relative references, texture coordinates, normals, groups and a quad.
    const std::string fine = dir.file("fine.obj");
    writeFile(fine, "mtllib x.mtl\no quad\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\ng g\ns off\n"
                    "f -4/1/1 -3/1/1 -2/1/1 -1/1/1\n");
    const Mesh m = readMesh(fine);
    expectValidMesh(m);
    EXPECT_EQ(m.triangles.size(), 2u);
    ASSERT_EQ(m.normals.size(), 4u);
    EXPECT_EQ(m.normals[2], glm::dvec3(0, 0, 1));
}

TEST(GeometryHostileFiles, FoldersAndFifosAreRefusedWithoutBlocking)
{
    test::TempDir dir;
    const std::string folder = dir.file("folder.ply");
    std::filesystem::create_directory(folder);
    expectMeshError(folder, "directory");
    expectCloudError(folder, "directory");
    const std::string fifo = dir.file("fifo.off");
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    expectMeshError(fifo, "FIFO"); // opening a FIFO for reading would block without a writer
    const std::string fifo_cloud = dir.file("fifo.xyz");
    ASSERT_EQ(::mkfifo(fifo_cloud.c_str(), 0600), 0);
    expectCloudError(fifo_cloud, "FIFO");
}

// A few hundred deterministic mutations of small valid files: each read must end in a lumis::Error
// or a valid mesh / cloud. (Before lumis read meshes itself, 4 of 400 such OBJ/OFF files crashed
// OpenMesh and 9 hung it.)
std::string mutate(const std::string& seed, std::mt19937& rng)
{
    std::string s = seed;
    const char* extremes[] = {"-1", "0", "4294967296", "2147483648", "1e300", "-1e308", "nan", "inf",
                              "99999999999999999999", "1099511627776", "-0", "1.5"};
    const int edits = 1 + static_cast<int>(rng() % 3);
    for (int e = 0; e < edits && !s.empty(); ++e) {
        const std::size_t at = rng() % s.size();
        switch (rng() % 6) {
        case 0: s[at] = static_cast<char>(rng() % 256); break;              // any byte
        case 1: s.erase(at, 1 + rng() % 8); break;                          // drop a few bytes
        case 2: s.insert(at, s.substr(rng() % s.size(), 1 + rng() % 16)); break; // repeat a piece
        case 3: s.resize(at); break;                                        // truncate
        default: {                                                          // a number made extreme
            const std::size_t start = s.find_first_of("0123456789", at);
            if (start == std::string::npos) break;
            const std::size_t end = s.find_first_not_of("0123456789.-e", start);
            s.replace(start, (end == std::string::npos ? s.size() : end) - start, extremes[rng() % 12]);
        }
        }
    }
    return s;
}

TEST(GeometryHostileFiles, MutatedFilesGiveAnErrorOrAValidResult)
{
    test::TempDir dir;
    std::string binary_ply = kBinaryHead + "element vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                                           "element face 2\nproperty list uchar int vertex_indices\nend_header\n";
    const float xyz[12] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    binary_ply.append(reinterpret_cast<const char*>(xyz), sizeof xyz);
    const std::int32_t faces[2][3] = {{0, 1, 2}, {0, 2, 3}};
    for (const auto& f : faces) {
        binary_ply += '\3';
        binary_ply.append(reinterpret_cast<const char*>(f), sizeof f);
    }
    struct Seed {
        const char* name;
        std::string text;
    };
    const Seed seeds[] = {
        {"m.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n"},
        {"m.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\nf 1/1/1 3/1/1 4/1/1\n"},
        {"m.ply", "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                  "element face 2\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n"
                  "3 0 1 2\n3 0 2 3\n"},
        {"b.ply", binary_ply},
    };
    std::mt19937 rng(11);
    int errors = 0, valid = 0;
    for (const Seed& seed : seeds) {
        const std::string path = dir.file(seed.name);
        for (int i = 0; i < 100; ++i) {
            const std::string text = mutate(seed.text, rng);
            writeFile(path, text);
            try {
                expectValidMesh(readMesh(path));
                ++valid;
            } catch (const Error&) {
                ++errors;
            }
            if (std::string(seed.name).ends_with(".ply")) {
                try {
                    const PointCloud c = readPointCloud(path);
                    for (const glm::dvec3& p : c.points) ASSERT_TRUE(usablePoint(p)) << text;
                } catch (const Error&) {
                }
            }
        }
    }
    std::printf("[ measured ] 400 mutated meshes: %d errors, %d valid meshes\n", errors, valid);
    EXPECT_EQ(errors + valid, 400);
    EXPECT_GT(errors, 0);
    EXPECT_GT(valid, 0);
}

} // namespace
} // namespace lumis
