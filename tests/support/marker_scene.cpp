#include "support/marker_scene.hpp"

#include <gtest/gtest.h>
#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace lumis::test::marker_scene {

CameraIntrinsics testIntrinsics()
{
    CameraIntrinsics c;
    c.K = cv::Matx33d(1000, 0, 641.3, 0, 1002, 357.8, 0, 0, 1);
    c.width = kWidth;
    c.height = kHeight;
    return c;
}

Pose orbitPose(double distance_m, double tilt_deg, double yaw_deg, double roll_deg, cv::Vec3d aim)
{
    const double th = rad(tilt_deg), ps = rad(yaw_deg);
    const cv::Vec3d h(-std::cos(ps), -std::sin(ps), 0), z(0, 0, 1); // towards the marker, horizontal
    const cv::Vec3d forward = std::sin(th) * h - std::cos(th) * z;
    const cv::Vec3d up = std::cos(th) * h + std::sin(th) * z;
    const cv::Vec3d centre = aim - distance_m * forward;
    cv::Vec3d y_cam = -up, z_cam = forward, x_cam = y_cam.cross(z_cam);
    const double r = rad(roll_deg);
    const cv::Vec3d x_rolled = std::cos(r) * x_cam + std::sin(r) * y_cam;
    y_cam = z_cam.cross(x_rolled);
    x_cam = x_rolled;
    Pose p;
    p.R = cv::Matx33d(x_cam[0], x_cam[1], x_cam[2], y_cam[0], y_cam[1], y_cam[2], z_cam[0], z_cam[1], z_cam[2]);
    p.t = -(p.R * centre);
    return p;
}

Pose panned(const Pose& p, double pan_deg)
{
    const double a = rad(pan_deg);
    const cv::Matx33d q(std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a));
    return {q * p.R, q * p.t};
}

cv::Vec2d project(const cv::Matx33d& K, const Pose& p, const cv::Vec3d& x)
{
    const cv::Vec3d c = K * (p.R * x + p.t);
    return {c[0] / c[2], c[1] / c[2]};
}

cv::Mat renderMarker(const MarkerScene& scene, const Pose& pose, std::uint64_t seed)
{
    const cv::Matx33d K = testIntrinsics().K;
    const int s = scene.supersample;
    const double L = scene.length_m;
    // Texture resolution about that of the supersampled image, cells of an even number of texels.
    double side_px = 0;
    for (int i = 0; i < 4; ++i) {
        const cv::Vec3d a((i == 1 || i == 2) ? L / 2 : -L / 2, i < 2 ? L / 2 : -L / 2, 0);
        const cv::Vec3d b((i == 0 || i == 1) ? L / 2 : -L / 2, (i == 0 || i == 3) ? L / 2 : -L / 2, 0);
        side_px = std::max(side_px, cv::norm(project(K, pose, a) - project(K, pose, b)));
    }
    const int cell = 2 * std::clamp(static_cast<int>(std::ceil(s * side_px / 12.0)), 1, 100);
    const int side = 6 * cell, quiet = 3 * cell / 2;
    cv::Mat code, tex;
    cv::aruco::drawMarker(cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50), scene.id, side, code, 1);
    code.convertTo(tex, CV_32F, (scene.white - scene.black) / 255.0, scene.black);
    cv::copyMakeBorder(tex, tex, quiet, quiet, quiet, quiet, cv::BORDER_CONSTANT, cv::Scalar(scene.white));

    cv::Mat image(kHeight, kWidth, CV_32F, cv::Scalar(scene.background));
    // The paper's corners bound the region to render; all must be in front of the camera.
    const double paper = L / 2 + quiet * L / side;
    double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
    for (int i = 0; i < 4; ++i) {
        const cv::Vec3d x((i & 1) ? paper : -paper, (i & 2) ? paper : -paper, 0);
        EXPECT_GT((pose.R * x + pose.t)[2], 0.05) << "test scene: paper behind the camera";
        const cv::Vec2d u = project(K, pose, x);
        x0 = std::min(x0, u[0]), y0 = std::min(y0, u[1]), x1 = std::max(x1, u[0]), y1 = std::max(y1, u[1]);
    }
    const cv::Rect roi = cv::Rect(cv::Point(static_cast<int>(std::floor(std::max(x0, -1e5))) - 2,
                                            static_cast<int>(std::floor(std::max(y0, -1e5))) - 2),
                                  cv::Point(static_cast<int>(std::ceil(std::min(x1, 1e5))) + 3,
                                            static_cast<int>(std::ceil(std::min(y1, 1e5))) + 3)) &
                         cv::Rect(0, 0, kWidth, kHeight);
    if (roi.area() > 0) {
        // Texel (i, j) → marker plane (X, Y, 1); the marker spans texels [quiet − ½, quiet + side − ½].
        const double k = L / side;
        const cv::Matx33d A(k, 0, (0.5 - quiet) * k - L / 2, 0, -k, L / 2 - (0.5 - quiet) * k, 0, 0, 1);
        const cv::Matx33d P(pose.R(0, 0), pose.R(0, 1), pose.t[0], pose.R(1, 0), pose.R(1, 1), pose.t[1],
                            pose.R(2, 0), pose.R(2, 1), pose.t[2]);
        // Low-res pixel u is the average of high-res pixels s·u … s·u + s − 1, centred at s·u + (s − 1)/2.
        const cv::Matx33d S(s, 0, -s * roi.x + (s - 1) / 2.0, 0, s, -s * roi.y + (s - 1) / 2.0, 0, 0, 1);
        cv::Mat fine, coarse;
        cv::warpPerspective(tex, fine, cv::Mat(S * K * P * A), cv::Size(s * roi.width, s * roi.height),
                            cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(scene.background));
        cv::resize(fine, coarse, roi.size(), 0, 0, cv::INTER_AREA);
        coarse.copyTo(image(roi));
    }
    cv::Mat noise(image.size(), CV_32F);
    cv::RNG rng(seed);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, scene.noise_sigma);
    cv::Mat out;
    cv::Mat(image + noise).convertTo(out, CV_8U);
    return out;
}

} // namespace lumis::test::marker_scene
