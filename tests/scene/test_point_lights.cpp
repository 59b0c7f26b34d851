// Positioned lights, rendered: a light the estimate places (Light::placement, distance_m) or a
// virtual point lamp reaches the shaders through LightRig as an intensity at a position, and each
// fragment of a lambert floor receives I · cosθ / d² from the lamp's direction at that fragment
// (lights.glsl), per fragment and per vertex; nearer than the clamp it is lit as at the clamp; a
// blinn_phong floor's highlight sits where the lamp's mirror image is; a directional light is
// what it was. Float renders, compared with the closed form at the exact floor point under each
// pixel's centre.
#include <lumis/core/lights/light_estimate.hpp>
#include <lumis/scene/materials/material_definition.hpp>
#include <lumis/scene/materials/material_program.hpp>
#include <lumis/scene/materials/shader_interface.hpp>
#include <lumis/scene/nodes/light_rig.hpp>
#include <lumis/scene/render/offscreen_renderer.hpp>
#include <lumis/scene/view/virtual_lights.hpp>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <osg/Geode>
#include <osg/Geometry>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kAlbedo = 0.5;
constexpr int kSize = 256;

// A floor at z = 0 facing +Z, 2·half wide, in cells² quads (fine enough for per-vertex lighting
// to follow 1/d² between its vertices), with the attributes the surface materials read.
osg::ref_ptr<osg::Geode> makeFloor(float half, int cells)
{
    osg::ref_ptr<osg::Geometry> grid = new osg::Geometry;
    osg::ref_ptr<osg::Vec3Array> vertices = new osg::Vec3Array;
    osg::ref_ptr<osg::Vec3Array> normals = new osg::Vec3Array;
    osg::ref_ptr<osg::Vec2Array> uvs = new osg::Vec2Array;
    osg::ref_ptr<osg::Vec4Array> tangents = new osg::Vec4Array;
    for (int j = 0; j <= cells; ++j)
        for (int i = 0; i <= cells; ++i) {
            const float u = static_cast<float>(i) / static_cast<float>(cells), v = static_cast<float>(j) / static_cast<float>(cells);
            vertices->push_back(osg::Vec3((2.0f * u - 1.0f) * half, (2.0f * v - 1.0f) * half, 0.0f));
            normals->push_back(osg::Vec3(0.0f, 0.0f, 1.0f));
            uvs->push_back(osg::Vec2(u, v));
            tangents->push_back(osg::Vec4(1.0f, 0.0f, 0.0f, 1.0f));
        }
    osg::ref_ptr<osg::DrawElementsUInt> triangles = new osg::DrawElementsUInt(GL_TRIANGLES);
    const auto at = [cells](int i, int j) { return static_cast<unsigned>(j * (cells + 1) + i); };
    for (int j = 0; j < cells; ++j)
        for (int i = 0; i < cells; ++i) {
            for (unsigned index : {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j), at(i + 1, j + 1), at(i, j + 1)})
                triangles->push_back(index);
        }
    grid->setVertexArray(vertices);
    grid->setNormalArray(normals, osg::Array::BIND_PER_VERTEX);
    grid->setTexCoordArray(0, uvs, osg::Array::BIND_PER_VERTEX);
    grid->setVertexAttribArray(lumis::kTangentAttribute, tangents, osg::Array::BIND_PER_VERTEX);
    grid->addPrimitiveSet(triangles);
    grid->setUseDisplayList(false);
    grid->setUseVertexBufferObjects(true);
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(grid);
    return geode;
}

