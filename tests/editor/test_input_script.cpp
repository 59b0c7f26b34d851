#include <editor/core/input_script.hpp>

#include <lumis/core/error.hpp>

#include <gtest/gtest.h>

using namespace lumis::editor;

namespace {

std::string errorOf(const std::string& text)
{
    try {
        parseInputScript(text, "gui.steps");
    } catch (const lumis::Error& e) {
        return e.what();
    }
    return "(accepted)";
}

template <typename T>
const T& as(const ScriptStep& s)
{
    return std::get<T>(s.action);
}

} // namespace

TEST(InputScript, ParsesEveryStep)
{
    const std::string text = "# select the sphere and drag a slider\n"
                             "wait 2\n"
                             "\n"
                             "move 10 20.5   # a comment after a step\n"
                             "down\n"
                             "up right\n"
                             "click 640 360 middle\n"
                             "drag 100 200 300 200 30\n"
                             "scroll -2\n"
                             "key ctrl+shift+z\n"
                             "text  hello world \n"
                             "screenshot out/view.png 0 20 640 360\n"
                             "screenshot out/all.png\n"
                             "select shader ball\n"
                             "assert-modified true\n"
                             "quit\n";
    const std::vector<ScriptStep> steps = parseInputScript(text);
    ASSERT_EQ(steps.size(), 14u);
    EXPECT_EQ(steps[0].line, 2);
    EXPECT_EQ(as<step::Wait>(steps[0]).frames, 2);
    EXPECT_EQ(steps[1].line, 4);
    EXPECT_EQ(as<step::Move>(steps[1]).to, glm::dvec2(10, 20.5));
    EXPECT_EQ(as<step::Down>(steps[2]).button, MouseButton::Left);
    EXPECT_EQ(as<step::Up>(steps[3]).button, MouseButton::Right);
    EXPECT_EQ(as<step::Click>(steps[4]).at, glm::dvec2(640, 360));
    EXPECT_EQ(as<step::Click>(steps[4]).button, MouseButton::Middle);
    const auto& drag = as<step::Drag>(steps[5]);
    EXPECT_EQ(drag.from, glm::dvec2(100, 200));
    EXPECT_EQ(drag.to, glm::dvec2(300, 200));
    EXPECT_EQ(drag.frames, 30);
    EXPECT_EQ(as<step::Scroll>(steps[6]).steps, -2.0);
    EXPECT_EQ(as<step::Key>(steps[7]).chord, (Chord{"Z", true, true, false}));
    EXPECT_EQ(as<step::Text>(steps[8]).text, "hello world");
    const auto& shot = as<step::Screenshot>(steps[9]);
    EXPECT_EQ(shot.path, "out/view.png");
    ASSERT_TRUE(shot.region);
    EXPECT_EQ(shot.region->y, 20);
    EXPECT_EQ(shot.region->width, 640);
    EXPECT_FALSE(as<step::Screenshot>(steps[10]).region);
    EXPECT_EQ(as<step::Select>(steps[11]).name, "shader ball");
    EXPECT_TRUE(as<step::AssertModified>(steps[12]).modified);
    EXPECT_TRUE(std::holds_alternative<step::Quit>(steps[13].action));
    EXPECT_EQ(steps[13].line, 16);
}

TEST(InputScript, EmptyAndCommentOnlyScriptsHaveNoSteps)
{
    EXPECT_TRUE(parseInputScript("").empty());
    EXPECT_TRUE(parseInputScript("# nothing\n   \n\t# still nothing").empty());
    EXPECT_EQ(parseInputScript("quit").size(), 1u); // no final newline
    EXPECT_EQ(parseInputScript("wait 1\r\nquit\r\n").size(), 2u); // CRLF
}

TEST(InputScript, ErrorsNameTheLineAndTheToken)
{
    EXPECT_EQ(errorOf("wait 2\nwiat 3\n"), "gui.steps:2: unknown step 'wiat' (wait, move, down, up, click, drag, scroll, "
                                           "key, text, screenshot, select, assert-modified, quit)");
    EXPECT_EQ(errorOf("move 10 abc"), "gui.steps:1: move: y 'abc' is not a number");
    EXPECT_EQ(errorOf("move 10"), "gui.steps:1: move: expected 'move X Y', got 1 argument");
    EXPECT_EQ(errorOf("wait 0"), "gui.steps:1: wait: frames 0 is outside [1, 100000]");
    EXPECT_EQ(errorOf("wait 2.5"), "gui.steps:1: wait: frames '2.5' is not a whole number");
    EXPECT_EQ(errorOf("\n\ndown left2"), "gui.steps:3: down: unknown button 'left2' (left, right or middle)");
    EXPECT_NE(errorOf("key ctrl+hyper").find("gui.steps:1: key chord 'ctrl+hyper': unknown key 'hyper'"),
              std::string::npos);
    EXPECT_EQ(errorOf("assert-modified yes"), "gui.steps:1: assert-modified: 'yes' is neither true nor false");
    EXPECT_EQ(errorOf("screenshot a.png 1 2 3"), "gui.steps:1: screenshot: expected 'screenshot PATH [X Y W H]', got 4 arguments");
    EXPECT_EQ(errorOf("screenshot a.png 0 0 0 10"), "gui.steps:1: screenshot: width 0 is outside [1, 32768]");
    EXPECT_EQ(errorOf("select"), "gui.steps:1: select: expected 'select NAME', got no name");
    EXPECT_EQ(errorOf("quit now"), "gui.steps:1: quit: expected 'quit', got 1 argument");
    EXPECT_EQ(errorOf("move nan 1"), "gui.steps:1: move: x 'nan' is not a number");
    EXPECT_EQ(errorOf("drag 0 0 1 1 100001"), "gui.steps:1: drag: frames 100001 is outside [1, 100000]");
}

TEST(InputScript, RefusesAnOversizedScript)
{
    const std::string big(kMaxScriptBytes + 1, '#');
    EXPECT_NE(errorOf(big).find("more than the 1048576 allowed"), std::string::npos);
}

TEST(InputScript, LoadNamesAMissingFile)
{
    try {
        loadInputScript("/nonexistent/steps.txt");
        FAIL() << "a missing file was read";
    } catch (const lumis::Error& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent/steps.txt"), std::string::npos) << e.what();
    }
}
