#include <lumis/core/tracking/camera_intrinsics.hpp>
#include <lumis/core/io/file_io.hpp>

#include <lumis/core/error.hpp>
#include <lumis/core/io/detail/calibration_node.hpp>
#include <lumis/core/tracking/detail/calibration_file.hpp>

#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <sstream>
#include <string_view>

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

// A key for messages, with the line its value starts on: "line 7: 'camera_matrix'".
std::string located(const CalibrationNode& node, const std::string& key)
{
    std::string name = node.line() > 0 ? "line " + std::to_string(node.line()) + ": '" : "'";
    return name.append(key).append("'");
}

// The numbers of a list ([1, 2, 3]) as a column of doubles. A lone number is a list of one (XML
// writes a one-element 'data' as a scalar).
cv::Mat numberList(const CalibrationNode& node, const std::string& what, const std::string& key)
{
    cv::Mat values(0, 1, CV_64F);
    if (node.isNumber()) {
        values.push_back(node.real());
        return values;
    }
    if (!node.isSeq())
        fail(what, key + " holds " + std::string(node.kindName()) + " where a list of numbers belongs");
    for (const CalibrationNode& item : node) {
        if (!item.isNumber())
            fail(what, key + " holds something that is not a number (line " + std::to_string(item.line()) + ")");
        values.push_back(item.real());
    }
    return values;
}

// rows × cols as a count, or -1 when either is past 2^30 (more than any 1 MiB file holds, and the
// product then stays far inside 64 bits).
long long declaredCount(std::int64_t rows, std::int64_t cols)
{
    constexpr std::int64_t kLargest = std::int64_t{1} << 30;
    return rows > kLargest || cols > kLargest ? -1 : static_cast<long long>(rows) * cols;
}

// OpenCV's element type of an !!opencv-matrix ("d", "f", "i", "3d"…): channels and depth letter.
struct ElementType {
    long channels = 1;
    char depth = 'd';
};

ElementType elementType(const CalibrationNode& dt, const std::string& what, const std::string& key)
{
    const std::string& s = dt.string();
    const std::size_t digits = s.find_first_not_of("0123456789");
    if (!dt.isString() || digits == std::string::npos || digits + 1 != s.size() || digits > 3 ||
        std::string_view("ucwsifd").find(s.back()) == std::string_view::npos)
        fail(what, key + " has dt = '" + s + "', not an OpenCV element type (u, c, w, s, i, f or d)");
    ElementType t;
    t.channels = digits == 0 ? 1 : std::stol(s.substr(0, digits));
    t.depth = s.back();
    return t;
}

// A value of an !!opencv-matrix as OpenCV stores it in its element type: rounded to float for
// 'f'; for the integer types it must be a whole number in range.
double storedValue(double v, char depth, const std::string& what, const std::string& key)
{
    if (depth == 'd')
        return v;
    if (depth == 'f')
        return static_cast<double>(static_cast<float>(v));
    const double lowest = depth == 'u' ? 0 : depth == 'c' ? -128 : depth == 'w' ? 0 : depth == 's' ? -32768 : -2147483648.0;
    const double highest = depth == 'u' ? 255 : depth == 'c' ? 127 : depth == 'w' ? 65535 : depth == 's' ? 32767 : 2147483647.0;
    if (!(v >= lowest && v <= highest) || v != std::floor(v))
        fail(what, key + " holds " + formatNumber(v) + ", not a whole number its dt '" + std::string(1, depth) +
                       "' can hold");
    return v;
}

