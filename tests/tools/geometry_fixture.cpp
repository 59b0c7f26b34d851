// Files for the geometry command test (tests/cli/check_geometry_cli.cmake): DIR/room.ply — a
// floor, a wall and a table top sampled with 5 mm noise and outliers; DIR/bunny_truth.ply — the
// Stanford bunny (data/geometry) scaled to 0.3 m; DIR/bunny.xyz — 30k points sampled on it with
// 2 mm noise, without normals. Usage: geometry_fixture DATA_DIR OUT_DIR
#include <lumis/core/geometry/mesh.hpp>
#include <lumis/core/geometry/mesh_compare.hpp>
#include <lumis/core/geometry/point_cloud.hpp>

#include <glm/common.hpp>

#include <algorithm>
#include <cstdio>
#include <random>
#include <string>

int main(int argc, char** argv)
{
    if (argc != 3) {
        std::fprintf(stderr, "usage: geometry_fixture DATA_DIR OUT_DIR\n");
        return 2;
    }
    const std::string data = argv[1], out = argv[2];
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::normal_distribution<double> noise(0.0, 0.005);
    lumis::PointCloud room;
    room.sensor = {0.0, -1.0, 1.5};
    for (int i = 0; i < 12000; ++i) // floor z = 0, 4 × 4 m
        room.points.push_back({4.0 * u(rng) - 2.0, 4.0 * u(rng) - 2.0, noise(rng)});
    for (int i = 0; i < 8000; ++i) // wall y = 2, 4 m wide, 2.5 m high
        room.points.push_back({4.0 * u(rng) - 2.0, 2.0 + noise(rng), 2.5 * u(rng)});
    for (int i = 0; i < 3000; ++i) // table top z = 0.75, 1.2 × 0.8 m
        room.points.push_back({0.6 + 1.2 * u(rng) - 0.6, 0.8 * u(rng) - 0.4, 0.75 + noise(rng)});
    for (int i = 0; i < 2000; ++i) // outliers
        room.points.push_back({4.0 * u(rng) - 2.0, 4.0 * u(rng) - 2.0, 2.5 * u(rng)});
    lumis::writePointCloud(out + "/room.ply", room);

    lumis::Mesh bunny = lumis::readMesh(data + "/geometry/bunny00.off");
    glm::dvec3 lo(1e300), hi(-1e300);
    for (const glm::dvec3& v : bunny.vertices) {
        lo = glm::min(lo, v);
        hi = glm::max(hi, v);
    }
    const glm::dvec3 size = hi - lo;
    const double scale = 0.3 / std::max(size.x, std::max(size.y, size.z));
    for (glm::dvec3& v : bunny.vertices)
        v = (v - 0.5 * (lo + hi)) * scale;
    bunny.normals.clear();
    lumis::writeMesh(out + "/bunny_truth.ply", bunny);
    lumis::PointCloud samples = lumis::samplePointsOnMesh(bunny, 30000, 3);
    std::normal_distribution<double> fine(0.0, 0.002);
    for (glm::dvec3& p : samples.points)
        p += glm::dvec3(fine(rng), fine(rng), fine(rng));
    samples.normals.clear();
    lumis::writePointCloud(out + "/bunny.xyz", samples);
    return 0;
}