// The floor under `estimate`, seen straight down from `eye`, in linear float radiance.
class FloorRender {
public:
    FloorRender(const lumis::LightEstimate& estimate, const std::string& material, const std::map<std::string, std::vector<double>>& values,
                const std::set<std::string>& defines, const glm::dvec3& eye, double half_view)
        : eye_(eye)
    {
        const auto library = lumis::loadMaterialLibrary(std::string(LUMIS_SOURCE_DIR) + "/materials");
        const lumis::MaterialDefinition& definition = library.at(material);
        rig_ = new lumis::LightRig;
        rig_->setEstimate(estimate);
        osg::ref_ptr<osg::Geode> floor = makeFloor(static_cast<float>(4.0 * half_view), 256);
        osg::StateSet* state = floor->getOrCreateStateSet();
        state->setAttributeAndModes(lumis::buildProgram(definition, defines));
        lumis::applyParameters(*state, definition, lumis::resolveParameters(definition, values, "test"));
        rig_->addChild(floor);
        osg::StateSet* rig_state = rig_->getOrCreateStateSet();
        rig_state->addUniform(new osg::Uniform(lumis::kLinearOutputUniform, true));
        rig_state->addUniform(new osg::Uniform(lumis::kCameraPositionUniform, toOsg(eye)));

        lumis::OffscreenRenderer renderer(kSize, kSize);
        renderer.setScene(rig_.get());
        // Up is +Y: image columns run along +X, rows along −Y.
        view_ = osg::Matrixd::lookAt(osg::Vec3d(eye.x, eye.y, eye.z), osg::Vec3d(eye.x, eye.y, 0.0), osg::Vec3d(0.0, 1.0, 0.0));
        const double fov = 2.0 * std::atan(half_view / eye.z) * 180.0 / kPi;
        projection_ = osg::Matrixd::perspective(fov, 1.0, 0.1 * eye.z, 10.0 * eye.z);
        renderer.setCamera(view_, projection_);
        image_ = renderer.renderRgbaFloat();
    }

    const lumis::LightRig& rig() const { return *rig_; }

    // The pixel nearest floor point (x, y), and the exact floor point its centre sees.
    struct Sample {
        glm::dvec3 rgb;
        glm::dvec3 floor_point;
    };
    Sample at(double x, double y) const
    {
        const osg::Vec3d ndc = osg::Vec3d(x, y, 0.0) * view_ * projection_;
        const int col = std::clamp(static_cast<int>(std::floor((ndc.x() * 0.5 + 0.5) * kSize)), 0, kSize - 1);
        const int row = std::clamp(static_cast<int>(std::floor((0.5 - ndc.y() * 0.5) * kSize)), 0, kSize - 1);
        const osg::Matrixd to_world = osg::Matrixd::inverse(view_ * projection_);
        const double cx = (col + 0.5) / kSize * 2.0 - 1.0, cy = 1.0 - (row + 0.5) / kSize * 2.0;
        const osg::Vec3d near = osg::Vec3d(cx, cy, -1.0) * to_world, far = osg::Vec3d(cx, cy, 1.0) * to_world;
        const double t = near.z() / (near.z() - far.z());
        const osg::Vec3d p = near + (far - near) * t;
        const cv::Vec4f c = image_.at<cv::Vec4f>(row, col);
        return {{c[0], c[1], c[2]}, {p.x(), p.y(), 0.0}};
    }

    const glm::dvec3& eye() const { return eye_; }

private:
    static osg::Vec3 toOsg(const glm::dvec3& v) { return {static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z)}; }

    glm::dvec3 eye_;
    osg::ref_ptr<lumis::LightRig> rig_;
    osg::Matrixd view_, projection_;
    cv::Mat image_;
};

// Lambert radiance at floor point p (normal +Z) under a lamp of intensity I at `lamp`, with the
// shaders' near clamp.
glm::dvec3 lambertUnderLamp(const glm::dvec3& intensity, const glm::dvec3& lamp, const glm::dvec3& p)
{
    const glm::dvec3 to_lamp = lamp - p;
    const double d = glm::length(to_lamp);
    const double clamp = lumis::kMinLightDistanceMm / 1000.0;
    const double cos_theta = to_lamp.z / d;
    return kAlbedo / kPi * intensity * cos_theta / std::max(d * d, clamp * clamp);
}

// Checks each channel within `relative` and returns the largest relative error (for the record).
double expectWithin(const glm::dvec3& actual, const glm::dvec3& expected, double relative, const std::string& where)
{
    double worst = 0.0;
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(actual[c], expected[c], relative * expected[c]) << where << ", channel " << c;
        worst = std::max(worst, std::abs(actual[c] - expected[c]) / expected[c]);
    }
    return worst;
}

