// Plane map across frames: the same floor seen in overlapping frames becomes one plane with the
// union extent and a stable id; pieces bridged later join; different planes (other height,
// other facing, apart at one height) stay apart; merged statistics equal a fit of all points.
#include <lumis/core/geometry/plane_tracker.hpp>
#include "support/plane_scene.hpp"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace {

using lumis::Plane;
using lumis::test::Patch;

// Detected planes of one frame that sees the given patches (5 mm noise, 10 % outliers).
std::vector<Plane> frame(const std::vector<Patch>& patches, std::uint64_t seed)
{
    int total = 0;
    for (const Patch& p : patches) total += p.count;
    const auto scene = lumis::test::samplePatches(patches, 0.005, total / 9, {-3, -3, 0}, {4, 3, 2.5}, seed);
    return lumis::detectPlanes(scene.cloud);
}

// A floor piece x ∈ [x0, x1], y ∈ [−1, 1].
Patch floorPiece(double x0, double x1) { return {{(x0 + x1) / 2, 0, 0}, {(x1 - x0) / 2, 0, 0}, {0, 1, 0}, 4000}; }

TEST(PlaneTracker, FloorInThreeOverlappingFramesIsOnePlaneWithTheUnionExtent)
{
    lumis::PlaneMap map;
    const double pieces[3][2] = {{-2, 0}, {-0.5, 1.5}, {1, 3}};
    for (int f = 0; f < 3; ++f) {
        const std::vector<Plane> planes = frame({floorPiece(pieces[f][0], pieces[f][1])}, 10 + static_cast<std::uint64_t>(f));
        ASSERT_EQ(planes.size(), 1u);
        const auto& known = map.update(planes);
        ASSERT_EQ(known.size(), 1u) << "frame " << f;
        EXPECT_EQ(known[0].id, 1);
        EXPECT_EQ(known[0].observations, f + 1);
        EXPECT_EQ(known[0].last_frame, f + 1);
    }
    const Plane& floor = map.planes()[0].plane;
    EXPECT_NEAR(floor.extent.x, 5.0, 0.05);
    EXPECT_NEAR(floor.extent.y, 2.0, 0.05);
    EXPECT_NEAR(floor.centre.x, 0.5, 0.03);
    EXPECT_LT(std::acos(std::min(1.0, floor.normal.z)) * 180 / std::numbers::pi, 0.5);
    EXPECT_LT(std::abs(floor.offset), 0.002);
    EXPECT_EQ(floor.type, lumis::PlaneType::HorizontalUp);
    EXPECT_EQ(floor.role, lumis::PlaneRole::Floor); // merging keeps the role detection gave
    EXPECT_NEAR(floor.rms_distance, 0.005, 0.001);
    EXPECT_GT(floor.inliers, 11000);
}

TEST(PlaneTracker, AFrameThatBridgesTwoPiecesJoinsThem)
{
    lumis::PlaneMap map;
    map.update(frame({floorPiece(-2, -0.5)}, 1));
    EXPECT_EQ(map.update(frame({floorPiece(0.5, 2)}, 2)).size(), 2u); // 1 m apart: two planes
    const auto& joined = map.update(frame({floorPiece(-0.8, 0.8)}, 3));
    ASSERT_EQ(joined.size(), 1u);
    EXPECT_EQ(joined[0].id, 1); // the older id survives
    EXPECT_EQ(joined[0].observations, 3);
    EXPECT_NEAR(joined[0].plane.extent.x, 4.0, 0.05);
}

