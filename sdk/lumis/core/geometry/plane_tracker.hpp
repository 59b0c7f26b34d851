#pragma once
// The planes of the real scene across frames: a plane seen again (same facing, same offset,
// touching or overlapping polygon) is merged into the one already known, which keeps its id.
// Merging refits the plane from the accumulated inlier statistics (a least-squares plane of all
// observations, weighted by inlier counts) and takes the convex hull of both polygons.
#include <lumis/core/geometry/plane_detection.hpp>

#include <vector>

namespace lumis {

struct PlaneTrackerOptions {
    double max_angle_deg = 5.0;        // normals closer than this may be the same plane
    double max_offset = 0.05;          // metres: each centre's distance to the other plane
    double max_gap = 0.10;             // metres: the polygons overlap or are closer than this
    double angle_tolerance_deg = 10.0; // classification of merged planes (as in detection)
};

struct TrackedPlane {
    int id = 0;            // stable while the plane is known; never reused
    int observations = 0;  // frame planes merged into it
    long long last_frame = 0; // the update() call (counted from 1) that last saw it
    Plane plane;
};

class PlaneMap {
public:
    explicit PlaneMap(PlaneTrackerOptions options = {}) : options_(options) {}

    // Merges one frame's planes into the map and returns all known planes (oldest id first).
    const std::vector<TrackedPlane>& update(const std::vector<Plane>& frame_planes);
    const std::vector<TrackedPlane>& planes() const { return planes_; }
    void clear() { planes_.clear(); }

    // Whether two planes pass the options' test for being one (exposed for tests and tools).
    bool samePlane(const Plane& a, const Plane& b) const;

private:
    PlaneTrackerOptions options_;
    std::vector<TrackedPlane> planes_;
    int next_id_ = 1;
    long long frame_ = 0;
};

// Merges two observations of one plane (statistics weighted by inliers, hull of both polygons);
// the result faces like `a`.
Plane mergePlanes(const Plane& a, const Plane& b, double angle_tolerance_deg = 10.0);

} // namespace lumis
