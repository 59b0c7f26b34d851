// Scene files from outside: every mistake gets a lumis::Error that names the file and the JSON
// path (never "unexpected error"), unknown keys are refused with the nearest known one, assets
// stay inside the scene's folder, special files and hostile sizes and depths are refused before
// any work, and a frame that does not fit the camera is refused rather than drawn squeezed.
#include <lumis/core/error.hpp>
#include <lumis/scene/ar/ar_scene.hpp>
#include <lumis/scene/live/still_frame.hpp>
#include <lumis/scene/ar/detail/json_checks.hpp>
#include "support/error_text.hpp"
#include "support/temp_dir.hpp"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <fstream>
#include <string>

namespace {

using lumis::test::contains;
using lumis::test::errorOf;

const std::string kMaterials = std::string(LUMIS_SOURCE_DIR) + "/materials";

// A valid scene in a fresh folder: a 64 × 36 frame, a panorama and a model beside it; each test
// changes one thing.
class SceneFile : public ::testing::Test {
protected:
    void SetUp() override
    {
        cv::imwrite(dir.file("frame.png"), cv::Mat(36, 64, CV_8UC3, cv::Scalar(90, 90, 90)));
        std::filesystem::copy_file(std::string(LUMIS_DATA_DIR) + "/models/sphere.glb", dir.file("sphere.glb"));
        std::filesystem::copy_file(std::string(LUMIS_DATA_DIR) + "/ar/ar_room_warm_lamp_pano.exr", dir.file("pano.exr"));
    }

    static std::string camera(int width = 64, int height = 36)
    {
        return R"("camera": {"width": )" + std::to_string(width) + R"(, "height": )" + std::to_string(height) +
               R"(, "fx": 50, "fy": 50, "cx": 32, "cy": 18, "R": [[1,0,0],[0,0,-1],[0,1,0]], "t": [0,0,2]})";
    }

    static std::string scene(const std::string& object = R"({"model": "sphere.glb", "position": [0, 0, 0]})",
                             const std::string& extra = "", const std::string& cam = camera())
    {
        return "{" + cam + R"(, "frame": "frame.png", "panorama": "pano.exr", "objects": [)" + object + "]" + extra + "}";
    }

    std::string write(const std::string& text, const std::string& name = "scene.json")
    {
        std::ofstream(dir.file(name)) << text;
        return dir.file(name);
    }

    std::string errorFor(const std::string& text, const lumis::ArSceneLoadOptions& options = {})
    {
        const std::string file = write(text);
        return errorOf([&] { lumis::loadArScene(file, kMaterials, options); });
    }

