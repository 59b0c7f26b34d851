#include "input_player.hpp"

#include "key_names.hpp"

#include <imgui.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <filesystem>

namespace lumis::editor {

InputPlayer::InputPlayer(const std::vector<ScriptStep>& steps, std::string screenshot_dir)
    : screenshot_dir_(std::move(screenshot_dir))
{
    for (const ScriptStep& step : steps)
        expand(step);
}

void InputPlayer::expand(const ScriptStep& s)
{
    auto frame = [&] {
        FrameInput f;
        f.line = s.line;
        return f;
    };
    auto push = [&](FrameInput f) { frames_.push_back(std::move(f)); };
    std::visit(
        [&](const auto& a) {
            using T = std::decay_t<decltype(a)>;
            if constexpr (std::is_same_v<T, step::Wait>) {
                for (int i = 0; i < a.frames; ++i)
                    push(frame());
            } else if constexpr (std::is_same_v<T, step::Move>) {
                FrameInput f = frame();
                f.mouse = a.to;
                push(f);
            } else if constexpr (std::is_same_v<T, step::Down> || std::is_same_v<T, step::Up>) {
                FrameInput f = frame();
                f.button = std::pair{static_cast<int>(a.button), std::is_same_v<T, step::Down>};
                push(f);
            } else if constexpr (std::is_same_v<T, step::Click>) {
                FrameInput move = frame(), down = frame(), up = frame();
                move.mouse = a.at;
                down.button = std::pair{static_cast<int>(a.button), true};
                up.button = std::pair{static_cast<int>(a.button), false};
                push(move), push(down), push(up);
            } else if constexpr (std::is_same_v<T, step::Drag>) {
                FrameInput move = frame(), down = frame(), up = frame();
                move.mouse = a.from;
                down.button = std::pair{static_cast<int>(a.button), true};
                push(move), push(down);
                for (int i = 1; i <= a.frames; ++i) {
                    FrameInput f = frame();
                    f.mouse = a.from + (a.to - a.from) * (static_cast<double>(i) / a.frames);
                    push(f);
                }
                up.button = std::pair{static_cast<int>(a.button), false};
                push(up);
            } else if constexpr (std::is_same_v<T, step::Scroll>) {
                FrameInput f = frame();
                f.wheel = a.steps;
                push(f);
            } else if constexpr (std::is_same_v<T, step::Key>) {
                FrameInput down = frame();
                down.key = a.chord;
                push(down);
                push(frame()); // released: a shortcut fires once
            } else if constexpr (std::is_same_v<T, step::Text>) {
                FrameInput f = frame();
                f.text = a.text;
                push(f);
            } else if constexpr (std::is_same_v<T, step::Screenshot>) {
                FrameInput f = frame();
                f.screenshot = a;
                push(f);
            } else if constexpr (std::is_same_v<T, step::Select>) {
                FrameInput f = frame();
                f.select = a.name;
                push(f);
            } else if constexpr (std::is_same_v<T, step::AssertModified>) {
                FrameInput f = frame();
                f.assert_modified = a.modified;
                push(f);
            } else if constexpr (std::is_same_v<T, step::Quit>) {
                FrameInput f = frame();
                f.quit = true;
                push(f);
            }
        },
        s.action);
}

void InputPlayer::beforeFrame(EditorState& state)
{
    ImGuiIO& io = ImGui::GetIO();
    if (held_key_ >= 0) {
        io.KeysDown[held_key_] = false;
        held_key_ = -1;
    }
    io.KeyCtrl = io.KeyShift = io.KeyAlt = io.KeySuper = false;
    io.MouseWheel = 0.0f;
    current_.reset();
    if (frames_.empty()) {
        io.MousePos = ImVec2(static_cast<float>(mouse_.x), static_cast<float>(mouse_.y));
        return;
    }
    current_ = frames_.front();
    frames_.pop_front();
    const FrameInput& f = *current_;
    if (f.mouse)
        mouse_ = *f.mouse;
    io.MousePos = ImVec2(static_cast<float>(mouse_.x), static_cast<float>(mouse_.y));
    if (f.button)
        io.MouseDown[f.button->first] = f.button->second;
    if (f.key) {
        if (const std::optional<int> code = glfwKeyFor(f.key->key)) {
            io.KeysDown[*code] = true;
            held_key_ = *code;
        }
        io.KeyCtrl = f.key->ctrl;
        io.KeyShift = f.key->shift;
        io.KeyAlt = f.key->alt;
    }
    for (char c : f.text)
        io.AddInputCharacter(static_cast<unsigned char>(c));
    io.MouseWheel = static_cast<float>(f.wheel);
    const std::string where = "input script line " + std::to_string(f.line) + ": ";
    if (f.select) {
        const Node* node = state.session.document().findByName(*f.select);
        if (node == nullptr)
            failure_ = where + "select: the scene has no node named '" + *f.select + "'";
        else
            state.selection->select(node->id);
    }
    if (f.assert_modified && state.session.modified() != *f.assert_modified)
        failure_ = where + "assert-modified " + (*f.assert_modified ? "true" : "false") + ": the document is " +
                   (state.session.modified() ? "modified" : "not modified");
    if (f.quit)
        state.quit = true;
    if (!failure_.empty())
        state.quit = true;
}

void InputPlayer::afterRender(const EditorWindow& window, EditorState& state)
{
    if (!current_ || !current_->screenshot)
        return;
    const step::Screenshot& shot = *current_->screenshot;
    const cv::Mat pixels = shot.region ? window.readPixels(shot.region->x, shot.region->y, shot.region->width, shot.region->height)
                                       : window.readPixels();
    std::filesystem::path path(shot.path);
    if (path.is_relative() && !screenshot_dir_.empty())
        path = std::filesystem::path(screenshot_dir_) / path;
    std::error_code ec;
    if (path.has_parent_path())
        std::filesystem::create_directories(path.parent_path(), ec);
    cv::Mat bgr;
    if (!pixels.empty())
        cv::cvtColor(pixels, bgr, cv::COLOR_RGB2BGR);
    if (bgr.empty() || !cv::imwrite(path.string(), bgr)) {
        failure_ = "input script line " + std::to_string(current_->line) + ": screenshot: cannot write " + path.string();
        state.quit = true;
        return;
    }
    state.info("screenshot " + path.string());
}

} // namespace lumis::editor
