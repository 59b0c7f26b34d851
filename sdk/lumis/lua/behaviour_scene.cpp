#include <lumis/lua/behaviour_scene.hpp>

#include <lumis/core/capture/file_sources.hpp>
#include <lumis/core/geometry/plane_detection.hpp>
#include <lumis/core/geometry/point_cloud.hpp>
#include <lumis/core/pipeline/frame_pipeline.hpp>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include <cmath>

namespace lumis {
namespace {

TrackedPlane catcherPlane(const SceneSettings& s)
{
    TrackedPlane floor;
    floor.id = 1;
    floor.observations = 1;
    Plane& p = floor.plane;
    const double h = s.catcher_size / 2;
    p.normal = {0, 0, 1};
    p.offset = s.catcher_z;
    p.centre = {0, 0, s.catcher_z};
    p.extent = {s.catcher_size, s.catcher_size};
    p.polygon = {{-h, -h}, {h, -h}, {h, h}, {-h, h}};
    for (const glm::dvec2& q : p.polygon)
        p.polygon_world.push_back({q.x, q.y, s.catcher_z});
    p.type = PlaneType::HorizontalUp;
    p.role = PlaneRole::Floor;
    return floor;
}

bool sameAsFloor(const Plane& plane, const Plane& floor)
{
    return std::abs(glm::dot(plane.normal, floor.normal)) > std::cos(glm::radians(5.0)) &&
           std::abs(std::abs(plane.offset) - std::abs(floor.offset)) < 0.05;
}

} // namespace

std::vector<TrackedPlane> scenePlanes(const SceneDocument& document, const Mesh* real_mesh)
{
    std::vector<TrackedPlane> planes{catcherPlane(document.settings())};
    if (!real_mesh || real_mesh->vertices.empty())
        return planes;
    PointCloud cloud;
    cloud.points = real_mesh->vertices;
    cloud.sensor_known = false; // a mesh has no sensor: roles come from heights
    int next_id = 2;
    for (Plane& plane : detectPlanes(cloud)) {
        if (sameAsFloor(plane, planes.front().plane))
            continue;
        TrackedPlane tracked;
        tracked.id = next_id++;
        tracked.observations = 1;
        tracked.plane = std::move(plane);
        planes.push_back(std::move(tracked));
    }
    return planes;
}

std::optional<Mesh> readSceneMesh(const SceneDocument& document)
{
    const std::string& mesh = document.settings().real_mesh;
    if (mesh.empty())
        return std::nullopt;
    return readMesh(document.resolvePath(mesh));
}

std::optional<LightEstimate> stillEstimate(const SceneDocument& document)
{
    const SceneSettings& s = document.settings();
    if (s.panorama.empty())
        return std::nullopt;
    const Frame panorama = readImageFrame(document.resolvePath(s.panorama));
    FramePipeline pipeline(FramePipelineOptions::stillFrame(s.camera));
    PipelineDemand demand;
    demand.lights = demand.ambient_sh = true;
    return pipeline.process(&panorama, nullptr, demand).estimate;
}

} // namespace lumis