TEST(PlaneTracker, DifferentPlanesKeepTheirOwnStableIds)
{
    const Patch floor{{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, 6000};
    const Patch table_a{{-1, 0, 0.75}, {0.4, 0, 0}, {0, 0.4, 0}, 1500};
    const Patch table_b{{1, 0, 0.75}, {0.4, 0, 0}, {0, 0.4, 0}, 1500}; // same height, 1.2 m apart
    const Patch wall{{-2, 0, 1.25}, {0, 2, 0}, {0, 0, 1.25}, 5000};
    lumis::PlaneMap map;
    const auto& first = map.update(frame({floor, table_a, table_b, wall}, 21));
    ASSERT_EQ(first.size(), 4u);
    std::vector<std::pair<int, glm::dvec3>> ids;
    for (const auto& t : first) ids.emplace_back(t.id, t.plane.centre);
    const auto& second = map.update(frame({floor, table_a, table_b, wall}, 22));
    ASSERT_EQ(second.size(), 4u);
    for (std::size_t i = 0; i < 4; ++i) {
        EXPECT_EQ(second[i].id, ids[i].first);
        EXPECT_LT(glm::length(second[i].plane.centre - ids[i].second), 0.05);
        EXPECT_EQ(second[i].observations, 2);
    }
    // A plane 10 cm above the floor is another plane (max_offset 5 cm).
    const Patch step{{0, 0, 0.10}, {1, 0, 0}, {0, 1, 0}, 3000};
    EXPECT_EQ(map.update(frame({step}, 23)).size(), 5u);
    EXPECT_EQ(map.planes().back().id, 5);
}

TEST(PlaneTracker, MergedStatisticsEqualAFitOfAllPoints)
{
    const auto left = lumis::test::samplePatches({floorPiece(-2, 0)}, 0.005, 0, {}, {}, 31);
    const auto right = lumis::test::samplePatches({floorPiece(0, 2)}, 0.005, 0, {}, {}, 32);
    const std::vector<Plane> a = lumis::detectPlanes(left.cloud), b = lumis::detectPlanes(right.cloud);
    ASSERT_EQ(a.size(), 1u);
    ASSERT_EQ(b.size(), 1u);
    const Plane m = lumis::mergePlanes(a[0], b[0]);
    lumis::PointCloud all = left.cloud;
    all.points.insert(all.points.end(), right.cloud.points.begin(), right.cloud.points.end());
    lumis::PlaneDetectionOptions keep_all;
    keep_all.distance_threshold = 0.05; // every point is an inlier
    const std::vector<Plane> whole = lumis::detectPlanes(all, keep_all);
    ASSERT_EQ(whole.size(), 1u);
    ASSERT_EQ(m.inliers, whole[0].inliers);
    EXPECT_LT(glm::length(m.inlier_mean - whole[0].inlier_mean), 1e-12);
    for (int c = 0; c < 3; ++c) EXPECT_LT(glm::length(m.inlier_covariance[c] - whole[0].inlier_covariance[c]), 1e-12);
    EXPECT_LT(glm::length(m.normal - whole[0].normal), 1e-9);
    EXPECT_NEAR(m.extent.x, whole[0].extent.x, 1e-6);
}

TEST(PlaneTracker, OppositeFacingOrTiltedPlanesDoNotMerge)
{
    lumis::PlaneMap map;
    Plane a = frame({floorPiece(-1, 1)}, 41)[0];
    Plane flipped = a;
    flipped.normal = -a.normal;
    flipped.offset = -a.offset;
    EXPECT_FALSE(map.samePlane(a, flipped));
    const Patch tilted{{0, 0, 0}, {1, 0, 0.17}, {0, 1, 0}, 4000}; // ≈ 9.6° slope
    const std::vector<Plane> t = frame({tilted}, 42);
    ASSERT_EQ(t.size(), 1u);
    EXPECT_EQ(t[0].type, lumis::PlaneType::HorizontalUp);
    EXPECT_FALSE(map.samePlane(a, t[0]));
    EXPECT_TRUE(map.samePlane(a, a));
    map.update({a});
    EXPECT_EQ(map.update(t).size(), 2u);
    EXPECT_EQ(map.update({}).size(), 2u); // an empty frame changes nothing
}

} // namespace
