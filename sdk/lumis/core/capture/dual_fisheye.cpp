#include <lumis/core/capture/dual_fisheye.hpp>

#include <lumis/core/error.hpp>
#include <lumis/core/io/detail/calibration_node.hpp>
#include <lumis/core/tracking/detail/calibration_file.hpp>
#include <lumis/core/sphere/equirect.hpp>

#include <glm/geometric.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/persistence.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <system_error>
#include <sstream>
#include <utility>

namespace lumis {

namespace {

using equirect::kPi;

std::string num(double v)
{
    std::ostringstream s;
    s << v;
    return s.str();
}

std::string lensKey(int k, const char* field) { return "lenses[" + std::to_string(k) + "]." + field; }

// One lens with its rotation and focal length worked out once.
struct LensProjector {
    glm::dvec3 right, down, axis; // lens x, y, z in the camera frame
    glm::dvec2 centre;
    double f;        // px per radian
    double half_fov; // radians

    explicit LensProjector(const FisheyeLens& lens)
        : centre(lens.centre_x, lens.centre_y), f(focalLength(lens)),
          half_fov(equirect::radians(lens.fov_deg) / 2.0)
    {
        const glm::dmat3 m = lensToCamera(lens);
        right = m[0];
        down = m[1];
        axis = m[2];
    }

    FisheyePoint project(const glm::dvec3& d) const
    {
        const double x = glm::dot(right, d);
        const double y = glm::dot(down, d);
        const double s = std::sqrt(x * x + y * y);
        const double theta = std::atan2(s, glm::dot(axis, d));
        if (!(s > 0.0))
            return {centre, theta}; // on the axis, or exactly behind it
        const double k = f * theta / s;
        return {centre + k * glm::dvec2(x, y), theta};
    }

