// Shadows from the light rig's lights through ShadowMaps and the material library's SHADOWS
// variant: a sphere resting on a ground plane casts a shadow that lies on the plane on the far
// side from the main light, in the predicted direction; without SHADOWS there is none.
#include <lumis/core/lights/light_estimate.hpp>
#include <lumis/scene/gltf/gltf_loader.hpp>
#include <lumis/scene/materials/material_definition.hpp>
#include <lumis/scene/materials/material_program.hpp>
#include <lumis/scene/nodes/light_rig.hpp>
#include <lumis/scene/nodes/shadow_maps.hpp>
#include <lumis/scene/render/offscreen_renderer.hpp>
#include "support/synthetic_panorama.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <osg/ComputeBoundsVisitor>
#include <osg/Geode>
#include <osg/Geometry>
#include <osg/MatrixTransform>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace {

constexpr double kPi = 3.14159265358979;
constexpr double kRadius = 0.15; // sphere.glb
constexpr float kHalfPlane = 2.0f;

using lumis::test::makeLight;

// A kHalfPlane·2 square at z = 0 facing +Z, with the attributes the surface materials read.
osg::ref_ptr<osg::Geometry> makeGroundPlane()
{
    osg::ref_ptr<osg::Geometry> quad = new osg::Geometry;
    osg::ref_ptr<osg::Vec3Array> vertices = new osg::Vec3Array;
    osg::ref_ptr<osg::Vec3Array> normals = new osg::Vec3Array;
    osg::ref_ptr<osg::Vec2Array> uvs = new osg::Vec2Array;
    osg::ref_ptr<osg::Vec4Array> tangents = new osg::Vec4Array;
    const float h = kHalfPlane;
    for (const osg::Vec2& c : {osg::Vec2(-h, -h), osg::Vec2(h, -h), osg::Vec2(h, h), osg::Vec2(-h, h)}) {
        vertices->push_back(osg::Vec3(c.x(), c.y(), 0.0f));
        normals->push_back(osg::Vec3(0.0f, 0.0f, 1.0f));
        uvs->push_back(osg::Vec2(c.x() / (2.0f * h) + 0.5f, c.y() / (2.0f * h) + 0.5f));
        tangents->push_back(osg::Vec4(1.0f, 0.0f, 0.0f, 1.0f));
    }
    quad->setVertexArray(vertices);
    quad->setNormalArray(normals, osg::Array::BIND_PER_VERTEX);
    quad->setTexCoordArray(0, uvs, osg::Array::BIND_PER_VERTEX);
    quad->setVertexAttribArray(lumis::kTangentAttribute, tangents, osg::Array::BIND_PER_VERTEX);
    quad->addPrimitiveSet(new osg::DrawArrays(GL_TRIANGLE_FAN, 0, 4));
    quad->setUseDisplayList(false);
    quad->setUseVertexBufferObjects(true);
    return quad;
}

struct ShadowMeasurement {
    int plane_pixels = 0;    // pixels that see the plane (not the sphere)
    int shadow_pixels = 0;   // of them, darker than the lit plane by more than 30 %
    osg::Vec2d centroid;     // of the shadow pixels on the plane, world x, y (area-weighted)
    double lit_value = 0;    // the lit plane's red value (median over plane pixels)
};

// Where the camera ray through the image point (x, y) (pixels, top row first) meets z = 0; false
// if it points upwards.
bool rayToGround(const osg::Matrixd& inverse_view_projection, const osg::Vec3d& eye, int width, int height, double x,
                 double y, osg::Vec3d& ground)
{
    const double ndc_x = x / width * 2.0 - 1.0, ndc_y = 1.0 - y / height * 2.0;
    const osg::Vec3d far_point = osg::Vec3d(ndc_x, ndc_y, 1.0) * inverse_view_projection;
    const osg::Vec3d d = far_point - eye;
    if (d.z() >= 0.0)
        return false;
    ground = eye + d * (-eye.z() / d.z());
    return true;
}

