#pragma once
// A script's failure, as a value: LuaRuntime never lets a script's error throw through it.
#include <string>

namespace lumis {

enum class ScriptErrorKind {
    File,        // the script file could not be read (missing, not a regular file, too large)
    Syntax,      // the chunk did not compile (or was not text)
    Runtime,     // a Lua error: error(), a bad operation, a binding refusing its arguments
    Declaration, // the table the script returned is not a valid behaviour (callbacks, properties)
    Budget,      // the callback spent its instruction budget
    Time,        // the callback ran past its time limit
    Memory,      // the runtime's memory cap was reached
};

const char* scriptErrorKindName(ScriptErrorKind kind);

struct ScriptError {
    ScriptErrorKind kind = ScriptErrorKind::Runtime;
    std::string file;      // the script file, as given to LuaRuntime::loadScript
    int line = 0;          // 0 when unknown (a memory error, a declaration as a whole)
    std::string callback;  // "on_update", …, or "load" for the chunk itself
    std::string message;   // what went wrong, without the file:line prefix
    std::string traceback; // Lua's stack traceback at the error, when there was one

    // "file:line: message (in on_update)" — one line, for a log.
    std::string describe() const;
};

} // namespace lumis
