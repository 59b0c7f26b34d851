#include <lumis/core/tracking/camera_intrinsics.hpp>
#include <lumis/core/io/file_io.hpp>

#include <lumis/core/error.hpp>
#include <lumis/core/tracking/detail/calibration_file.hpp>

#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

namespace lumis {
namespace {

std::string formatNumber(double v)
{
    std::ostringstream s;
    s << v;
    return s.str();
}

[[noreturn]] void fail(const std::string& what, const std::string& message)
{
    throw Error(what + ": " + message);
}

bool isNumber(const cv::FileNode& node) { return node.isInt() || node.isReal(); }

// A list of numbers ([1, 2, 3]) as a column of doubles; empty when `node` is not such a list.
cv::Mat numberList(const cv::FileNode& node, const std::string& what, const std::string& key)
{
    cv::Mat values(0, 1, CV_64F);
    for (const cv::FileNode& item : node) {
        if (!isNumber(item))
            fail(what, "'" + key + "' holds something that is not a number");
        values.push_back(item.real());
    }
    return values;
}

// Reads a matrix in any of the forms calibration files use: an OpenCV matrix
// (!!opencv-matrix / type_id), a ROS-style {rows, cols, data} map, or a plain list of numbers
// (returned as a column). Returns a CV_64F matrix.
cv::Mat readMatrix(const cv::FileNode& node, const std::string& what, const std::string& key)
{
    cv::Mat m;
    if (node.isSeq()) {
        m = numberList(node, what, key);
    } else if (node.isMap() && !node["data"].empty() && node["dt"].empty()) { // ROS camera_info
        const cv::FileNode rows = node["rows"], cols = node["cols"];
        if (!rows.isInt() || !cols.isInt())
            fail(what, "'" + key + "' has 'data' but no integer 'rows' and 'cols'");
        // In 64 bits: rows × cols of two ints overflows an int (and negative sizes are refused).
        const long long declared = static_cast<long long>(static_cast<int>(rows)) * static_cast<int>(cols);
        if (static_cast<int>(rows) < 1 || static_cast<int>(cols) < 1)
            fail(what, "'" + key + "' has rows = " + std::to_string(static_cast<int>(rows)) + ", cols = " +
                           std::to_string(static_cast<int>(cols)) + " (both must be at least 1)");
        m = numberList(node["data"], what, key);
        if (m.rows != declared)
            fail(what, "'" + key + "' has " + std::to_string(m.rows) + " numbers in 'data' for " +
                           std::to_string(static_cast<int>(rows)) + "x" + std::to_string(static_cast<int>(cols)));
        m = m.reshape(1, static_cast<int>(rows));
    } else if (node.isMap()) {
        // !!opencv-matrix: OpenCV allocates rows × cols before it reads 'data', so a header of
        // 65536 × 65536 would ask for 32 GB. The sizes must match the numbers actually there.
        const cv::FileNode rows = node["rows"], cols = node["cols"], data = node["data"];
        if (!rows.isInt() || !cols.isInt() || !data.isSeq())
            fail(what, "'" + key + "' needs integer 'rows', 'cols' and a 'data' list");
        const long long declared = static_cast<long long>(static_cast<int>(rows)) * static_cast<int>(cols);
        if (static_cast<int>(rows) < 1 || static_cast<int>(cols) < 1 || declared != static_cast<long long>(data.size()))
            fail(what, "'" + key + "' declares " + std::to_string(static_cast<int>(rows)) + "x" +
                           std::to_string(static_cast<int>(cols)) + " but holds " + std::to_string(data.size()) +
                           " numbers");
        try {
            node >> m;
        } catch (const cv::Exception& e) {
            fail(what, "'" + key + "' is not a readable matrix (" + e.err + ")");
        }
        if (m.empty())
            fail(what, "'" + key + "' is not a matrix");
        if (m.channels() != 1)
            fail(what, "'" + key + "' has " + std::to_string(m.channels()) + " channels, expected 1");
    } else {
        fail(what, "'" + key + "' is not a matrix or a list of numbers");
    }
    cv::Mat d;
    m.convertTo(d, CV_64F);
    return d;
}

// The first of `keys` present in the file (its name in `found`), or an empty node.
cv::FileNode firstOf(const cv::FileStorage& fs, std::initializer_list<const char*> keys, std::string& found)
{
    for (const char* key : keys) {
        cv::FileNode node = fs[key];
        if (!node.empty()) {
            found = key;
            return node;
        }
    }
    return {};
}

int readSize(const cv::FileStorage& fs, const char* key, const std::string& what)
{
    std::string name = "'";
    name.append(key).append("'"); // (built by appending: GCC 12 warns falsely on "…" + std::string)
    const cv::FileNode node = fs[key];
    if (node.empty())
        fail(what, "missing key " + name + " (the image size the camera was calibrated at)");
    if (!isNumber(node))
        fail(what, name + " is not a number");
    const double v = node.real();
    if (!(v >= 1) || v != std::floor(v) || v > 1e6)
        fail(what, name + " = " + formatNumber(v) + " is not a positive whole number of pixels");
    return static_cast<int>(v);
}

} // namespace

void validateCameraIntrinsics(const CameraIntrinsics& c, const std::string& what)
{
    for (int i = 0; i < 9; ++i)
        if (!std::isfinite(c.K.val[i]))
            fail(what, "camera_matrix has a non-finite entry (" + formatNumber(c.K.val[i]) + ")");
    if (!(c.fx() > 0) || !(c.fy() > 0))
        fail(what, "camera_matrix focal length fx = " + formatNumber(c.fx()) + ", fy = " + formatNumber(c.fy()) +
                       " must be positive");
    if (c.K(1, 0) != 0 || c.K(2, 0) != 0 || c.K(2, 1) != 0 || c.K(2, 2) != 1)
        fail(what, "camera_matrix is not of the form [fx s cx; 0 fy cy; 0 0 1] (transposed?)");
    const std::size_t n = c.distortion.size();
    if (n != 0 && n != 4 && n != 5 && n != 8 && n != 12 && n != 14)
        fail(what, "distortion_coefficients has " + std::to_string(n) + " values; OpenCV uses 4, 5, 8, 12 or 14");
    for (double d : c.distortion)
        if (!std::isfinite(d))
            fail(what, "distortion_coefficients has a non-finite value (" + formatNumber(d) + ")");
    if (c.width <= 0 || c.height <= 0)
        fail(what, "image size " + std::to_string(c.width) + "x" + std::to_string(c.height) + " is not positive");
}

CameraIntrinsics CameraIntrinsics::scaledTo(int new_width, int new_height) const
{
    const std::string what = "CameraIntrinsics::scaledTo(" + std::to_string(new_width) + ", " +
                             std::to_string(new_height) + ")";
    validateCameraIntrinsics(*this, what);
    if (new_width <= 0 || new_height <= 0)
        fail(what, "the new size must be positive");
    const double sx = static_cast<double>(new_width) / width;
    const double sy = static_cast<double>(new_height) / height;
    if (std::abs(sx / sy - 1.0) > 0.01)
        fail(what, "the aspect ratio differs from the calibrated " + std::to_string(width) + "x" +
                       std::to_string(height) + "; a cropped stream needs its own calibration");
    CameraIntrinsics out = *this;
    // Pixel centres sit at integer coordinates, so the image edges (at -0.5 and W - 0.5) are what
    // scales: u' + 0.5 = s (u + 0.5).
    out.K(0, 0) = sx * K(0, 0);
    out.K(0, 1) = sx * K(0, 1);
    out.K(0, 2) = sx * (K(0, 2) + 0.5) - 0.5;
    out.K(1, 1) = sy * K(1, 1);
    out.K(1, 2) = sy * (K(1, 2) + 0.5) - 0.5;
    out.width = new_width;
    out.height = new_height;
    return out;
}

static CameraIntrinsics parseCameraIntrinsics(const cv::FileStorage& fs, const std::string& path)
{

    CameraIntrinsics c;
    std::string key;
    const cv::FileNode k_node = firstOf(fs, {"camera_matrix", "K"}, key);
    if (k_node.empty())
        fail(path, "missing key 'camera_matrix' (or 'K')");
    cv::Mat k = readMatrix(k_node, path, key);
    if (k.total() == 9)
        k = k.reshape(1, 3);
    if (k.rows != 3 || k.cols != 3)
        fail(path, "'" + key + "' is " + std::to_string(k.rows) + "x" + std::to_string(k.cols) + ", expected 3x3");
    for (int r = 0; r < 3; ++r)
        for (int col = 0; col < 3; ++col)
            c.K(r, col) = k.at<double>(r, col);

    const cv::FileNode d_node = firstOf(fs, {"distortion_coefficients", "D"}, key);
    if (!d_node.empty()) {
        const cv::Mat d = readMatrix(d_node, path, key);
        if (d.rows != 1 && d.cols != 1)
            fail(path, "'" + key + "' is " + std::to_string(d.rows) + "x" + std::to_string(d.cols) +
                           ", expected one row or one column");
        const cv::Mat flat = d.reshape(1, 1);
        c.distortion.assign(flat.begin<double>(), flat.end<double>());
        // A file may hold zeros for "no distortion"; keep them, they are harmless.
    }

    c.width = readSize(fs, "image_width", path);
    c.height = readSize(fs, "image_height", path);
    validateCameraIntrinsics(c, path);
    return c;
}

CameraIntrinsics readCameraIntrinsics(const std::string& path)
{
    // Bounded size and nesting; OpenCV's exceptions on a file of the wrong shape name the file.
    return readCalibrationFile(path, "camera calibration file",
                               [&](const cv::FileStorage& fs) { return parseCameraIntrinsics(fs, path); });
}

void writeCameraIntrinsics(const std::string& path, const CameraIntrinsics& c)
{
    const std::string ext = lowerExtension(path);
    if (ext != ".yml" && ext != ".yaml" && ext != ".xml" && ext != ".json")
        fail(path, "unknown calibration file extension '" + ext + "' (use .yml, .yaml, .xml or .json)");
    validateCameraIntrinsics(c, path);
    const std::filesystem::path parent = std::filesystem::path(path).parent_path();
    std::error_code ec;
    if (!parent.empty() && !std::filesystem::is_directory(parent, ec))
        fail(path, "cannot be written: the folder " + parent.string() + " does not exist");
    try {
        cv::FileStorage fs(path, cv::FileStorage::WRITE);
        if (!fs.isOpened())
            fail(path, "cannot be opened for writing");
        fs << "image_width" << c.width << "image_height" << c.height;
        fs << "camera_matrix" << cv::Mat(c.K);
        if (!c.distortion.empty())
            fs << "distortion_coefficients" << cv::Mat(c.distortion); // N×1, as OpenCV's sample writes it
        fs.release();
    } catch (const cv::Exception& e) {
        fail(path, "cannot be written (" + e.err + ")");
    }
}

} // namespace lumis
