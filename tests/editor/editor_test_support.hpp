#pragma once
// Shared by the editor's unit tests: a document over the repository's material library, nodes
// added through commands, a scratch folder per test.
#include <lumis/core/error.hpp>
#include <lumis/core/spatial/pinhole_camera.hpp>
#include <lumis/scene/document/commands.hpp>
#include <lumis/scene/document/scene_document.hpp>
#include <lumis/scene/materials/material_definition.hpp>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <memory>
#include <string>

namespace lumis::test {

inline std::string sourcePath(const std::string& relative) { return std::string(LUMIS_SOURCE_DIR) + "/" + relative; }
inline std::string materialsFolder() { return sourcePath("materials"); }

inline const MaterialLibrary& materialLibrary()
{
    static const MaterialLibrary library = loadMaterialLibrary(materialsFolder());
    return library;
}

inline SceneDocument emptyDocument() { return SceneDocument(materialLibrary(), materialsFolder()); }

inline void expectNear(const glm::dvec3& a, const glm::dvec3& b, double tolerance = 1e-9)
{
    EXPECT_NEAR(a.x, b.x, tolerance);
    EXPECT_NEAR(a.y, b.y, tolerance);
    EXPECT_NEAR(a.z, b.z, tolerance);
}

// A 640 × 480 camera (f = 500 px, principal point at the centre) 2 m in front of the origin,
// looking along world +Y: camera x = world x, camera y (down) = world −z, eye at (0, −2, 0).
inline PinholeCamera frontCamera()
{
    PinholeCamera c;
    c.width = 640;
    c.height = 480;
    c.fx = c.fy = 500;
    c.cx = 319.5;
    c.cy = 239.5;
    c.rotation = glm::dmat3(glm::dvec3(1, 0, 0), glm::dvec3(0, 0, 1), glm::dvec3(0, -1, 0)); // columns
    c.translation = glm::dvec3(0, 0, 2);
    return c;
}

// Adds a node (unrecorded) and returns its id.
inline NodeId addNode(SceneDocument& doc, const std::string& name, NodeId parent = kNoNode, Transform transform = {})
{
    Node n;
    n.name = name;
    n.transform = transform;
    AddNode add(std::move(n), parent);
    doc.apply(add);
    return add.id();
}

// A fresh, empty folder under the system's temporary folder, removed at the end of the test.
class ScratchFolder {
public:
    ScratchFolder()
    {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        path_ = std::filesystem::temp_directory_path() /
                ("lumis_editor_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" +
                 std::to_string(::getpid()));
        std::filesystem::remove_all(path_);
        std::filesystem::create_directories(path_);
    }
    ~ScratchFolder()
    {
        std::error_code ignored;
        std::filesystem::permissions(path_, std::filesystem::perms::owner_all, std::filesystem::perm_options::add, ignored);
        std::filesystem::remove_all(path_, ignored);
    }
    const std::filesystem::path& path() const { return path_; }
    std::string file(const std::string& name) const { return (path_ / name).string(); }

private:
    std::filesystem::path path_;
};

} // namespace lumis::test
