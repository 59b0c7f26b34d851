#include <lumis/core/tracking/marker_tracker.hpp>

#include <lumis/core/error.hpp>

#include <glm/matrix.hpp>
#include <opencv2/aruco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace lumis {

static_assert(static_cast<int>(MarkerDictionary::Aruco4x4_50) == cv::aruco::DICT_4X4_50);
static_assert(static_cast<int>(MarkerDictionary::Aruco6x6_1000) == cv::aruco::DICT_6X6_1000);
static_assert(static_cast<int>(MarkerDictionary::ArucoOriginal) == cv::aruco::DICT_ARUCO_ORIGINAL);
static_assert(static_cast<int>(MarkerDictionary::AprilTag36h11) == cv::aruco::DICT_APRILTAG_36h11);

namespace {

glm::dquat toQuat(const cv::Matx33d& r)
{
    glm::dmat3 m;
    for (int row = 0; row < 3; ++row)
        for (int col = 0; col < 3; ++col)
            m[col][row] = r(row, col); // glm is column-major
    return glm::normalize(glm::quat_cast(m));
}

struct Candidate {
    RigidPose pose;
    double error_px = 0;
};

// One pixel row (or column) across a marker edge: its samples are values[first, first + n).
struct EdgeRow {
    int r, k_end, n;
    double predicted, dark, bright;
    std::size_t first;
};

// Points on one outer edge of the black square (from corner a to corner b; `outward` points to the
// white paper), one per pixel row (or column) crossing it, away from the corners. Each point comes
// from the area under that row's profile: for a straight edge in an area-sampled (and blurred)
// image, the pixels' bright fractions add up to the distance from the edge to the window's end,
// exactly, whatever the edge's angle and sub-pixel phase (a 50 % crossing or cornerSubPix on an L
// corner are biased by up to ~0.1–0.5 px). The dark and bright levels are straight-line fits along
// the edge: per-row levels would be noisy, one level per edge biased by uneven light.
// Returns false for an edge without contrast or out of view.
bool edgePoints(const cv::Mat& gray, cv::Point2d a, cv::Point2d b, cv::Point2d outward, double cell_px,
                std::vector<EdgeRow>& rows, std::vector<float>& values, std::vector<cv::Point2d>& points)
{
    const bool along_x = std::abs(outward.x) >= std::abs(outward.y); // cross the edge along rows
    const auto cross = [&](cv::Point2d p) { return along_x ? p.x : p.y; };
    const auto line = [&](cv::Point2d p) { return along_x ? p.y : p.x; };
    if (std::abs(line(b) - line(a)) < 4.0)
        return false;
    const double oc = along_x ? outward.x : outward.y;
    const int dir = oc > 0 ? 1 : -1;
    // Half a cell inwards stays on the black border, half a cell outwards on the paper.
    const double half = std::clamp(0.5 * cell_px, 1.5, 6.0) / std::abs(oc);
    const double slope = (cross(b) - cross(a)) / (line(b) - line(a));
    const double l0 = line(a) + 0.15 * (line(b) - line(a)), l1 = line(a) + 0.85 * (line(b) - line(a));
    const int lines = along_x ? gray.rows : gray.cols, crossings = along_x ? gray.cols : gray.rows;

    rows.clear();
    values.clear();
    for (int r = static_cast<int>(std::ceil(std::min(l0, l1))); r <= static_cast<int>(std::floor(std::max(l0, l1))); ++r) {
        const double predicted = cross(a) + (r - line(a)) * slope;
        const int k0 = static_cast<int>(std::lround(predicted - dir * half));
        const int k1 = static_cast<int>(std::lround(predicted + dir * half));
        if (r < 0 || r >= lines || std::min(k0, k1) < 0 || std::max(k0, k1) >= crossings)
            continue;
        const int n = std::abs(k1 - k0) + 1;
        const std::size_t first = values.size();
        for (int i = 0, k = k0; i < n; ++i, k += dir)
            values.push_back(along_x ? gray.at<uchar>(r, k) : gray.at<uchar>(k, r));
        const auto v = [&](int i) { return static_cast<double>(values[first + static_cast<std::size_t>(i)]); };
        rows.push_back({r, k1, n, predicted, 0.5 * (v(0) + v(1)), 0.5 * (v(n - 1) + v(n - 2)), first});
    }
    if (rows.size() < 4)
        return false;
    // Least-squares lines dark(r), bright(r); a slope is used only where it is significant (over
    // 3 standard errors): fitting one to a uniform edge would double the level noise at its ends.
    double r_mean = 0, dark_mean = 0, bright_mean = 0;
    for (const EdgeRow& row : rows)
        r_mean += row.r, dark_mean += row.dark, bright_mean += row.bright;
    const auto count = static_cast<double>(rows.size());
    r_mean /= count, dark_mean /= count, bright_mean /= count;
    double srr = 0, srd = 0, srb = 0;
    for (const EdgeRow& row : rows) {
        const double dr = row.r - r_mean;
        srr += dr * dr, srd += dr * (row.dark - dark_mean), srb += dr * (row.bright - bright_mean);
    }
    const auto significantSlope = [&](double sxy, auto level, double mean) {
        const double fitted = sxy / srr;
        double residual = 0;
        for (const EdgeRow& row : rows) {
            const double e = level(row) - mean - fitted * (row.r - r_mean);
            residual += e * e;
        }
        const double standard_error = std::sqrt(residual / (count - 2) / srr);
        return std::abs(fitted) > 3 * standard_error ? fitted : 0.0;
    };
    const double dark_slope = significantSlope(srd, [](const EdgeRow& row) { return row.dark; }, dark_mean);
    const double bright_slope = significantSlope(srb, [](const EdgeRow& row) { return row.bright; }, bright_mean);
    if (bright_mean - dark_mean < 10.0)
        return false;
    points.clear();
    for (const EdgeRow& row : rows) {
        const double dark = dark_mean + dark_slope * (row.r - r_mean);
        const double contrast = bright_mean + bright_slope * (row.r - r_mean) - dark;
        if (contrast < 10.0)
            continue;
        double fraction = 0;
        for (int i = 0; i < row.n; ++i)
            fraction += (values[row.first + static_cast<std::size_t>(i)] - dark) / contrast;
        const double edge = row.k_end + 0.5 * dir - dir * fraction;
        if (std::abs(edge - row.predicted) <= half)
            points.push_back(along_x ? cv::Point2d(edge, row.r) : cv::Point2d(row.r, edge));
    }
    return points.size() >= 4;
}

} // namespace