    lumis::test::TempDir dir{"lumis_scene_"};
};

TEST_F(SceneFile, TheBaseSceneLoads)
{
    const lumis::ArScene s = lumis::loadArScene(write(scene()), kMaterials);
    EXPECT_EQ(s.camera.width, 64);
    ASSERT_EQ(s.objects.size(), 1u);
    EXPECT_EQ(s.objects[0].model, dir.file("sphere.glb"));
}

TEST_F(SceneFile, SyntaxAndStructureErrorsNameTheFileAndThePath)
{
    EXPECT_TRUE(contains(errorFor("{"), "not valid JSON"));
    EXPECT_TRUE(contains(errorFor("{}"), "$.camera: missing"));
    EXPECT_TRUE(contains(errorFor("[]"), "$: expected an object"));
    const std::string t = errorFor(
        R"({"camera": {"width": 10, "height": 10, "fx": 1, "fy": 1, "cx": 5, "cy": 5, "R": [[1,0,0],[0,1,0],[0,0,1]], "t": [0,0]}})");
    EXPECT_TRUE(contains(t, "$.camera.t: expected [x, y, z]")) << t;
}

// Formerly nlohmann's type_error / out_of_range escaped as "unexpected error" without the file.
TEST_F(SceneFile, TypeAndOverflowErrorsNameTheFileAndTheKey)
{
    const std::string catcher = errorFor(scene(R"({"model": "sphere.glb"})", R"(, "catcher": 5)"));
    EXPECT_TRUE(contains(catcher, dir.file("scene.json"))) << catcher;
    EXPECT_TRUE(contains(catcher, "$.catcher: expected an object")) << catcher;

    const std::string overflow = errorFor(scene(R"({"model": "sphere.glb", "scale": 1e400})"));
    EXPECT_TRUE(contains(overflow, dir.file("scene.json"))) << overflow;
    EXPECT_TRUE(contains(overflow, "not valid JSON")) << overflow;

    const std::string object = errorFor(scene("7"));
    EXPECT_TRUE(contains(object, "$.objects[0]: expected an object")) << object;

    const std::string huge_width = errorFor(scene(R"({"model": "sphere.glb"})", "", camera(2147483647 + 0, 36)));
    EXPECT_TRUE(contains(huge_width, "$.camera.width: expected a whole number of pixels from 1 to 8192")) << huge_width;
    const std::string wrapped = errorFor(scene(R"({"model": "sphere.glb"})", "",
                                               R"("camera": {"width": 1e300, "height": 36, "fx": 1, "fy": 1, "cx": 1, "cy": 1, "R": [[1,0,0],[0,1,0],[0,0,1]], "t": [0,0,0]})"));
    EXPECT_TRUE(contains(wrapped, "$.camera.width")) << wrapped;
    const std::string fractional = errorFor(scene(R"({"model": "sphere.glb"})", "", camera(64, 36).replace(20, 2, "64.5")));
    EXPECT_TRUE(contains(fractional, "$.camera.width")) << fractional;

    const std::string name = errorFor(scene(R"({"model": "sphere.glb", "material": 3})"));
    EXPECT_TRUE(contains(name, "$.objects[0].material: expected a material name")) << name;
    const std::string variant = errorFor(scene(R"({"model": "sphere.glb", "variant": ["IBL_FRESNEL", 2]})"));
    EXPECT_TRUE(contains(variant, "$.objects[0].variant[1]: expected a switch name")) << variant;
    const std::string parameter = errorFor(scene(R"({"model": "sphere.glb", "parameters": {"albedo": [0.5, "x", 0.5]}})"));
    EXPECT_TRUE(contains(parameter, "$.objects[0].parameters.albedo[1]: expected a number, not string")) << parameter;
}

TEST_F(SceneFile, UnknownKeysAreRefusedWithTheNearestKnownOne)
{
    const std::string positon = errorFor(scene(R"({"model": "sphere.glb", "positon": [0, 0, 1]})"));
    EXPECT_TRUE(contains(positon, "$.objects[0].positon: unknown key 'positon' (did you mean 'position'?)")) << positon;
    const std::string top = errorFor(scene(R"({"model": "sphere.glb"})", R"(, "panaroma": "pano.exr")"));
    EXPECT_TRUE(contains(top, "$.panaroma: unknown key 'panaroma' (did you mean 'panorama'?)")) << top;
    const std::string camera_key = errorFor(scene(R"({"model": "sphere.glb"})", "", camera().replace(11, 0, R"("witdh": 3, )")));
    EXPECT_TRUE(contains(camera_key, "$.camera.witdh: unknown key 'witdh' (did you mean 'width'?)")) << camera_key;
    const std::string far = errorFor(scene(R"({"model": "sphere.glb", "colour_temperature": 3})"));
    EXPECT_TRUE(contains(far, "unknown key 'colour_temperature'; known keys: description, model")) << far;
    const std::string catcher = errorFor(scene(R"({"model": "sphere.glb"})", R"(, "catcher": {"albeod": [1, 1, 1]})"));
    EXPECT_TRUE(contains(catcher, "did you mean 'albedo'?")) << catcher;
}

TEST_F(SceneFile, AssetsMustLieInsideTheScenesFolder)
{
    const std::string materials = errorFor(scene(R"({"model": "sphere.glb"})", R"(, "materials": "/")"));
    EXPECT_TRUE(contains(materials, "$.materials: '/' is outside the scene's folder")) << materials;
    const std::string climbing = errorFor(scene(R"({"model": "../../../../etc/passwd"})"));
    EXPECT_TRUE(contains(climbing, "$.objects[0].model: '../../../../etc/passwd' is outside the scene's folder")) << climbing;
    const std::string absolute = errorFor(scene(R"({"model": ")" + dir.file("sphere.glb") + R"("})"));
    EXPECT_TRUE(contains(absolute, "is outside the scene's folder")) << absolute;
    // ".." that stays inside is fine; the option lets a trusted scene reach further.
    std::filesystem::create_directory(dir / "sub");
    EXPECT_NO_THROW(lumis::loadArScene(write(scene(R"({"model": "sub/../sphere.glb"})")), kMaterials));
    lumis::ArSceneLoadOptions trusting;
    trusting.allow_assets_outside_scene_folder = true;
    EXPECT_NO_THROW(lumis::loadArScene(write(scene(R"({"model": ")" + dir.file("sphere.glb") + R"("})")), kMaterials, trusting));
    // The materials folder must be a folder.
    const std::string not_folder = errorFor(scene(R"({"model": "sphere.glb"})", R"(, "materials": "frame.png")"));
    EXPECT_TRUE(contains(not_folder, "$.materials: '" + dir.file("frame.png") + "' is not a folder")) << not_folder;
}

TEST_F(SceneFile, DevicesFoldersAndMissingFilesAreRefused)
{
    lumis::ArSceneLoadOptions trusting;
    trusting.allow_assets_outside_scene_folder = true;
    const std::string device = errorFor(scene(R"({"model": "/dev/zero"})"), trusting);
    EXPECT_TRUE(contains(device, "$.objects[0].model")) << device;
    EXPECT_TRUE(contains(device, "/dev/zero")) << device;
    EXPECT_TRUE(contains(device, "not a regular file")) << device;
    std::filesystem::create_directory(dir / "frames");
    const std::string folder = errorFor(scene(R"({"model": "frames"})"));
    EXPECT_TRUE(contains(folder, "$.objects[0].model")) << folder;
    EXPECT_TRUE(contains(folder, "directory")) << folder;
    const std::string missing = errorFor(scene(R"({"model": "nope.glb"})"));
    EXPECT_TRUE(contains(missing, "$.objects[0].model")) << missing;
    EXPECT_TRUE(contains(missing, "nope.glb")) << missing;

    // `lumis render data/`: the scene itself is a folder.
    const std::string scene_folder = errorOf([&] { lumis::loadArScene(dir.path().string(), kMaterials); });
    EXPECT_TRUE(contains(scene_folder, "scene file")) << scene_folder;
    EXPECT_TRUE(contains(scene_folder, "is a directory")) << scene_folder;
    const std::string scene_device = errorOf([&] { lumis::loadArScene("/dev/zero", kMaterials); });
    EXPECT_TRUE(contains(scene_device, "not a regular file")) << scene_device;
}

TEST_F(SceneFile, HostileSizesAndDepthsAreRefusedBeforeParsing)
{
    // 200 000 nested arrays: the parser would recurse once per level.
    const std::string deep = errorFor(std::string(200000, '[') + std::string(200000, ']'));
    EXPECT_TRUE(contains(deep, "nested deeper than 32 levels")) << deep;
    // Brackets inside strings are text, not nesting.
    EXPECT_NO_THROW(lumis::loadArScene(write(scene(R"({"model": "sphere.glb", "description": ")" + std::string(100, '[') + R"("})")),
                                       kMaterials));

    // A file over the limit is not read.
    std::string big = scene();
    big.insert(1, R"("description": ")" + std::string(lumis::kMaxArSceneFileBytes, 'x') + R"(", )");
    const std::string too_big = errorFor(big);
    EXPECT_TRUE(contains(too_big, "bytes, more than the")) << too_big;

    // A camera of 8192 × 8192 is over the pixel limit (and 16384 over the side limit).
    const std::string pixels = errorFor(scene(R"({"model": "sphere.glb"})", "", camera(8192, 8192)));
    EXPECT_TRUE(contains(pixels, "$.camera: 8192 × 8192 pixels is more than 33554432 (kMaxArCameraPixels)")) << pixels;
    const std::string side = errorFor(scene(R"({"model": "sphere.glb"})", "", camera(16384, 16384)));
    EXPECT_TRUE(contains(side, "$.camera.width")) << side;
    EXPECT_TRUE(contains(side, "8192 (kMaxArCameraSide)")) << side;

    std::string objects;
    for (int k = 0; k <= lumis::kMaxArSceneObjects; ++k)
        objects += std::string(k ? ", " : "") + R"({"model": "sphere.glb"})";
    const std::string many = errorFor(scene(objects));
    EXPECT_TRUE(contains(many, "$.objects: 257 objects, more than 256 (kMaxArSceneObjects)")) << many;
}

TEST_F(SceneFile, AFrameThatDoesNotFitTheCameraIsRefusedNamingBothSizes)
{
    // The camera says 4:3, the frame is 16:9: it would be drawn squeezed.
    const lumis::ArScene squeezed = lumis::loadArScene(write(scene(R"({"model": "sphere.glb"})", "", camera(48, 36))), kMaterials);
    const std::string e = errorOf([&] { lumis::renderArScene(squeezed); });
    EXPECT_TRUE(contains(e, "is 64 × 36 but $.camera is 48 × 36: their aspect ratios differ")) << e;
    EXPECT_TRUE(contains(e, dir.file("frame.png"))) << e;
    // The render size is bounded like the camera.
    const lumis::ArScene fits = lumis::loadArScene(write(scene()), kMaterials);
    EXPECT_TRUE(contains(errorOf([&] { lumis::renderArScene(fits, 100000, 10); }), "kMaxArCameraSide"));
}

TEST_F(SceneFile, AFrameOfTheCamerasAspectAtAnotherResolutionIsScaled)
{
    // Camera 128 × 72 (the intrinsics doubled), frame 64 × 36: the same picture, scaled.
    const std::string cam =
        R"("camera": {"width": 128, "height": 72, "fx": 100, "fy": 100, "cx": 64, "cy": 36, "R": [[1,0,0],[0,0,-1],[0,1,0]], "t": [0,0,2]})";
    const lumis::ArScene s = lumis::loadArScene(write(scene(R"({"model": "sphere.glb"})", "", cam)), kMaterials);
    const lumis::ArRenderResult r = lumis::renderArScene(s);
    EXPECT_EQ(r.composite.size(), cv::Size(128, 72));
}

TEST(NearestKnownKey, FindsLikelyMisspellingsOnly)
{
    constexpr std::string_view known[] = {"position", "rotation_deg", "scale", "model"};
    EXPECT_EQ(lumis::nearestKnownKey("positon", known), "position");
    EXPECT_EQ(lumis::nearestKnownKey("scael", known), "scale");
    EXPECT_EQ(lumis::nearestKnownKey("modle", known), "model");
    EXPECT_EQ(lumis::nearestKnownKey("banana", known), "");
    EXPECT_EQ(lumis::nearestKnownKey("", known), "");
    EXPECT_EQ(lumis::nearestKnownKey(std::string(100000, 'p'), known), "");
}

} // namespace
