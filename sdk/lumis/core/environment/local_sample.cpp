// Local samples: project the object's box with the pinhole model (clipping its edges against the
// near plane), grow the 2D bounding rect, cut that region of the AR frame and resize it.
#include <lumis/core/environment/local_sample.hpp>

#include <lumis/core/error.hpp>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

namespace lumis {
namespace {

bool finite(const glm::dvec3& v)
{
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

bool finite(const glm::dmat3& m)
{
    return finite(m[0]) && finite(m[1]) && finite(m[2]);
}

void validate(const cv::Mat& frame, const PinholeCamera& camera, const Aabb& object,
              const LocalSampleOptions& options)
{
    const std::string where = "sampleAroundObject: ";
    if (frame.empty())
        throw Error(where + "the AR frame is empty");
    if (!(std::isfinite(camera.fx) && std::isfinite(camera.fy) && std::isfinite(camera.cx) &&
          std::isfinite(camera.cy) && std::isfinite(camera.near) && finite(camera.rotation) &&
          finite(camera.translation)))
        throw Error(where + "the camera has a non-finite parameter (intrinsics, near, rotation or translation)");
    if (camera.fx <= 0 || camera.fy <= 0)
        throw Error(where + "the camera's focal lengths must be positive (fx " + std::to_string(camera.fx) +
                    ", fy " + std::to_string(camera.fy) + ")");
    if (camera.near <= 0)
        throw Error(where + "the camera's near distance must be positive (got " + std::to_string(camera.near) + ")");
    if (frame.cols != camera.width || frame.rows != camera.height)
        throw Error(where + "the frame is " + std::to_string(frame.cols) + "x" + std::to_string(frame.rows) +
                    " but the camera is " + std::to_string(camera.width) + "x" + std::to_string(camera.height));
    if (options.size <= 0)
        throw Error(where + "the sample size must be positive (got " + std::to_string(options.size) + ")");
    if (!(std::isfinite(options.margin) && options.margin >= 0))
        throw Error(where + "the margin must be finite and non-negative (got " + std::to_string(options.margin) + ")");
    if (!(std::isfinite(options.below) && options.below >= 0))
        throw Error(where + "'below' must be finite and non-negative (got " + std::to_string(options.below) + ")");
    if (!finite(object.min) || !finite(object.max))
        throw Error(where + "the object's box has a non-finite coordinate");
    if (object.min.x > object.max.x || object.min.y > object.max.y || object.min.z > object.max.z)
        throw Error(where + "the object's box has min > max on some axis");
}

// Continuous pixel coordinates (OpenCV: pixel (c, r) is centred at (c, r)).
struct Bounds {
    static constexpr double inf = std::numeric_limits<double>::infinity();
    double x0 = inf, y0 = inf, x1 = -inf, y1 = -inf;
    bool empty() const { return x0 > x1; }
    void add(double x, double y)
    {
        x0 = std::min(x0, x);
        y0 = std::min(y0, y);
        x1 = std::max(x1, x);
        y1 = std::max(y1, y);
    }
};

// Projects the box's corners in front of the near plane and the points where its edges cross it.
Bounds projectBox(const PinholeCamera& camera, const Aabb& box)
{
    std::array<glm::dvec3, 8> corners;
    for (int i = 0; i < 8; ++i) {
        const glm::dvec3 world{(i & 1) ? box.max.x : box.min.x, (i & 2) ? box.max.y : box.min.y,
                               (i & 4) ? box.max.z : box.min.z};
        corners[static_cast<std::size_t>(i)] = camera.rotation * world + camera.translation;
    }
    Bounds bounds;
    const auto project = [&](const glm::dvec3& p) {
        bounds.add(camera.fx * p.x / p.z + camera.cx, camera.fy * p.y / p.z + camera.cy);
    };
    for (const glm::dvec3& c : corners)
        if (c.z > camera.near)
            project(c);
    // The 12 edges join corners whose indices differ in exactly one bit.
    for (int a = 0; a < 8; ++a)
        for (int bit = 1; bit < 8; bit <<= 1) {
            const int b = a | bit;
            if (b == a)
                continue;
            const glm::dvec3& p = corners[static_cast<std::size_t>(a)];
            const glm::dvec3& q = corners[static_cast<std::size_t>(b)];
            if ((p.z > camera.near) == (q.z > camera.near))
                continue; // both in front (already projected) or both behind
            const double s = (camera.near - p.z) / (q.z - p.z); // q.z != p.z here
            glm::dvec3 hit = p + s * (q - p);
            hit.z = camera.near; // exact, whatever the rounding of s
            project(hit);
        }
    return bounds;
}

// The pixels [first, last] whose squares hold [lo, hi], clamped to [0, n); empty when last < first.
// Clamping in double first keeps the int conversion safe for points near the near plane.
std::pair<int, int> pixelSpan(double lo, double hi, int n)
{
    const double limit = static_cast<double>(n);
    const double first = std::floor(std::clamp(lo + 0.5, -1.0, limit + 1.0));
    const double last = std::floor(std::clamp(hi + 0.5, -1.0, limit + 1.0));
    return {std::max(0, static_cast<int>(first)), std::min(n - 1, static_cast<int>(last))};
}

cv::Rect toRect(const Bounds& b, int width, int height)
{
    const auto [c0, c1] = pixelSpan(b.x0, b.x1, width);
    const auto [r0, r1] = pixelSpan(b.y0, b.y1, height);
    if (c1 < c0 || r1 < r0)
        return {};
    return {c0, r0, c1 - c0 + 1, r1 - r0 + 1};
}

double rotationAngleDeg(const glm::dmat3& now, const glm::dmat3& before)
{
    const glm::dmat3 delta = now * glm::transpose(before);
    const double c = std::clamp((delta[0][0] + delta[1][1] + delta[2][2] - 1.0) / 2.0, -1.0, 1.0);
    return std::acos(c) * 180.0 / 3.14159265358979323846;
}

glm::dvec3 cameraCentre(const PinholeCamera& camera)
{
    return -(glm::transpose(camera.rotation) * camera.translation);
}

double maxCornerShift(const Aabb& a, const Aabb& b)
{
    // Every corner takes its coordinates from min or max, so the largest corner shift is
    // reached by picking, per axis, the larger of the two shifts.
    const glm::dvec3 d0 = glm::abs(a.min - b.min), d1 = glm::abs(a.max - b.max);
    return glm::length(glm::max(d0, d1));
}

bool sameIntrinsics(const PinholeCamera& a, const PinholeCamera& b)
{
    return a.fx == b.fx && a.fy == b.fy && a.cx == b.cx && a.cy == b.cy && a.width == b.width &&
           a.height == b.height && a.near == b.near;
}

} // namespace

std::optional<LocalSample> sampleAroundObject(const cv::Mat& frame, const PinholeCamera& camera,
                                              const Aabb& object, const LocalSampleOptions& options)
{
    validate(frame, camera, object, options);
    Bounds box = projectBox(camera, object);
    if (box.empty())
        return std::nullopt; // behind the camera
    // The object itself must be in the frame: the margin alone does not make it visible.
    if (toRect(box, camera.width, camera.height).empty())
        return std::nullopt;

    const double w = box.x1 - box.x0, h = box.y1 - box.y0;
    box.x0 -= options.margin * w;
    box.x1 += options.margin * w;
    box.y0 -= options.margin * h;
    box.y1 += options.margin * h + options.below * h;
    LocalSample sample;
    sample.region = toRect(box, camera.width, camera.height);

    const int size = options.size;
    const bool shrinking = sample.region.width >= size && sample.region.height >= size;
    cv::resize(frame(sample.region), sample.texture, cv::Size(size, size), 0, 0,
               shrinking ? cv::INTER_AREA : cv::INTER_LINEAR);
    return sample;
}

const LocalSample* LocalSampler::update(int object_id, long long frame_index, const cv::Mat& frame,
                                        const PinholeCamera& camera, const Aabb& object)
{
    State& state = objects_[object_id];
    if (state.sample) {
        validate(frame, camera, object, options_.sample); // same errors whether or not we cut
        const bool due = frame_index - state.frame >= options_.interval || frame_index < state.frame;
        const bool moved = maxCornerShift(object, state.box) > options_.move_threshold ||
                           glm::length(cameraCentre(camera) - cameraCentre(state.camera)) > options_.move_threshold;
        const bool turned = rotationAngleDeg(camera.rotation, state.camera.rotation) > options_.turn_threshold_deg;
        if (!due && !moved && !turned && sameIntrinsics(camera, state.camera))
            return &*state.sample;
    }
    state.sample = sampleAroundObject(frame, camera, object, options_.sample);
    state.frame = frame_index;
    state.box = object;
    state.camera = camera;
    if (!state.sample)
        return nullptr; // out of view: tried again on every frame until it comes back
    ++samples_taken_;
    return &*state.sample;
}

} // namespace lumis
