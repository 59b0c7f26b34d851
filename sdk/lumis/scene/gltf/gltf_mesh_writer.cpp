#include <lumis/scene/gltf/gltf_mesh_writer.hpp>

#include <lumis/core/error.hpp>
#include <lumis/core/io/file_io.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace lumis {
namespace {

// lumis (x, y, z), Z up → glTF (x, z, −y), Y up: the inverse of the loader's +90° about X.
void appendYUp(std::vector<float>& out, const glm::dvec3& v)
{
    out.push_back(static_cast<float>(v.x));
    out.push_back(static_cast<float>(v.z));
    out.push_back(static_cast<float>(-v.y));
}

void appendBytes(std::vector<std::uint8_t>& bin, const void* data, std::size_t size)
{
    const auto* p = static_cast<const std::uint8_t*>(data);
    bin.insert(bin.end(), p, p + size);
    while (bin.size() % 4 != 0)
        bin.push_back(0);
}

// glTF is little endian, as is every target lumis builds for.
void appendU32(std::string& out, std::uint32_t v)
{
    char bytes[4];
    std::memcpy(bytes, &v, 4);
    out.append(bytes, 4);
}

} // namespace

void writeMeshGlb(const std::string& path, const Mesh& mesh)
{
    const auto count = static_cast<int>(mesh.vertices.size());
    std::vector<std::uint32_t> indices;
    indices.reserve(3 * mesh.triangles.size());
    for (const auto& t : mesh.triangles) {
        for (int k : t) {
            if (k < 0 || k >= count)
                throw Error(path + ": triangle index " + std::to_string(k) + " is outside the " + std::to_string(count) + " vertices");
            indices.push_back(static_cast<std::uint32_t>(k));
        }
    }
    std::vector<float> positions, normals;
    float lo[3] = {std::numeric_limits<float>::max(), std::numeric_limits<float>::max(), std::numeric_limits<float>::max()};
    float hi[3] = {-lo[0], -lo[1], -lo[2]};
    for (const glm::dvec3& v : mesh.vertices) {
        if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z) || std::abs(v.x) > std::numeric_limits<float>::max() ||
            std::abs(v.y) > std::numeric_limits<float>::max() || std::abs(v.z) > std::numeric_limits<float>::max())
            throw Error(path + ": a vertex is NaN, infinite or beyond float range; not written");
        appendYUp(positions, v);
        for (int c = 0; c < 3; ++c) {
            lo[c] = std::min(lo[c], positions[positions.size() - 3 + static_cast<std::size_t>(c)]);
            hi[c] = std::max(hi[c], positions[positions.size() - 3 + static_cast<std::size_t>(c)]);
        }
    }
    const bool has_normals = mesh.normals.size() == mesh.vertices.size() && !mesh.normals.empty();
    if (has_normals)
        for (const glm::dvec3& n : mesh.normals)
            appendYUp(normals, n);

    std::vector<std::uint8_t> bin;
    using nlohmann::json;
    json views = json::array(), accessors = json::array();
    const auto addView = [&](const void* data, std::size_t size, int target) {
        const std::size_t offset = bin.size();
        appendBytes(bin, data, size);
        views.push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", size}, {"target", target}});
        return static_cast<int>(views.size() - 1);
    };
    json attributes = json::object();
    if (count > 0) {
        const int pv = addView(positions.data(), positions.size() * sizeof(float), 34962);
        accessors.push_back({{"bufferView", pv}, {"componentType", 5126}, {"count", count}, {"type", "VEC3"},
                             {"min", {lo[0], lo[1], lo[2]}}, {"max", {hi[0], hi[1], hi[2]}}});
        attributes["POSITION"] = accessors.size() - 1;
        if (has_normals) {
            const int nv = addView(normals.data(), normals.size() * sizeof(float), 34962);
            accessors.push_back({{"bufferView", nv}, {"componentType", 5126}, {"count", count}, {"type", "VEC3"}});
            attributes["NORMAL"] = accessors.size() - 1;
        }
    }
    json primitive = {{"attributes", attributes}, {"mode", 4}};
    if (!indices.empty()) {
        const int iv = addView(indices.data(), indices.size() * sizeof(std::uint32_t), 34963);
        accessors.push_back({{"bufferView", iv}, {"componentType", 5125}, {"count", indices.size()}, {"type", "SCALAR"}});
        primitive["indices"] = accessors.size() - 1;
    }
    json gltf = {{"asset", {{"version", "2.0"}, {"generator", "lumis"}}},
                 {"scene", 0},
                 {"scenes", {{{"nodes", {0}}}}},
                 {"nodes", {{{"mesh", 0}, {"name", "real_scene"}}}},
                 {"meshes", {{{"primitives", count > 0 ? json::array({primitive}) : json::array()}, {"name", "real_scene"}}}},
                 {"buffers", {{{"byteLength", bin.size()}}}},
                 {"bufferViews", views},
                 {"accessors", accessors}};
    std::string text = gltf.dump();
    while (text.size() % 4 != 0)
        text.push_back(' ');

    // The GLB header's total length is 32 bits: refuse what it cannot describe.
    const std::uint64_t total64 = 12 + 8 + text.size() + (bin.empty() ? 0 : 8 + bin.size());
    if (total64 > std::numeric_limits<std::uint32_t>::max())
        throw Error(path + ": the mesh needs " + std::to_string(total64) + " bytes, more than a .glb can hold (4 GiB)");
    std::string out;
    out.reserve(static_cast<std::size_t>(total64));
    appendU32(out, 0x46546C67u); // "glTF"
    appendU32(out, 2);
    appendU32(out, static_cast<std::uint32_t>(total64));
    appendU32(out, static_cast<std::uint32_t>(text.size()));
    appendU32(out, 0x4E4F534Au); // "JSON"
    out += text;
    if (!bin.empty()) {
        appendU32(out, static_cast<std::uint32_t>(bin.size()));
        appendU32(out, 0x004E4942u); // "BIN\0"
        out.append(reinterpret_cast<const char*>(bin.data()), bin.size());
    }
    writeFileAtomically(path, out); // a failure leaves the old file
}

} // namespace lumis
