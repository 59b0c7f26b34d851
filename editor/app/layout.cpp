#include "panels.hpp"

#include <algorithm>

namespace lumis::editor {

Layout layoutFor(float width, float height)
{
    Layout l;
    l.tree_w = std::clamp(width * 0.19f, 180.0f, 320.0f);
    l.inspector_w = std::clamp(width * 0.26f, 260.0f, 420.0f);
    l.viewport_x = l.tree_w;
    l.viewport_w = width - l.tree_w - l.inspector_w;
    l.inspector_x = width - l.inspector_w;
    l.top_h = std::floor((height - l.menu_height) * 0.62f);
    l.bottom_y = l.menu_height + l.top_h;
    l.bottom_h = height - l.bottom_y;
    return l;
}

} // namespace lumis::editor
