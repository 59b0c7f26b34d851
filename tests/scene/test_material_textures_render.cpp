// Texture slots, rendered (LiveArScene over a document): closed-form checks on data/models/
// normal_mapped.glb, a flat 0.4 m tile on the floor whose own textures are a red/green
// checkerboard base colour and a field of bumps.
// - A constant base colour map texel c (sRGB) with albedo a draws what the uniform albedo
//   a · srgbToLinear(c) draws without it: the slot's texture reaches the shader, decoded by GL,
//   and beats the model's checkerboard (which BASE_COLOR_MAP without a slot image shows).
// - A constant normal map tilted 45° towards the tangent (+X) under a light from (1, 0, 1)
//   gives Lambert's ρ/π · E · (n'·l) with n'·l = 1 instead of the flat tile's cos 45°; the
//   model's bumps do not show.
#include <lumis/core/image/color.hpp>
#include <lumis/core/lights/light_estimate.hpp>
#include <lumis/scene/document/commands.hpp>
#include <lumis/scene/live/live_ar_scene.hpp>
#include <lumis/scene/view/scene_view.hpp>
#include "support/temp_dir.hpp"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <string>

namespace {

const std::string kMaterials = std::string(LUMIS_SOURCE_DIR) + "/materials";
const std::string kTile = std::string(LUMIS_DATA_DIR) + "/models/normal_mapped.glb";
constexpr int kSize = 96;
constexpr double kPi = 3.14159265358979;
constexpr double kIrradiance = 2.0;
const glm::dvec3 kLightDirection = glm::normalize(glm::dvec3(1.0, 0.0, 1.0));

// Looking straight down at the tile from 1 m: the tile covers the middle ±32 pixels.
lumis::PinholeCamera topCamera()
{
    lumis::PinholeCamera camera;
    camera.width = camera.height = kSize;
    camera.fx = camera.fy = 160.0;
    camera.cx = camera.cy = (kSize - 1) / 2.0;
    const double r[3][3] = {{1.0, 0.0, 0.0}, {0.0, -1.0, 0.0}, {0.0, 0.0, -1.0}}; // world → camera, rows
    for (int row = 0; row < 3; ++row)
        for (int col = 0; col < 3; ++col)
            camera.rotation[col][row] = r[row][col];
    camera.translation = glm::dvec3(0.0, 0.0, 1.0);
    return camera;
}

std::string writeConstantPng(const std::string& path, unsigned char r, unsigned char g, unsigned char b)
{
    EXPECT_TRUE(cv::imwrite(path, cv::Mat(8, 8, CV_8UC3, cv::Scalar(b, g, r))));
    return path;
}

// The tile in lambert with `material`, lit by one light (no ambient): the composite's middle
// 32x32 (linear RGB).
cv::Mat renderTile(const lumis::MaterialComponent& material, std::vector<std::string>* problems = nullptr)
{
    lumis::SceneDocument document(lumis::loadMaterialLibrary(kMaterials), kMaterials);
    document.setAssetsOutsideFolderAllowed(true);
    lumis::SceneSettings settings = document.settings();
    settings.camera = topCamera();
    settings.catcher_z = -100.0; // the floor out of view
    settings.catcher_size = 1.0;
    lumis::SetSettings set_settings(settings);
    document.apply(set_settings);
    lumis::Node tile;
    tile.name = "tile";
    tile.model = lumis::ModelComponent{kTile};
    tile.material = material;
    lumis::AddNode add(tile);
    document.apply(add);

    lumis::LiveArScene live(document, kSize, kSize);
    lumis::LightEstimate estimate;
    lumis::Light light;
    light.direction = kLightDirection;
    light.irradiance_rgb = glm::dvec3(kIrradiance);
    estimate.lights = {light};
    live.setLights(estimate);
    const cv::Mat background(kSize, kSize, CV_32FC3, cv::Scalar(0.1, 0.1, 0.1));
    live.render(background); // the shadow map settles
    const cv::Mat composite = live.render(background).composite;
    if (problems)
        *problems = live.view().problems();
    return composite(cv::Rect(kSize / 2 - 16, kSize / 2 - 16, 32, 32)).clone();
}

double maxDifference(const cv::Mat& a, const cv::Mat& b) { return cv::norm(a, b, cv::NORM_INF); }

double meanGreen(const cv::Mat& rgb) { return cv::mean(rgb)[1]; }

lumis::MaterialComponent lambert(double albedo, std::vector<std::string> variant = {},
                                 std::map<std::string, std::string> textures = {})
{
    return lumis::MaterialComponent{"lambert", std::move(variant), {{"albedo", {albedo, albedo, albedo}}}, std::move(textures)};
}

TEST(MaterialTextureRender, AConstantBaseColourMapEqualsTheSameAlbedoUniform)
{
    lumis::test::TempDir dir("lumis_slot_render_");
    const std::string grey = writeConstantPng(dir.file("grey.png"), 128, 128, 128);
    const double texel = lumis::color::srgbToLinear(128.0f / 255.0f);

    const cv::Mat mapped = renderTile(lambert(0.8, {}, {{"base_color", grey}}));
    const cv::Mat uniform = renderTile(lambert(0.8 * texel));
    const cv::Mat model_checkerboard = renderTile(lambert(0.8, {"BASE_COLOR_MAP"}));
    const double expected = 0.8 * texel / kPi * kIrradiance * kLightDirection.z;
    RecordProperty("mapped_vs_uniform_max", std::to_string(maxDifference(mapped, uniform)));
    RecordProperty("mapped_green", std::to_string(meanGreen(mapped)));
    RecordProperty("expected", std::to_string(expected));
    EXPECT_NEAR(meanGreen(mapped), expected, 0.01 * expected);
    EXPECT_LE(maxDifference(mapped, uniform), 0.005 * expected + 1e-4);
    // The model's own checkerboard (what BASE_COLOR_MAP reads without a slot image) is not it.
    EXPECT_GT(maxDifference(mapped, model_checkerboard), 0.05);
}

TEST(MaterialTextureRender, AConstantTiltedNormalMapGivesLambertsClosedForm)
{
    lumis::test::TempDir dir("lumis_slot_render_");
    // (sin 45°, 0, cos 45°) in tangent space, stored as n · 0.5 + 0.5.
    const auto stored = static_cast<unsigned char>(std::lround((std::sqrt(0.5) * 0.5 + 0.5) * 255.0));
    const std::string tilted = writeConstantPng(dir.file("tilted.png"), stored, 128, stored);
    const std::string flat = writeConstantPng(dir.file("flat.png"), 128, 128, 255);

    std::vector<std::string> problems;
    const cv::Mat tilted_render = renderTile(lambert(0.8, {}, {{"normal", tilted}}), &problems);
    EXPECT_TRUE(problems.empty()) << problems.front();
    const cv::Mat flat_render = renderTile(lambert(0.8, {}, {{"normal", flat}}));
    const cv::Mat plain = renderTile(lambert(0.8));
    const cv::Mat bumps = renderTile(lambert(0.8, {"NORMAL_MAP"}));

    const double decoded = stored / 255.0 * 2.0 - 1.0, z = decoded, y = 128.0 / 255.0 * 2.0 - 1.0;
    const double n_dot_l = (decoded * kLightDirection.x + z * kLightDirection.z) / std::sqrt(decoded * decoded + y * y + z * z);
    const double expected_tilted = 0.8 / kPi * kIrradiance * n_dot_l;
    const double expected_flat = 0.8 / kPi * kIrradiance * kLightDirection.z;
    RecordProperty("tilted_green", std::to_string(meanGreen(tilted_render)));
    RecordProperty("expected_tilted", std::to_string(expected_tilted));
    RecordProperty("flat_green", std::to_string(meanGreen(flat_render)));
    EXPECT_NEAR(meanGreen(tilted_render), expected_tilted, 0.01 * expected_tilted);
    EXPECT_NEAR(meanGreen(flat_render), expected_flat, 0.01 * expected_flat);
    EXPECT_LE(maxDifference(flat_render, plain), 0.01 * expected_flat); // (128, 128, 255) is flat
    // The slot's image replaced the model's bumps (they vary over the tile).
    cv::Scalar mean, bumps_deviation, tilted_deviation;
    cv::meanStdDev(bumps, mean, bumps_deviation);
    cv::meanStdDev(tilted_render, mean, tilted_deviation);
    EXPECT_GT(bumps_deviation[1], 0.02);
    EXPECT_LT(tilted_deviation[1], 0.002);
}

} // namespace
