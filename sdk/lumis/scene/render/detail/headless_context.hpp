#pragma once
// An OpenGL (compatibility profile) context with no window and no display server:
// EGL_PLATFORM_SURFACELESS_MESA, made current without a surface. One per thread that renders.
#include <string>

namespace lumis {

class HeadlessGlContext {
public:
    // Throws lumis::Error naming the EGL call that failed and its error code.
    HeadlessGlContext();
    ~HeadlessGlContext();
    HeadlessGlContext(const HeadlessGlContext&) = delete;
    HeadlessGlContext& operator=(const HeadlessGlContext&) = delete;

    void makeCurrent();
    std::string renderer() const; // GL_RENDERER
    std::string version() const;  // GL_VERSION

private:
    void* display_ = nullptr; // EGLDisplay
    void* context_ = nullptr; // EGLContext
};

} // namespace lumis
