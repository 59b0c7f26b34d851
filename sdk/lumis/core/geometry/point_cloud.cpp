// Point cloud I/O (PLY ASCII/binary, XYZ) and depth back-projection.
// PLY: the header is parsed into elements and properties; every element that is not "vertex" is
// skipped (lists included), so faces or custom elements in a file do not stop a read. Integer
// colours are 8/16-bit sRGB and are decoded to linear; float colours are taken as linear.
// A "comment sensor x y z" line (written by writePointCloud) restores PointCloud::sensor.
#include <lumis/core/geometry/point_cloud.hpp>

#include <lumis/core/error.hpp>
#include <lumis/core/geometry/detail/ply_format.hpp>
#include <lumis/core/image/color.hpp>
#include <lumis/core/io/file_io.hpp>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

namespace lumis {
namespace {

// Where x y z / nx ny nz / red green blue sit among the vertex properties (-1 = absent).
struct VertexLayout {
    int xyz[3] = {-1, -1, -1};
    int normal[3] = {-1, -1, -1};
    int color[3] = {-1, -1, -1};
};

// Appends one vertex from its property values; drops (and counts) non-finite and absurd ones.
void addVertex(const std::vector<double>& v, const VertexLayout& lay, const std::vector<ply::Property>* props,
               PointCloud& cloud, PointCloudReport& rep)
{
    const glm::dvec3 p(v[static_cast<std::size_t>(lay.xyz[0])], v[static_cast<std::size_t>(lay.xyz[1])],
                       v[static_cast<std::size_t>(lay.xyz[2])]);
    glm::dvec3 n(0.0);
    const bool has_normal = lay.normal[0] >= 0;
    if (has_normal)
        for (int i = 0; i < 3; ++i) n[i] = v[static_cast<std::size_t>(lay.normal[i])];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) ||
        (has_normal && !(std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z)))) {
        ++rep.skipped_nonfinite;
        return;
    }
    if (!usablePoint(p)) {
        ++rep.skipped_out_of_range;
        return;
    }
    cloud.points.push_back(p);
    if (has_normal) {
        const double len = glm::length(n);
        cloud.normals.push_back(len > 0.0 && std::isfinite(len) ? n / len : glm::dvec3(0.0));
    }
    if (lay.color[0] >= 0) {
        glm::vec3 c;
        for (int i = 0; i < 3; ++i) {
            const std::size_t k = static_cast<std::size_t>(lay.color[i]);
            const double maxv = props ? ply::integerMax((*props)[k].type) : 0.0;
            const double value = v[k];
            c[i] = maxv > 0.0 ? color::srgbToLinear(static_cast<float>(std::clamp(value / maxv, 0.0, 1.0)))
                              : static_cast<float>(std::clamp(std::isfinite(value) ? value : 0.0, -1e30, 1e30));
        }
        cloud.colors.push_back(c);
    }
    ++rep.read;
}

PointCloud readPly(const std::string& path, std::string_view bytes, PointCloudReport& rep)
{
    auto fail = [&](const std::string& what) { return Error(path + ": " + what); };
    const ply::Header header = ply::parseHeader(bytes, path);
    PointCloud cloud;
    cloud.sensor = header.sensor;
    cloud.sensor_known = header.has_sensor;
    const int vertex_index = header.elementIndex("vertex");
    if (vertex_index < 0) throw fail("PLY file has no 'vertex' element");
    const ply::Element& vertex = header.elements[static_cast<std::size_t>(vertex_index)];
    VertexLayout lay;
    const char* names[3][3] = {{"x", "y", "z"}, {"nx", "ny", "nz"}, {"red", "green", "blue"}};
    int* slots[3] = {lay.xyz, lay.normal, lay.color};
    for (std::size_t i = 0; i < vertex.properties.size(); ++i)
        for (int g = 0; g < 3; ++g)
            for (int k = 0; k < 3; ++k)
                if (vertex.properties[i].name == names[g][k]) {
                    if (vertex.properties[i].is_list)
                        throw fail("vertex property '" + vertex.properties[i].name + "' is a list");
                    slots[g][k] = static_cast<int>(i);
                }
    for (int k = 0; k < 3; ++k)
        if (lay.xyz[k] < 0) throw fail(std::string("vertex element has no property '") + names[0][k] + "'");
    for (int g = 1; g < 3; ++g) { // normals and colours are all three or ignored
        const bool all = slots[g][0] >= 0 && slots[g][1] >= 0 && slots[g][2] >= 0;
        if (!all) slots[g][0] = slots[g][1] = slots[g][2] = -1;
    }
    cloud.points.reserve(vertex.count); // bounded by the file's size (parseHeader)
    const auto wanted = static_cast<std::size_t>(vertex_index);
    ply::readBody(
        header, bytes, path, [&](std::size_t e) { return e == wanted; },
        [&](std::size_t, const ply::Item& item) { addVertex(item.values, lay, &vertex.properties, cloud, rep); });
    return cloud;
}

