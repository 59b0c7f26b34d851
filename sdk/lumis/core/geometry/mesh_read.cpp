// readMesh: lumis' own strict readers for OFF, OBJ and PLY (OpenMesh's readers crash or hang on
// some malformed headers, and reserve whatever a header declares). The file is read whole (at most
// kMaxMeshFileBytes); every declared count is bounded by what the bytes can hold before anything
// is reserved; polygons become triangle fans; triangles that repeat a vertex are dropped.
#include <lumis/core/geometry/mesh.hpp>

#include <lumis/core/error.hpp>
#include <lumis/core/geometry/coordinate_limits.hpp>
#include <lumis/core/geometry/detail/ply_format.hpp>
#include <lumis/core/io/file_io.hpp>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <climits>
#include <cmath>
#include <filesystem>
#include <string_view>

namespace lumis {
namespace {

// Lines of a text file with their numbers; '#' comments removed.
class Lines {
public:
    explicit Lines(std::string_view bytes) : bytes_(bytes) {}
    bool next(std::string_view& line)
    {
        if (pos_ >= bytes_.size()) return false;
        const std::size_t end = std::min(bytes_.find('\n', pos_), bytes_.size());
        line = bytes_.substr(pos_, end - pos_);
        pos_ = end + 1;
        ++number_;
        const std::size_t hash = line.find('#');
        if (hash != std::string_view::npos) line = line.substr(0, hash);
        return true;
    }
    // The next line with tokens; false at the end of the file.
    bool nextTokens(std::vector<std::string_view>& tokens)
    {
        std::string_view line;
        while (next(line)) {
            tokens = ply::splitTokens(line);
            if (!tokens.empty()) return true;
        }
        return false;
    }
    int number() const { return number_; }
    std::size_t left() const { return pos_ >= bytes_.size() ? 0 : bytes_.size() - pos_; }

private:
    std::string_view bytes_;
    std::size_t pos_ = 0;
    int number_ = 0;
};

bool parseWhole(std::string_view token, long long& out)
{
    const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), out);
    return ec == std::errc() && end == token.data() + token.size();
}

// A vertex index given as a number (PLY lists are decoded to doubles): a whole number in [0, n).
bool vertexIndex(double v, std::size_t vertex_count, int& out)
{
    if (!(v >= 0.0) || !(v < static_cast<double>(vertex_count)) || std::floor(v) != v) return false;
    out = static_cast<int>(v);
    return true;
}

void checkVertex(const glm::dvec3& p, std::size_t index, const std::string& where)
{
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        throw Error(where + "vertex " + std::to_string(index) + " has a NaN or infinite coordinate");
    if (!usablePoint(p))
        throw Error(where + "vertex " + std::to_string(index) + " has a coordinate beyond ±1e9 m (kMaxPointCoordinate)");
}

// A polygon as a triangle fan; triangles that repeat a vertex are dropped (no area, and OpenMesh
// refuses them later).
void addPolygon(const std::vector<int>& corners, Mesh& mesh)
{
    for (std::size_t i = 1; i + 1 < corners.size(); ++i) {
        const std::array<int, 3> t = {corners[0], corners[i], corners[i + 1]};
        if (t[0] != t[1] && t[1] != t[2] && t[0] != t[2]) mesh.triangles.push_back(t);
    }
}