// Whether pixel (x, y) sees the plane at `ground`: inside the quad, and the sphere (centre
// (0, 0, r)) is not in the way, with a margin for its silhouette's antialiasing and facets.
bool groundPoint(const osg::Matrixd& inverse_view_projection, const osg::Vec3d& eye, int width, int height, double x,
                 double y, osg::Vec3d& ground)
{
    if (!rayToGround(inverse_view_projection, eye, width, height, x, y, ground))
        return false;
    if (std::abs(ground.x()) > kHalfPlane || std::abs(ground.y()) > kHalfPlane)
        return false;
    osg::Vec3d d = ground - eye;
    d.normalize();
    const osg::Vec3d oc = eye - osg::Vec3d(0.0, 0.0, kRadius);
    const double r = kRadius * 1.03;
    const double b = oc * d, c = oc * oc - r * r;
    return b * b - c < 0.0;
}

ShadowMeasurement measureShadow(const cv::Mat& image, const osg::Matrixd& view, const osg::Matrixd& projection,
                                const osg::Vec3d& eye, double lit_value = -1.0, cv::Mat* mask = nullptr)
{
    if (mask)
        *mask = cv::Mat(image.rows, image.cols, CV_8UC3, cv::Scalar(0, 0, 0));
    const osg::Matrixd inverse = osg::Matrixd::inverse(view * projection);
    std::vector<int> values;
    for (int y = 0; y < image.rows; ++y)
        for (int x = 0; x < image.cols; ++x) {
            osg::Vec3d p;
            if (groundPoint(inverse, eye, image.cols, image.rows, x + 0.5, y + 0.5, p))
                values.push_back(image.at<cv::Vec4b>(y, x)[0]);
        }
    ShadowMeasurement m;
    m.plane_pixels = static_cast<int>(values.size());
    if (values.empty())
        return m;
    std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2), values.end());
    m.lit_value = lit_value >= 0.0 ? lit_value : values[values.size() / 2];
    double weight = 0.0;
    osg::Vec2d sum;
    for (int y = 0; y < image.rows; ++y)
        for (int x = 0; x < image.cols; ++x) {
            osg::Vec3d p, px, py;
            if (!groundPoint(inverse, eye, image.cols, image.rows, x + 0.5, y + 0.5, p))
                continue;
            if (image.at<cv::Vec4b>(y, x)[0] >= 0.7 * m.lit_value)
                continue;
            ++m.shadow_pixels;
            if (mask)
                mask->at<cv::Vec3b>(y, x) = cv::Vec3b(255, 255, 255);
            // Each pixel counts with the plane area it covers, so that perspective does not pull
            // the centroid towards the camera.
            rayToGround(inverse, eye, image.cols, image.rows, x + 1.5, y + 0.5, px);
            rayToGround(inverse, eye, image.cols, image.rows, x + 0.5, y + 1.5, py);
            const double area = ((px - p) ^ (py - p)).length();
            sum += osg::Vec2d(p.x(), p.y()) * area;
            weight += area;
        }
    if (weight > 0.0)
        m.centroid = sum / weight;
    return m;
}

struct ShadowScene {
    osg::ref_ptr<lumis::LightRig> rig; // the root
    osg::ref_ptr<lumis::ShadowMaps> shadows;
    osg::ref_ptr<osg::Uniform> camera_position;
};

ShadowScene makeScene(const std::set<std::string>& defines, const lumis::LightEstimate& estimate)
{
    const auto library = lumis::loadMaterialLibrary(std::string(LUMIS_SOURCE_DIR) + "/materials");
    const lumis::MaterialDefinition& lambert = library.at("lambert");
    ShadowScene s;
    s.rig = new lumis::LightRig;
    s.shadows = new lumis::ShadowMaps(s.rig.get());
    s.rig->addChild(s.shadows);
    s.camera_position = new osg::Uniform("u_camera_position", osg::Vec3());
    s.rig->getOrCreateStateSet()->addUniform(s.camera_position);

    osg::ref_ptr<osg::Node> sphere = lumis::loadGltf(std::string(LUMIS_DATA_DIR) + "/models/sphere.glb");
    osg::ComputeBoundsVisitor bounds;
    sphere->accept(bounds);
    const osg::BoundingBox box = bounds.getBoundingBox();
    EXPECT_NEAR(box.xMax() - box.xMin(), 2.0 * kRadius, 0.01);
    // Rests on the plane, centred above the origin (the contact point).
    osg::ref_ptr<osg::MatrixTransform> place = new osg::MatrixTransform(
        osg::Matrixd::translate(-box.center().x(), -box.center().y(), -box.zMin()));
    place->addChild(sphere);
    place->setNodeMask(lumis::kCastsShadowMask | lumis::kReceivesShadowMask);
    osg::StateSet* sphere_state = place->getOrCreateStateSet();
    sphere_state->setAttributeAndModes(lumis::buildProgram(lambert, defines));
    lumis::applyParameters(*sphere_state, lambert, lumis::resolveParameters(lambert, {{"albedo", {0.8, 0.8, 0.8}}}, "test"));

    osg::ref_ptr<osg::Geode> ground = new osg::Geode;
    ground->addDrawable(makeGroundPlane());
    ground->setNodeMask(lumis::kReceivesShadowMask); // catches shadows, casts none
    osg::StateSet* ground_state = ground->getOrCreateStateSet();
    ground_state->setAttributeAndModes(lumis::buildProgram(lambert, defines));
    lumis::applyParameters(*ground_state, lambert, lumis::resolveParameters(lambert, {{"albedo", {0.6, 0.6, 0.6}}}, "test"));

    s.shadows->addChild(place);
    s.shadows->addChild(ground);
    s.rig->setEstimate(estimate);
    return s;
}

