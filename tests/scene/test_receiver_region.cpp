// receiverRegion: the screen rectangle where virtual objects can change the real floor holds
// their ambient occlusion disc and their shadows, and says when it cannot be bounded. No GL.
#include <lumis/core/composite/shadow_ratio.hpp>
#include <lumis/scene/composite/receiver_region.hpp>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>

namespace {

constexpr int kWidth = 640, kHeight = 360;

osg::Matrixd viewProjection()
{
    return osg::Matrixd::lookAt(osg::Vec3d(0.0, -3.0, 2.0), osg::Vec3d(0.0, 0.0, 0.0), osg::Vec3d(0.0, 0.0, 1.0)) *
           osg::Matrixd::perspective(60.0, double(kWidth) / kHeight, 0.05, 50.0);
}

bool inside(const lumis::ScreenRect& r, const glm::dvec3& p)
{
    const osg::Vec4d clip = osg::Vec4d(p.x, p.y, p.z, 1.0) * viewProjection();
    const double x = (clip.x() / clip.w() * 0.5 + 0.5) * kWidth, y = (clip.y() / clip.w() * 0.5 + 0.5) * kHeight;
    return x >= r.x && x <= r.x + r.width && y >= r.y && y <= r.y + r.height;
}

const lumis::OccluderSphere kSphere{{0.2, 0.1, 0.15}, 0.15, 0.6};

TEST(ReceiverRegion, HoldsTheOcclusionDiscAndTheShadowsOfBothKindsOfLight)
{
    lumis::RegionLight sun;
    sun.direction = glm::normalize(glm::dvec3(0.5, -0.3, 0.6));
    sun.angular_radius_rad = 0.01;
    lumis::RegionLight lamp;
    lamp.positioned = true;
    lamp.position = {-1.0, 0.5, 1.4};
    lamp.angular_radius_rad = 0.03;
    const auto region = lumis::receiverRegion({kSphere}, {sun, lamp}, 0.0, 3.0, viewProjection(), kWidth, kHeight);
    ASSERT_TRUE(region);
    EXPECT_GT(region->width, 0);
    EXPECT_LT(region->width * region->height, kWidth * kHeight) << "the sample's region is a part of the view";
    // The shadows' far ends: the sphere's top seen from each light, down to the floor.
    const glm::dvec3 top = kSphere.centre + glm::dvec3(0, 0, kSphere.radius);
    EXPECT_TRUE(inside(*region, top - sun.direction * (top.z / sun.direction.z)));
    const glm::dvec3 away = top - lamp.position;
    EXPECT_TRUE(inside(*region, lamp.position + away * (lamp.position.z / -away.z)));
    // The occlusion disc: where the form factor falls to the cutoff, on every side.
    const double h = kSphere.centre.z;
    const double reach = std::sqrt(std::pow(kSphere.radius * kSphere.radius * h / lumis::kOcclusionCutoff, 2.0 / 3.0) - h * h);
    for (const glm::dvec3 side : {glm::dvec3(1, 0, 0), glm::dvec3(-1, 0, 0), glm::dvec3(0, 1, 0), glm::dvec3(0, -1, 0)}) {
        const glm::dvec3 p = glm::dvec3(kSphere.centre.x, kSphere.centre.y, 0.0) + 0.99 * reach * side;
        EXPECT_GT(lumis::sphereFormFactor(p, {0, 0, 1}, kSphere.centre, kSphere.radius), 0.99 * lumis::kOcclusionCutoff);
        EXPECT_TRUE(inside(*region, p)) << side.x << ", " << side.y;
    }
}

TEST(ReceiverRegion, NothingToOccludeIsAnEmptyRegionAndUnboundedCasesAreTheWholeView)
{
    const auto none = lumis::receiverRegion({}, {}, 0.0, 3.0, viewProjection(), kWidth, kHeight);
    ASSERT_TRUE(none);
    EXPECT_EQ(none->width * none->height, 0);
    lumis::RegionLight grazing;
    grazing.direction = glm::normalize(glm::dvec3(1.0, 0.0, 0.02));
    EXPECT_FALSE(lumis::receiverRegion({kSphere}, {grazing}, 0.0, 3.0, viewProjection(), kWidth, kHeight));
    lumis::RegionLight low_lamp; // below the sphere's top: its shadow has no end on the floor
    low_lamp.positioned = true;
    low_lamp.position = {2.0, 0.0, 0.2};
    EXPECT_FALSE(lumis::receiverRegion({kSphere}, {low_lamp}, 0.0, 3.0, viewProjection(), kWidth, kHeight));
    // A floor point behind the camera: the projected box is not bounded.
    const lumis::OccluderSphere behind{{0.0, -6.0, 0.15}, 0.15, 0.5};
    EXPECT_FALSE(lumis::receiverRegion({behind}, {}, 0.0, 10.0, viewProjection(), kWidth, kHeight));
}

} // namespace