// A lamp the estimate placed: seen from a panorama off to the side at distance d, irradiance E.
lumis::Light placedLamp(const glm::dvec3& lamp, const glm::dvec3& panorama, const glm::dvec3& irradiance)
{
    lumis::Light l;
    l.direction = glm::normalize(lamp - panorama);
    l.irradiance_rgb = irradiance;
    l.irradiance = irradiance.y;
    l.angular_radius_deg = 1.9;
    l.placement = lumis::LightPlacement::Pinned;
    l.distance_m = glm::length(lamp - panorama);
    l.position = lamp;
    return l;
}

const std::map<std::string, std::vector<double>> kGreyFloor = {{"albedo", {kAlbedo, kAlbedo, kAlbedo}}};

void checkFalloff(const std::set<std::string>& defines)
{
    const double h = 1.2;
    const glm::dvec3 lamp(0.0, 0.0, h), panorama(0.6, -0.5, 0.35), e_panorama(2.0, 1.5, 0.8);
    lumis::LightEstimate estimate;
    estimate.lights = {placedLamp(lamp, panorama, e_panorama)};
    const FloorRender render(estimate, "lambert", kGreyFloor, defines, {h, 0.0, 3.0 * h}, 1.4 * h);
    const glm::dvec3 intensity = e_panorama * glm::dot(lamp - panorama, lamp - panorama);
    double worst = 0.0;
    for (double offset : {0.0, h, 2.0 * h}) {
        const FloorRender::Sample s = render.at(offset, 0.0);
        worst = std::max(worst, expectWithin(s.rgb, lambertUnderLamp(intensity, lamp, s.floor_point), 0.01,
                                             "offset " + std::to_string(offset / h) + " h"));
    }
    ::testing::Test::RecordProperty("max_relative_error", std::to_string(worst));
    // 2h out the floor gets cosθ/d² = 1/(5√5) of what it gets under the lamp: a directional light
    // would have given both the same.
    EXPECT_LT(render.at(2.0 * h, 0.0).rgb.x, 0.1 * render.at(0.0, 0.0).rgb.x);
}

TEST(PointLights, ALambertFloorFollowsIntensityCosOverDistanceSquaredPerFragment) { checkFalloff({}); }

TEST(PointLights, PerVertexLightingFollowsItOnAFineFloor) { checkFalloff({"PER_VERTEX_LIGHTING"}); }

TEST(PointLights, NearerThanTheClampAFragmentIsLitAsAtTheClamp)
{
    const double h = 0.05; // half the clamp distance
    ASSERT_LT(h, lumis::kMinLightDistanceMm / 1000.0);
    const glm::dvec3 lamp(0.0, 0.0, h), e_panorama(0.02);
    lumis::LightEstimate estimate;
    estimate.lights = {placedLamp(lamp, {0.0, 0.0, -1.0}, e_panorama)}; // d = 1.05 m: I = E · 1.1025
    const FloorRender render(estimate, "lambert", kGreyFloor, {}, {0.0, 0.0, 1.0}, 0.5);
    const FloorRender::Sample below = render.at(0.0, 0.0);
    const glm::dvec3 intensity = e_panorama * (1.05 * 1.05);
    const double clamp = lumis::kMinLightDistanceMm / 1000.0;
    (void)expectWithin(below.rgb, lambertUnderLamp(intensity, lamp, below.floor_point), 0.01, "below the lamp");
    EXPECT_NEAR(below.rgb.x, kAlbedo / kPi * intensity.x / (clamp * clamp), 0.02 * below.rgb.x) << "finite: I / clamp²";
}

TEST(PointLights, ADirectionalLightLightsEveryFragmentAlike)
{
    lumis::LightEstimate estimate;
    lumis::Light sun;
    sun.direction = glm::normalize(glm::dvec3(-0.4, -0.5, 0.77));
    sun.irradiance_rgb = {3.0, 2.8, 2.5};
    sun.position = {0.0, 0.0, 1.0}; // no placement: the position means nothing
    estimate.lights = {sun};
    const FloorRender render(estimate, "lambert", kGreyFloor, {}, {1.0, 0.0, 3.0}, 1.4);
    const glm::dvec3 expected = kAlbedo / kPi * sun.irradiance_rgb * sun.direction.z;
    for (double offset : {0.0, 1.0, 2.0})
        (void)expectWithin(render.at(offset, 0.0).rgb, expected, 0.01, "offset " + std::to_string(offset));
    EXPECT_FALSE(render.rig().slotPositioned(0));
}

