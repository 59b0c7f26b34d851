// lumis' own calibration YAML parser (issue 11: OpenCV's FileStorage parser hung and crashed on
// hostile text): every construct calibration files use reads to the right tree, and everything
// outside that subset is a "line N" error.
#include <lumis/core/io/detail/calibration_text.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace {

using lumis::CalibrationNode;

constexpr int kDepth = 64;

CalibrationNode yaml(const std::string& text) { return lumis::parseCalibrationYaml(text, kDepth); }

// "line N: reason" of the syntax error `text` gives, or "(no error)".
std::string yamlError(const std::string& text)
{
    try {
        lumis::parseCalibrationYaml(text, kDepth);
    } catch (const lumis::CalibrationSyntaxError& e) {
        return "line " + std::to_string(e.line()) + ": " + e.what();
    }
    return "(no error)";
}

bool starts(const std::string& text, const std::string& prefix) { return text.rfind(prefix, 0) == 0; }

TEST(CalibrationYaml, ReadsBlockMapsSequencesAndScalars)
{
    const CalibrationNode root = yaml("%YAML:1.0\n---\n# a comment\nname: plain words here  # trailing comment\n"
                                      "count: 12\nscale: -2.5e-3\nten: 10.\nhalf: .5\n"
                                      "nested:\n  inner: 1\n  deeper:\n    x: \"q\"\n"
                                      "list:\n  - 1\n  - two\n"
                                      "at_key_column:\n- a\n- b\n"
                                      "after: 3\n");
    ASSERT_TRUE(root.isMap());
    EXPECT_EQ(root.size(), 9u);
    EXPECT_EQ(root["name"].string(), "plain words here");
    EXPECT_TRUE(root["count"].isInt());
    EXPECT_EQ(root["count"].integer(), 12);
    EXPECT_TRUE(root["scale"].isReal());
    EXPECT_DOUBLE_EQ(root["scale"].real(), -2.5e-3);
    EXPECT_DOUBLE_EQ(root["ten"].real(), 10.0);
    EXPECT_TRUE(root["ten"].isReal());
    EXPECT_DOUBLE_EQ(root["half"].real(), 0.5);
    EXPECT_EQ(root["nested"]["inner"].integer(), 1);
    EXPECT_EQ(root["nested"]["deeper"]["x"].string(), "q");
    ASSERT_TRUE(root["list"].isSeq());
    EXPECT_EQ(root["list"].size(), 2u);
    EXPECT_EQ(root["list"][std::size_t{1}].string(), "two");
    ASSERT_TRUE(root["at_key_column"].isSeq());
    EXPECT_EQ(root["at_key_column"][std::size_t{1}].string(), "b");
    EXPECT_EQ(root["after"].integer(), 3);
    EXPECT_EQ(root["after"].line(), 19);
    EXPECT_EQ(root.keyAt(0), "name");
    EXPECT_TRUE(root["absent"].isNone());
    EXPECT_TRUE(root["count"]["not a map"].isNone());
}

TEST(CalibrationYaml, ReadsSequencesOfMapsAsOpenCvAndPeopleWriteThem)
{
    // OpenCV's writer: "-" alone, the map indented below; people: "- key: value" with the rest
    // of the map at the key's column; and sequences of sequences on one line.
    const CalibrationNode root = yaml("lenses:\n   -\n      centre_x: 1.5\n      radius: 2\n   -\n      centre_x: 3\n"
                                      "people:\n  - a: 1\n    b: 2\n  - a: 3\n"
                                      "grid:\n  - - 1\n    - 2\n  - - 3\n");
    ASSERT_EQ(root["lenses"].size(), 2u);
    EXPECT_DOUBLE_EQ(root["lenses"][std::size_t{0}]["centre_x"].real(), 1.5);
    EXPECT_EQ(root["lenses"][std::size_t{0}]["radius"].integer(), 2);
    EXPECT_EQ(root["lenses"][std::size_t{1}]["centre_x"].integer(), 3);
    ASSERT_EQ(root["people"].size(), 2u);
    EXPECT_EQ(root["people"][std::size_t{0}]["b"].integer(), 2);
    EXPECT_EQ(root["people"][std::size_t{1}]["a"].integer(), 3);
    ASSERT_EQ(root["grid"].size(), 2u);
    EXPECT_EQ(root["grid"][std::size_t{0}].size(), 2u);
    EXPECT_EQ(root["grid"][std::size_t{1}][std::size_t{0}].integer(), 3);
}

