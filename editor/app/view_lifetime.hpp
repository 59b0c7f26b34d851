#pragma once
// The views over the session's document — selection, material edit, viewport and preview
// renderers, behaviour host — subscribe to it, so they must go before the session replaces it
// (open, new, recover, save as into another folder) and be rebuilt over the new one.
#include "editor_state.hpp"

namespace lumis::editor {

// Builds them when missing or when the session's document changed (generation()).
void syncViews(EditorState& state);
// Destroys them (before the session replaces its document; at exit).
void detachViews(EditorState& state);

} // namespace lumis::editor
