#pragma once
// lumis-editor's frame loop: input (the window's, or the input script's in test mode), the
// panels, the behaviours, autosave, drawing, and rebuilding the views when the session replaces
// its document (open, new, recover, save as elsewhere).
#include "cli_options.hpp"

namespace lumis::editor {

// Runs the editor until it quits; returns the process exit code (0; 1 for a scene that cannot be
// opened, a failed input script assertion or screenshot).
int runEditor(const EditorOptions& options);

} // namespace lumis::editor