glm::dvec3 TrackingResult::cameraCentre() const
{
    return -(glm::transpose(glm::mat3_cast(smoothed_pose.rotation)) * smoothed_pose.translation);
}

struct MarkerTracker::Impl {
    CameraIntrinsics intrinsics;
    MarkerTrackerOptions options;
    PoseFilter filter;
    cv::Ptr<cv::aruco::Dictionary> dictionary;
    cv::Ptr<cv::aruco::DetectorParameters> parameters;
    cv::Mat camera_matrix, distortion;
    std::vector<cv::Point3d> object_points; // the black square's corners in IPPE_SQUARE's order

    // Per-frame buffers, reused.
    cv::Mat gray;
    std::vector<std::vector<cv::Point2f>> corners, rejected;
    std::vector<int> ids;
    std::vector<cv::Point2d> image_points, edge, undistorted;
    std::vector<float> profile;
    std::vector<EdgeRow> edge_rows;
    std::vector<cv::Mat> rvecs, tvecs;
    std::vector<cv::Point2d> projected;
    std::vector<cv::Point3d> rays;

    double cells = 6;              // across the marker, border included
    TrackingResult last;           // the last result returned
    bool have_measurement = false; // last.raw_pose is a measurement that can break a flip tie

    Impl(const CameraIntrinsics& in, const MarkerTrackerOptions& opt) : intrinsics(in), options(opt), filter(opt.smoothing) {}

    enum class Refinement { Refined, Unusable, Inconsistent };
    const cv::Mat& toGray(const cv::Mat& frame);
    int selectMarker() const;
    void undistort(std::vector<cv::Point2d>& points);
    Refinement refineCorners(const cv::Mat& image, const std::vector<cv::Point2f>& detected);
    bool measure(const cv::Mat& image, int index, Candidate& out);
    void reportCorners(TrackingResult& r);
};

// Frame pixels → pixels of the distortion-free pinhole camera with the same K.
void MarkerTracker::Impl::undistort(std::vector<cv::Point2d>& points)
{
    if (intrinsics.distortion.empty() || points.empty())
        return;
    cv::undistortPoints(points, undistorted, camera_matrix, distortion, cv::noArray(), camera_matrix);
    points.swap(undistorted);
}

