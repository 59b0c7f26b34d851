#include "key_names.hpp"

#include <GLFW/glfw3.h>

#include <utility>
#include <vector>

namespace lumis::editor {
namespace {

const std::vector<std::pair<int, std::string>>& table()
{
    static const std::vector<std::pair<int, std::string>> keys = [] {
        std::vector<std::pair<int, std::string>> t;
        for (int i = 0; i < 26; ++i)
            t.emplace_back(GLFW_KEY_A + i, std::string(1, static_cast<char>('A' + i)));
        for (int i = 0; i < 10; ++i)
            t.emplace_back(GLFW_KEY_0 + i, std::string(1, static_cast<char>('0' + i)));
        for (int i = 0; i < 12; ++i) {
            std::string name(1, 'F');
            name += std::to_string(i + 1);
            t.emplace_back(GLFW_KEY_F1 + i, name);
        }
        t.insert(t.end(), {{GLFW_KEY_DELETE, "Delete"}, {GLFW_KEY_BACKSPACE, "Backspace"}, {GLFW_KEY_SPACE, "Space"},
                           {GLFW_KEY_ENTER, "Enter"}, {GLFW_KEY_ESCAPE, "Escape"}, {GLFW_KEY_TAB, "Tab"},
                           {GLFW_KEY_LEFT, "Left"}, {GLFW_KEY_RIGHT, "Right"}, {GLFW_KEY_UP, "Up"},
                           {GLFW_KEY_DOWN, "Down"}, {GLFW_KEY_HOME, "Home"}, {GLFW_KEY_END, "End"},
                           {GLFW_KEY_PAGE_UP, "PageUp"}, {GLFW_KEY_PAGE_DOWN, "PageDown"}, {GLFW_KEY_INSERT, "Insert"}});
        return t;
    }();
    return keys;
}

} // namespace

std::optional<int> glfwKeyFor(const std::string& name)
{
    for (const auto& [code, key] : table())
        if (key == name)
            return code;
    return std::nullopt;
}

std::optional<std::string> keyNameFor(int glfw_key)
{
    for (const auto& [code, key] : table())
        if (code == glfw_key)
            return key;
    return std::nullopt;
}

const int* namedKeys(int& count)
{
    static const std::vector<int> codes = [] {
        std::vector<int> c;
        for (const auto& entry : table())
            c.push_back(entry.first);
        return c;
    }();
    count = static_cast<int>(codes.size());
    return codes.data();
}

} // namespace lumis::editor
