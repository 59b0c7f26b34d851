#include <editor/core/shortcuts.hpp>

#include <lumis/core/error.hpp>

#include <algorithm>
#include <array>
#include <cctype>

namespace lumis::editor {

namespace {

const std::array<std::string_view, 15> kNamedKeys = {"Delete", "Backspace", "Space", "Enter",  "Escape",
                                                     "Tab",    "Left",      "Right", "Up",     "Down",
                                                     "Home",   "End",       "PageUp", "PageDown", "Insert"};

std::string lower(std::string_view s)
{
    std::string out(s);
    std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return out;
}

// The canonical spelling of a key name in any case, or "" when it is none.
std::string canonicalKey(std::string_view name)
{
    if (name.size() == 1 && std::isalnum(static_cast<unsigned char>(name[0])))
        return std::string(1, static_cast<char>(std::toupper(static_cast<unsigned char>(name[0]))));
    const std::string l = lower(name);
    if (l.size() >= 2 && l.size() <= 3 && l[0] == 'f' && std::all_of(l.begin() + 1, l.end(), ::isdigit)) {
        const int n = std::stoi(l.substr(1));
        if (n >= 1 && n <= 12 && l[1] != '0') {
            std::string key = "F"; // (not "F" + to_string: GCC 12's -Wrestrict false positive)
            key += std::to_string(n);
            return key;
        }
    }
    for (std::string_view k : kNamedKeys)
        if (lower(k) == l)
            return std::string(k);
    if (l == "del")
        return "Delete";
    if (l == "return")
        return "Enter";
    if (l == "esc")
        return "Escape";
    return {};
}

Chord chord(std::string key, bool ctrl = false, bool shift = false) { return Chord{std::move(key), ctrl, shift, false}; }

} // namespace

bool isKeyName(std::string_view name)
{
    const std::string c = canonicalKey(name);
    return !c.empty() && c == name;
}

Chord parseChord(std::string_view text)
{
    Chord c;
    if (text.empty())
        throw Error("empty key chord (expected e.g. ctrl+z)");
    std::size_t start = 0;
    while (true) {
        const std::size_t plus = text.find('+', start);
        const std::string_view part = text.substr(start, plus == std::string_view::npos ? text.npos : plus - start);
        const bool last = plus == std::string_view::npos;
        if (part.empty())
            throw Error("key chord '" + std::string(text) + "': an empty part (expected e.g. ctrl+shift+z)");
        const std::string l = lower(part);
        if (!last) {
            if (l == "ctrl" || l == "control")
                c.ctrl = true;
            else if (l == "shift")
                c.shift = true;
            else if (l == "alt")
                c.alt = true;
            else
                throw Error("key chord '" + std::string(text) + "': unknown modifier '" + std::string(part) +
                            "' (ctrl, shift or alt)");
        } else {
            c.key = canonicalKey(part);
            if (c.key.empty())
                throw Error("key chord '" + std::string(text) + "': unknown key '" + std::string(part) +
                            "' (a letter, a digit, F1-F12, Delete, Space, Enter, Escape, Tab, arrows, ...)");
            return c;
        }
        start = plus + 1;
    }
}

std::string formatChord(const Chord& c)
{
    std::string s;
    if (c.ctrl)
        s += "Ctrl+";
    if (c.shift)
        s += "Shift+";
    if (c.alt)
        s += "Alt+";
    return s + c.key;
}

const std::vector<Shortcut>& shortcuts()
{
    static const std::vector<Shortcut> table = {
        {Action::Undo, chord("Z", true), "Undo", "Undo the last edit (a slider drag or a gizmo move is one step)"},
        {Action::Redo, chord("Z", true, true), "Redo", "Redo the edit undone last"},
        {Action::Redo, chord("Y", true), "Redo", "Redo the edit undone last"},
        {Action::Save, chord("S", true), "Save", "Save the scene (atomically; the autosave file is removed)"},
        {Action::SaveAs, chord("S", true, true), "Save as", "Save the scene to another file"},
        {Action::Open, chord("O", true), "Open", "Open a scene file (asks first when there are unsaved changes)"},
        {Action::New, chord("N", true), "New", "Start an empty scene (asks first when there are unsaved changes)"},
        {Action::Duplicate, chord("D", true), "Duplicate", "Duplicate the selected nodes with their children"},
        {Action::Delete, chord("Delete"), "Delete", "Delete the selected nodes with their children"},
        {Action::Focus, chord("F"), "Focus", "Frame the selected node in the free camera"},
        {Action::TranslateMode, chord("W"), "Move", "Gizmo: move along an axis or in a plane"},
        {Action::RotateMode, chord("E"), "Rotate", "Gizmo: rotate about an axis"},
        {Action::ScaleMode, chord("R"), "Scale", "Gizmo: scale along an axis, or uniformly from the centre"},
        {Action::ToggleSnap, chord("G"), "Snap", "Snapping on or off (grid step, angle step, scale step)"},
        {Action::DropOnPlane, chord("End"), "Drop on plane",
         "Let the selected node down onto the floor or the table top under it (else the nearest plane)"},
        {Action::PlayPause, chord("Space"), "Play / pause", "Run or pause the scene's behaviours (Lua scripts)"},
        {Action::Help, chord("F1"), "Help", "Show this list"},
    };
    return table;
}

std::optional<Action> actionFor(const Chord& c)
{
    for (const Shortcut& s : shortcuts())
        if (s.chord == c)
            return s.action;
    return std::nullopt;
}

std::vector<Chord> chordsFor(Action action)
{
    std::vector<Chord> out;
    for (const Shortcut& s : shortcuts())
        if (s.action == action)
            out.push_back(s.chord);
    return out;
}

std::string actionName(Action action)
{
    for (const Shortcut& s : shortcuts())
        if (s.action == action)
            return s.name;
    return "?";
}

} // namespace lumis::editor
