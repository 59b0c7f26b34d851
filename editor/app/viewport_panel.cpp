// The viewport: the AR composite (or the free camera's view), click to select, the gizmo drawn
// with ImGui's draw list and driven by editor/core's gizmo maths, snapping, drop on the plane,
// the real planes and mesh drawn over the picture (scene_overlays.hpp).
#include "panels.hpp"

#include <editor/core/picking.hpp>
#include <editor/core/placement.hpp>
#include <lumis/core/error.hpp>
#include <lumis/scene/document/commands.hpp>

#include <glm/gtc/constants.hpp>
#include <glm/trigonometric.hpp>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace lumis::editor {
namespace {

ImU32 axisColour(int axis, bool hot, bool usable)
{
    const ImU32 alpha = usable ? 255u : 70u;
    if (hot)
        return IM_COL32(255, 220, 40, alpha);
    switch (axis) {
    case 0: return IM_COL32(230, 60, 60, alpha);
    case 1: return IM_COL32(70, 200, 70, alpha);
    case 2: return IM_COL32(70, 120, 240, alpha);
    default: return IM_COL32(230, 230, 230, alpha);
    }
}

bool samePinhole(const PinholeCamera& a, const PinholeCamera& b)
{
    return a.fx == b.fx && a.fy == b.fy && a.cx == b.cx && a.cy == b.cy && a.rotation == b.rotation &&
           a.translation == b.translation;
}

ViewCamera currentViewCamera(const EditorState& state)
{
    const ViewportRenderer& viewport = *state.viewport;
    const double w = viewport.width(), h = viewport.height();
    return viewport.freeCamera() ? state.orbit.viewCamera(w, h)
                                 : arViewCamera(state.session.document().settings().camera, w, h);
}

// The free camera starts where the AR camera is, looking at the point of the floor it looks at
// (or 2 m ahead when it looks above the horizon).
void orbitFromArCamera(EditorState& state)
{
    const SceneSettings& settings = state.session.document().settings();
    const PinholeCamera& ar = settings.camera;
    if (ar.width <= 0 || ar.fy <= 0)
        return;
    const glm::dmat3 to_world = glm::transpose(ar.rotation);
    const glm::dvec3 eye = -to_world * ar.translation;
    const glm::dvec3 forward = glm::normalize(to_world * glm::dvec3(0.0, 0.0, 1.0));
    double along = 2.0;
    if (forward.z < -1e-3) {
        const double t = (settings.catcher_z - eye.z) / forward.z;
        if (t > 0.05 && t < 50.0)
            along = t;
    }
    OrbitCamera& orbit = state.orbit;
    orbit.target = eye + along * forward;
    orbit.distance = std::clamp(along, OrbitCamera::kMinDistance, OrbitCamera::kMaxDistance);
    const glm::dvec3 back = -forward;
    orbit.yaw_deg = glm::degrees(std::atan2(back.y, back.x));
    orbit.pitch_deg = std::clamp(glm::degrees(std::asin(std::clamp(back.z, -1.0, 1.0))), -OrbitCamera::kMaxPitch,
                                 OrbitCamera::kMaxPitch);
    orbit.fov_y_deg = glm::degrees(2.0 * std::atan(ar.height / (2.0 * ar.fy)));
}

void switchToFree(EditorState& state)
{
    if (!state.free_camera)
        orbitFromArCamera(state);
    state.free_camera = true;
}

void drawToolbar(EditorState& state)
{
    ViewportRenderer& viewport = *state.viewport;
    bool free = state.free_camera || !viewport.hasArCamera();
    if (ImGui::RadioButton("AR camera", !free) && viewport.hasArCamera())
        state.free_camera = false;
    ImGui::SameLine();
    if (ImGui::RadioButton("Free", free))
        switchToFree(state);
    ImGui::SameLine();
    ImGui::TextDisabled("|");
    ImGui::SameLine();
    int mode = static_cast<int>(state.gizmo_mode);
    ImGui::RadioButton("Move", &mode, 0);
    ImGui::SameLine();
    ImGui::RadioButton("Turn", &mode, 1);
    ImGui::SameLine();
    ImGui::RadioButton("Scale", &mode, 2);
    state.gizmo_mode = static_cast<GizmoMode>(mode);
    ImGui::SameLine();
    bool local = state.gizmo_space == GizmoSpace::Local;
    if (ImGui::Checkbox("Local", &local))
        state.gizmo_space = local ? GizmoSpace::Local : GizmoSpace::World;
    ImGui::SameLine();
    ImGui::Checkbox("Snap", &state.snap.enabled);
    ImGui::SameLine();
    if (ImGui::Button("Drop on plane"))
        dropSelectedOnPlane(state);
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("Let the selected node down onto the first floor or table under it\n"
                          "(the scene's catcher floor and the planes of its real mesh), else the nearest one");
    ImGui::SameLine();
    if (ImGui::Button("Focus") && state.selected() != kNoNode) {
        if (auto bounds = subtreeWorldBounds(viewport.scene().view(), state.session.document(), state.selected())) {
            state.orbit.focus(*bounds);
            state.free_camera = true;
        }
    }
}

void drawGizmo(EditorState& state, const ViewCamera& camera, ImVec2 origin, float scale, const glm::dvec2& pointer,
               bool hovered)
{
    const NodeId node = state.selected();
    if (node == kNoNode || state.session.document().node(node) == nullptr)
        return;
    const GizmoFrame frame = gizmoFrame(state.session.document(), node, state.gizmo_space, camera);
    const GizmoHandle hot = state.drag ? GizmoHandle{} : (hovered ? hitTest(state.gizmo_mode, frame, camera, pointer)
                                                                  : GizmoHandle{});
    ImDrawList* draw = ImGui::GetWindowDrawList();
    auto screen = [&](const glm::dvec2& p) {
        return ImVec2(origin.x + static_cast<float>(p.x) * scale, origin.y + static_cast<float>(p.y) * scale);
    };
    for (const HandleShape& shape : handleShapes(state.gizmo_mode, frame, camera)) {
        const bool is_hot = shape.handle == hot;
        const ImU32 colour = axisColour(shape.handle.kind == HandleKind::Centre ? -1 : shape.handle.axis, is_hot, shape.usable);
        std::vector<ImVec2> points;
        for (const glm::dvec2& p : shape.points)
            points.push_back(screen(p));
        if (points.empty())
            continue;
        switch (shape.handle.kind) {
        case HandleKind::Axis:
            draw->AddLine(points.front(), points.back(), colour, is_hot ? 4.0f : 3.0f);
            draw->AddCircleFilled(points.back(), 4.0f, colour);
            break;
        case HandleKind::Plane:
            draw->AddConvexPolyFilled(points.data(), static_cast<int>(points.size()), (colour & 0x00FFFFFFu) | 0x80000000u);
            break;
        case HandleKind::Ring:
            draw->AddPolyline(points.data(), static_cast<int>(points.size()), colour, ImDrawFlags_Closed, is_hot ? 3.5f : 2.5f);
            break;
        case HandleKind::Centre:
            draw->AddRectFilled(ImVec2(points[0].x - 5, points[0].y - 5), ImVec2(points[0].x + 5, points[0].y + 5), colour);
            break;
        case HandleKind::None:
            break;
        }
    }
}

// A press on the picture: a gizmo handle starts a drag (one undo step), else it selects.
void press(EditorState& state, const ViewCamera& camera, const glm::dvec2& pointer)
{
    const SceneDocument& document = state.session.document();
    const NodeId node = state.selected();
    if (node != kNoNode && document.node(node) != nullptr) {
        const GizmoFrame frame = gizmoFrame(document, node, state.gizmo_space, camera);
        const GizmoHandle handle = hitTest(state.gizmo_mode, frame, camera, pointer);
        if (handle.kind != HandleKind::None) {
            state.drag = GizmoDrag::begin(state.gizmo_mode, handle, frame, document, node, camera, pointer);
            if (state.drag) {
                state.session.commands().beginGesture();
                return;
            }
        }
    }
    const std::optional<PickHit> hit = pick(state.viewport->scene().view(), document, camera.ray(pointer));
    const NodeId picked = hit ? hit->node : kNoNode;
    if (ImGui::GetIO().KeyCtrl && picked != kNoNode)
        state.selection->toggle(picked);
    else
        state.selection->select(picked);
}

} // namespace