Mesh readOff(const std::string& path, std::string_view bytes)
{
    Lines lines(bytes);
    std::vector<std::string_view> t;
    auto where = [&] { return path + ": OFF line " + std::to_string(lines.number()) + ": "; };
    if (!lines.nextTokens(t)) throw Error(path + ": the file has no OFF header");
    const std::string_view keyword = t[0];
    const bool is_off = keyword.size() >= 3 && keyword.substr(keyword.size() - 3) == "OFF" &&
                        keyword.substr(0, keyword.size() - 3).find_first_not_of("STCN") == std::string_view::npos;
    if (!is_off) throw Error(where() + "'" + std::string(keyword) + "' is not an OFF header (OFF, COFF, NOFF, STOFF …)");
    const bool with_normals = keyword.find('N') != std::string_view::npos;
    std::vector<std::string_view> counts(t.begin() + 1, t.end());
    if (!counts.empty() && counts[0] == "BINARY") throw Error(where() + "binary OFF is not supported; use ASCII OFF, PLY or OBJ");
    if (counts.empty() && !lines.nextTokens(counts)) throw Error(path + ": OFF header without the vertex and face counts");
    long long nv = -1, nf = -1, ne = 0;
    if (counts.size() < 2 || counts.size() > 3 || !parseWhole(counts[0], nv) || !parseWhole(counts[1], nf) ||
        (counts.size() == 3 && !parseWhole(counts[2], ne)) || nv < 0 || nf < 0 || ne < 0)
        throw Error(where() + "expected the counts 'VERTICES FACES [EDGES]' as whole numbers >= 0");
    // A vertex line takes at least 6 bytes ("0 0 0\n"), a face line at least 8 ("3 0 1 2\n"); the
    // last newline may be missing.
    const auto left = static_cast<long long>(lines.left()) + 1;
    if (nv > left / 6 || nf > (left - 6 * nv) / 8 || nv > INT_MAX)
        throw Error(where() + "declares " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
                    " faces, more than the " + std::to_string(left) + " bytes that follow can hold");
    if (nv == 0) throw Error(path + ": the mesh has no vertices");
    Mesh mesh;
    mesh.vertices.reserve(static_cast<std::size_t>(nv));
    if (with_normals) mesh.normals.reserve(static_cast<std::size_t>(nv));
    for (long long i = 0; i < nv; ++i) {
        if (!lines.nextTokens(t))
            throw Error(path + ": truncated OFF: " + std::to_string(i) + " of " + std::to_string(nv) + " vertices");
        const std::size_t needed = with_normals ? 6 : 3;
        double v[6] = {};
        if (t.size() < needed) throw Error(where() + "a vertex needs " + std::to_string(needed) + " numbers");
        for (std::size_t k = 0; k < needed; ++k)
            if (!ply::parseDouble(t[k], v[k])) throw Error(where() + "'" + std::string(t[k]) + "' is not a number");
        const glm::dvec3 p(v[0], v[1], v[2]);
        checkVertex(p, static_cast<std::size_t>(i), where());
        mesh.vertices.push_back(p);
        if (with_normals) mesh.normals.emplace_back(v[3], v[4], v[5]);
    }
    std::vector<int> corners;
    for (long long f = 0; f < nf; ++f) {
        if (!lines.nextTokens(t))
            throw Error(path + ": truncated OFF: " + std::to_string(f) + " of " + std::to_string(nf) + " faces");
        long long n = 0;
        if (!parseWhole(t[0], n) || n < 3 || n > static_cast<long long>(t.size()) - 1)
            throw Error(where() + "face " + std::to_string(f) + ": '" + std::string(t[0]) +
                        "' is not a corner count of at least 3 that the line holds");
        corners.clear();
        for (long long k = 1; k <= n; ++k) {
            long long idx = -1;
            if (!parseWhole(t[static_cast<std::size_t>(k)], idx) || idx < 0 || idx >= nv)
                throw Error(where() + "face " + std::to_string(f) + ": vertex index '" +
                            std::string(t[static_cast<std::size_t>(k)]) + "' is not in [0, " + std::to_string(nv) + ")");
            corners.push_back(static_cast<int>(idx));
        }
        addPolygon(corners, mesh);
    }
    return mesh;
}

