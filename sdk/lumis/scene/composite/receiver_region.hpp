#pragma once
// Where on screen the virtual objects can change the real floor (the one-pass composite draws the
// receivers only there, behind a scissor; everywhere else the frame is the camera's, exactly).
// On the floor plane it is the box around, for each occluder sphere: its ambient-occlusion disc,
// out to where its form factor (r/D)²·cosθ falls below kOcclusionCutoff, and its shadow from each
// shadowing light (a point light's perspective shadow or a direction's, widened by the sphere
// and the light's penumbra). Beyond the box the composite differs from drawing the whole floor by
// less than kOcclusionCutoff of the ambient share (the shadows are wholly inside).
#include <lumis/scene/composite/occluder_spheres.hpp>

#include <glm/vec3.hpp>
#include <osg/Matrixd>

#include <optional>
#include <vector>

namespace lumis {

inline constexpr double kOcclusionCutoff = 0.01;

struct RegionLight {
    bool positioned = false;
    glm::dvec3 position{0.0};           // positioned
    glm::dvec3 direction{0.0, 0.0, 1.0}; // towards the light (directional)
    double angular_radius_rad = 0.0;
};

struct ScreenRect {
    int x = 0, y = 0, width = 0, height = 0; // GL window coordinates: origin bottom left
};

// The screen rectangle (clamped to the viewport) of the floor z = floor_z that the spheres can
// change under `lights`, seen through view·projection (OSG row vectors); nullopt when it cannot
// be bounded (a corner behind the camera, a light at or below a sphere's top): draw everything.
// An empty rectangle (width 0) when there are no spheres.
std::optional<ScreenRect> receiverRegion(const std::vector<OccluderSphere>& spheres, const std::vector<RegionLight>& lights,
                                         double floor_z, double floor_half_size, const osg::Matrixd& view_projection,
                                         int width, int height);

} // namespace lumis