TEST(PointLights, AVirtualPointLampLightsEachFragmentFromWhereItIs)
{
    const double h = 1.0;
    lumis::VirtualLightComponent bulb;
    bulb.kind = lumis::VirtualLightKind::Point;
    bulb.intensity = 3.0;
    bulb.range = 50.0;
    bulb.colour.rgb = {1.0, 0.5, 0.25};
    lumis::VirtualLightPose pose;
    pose.position = {0.0, 0.0, h};
    const glm::dvec3 lit_centre(0.5, 0.5, 0.2); // the objects' centre, where the range window is taken
    const std::optional<lumis::Light> light = lumis::rigLight(bulb, pose, lit_centre, 3);
    ASSERT_TRUE(light.has_value());
    lumis::LightEstimate estimate;
    estimate.lights = {*light};
    const FloorRender render(estimate, "lambert", kGreyFloor, {}, {h, 0.0, 3.0 * h}, 1.4 * h);
    const double d = glm::length(pose.position - lit_centre), window = std::pow(1.0 - std::pow(d / bulb.range, 4.0), 2.0);
    const glm::dvec3 intensity = bulb.colour.rgb * (bulb.intensity * window);
    double worst = 0.0;
    for (double offset : {0.0, h, 2.0 * h}) {
        const FloorRender::Sample s = render.at(offset, 0.0);
        worst = std::max(worst, expectWithin(s.rgb, lambertUnderLamp(intensity, pose.position, s.floor_point), 0.01,
                                             "offset " + std::to_string(offset / h) + " h"));
    }
    RecordProperty("max_relative_error", std::to_string(worst));
}

// Blinn-Phong's lobe takes h from the lamp's direction at each fragment: with no diffuse, the
// floor's radiance is u_specular · (s + 8)/(8π) · (n·h)^s · I cosθ / d², brightest near the
// lamp's mirror point for the camera (x = h_lamp · x_eye / (h_lamp + h_eye) on the line between).
TEST(PointLights, BlinnPhongsHighlightIsWhereTheLampIsMirrored)
{
    const double h = 1.0, shininess = 20.0, specular = 0.5;
    const glm::dvec3 lamp(0.0, 0.0, h), panorama(0.0, 0.0, 0.0), eye(1.2, 0.0, 2.0);
    lumis::LightEstimate estimate;
    estimate.lights = {placedLamp(lamp, panorama, glm::dvec3(1.0))}; // d = h: I = 1
    const std::map<std::string, std::vector<double>> values = {
        {"albedo", {0.0, 0.0, 0.0}}, {"specular", {specular, specular, specular}}, {"shininess", {shininess}}, {"ambient_strength", {0.0}}};
    const FloorRender render(estimate, "blinn_phong", values, {}, eye, 1.2);
    const auto expected = [&](const glm::dvec3& p) {
        const glm::dvec3 l = glm::normalize(lamp - p), v = glm::normalize(eye - p), half = glm::normalize(l + v);
        const double d2 = glm::dot(lamp - p, lamp - p);
        return specular * (shininess + 8.0) / (8.0 * kPi) * std::pow(half.z, shininess) * l.z / d2;
    };
    const double mirror = h * eye.x / (h + eye.z);
    double worst = 0.0;
    for (double x : {0.0, mirror, 2.0 * mirror, -mirror}) {
        const FloorRender::Sample s = render.at(x, 0.0);
        EXPECT_NEAR(s.rgb.x, expected(s.floor_point), 0.01 * expected(s.floor_point)) << "x " << x;
        worst = std::max(worst, std::abs(s.rgb.x - expected(s.floor_point)) / expected(s.floor_point));
    }
    RecordProperty("max_relative_error", std::to_string(worst));
    EXPECT_GT(render.at(mirror, 0.0).rgb.x, 1.5 * render.at(-mirror, 0.0).rgb.x);
}

} // namespace
