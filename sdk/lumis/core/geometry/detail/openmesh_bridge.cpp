#include <lumis/core/geometry/detail/openmesh_bridge.hpp>

#include <vector>

namespace lumis {

OpenTriMesh toOpenMesh(const Mesh& mesh, std::size_t* rejected_faces)
{
    OpenTriMesh om;
    std::vector<OpenTriMesh::VertexHandle> handles;
    handles.reserve(mesh.vertices.size());
    for (const auto& v : mesh.vertices)
        handles.push_back(om.add_vertex(OpenTriMesh::Point(v.x, v.y, v.z)));
    std::size_t rejected = 0;
    const int nv = static_cast<int>(handles.size());
    for (const auto& t : mesh.triangles) {
        if (t[0] < 0 || t[1] < 0 || t[2] < 0 || t[0] >= nv || t[1] >= nv || t[2] >= nv || t[0] == t[1] ||
            t[1] == t[2] || t[0] == t[2]) {
            ++rejected;
            continue;
        }
        const auto f = om.add_face(handles[static_cast<std::size_t>(t[0])], handles[static_cast<std::size_t>(t[1])],
                                   handles[static_cast<std::size_t>(t[2])]);
        if (!f.is_valid())
            ++rejected;
    }
    if (rejected_faces)
        *rejected_faces = rejected;
    return om;
}

Mesh fromOpenMesh(const OpenTriMesh& om)
{
    Mesh mesh;
    std::vector<int> index(om.n_vertices(), -1);
    const bool normals = om.has_vertex_normals();
    for (const auto vh : om.vertices()) {
        if (om.status(vh).deleted())
            continue;
        index[static_cast<std::size_t>(vh.idx())] = static_cast<int>(mesh.vertices.size());
        const auto& p = om.point(vh);
        mesh.vertices.emplace_back(p[0], p[1], p[2]);
        if (normals) {
            const auto& n = om.normal(vh);
            mesh.normals.emplace_back(n[0], n[1], n[2]);
        }
    }
    for (const auto fh : om.faces()) {
        if (om.status(fh).deleted())
            continue;
        std::array<int, 3> tri{};
        int i = 0;
        for (const auto vh : om.fv_range(fh))
            if (i < 3)
                tri[static_cast<std::size_t>(i++)] = index[static_cast<std::size_t>(vh.idx())];
        if (i == 3 && tri[0] >= 0 && tri[1] >= 0 && tri[2] >= 0)
            mesh.triangles.push_back(tri);
    }
    return mesh;
}

} // namespace lumis