    glm::dvec3 unproject(const glm::dvec2& pixel) const
    {
        const glm::dvec2 o = pixel - centre;
        const double r = std::sqrt(o.x * o.x + o.y * o.y);
        if (!(r > 0.0))
            return axis;
        const double theta = r / f;
        const double k = std::sin(theta) / r;
        return (k * o.x) * right + (k * o.y) * down + std::cos(theta) * axis;
    }
};

// Falls smoothly from 1 at fov/2 − band to 0 at fov/2; 0 outside the field or the image.
double lensWeight(const LensProjector& lens, const FisheyePoint& p, double band, int width, int height)
{
    if (p.theta > lens.half_fov)
        return 0.0;
    if (!(p.pixel.x >= 0.0 && p.pixel.x <= width - 1.0 && p.pixel.y >= 0.0 && p.pixel.y <= height - 1.0))
        return 0.0;
    const double t = (lens.half_fov - p.theta) / band;
    return t >= 1.0 ? 1.0 : t * t * (3.0 - 2.0 * t);
}

// --- calibration files ---------------------------------------------------------------------

// "line N: " for a message about `node`.
std::string lineOf(const CalibrationNode& node) { return "line " + std::to_string(node.line()) + ": "; }

double readNumber(const CalibrationNode& parent, const std::string& key, const std::string& name,
                  const std::string& path)
{
    const CalibrationNode& node = parent[key];
    if (node.isNone())
        throw Error(path + ": " + lineOf(parent) + "missing key '" + name + "'");
    if (!node.isNumber())
        throw Error(path + ": " + lineOf(node) + "key '" + name + "' must be a number");
    return node.real();
}

int readInteger(const CalibrationNode& parent, const std::string& key, const std::string& path)
{
    const double v = readNumber(parent, key, key, path);
    if (!(std::abs(v) < 1e9) || v != std::floor(v))
        throw Error(path + ": key '" + key + "' must be a whole number of pixels (got " + num(v) + ")");
    return static_cast<int>(v);
}

FisheyeLens readLens(const CalibrationNode& node, int k, const std::string& path)
{
    if (!node.isMap())
        throw Error(path + ": " + lineOf(node) + "'lenses[" + std::to_string(k) + "]' must be a map of lens parameters");
    const auto get = [&](const char* field) { return readNumber(node, field, lensKey(k, field), path); };
    FisheyeLens lens;
    lens.centre_x = get("centre_x");
    lens.centre_y = get("centre_y");
    lens.radius = get("radius");
    lens.fov_deg = get("fov_deg");
    lens.yaw_deg = get("yaw_deg");
    lens.pitch_deg = get("pitch_deg");
    lens.roll_deg = get("roll_deg");
    return lens;
}

// --- resampling ----------------------------------------------------------------------------

// Bilinear sample of a CV_32FC3 panorama in a direction: seam wrapped, rows clamped at the poles.
cv::Vec3f samplePanorama(const cv::Mat& pano, const glm::dvec3& d)
{
    const int w = pano.cols;
    const int h = pano.rows;
    const glm::dvec2 uv = equirect::uvFromDirection(d);
    const double x = uv.x * w - 0.5;
    const double y = std::clamp(uv.y * h - 0.5, 0.0, h - 1.0);
    const double xf = std::floor(x);
    const int x0 = static_cast<int>(xf);
    const int y0 = static_cast<int>(y);
    const int y1 = std::min(y0 + 1, h - 1);
    const int xa = (x0 % w + w) % w;
    const int xb = xa + 1 == w ? 0 : xa + 1;
    const float fx = static_cast<float>(x - xf);
    const float fy = static_cast<float>(y - y0);
    const auto* r0 = pano.ptr<cv::Vec3f>(y0);
    const auto* r1 = pano.ptr<cv::Vec3f>(y1);
    return (1.0f - fy) * ((1.0f - fx) * r0[xa] + fx * r0[xb]) + fy * ((1.0f - fx) * r1[xa] + fx * r1[xb]);
}

// Mixes the band pixels' second lens into what the remap wrote.
template <typename Pixel>
void blendBand(const cv::Mat& dual, cv::Mat& pano, const auto& band)
{
    const int w = dual.cols;
    const int h = dual.rows;
    auto* out = pano.ptr<Pixel>();
    cv::parallel_for_(cv::Range(0, static_cast<int>(band.size())), [&](const cv::Range& range) {
        for (int n = range.start; n < range.end; ++n) {
            const auto& b = band[static_cast<std::size_t>(n)];
            const int x0 = static_cast<int>(b.x); // coordinates are ≥ 0
            const int y0 = static_cast<int>(b.y);
            const int x1 = std::min(x0 + 1, w - 1);
            const int y1 = std::min(y0 + 1, h - 1);
            const float fx = b.x - static_cast<float>(x0);
            const float fy = b.y - static_cast<float>(y0);
            const Pixel* r0 = dual.ptr<Pixel>(y0);
            const Pixel* r1 = dual.ptr<Pixel>(y1);
            Pixel& o = out[b.index];
            for (int c = 0; c < 3; ++c) {
                const float s = (1.0f - fy) * ((1.0f - fx) * static_cast<float>(r0[x0][c]) + fx * static_cast<float>(r0[x1][c])) +
                                fy * ((1.0f - fx) * static_cast<float>(r1[x0][c]) + fx * static_cast<float>(r1[x1][c]));
                const float v = (1.0f - b.weight) * static_cast<float>(o[c]) + b.weight * s;
                o[c] = cv::saturate_cast<typename Pixel::value_type>(v);
            }
        }
    });
}

} // namespace

// --- calibration -----------------------------------------------------------------------------

DualFisheyeCalibration defaultThetaS(int width, int height)
{
    if (width <= 0 || height <= 0)
        throw Error("defaultThetaS: the stream size must be positive (got " + std::to_string(width) + "×" +
                    std::to_string(height) + ")");
    DualFisheyeCalibration c;
    c.width = width;
    c.height = height;
    c.blend_band_deg = 10.0;
    const double radius = 0.47 * std::min(width / 2.0, static_cast<double>(height));
    c.lens[0] = {0.75 * width - 0.5, height / 2.0 - 0.5, radius, 190.0, 0.0, 0.0, 90.0};
    c.lens[1] = {0.25 * width - 0.5, height / 2.0 - 0.5, radius, 190.0, 180.0, 0.0, -90.0};
    return c;
}

void validate(const DualFisheyeCalibration& c, const std::string& source)
{
    if (c.width <= 0 || c.height <= 0)
        throw Error(source + ": width and height must be positive (got " + std::to_string(c.width) + "×" +
                    std::to_string(c.height) + ")");
    for (int k = 0; k < 2; ++k) {
        const FisheyeLens& l = c.lens[static_cast<std::size_t>(k)];
        const std::pair<const char*, double> fields[] = {{"centre_x", l.centre_x}, {"centre_y", l.centre_y},
                                                         {"radius", l.radius},     {"fov_deg", l.fov_deg},
                                                         {"yaw_deg", l.yaw_deg},   {"pitch_deg", l.pitch_deg},
                                                         {"roll_deg", l.roll_deg}};
        for (const auto& [name, value] : fields)
            if (!std::isfinite(value))
                throw Error(source + ": " + lensKey(k, name) + " must be a finite number (got " + num(value) + ")");
        if (!(l.radius > 0.0))
            throw Error(source + ": " + lensKey(k, "radius") + " must be a positive number of pixels (got " +
                        num(l.radius) + ")");
        if (!(l.fov_deg > 180.0 && l.fov_deg <= 250.0))
            throw Error(source + ": " + lensKey(k, "fov_deg") + " must be in (180, 250] degrees (got " +
                        num(l.fov_deg) + "); two lenses of 180° or less leave a gap around the camera");
        if (l.centre_x < -0.5 || l.centre_x > c.width - 0.5 || l.centre_y < -0.5 || l.centre_y > c.height - 0.5)
            throw Error(source + ": lens " + std::to_string(k) + " centre (" + num(l.centre_x) + ", " +
                        num(l.centre_y) + ") lies outside the " + std::to_string(c.width) + "×" +
                        std::to_string(c.height) + " image");
        if (!(c.blend_band_deg > 0.0 && c.blend_band_deg <= l.fov_deg / 2.0))
            throw Error(source + ": blend_band_deg must be in (0, fov_deg/2] (got " + num(c.blend_band_deg) +
                        " with " + lensKey(k, "fov_deg") + " = " + num(l.fov_deg) + ")");
    }
}

static DualFisheyeCalibration parseDualFisheyeCalibration(const CalibrationNode& root, const std::string& path)
{
    const CalibrationNode& projection = root["projection"];
    if (!projection.isNone() && (!projection.isString() || projection.string() != "equidistant"))
        throw Error(path + ": key 'projection' must be 'equidistant', the only lens model supported");

    DualFisheyeCalibration c;
    c.width = readInteger(root, "width", path);
    c.height = readInteger(root, "height", path);
    c.blend_band_deg = readNumber(root, "blend_band_deg", "blend_band_deg", path);
    const CalibrationNode& lenses = root["lenses"];
    if (lenses.isNone())
        throw Error(path + ": missing key 'lenses'");
    if (!lenses.isSeq() || lenses.size() != 2)
        throw Error(path + ": key 'lenses' must be a sequence of exactly two lenses (front, back)");
    for (std::size_t k = 0; k < 2; ++k)
        c.lens[k] = readLens(lenses[k], static_cast<int>(k), path);
    validate(c, path);
    return c;
}

DualFisheyeCalibration readDualFisheyeCalibration(const std::string& path)
{
    // Size, NUL bytes, syntax and nesting are checked by lumis' own parser; the root is a map.
    return parseDualFisheyeCalibration(readCalibrationTree(path, "dual-fisheye calibration file"), path);
}

void writeDualFisheyeCalibration(const std::string& path, const DualFisheyeCalibration& c)
{
    validate(c, path);
    const std::filesystem::path parent = std::filesystem::path(path).parent_path();
    std::error_code ec;
    if (!parent.empty() && !std::filesystem::is_directory(parent, ec))
        throw Error("cannot write the dual-fisheye calibration file '" + path + "': no directory '" +
                    parent.string() + "'");
    cv::FileStorage fs;
    try {
        fs.open(path, cv::FileStorage::WRITE);
    } catch (const cv::Exception& e) {
        throw Error("cannot write the dual-fisheye calibration file '" + path + "' (" + e.msg + ")");
    }
    if (!fs.isOpened())
        throw Error("cannot write the dual-fisheye calibration file '" + path + "'");
    fs << "projection" << "equidistant";
    fs << "width" << c.width << "height" << c.height << "blend_band_deg" << c.blend_band_deg;
    fs << "lenses" << "[";
    for (const FisheyeLens& l : c.lens) {
        fs << "{" << "centre_x" << l.centre_x << "centre_y" << l.centre_y << "radius" << l.radius
           << "fov_deg" << l.fov_deg << "yaw_deg" << l.yaw_deg << "pitch_deg" << l.pitch_deg << "roll_deg"
           << l.roll_deg << "}";
    }
    fs << "]";
    fs.release();
}

// --- one lens --------------------------------------------------------------------------------

glm::dmat3 lensToCamera(const FisheyeLens& lens)
{
    const double roll = equirect::radians(lens.roll_deg);
    const double pitch = equirect::radians(lens.pitch_deg);
    const double yaw = equirect::radians(lens.yaw_deg);
    // Looking along +Y with the picture turned clockwise by `roll`: the camera's +Z shows at the
    // image direction (sin roll, −cos roll), its +X at (cos roll, sin roll).
    const glm::dvec3 basis[3] = {{std::cos(roll), 0.0, std::sin(roll)},  // image right
                                 {std::sin(roll), 0.0, -std::cos(roll)}, // image down
                                 {0.0, 1.0, 0.0}};                       // optical axis
    const double cp = std::cos(pitch), sp = std::sin(pitch), cy = std::cos(yaw), sy = std::sin(yaw);
    glm::dmat3 m;
    for (int c = 0; c < 3; ++c) {
        const glm::dvec3& v = basis[c];
        const glm::dvec3 pitched(v.x, v.y * cp - v.z * sp, v.y * sp + v.z * cp); // +Y tilts towards +Z
        m[c] = glm::dvec3(pitched.x * cy + pitched.y * sy, -pitched.x * sy + pitched.y * cy, pitched.z); // +Y turns towards +X
    }
    return m;
}

double focalLength(const FisheyeLens& lens) { return lens.radius / (equirect::radians(lens.fov_deg) / 2.0); }

FisheyePoint projectToFisheye(const FisheyeLens& lens, const glm::dvec3& direction)
{
    return LensProjector(lens).project(direction);
}

glm::dvec3 fisheyePixelToDirection(const FisheyeLens& lens, const glm::dvec2& pixel)
{
    return LensProjector(lens).unproject(pixel);
}

// --- stitching -------------------------------------------------------------------------------

DualFisheyeStitcher::DualFisheyeStitcher(const DualFisheyeCalibration& calibration, int panorama_width)
    : calibration_(calibration), width_(panorama_width)
{
    validate(calibration_, "DualFisheyeStitcher");
    if (panorama_width < 2 || panorama_width % 2 != 0)
        throw Error("DualFisheyeStitcher: the panorama width must be even and positive (got " +
                    std::to_string(panorama_width) + ")");
    const int w = width_;
    const int h = height();
    const LensProjector lenses[2] = {LensProjector(calibration_.lens[0]), LensProjector(calibration_.lens[1])};
    const double band = equirect::radians(calibration_.blend_band_deg);

    std::vector<double> sin_az(static_cast<std::size_t>(w)), cos_az(static_cast<std::size_t>(w));
    for (int i = 0; i < w; ++i) {
        const double az = 2.0 * kPi * ((i + 0.5) / w - 0.5);
        sin_az[static_cast<std::size_t>(i)] = std::sin(az);
        cos_az[static_cast<std::size_t>(i)] = std::cos(az);
    }
    cv::Mat map_x(h, w, CV_32F), map_y(h, w, CV_32F);
    std::vector<std::vector<BandPixel>> band_rows(static_cast<std::size_t>(h));
    std::vector<int> unseen_rows(static_cast<std::size_t>(h), 0);
    cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& rows) {
        for (int j = rows.start; j < rows.end; ++j) {
            auto* mx = map_x.ptr<float>(j);
            auto* my = map_y.ptr<float>(j);
            auto& band_row = band_rows[static_cast<std::size_t>(j)];
            const double el = kPi * (0.5 - (j + 0.5) / h);
            const double ce = std::cos(el), se = std::sin(el);
            for (int i = 0; i < w; ++i) {
                const glm::dvec3 d(sin_az[static_cast<std::size_t>(i)] * ce, cos_az[static_cast<std::size_t>(i)] * ce, se);
                const FisheyePoint p[2] = {lenses[0].project(d), lenses[1].project(d)};
                const double wt[2] = {lensWeight(lenses[0], p[0], band, calibration_.width, calibration_.height),
                                      lensWeight(lenses[1], p[1], band, calibration_.width, calibration_.height)};
                const double sum = wt[0] + wt[1];
                if (!(sum > 0.0)) { // far outside the image: BORDER_CONSTANT gives 0
                    mx[i] = -16.0f;
                    my[i] = -16.0f;
                    ++unseen_rows[static_cast<std::size_t>(j)];
                    continue;
                }
                const int first = wt[1] > wt[0] ? 1 : 0;
                const int second = 1 - first;
                mx[i] = static_cast<float>(p[first].pixel.x);
                my[i] = static_cast<float>(p[first].pixel.y);
                if (wt[second] > 0.0)
                    band_row.push_back({j * w + i, static_cast<float>(p[second].pixel.x),
                                        static_cast<float>(p[second].pixel.y), static_cast<float>(wt[second] / sum)});
            }
        }
    });
    cv::convertMaps(map_x, map_y, map_xy_, map_frac_, CV_16SC2);
    for (std::size_t j = 0; j < band_rows.size(); ++j) {
        band_.insert(band_.end(), band_rows[j].begin(), band_rows[j].end());
        unseen_ += unseen_rows[j];
    }
}