// A camera 1.6 m away at 60° elevation and the given azimuth (from +Y towards +X), looking at
// `target` on the plane.
struct View {
    osg::Vec3d eye;
    osg::Matrixd view, projection;
};

View makeView(double azimuth_deg, const osg::Vec3d& target)
{
    const double az = azimuth_deg * kPi / 180.0, el = 60.0 * kPi / 180.0, distance = 1.6;
    View v;
    v.eye = target + osg::Vec3d(std::sin(az) * std::cos(el), std::cos(az) * std::cos(el), std::sin(el)) * distance;
    v.view = osg::Matrixd::lookAt(v.eye, target, osg::Vec3d(0.0, 0.0, 1.0));
    v.projection = osg::Matrixd::perspective(35.0, 1.0, 0.1, 10.0);
    return v;
}

cv::Mat render(lumis::OffscreenRenderer& renderer, ShadowScene& scene, const View& v, const std::string& png)
{
    renderer.setCamera(v.view, v.projection);
    scene.camera_position->set(osg::Vec3(v.eye));
    const cv::Mat image = renderer.renderRgba8();
    cv::Mat bgr;
    cv::cvtColor(image, bgr, cv::COLOR_RGBA2BGR);
    cv::imwrite(png, bgr);
    return image;
}

double angleDeg(const osg::Vec2d& a, const osg::Vec2d& b)
{
    return std::acos(std::clamp(a * b / (a.length() * b.length()), -1.0, 1.0)) * 180.0 / kPi;
}