// image_points ← the four corners where the fitted outer edges meet, in undistorted pixels.
// Unusable: an edge without contrast (ArUco's corners are used instead); Inconsistent: the edges
// are not where ArUco's corners put them (its quad is off: the detection is dropped).
MarkerTracker::Impl::Refinement MarkerTracker::Impl::refineCorners(const cv::Mat& image,
                                                                   const std::vector<cv::Point2f>& detected)
{
    cv::Point2d centre(0, 0);
    for (const cv::Point2f& p : detected)
        centre += 0.25 * cv::Point2d(p.x, p.y);
    std::array<cv::Vec3d, 4> lines; // a x + b y + c = 0
    for (int e = 0; e < 4; ++e) {
        const auto at = [&](int i) { const cv::Point2f p = detected[static_cast<std::size_t>(i % 4)]; return cv::Point2d(p.x, p.y); };
        const cv::Point2d a = at(e), b = at(e + 1);
        const cv::Point2d d = (b - a) / std::max(cv::norm(b - a), 1e-9);
        cv::Point2d outward(-d.y, d.x);
        if (outward.dot(centre - 0.5 * (a + b)) > 0)
            outward = -outward;
        // The cell size across this edge: the neighbouring edges' lengths over the cell count.
        const double cell = std::min(cv::norm(at(e + 3) - a), cv::norm(at(e + 2) - b)) / cells;
        if (!edgePoints(image, a, b, outward, cell, edge_rows, profile, edge))
            return Refinement::Unusable;
        undistort(edge);
        cv::Vec4d l; // (vx, vy, x0, y0)
        cv::fitLine(edge, l, cv::DIST_HUBER, 0, 0.01, 0.01);
        lines[static_cast<std::size_t>(e)] = cv::Vec3d(-l[1], l[0], l[1] * l[2] - l[0] * l[3]);
    }
    image_points.clear();
    for (const cv::Point2f& p : detected)
        image_points.emplace_back(p.x, p.y);
    undistort(image_points);
    for (std::size_t i = 0; i < 4; ++i) { // corner i joins edge i − 1 and edge i
        const cv::Vec3d h = lines[(i + 3) % 4].cross(lines[i]);
        if (std::abs(h[2]) < 1e-12)
            return Refinement::Unusable;
        const cv::Point2d corner(h[0] / h[2], h[1] / h[2]);
        if (cv::norm(corner - image_points[i]) > 2.0)
            return Refinement::Inconsistent;
        image_points[i] = corner;
    }
    return Refinement::Refined;
}

const cv::Mat& MarkerTracker::Impl::toGray(const cv::Mat& frame)
{
    if (frame.empty())
        throw Error("MarkerTracker::update: the frame is empty");
    if (frame.cols != intrinsics.width || frame.rows != intrinsics.height)
        throw Error("MarkerTracker::update: the frame is " + std::to_string(frame.cols) + "x" +
                    std::to_string(frame.rows) + " but the intrinsics are for " + std::to_string(intrinsics.width) +
                    "x" + std::to_string(intrinsics.height) + " (use CameraIntrinsics::scaledTo)");
    switch (frame.type()) {
    case CV_8UC1: return frame;
    case CV_8UC3: cv::cvtColor(frame, gray, cv::COLOR_RGB2GRAY); return gray;
    case CV_8UC4: cv::cvtColor(frame, gray, cv::COLOR_RGBA2GRAY); return gray;
    default:
        throw Error("MarkerTracker::update: the frame must be 8-bit gray, RGB or RGBA (CV_8UC1/3/4), got type " +
                    std::to_string(frame.type()) + " with " + std::to_string(frame.channels()) + " channels");
    }
}

// The detection to follow: the requested id; or (marker_id = −1) the one already followed, else
// the lowest id. Among several detections of one id the largest wins (the most accurate pose).
int MarkerTracker::Impl::selectMarker() const
{
    int wanted = options.marker_id;
    if (wanted < 0) {
        for (int id : ids)
            if (id == last.marker_id)
                wanted = id;
        if (wanted < 0)
            for (int id : ids)
                if (wanted < 0 || id < wanted)
                    wanted = id;
    }
    int best = -1;
    double best_perimeter = 0;
    for (std::size_t i = 0; i < ids.size(); ++i) {
        if (ids[i] != wanted)
            continue;
        const double perimeter = cv::arcLength(corners[i], true);
        if (best < 0 || perimeter > best_perimeter) {
            best = static_cast<int>(i);
            best_perimeter = perimeter;
        }
    }
    return best;
}