void dropSelectedOnPlane(EditorState& state)
{
    const NodeId node = state.selected();
    if (node == kNoNode) {
        state.error("drop on plane: nothing is selected");
        return;
    }
    const SceneDocument& document = state.session.document();
    const std::optional<Aabb> bounds = subtreeWorldBounds(state.viewport->scene().view(), document, node);
    if (!bounds) {
        state.error("drop on plane: the selected node has no model to rest on a plane");
        return;
    }
    const std::optional<DropTarget> target = dropTarget(*bounds, realGeometry(state).planes);
    if (!target) {
        state.error("drop on plane: no plane faces up (the scene has no floor)");
        return;
    }
    try {
        state.session.commands().execute(std::make_unique<SetTransform>(node, raisedBy(document, node, target->dz)));
        char moved[64];
        std::snprintf(moved, sizeof moved, "%.3f m %s", std::abs(target->dz), target->dz <= 0.0 ? "down" : "up");
        state.info("dropped on " + target->label + ", " + moved + (target->under ? "" : " (nothing under it: the nearest plane)"));
    } catch (const Error& e) {
        state.error(e.what());
    }
}

void drawViewport(EditorState& state, const Layout& layout)
{
    ImGui::SetNextWindowPos(ImVec2(layout.viewport_x, layout.menu_height));
    ImGui::SetNextWindowSize(ImVec2(layout.viewport_w, layout.top_h));
    const ImGuiWindowFlags flags = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                                   ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse;
    ImGui::Begin("Viewport", nullptr, flags);
    drawToolbar(state);

    ViewportRenderer& viewport = *state.viewport;
    const double w = viewport.width(), h = viewport.height();
    // The camera the picture is drawn with follows the mode and the orbit.
    if (state.free_camera || !viewport.hasArCamera()) {
        const PinholeCamera camera = pinholeCamera(state.orbit.viewCamera(w, h));
        if (!viewport.freeCamera() || !samePinhole(camera, viewport.camera()))
            viewport.useFreeCamera(camera);
    } else if (viewport.freeCamera()) {
        viewport.useArCamera();
    }
    try {
        state.timing.viewport_ms = 0;
        if (viewport.renderIfNeeded()) {
            state.viewport_texture.upload(viewport.image());
            state.timing.viewport_ms = viewport.lastRenderMs();
        }
    } catch (const Error& e) {
        state.error(std::string("viewport: ") + e.what());
    }

    const ImVec2 avail = ImGui::GetContentRegionAvail();
    const float scale = std::max(0.05f, std::min(avail.x / static_cast<float>(w), avail.y / static_cast<float>(h)));
    const ImVec2 size(static_cast<float>(w) * scale, static_cast<float>(h) * scale);
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    ImGui::InvisibleButton("viewport_picture", size,
                           ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
                               ImGuiButtonFlags_MouseButtonMiddle);
    const bool hovered = ImGui::IsItemHovered();
    const bool active = ImGui::IsItemActive();
    ImDrawList* draw = ImGui::GetWindowDrawList();
    if (!state.viewport_texture.empty())
        draw->AddImage(state.viewport_texture.imguiId(), origin, ImVec2(origin.x + size.x, origin.y + size.y));

    const ImGuiIO& io = ImGui::GetIO();
    const glm::dvec2 pointer((io.MousePos.x - origin.x) / scale, (io.MousePos.y - origin.y) / scale);
    const ViewCamera camera = currentViewCamera(state);
    try {
        if (ImGui::IsItemActivated() && ImGui::IsMouseClicked(ImGuiMouseButton_Left))
            press(state, camera, pointer);
        if (state.drag && active && ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
            if (const std::optional<Transform> moved = state.drag->update(camera, pointer, state.snap))
                state.session.commands().execute(std::make_unique<SetTransform>(state.drag->node(), *moved));
        }
    } catch (const Error& e) {
        state.error(e.what());
    }
    if (state.drag && (!active || !ImGui::IsMouseDown(ImGuiMouseButton_Left))) {
        state.session.commands().endGesture();
        state.drag.reset();
    }
    // The free camera: right drag orbits, middle drag pans, the wheel zooms (a drag in the AR
    // view switches to the free camera, starting from the AR camera's pose).
    if (active && (ImGui::IsMouseDragging(ImGuiMouseButton_Right, 0.0f) || ImGui::IsMouseDragging(ImGuiMouseButton_Middle, 0.0f))) {
        switchToFree(state);
        if (ImGui::IsMouseDown(ImGuiMouseButton_Right))
            state.orbit.orbit(io.MouseDelta.x, io.MouseDelta.y);
        else
            state.orbit.pan(io.MouseDelta.x / scale, io.MouseDelta.y / scale, h);
    }
    if (hovered && io.MouseWheel != 0.0f && state.free_camera)
        state.orbit.zoom(io.MouseWheel);

    drawSceneOverlays(state, camera, state.free_camera || !viewport.hasArCamera(), origin, scale, size);
    drawGizmo(state, camera, origin, scale, pointer, hovered);
    ImGui::End();
}

} // namespace lumis::editor