TEST(Shadows, SphereCastsItsShadowAwayFromTheMainLight)
{
    // The main light: azimuth 30° (from +Y towards +X), elevation 50°, irradiance 3, and a weak
    // fill light: its map (the second) darkens the plane by 10 % only, below the measure's 30 %.
    const glm::dvec3 l = lumis::test::directionFromDegrees(30.0, 50.0);
    const glm::dvec3 fill = lumis::test::directionFromDegrees(-90.0, 30.0);
    // Tracked lights (ids 1 and 2): the rig keeps each in its slot by id.
    lumis::Light main_light = makeLight(l, 3.0), fill_light = makeLight(fill, 0.5);
    main_light.id = 1;
    fill_light.id = 2;
    lumis::LightEstimate estimate;
    estimate.lights = {main_light, fill_light};
    const osg::Vec2d predicted = osg::Vec2d(-l.x, -l.y) / std::hypot(l.x, l.y);
    const osg::Vec3d target(predicted.x() * 0.15, predicted.y() * 0.15, 0.0);

    // The sphere hides the part of the shadow near the contact point. Seen from the vertical plane
    // through the shadow's axis (azimuth 210°, from beyond the shadow) what it hides is symmetric
    // about that axis, so the visible shadow's centroid stays on the axis. From off that plane
    // the hidden part is lopsided and turns the centroid (by ~7° at ±90°): the two views mirrored
    // about the axis (120° and 300°) turn it by equal and opposite angles.
    const View along = makeView(210.0, target), left = makeView(120.0, target), right = makeView(300.0, target);

    lumis::OffscreenRenderer renderer(512, 512);
    renderer.setClearColor(osg::Vec4(0.0f, 0.0f, 0.3f, 1.0f));

    ShadowScene unshadowed = makeScene({}, estimate);
    renderer.setScene(unshadowed.rig.get());
    const cv::Mat plain = render(renderer, unshadowed, along, "/tmp/shadow_off.png");
    const ShadowMeasurement off = measureShadow(plain, along.view, along.projection, along.eye);
    ASSERT_GT(off.plane_pixels, 100000);
    // Lit plane: 0.6/π · (3 sin 50° + 0.5 sin 30°) = 0.487 linear → sRGB 0.727 → 185.
    EXPECT_NEAR(off.lit_value, 185, 4);
    EXPECT_LT(off.shadow_pixels, 20) << "without SHADOWS the plane has no dark region";

    // Two histories that leave the main light in different slots: it arrived first (slot 0, the
    // fill in slot 1), or the fill did (the main light in slot 1). The strongest light's map is
    // the first whichever slot it holds.
    lumis::LightEstimate main_first, fill_first;
    main_first.lights = {main_light};
    fill_first.lights = {fill_light};
    for (const auto& [history, main_slot, label] :
         {std::tuple{&main_first, 0, "main_first"}, std::tuple{&fill_first, 1, "fill_first"}}) {
        SCOPED_TRACE(label);
        ShadowScene shadowed = makeScene({"SHADOWS"}, *history);
        renderer.setScene(shadowed.rig.get());
        render(renderer, shadowed, along, std::string("/tmp/shadow_") + label + "_before.png");
        shadowed.rig->setEstimate(estimate);
        render(renderer, shadowed, along, std::string("/tmp/shadow_") + label + ".png");
        ASSERT_EQ(shadowed.rig->mainSlot(), main_slot);
        ASSERT_EQ(shadowed.shadows->mapCount(), 2);
        EXPECT_EQ(shadowed.shadows->slotOfMap(0), main_slot);
        EXPECT_EQ(shadowed.shadows->slotOfMap(1), 1 - main_slot);

        std::vector<ShadowMeasurement> on;
        for (const auto& [v, name] : {std::pair{&along, "along"}, std::pair{&left, "left"}, std::pair{&right, "right"}}) {
            const std::string file = std::string(label) + "_" + name + ".png";
            const cv::Mat image = render(renderer, shadowed, *v, "/tmp/shadow_" + file);
            cv::Mat mask;
            on.push_back(measureShadow(image, v->view, v->projection, v->eye, off.lit_value, &mask));
            cv::imwrite("/tmp/shadow_mask_" + file, mask);
            const ShadowMeasurement& m = on.back();
            std::printf("%s %-5s: %d shadow of %d plane pixels, centroid (%.4f, %.4f) m, %.3f deg from the "
                        "predicted (%.4f, %.4f)\n",
                        label, name, m.shadow_pixels, m.plane_pixels, m.centroid.x(), m.centroid.y(),
                        angleDeg(m.centroid, predicted), predicted.x(), predicted.y());
            // The visible shadow is the ellipse the sphere projects along −l, less what the sphere
            // hides: thousands of pixels, its centroid well away from the contact point.
            EXPECT_GT(m.shadow_pixels, 2000) << name;
            EXPECT_GT(m.centroid.length(), 0.08) << name;
            EXPECT_LT(m.centroid.length(), 0.3) << name;
        }
        EXPECT_LT(angleDeg(on[0].centroid, predicted), 2.0);
        const osg::Vec2d mirrored_mean = on[1].centroid / on[1].centroid.length() + on[2].centroid / on[2].centroid.length();
        std::printf("%s mean of the mirrored views: %.3f deg from the predicted\n", label, angleDeg(mirrored_mean, predicted));
        EXPECT_LT(angleDeg(mirrored_mean, predicted), 2.0);
        // Off the axis the centroid turns towards opposite sides.
        const auto cross = [](const osg::Vec2d& a, const osg::Vec2d& b) { return a.x() * b.y() - a.y() * b.x(); };
        const double side_left = cross(predicted, on[1].centroid), side_right = cross(predicted, on[2].centroid);
        EXPECT_LT(side_left * side_right, 0.0);
    }
}

} // namespace