// One "v/t/n" reference of an OBJ face, resolved to 0-based indices (−1 = not given); negative
// references count back from the last one defined so far.
bool objReference(std::string_view token, long long vertices, long long normals, long long& v, long long& n)
{
    const std::size_t slash = token.find('/');
    if (!parseWhole(token.substr(0, slash), v) || v == 0) return false;
    v = v > 0 ? v - 1 : vertices + v;
    n = -1;
    if (slash == std::string_view::npos) return v >= 0;
    const std::size_t second = token.find('/', slash + 1);
    if (second == std::string_view::npos) return v >= 0; // v/t
    const std::string_view normal = token.substr(second + 1);
    if (normal.empty()) return v >= 0;
    if (!parseWhole(normal, n) || n == 0) return false;
    n = n > 0 ? n - 1 : normals + n;
    return v >= 0 && n >= 0;
}

Mesh readObj(const std::string& path, std::string_view bytes)
{
    Lines lines(bytes);
    std::vector<std::string_view> t;
    auto where = [&] { return path + ": OBJ line " + std::to_string(lines.number()) + ": "; };
    Mesh mesh;
    std::vector<glm::dvec3> normals, vertex_normal;
    std::vector<char> has_normal;
    std::vector<int> polygon;
    while (lines.nextTokens(t)) {
        if (t[0] == "v" || t[0] == "vn") {
            if (t.size() < 4) throw Error(where() + "'" + std::string(t[0]) + "' needs x y z");
            glm::dvec3 p;
            for (int k = 0; k < 3; ++k)
                if (!ply::parseDouble(t[static_cast<std::size_t>(k + 1)], p[k]))
                    throw Error(where() + "'" + std::string(t[static_cast<std::size_t>(k + 1)]) + "' is not a number");
            if (t[0] == "vn") {
                normals.push_back(p);
                continue;
            }
            checkVertex(p, mesh.vertices.size(), where());
            if (mesh.vertices.size() >= static_cast<std::size_t>(INT_MAX)) throw Error(where() + "too many vertices");
            mesh.vertices.push_back(p);
            vertex_normal.emplace_back(0.0);
            has_normal.push_back(0);
        } else if (t[0] == "f" || t[0] == "fo") {
            // References are resolved as the face is read: to vertices and normals defined above it.
            if (t.size() < 4) throw Error(where() + "a face needs at least 3 vertices");
            const auto nv = static_cast<long long>(mesh.vertices.size()), nn = static_cast<long long>(normals.size());
            polygon.clear();
            for (std::size_t k = 1; k < t.size(); ++k) {
                long long v = -1, n = -1;
                if (!objReference(t[k], nv, nn, v, n)) throw Error(where() + "bad face reference '" + std::string(t[k]) + "'");
                if (v >= nv)
                    throw Error(where() + "vertex " + std::to_string(v + 1) + " does not exist (" + std::to_string(nv) +
                                " vertices so far)");
                if (n >= nn)
                    throw Error(where() + "normal " + std::to_string(n + 1) + " does not exist (" + std::to_string(nn) +
                                " normals so far)");
                if (n >= 0) {
                    vertex_normal[static_cast<std::size_t>(v)] = normals[static_cast<std::size_t>(n)];
                    has_normal[static_cast<std::size_t>(v)] = 1;
                }
                polygon.push_back(static_cast<int>(v));
            }
            addPolygon(polygon, mesh);
        } // vt, g, o, s, usemtl, mtllib, l, p …: not geometry lumis uses
    }
    if (mesh.vertices.empty()) throw Error(path + ": the mesh has no vertices");
    // Normals only when every vertex has one: a partial set would not be "one per vertex".
    if (std::all_of(has_normal.begin(), has_normal.end(), [](char c) { return c != 0; })) mesh.normals = std::move(vertex_normal);
    return mesh;
}

