// Point cloud I/O (PLY ASCII/binary, XYZ) and depth back-projection.
// PLY: the header is parsed into elements and properties; every element that is not "vertex" is
// skipped (lists included), so faces or custom elements in a file do not stop a read. Integer
// colours are 8/16-bit sRGB and are decoded to linear; float colours are taken as linear.
// A "comment sensor x y z" line (written by writePointCloud) restores PointCloud::sensor.
#include "core/geometry/point_cloud.hpp"

#include "core/error.hpp"
#include "core/image/color.hpp"
#include "core/io/file_io.hpp"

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

enum class Scalar { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

bool parseScalar(const std::string& s, Scalar& out)
{
    static const std::pair<const char*, Scalar> names[] = {
        {"char", Scalar::Int8},     {"int8", Scalar::Int8},      {"uchar", Scalar::UInt8},
        {"uint8", Scalar::UInt8},   {"short", Scalar::Int16},    {"int16", Scalar::Int16},
        {"ushort", Scalar::UInt16}, {"uint16", Scalar::UInt16},  {"int", Scalar::Int32},
        {"int32", Scalar::Int32},   {"uint", Scalar::UInt32},    {"uint32", Scalar::UInt32},
        {"float", Scalar::Float32}, {"float32", Scalar::Float32}, {"double", Scalar::Float64},
        {"float64", Scalar::Float64}};
    for (const auto& [name, type] : names)
        if (s == name) { out = type; return true; }
    return false;
}

std::size_t scalarSize(Scalar t)
{
    switch (t) {
    case Scalar::Int8: case Scalar::UInt8: return 1;
    case Scalar::Int16: case Scalar::UInt16: return 2;
    case Scalar::Int32: case Scalar::UInt32: case Scalar::Float32: return 4;
    case Scalar::Float64: return 8;
    }
    return 0;
}

// The largest value of an integer type (colour normalisation); 0 for floats.
double integerMax(Scalar t)
{
    switch (t) {
    case Scalar::Int8: return 127.0;
    case Scalar::UInt8: return 255.0;
    case Scalar::Int16: return 32767.0;
    case Scalar::UInt16: return 65535.0;
    case Scalar::Int32: return 2147483647.0;
    case Scalar::UInt32: return 4294967295.0;
    default: return 0.0;
    }
}

template <typename T> T loadAs(const unsigned char* p, bool swap)
{
    unsigned char b[sizeof(T)];
    std::memcpy(b, p, sizeof(T));
    if (swap) std::reverse(b, b + sizeof(T));
    T v;
    std::memcpy(&v, b, sizeof(T));
    return v;
}

double loadScalar(const unsigned char* p, Scalar t, bool swap)
{
    switch (t) {
    case Scalar::Int8: return loadAs<std::int8_t>(p, swap);
    case Scalar::UInt8: return loadAs<std::uint8_t>(p, swap);
    case Scalar::Int16: return loadAs<std::int16_t>(p, swap);
    case Scalar::UInt16: return loadAs<std::uint16_t>(p, swap);
    case Scalar::Int32: return loadAs<std::int32_t>(p, swap);
    case Scalar::UInt32: return loadAs<std::uint32_t>(p, swap);
    case Scalar::Float32: return static_cast<double>(loadAs<float>(p, swap));
    case Scalar::Float64: return loadAs<double>(p, swap);
    }
    return 0.0;
}

struct PlyProperty {
    std::string name;
    Scalar type = Scalar::Float32;
    bool is_list = false;
    Scalar count_type = Scalar::UInt8;
};

struct PlyElement {
    std::string name;
    long long count = 0;
    std::vector<PlyProperty> properties;
};

// Where x y z / nx ny nz / red green blue sit among the vertex properties (-1 = absent).
struct VertexLayout {
    int xyz[3] = {-1, -1, -1};
    int normal[3] = {-1, -1, -1};
    int color[3] = {-1, -1, -1};
};

bool parseDouble(const std::string& token, double& out)
{
    if (token.empty()) return false;
    char* end = nullptr;
    out = std::strtod(token.c_str(), &end);
    return end == token.c_str() + token.size();
}

std::vector<std::string> splitTokens(const std::string& line)
{
    std::vector<std::string> tokens;
    std::string cur;
    for (const char c : line) {
        if (std::isspace(static_cast<unsigned char>(c)) || c == ',') {
            if (!cur.empty()) tokens.push_back(std::move(cur)), cur.clear();
        } else {
            cur += c;
        }
    }
    if (!cur.empty()) tokens.push_back(std::move(cur));
    return tokens;
}

bool readSensorComment(const std::vector<std::string>& t, std::size_t first, glm::dvec3& sensor)
{
    if (t.size() != first + 4 || t[first] != "sensor") return false;
    glm::dvec3 s;
    for (int i = 0; i < 3; ++i)
        if (!parseDouble(t[first + 1 + static_cast<std::size_t>(i)], s[i])) return false;
    sensor = s;
    return true;
}

// Appends one vertex from its property values; drops (and counts) non-finite ones.
void addVertex(const std::vector<double>& v, const VertexLayout& lay, const std::vector<PlyProperty>& props,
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
    cloud.points.push_back(p);
    if (has_normal) {
        const double len = glm::length(n);
        cloud.normals.push_back(len > 0.0 ? n / len : n);
    }
    if (lay.color[0] >= 0) {
        glm::vec3 c;
        for (int i = 0; i < 3; ++i) {
            const std::size_t k = static_cast<std::size_t>(lay.color[i]);
            const double maxv = integerMax(props[k].type);
            const double value = v[k];
            c[i] = maxv > 0.0 ? color::srgbToLinear(static_cast<float>(std::clamp(value / maxv, 0.0, 1.0)))
                              : static_cast<float>(value);
        }
        cloud.colors.push_back(c);
    }
    ++rep.read;
}

PointCloud readPly(const std::string& path, std::ifstream& in, PointCloudReport& rep)
{
    auto fail = [&](const std::string& what) { return Error(path + ": " + what); };
    PointCloud cloud;
    std::string line;
    int line_no = 1; // "ply" was line 1
    enum class Format { Ascii, Little, Big } format = Format::Ascii;
    bool have_format = false, have_end = false;
    std::vector<PlyElement> elements;
    while (std::getline(in, line)) {
        ++line_no;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        const std::vector<std::string> t = splitTokens(line);
        if (t.empty()) continue;
        const std::string where = "PLY header line " + std::to_string(line_no) + ": ";
        if (t[0] == "end_header") { have_end = true; break; }
        if (t[0] == "comment" || t[0] == "obj_info") {
            readSensorComment(t, 1, cloud.sensor);
        } else if (t[0] == "format") {
            if (t.size() < 2) throw fail(where + "format without a name");
            if (t[1] == "ascii") format = Format::Ascii;
            else if (t[1] == "binary_little_endian") format = Format::Little;
            else if (t[1] == "binary_big_endian") format = Format::Big;
            else throw fail(where + "unknown format '" + t[1] + "'");
            have_format = true;
        } else if (t[0] == "element") {
            char* end = nullptr;
            const long long count = t.size() == 3 ? std::strtoll(t[2].c_str(), &end, 10) : -1;
            if (t.size() != 3 || end != t[2].c_str() + t[2].size() || count < 0)
                throw fail(where + "bad element line '" + line + "'");
            elements.push_back({t[1], count, {}});
        } else if (t[0] == "property") {
            if (elements.empty()) throw fail(where + "property before any element");
            PlyProperty prop;
            bool ok = false;
            if (t.size() == 5 && t[1] == "list") {
                prop.is_list = true;
                ok = parseScalar(t[2], prop.count_type) && parseScalar(t[3], prop.type) &&
                     integerMax(prop.count_type) > 0.0;
                prop.name = t[4];
            } else if (t.size() == 3) {
                ok = parseScalar(t[1], prop.type);
                prop.name = t[2];
            }
            if (!ok) throw fail(where + "bad property '" + line + "' of element '" + elements.back().name + "'");
            elements.back().properties.push_back(prop);
        } else {
            throw fail(where + "unknown keyword '" + t[0] + "'");
        }
    }
    if (!have_end) throw fail("PLY header has no end_header");
    if (!have_format) throw fail("PLY header has no format line");

    const auto vertex_it = std::find_if(elements.begin(), elements.end(), [](const PlyElement& e) { return e.name == "vertex"; });
    if (vertex_it == elements.end()) throw fail("PLY file has no 'vertex' element");
    VertexLayout lay;
    const char* names[3][3] = {{"x", "y", "z"}, {"nx", "ny", "nz"}, {"red", "green", "blue"}};
    int* slots[3] = {lay.xyz, lay.normal, lay.color};
    for (std::size_t i = 0; i < vertex_it->properties.size(); ++i)
        for (int g = 0; g < 3; ++g)
            for (int k = 0; k < 3; ++k)
                if (vertex_it->properties[i].name == names[g][k]) {
                    if (vertex_it->properties[i].is_list)
                        throw fail("vertex property '" + vertex_it->properties[i].name + "' is a list");
                    slots[g][k] = static_cast<int>(i);
                }
    for (int k = 0; k < 3; ++k)
        if (lay.xyz[k] < 0) throw fail(std::string("vertex element has no property '") + names[0][k] + "'");
    for (int g = 1; g < 3; ++g) { // normals and colours are all three or ignored
        const bool all = slots[g][0] >= 0 && slots[g][1] >= 0 && slots[g][2] >= 0;
        if (!all) slots[g][0] = slots[g][1] = slots[g][2] = -1;
    }
    cloud.points.reserve(static_cast<std::size_t>(std::min<long long>(vertex_it->count, 1 << 24)));

    std::vector<double> values;
    if (format == Format::Ascii) {
        for (const PlyElement& e : elements) {
            for (long long i = 0; i < e.count; ++i) {
                std::string row;
                do {
                    if (!std::getline(in, row))
                        throw fail("truncated data: element '" + e.name + "' ends after " + std::to_string(i) +
                                   " of " + std::to_string(e.count) + " items");
                    ++line_no;
                } while (row.find_first_not_of(" \t\r") == std::string::npos);
                if (&e != &*vertex_it) continue;
                const std::vector<std::string> t = splitTokens(row);
                values.assign(e.properties.size(), 0.0);
                std::size_t k = 0;
                for (std::size_t p = 0; p < e.properties.size(); ++p) {
                    double v = 0.0;
                    if (k >= t.size() || !parseDouble(t[k++], v))
                        throw fail("line " + std::to_string(line_no) + ": bad or missing value for vertex property '" +
                                   e.properties[p].name + "'");
                    if (e.properties[p].is_list) k += static_cast<std::size_t>(std::max(0.0, v)); // skip the items
                    values[p] = v;
                }
                if (k > t.size())
                    throw fail("line " + std::to_string(line_no) + ": vertex list shorter than its count");
                addVertex(values, lay, e.properties, cloud, rep);
            }
        }
        return cloud;
    }

    const std::vector<unsigned char> data{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    const bool swap = (format == Format::Big) != (std::endian::native == std::endian::big);
    std::size_t pos = 0;
    for (const PlyElement& e : elements) {
        const bool is_vertex = &e == &*vertex_it;
        auto truncated = [&](long long i) {
            return fail("truncated data: element '" + e.name + "' ends after " + std::to_string(i) + " of " +
                        std::to_string(e.count) + " items");
        };
        for (long long i = 0; i < e.count; ++i) {
            values.assign(e.properties.size(), 0.0);
            for (std::size_t p = 0; p < e.properties.size(); ++p) {
                const PlyProperty& prop = e.properties[p];
                if (prop.is_list) {
                    const std::size_t cs = scalarSize(prop.count_type);
                    if (data.size() - pos < cs) throw truncated(i);
                    const double n = loadScalar(&data[pos], prop.count_type, swap);
                    pos += cs;
                    const std::size_t bytes = static_cast<std::size_t>(std::max(0.0, n)) * scalarSize(prop.type);
                    if (data.size() - pos < bytes) throw truncated(i);
                    pos += bytes;
                } else {
                    const std::size_t s = scalarSize(prop.type);
                    if (data.size() - pos < s) throw truncated(i);
                    values[p] = loadScalar(&data[pos], prop.type, swap);
                    pos += s;
                }
            }
            if (is_vertex) addVertex(values, lay, e.properties, cloud, rep);
        }
    }
    return cloud;
}

PointCloud readXyz(const std::string& path, std::ifstream& in, PointCloudReport& rep)
{
    PointCloud cloud;
    std::string line;
    int line_no = 0;
    std::size_t columns = 0;
    std::vector<double> values;
    while (std::getline(in, line)) {
        ++line_no;
        const std::size_t hash = line.find('#');
        const std::vector<std::string> t = splitTokens(line.substr(0, hash));
        if (hash != std::string::npos) readSensorComment(splitTokens(line.substr(hash + 1)), 0, cloud.sensor);
        if (t.empty()) continue;
        const std::string where = path + ": line " + std::to_string(line_no) + ": ";
        if (t.size() != 3 && t.size() != 6)
            throw Error(where + "expected 3 (x y z) or 6 (x y z nx ny nz) numbers, found " + std::to_string(t.size()));
        if (columns == 0) columns = t.size();
        if (t.size() != columns)
            throw Error(where + std::to_string(t.size()) + " numbers, earlier lines had " + std::to_string(columns));
        values.assign(t.size(), 0.0);
        for (std::size_t i = 0; i < t.size(); ++i)
            if (!parseDouble(t[i], values[i])) throw Error(where + "'" + t[i] + "' is not a number");
        static const std::vector<PlyProperty> no_props;
        VertexLayout lay;
        lay.xyz[0] = 0, lay.xyz[1] = 1, lay.xyz[2] = 2;
        if (columns == 6) lay.normal[0] = 3, lay.normal[1] = 4, lay.normal[2] = 5;
        addVertex(values, lay, no_props, cloud, rep);
    }
    return cloud;
}

std::string lowerExtension(const std::string& path)
{
    const std::size_t dot = path.find_last_of('.');
    const std::size_t slash = path.find_last_of("/\\");
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return {};
    std::string ext = path.substr(dot + 1);
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return ext;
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
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path + ": cannot open the point cloud file");
    PointCloudReport rep;
    std::string first;
    std::getline(in, first);
    if (!first.empty() && first.back() == '\r') first.pop_back();
    PointCloud cloud;
    if (first == "ply") {
        cloud = readPly(path, in, rep);
    } else if (lowerExtension(path) == "xyz" || lowerExtension(path) == "txt") {
        in.clear();
        in.seekg(0);
        cloud = readXyz(path, in, rep);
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
    if (ext == "ply") {
        head << "ply\nformat binary_little_endian 1.0\ncomment written by lumis\n"
             << "comment sensor " << s.x << ' ' << s.y << ' ' << s.z << "\nelement vertex " << n
             << "\nproperty double x\nproperty double y\nproperty double z\n";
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
    } else if (ext == "xyz") {
        head << "# written by lumis: x y z" << (cloud.normals.empty() ? "" : " nx ny nz") << "\n# sensor " << s.x
             << ' ' << s.y << ' ' << s.z << '\n';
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
            cloud.points.push_back(rt * (cam - camera.translation));
            ++rep.read;
        }
    }
    if (report) *report = rep;
    return cloud;
}

} // namespace lumis