TEST(CalibrationYaml, ReadsFlowCollectionsOverSeveralLines)
{
    const CalibrationNode root = yaml("data: [ 3.3333333333333331e+02, 2.5e-01,\n       6.41e+02, 0., 1002.,\n"
                                      "       1. ]\n"
                                      "map: { a: 1, \"b c\": [x, 'y z'], d: {} }\n"
                                      "empty: []\n"
                                      "next_line:\n  [ 1, 2 ]\n"
                                      "trailing: [ 1, 2, ]\n");
    ASSERT_EQ(root["data"].size(), 6u);
    EXPECT_DOUBLE_EQ(root["data"][std::size_t{0}].real(), 3.3333333333333331e+02);
    EXPECT_DOUBLE_EQ(root["data"][std::size_t{5}].real(), 1.0);
    EXPECT_EQ(root["data"][std::size_t{5}].line(), 3);
    EXPECT_EQ(root["map"]["a"].integer(), 1);
    EXPECT_EQ(root["map"]["b c"][std::size_t{1}].string(), "y z");
    EXPECT_TRUE(root["map"]["d"].isMap());
    EXPECT_EQ(root["map"]["d"].size(), 0u);
    EXPECT_TRUE(root["empty"].isSeq());
    EXPECT_EQ(root["next_line"].size(), 2u);
    EXPECT_EQ(root["trailing"].size(), 2u);
}

TEST(CalibrationYaml, ReadsQuotedScalarsTagsAndNumbersAsOpenCvDoes)
{
    const CalibrationNode root = yaml("%YAML 1.2\n---\n"
                                      "dq: \"a\\\"b\\\\c\\n\\t\\u00e9\\x41\\'\"\n" // \' is what OpenCV writes
                                      "sq: 'it''s # not a comment'\n"
                                      "\"quoted key\": 1\n"
                                      "number_as_string: \"12\"\n"
                                      "nan: .Nan\nninf: -.Inf\ninf: .inf\nhex: 0x1F\nbig: 123456789012345678901234567890\n"
                                      "huge: 1e400\nword: true\n"
                                      "K: !!opencv-matrix\n   rows: 1\n   cols: 1\n   dt: d\n   data: [ 1. ]\n"
                                      "F: !!opencv-matrix { rows: 1, cols: 1, dt: f, data: [ 2 ] }\n");
    EXPECT_EQ(root["dq"].string(), "a\"b\\c\n\t\xc3\xa9" "A'");
    EXPECT_EQ(root["sq"].string(), "it's # not a comment");
    EXPECT_EQ(root["quoted key"].integer(), 1);
    EXPECT_TRUE(root["number_as_string"].isString());
    EXPECT_TRUE(std::isnan(root["nan"].real()));
    EXPECT_EQ(root["ninf"].real(), -INFINITY);
    EXPECT_EQ(root["inf"].real(), INFINITY);
    EXPECT_TRUE(root["hex"].isString()); // OpenCV-style decimal numbers only
    EXPECT_TRUE(root["big"].isReal());
    EXPECT_DOUBLE_EQ(root["big"].real(), 1.2345678901234568e29);
    EXPECT_EQ(root["huge"].real(), INFINITY); // refused as non-finite by the readers
    EXPECT_EQ(root["word"].string(), "true");
    EXPECT_EQ(root["K"].tag(), "opencv-matrix");
    EXPECT_EQ(root["K"]["dt"].string(), "d");
    EXPECT_EQ(root["F"].tag(), "opencv-matrix");
    EXPECT_EQ(root["F"]["data"][std::size_t{0}].integer(), 2);
    EXPECT_EQ(root["dq"].tag(), "");
}

TEST(CalibrationYaml, AcceptsCrLfLineEndsAndAnIndentedRoot)
{
    const CalibrationNode root = yaml("%YAML:1.0\r\n  a: 1\r\n  b:\r\n    - 2\r\n");
    EXPECT_EQ(root["a"].integer(), 1);
    EXPECT_EQ(root["b"][std::size_t{0}].integer(), 2);
    EXPECT_TRUE(yaml("%YAML:1.0\n# only a comment\n").isNone());
    EXPECT_TRUE(yaml("[1, 2]").isSeq());
    EXPECT_EQ(yaml("just words").string(), "just words");
}

