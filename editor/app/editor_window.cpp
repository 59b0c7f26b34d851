#include "editor_window.hpp"

#include <lumis/core/error.hpp>

#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>
#include <opencv2/core.hpp>

#include <algorithm>

namespace lumis::editor {
namespace {

std::string glfwErrorText()
{
    const char* description = nullptr;
    const int code = glfwGetError(&description);
    return description ? std::string(description) + " (GLFW error " + std::to_string(code) + ")" : "no reason given";
}

} // namespace

EditorWindow::EditorWindow(int width, int height, const std::string& title, bool test_mode) : test_mode_(test_mode)
{
    if (!glfwInit())
        throw Error("lumis-editor: cannot start GLFW: " + glfwErrorText() +
                    " (is there a display? run it under xvfb-run -a without one)");
    // A compatibility context, as the SDK's own (NOTES-deps: Debian's OSG is a GL2 build).
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 0);
    glfwWindowHint(GLFW_RESIZABLE, test_mode ? GLFW_FALSE : GLFW_TRUE);
    window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
    if (window_ == nullptr) {
        const std::string reason = glfwErrorText();
        glfwTerminate();
        throw Error("lumis-editor: cannot open a " + std::to_string(width) + "x" + std::to_string(height) +
                    " OpenGL 3.0 window: " + reason);
    }
    glfwMakeContextCurrent(window_);
    glfwSwapInterval(test_mode ? 0 : 1);

    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    if (test_mode)
        io.IniFilename = nullptr; // the layout is the built-in one, whatever a user saved
    ImGui::StyleColorsDark();
    // Without callbacks in test mode: the script is the only input.
    ImGui_ImplGlfw_InitForOpenGL(window_, !test_mode);
    ImGui_ImplOpenGL3_Init("#version 130");
    last_time_ = glfwGetTime();
}

EditorWindow::~EditorWindow()
{
    glfwMakeContextCurrent(window_);
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    glfwDestroyWindow(window_);
    glfwTerminate();
}

bool EditorWindow::closeRequested() const { return glfwWindowShouldClose(window_) != 0; }
void EditorWindow::setCloseRequested(bool requested) { glfwSetWindowShouldClose(window_, requested ? GLFW_TRUE : GLFW_FALSE); }
void EditorWindow::setTitle(const std::string& title) { glfwSetWindowTitle(window_, title.c_str()); }

void EditorWindow::beginFrame(double fixed_dt)
{
    glfwPollEvents();
    ImGui_ImplOpenGL3_NewFrame();
    if (test_mode_) {
        // What ImGui_ImplGlfw_NewFrame does, without reading the real pointer and keys.
        ImGuiIO& io = ImGui::GetIO();
        int w = 0, h = 0, fw = 0, fh = 0;
        glfwGetWindowSize(window_, &w, &h);
        glfwGetFramebufferSize(window_, &fw, &fh);
        io.DisplaySize = ImVec2(static_cast<float>(w), static_cast<float>(h));
        if (w > 0 && h > 0)
            io.DisplayFramebufferScale = ImVec2(static_cast<float>(fw) / static_cast<float>(w), static_cast<float>(fh) / static_cast<float>(h));
        io.DeltaTime = static_cast<float>(fixed_dt);
    } else {
        ImGui_ImplGlfw_NewFrame();
    }
    ImGui::NewFrame();
}

void EditorWindow::render()
{
    ImGui::Render();
    int w = 0, h = 0;
    glfwGetFramebufferSize(window_, &w, &h);
    glViewport(0, 0, w, h);
    glClearColor(0.10f, 0.10f, 0.11f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

void EditorWindow::present() { glfwSwapBuffers(window_); }

int EditorWindow::framebufferWidth() const
{
    int w = 0, h = 0;
    glfwGetFramebufferSize(window_, &w, &h);
    return w;
}

int EditorWindow::framebufferHeight() const
{
    int w = 0, h = 0;
    glfwGetFramebufferSize(window_, &w, &h);
    return h;
}

cv::Mat EditorWindow::readPixels(int x, int y, int width, int height) const
{
    const int fw = framebufferWidth(), fh = framebufferHeight();
    if (width <= 0 || height <= 0) {
        x = y = 0;
        width = fw;
        height = fh;
    }
    const int x0 = std::clamp(x, 0, fw), y0 = std::clamp(y, 0, fh);
    const int x1 = std::clamp(x + width, 0, fw), y1 = std::clamp(y + height, 0, fh);
    if (x1 <= x0 || y1 <= y0)
        return {};
    cv::Mat bottom_up(y1 - y0, x1 - x0, CV_8UC3);
    glReadBuffer(GL_BACK);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glPixelStorei(GL_PACK_ROW_LENGTH, 0);
    // GL counts rows from the bottom.
    glReadPixels(x0, fh - y1, x1 - x0, y1 - y0, GL_RGB, GL_UNSIGNED_BYTE, bottom_up.data);
    cv::Mat top_down;
    cv::flip(bottom_up, top_down, 0);
    return top_down;
}

} // namespace lumis::editor
