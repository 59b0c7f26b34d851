#pragma once
// The AR camera's intrinsics (pinhole K, lens distortion, calibrated image size), read from and
// written to the calibration files OpenCV's own calibration samples produce.
#include <opencv2/core/matx.hpp>

#include <string>
#include <vector>

namespace lumis {

struct CameraIntrinsics {
    cv::Matx33d K = cv::Matx33d::eye();  // [fx 0 cx; 0 fy cy; 0 0 1], pixels, pixel centres at integers
    std::vector<double> distortion;      // OpenCV order (k1 k2 p1 p2 [k3 [k4 k5 k6 [s1..s4 [tx ty]]]]);
                                         // empty = none
    int width = 0, height = 0;           // the image size K was calibrated for, pixels

    double fx() const { return K(0, 0); }
    double fy() const { return K(1, 1); }
    double cx() const { return K(0, 2); }
    double cy() const { return K(1, 2); }

    // The same camera streaming at another resolution (the sensor image resized, not cropped):
    // focal lengths and the principal point scale with the image, the distortion coefficients
    // (in normalised coordinates) stay. Throws lumis::Error for a non-positive size, or an aspect
    // ratio that differs by more than 1% (that stream is cropped and needs its own calibration).
    CameraIntrinsics scaledTo(int new_width, int new_height) const;
};

// Throws lumis::Error naming `what` (e.g. the file) when the intrinsics are unusable:
// non-positive or non-finite focal length, a principal point or coefficient that is NaN/Inf,
// a bottom row other than (0 0 1), a distortion count OpenCV does not know, a non-positive size.
void validateCameraIntrinsics(const CameraIntrinsics& intrinsics, const std::string& what);

// Reads an OpenCV calibration file (YAML, XML or JSON, as cv::FileStorage reads them) with the keys
// OpenCV's calibration samples write: camera_matrix, distortion_coefficients, image_width,
// image_height. `K` / `D` are accepted for the two matrices; a matrix may also be a plain list
// (9 numbers row by row for K) or a ROS-style {rows, cols, data} map. A missing distortion means
// none. Throws lumis::Error naming the file and the key that is missing or invalid.
CameraIntrinsics readCameraIntrinsics(const std::string& path);

// Writes the keys above; the format follows the extension (.yml/.yaml, .xml, .json).
// Throws lumis::Error for another extension, invalid intrinsics or a file that cannot be written.
void writeCameraIntrinsics(const std::string& path, const CameraIntrinsics& intrinsics);

} // namespace lumis
