// `lumis planes CLOUD`: the planes of a point cloud (floors, walls, tables) as a table or JSON
// (docs/geometry.md).
#include "command.hpp"
#include "elapsed.hpp"
#include "json_output.hpp"

#include <lumis/core/geometry/plane_detection.hpp>
#include <lumis/core/geometry/point_cloud.hpp>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>
#include <string>

namespace lumis::cli {
namespace {

struct PlanesArguments {
    std::string path;
    bool json = false;
    PlaneDetectionOptions options;
};

const char* typeName(PlaneType t)
{
    switch (t) {
    case PlaneType::HorizontalUp: return "horizontal_up";
    case PlaneType::HorizontalDown: return "horizontal_down";
    case PlaneType::Vertical: return "vertical";
    case PlaneType::Other: return "other";
    }
    return "?";
}

const char* roleName(PlaneRole r)
{
    switch (r) {
    case PlaneRole::Floor: return "floor";
    case PlaneRole::Ceiling: return "ceiling";
    case PlaneRole::Table: return "table";
    case PlaneRole::Wall: return "wall";
    case PlaneRole::Other: return "other";
    }
    return "?";
}

nlohmann::json vec(const glm::dvec3& v) { return {v.x, v.y, v.z}; }

int runPlanes(const PlanesArguments& a)
{
    PointCloudReport report;
    const PointCloud cloud = readPointCloud(a.path, &report);
    const auto start = std::chrono::steady_clock::now();
    const std::vector<Plane> planes = detectPlanes(cloud, a.options);
    const double ms = msSince(start);
    if (a.json) {
        nlohmann::json list = nlohmann::json::array();
        for (const Plane& p : planes) {
            nlohmann::json polygon = nlohmann::json::array();
            for (const glm::dvec3& v : p.polygon_world)
                polygon.push_back(vec(v));
            list.push_back({{"type", typeName(p.type)}, {"role", roleName(p.role)}, {"normal", vec(p.normal)}, {"offset", p.offset}, {"centre", vec(p.centre)},
                            {"extent", {p.extent.x, p.extent.y}}, {"inliers", p.inliers}, {"rms_distance", p.rms_distance},
                            {"polygon", polygon}});
        }
        std::cout << dumpFiniteJson({{"cloud", a.path}, {"points", cloud.size()}, {"skipped_nonfinite", report.skipped_nonfinite},
                                     {"skipped_out_of_range", report.skipped_out_of_range}, {"sensor_known", cloud.sensor_known},
                                     {"planes", list}, {"time_ms", ms}},
                                    2, "lumis planes --json")
                  << '\n';
        return 0;
    }
    std::printf("%s: %zu points (%lld non-finite, %lld beyond ±1e9 m skipped), %zu plane(s) in %.1f ms\n",
                a.path.c_str(), cloud.size(), report.skipped_nonfinite, report.skipped_out_of_range, planes.size(), ms);
    if (!cloud.sensor_known)
        std::printf("  no sensor position in the file: roles come from heights (docs/geometry.md); a 'sensor x y z' "
                    "comment lets normals face the sensor\n");
    int n = 0;
    for (const Plane& p : planes)
        std::printf("  %-2d %-7s %-15s normal (%.3f, %.3f, %.3f)  offset %8.4f m  centre (%.3f, %.3f, %.3f)  extent %.2f × %.2f m  "
                    "%d inliers, rms %.1f mm\n",
                    ++n, roleName(p.role), typeName(p.type), p.normal.x, p.normal.y, p.normal.z, p.offset, p.centre.x, p.centre.y, p.centre.z,
                    p.extent.x, p.extent.y, p.inliers, 1000.0 * p.rms_distance);
    return 0;
}

} // namespace

RunCommand declarePlanes(CommandOptions& o)
{
    auto a = std::make_shared<PlanesArguments>();
    o.positional("CLOUD", a->path, "a point cloud (.ply or .xyz, metres, Z up)");
    o.value("--threshold", "M", "inlier distance, metres (default 0.02)", readPositive(a->options.distance_threshold, "distance in metres"));
    o.value("--max-planes", "N", "at most N planes (default 8)",
            readWhole(a->options.max_planes, 1, std::numeric_limits<int>::max(), "needs a count >= 1"));
    o.flag("--json", a->json, "print JSON instead of a table");
    return [a] { return runPlanes(*a); };
}

} // namespace lumis::cli
