#include "cli_options.hpp"

#include <charconv>

namespace lumis::editor {
namespace {

int parseCount(const std::string& option, const std::string& text, int minimum, int maximum)
{
    int value = 0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (error != std::errc() || end != text.data() + text.size() || value < minimum || value > maximum)
        throw UsageError(option + ": expected a whole number from " + std::to_string(minimum) + " to " +
                         std::to_string(maximum) + ", got '" + text + "'");
    return value;
}

// "1280x720": both sides within what a window can reasonably be.
void parseSize(const std::string& text, int& width, int& height)
{
    const std::size_t x = text.find_first_of("xX");
    if (x == std::string::npos)
        throw UsageError("--size: expected WIDTHxHEIGHT (e.g. 1280x720), got '" + text + "'");
    width = parseCount("--size (width)", text.substr(0, x), 320, 8192);
    height = parseCount("--size (height)", text.substr(x + 1), 240, 8192);
}

} // namespace

const char* editorUsage()
{
    return "usage: lumis-editor [SCENE] [--size WxH] [--script-input FILE] [--frames N] [--screenshot-dir DIR]\n"
           "                    [--timing-out FILE]\n"
           "  SCENE               a scene document (.json) to open; without it, a new scene\n"
           "  --size WxH          window size in pixels (default 1280x720)\n"
           "  --script-input FILE test mode: play the input script (fixed time step, no autosave timer)\n"
           "  --frames N          quit after N frames\n"
           "  --screenshot-dir DIR  where the script's relative screenshot paths are written\n"
           "  --timing-out FILE   write the frame-time breakdown (JSON) at exit\n";
}

EditorOptions parseEditorOptions(const std::vector<std::string>& args)
{
    EditorOptions options;
    for (std::size_t i = 0; i < args.size(); ++i) {
        const std::string& arg = args[i];
        auto value = [&]() -> const std::string& {
            if (i + 1 >= args.size())
                throw UsageError(arg + ": needs a value");
            return args[++i];
        };
        if (arg == "-h" || arg == "--help")
            options.help = true;
        else if (arg == "--size")
            parseSize(value(), options.width, options.height);
        else if (arg == "--script-input")
            options.script_input = value();
        else if (arg == "--frames")
            options.frames = parseCount("--frames", value(), 1, 100000000);
        else if (arg == "--screenshot-dir")
            options.screenshot_dir = value();
        else if (arg == "--timing-out")
            options.timing_out = value();
        else if (!arg.empty() && arg[0] == '-')
            throw UsageError(arg + ": unknown option");
        else if (options.scene.empty())
            options.scene = arg;
        else
            throw UsageError("'" + arg + "': only one scene can be opened (already given '" + options.scene + "')");
    }
    return options;
}

} // namespace lumis::editor
