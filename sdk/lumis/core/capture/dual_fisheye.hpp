#pragma once
// Dual-fisheye 360° cameras (RICOH THETA S and alike stream two ~190° circular fisheyes side by
// side in one frame): the lens model, its calibration file, the stitcher to the equirectangular
// panorama every other stage works on, and the forward model that simulates such a camera.
//
// Lens model: equidistant, r = f·θ with f = radius / (fov/2): a direction θ away from the optical
// axis lands r pixels from the centre of the image circle; θ = fov/2 is the circle's edge.
//
// Frames (docs/design.md): camera body = world, right-handed, Z up; lens 0 looks along +Y (the
// panorama centre), lens 1 along −Y (the panorama seam). Pixel coordinates follow OpenCV: x to
// the right, y down, (0, 0) the centre of the top-left pixel of the dual image.
//
// Orientation of a lens, applied in this order to a lens looking along +Y with the camera's +Z
// straight up in its circle and +X to the right (what you see looking out through it):
//   yaw_deg   turns the axis about +Z, from +Y towards +X (the panorama's azimuth): lens 1 = 180;
//   pitch_deg tilts the axis up towards +Z (elevation);
//   roll_deg  turns the picture clockwise in the image about the circle centre.
// With roll = 0 the camera's +Z is up in the circle. The THETA S streams both circles turned by a
// quarter turn with the camera's top pointing outwards, which defaultThetaS encodes:
//   lens 0 (front, right half): roll +90°: +Z points right, +X points down;
//   lens 1 (back,  left half):  roll −90°: +Z points left,  +X points down (−X, the back
//                               view's right, points up).
#include <glm/mat3x3.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <opencv2/core/mat.hpp>

#include <array>
#include <string>
#include <vector>

namespace lumis {

struct FisheyeLens {
    double centre_x = 0.0, centre_y = 0.0; // image-circle centre, px in the dual image
    double radius = 0.0;                   // px from the centre to the fov/2 edge
    double fov_deg = 190.0;                // full field of view of the image circle, (180, 250]
    double yaw_deg = 0.0;                  // see the header comment
    double pitch_deg = 0.0;
    double roll_deg = 0.0;
};

struct DualFisheyeCalibration {
    int width = 0, height = 0;         // of the dual image
    std::array<FisheyeLens, 2> lens{}; // 0: front (+Y), 1: back (−Y)
    // Angle over which a lens's weight falls from 1 to 0 towards its fov/2 edge. Equal to the
    // overlap (fov − 180° for back-to-back lenses) it is a pure cross-fade.
    double blend_band_deg = 10.0;
};

// Nominal THETA S parameters for a stream of this size (1280×720 or 1920×1080): 190° circles
// centred in each half (front lens right, back lens left), radius 0.47 × the half width.
// Calibrate a real camera: centres and radii vary by a few pixels between units.
DualFisheyeCalibration defaultThetaS(int width = 1280, int height = 720);

// Throws lumis::Error naming `source` and the invalid field: size ≤ 0, a non-finite value,
// radius ≤ 0, fov outside (180°, 250°], a centre outside the image, blend band outside
// (0, fov/2].
void validate(const DualFisheyeCalibration& calibration, const std::string& source = "dual-fisheye calibration");

// Calibration files through cv::FileStorage; the extension picks the format (.yml/.yaml, .json,
// .xml). Keys: width, height, blend_band_deg, lenses: a sequence of two maps with centre_x,
// centre_y, radius, fov_deg, yaw_deg, pitch_deg, roll_deg (all required); an optional
// projection: equidistant. Throws lumis::Error naming the file and the missing or invalid key.
DualFisheyeCalibration readDualFisheyeCalibration(const std::string& path);
void writeDualFisheyeCalibration(const std::string& path, const DualFisheyeCalibration& calibration);

// --- one lens ------------------------------------------------------------------------------

// Lens → camera rotation: its columns are the image's right (+x), down (+y) and the optical axis,
// in the camera frame.
glm::dmat3 lensToCamera(const FisheyeLens& lens);

// Pixels per radian: radius / (fov/2).
double focalLength(const FisheyeLens& lens);

struct FisheyePoint {
    glm::dvec2 pixel; // in the dual image; valid for any θ < π, the lens sees it iff θ ≤ fov/2
    double theta;     // radians between the direction and the optical axis, [0, π]
};

// Where a camera-frame direction (need not be unit length, must not be zero) lands.
FisheyePoint projectToFisheye(const FisheyeLens& lens, const glm::dvec3& direction);

// The unit camera-frame direction a pixel sees (θ = distance from the centre / f).
glm::dvec3 fisheyePixelToDirection(const FisheyeLens& lens, const glm::dvec2& pixel);

// --- stitching -----------------------------------------------------------------------------

// Dual-fisheye frame → equirectangular panorama through a lookup table built once: per output
// pixel the lens with the larger weight is sampled by one cv::remap; the pixels both lenses see
// with a weight > 0 (the overlap) then mix in the other lens's bilinear sample. Weights: smoothstep of
// (fov/2 − θ) / blend_band_deg, 0 outside a lens's field or its image, normalised to sum 1.
// Pixels neither lens sees are 0 (counted by unseenPixels()). Parallax between the two lenses
// is not modelled (every direction is treated as seen from one centre).
class DualFisheyeStitcher {
public:
    // Throws lumis::Error for an invalid calibration or a panorama width that is not even and > 0.
    DualFisheyeStitcher(const DualFisheyeCalibration& calibration, int panorama_width);

    // `dual`: CV_8UC3 or CV_32FC3 (any channel order, kept) of the calibration's size; `panorama`
    // gets the same type, width × width/2, and is reused when it already has them (and is not a
    // view into a larger image). Safe to call from several threads on one stitcher. Throws
    // lumis::Error for another type or size.
    void stitch(const cv::Mat& dual, cv::Mat& panorama) const;

    const DualFisheyeCalibration& calibration() const { return calibration_; }
    int width() const { return width_; }
    int height() const { return width_ / 2; }
    long long unseenPixels() const { return unseen_; }
    long long blendPixels() const { return static_cast<long long>(band_.size()); } // mixing both lenses

private:
    struct BandPixel {
        int index;   // output pixel, row-major
        float x, y;  // in the dual image, of the lens the remap did not sample
        float weight; // of that lens
    };

    DualFisheyeCalibration calibration_;
    int width_ = 0;
    cv::Mat map_xy_, map_frac_; // fixed-point remap tables (CV_16SC2, CV_16UC1)
    std::vector<BandPixel> band_;
    long long unseen_ = 0;
};

// The forward model: a dual-fisheye frame of the calibration's size in which every pixel of an
// image circle averages supersampling² bilinear samples of the equirectangular `panorama`
// (CV_32FC3 or CV_8UC3, 2:1, seam wrapped) over its footprint, so small lights keep their
// centroid; samples beyond a circle's edge and pixels outside both circles are 0. Same type as
// `panorama`. Throws lumis::Error for an invalid calibration or panorama.
cv::Mat renderDualFisheye(const cv::Mat& panorama, const DualFisheyeCalibration& calibration, int supersampling = 4);

} // namespace lumis