Mesh readPlyMesh(const std::string& path, std::string_view bytes)
{
    const ply::Header header = ply::parseHeader(bytes, path);
    const int vertex_element = header.elementIndex("vertex");
    if (vertex_element < 0) throw Error(path + ": PLY file has no 'vertex' element");
    const ply::Element& vertex = header.elements[static_cast<std::size_t>(vertex_element)];
    int xyz[3], nxyz[3];
    const char* names[2][3] = {{"x", "y", "z"}, {"nx", "ny", "nz"}};
    bool with_normals = true;
    for (int k = 0; k < 3; ++k) {
        xyz[k] = vertex.propertyIndex(names[0][k]);
        nxyz[k] = vertex.propertyIndex(names[1][k]);
        if (xyz[k] < 0 || vertex.properties[static_cast<std::size_t>(xyz[k])].is_list)
            throw Error(path + ": vertex element has no property '" + names[0][k] + "'");
        with_normals = with_normals && nxyz[k] >= 0 && !vertex.properties[static_cast<std::size_t>(nxyz[k])].is_list;
    }
    if (vertex.count == 0) throw Error(path + ": the mesh has no vertices");
    if (vertex.count > static_cast<std::size_t>(INT_MAX)) throw Error(path + ": too many vertices");
    const int face_element = header.elementIndex("face");
    int indices = -1;
    if (face_element >= 0) {
        const ply::Element& face = header.elements[static_cast<std::size_t>(face_element)];
        indices = face.propertyIndex("vertex_indices");
        if (indices < 0) indices = face.propertyIndex("vertex_index");
        if (indices < 0 || !face.properties[static_cast<std::size_t>(indices)].is_list)
            throw Error(path + ": face element has no list property 'vertex_indices'");
    }
    Mesh mesh;
    mesh.vertices.reserve(vertex.count); // bounded by the file's size (parseHeader)
    if (with_normals) mesh.normals.reserve(vertex.count);
    std::vector<int> polygon;
    std::size_t faces = 0;
    ply::readBody(
        header, bytes, path,
        [&](std::size_t e) { return static_cast<int>(e) == vertex_element || static_cast<int>(e) == face_element; },
        [&](std::size_t e, const ply::Item& item) {
            if (static_cast<int>(e) == vertex_element) {
                auto at = [&](int p) { return item.values[static_cast<std::size_t>(p)]; };
                const glm::dvec3 p(at(xyz[0]), at(xyz[1]), at(xyz[2]));
                checkVertex(p, mesh.vertices.size(), path + ": ");
                mesh.vertices.push_back(p);
                if (with_normals) mesh.normals.emplace_back(at(nxyz[0]), at(nxyz[1]), at(nxyz[2]));
                return;
            }
            const std::vector<double>& list = item.lists[static_cast<std::size_t>(indices)];
            if (list.size() < 3)
                throw Error(path + ": face " + std::to_string(faces) + " has " + std::to_string(list.size()) +
                            " vertices (at least 3)");
            polygon.resize(list.size());
            for (std::size_t k = 0; k < list.size(); ++k)
                if (!vertexIndex(list[k], vertex.count, polygon[k]))
                    throw Error(path + ": face " + std::to_string(faces) + ": vertex index " + std::to_string(list[k]) +
                                " is not in [0, " + std::to_string(vertex.count) + ")");
            addPolygon(polygon, mesh);
            ++faces;
        });
    for (glm::dvec3& n : mesh.normals)
        if (!std::isfinite(n.x) || !std::isfinite(n.y) || !std::isfinite(n.z)) n = glm::dvec3(0.0);
    return mesh;
}

} // namespace

Mesh readMesh(const std::string& path)
{
    const std::string ext = lowerExtension(path);
    if (ext != ".off" && ext != ".ply" && ext != ".obj")
        throw Error("readMesh: " + path + ": unsupported extension '" + ext + "' (use .off, .ply or .obj)");
    const std::string bytes = readFileBytes(path, kMaxMeshFileBytes, "mesh");
    if (bytes.empty()) throw Error("readMesh: " + path + ": the file is empty");
    if (ext == ".off") return readOff(path, bytes);
    if (ext == ".obj") return readObj(path, bytes);
    return readPlyMesh(path, bytes);
}

} // namespace lumis
