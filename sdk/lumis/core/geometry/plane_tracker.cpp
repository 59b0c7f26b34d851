// Plane map: greedy matching of each frame plane to the closest known plane that passes the
// angle / offset / polygon-gap test, then a pass that merges known planes which now pass it
// (a frame that bridges two pieces of one floor joins them). Polygon gap in the first plane's
// coordinates: 0 when the convex polygons intersect, else the smallest vertex–edge distance.
#include <lumis/core/geometry/plane_tracker.hpp>

#include <glm/geometric.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace lumis {
namespace {

double segmentDistance(const cv::Point2f& p, const cv::Point2f& a, const cv::Point2f& b)
{
    const glm::dvec2 ap(p.x - a.x, p.y - a.y), ab(b.x - a.x, b.y - a.y);
    const double len2 = glm::dot(ab, ab);
    const double t = len2 > 0.0 ? std::clamp(glm::dot(ap, ab) / len2, 0.0, 1.0) : 0.0;
    return glm::length(ap - t * ab);
}

// Smallest distance from any vertex of `from` to the boundary of `to`.
double vertexToEdges(const std::vector<cv::Point2f>& from, const std::vector<cv::Point2f>& to)
{
    double best = std::numeric_limits<double>::infinity();
    for (const cv::Point2f& p : from)
        for (std::size_t i = 0; i < to.size(); ++i)
            best = std::min(best, segmentDistance(p, to[i], to[(i + 1) % to.size()]));
    return best;
}

double polygonGap(const std::vector<cv::Point2f>& a, const std::vector<cv::Point2f>& b)
{
    if (a.empty() || b.empty()) return std::numeric_limits<double>::infinity();
    if (a.size() >= 3 && b.size() >= 3) {
        std::vector<cv::Point2f> overlap;
        if (cv::intersectConvexConvex(a, b, overlap, true) > 0.0f) return 0.0;
        if (cv::pointPolygonTest(b, a[0], false) >= 0 || cv::pointPolygonTest(a, b[0], false) >= 0) return 0.0;
    }
    return std::min(vertexToEdges(a, b), vertexToEdges(b, a));
}

std::vector<cv::Point2f> inPlane(const Plane& frame, const std::vector<glm::dvec3>& world)
{
    std::vector<cv::Point2f> out;
    const glm::dvec3 x = frame.orientation[0], y = frame.orientation[1];
    for (const glm::dvec3& p : world) {
        const glm::dvec3 q = p - frame.centre;
        out.emplace_back(static_cast<float>(glm::dot(q, x)), static_cast<float>(glm::dot(q, y)));
    }
    return out;
}

double offsetDistance(const Plane& a, const Plane& b)
{
    return std::max(std::abs(glm::dot(a.normal, b.centre) - a.offset), std::abs(glm::dot(b.normal, a.centre) - b.offset));
}

} // namespace

Plane mergePlanes(const Plane& a, const Plane& b, double angle_tolerance_deg)
{
    const double na = std::max(a.inliers, 1), nb = std::max(b.inliers, 1), n = na + nb;
    const glm::dvec3 mean = (na * a.inlier_mean + nb * b.inlier_mean) / n;
    const glm::dvec3 da = a.inlier_mean - mean, db = b.inlier_mean - mean;
    const glm::dmat3 cov = (na * (a.inlier_covariance + glm::outerProduct(da, da)) +
                            nb * (b.inlier_covariance + glm::outerProduct(db, db))) / n;
    std::vector<glm::dvec3> hull = a.polygon_world;
    hull.insert(hull.end(), b.polygon_world.begin(), b.polygon_world.end());
    const long long total = static_cast<long long>(a.inliers) + b.inliers;
    const int inliers = static_cast<int>(std::min<long long>(total, std::numeric_limits<int>::max()));
    Plane merged = planeFromStatistics(mean, cov, inliers, a.normal, hull, angle_tolerance_deg);
    merged.role = a.inliers >= b.inliers ? a.role : b.role; // the better-seen observation's role
    return merged;
}

bool PlaneMap::samePlane(const Plane& a, const Plane& b) const
{
    const double cos_max = std::cos(options_.max_angle_deg * std::numbers::pi / 180.0);
    if (glm::dot(a.normal, b.normal) < cos_max) return false;
    if (offsetDistance(a, b) > options_.max_offset) return false;
    return polygonGap(inPlane(a, a.polygon_world), inPlane(a, b.polygon_world)) <= options_.max_gap;
}

const std::vector<TrackedPlane>& PlaneMap::update(const std::vector<Plane>& frame_planes)
{
    ++frame_;
    for (const Plane& f : frame_planes) {
        TrackedPlane* best = nullptr;
        double best_score = std::numeric_limits<double>::infinity();
        for (TrackedPlane& t : planes_) {
            if (!samePlane(t.plane, f)) continue;
            const double score = offsetDistance(t.plane, f) +
                                 polygonGap(inPlane(t.plane, t.plane.polygon_world), inPlane(t.plane, f.polygon_world));
            if (score < best_score) best_score = score, best = &t;
        }
        if (best) {
            best->plane = mergePlanes(best->plane, f, options_.angle_tolerance_deg);
            ++best->observations;
            best->last_frame = frame_;
        } else {
            planes_.push_back({next_id_++, 1, frame_, f});
        }
    }
    // Known planes that grew into each other become one (the older id survives).
    for (bool merged = true; merged;) {
        merged = false;
        for (std::size_t i = 0; i < planes_.size() && !merged; ++i)
            for (std::size_t j = i + 1; j < planes_.size() && !merged; ++j)
                if (samePlane(planes_[i].plane, planes_[j].plane)) {
                    planes_[i].plane = mergePlanes(planes_[i].plane, planes_[j].plane, options_.angle_tolerance_deg);
                    planes_[i].observations += planes_[j].observations;
                    planes_[i].last_frame = std::max(planes_[i].last_frame, planes_[j].last_frame);
                    planes_.erase(planes_.begin() + static_cast<std::ptrdiff_t>(j));
                    merged = true;
                }
    }
    return planes_;
}

} // namespace lumis
