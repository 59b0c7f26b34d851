// The live light rig: stable slots as lights move, vanished lights switched off, placed lights
// drawn at their position with their intensity, and a lit glTF sphere rendered through the
// material library that follows the rig on the next frame.
#include <lumis/core/lights/light_estimate.hpp>
#include <lumis/core/lights/light_tracker.hpp>
#include <lumis/scene/gltf/gltf_loader.hpp>
#include <lumis/scene/materials/material_definition.hpp>
#include <lumis/scene/materials/material_program.hpp>
#include <lumis/scene/nodes/light_rig.hpp>
#include <lumis/scene/render/offscreen_renderer.hpp>
#include "support/light_sequences.hpp"
#include "support/synthetic_panorama.hpp"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <osg/NodeVisitor>
#include <osgUtil/UpdateVisitor>

#include <algorithm>
#include <cstdlib>
#include <limits>
#include <utility>
#include <new>
#include <string>
#include <cmath>
#include <map>

namespace {

using lumis::test::directionFromDegrees;

using lumis::test::makeLight;

void update(osg::Node& node)
{
    osgUtil::UpdateVisitor visitor;
    node.accept(visitor);
}

lumis::Light trackedLight(int id, const glm::dvec3& direction, double irradiance)
{
    lumis::Light l = makeLight(direction, irradiance);
    l.id = id;
    return l;
}

TEST(LightRig, TrackedLightsKeepTheirSlotsAndVanishedLightsSwitchOff)
{
    osg::ref_ptr<lumis::LightRig> rig = new lumis::LightRig;
    lumis::LightEstimate a;
    a.lights = {trackedLight(7, directionFromDegrees(0, 45), 3.0), trackedLight(9, directionFromDegrees(90, 20), 1.0)};
    rig->setEstimate(a);
    update(*rig);
    const int first = rig->slotOfLight(0), second = rig->slotOfLight(1);
    ASSERT_EQ(first, 0) << "new ids take the lowest free slots";
    ASSERT_EQ(second, 1);
    EXPECT_EQ(rig->slotOfLight(2), -1);
    EXPECT_EQ(rig->slotOfId(7), first);
    EXPECT_EQ(rig->slotOfId(9), second);
    EXPECT_EQ(rig->slotId(first), 7);
    EXPECT_EQ(rig->mainSlot(), first);
    EXPECT_TRUE(rig->slotActive(first) && rig->slotActive(second));

    // They swap strength (and so order): each keeps its slot, the main (shadow) slot follows.
    lumis::LightEstimate b;
    b.lights = {trackedLight(9, directionFromDegrees(92, 22), 5.0), trackedLight(7, directionFromDegrees(4, 43), 2.0)};
    rig->setEstimate(b);
    update(*rig);
    EXPECT_EQ(rig->slotOfLight(0), second);
    EXPECT_EQ(rig->slotOfLight(1), first);
    EXPECT_EQ(rig->mainSlot(), second); // shadows now come from the stronger one
    EXPECT_LT(lumis::test::angleBetweenDeg(rig->slotDirection(first), directionFromDegrees(4, 43)), 1e-9);

    // Light 7 vanishes: its slot and its osg::LightSource switch off; a new light takes the
    // lowest free slot, which is 7's old one.
    lumis::LightEstimate c;
    c.lights = {trackedLight(9, directionFromDegrees(93, 22), 5.0)};
    rig->setEstimate(c);
    update(*rig);
    EXPECT_EQ(rig->slotOfLight(0), second);
    EXPECT_FALSE(rig->slotActive(first));
    EXPECT_EQ(rig->slotOfId(7), -1);
    EXPECT_EQ(rig->lightSource(first)->getNodeMask(), 0u);
    EXPECT_NE(rig->lightSource(second)->getNodeMask(), 0u);
    osg::Vec3 e;
    rig->getStateSet()->getUniform("u_light_irradiance")->getElement(static_cast<unsigned>(first), e);
    EXPECT_EQ(e, osg::Vec3(0, 0, 0));
    // Without a new estimate nothing changes.
    update(*rig);
    EXPECT_EQ(rig->slotOfLight(0), second);

    c.lights.push_back(trackedLight(12, directionFromDegrees(-40, 60), 1.0));
    rig->setEstimate(c);
    update(*rig);
    EXPECT_EQ(rig->slotOfId(12), first);
    EXPECT_EQ(rig->slotOfId(9), second);
}

TEST(LightRig, UntrackedLightsTakeSlotsInOrderAndOnlyTheStrongestEightAreDrawn)
{
    osg::ref_ptr<lumis::LightRig> rig = new lumis::LightRig;
    lumis::LightEstimate many;
    for (int k = 0; k < 10; ++k)
        many.lights.push_back(makeLight(directionFromDegrees(30.0 * k, 20.0), 10.0 - k)); // id 0: untracked
    rig->setEstimate(many);
    update(*rig);
    for (int k = 0; k < lumis::LightRig::kMaxLights; ++k)
        EXPECT_EQ(rig->slotOfLight(static_cast<std::size_t>(k)), k);
    EXPECT_EQ(rig->slotOfLight(8), -1);
    EXPECT_EQ(rig->slotOfLight(9), -1);
    EXPECT_EQ(rig->getStateSet()->getUniform("u_light_count")->getNumElements(), 1u);
    int count = 0;
    rig->getStateSet()->getUniform("u_light_count")->get(count);
    EXPECT_EQ(count, lumis::LightRig::kMaxLights);

    // Drawing no direct light (a scene whose materials read only the ambient) keeps the SH.
    many.ambient_sh.coefficients[0] = glm::dvec3(0.25);
    rig->setEstimate(many, 0);
    update(*rig);
    EXPECT_EQ(rig->mainSlot(), -1);
    rig->getStateSet()->getUniform("u_light_count")->get(count);
    EXPECT_EQ(count, 0);
    osg::Vec3 sh0;
    rig->getStateSet()->getUniform("u_sh")->getElement(0, sh0);
    EXPECT_FLOAT_EQ(sh0.x(), 0.25f);
}

// Two lights whose paths cross, through the light tracker into the rig: at the crossing each is
// nearer the other's last direction than its own (so matching by direction would swap them), yet
// each keeps its id and with it its slot, from its first report to the last frame.
TEST(LightRig, TwoLightsThatCrossPathsKeepTheirSlots)
{
    // Opposite ways at 4°/frame (within the tracker's 5° gate before it knows their motion), 1°
    // apart in elevation: side by side at frame 10 (∓2°), past each other at 11.
    const auto a_at = [](int f) { return directionFromDegrees(-42.0 + 4.0 * f, 30.0); };
    const auto b_at = [](int f) { return directionFromDegrees(42.0 - 4.0 * f, 31.0); };
    using lumis::test::angleBetweenDeg;
    ASSERT_LT(angleBetweenDeg(a_at(11), b_at(10)), 0.5 * angleBetweenDeg(a_at(11), a_at(10)));
    ASSERT_LT(angleBetweenDeg(b_at(11), a_at(10)), 0.5 * angleBetweenDeg(b_at(11), b_at(10)));

    lumis::LightTracker tracker;
    osg::ref_ptr<lumis::LightRig> rig = new lumis::LightRig;
    std::map<int, int> slot_of_id;
    std::map<int, bool> light_of_id; // true: A
    int frames_with_both = 0;
    for (int f = 0; f < 24; ++f) {
        const glm::dvec3 a = a_at(f), b = b_at(f);
        lumis::LightEstimate detections;
        detections.lights = {makeLight(a, f < 10 ? 2.0 : 1.0), makeLight(b, f < 10 ? 1.0 : 2.0)};
        tracker.update(detections, f);
        lumis::LightEstimate reported;
        reported.lights = tracker.reportedLights();
        rig->setEstimate(reported);
        update(*rig);
        if (reported.lights.size() != 2)
            continue;
        ++frames_with_both;
        for (std::size_t k = 0; k < 2; ++k) {
            const lumis::Light& l = reported.lights[k];
            ASSERT_GT(l.id, 0);
            const int slot = rig->slotOfLight(k);
            ASSERT_EQ(rig->slotOfId(l.id), slot);
            if (!slot_of_id.count(l.id))
                slot_of_id[l.id] = slot;
            EXPECT_EQ(slot, slot_of_id[l.id]) << "light " << l.id << " changed slots at frame " << f;
            // The slot follows its own light: A is the one moving towards +azimuth.
            const bool is_a = angleBetweenDeg(l.direction, a) < angleBetweenDeg(l.direction, b);
            // Within the tracker's documented bound of the measurement (max_lag_deg).
            EXPECT_LE(angleBetweenDeg(rig->slotDirection(slot), is_a ? a : b), tracker.options().max_lag_deg + 1e-9) << "frame " << f;
            if (!light_of_id.count(l.id))
                light_of_id[l.id] = is_a;
            EXPECT_EQ(is_a, light_of_id[l.id]) << "id " << l.id << " jumped to the other light at frame " << f;
        }
    }
    EXPECT_GE(frames_with_both, 18);
    EXPECT_EQ(slot_of_id.size(), 2u) << "two ids, never renumbered";
}

osg::Vec4 positionUniform(lumis::LightRig& rig, int slot)
{
    osg::Vec4 v;
    rig.getStateSet()->getUniform(lumis::kLightPositionUniform)->getElement(static_cast<unsigned>(slot), v);
    return v;
}

// A placed light (Light::placement, distance_m) is drawn at its position with its intensity
// I = E · d², E its irradiance at the panorama d away; a directional one keeps w = 0 and E. Both
// carry their angular radius; a slot that switches off goes back to a dark directional one.
TEST(LightRig, PlacedLightsAreDrawnAtTheirPositionWithTheirIntensity)
{
    osg::ref_ptr<lumis::LightRig> rig = new lumis::LightRig;
    const glm::dvec3 panorama(0.3, 0.5, 0.15), direction = glm::normalize(glm::dvec3(-0.77, -0.11, 0.63));
    lumis::Light lamp = trackedLight(4, direction, 2.5);
    lamp.irradiance_rgb = {2.549, 0.984, 0.242};
    lamp.angular_radius_deg = 1.89;
    lamp.placement = lumis::LightPlacement::Pinned;
    lamp.distance_m = 1.82;
    lamp.position = panorama + lamp.distance_m * direction;
    lumis::Light sun = trackedLight(5, directionFromDegrees(40, 60), 1.0);
    sun.angular_radius_deg = 0.27;
    lumis::LightEstimate estimate;
    estimate.lights = {lamp, sun};
    rig->setEstimate(estimate);
    update(*rig);
    const int k = rig->slotOfId(4), s = rig->slotOfId(5);
    ASSERT_GE(k, 0);
    ASSERT_GE(s, 0);

    const osg::Vec4 p = positionUniform(*rig, k);
    EXPECT_EQ(p.w(), 1.0f);
    EXPECT_NEAR(p.x(), lamp.position.x, 1e-6);
    EXPECT_NEAR(p.y(), lamp.position.y, 1e-6);
    EXPECT_NEAR(p.z(), lamp.position.z, 1e-6);
    osg::Vec3 e;
    rig->getStateSet()->getUniform(lumis::kLightIrradianceUniform)->getElement(static_cast<unsigned>(k), e);
    const double d2 = 1.82 * 1.82;
    EXPECT_NEAR(e.x(), 2.549 * d2, 1e-5);
    EXPECT_NEAR(e.y(), 0.984 * d2, 1e-5);
    EXPECT_NEAR(e.z(), 0.242 * d2, 1e-5);
    EXPECT_NEAR(rig->slotShaderIrradiance(k).x, 2.549 * d2, 1e-12);
    // The accessors keep their meaning: E at the panorama, the radius there, the position.
    EXPECT_TRUE(rig->slotPositioned(k));
    EXPECT_NEAR(rig->slotIrradiance(k).x, 2.549, 1e-12);
    EXPECT_NEAR(rig->slotAngularRadius(k), 1.89 * 3.14159265358979 / 180.0, 1e-12);
    EXPECT_LT(glm::length(rig->slotPosition(k) - lamp.position), 1e-12);
    EXPECT_NEAR(rig->slotDistance(k), 1.82, 1e-12);
    EXPECT_EQ(rig->slotDistance(s), 0.0);
    float radius = 0.0f;
    rig->getStateSet()->getUniform(lumis::kLightAngularRadiusUniform)->getElement(static_cast<unsigned>(k), radius);
    EXPECT_NEAR(radius, 1.89 * 3.14159265358979 / 180.0, 1e-7);
    // osgShadow sees a positioned light too.
    EXPECT_EQ(rig->lightSource(k)->getLight()->getPosition().w(), 1.0f);

    const osg::Vec4 q = positionUniform(*rig, s);
    EXPECT_EQ(q.w(), 0.0f);
    EXPECT_NEAR(q.z(), sun.direction.z, 1e-6); // xyz: its direction
    rig->getStateSet()->getUniform(lumis::kLightIrradianceUniform)->getElement(static_cast<unsigned>(s), e);
    EXPECT_NEAR(e.x(), 1.0, 1e-6);
    EXPECT_FALSE(rig->slotPositioned(s));
    rig->getStateSet()->getUniform(lumis::kLightAngularRadiusUniform)->getElement(static_cast<unsigned>(s), radius);
    EXPECT_NEAR(radius, 0.27 * 3.14159265358979 / 180.0, 1e-7);

    // A placement without a usable distance (0, NaN) or with a non-finite position is drawn
    // directional with its irradiance as it is, never at a position it does not have.
    for (const auto& broken : {std::pair{0.0, lamp.position}, std::pair{std::nan(""), lamp.position},
                               std::pair{1.82, glm::dvec3(std::numeric_limits<double>::infinity())}}) {
        lumis::Light l = lamp;
        l.distance_m = broken.first;
        l.position = broken.second;
        estimate.lights = {l};
        rig->setEstimate(estimate);
        update(*rig);
        EXPECT_EQ(positionUniform(*rig, k).w(), 0.0f) << "distance " << broken.first;
        EXPECT_FALSE(rig->slotPositioned(k));
        rig->getStateSet()->getUniform(lumis::kLightIrradianceUniform)->getElement(static_cast<unsigned>(k), e);
        EXPECT_NEAR(e.x(), 2.549, 1e-6);
    }
    // Light 5 vanished: its slot is dark and directional again.
    EXPECT_FALSE(rig->slotActive(s));
    EXPECT_EQ(positionUniform(*rig, s).w(), 0.0f);
    rig->getStateSet()->getUniform(lumis::kLightAngularRadiusUniform)->getElement(static_cast<unsigned>(s), radius);
    EXPECT_EQ(radius, 0.0f);
}

TEST(LightRig, LitSphereFollowsTheLightOnTheNextFrame)
{
    const auto library = lumis::loadMaterialLibrary(std::string(LUMIS_SOURCE_DIR) + "/materials");
    const lumis::MaterialDefinition& lambert = library.at("lambert");
    osg::ref_ptr<lumis::LightRig> rig = new lumis::LightRig;
    osg::ref_ptr<osg::Node> sphere = lumis::loadGltf(std::string(LUMIS_DATA_DIR) + "/models/sphere.glb");
    rig->addChild(sphere);
    osg::StateSet* state = sphere->getOrCreateStateSet();
    state->setAttributeAndModes(lumis::buildProgram(lambert, {}));
    lumis::applyParameters(*state, lambert, lumis::resolveParameters(lambert, {{"albedo", {0.8, 0.8, 0.8}}}, "test"));
    const osg::Vec3 eye(0.0f, -1.0f, 0.15f);
    state->addUniform(new osg::Uniform("u_camera_position", eye));

    // One light from the camera, irradiance π: the sphere's centre reflects ρ/π · π = ρ = 0.8.
    lumis::LightEstimate estimate;
    estimate.lights = {makeLight({0.0, -1.0, 0.0}, 3.14159265358979)};
    rig->setEstimate(estimate);

    lumis::OffscreenRenderer renderer(256, 256);
    renderer.setScene(rig.get());
    renderer.setCamera(osg::Matrixd::lookAt(eye, osg::Vec3(0.0f, 0.0f, 0.15f), osg::Vec3(0.0f, 0.0f, 1.0f)),
                       osg::Matrixd::perspective(30.0, 1.0, 0.1, 10.0));
    cv::Mat lit = renderer.renderRgba8();
    const cv::Vec4b centre = lit.at<cv::Vec4b>(128, 128);
    // sRGB(0.8) = 0.906 → 231.
    EXPECT_NEAR(centre[0], 231, 3);
    EXPECT_NEAR(centre[1], 231, 3);
    // Towards the limb the cosine falls: a point halfway to the edge is darker than the centre.
    EXPECT_LT(lit.at<cv::Vec4b>(128, 128 + 40)[0], centre[0]);

    // The light moves behind the sphere: the next frame shows its dark side.
    estimate.lights = {makeLight({0.0, 1.0, 0.0}, 3.14159265358979)};
    rig->setEstimate(estimate);
    const cv::Mat dark = renderer.renderRgba8();
    EXPECT_LE(dark.at<cv::Vec4b>(128, 128)[0], 2);
}

} // namespace

