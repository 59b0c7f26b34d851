#include <editor/core/input_script.hpp>

#include <lumis/core/error.hpp>
#include <lumis/core/io/file_io.hpp>

#include <charconv>
#include <cmath>

namespace lumis::editor {

namespace {

struct Line {
    std::string_view text; // without the comment
    std::vector<std::string_view> tokens;
    std::vector<std::size_t> starts; // offset of each token in text
};

Line split(std::string_view text)
{
    Line line;
    const std::size_t hash = text.find('#');
    line.text = text.substr(0, hash);
    std::size_t i = 0;
    while (i < line.text.size()) {
        while (i < line.text.size() && (line.text[i] == ' ' || line.text[i] == '\t' || line.text[i] == '\r'))
            ++i;
        const std::size_t start = i;
        while (i < line.text.size() && line.text[i] != ' ' && line.text[i] != '\t' && line.text[i] != '\r')
            ++i;
        if (i > start) {
            line.tokens.push_back(line.text.substr(start, i - start));
            line.starts.push_back(start);
        }
    }
    return line;
}

class LineParser {
public:
    LineParser(const Line& line, std::string where) : line_(line), where_(std::move(where)) {}

    [[noreturn]] void fail(const std::string& what) const { throw Error(where_ + ": " + what); }

    std::string_view command() const { return line_.tokens[0]; }
    std::size_t count() const { return line_.tokens.size() - 1; }

    void expectCount(std::size_t min, std::size_t max, const char* usage) const
    {
        if (count() < min || count() > max)
            fail(std::string(command()) + ": expected '" + usage + "', got " + std::to_string(count()) +
                 (count() == 1 ? " argument" : " arguments"));
    }

    double number(std::size_t i, const char* what) const
    {
        const std::string_view t = line_.tokens[i];
        double v = 0.0;
        const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
        if (ec != std::errc() || end != t.data() + t.size() || !std::isfinite(v))
            fail(std::string(command()) + ": " + what + " '" + std::string(t) + "' is not a number");
        return v;
    }

    int integer(std::size_t i, const char* what, int min, int max) const
    {
        const std::string_view t = line_.tokens[i];
        int v = 0;
        const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
        if (ec != std::errc() || end != t.data() + t.size())
            fail(std::string(command()) + ": " + what + " '" + std::string(t) + "' is not a whole number");
        if (v < min || v > max)
            fail(std::string(command()) + ": " + what + " " + std::to_string(v) + " is outside [" + std::to_string(min) +
                 ", " + std::to_string(max) + "]");
        return v;
    }

    glm::dvec2 point(std::size_t i) const { return {number(i, "x"), number(i + 1, "y")}; }

    MouseButton button(std::size_t i) const
    {
        if (i > count())
            return MouseButton::Left;
        const std::string_view t = line_.tokens[i];
        if (t == "left")
            return MouseButton::Left;
        if (t == "right")
            return MouseButton::Right;
        if (t == "middle")
            return MouseButton::Middle;
        fail(std::string(command()) + ": unknown button '" + std::string(t) + "' (left, right or middle)");
    }

    // The line after the command word, trimmed (for text and names with spaces).
    std::string rest() const
    {
        if (count() == 0)
            return {};
        std::string_view r = line_.text.substr(line_.starts[1]);
        while (!r.empty() && (r.back() == ' ' || r.back() == '\t' || r.back() == '\r'))
            r.remove_suffix(1);
        return std::string(r);
    }

    std::string_view token(std::size_t i) const { return line_.tokens[i]; }

private:
    const Line& line_;
    std::string where_;
};

StepAction parseStep(const LineParser& p)
{
    const std::string_view cmd = p.command();
    if (cmd == "wait") {
        p.expectCount(1, 1, "wait FRAMES");
        return step::Wait{p.integer(1, "frames", 1, kMaxScriptFrames)};
    }
    if (cmd == "move") {
        p.expectCount(2, 2, "move X Y");
        return step::Move{p.point(1)};
    }
    if (cmd == "down" || cmd == "up") {
        p.expectCount(0, 1, cmd == "down" ? "down [left|right|middle]" : "up [left|right|middle]");
        if (cmd == "down")
            return step::Down{p.button(1)};
        return step::Up{p.button(1)};
    }
    if (cmd == "click") {
        p.expectCount(2, 3, "click X Y [button]");
        return step::Click{p.point(1), p.button(3)};
    }
    if (cmd == "drag") {
        p.expectCount(5, 6, "drag X0 Y0 X1 Y1 FRAMES [button]");
        return step::Drag{p.point(1), p.point(3), p.integer(5, "frames", 1, kMaxScriptFrames), p.button(6)};
    }
    if (cmd == "scroll") {
        p.expectCount(1, 1, "scroll STEPS");
        return step::Scroll{p.number(1, "steps")};
    }
    if (cmd == "key") {
        p.expectCount(1, 1, "key CHORD (e.g. key ctrl+z)");
        try {
            return step::Key{parseChord(p.token(1))};
        } catch (const Error& e) {
            p.fail(e.what());
        }
    }
    if (cmd == "text") {
        if (p.count() == 0)
            p.fail("text: expected 'text WORDS', got nothing to type");
        return step::Text{p.rest()};
    }
    if (cmd == "screenshot") {
        if (p.count() != 1 && p.count() != 5)
            p.expectCount(1, 1, "screenshot PATH [X Y W H]");
        step::Screenshot s{std::string(p.token(1)), std::nullopt};
        if (p.count() == 5) {
            constexpr int kMax = 1 << 15;
            s.region = step::Region{p.integer(2, "x", 0, kMax), p.integer(3, "y", 0, kMax),
                                    p.integer(4, "width", 1, kMax), p.integer(5, "height", 1, kMax)};
        }
        return s;
    }
    if (cmd == "select") {
        if (p.count() == 0)
            p.fail("select: expected 'select NAME', got no name");
        return step::Select{p.rest()};
    }
    if (cmd == "assert-modified") {
        p.expectCount(1, 1, "assert-modified true|false");
        if (p.token(1) == "true")
            return step::AssertModified{true};
        if (p.token(1) == "false")
            return step::AssertModified{false};
        p.fail("assert-modified: '" + std::string(p.token(1)) + "' is neither true nor false");
    }
    if (cmd == "quit") {
        p.expectCount(0, 0, "quit");
        return step::Quit{};
    }
    p.fail("unknown step '" + std::string(cmd) +
           "' (wait, move, down, up, click, drag, scroll, key, text, screenshot, select, assert-modified, quit)");
}

} // namespace

std::vector<ScriptStep> parseInputScript(std::string_view text, const std::string& source)
{
    if (text.size() > kMaxScriptBytes)
        throw Error(source + ": the script is " + std::to_string(text.size()) + " bytes, more than the " +
                    std::to_string(kMaxScriptBytes) + " allowed");
    std::vector<ScriptStep> steps;
    int number = 0;
    std::size_t start = 0;
    while (start <= text.size()) {
        const std::size_t end = text.find('\n', start);
        const std::string_view raw = text.substr(start, end == std::string_view::npos ? text.npos : end - start);
        ++number;
        const Line line = split(raw);
        if (!line.tokens.empty()) {
            const LineParser parser(line, source + ":" + std::to_string(number));
            steps.push_back({number, parseStep(parser)});
        }
        if (end == std::string_view::npos)
            break;
        start = end + 1;
    }
    return steps;
}

std::vector<ScriptStep> loadInputScript(const std::string& path)
{
    return parseInputScript(readFileBytes(path, kMaxScriptBytes, "input script"), path);
}

} // namespace lumis::editor
