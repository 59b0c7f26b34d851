#include <editor/core/shortcuts.hpp>

#include <lumis/core/error.hpp>

#include <gtest/gtest.h>

#include <set>

using namespace lumis::editor;

TEST(Shortcuts, ParsesChordsInAnyCaseAndOrder)
{
    EXPECT_EQ(parseChord("ctrl+z"), (Chord{"Z", true, false, false}));
    EXPECT_EQ(parseChord("Shift+Ctrl+Z"), (Chord{"Z", true, true, false}));
    EXPECT_EQ(parseChord("alt+f4"), (Chord{"F4", false, false, true}));
    EXPECT_EQ(parseChord("delete"), (Chord{"Delete", false, false, false}));
    EXPECT_EQ(parseChord("SPACE"), (Chord{"Space", false, false, false}));
    EXPECT_EQ(parseChord("F12").key, "F12");
    EXPECT_EQ(parseChord("7").key, "7");
    EXPECT_EQ(formatChord(parseChord("shift+ctrl+s")), "Ctrl+Shift+S");
}

TEST(Shortcuts, RefusesUnknownPartsNamingThem)
{
    const auto message = [](const char* text) {
        try {
            parseChord(text);
        } catch (const lumis::Error& e) {
            return std::string(e.what());
        }
        return std::string("(accepted)");
    };
    EXPECT_NE(message("hyper+z").find("unknown modifier 'hyper'"), std::string::npos);
    EXPECT_NE(message("ctrl+zz").find("unknown key 'zz'"), std::string::npos);
    EXPECT_NE(message("F13").find("unknown key 'F13'"), std::string::npos);
    EXPECT_NE(message("F0").find("unknown key"), std::string::npos);
    EXPECT_NE(message("ctrl+").find("empty part"), std::string::npos);
    EXPECT_NE(message("").find("empty key chord"), std::string::npos);
    EXPECT_TRUE(isKeyName("Delete"));
    EXPECT_FALSE(isKeyName("delete")); // the canonical spelling only
}

TEST(Shortcuts, TableHasTheIssuesChords)
{
    EXPECT_EQ(actionFor(parseChord("ctrl+z")), Action::Undo);
    EXPECT_EQ(actionFor(parseChord("ctrl+shift+z")), Action::Redo);
    EXPECT_EQ(actionFor(parseChord("ctrl+y")), Action::Redo);
    EXPECT_EQ(actionFor(parseChord("ctrl+s")), Action::Save);
    EXPECT_EQ(actionFor(parseChord("ctrl+shift+s")), Action::SaveAs);
    EXPECT_EQ(actionFor(parseChord("ctrl+o")), Action::Open);
    EXPECT_EQ(actionFor(parseChord("ctrl+n")), Action::New);
    EXPECT_EQ(actionFor(parseChord("ctrl+d")), Action::Duplicate);
    EXPECT_EQ(actionFor(parseChord("delete")), Action::Delete);
    EXPECT_EQ(actionFor(parseChord("f")), Action::Focus);
    EXPECT_EQ(actionFor(parseChord("w")), Action::TranslateMode);
    EXPECT_EQ(actionFor(parseChord("e")), Action::RotateMode);
    EXPECT_EQ(actionFor(parseChord("r")), Action::ScaleMode);
    EXPECT_EQ(actionFor(parseChord("g")), Action::ToggleSnap);
    EXPECT_EQ(actionFor(parseChord("end")), Action::DropOnPlane);
    EXPECT_EQ(actionFor(parseChord("space")), Action::PlayPause);
    EXPECT_EQ(actionFor(parseChord("f1")), Action::Help);
    EXPECT_EQ(actionFor(parseChord("ctrl+w")), std::nullopt); // W alone is a mode, not Ctrl+W
    EXPECT_EQ(chordsFor(Action::Redo).size(), 2u);
    EXPECT_EQ(actionName(Action::SaveAs), "Save as");
}

TEST(Shortcuts, EveryChordIsUniqueAndHasHelp)
{
    std::set<std::string> seen;
    for (const Shortcut& s : shortcuts()) {
        EXPECT_TRUE(seen.insert(formatChord(s.chord)).second) << formatChord(s.chord) << " is bound twice";
        EXPECT_FALSE(s.help.empty()) << s.name;
        EXPECT_TRUE(isKeyName(s.chord.key)) << s.chord.key;
        EXPECT_EQ(parseChord(formatChord(s.chord)), s.chord); // the help window's text parses back
    }
}
