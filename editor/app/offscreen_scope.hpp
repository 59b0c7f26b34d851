#pragma once
// The SDK renders through its own EGL context (OffscreenRenderer); the window draws ImGui through
// GLFW's GLX context. One thread may have only one window API's context current (libglvnd
// refuses the other), and OffscreenRenderer skips rebinding a context EGL still calls current,
// so every SDK call that may touch GL runs inside this scope: the window's context is released
// first, and the EGL one after. Separate contexts also mean ImGui's GL state never leaks into
// OSG's cached state.
struct GLFWwindow;

namespace lumis::editor {

class OffscreenScope {
public:
    explicit OffscreenScope(GLFWwindow* window);
    ~OffscreenScope();
    OffscreenScope(const OffscreenScope&) = delete;
    OffscreenScope& operator=(const OffscreenScope&) = delete;

private:
    GLFWwindow* window_;
};

} // namespace lumis::editor
