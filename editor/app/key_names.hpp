#pragma once
// GLFW key codes ↔ the key names of editor/core's shortcuts ("Z", "F1", "Delete", …). ImGui's
// GLFW backend indexes io.KeysDown by GLFW key code, so these are ImGui's key indices too.
#include <optional>
#include <string>

namespace lumis::editor {

std::optional<int> glfwKeyFor(const std::string& name);
std::optional<std::string> keyNameFor(int glfw_key);
// Every key code that has a name (the app checks these for shortcuts each frame).
const int* namedKeys(int& count);

} // namespace lumis::editor
