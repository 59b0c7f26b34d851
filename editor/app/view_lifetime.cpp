#include "view_lifetime.hpp"

#include <lumis/core/error.hpp>

namespace lumis::editor {

void detachViews(EditorState& state)
{
    if (state.drag) {
        state.session.commands().endGesture();
        state.drag.reset();
    }
    state.material_edit.reset();
    state.behaviours.reset();
    state.viewport.reset();
    state.preview.reset();
    state.selection.reset();
    state.generation = ~0ull;
}

void syncViews(EditorState& state)
{
    if (state.generation == state.session.generation() && state.viewport)
        return;
    const NodeId selected = state.selection ? state.selection->primary() : kNoNode;
    detachViews(state);
    SceneDocument& document = state.session.document();
    state.selection = std::make_unique<Selection>(document);
    if (selected != kNoNode)
        state.selection->select(selected); // ignored when the new document lacks it
    state.material_edit = std::make_unique<MaterialEdit>(state.session.commands(), document);
    try {
        state.viewport = std::make_unique<ViewportRenderer>(document, state.window);
    } catch (const Error& e) {
        // A scene the renderer refuses is still edited (and can be fixed); the viewport says why.
        state.error(std::string("viewport: ") + e.what());
        throw;
    }
    state.free_camera = !state.viewport->hasArCamera();
    try {
        state.preview = std::make_unique<PreviewRenderer>(document, state.window);
    } catch (const Error& e) {
        state.error(std::string("material preview: ") + e.what());
    }
    BehaviourHostOptions options;
    state.behaviours = std::make_unique<BehaviourHost>(document, options);
    state.behaviours->setLogSink([&state](const BehaviourLogEntry& entry) {
        const LogLine::Level level = entry.level == BehaviourLogLevel::Error     ? LogLine::Level::Error
                                     : entry.level == BehaviourLogLevel::Warning ? LogLine::Level::Warning
                                                                                 : LogLine::Level::Info;
        std::string text = entry.describe();
        if (!entry.traceback.empty())
            text += "\n" + entry.traceback;
        state.log.push_back({level, text});
    });
    state.panorama_texture.clear();
    state.generation = state.session.generation();
}

} // namespace lumis::editor
