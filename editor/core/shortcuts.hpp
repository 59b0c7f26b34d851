#pragma once
// The editor's keyboard shortcuts: action ↔ chord, with the help text the help window lists.
// A chord is a key name and modifiers; the app maps its key codes to these names.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace lumis::editor {

// Key names: "A"…"Z", "0"…"9", "F1"…"F12", "Delete", "Backspace", "Space", "Enter", "Escape",
// "Tab", "Left", "Right", "Up", "Down", "Home", "End", "PageUp", "PageDown", "Insert".
struct Chord {
    std::string key;
    bool ctrl = false, shift = false, alt = false;
    bool operator==(const Chord&) const = default;
};

// "ctrl+shift+z", "Ctrl+S", "delete", "f1", "space" (case and the order of modifiers do not
// matter). Throws lumis::Error naming the unknown part.
Chord parseChord(std::string_view text);
// "Ctrl+Shift+Z".
std::string formatChord(const Chord& chord);
bool isKeyName(std::string_view name); // one of the names above, exactly

enum class Action {
    Undo, Redo, Save, SaveAs, Open, New, Duplicate, Delete, Focus,
    TranslateMode, RotateMode, ScaleMode, ToggleSnap, DropOnPlane, PlayPause, Help,
};

struct Shortcut {
    Action action;
    Chord chord;
    std::string name; // "Undo"
    std::string help; // "Undo the last edit (a slider drag is one step)"
};

// Every shortcut, in the order the help window lists them (an action may have several chords).
const std::vector<Shortcut>& shortcuts();
std::optional<Action> actionFor(const Chord& chord);
std::vector<Chord> chordsFor(Action action);
std::string actionName(Action action);

} // namespace lumis::editor