// light_rig.hpp promises no allocation per estimate: count the heap allocations of this thread
// while a tracked estimate of 10 lights is handed over and applied, after the first one.
namespace allocations {
thread_local long long count = 0;
thread_local bool counting = false;
} // namespace allocations

TEST(LightRig, HandingOverAndApplyingAnEstimateAllocatesNothing)
{
    osg::ref_ptr<lumis::LightRig> rig = new lumis::LightRig;
    lumis::LightEstimate estimate;
    for (int k = 0; k < 10; ++k)
        estimate.lights.push_back(trackedLight(k + 1, directionFromDegrees(30.0 * k, 20.0), 10.0 - k));
    estimate.rejected.push_back({makeLight(directionFromDegrees(0, -30), 0.1), lumis::RejectionReason::Glare,
                                 "a detail string long enough to need the heap"});
    rig->setEstimate(estimate);
    rig->applyPending();
    allocations::count = 0;
    allocations::counting = true;
    for (int f = 0; f < 100; ++f) {
        estimate.lights[0].direction = directionFromDegrees(0.5 * f, 20.0);
        std::swap(estimate.lights[1], estimate.lights[2]); // order changes, ids keep their slots
        rig->setEstimate(estimate);
        rig->applyPending();
    }
    allocations::counting = false;
    EXPECT_EQ(allocations::count, 0);
    EXPECT_EQ(rig->slotOfId(1), 0);
    // The counter works: a std::string of 100 characters allocates.
    allocations::counting = true;
    const std::string heap(100, 'x');
    allocations::counting = false;
    EXPECT_GE(allocations::count, 1) << heap.size();
}

// Counting replacements of the global allocation functions (this test binary only).
void* operator new(std::size_t size)
{
    if (allocations::counting)
        ++allocations::count;
    if (void* p = std::malloc(size == 0 ? 1 : size))
        return p;
    throw std::bad_alloc();
}
// GCC 12 takes the free() of a pointer from this operator new for a mismatch once both inline.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
// Every other unaligned form too, so nothing this binary frees with free() was allocated by
// another operator new (std::stable_sort's nothrow buffer was: AddressSanitizer's
// alloc-dealloc-mismatch).
void* operator new(std::size_t size, const std::nothrow_t&) noexcept
{
    if (allocations::counting)
        ++allocations::count;
    return std::malloc(size == 0 ? 1 : size);
}
void* operator new[](std::size_t size) { return ::operator new(size); }
void* operator new[](std::size_t size, const std::nothrow_t& tag) noexcept { return ::operator new(size, tag); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
