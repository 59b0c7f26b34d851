// The material preview under the inspector: the shader ball in the selected node's material,
// redrawn when the material or the estimate changes (preview_renderer.hpp).
#include "panels.hpp"

#include <lumis/core/error.hpp>

#include <imgui.h>

namespace lumis::editor {

void drawPreview(EditorState& state, const Layout& layout)
{
    ImGui::SetNextWindowPos(ImVec2(layout.inspector_x, layout.bottom_y));
    ImGui::SetNextWindowSize(ImVec2(layout.inspector_w, layout.bottom_h));
    ImGui::Begin("Material preview", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                                                  ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoScrollbar);
    const Node* node = state.session.document().node(state.selected());
    state.timing.preview_ms = 0;
    if (state.preview) {
        try {
            const std::optional<MaterialComponent> material = node ? node->material : std::nullopt;
            const SceneDocument& document = state.session.document();
            const bool interactive = ImGui::IsAnyItemActive() || state.playing; // as the viewport (editor_app.cpp)
            if (state.preview->update(material, state.viewport->estimate(), documentFolder(document), interactive)) {
                state.preview_texture.upload(state.preview->image());
                state.timing.preview_ms = state.preview->lastRenderMs();
            }
        } catch (const Error& e) {
            state.error(std::string("preview: ") + e.what());
        }
    }
    const float side = std::min(ImGui::GetContentRegionAvail().x, ImGui::GetContentRegionAvail().y - 18.0f);
    if (!state.preview_texture.empty() && side > 16.0f)
        ImGui::Image(state.preview_texture.imguiId(), ImVec2(side, side));
    const char* what = node && node->material ? node->material->name.c_str() : "default (lambert)";
    ImGui::Text("%s%s", what, state.preview && !state.preview->error().empty() ? "  (refused, see log)" : "");
    ImGui::End();
}

} // namespace lumis::editor
