#pragma once
// lumis-editor's command line: `lumis-editor [SCENE] [--size WxH] [--script-input FILE]
// [--frames N] [--screenshot-dir DIR]`. A bad option is a usage error (exit 2) whose message
// names the option and what was wrong.
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace lumis::editor {

struct EditorOptions {
    std::string scene;          // the scene file to open (empty: a new scene)
    int width = 1280, height = 720;
    std::string script_input;   // test mode: the input script to play (editor/core/input_script.hpp)
    std::optional<int> frames;  // stop after this many frames (test mode, measurements)
    std::string screenshot_dir; // where relative screenshot paths of the script go (default: .)
    std::string timing_out;     // write the frame-time breakdown as JSON here when the run ends
    bool help = false;
};

// What a usage error says; main prints it with the usage text and exits 2.
class UsageError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Throws UsageError naming the option.
EditorOptions parseEditorOptions(const std::vector<std::string>& args);
const char* editorUsage();

} // namespace lumis::editor