// Both IPPE_SQUARE solutions, each polished by Levenberg–Marquardt (IPPE is a closed form, not the
// least-squares pose: up to ~0.4° off at near-frontal views), then the flip decision. False when no
// pose fits the corners well enough (a misdetection).
bool MarkerTracker::Impl::measure(const cv::Mat& image, int index, Candidate& out)
{
    const std::vector<cv::Point2f>& detected = corners[static_cast<std::size_t>(index)];
    // A marker whose quiet zone leaves the frame can be found by the inner outline of its
    // thresholded border, ~10 px inside the true one: drop corners closer than half a cell + 3 px.
    double shortest = std::numeric_limits<double>::max();
    for (std::size_t i = 0; i < 4; ++i)
        shortest = std::min(shortest, static_cast<double>(cv::norm(detected[i] - detected[(i + 1) % 4])));
    const double margin = 0.5 * shortest / cells + 3.0;
    for (const cv::Point2f& p : detected)
        if (p.x < margin || p.y < margin || p.x > image.cols - 1 - margin || p.y > image.rows - 1 - margin)
            return false;
    const Refinement refined = options.refine_corners_on_edges ? refineCorners(image, detected) : Refinement::Unusable;
    if (refined == Refinement::Inconsistent)
        return false;
    if (refined == Refinement::Unusable) {
        image_points.clear();
        for (const cv::Point2f& p : detected) // ArUco: TL, TR, BR, BL = IPPE_SQUARE's order
            image_points.emplace_back(p.x, p.y);
        undistort(image_points);
    }
    // The points are undistorted: from here on the camera is the pinhole K.
    const int n = cv::solvePnPGeneric(object_points, image_points, camera_matrix, cv::noArray(), rvecs, tvecs, false,
                                      cv::SOLVEPNP_IPPE_SQUARE);
    if (n < 1)
        return false;

    std::vector<Candidate> candidates;
    for (int i = 0; i < n; ++i) {
        const auto k = static_cast<std::size_t>(i);
        cv::solvePnPRefineLM(object_points, image_points, camera_matrix, cv::noArray(), rvecs[k], tvecs[k]);
        cv::projectPoints(object_points, rvecs[k], tvecs[k], camera_matrix, cv::noArray(), projected);
        double sum = 0;
        for (std::size_t j = 0; j < 4; ++j) {
            const cv::Point2d e = projected[j] - image_points[j];
            sum += e.dot(e);
        }
        cv::Matx33d r;
        cv::Rodrigues(rvecs[k], r);
        Candidate c;
        c.pose.rotation = toQuat(r);
        c.pose.translation = {tvecs[k].at<double>(0), tvecs[k].at<double>(1), tvecs[k].at<double>(2)};
        c.error_px = std::sqrt(sum / 4.0);
        if (std::isfinite(c.error_px) && c.pose.translation.z > 0)
            candidates.push_back(c);
    }
    if (candidates.empty())
        return false;
    std::size_t best = 0;
    for (std::size_t i = 1; i < candidates.size(); ++i)
        if (candidates[i].error_px < candidates[best].error_px)
            best = i;
    const bool same_marker = ids[static_cast<std::size_t>(index)] == last.marker_id;
    if (have_measurement && same_marker && candidates.size() == 2) {
        const std::size_t other = 1 - best;
        const double e = candidates[best].error_px;
        const double tie = std::max(options.ambiguity_ratio * e, e + options.ambiguity_margin_px);
        if (candidates[other].error_px <= tie &&
            rotationAngleDeg(candidates[other].pose.rotation, last.raw_pose.rotation) <
                rotationAngleDeg(candidates[best].pose.rotation, last.raw_pose.rotation))
            best = other;
    }
    out = candidates[best];
    return out.error_px <= options.max_reprojection_error_px;
}

// The measured corners back in frame pixels (distorted again where the camera has distortion).
void MarkerTracker::Impl::reportCorners(TrackingResult& r)
{
    if (!intrinsics.distortion.empty()) {
        const cv::Matx33d k_inverse = intrinsics.K.inv();
        rays.clear();
        for (const cv::Point2d& p : image_points)
            rays.emplace_back(k_inverse * cv::Vec3d(p.x, p.y, 1.0));
        cv::projectPoints(rays, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), camera_matrix, distortion, projected);
    } else {
        projected = image_points;
    }
    for (std::size_t i = 0; i < 4; ++i)
        r.corners[i] = cv::Point2f(static_cast<float>(projected[i].x), static_cast<float>(projected[i].y));
}