TEST(CalibrationYaml, EverythingOutsideTheSubsetIsALineNumberedError)
{
    const std::pair<std::string, std::string> cases[] = {
        // The finds that OpenCV's parser never returned from (fuzzing, issue 11).
        {"%YAML:1.0\n---%:1\n--,-\nr", "line 2: '---' must stand alone"},
        {"%YAML:1.0\n g: 9\nab  -\nc", "line 3: indented 0 spaces, which matches no enclosing block level"},
        {"%YAML:1.0\n g: 9\nab:  -\nc: 1", "line 3: indented 0 spaces, which matches no enclosing block level"},
        {"%YAML:1.0\nk:\n   pp --\n   pp  roll_de 2.\n", "line 3: neither 'key: value' nor a '- ' entry"},
        // Multi-line plain scalars, anchors, aliases, block scalars, explicit keys.
        {"a: hello\n  world\n", "line 2: indented 2 spaces, deeper than the line before it"},
        {"a: &x 1\n", "line 1: anchors ('&') are not read"},
        {"a: *x\n", "line 1: aliases ('*') are not read"},
        {"a: |\n  text\n", "line 1: block scalars"},
        {"a: >\n  text\n", "line 1: block scalars"},
        {"? a\n: 1\n", "line 1: explicit keys ('? ') are not read"},
        // Indentation.
        {"a:\n\tb: 1\n", "line 2: a tab in the indentation"},
        {"a:\n    b: 1\n  c: 2\n", "line 3: indented 2 spaces, which matches no enclosing block level"},
        {"a: 1\n - b\n", "line 2: indented 1 spaces, deeper than the line before it"},
        // Documents and directives.
        {"%YAML:1.0\n---\na: 1\n---\nb: 1\n", "line 4: a second YAML document"},
        {"a: 1\n%YAML:1.0\n", "line 2: a '%' directive after the document's start"},
        {"%TAG ! tag:x\na: 1\n", "line 1: the directive '%TAG ! tag:x' is not read"},
        {"a: 1\n...\nb: 2\n", "line 3: content after the document's end"},
        {"--- a: 1\n", "line 1: '---' must stand alone"},
        // Keys and values.
        {"a: 1\na: 2\n", "line 2: the key 'a' appears twice"},
        {"a:\n", "line 1: the key 'a' has no value"},
        {"a:\nb: 1\n", "line 1: the key 'a' has no value"},
        {"s:\n  -\n  - 1\n", "line 2: the '- ' entry has no value"},
        {"a: - 1\n", "line 1: a '- ' entry on its key's line"},
        {"a: b: c\n", "line 1: a 'key: value' on another key's line"},
        {"a:\n  b: 1\n  - 2\n", "line 3: a '- ' entry among a map's keys"},
        {"- 1\nb: 2\n", "line 2: neither 'key: value' nor a '- ' entry"},
        {"a: !!str 1\n", "line 1: the tag '!!str' is not read"},
        {"a: !!opencv-matrix\n  - 1\n", "line 2: !!opencv-matrix must tag a map"},
        {"a: !!opencv-matrix [1]\n", "line 1: !!opencv-matrix must tag a map"},
        {"a: \"open\n", "line 1: a double-quoted string that does not end on its line"},
        {"a: 'open\n", "line 1: a single-quoted string that does not end on its line"},
        {"a: \"\\q\"\n", "line 1: an unknown escape '\\q'"},
        {"a: \"x\" y\n", "line 1: more after a quoted string"},
        {"a\rb: 1\n", "line 1: a carriage return inside a line"},
        // Flow collections.
        {"a: [1, 2\nb: 3\n", "line 2: expected ',' or ']' after an item"},
        {"a: [1, 2", "line 1: the '[' opened on line 1 is never closed"},
        {"a: [1,\n---\n]", "line 2: a document marker '---' inside"},
        {"a: [1, , 2]\n", "line 1: a stray ','"},
        {"a: [x: 1]\n", "line 1: 'key: value' inside a '[ ]' sequence is not read"},
        {"a: {b}\n", "line 1: expected ':' after the key 'b'"},
        {"a: {b: }\n", "line 1: the key 'b' has no value"},
        {"a: {b: 1, b: 2}\n", "line 1: the key 'b' appears twice"},
        {"a: [1] x\n", "line 1: more after the closing bracket"},
        {"a: [1}\n", "line 1: expected ',' or ']'"},
        {"a: {x: 1]\n", "line 1: expected ',' or '}'"},
    };
    for (const auto& [text, expected] : cases)
        EXPECT_TRUE(starts(yamlError(text), expected)) << "text: " << text << "\nerror: " << yamlError(text);
}

TEST(CalibrationYaml, NestingIsBoundedInBlocksAndFlows)
{
    std::string block;
    for (int level = 0; level < 70; ++level)
        block += std::string(static_cast<std::size_t>(level), ' ') + "k:\n";
    block += std::string(70, ' ') + "k: 1\n";
    try {
        yaml(block);
        ADD_FAILURE() << "no error";
    } catch (const lumis::CalibrationSyntaxError& e) {
        EXPECT_TRUE(e.tooDeep());
        EXPECT_EQ(e.line(), 64); // the key whose block would be level 65
    }
    const std::string flow = "a:\n  b: " + std::string(63, '[') + std::string(63, ']') + "\n";
    EXPECT_THROW(yaml(flow), lumis::CalibrationSyntaxError); // 2 block levels + 63 flow levels = 65
    const std::string fits = "a: " + std::string(63, '[') + std::string(63, ']') + "\n";
    EXPECT_NO_THROW(yaml(fits)); // 64
    try {
        yaml("a: " + std::string(1000000, '['));
        ADD_FAILURE() << "no error";
    } catch (const lumis::CalibrationSyntaxError& e) {
        EXPECT_TRUE(e.tooDeep());
    }
}

} // namespace