// "# sensor x y z" (written by writePointCloud) anywhere in a comment.
bool readSensorComment(const std::vector<std::string_view>& t, glm::dvec3& sensor)
{
    if (t.size() != 4 || t[0] != "sensor") return false;
    glm::dvec3 s;
    for (int i = 0; i < 3; ++i)
        if (!ply::parseDouble(t[1 + static_cast<std::size_t>(i)], s[i]) || !std::isfinite(s[i])) return false;
    sensor = s;
    return true;
}

PointCloud readXyz(const std::string& path, std::string_view bytes, PointCloudReport& rep)
{
    PointCloud cloud;
    cloud.sensor_known = false;
    int line_no = 0;
    std::size_t columns = 0;
    std::vector<double> values;
    VertexLayout lay;
    lay.xyz[0] = 0, lay.xyz[1] = 1, lay.xyz[2] = 2;
    std::size_t pos = 0;
    while (pos < bytes.size()) {
        const std::size_t end = std::min(bytes.find('\n', pos), bytes.size());
        const std::string_view line = bytes.substr(pos, end - pos);
        pos = end + 1;
        ++line_no;
        const std::size_t hash = line.find('#');
        const std::vector<std::string_view> t = ply::splitTokens(line.substr(0, hash));
        if (hash != std::string_view::npos && readSensorComment(ply::splitTokens(line.substr(hash + 1)), cloud.sensor))
            cloud.sensor_known = true;
        if (t.empty()) continue;
        auto where = [&] { return path + ": line " + std::to_string(line_no) + ": "; }; // built only for an error
        if (t.size() != 3 && t.size() != 6)
            throw Error(where() + "expected 3 (x y z) or 6 (x y z nx ny nz) numbers, found " + std::to_string(t.size()));
        if (columns == 0) {
            columns = t.size();
            if (columns == 6) lay.normal[0] = 3, lay.normal[1] = 4, lay.normal[2] = 5;
        }
        if (t.size() != columns)
            throw Error(where() + std::to_string(t.size()) + " numbers, earlier lines had " + std::to_string(columns));
        values.assign(t.size(), 0.0);
        for (std::size_t i = 0; i < t.size(); ++i)
            if (!ply::parseDouble(t[i], values[i])) throw Error(where() + "'" + std::string(t[i]) + "' is not a number");
        addVertex(values, lay, nullptr, cloud, rep);
    }
    return cloud;
}

template <typename T> void storeLittle(std::string& out, T v)
{
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if (std::endian::native == std::endian::big) std::reverse(b, b + sizeof(T));
    out.append(b, sizeof(T));
}

} // namespace

PointCloud readPointCloud(const std::string& path, PointCloudReport* report)
{
    const std::string bytes = readFileBytes(path, kMaxPointCloudFileBytes, "point cloud");
    PointCloudReport rep;
    const std::string_view view(bytes);
    const std::size_t eol = view.find('\n');
    std::string_view first = view.substr(0, eol == std::string_view::npos ? view.size() : eol);
    if (!first.empty() && first.back() == '\r') first.remove_suffix(1);
    PointCloud cloud;
    if (first == "ply") {
        cloud = readPly(path, view, rep);
    } else if (lowerExtension(path) == ".xyz" || lowerExtension(path) == ".txt") {
        cloud = readXyz(path, view, rep);
    } else {
        throw Error(path + ": neither a PLY file (no 'ply' magic line) nor an .xyz file");
    }
    if (report) *report = rep;
    return cloud;
}

