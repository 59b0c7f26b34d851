#pragma once
// Several commands as one undo step, or none: what runs inside `body` is one gesture, and when a
// command in it is refused the part already done is undone (it then stays on the redo list
// until the next edit) before the error goes on.
#include <lumis/scene/document/commands.hpp>

#include <cstddef>

namespace lumis::editor::detail {

template <typename F>
void asOneStep(CommandStack& stack, F&& body)
{
    const std::size_t before = stack.size();
    const bool could_redo = stack.canRedo();
    stack.beginGesture();
    try {
        body();
    } catch (...) {
        stack.endGesture();
        if (stack.size() != before || (could_redo && !stack.canRedo()))
            stack.undo();
        throw;
    }
    stack.endGesture();
}

} // namespace lumis::editor::detail
