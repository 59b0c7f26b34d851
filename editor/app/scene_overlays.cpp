#include "scene_overlays.hpp"

#include "editor_state.hpp"

#include <editor/core/overlay_projection.hpp>

#include <cstdio>
#include <string>
#include <vector>

namespace lumis::editor {
namespace {

ImU32 roleColour(PlaneRole role, unsigned alpha)
{
    switch (role) {
    case PlaneRole::Floor: return IM_COL32(80, 220, 120, alpha);
    case PlaneRole::Table: return IM_COL32(255, 170, 50, alpha);
    case PlaneRole::Wall: return IM_COL32(90, 160, 255, alpha);
    case PlaneRole::Ceiling: return IM_COL32(200, 200, 200, alpha);
    case PlaneRole::Other: break;
    }
    return IM_COL32(220, 110, 230, alpha);
}

const char* roleName(PlaneRole role)
{
    switch (role) {
    case PlaneRole::Floor: return "floor";
    case PlaneRole::Table: return "table";
    case PlaneRole::Wall: return "wall";
    case PlaneRole::Ceiling: return "ceiling";
    case PlaneRole::Other: break;
    }
    return "plane";
}

void drawPlanes(ImDrawList* draw, const RealGeometry& geometry, const ViewCamera& camera, ImVec2 origin, float scale)
{
    auto screen = [&](const glm::dvec2& p) {
        return ImVec2(origin.x + static_cast<float>(p.x) * scale, origin.y + static_cast<float>(p.y) * scale);
    };
    for (const TrackedPlane& tracked : geometry.planes) {
        const std::vector<glm::dvec2> pixels = projectConvexPolygon(camera, planeOutline(tracked.plane));
        if (pixels.size() < 3)
            continue;
        std::vector<ImVec2> points;
        points.reserve(pixels.size());
        ImVec2 centre(0, 0);
        for (const glm::dvec2& p : pixels) {
            points.push_back(screen(p));
            centre.x += points.back().x / static_cast<float>(pixels.size());
            centre.y += points.back().y / static_cast<float>(pixels.size());
        }
        const int n = static_cast<int>(points.size());
        draw->AddConvexPolyFilled(points.data(), n, roleColour(tracked.plane.role, 30));
        draw->AddPolyline(points.data(), n, roleColour(tracked.plane.role, 230), ImDrawFlags_Closed, 2.0f);
        char label[48];
        std::snprintf(label, sizeof label, "%s %d", roleName(tracked.plane.role), tracked.id);
        draw->AddText(centre, roleColour(tracked.plane.role, 255), label);
    }
}

void drawMesh(ImDrawList* draw, const RealGeometry& geometry, const ViewCamera& camera, ImVec2 origin, float scale)
{
    if (!geometry.mesh)
        return;
    const std::vector<glm::dvec3>& v = geometry.mesh->vertices;
    const ImU32 colour = IM_COL32(150, 230, 255, 110);
    for (const std::array<int, 2>& e : geometry.edges.edges) {
        const auto s = projectSegment(camera, v[static_cast<std::size_t>(e[0])], v[static_cast<std::size_t>(e[1])]);
        if (!s)
            continue;
        draw->AddLine(ImVec2(origin.x + static_cast<float>((*s)[0].x) * scale, origin.y + static_cast<float>((*s)[0].y) * scale),
                      ImVec2(origin.x + static_cast<float>((*s)[1].x) * scale, origin.y + static_cast<float>((*s)[1].y) * scale),
                      colour, 1.0f);
    }
}

} // namespace

const RealGeometry& realGeometry(EditorState& state)
{
    SceneOverlays& overlays = state.overlays;
    const RealGeometry& geometry = overlays.geometry.update(state.session.document());
    if (overlays.geometry.loads() != overlays.logged_loads) { // each read told once
        overlays.logged_loads = overlays.geometry.loads();
        if (!geometry.error.empty())
            state.error(geometry.error);
        else if (geometry.mesh)
            state.info("real mesh " + geometry.mesh_path + ": " + std::to_string(geometry.mesh->vertices.size()) +
                       " vertices, " + std::to_string(geometry.planes.size() - 1) + " plane(s) besides the floor");
    }
    return geometry;
}

void drawSceneOverlays(EditorState& state, const ViewCamera& camera, bool free_camera, ImVec2 origin, float scale, ImVec2 size)
{
    SceneOverlays& overlays = state.overlays;
    const bool planes = overlays.planes(free_camera), mesh = overlays.mesh(free_camera);
    if (!planes && !mesh)
        return; // nothing read until an overlay is shown
    const RealGeometry& geometry = realGeometry(state);
    ImDrawList* draw = ImGui::GetWindowDrawList();
    draw->PushClipRect(origin, ImVec2(origin.x + size.x, origin.y + size.y), true);
    if (mesh)
        drawMesh(draw, geometry, camera, origin, scale);
    if (planes)
        drawPlanes(draw, geometry, camera, origin, scale);
    if (mesh && geometry.edges.capped()) {
        char note[96];
        std::snprintf(note, sizeof note, "real mesh: %zu of %zu edges drawn", geometry.edges.edges.size(), geometry.edges.total);
        draw->AddText(ImVec2(origin.x + 6, origin.y + size.y - 20), IM_COL32(255, 255, 255, 220), note);
    }
    draw->PopClipRect();
}

void drawOverlayMenuItems(EditorState& state, bool free_camera)
{
    ImGui::Separator();
    ImGui::TextDisabled(free_camera ? "Overlays (free camera)" : "Overlays (AR camera)");
    ImGui::MenuItem("Planes", nullptr, &state.overlays.planes(free_camera));
    ImGui::MenuItem("Real mesh", nullptr, &state.overlays.mesh(free_camera));
}

} // namespace lumis::editor
