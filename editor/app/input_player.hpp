#pragma once
// Test mode: plays an input script (editor/core/input_script.hpp) frame by frame into ImGui's io
// — pointer position, buttons, keys with their modifiers, typed text — and takes the script's
// screenshots from the window's back buffer once the frame is drawn. Deterministic: one step
// per frame, whatever the machine's speed.
#include "editor_state.hpp"
#include "editor_window.hpp"

#include <editor/core/input_script.hpp>

#include <deque>
#include <optional>
#include <string>

namespace lumis::editor {

class InputPlayer {
public:
    // Relative screenshot paths are written under `screenshot_dir` (empty: the working folder).
    InputPlayer(const std::vector<ScriptStep>& steps, std::string screenshot_dir);

    // Sets this frame's input (before the window starts the ImGui frame) and runs the steps that
    // act on the editor (select, assert-modified, quit).
    void beforeFrame(EditorState& state);
    // Takes this frame's screenshot, if it has one (after the frame is drawn, before present).
    void afterRender(const EditorWindow& window, EditorState& state);
    bool finished() const { return frames_.empty(); }
    // What went wrong (an assertion, a screenshot that could not be written); empty if nothing.
    const std::string& failure() const { return failure_; }

private:
    struct FrameInput {
        int line = 0;
        std::optional<glm::dvec2> mouse;
        std::optional<std::pair<int, bool>> button; // index, down
        std::optional<Chord> key;
        std::string text;
        double wheel = 0.0;
        std::optional<step::Screenshot> screenshot;
        std::optional<std::string> select;
        std::optional<bool> assert_modified;
        bool quit = false;
    };
    void expand(const ScriptStep& step);

    std::deque<FrameInput> frames_;
    std::optional<FrameInput> current_;
    std::string screenshot_dir_;
    std::string failure_;
    int held_key_ = -1;
    glm::dvec2 mouse_{0.0};
};

} // namespace lumis::editor