void DualFisheyeStitcher::stitch(const cv::Mat& dual, cv::Mat& panorama) const
{
    if (dual.type() != CV_8UC3 && dual.type() != CV_32FC3)
        throw Error("DualFisheyeStitcher: the dual-fisheye image must be CV_8UC3 or CV_32FC3 (got type " +
                    std::to_string(dual.type()) + ")");
    if (dual.cols != calibration_.width || dual.rows != calibration_.height)
        throw Error("DualFisheyeStitcher: the dual-fisheye image is " + std::to_string(dual.cols) + "×" +
                    std::to_string(dual.rows) + " but the calibration is for " + std::to_string(calibration_.width) +
                    "×" + std::to_string(calibration_.height));
    if (panorama.data == dual.data || !panorama.isContinuous())
        panorama.release(); // never write into the input; the band table indexes a continuous image
    cv::remap(dual, panorama, map_xy_, map_frac_, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar::all(0));
    if (dual.type() == CV_8UC3)
        blendBand<cv::Vec3b>(dual, panorama, band_);
    else
        blendBand<cv::Vec3f>(dual, panorama, band_);
}

// --- the forward model ---------------------------------------------------------------------

cv::Mat renderDualFisheye(const cv::Mat& panorama, const DualFisheyeCalibration& calibration, int supersampling)
{
    validate(calibration, "renderDualFisheye");
    if (panorama.empty() || (panorama.type() != CV_32FC3 && panorama.type() != CV_8UC3) ||
        panorama.cols != 2 * panorama.rows)
        throw Error("renderDualFisheye: the panorama must be a non-empty 2:1 CV_32FC3 or CV_8UC3 image");
    if (supersampling < 1 || supersampling > 16)
        throw Error("renderDualFisheye: supersampling must be in [1, 16] (got " + std::to_string(supersampling) + ")");
    cv::Mat source;
    if (panorama.type() == CV_32FC3)
        source = panorama;
    else
        panorama.convertTo(source, CV_32FC3);

    const LensProjector lenses[2] = {LensProjector(calibration.lens[0]), LensProjector(calibration.lens[1])};
    const int s = supersampling;
    const float inv_samples = 1.0f / static_cast<float>(s * s);
    cv::Mat out(calibration.height, calibration.width, CV_32FC3, cv::Scalar::all(0));
    cv::parallel_for_(cv::Range(0, out.rows), [&](const cv::Range& rows) {
        for (int y = rows.start; y < rows.end; ++y) {
            auto* dst = out.ptr<cv::Vec3f>(y);
            for (int x = 0; x < out.cols; ++x) {
                // The circle this pixel's footprint touches (the nearer centre if both do).
                const LensProjector* lens = nullptr;
                double best = 0.0;
                for (const LensProjector& l : lenses) {
                    const double dist = std::hypot(x - l.centre.x, y - l.centre.y);
                    const double radius = l.f * l.half_fov;
                    if (dist <= radius + 0.75 && (lens == nullptr || dist / radius < best)) {
                        lens = &l;
                        best = dist / radius;
                    }
                }
                if (lens == nullptr)
                    continue;
                const double radius = lens->f * lens->half_fov;
                cv::Vec3f sum(0.0f, 0.0f, 0.0f);
                for (int b = 0; b < s; ++b)
                    for (int a = 0; a < s; ++a) {
                        const glm::dvec2 p(x + (a + 0.5) / s - 0.5, y + (b + 0.5) / s - 0.5);
                        const glm::dvec2 o = p - lens->centre;
                        if (std::hypot(o.x, o.y) <= radius)
                            sum += samplePanorama(source, lens->unproject(p));
                    }
                dst[x] = sum * inv_samples;
            }
        }
    });
    if (panorama.type() == CV_32FC3)
        return out;
    cv::Mat out8;
    out.convertTo(out8, CV_8UC3);
    return out8;
}

} // namespace lumis