void writePointCloud(const std::string& path, const PointCloud& cloud)
{
    const std::size_t n = cloud.points.size();
    if (!cloud.normals.empty() && cloud.normals.size() != n)
        throw Error(path + ": cloud has " + std::to_string(cloud.normals.size()) + " normals for " + std::to_string(n) + " points");
    if (!cloud.colors.empty() && cloud.colors.size() != n)
        throw Error(path + ": cloud has " + std::to_string(cloud.colors.size()) + " colours for " + std::to_string(n) + " points");
    const std::string ext = lowerExtension(path);
    std::string out;
    const glm::dvec3 s = cloud.sensor;
    std::ostringstream head;
    head.precision(17);
    if (ext == ".ply") {
        // The sensor line only when it is known: read back, it would claim a sensor at the origin.
        head << "ply\nformat binary_little_endian 1.0\ncomment written by lumis\n";
        if (cloud.sensor_known)
            head << "comment sensor " << s.x << ' ' << s.y << ' ' << s.z << '\n';
        head << "element vertex " << n << "\nproperty double x\nproperty double y\nproperty double z\n";
        if (!cloud.normals.empty()) head << "property float nx\nproperty float ny\nproperty float nz\n";
        if (!cloud.colors.empty()) head << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
        head << "end_header\n";
        out = head.str();
        for (std::size_t i = 0; i < n; ++i) {
            for (int k = 0; k < 3; ++k) storeLittle(out, cloud.points[i][k]);
            if (!cloud.normals.empty())
                for (int k = 0; k < 3; ++k) storeLittle(out, static_cast<float>(cloud.normals[i][k]));
            if (!cloud.colors.empty())
                for (int k = 0; k < 3; ++k) {
                    const float c = color::linearToSrgb(std::clamp(cloud.colors[i][k], 0.0f, 1.0f));
                    storeLittle(out, static_cast<std::uint8_t>(std::lround(c * 255.0f)));
                }
        }
    } else if (ext == ".xyz") {
        head << "# written by lumis: x y z" << (cloud.normals.empty() ? "" : " nx ny nz") << '\n';
        if (cloud.sensor_known)
            head << "# sensor " << s.x << ' ' << s.y << ' ' << s.z << '\n';
        for (std::size_t i = 0; i < n; ++i) {
            const glm::dvec3& p = cloud.points[i];
            head << p.x << ' ' << p.y << ' ' << p.z;
            if (!cloud.normals.empty())
                head << ' ' << cloud.normals[i].x << ' ' << cloud.normals[i].y << ' ' << cloud.normals[i].z;
            head << '\n';
        }
        out = head.str();
    } else {
        throw Error(path + ": unknown point cloud extension (write .ply or .xyz)");
    }
    writeFileAtomically(path, out); // a failure leaves the old file, never half a cloud
}

PointCloud pointsFromDepth(const cv::Mat& depth, const PinholeCamera& camera, int stride, PointCloudReport* report)
{
    if (depth.empty()) throw Error("pointsFromDepth: the depth image is empty");
    if (depth.type() != CV_32FC1 && depth.type() != CV_16UC1)
        throw Error("pointsFromDepth: depth must be CV_32FC1 (metres) or CV_16UC1 (millimetres)");
    if (stride < 1) throw Error("pointsFromDepth: stride must be at least 1");
    if (!(camera.fx > 0.0) || !(camera.fy > 0.0)) throw Error("pointsFromDepth: camera focal lengths must be positive");
    if ((camera.width != 0 || camera.height != 0) && (camera.width != depth.cols || camera.height != depth.rows))
        throw Error("pointsFromDepth: depth image is " + std::to_string(depth.cols) + "x" + std::to_string(depth.rows) +
                    " but the camera is " + std::to_string(camera.width) + "x" + std::to_string(camera.height));
    // x_cam = R x_world + t  ⇒  x_world = Rᵀ (x_cam − t); the camera centre is −Rᵀ t.
    const glm::dmat3 rt = glm::transpose(camera.rotation);
    PointCloud cloud;
    cloud.sensor = -(rt * camera.translation);
    PointCloudReport rep;
    cloud.points.reserve(static_cast<std::size_t>((depth.rows / stride + 1) * (depth.cols / stride + 1)));
    const bool metres = depth.type() == CV_32FC1;
    for (int v = 0; v < depth.rows; v += stride) {
        for (int u = 0; u < depth.cols; u += stride) {
            const double d = metres ? static_cast<double>(depth.at<float>(v, u)) : depth.at<std::uint16_t>(v, u) * 1e-3;
            if (!std::isfinite(d)) { ++rep.skipped_nonfinite; continue; }
            if (d <= 0.0) continue; // no depth
            const glm::dvec3 cam((u - camera.cx) / camera.fx * d, (v - camera.cy) / camera.fy * d, d);
            const glm::dvec3 world = rt * (cam - camera.translation);
            if (!usablePoint(world)) { ++rep.skipped_out_of_range; continue; }
            cloud.points.push_back(world);
            ++rep.read;
        }
    }
    if (report) *report = rep;
    return cloud;
}

} // namespace lumis
