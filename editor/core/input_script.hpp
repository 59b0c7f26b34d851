#pragma once
// The scripted input of `lumis-editor --script-input FILE` (the GUI test): one step per line,
// `#` starts a comment. The app plays the steps frame by frame; this only parses them.
//
//   wait N                     N frames (>= 1)
//   move X Y                   pointer to pixel (X, Y) of the window
//   down [left|right|middle]   press a button (default left)
//   up [left|right|middle]     release it
//   click X Y [button]         move, press, release
//   drag X0 Y0 X1 Y1 N [button]  press at the first point, move there in N frames, release
//   scroll DY                  wheel steps (positive: away from the user, zooms in)
//   key CHORD                  press and release, e.g. key ctrl+z (shortcuts.hpp's names)
//   text WORDS…                type the rest of the line
//   screenshot PATH [X Y W H]  write the window (or that region) as PNG
//   select NAME                select the node named NAME (the rest of the line)
//   assert-modified true|false the document's modified marker must be so, else the app fails
//   quit                       end (with no confirmation)
#include <editor/core/shortcuts.hpp>

#include <glm/vec2.hpp>

#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace lumis::editor {

enum class MouseButton { Left = 0, Right = 1, Middle = 2 };

namespace step {
struct Wait { int frames = 1; };
struct Move { glm::dvec2 to{0.0}; };
struct Down { MouseButton button = MouseButton::Left; };
struct Up { MouseButton button = MouseButton::Left; };
struct Click { glm::dvec2 at{0.0}; MouseButton button = MouseButton::Left; };
struct Drag { glm::dvec2 from{0.0}, to{0.0}; int frames = 1; MouseButton button = MouseButton::Left; };
struct Scroll { double steps = 0.0; };
struct Key { Chord chord; };
struct Text { std::string text; };
struct Region { int x = 0, y = 0, width = 0, height = 0; };
struct Screenshot { std::string path; std::optional<Region> region; };
struct Select { std::string name; };
struct AssertModified { bool modified = false; };
struct Quit {};
} // namespace step

using StepAction = std::variant<step::Wait, step::Move, step::Down, step::Up, step::Click, step::Drag, step::Scroll,
                                step::Key, step::Text, step::Screenshot, step::Select, step::AssertModified, step::Quit>;

struct ScriptStep {
    int line = 0; // 1-based, for the app's error messages
    StepAction action;
};

// Limits: a script is test input, but a wrong one must fail clearly, not hang.
inline constexpr int kMaxScriptFrames = 100000;    // of one wait or drag
inline constexpr std::size_t kMaxScriptBytes = 1u << 20;

// Throws lumis::Error "<source>:<line>: <what>" naming the token that was wrong.
std::vector<ScriptStep> parseInputScript(std::string_view text, const std::string& source = "script");
std::vector<ScriptStep> loadInputScript(const std::string& path);

} // namespace lumis::editor
