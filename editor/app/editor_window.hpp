#pragma once
// The editor's window: GLFW 3.3 with an OpenGL compatibility context (Debian's OSG is a GL2
// build; the SDK draws through its own EGL context anyway, offscreen_scope.hpp) and Dear ImGui
// 1.86 on its GLFW and OpenGL3 backends. In test mode ImGui's input comes from the input script
// (input_player.hpp) instead of the window's events, and time advances by a fixed step.
#include <opencv2/core/mat.hpp>

#include <string>

struct GLFWwindow;

namespace lumis::editor {

class EditorWindow {
public:
    // Throws lumis::Error when GLFW cannot open a window (no display: run under xvfb-run).
    EditorWindow(int width, int height, const std::string& title, bool test_mode);
    ~EditorWindow();
    EditorWindow(const EditorWindow&) = delete;
    EditorWindow& operator=(const EditorWindow&) = delete;

    GLFWwindow* handle() const { return window_; }
    bool closeRequested() const;
    void setCloseRequested(bool requested);
    void setTitle(const std::string& title);

    // Polls events and starts an ImGui frame. In test mode nothing of the window's input reaches
    // ImGui (the caller sets io.MousePos, io.MouseDown, io.KeysDown before) and dt is `fixed_dt`.
    void beginFrame(double fixed_dt);
    // Renders ImGui's draw data into the back buffer; screenshots read it before present().
    void render();
    void present();

    // The window's pixels (after render(), before present()), top row first, CV_8UC3 RGB.
    // The region is clipped to the window; an empty region reads the whole window.
    cv::Mat readPixels(int x = 0, int y = 0, int width = 0, int height = 0) const;
    int framebufferWidth() const;
    int framebufferHeight() const;
    bool testMode() const { return test_mode_; }

private:
    GLFWwindow* window_ = nullptr;
    bool test_mode_ = false;
    double last_time_ = 0.0;
};

} // namespace lumis::editor
