// EGL on Mesa's surfaceless platform: no window system, no display server, no surface. The
// context renders only into framebuffer objects (which is all OffscreenRenderer needs).
#include <lumis/scene/render/detail/headless_context.hpp>

#include <lumis/core/error.hpp>

// Keep Xlib out of this translation unit: without this, eglplatform.h includes <X11/Xlib.h>
// (macros such as None, Bool, Status) and EGLNativeDisplayType becomes Display*.
#define EGL_NO_X11
#define MESA_EGL_NO_X11_HEADERS
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/gl.h>

#include <cstring>
#include <map>
#include <mutex>
#include <sstream>

namespace lumis {
namespace {

const char* eglErrorName(EGLint code) {
    switch (code) {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_CURRENT_SURFACE: return "EGL_BAD_CURRENT_SURFACE";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_NATIVE_PIXMAP: return "EGL_BAD_NATIVE_PIXMAP";
    case EGL_BAD_NATIVE_WINDOW: return "EGL_BAD_NATIVE_WINDOW";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE: return "EGL_BAD_SURFACE";
    case EGL_CONTEXT_LOST: return "EGL_CONTEXT_LOST";
    default: return "unknown EGL error";
    }
}

// "HeadlessGlContext: eglInitialize failed: EGL error 0x3001 (EGL_NOT_INITIALIZED). <hint>"
// `code` defaults to the error of the last EGL call; read it before any other EGL call.
[[noreturn]] void throwEglError(const char* call, const char* hint = nullptr,
                                EGLint code = eglGetError()) {
    std::ostringstream message;
    message << "HeadlessGlContext: " << call << " failed: EGL error 0x" << std::hex << code << " ("
            << eglErrorName(code) << ")";
    if (hint) message << ". " << hint;
    throw Error(message.str());
}

bool hasExtension(const char* extensions, const char* name) {
    if (!extensions) return false;
    const std::size_t length = std::strlen(name);
    for (const char* at = std::strstr(extensions, name); at; at = std::strstr(at + 1, name)) {
        const bool starts = at == extensions || at[-1] == ' ';
        const bool ends = at[length] == ' ' || at[length] == '\0';
        if (starts && ends) return true;
    }
    return false;
}

// eglGetPlatformDisplayEXT returns the same EGLDisplay for the same arguments, and
// eglTerminate invalidates every context on it. EGL displays are not reference counted
// (EGL_KHR_display_reference is not in Mesa 22), so two live HeadlessGlContexts would break
// each other on destruction: count the users of each display and terminate with the last.
std::mutex& displayUsersMutex() {
    static std::mutex mutex;
    return mutex;
}
std::map<EGLDisplay, int>& displayUsers() {
    static std::map<EGLDisplay, int> users;
    return users;
}

void acquireDisplay(EGLDisplay display) {
    std::lock_guard lock(displayUsersMutex());
    ++displayUsers()[display];
}

void releaseDisplay(EGLDisplay display) {
    std::lock_guard lock(displayUsersMutex());
    auto found = displayUsers().find(display);
    if (found == displayUsers().end() || --found->second > 0) return;
    displayUsers().erase(found);
    eglTerminate(display);
}

EGLConfig chooseConfig(EGLDisplay display) {
    // A pbuffer-capable config first (what every Mesa driver offers); then any config that can
    // render desktop OpenGL, since we never create a surface.
    const EGLint with_pbuffer[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE,
                                   EGL_OPENGL_BIT, EGL_NONE};
    const EGLint without_surface[] = {EGL_SURFACE_TYPE, 0, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                      EGL_NONE};
    for (const EGLint* attributes : {with_pbuffer, without_surface}) {
        EGLConfig config = nullptr;
        EGLint count = 0;
        if (!eglChooseConfig(display, attributes, &config, 1, &count)) throwEglError("eglChooseConfig");
        if (count > 0) return config;
    }
    throw Error("HeadlessGlContext: eglChooseConfig found no config with EGL_RENDERABLE_TYPE "
                "EGL_OPENGL_BIT (the EGL driver offers no desktop OpenGL)");
}

} // namespace

HeadlessGlContext::HeadlessGlContext() {
    const char* client_extensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!hasExtension(client_extensions, "EGL_MESA_platform_surfaceless"))
        throw Error("HeadlessGlContext: the EGL library does not offer EGL_MESA_platform_surfaceless "
                    "(install Mesa's EGL driver: Debian package libegl-mesa0)");

    auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (!get_platform_display) // eglGetProcAddress sets no error code
        throw Error("HeadlessGlContext: eglGetProcAddress(\"eglGetPlatformDisplayEXT\") returned "
                    "null (the EGL library lacks EGL_EXT_platform_base)");

    EGLDisplay display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (display == EGL_NO_DISPLAY) throwEglError("eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA)");

    EGLint major = 0;
    EGLint minor = 0;
    if (!eglInitialize(display, &major, &minor)) throwEglError("eglInitialize");
    acquireDisplay(display);

    // From here on a failure must give the display back.
    try {
        if (!eglBindAPI(EGL_OPENGL_API)) throwEglError("eglBindAPI(EGL_OPENGL_API)");
        const EGLConfig config = chooseConfig(display);
        // Default attributes: the highest compatibility-profile version (4.5 on llvmpipe). A core
        // profile would hide the fixed-function state Debian's GL2-build of OSG relies on.
        EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, nullptr);
        if (context == EGL_NO_CONTEXT) throwEglError("eglCreateContext");
        if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
            const EGLint code = eglGetError();
            eglDestroyContext(display, context);
            throwEglError("eglMakeCurrent(EGL_NO_SURFACE)",
                          "the driver lacks EGL_KHR_surfaceless_context", code);
        }
        display_ = display;
        context_ = context;
    } catch (...) {
        releaseDisplay(display);
        throw;
    }
}

HeadlessGlContext::~HeadlessGlContext() {
    if (eglGetCurrentContext() == context_)
        eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(display_, context_);
    releaseDisplay(display_);
    // Frees this thread's EGL state, unless another context is still bound on it.
    if (eglGetCurrentContext() == EGL_NO_CONTEXT) eglReleaseThread();
}

namespace {
void bindContext(EGLDisplay display, EGLContext context) {
    if (eglGetCurrentContext() == context) return;
    // The bound API is per thread; another context's destructor may have released it.
    if (!eglBindAPI(EGL_OPENGL_API)) throwEglError("eglBindAPI(EGL_OPENGL_API)");
    if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context))
        throwEglError("eglMakeCurrent(EGL_NO_SURFACE)");
}

// glGetString needs the context current; binding it is free when it already is.
std::string glString(EGLDisplay display, EGLContext context, GLenum name) {
    bindContext(display, context);
    const GLubyte* text = glGetString(name);
    return text ? std::string(reinterpret_cast<const char*>(text)) : std::string();
}
} // namespace

void HeadlessGlContext::makeCurrent() { bindContext(display_, context_); }

std::string HeadlessGlContext::renderer() const { return glString(display_, context_, GL_RENDERER); }

std::string HeadlessGlContext::version() const { return glString(display_, context_, GL_VERSION); }

} // namespace lumis
