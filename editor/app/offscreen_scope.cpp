#include "offscreen_scope.hpp"

#include <EGL/egl.h>
#include <GLFW/glfw3.h>

namespace lumis::editor {

OffscreenScope::OffscreenScope(GLFWwindow* window) : window_(window)
{
    if (window_ != nullptr)
        glfwMakeContextCurrent(nullptr);
}

OffscreenScope::~OffscreenScope()
{
    const EGLDisplay display = eglGetCurrentDisplay();
    if (display != EGL_NO_DISPLAY)
        eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (window_ != nullptr)
        glfwMakeContextCurrent(window_);
}

} // namespace lumis::editor