MarkerTracker::MarkerTracker(const CameraIntrinsics& intrinsics, const MarkerTrackerOptions& options)
{
    validateCameraIntrinsics(intrinsics, "MarkerTracker intrinsics");
    const MarkerTrackerOptions& o = options;
    if (!(o.marker_length_m > 0) || !std::isfinite(o.marker_length_m))
        throw Error("MarkerTrackerOptions: marker_length_m must be a positive number of metres");
    if (o.lost_after_frames < 0)
        throw Error("MarkerTrackerOptions: lost_after_frames must be >= 0");
    if (!(o.max_reprojection_error_px > 0))
        throw Error("MarkerTrackerOptions: max_reprojection_error_px must be positive");
    if (!(o.ambiguity_ratio >= 1) || !(o.ambiguity_margin_px >= 0))
        throw Error("MarkerTrackerOptions: ambiguity_ratio must be >= 1 and ambiguity_margin_px >= 0");
    const int dict = static_cast<int>(o.dictionary);
    if (dict < cv::aruco::DICT_4X4_50 || dict > cv::aruco::DICT_APRILTAG_36h11)
        throw Error("MarkerTrackerOptions: unknown dictionary " + std::to_string(dict));

    impl_ = std::make_unique<Impl>(intrinsics, options); // the filter checks its own options
    Impl& m = *impl_;
    m.dictionary = cv::aruco::getPredefinedDictionary(dict);
    m.parameters = cv::aruco::DetectorParameters::create();
    m.parameters->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
    m.parameters->cornerRefinementMinAccuracy = 0.01; // px; the default 0.1 stops short
    m.cells = m.dictionary->markerSize + 2 * m.parameters->markerBorderBits;
    m.camera_matrix = cv::Mat(intrinsics.K).clone();
    m.distortion = cv::Mat(intrinsics.distortion, true);
    const double h = 0.5 * o.marker_length_m;
    m.object_points = {{-h, h, 0}, {h, h, 0}, {h, -h, 0}, {-h, -h, 0}};
    m.last.camera.fx = intrinsics.fx();
    m.last.camera.fy = intrinsics.fy();
    m.last.camera.cx = intrinsics.cx();
    m.last.camera.cy = intrinsics.cy();
    m.last.camera.width = intrinsics.width;
    m.last.camera.height = intrinsics.height;
}

MarkerTracker::~MarkerTracker() = default;
MarkerTracker::MarkerTracker(MarkerTracker&&) noexcept = default;
MarkerTracker& MarkerTracker::operator=(MarkerTracker&&) noexcept = default;

const CameraIntrinsics& MarkerTracker::intrinsics() const { return impl_->intrinsics; }
const MarkerTrackerOptions& MarkerTracker::options() const { return impl_->options; }

void MarkerTracker::reset()
{
    Impl& m = *impl_;
    const PinholeCamera intrinsic_only = [&] {
        PinholeCamera c = m.last.camera;
        c.rotation = glm::dmat3(1.0);
        c.translation = glm::dvec3(0.0);
        return c;
    }();
    m.last = TrackingResult{};
    m.last.camera = intrinsic_only;
    m.have_measurement = false;
    m.filter.reset();
}

TrackingResult MarkerTracker::update(const cv::Mat& frame, double timestamp_s)
{
    if (!std::isfinite(timestamp_s))
        throw Error("MarkerTracker::update: timestamp " + std::to_string(timestamp_s) + " is not finite");
    Impl& m = *impl_;
    const cv::Mat& gray = m.toGray(frame);

    cv::aruco::detectMarkers(gray, m.dictionary, m.corners, m.ids, m.parameters, m.rejected);
    const int index = m.selectMarker();
    Candidate measured;
    const bool seen = index >= 0 && m.measure(gray, index, measured);

    TrackingResult& r = m.last;
    r.timestamp_s = timestamp_s;
    if (!seen) {
        if (r.state != TrackingState::NeverSeen) {
            ++r.frames_since_seen;
            r.state = r.frames_since_seen <= m.options.lost_after_frames ? TrackingState::Tracking : TrackingState::Lost;
            m.have_measurement = r.state == TrackingState::Tracking;
        }
        return r;
    }

    const int id = m.ids[static_cast<std::size_t>(index)];
    if (r.state == TrackingState::Lost || id != r.marker_id)
        m.filter.reset(); // a new world (another marker) or a stale pose: start the smoothing afresh
    r.state = TrackingState::Tracking;
    r.frames_since_seen = 0;
    r.marker_id = id;
    r.raw_pose = measured.pose;
    r.reprojection_error_px = measured.error_px;
    m.reportCorners(r);
    r.smoothed_pose = m.filter.update(measured.pose, timestamp_s);
    r.camera.rotation = glm::mat3_cast(r.smoothed_pose.rotation);
    r.camera.translation = r.smoothed_pose.translation;
    m.have_measurement = true;
    return r;
}

} // namespace lumis