// Reads a matrix in any of the forms calibration files use: an OpenCV matrix
// (!!opencv-matrix / type_id, or a map with rows, cols, dt and data), a ROS-style
// {rows, cols, data} map, or a plain list of numbers (returned as a column). Returns a CV_64F matrix.
cv::Mat readMatrix(const CalibrationNode& node, const std::string& what, const std::string& key)
{
    if (node.isSeq())
        return numberList(node, what, key);
    if (!node.isMap())
        fail(what, key + " is not a matrix or a list of numbers");
    const CalibrationNode &rows = node["rows"], &cols = node["cols"], &data = node["data"];
    const bool ros = !data.isNone() && node["dt"].isNone(); // ROS camera_info
    if (!rows.isInt() || !cols.isInt() || (!ros && !data.isSeq() && !data.isNumber()))
        fail(what, key + " " + (ros ? "has 'data' but no integer 'rows' and 'cols'" : "needs integer 'rows', 'cols' and a 'data' list"));
    const std::int64_t r = rows.integer(), c = cols.integer();
    const std::string size = std::to_string(r) + "x" + std::to_string(c);
    if (r < 1 || c < 1)
        fail(what, key + " has rows = " + std::to_string(r) + ", cols = " + std::to_string(c) +
                       " (both must be at least 1)");
    ElementType type;
    if (!ros) {
        type = elementType(node["dt"], what, key);
        if (type.channels != 1)
            fail(what, key + " has " + std::to_string(type.channels) + " channels, expected 1");
    }
    // rows × cols is checked against the numbers actually there before anything is allocated: a
    // header of 65536 × 65536 would ask for 32 GB.
    cv::Mat m = numberList(data, what, key);
    if (declaredCount(r, c) != static_cast<long long>(m.rows)) {
        if (ros)
            fail(what, key + " has " + std::to_string(m.rows) + " numbers in 'data' for " + size);
        fail(what, key + " declares " + size + " but holds " + std::to_string(m.rows) + " numbers");
    }
    for (int i = 0; i < m.rows; ++i)
        m.at<double>(i) = storedValue(m.at<double>(i), type.depth, what, key);
    return m.reshape(1, static_cast<int>(r));
}

// The first of `keys` present in the file (its name in `found`), or a None node.
const CalibrationNode& firstOf(const CalibrationNode& root, std::initializer_list<const char*> keys, std::string& found)
{
    for (const char* key : keys) {
        const CalibrationNode& node = root[key];
        if (!node.isNone()) {
            found = key;
            return node;
        }
    }
    return CalibrationNode::none();
}

int readSize(const CalibrationNode& root, const char* key, const std::string& what)
{
    std::string name = "'";
    name.append(key).append("'"); // (built by appending: GCC 12 warns falsely on "…" + std::string)
    const CalibrationNode& node = root[key];
    if (node.isNone())
        fail(what, "missing key " + name + " (the image size the camera was calibrated at)");
    name.insert(0, "line " + std::to_string(node.line()) + ": ");
    if (!node.isNumber())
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

static CameraIntrinsics parseCameraIntrinsics(const CalibrationNode& root, const std::string& path)
{
    CameraIntrinsics c;
    std::string key;
    const CalibrationNode& k_node = firstOf(root, {"camera_matrix", "K"}, key);
    if (k_node.isNone())
        fail(path, "missing key 'camera_matrix' (or 'K')");
    const std::string k_name = located(k_node, key);
    cv::Mat k = readMatrix(k_node, path, k_name);
    if (k.total() == 9)
        k = k.reshape(1, 3);
    if (k.rows != 3 || k.cols != 3)
        fail(path, k_name + " is " + std::to_string(k.rows) + "x" + std::to_string(k.cols) + ", expected 3x3");
    for (int r = 0; r < 3; ++r)
        for (int col = 0; col < 3; ++col)
            c.K(r, col) = k.at<double>(r, col);

    const CalibrationNode& d_node = firstOf(root, {"distortion_coefficients", "D"}, key);
    if (!d_node.isNone()) {
        const std::string d_name = located(d_node, key);
        const cv::Mat d = readMatrix(d_node, path, d_name);
        if (d.rows != 1 && d.cols != 1)
            fail(path, d_name + " is " + std::to_string(d.rows) + "x" + std::to_string(d.cols) +
                           ", expected one row or one column");
        const cv::Mat flat = d.reshape(1, 1);
        c.distortion.assign(flat.begin<double>(), flat.end<double>());
        // A file may hold zeros for "no distortion"; keep them, they are harmless.
    }

    c.width = readSize(root, "image_width", path);
    c.height = readSize(root, "image_height", path);
    validateCameraIntrinsics(c, path);
    return c;
}

CameraIntrinsics readCameraIntrinsics(const std::string& path)
{
    // Size, NUL bytes, syntax and nesting are checked by lumis' own parser; the root is a map.
    return parseCameraIntrinsics(readCalibrationTree(path, "camera calibration file"), path);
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
