#include <lumis/lua/script_error.hpp>

namespace lumis {

const char* scriptErrorKindName(ScriptErrorKind kind)
{
    switch (kind) {
    case ScriptErrorKind::File: return "file";
    case ScriptErrorKind::Syntax: return "syntax";
    case ScriptErrorKind::Runtime: return "runtime";
    case ScriptErrorKind::Declaration: return "declaration";
    case ScriptErrorKind::Budget: return "budget";
    case ScriptErrorKind::Time: return "time";
    case ScriptErrorKind::Memory: return "memory";
    }
    return "unknown";
}

std::string ScriptError::describe() const
{
    std::string text = file;
    if (line > 0)
        text += ':' + std::to_string(line);
    text += ": ";
    text += message;
    if (!callback.empty()) {
        text += " (in ";
        text += callback;
        text += ')';
    }
    return text;
}

} // namespace lumis
