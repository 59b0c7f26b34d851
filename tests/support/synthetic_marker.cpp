#include "support/synthetic_marker.hpp"

#include <glm/geometric.hpp>
#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>

namespace lumis::test {

CameraPose lookAt(const glm::dvec3& centre, const glm::dvec3& target)
{
    const glm::dvec3 forward = glm::normalize(target - centre);
    const glm::dvec3 right = glm::normalize(glm::cross(forward, glm::dvec3(0, 0, 1)));
    const glm::dvec3 down = glm::cross(forward, right);
    CameraPose pose;
    pose.rotation = cv::Matx33d(right.x, right.y, right.z, down.x, down.y, down.z, forward.x, forward.y, forward.z);
    pose.translation = -(pose.rotation * cv::Vec3d(centre.x, centre.y, centre.z));
    return pose;
}

CameraIntrinsics smallArCamera()
{
    CameraIntrinsics k;
    k.K = cv::Matx33d(500, 0, 319.5, 0, 500, 179.5, 0, 0, 1);
    k.width = 640;
    k.height = 360;
    return k;
}

cv::Mat renderMarkerView(const CameraIntrinsics& camera, const CameraPose& pose, int marker_id, double marker_length_m)
{
    const int cells = 6, px_per_cell = 40, side = cells * px_per_cell; // 4×4 bits + the black border
    cv::Mat marker;
    cv::aruco::drawMarker(cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50), marker_id, side, marker, 1);
    cv::Mat printed(side + 2 * px_per_cell, side + 2 * px_per_cell, CV_8UC1, cv::Scalar(255));
    marker.copyTo(printed(cv::Rect(px_per_cell, px_per_cell, side, side)));
    const double metres_per_px = marker_length_m / side;
    const double half = 0.5 * printed.cols * metres_per_px;
    // Printed pixel (u, v) → floor point (x, y): x = −half + u·m, y = half − v·m (image up = +Y).
    const cv::Matx33d floor_from_print(metres_per_px, 0, -half, 0, -metres_per_px, half, 0, 0, 1);
    const cv::Matx33d& r = pose.rotation;
    const cv::Vec3d& t = pose.translation;
    const cv::Matx33d image_from_floor = camera.K * cv::Matx33d(r(0, 0), r(0, 1), t[0], r(1, 0), r(1, 1), t[1], r(2, 0), r(2, 1), t[2]);
    const double s = 3.0;
    const cv::Matx33d up(s, 0, (s - 1) / 2, 0, s, (s - 1) / 2, 0, 0, 1); // pixel centres stay centres
    cv::Mat big(camera.height * 3, camera.width * 3, CV_8UC1, cv::Scalar(140));
    cv::warpPerspective(printed, big, cv::Mat(up * image_from_floor * floor_from_print), big.size(), cv::INTER_LINEAR, cv::BORDER_TRANSPARENT);
    cv::Mat small, rgb;
    cv::resize(big, small, cv::Size(camera.width, camera.height), 0, 0, cv::INTER_AREA);
    cv::cvtColor(small, rgb, cv::COLOR_GRAY2RGB);
    return rgb;
}

} // namespace lumis::test
