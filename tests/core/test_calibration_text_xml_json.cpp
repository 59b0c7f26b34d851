// lumis' own calibration XML and JSON parsers (issue 11): OpenCV's formats read to the right tree,
// anything else is a "line N" error — the SEGV input that OpenCV's XML parser crashed on included.
#include <lumis/core/io/detail/calibration_text.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace {

using lumis::CalibrationNode;

constexpr int kDepth = 64;

std::string errorOf(const std::string& text)
{
    try {
        lumis::parseCalibrationText(text, kDepth);
    } catch (const lumis::CalibrationSyntaxError& e) {
        return "line " + std::to_string(e.line()) + ": " + e.what();
    }
    return "(no error)";
}

bool starts(const std::string& text, const std::string& prefix) { return text.rfind(prefix, 0) == 0; }

std::string repeat(const std::string& s, int n)
{
    std::string out;
    for (int i = 0; i < n; ++i)
        out += s;
    return out;
}

TEST(CalibrationXml, ReadsOpenCvsFormat)
{
    const CalibrationNode root = lumis::parseCalibrationText(
        "<?xml version=\"1.0\"?>\n<opencv_storage>\n<!-- a comment -->\n<image_width>1280</image_width>\n"
        "<camera_matrix type_id=\"opencv-matrix\">\n  <rows>3</rows>\n  <cols>1</cols>\n  <dt>d</dt>\n"
        "  <data>\n    3.3333333333333331e+02 <!-- between --> 2.5e-01\n    1.</data></camera_matrix>\n"
        "<str>\"hello world\"</str>\n<amp>\"a&lt;b&amp;c&quot;d&apos;&#233;&#x41;\"</amp>\n<word>plain</word>\n"
        "<nan>.Nan</nan>\n<empty></empty>\n<also_empty/>\n"
        "<lenses>\n  <_>\n    <centre_x>9.58e+02</centre_x></_>\n  <_>\n    <centre_x>1</centre_x></_></lenses>\n"
        "</opencv_storage>\n",
        kDepth);
    ASSERT_TRUE(root.isMap());
    EXPECT_EQ(root["image_width"].integer(), 1280);
    const CalibrationNode& k = root["camera_matrix"];
    EXPECT_EQ(k.tag(), "opencv-matrix");
    EXPECT_EQ(k["rows"].integer(), 3);
    EXPECT_EQ(k["dt"].string(), "d");
    ASSERT_TRUE(k["data"].isSeq());
    ASSERT_EQ(k["data"].size(), 3u);
    EXPECT_DOUBLE_EQ(k["data"][std::size_t{0}].real(), 3.3333333333333331e+02);
    EXPECT_DOUBLE_EQ(k["data"][std::size_t{2}].real(), 1.0);
    EXPECT_EQ(root["str"].string(), "hello world");
    EXPECT_EQ(root["amp"].string(), "a<b&c\"d'\xc3\xa9" "A");
    EXPECT_EQ(root["word"].string(), "plain");
    EXPECT_TRUE(std::isnan(root["nan"].real()));
    EXPECT_TRUE(root["empty"].isSeq()); // what OpenCV writes for an empty sequence
    EXPECT_EQ(root["empty"].size(), 0u);
    EXPECT_TRUE(root["also_empty"].isSeq());
    ASSERT_TRUE(root["lenses"].isSeq());
    ASSERT_EQ(root["lenses"].size(), 2u);
    EXPECT_DOUBLE_EQ(root["lenses"][std::size_t{0}]["centre_x"].real(), 958.0);
    EXPECT_EQ(root["lenses"][std::size_t{1}]["centre_x"].line(), 22);
    EXPECT_TRUE(lumis::parseCalibrationText("<opencv_storage>\n</opencv_storage>", kDepth).isNone());
}

TEST(CalibrationXml, MalformedFilesAreLineNumberedErrors)
{
    const std::pair<std::string, std::string> cases[] = {
        // OpenCV 4.6 crashed (SEGV) on this prolog (fuzzing, issue 11), and read past NUL bytes.
        {"<?xml veron=\rd1.0\"?c>", "line 1: the prolog attribute 'veron' is not read"},
        {"<?xml version=\rd1.0\"?c>", "line 1: the value of the prolog attribute 'version' must be in quotes"},
        {"<?xml version=\"1.0\"?>\n<opencv_storage>\n<a>1</b>\n</opencv_storage>\n",
         "line 3: </b> where </a> (opened on line 3) was expected"},
        {"<?xml version=\"1.0\"?>\n<opencv_storage>\n<a>1</a>\n", "line 4: the file ends inside <opencv_storage> (opened on line 2)"},
        {"<opencv_storage>\n<a>1</a", "line 2: a malformed closing tag"},
        {"<opencv_storage>\n<a", "line 2: the tag <a never ends"},
        {"<opencv_storage>\n<a b=\"1\">1</a></opencv_storage>", "line 2: the attribute 'b' of <a> is not read (only type_id)"},
        {"<opencv_storage>\n<a type_id=opencv-matrix>1</a></opencv_storage>", "line 2: the value of the attribute 'type_id' of <a> must be in quotes"},
        {"<opencv_storage>\n<a type_id=\"opencv-nd-matrix\"><x>1</x></a></opencv_storage>", "line 2: type_id 'opencv-nd-matrix' is not read"},
        {"<opencv_storage>\n<a type_id=\"opencv-matrix\">1</a></opencv_storage>", "line 2: type_id on <a>, which has no child elements"},
        {"<!DOCTYPE x>\n<opencv_storage/>", "line 1: '<!' declarations (DOCTYPE, CDATA) are not read"},
        {"<opencv_storage><a><![CDATA[x]]></a></opencv_storage>", "line 1: '<!' declarations"},
        {"<opencv_storage></opencv_storage>\n<opencv_storage/>", "line 2: a second top-level element"},
        {"<storage></storage>", "line 1: the top-level element is <storage>, not <opencv_storage>"},
        {"<opencv_storage></opencv_storage>\ntext", "line 2: text outside the <opencv_storage> element"},
        {"<opencv_storage>\n<a>1 <b>2</b></a></opencv_storage>", "line 2: child elements mixed with text in <a>"},
        {"<opencv_storage>\n1</opencv_storage>", "line 1: <opencv_storage> holds text, not elements"},
        {"<opencv_storage>\n<a><b>2</b> 1</a></opencv_storage>", "line 2: text mixed with child elements in <a>"},
        {"<opencv_storage>\n<a><_>1</_><b>2</b></a></opencv_storage>", "line 2: <a> mixes <_> items with named elements"},
        {"<opencv_storage>\n<a>1</a>\n<a>2</a></opencv_storage>", "line 3: <opencv_storage> holds <a> twice"},
        {"<opencv_storage>\n<a>x &nbsp; y</a></opencv_storage>", "line 2: the entity '&nbsp;' is not read"},
        {"<opencv_storage>\n<a>x & y</a></opencv_storage>", "line 2: a '&' that starts no entity"},
        {"<opencv_storage>\n<a>&#0;</a></opencv_storage>", "line 2: the character reference '&#0;' is not a valid character"},
        {"<opencv_storage>\n<a>\"open</a></opencv_storage>", "line 2: a '\"' string in <a> that never ends"},
        {"<opencv_storage>\n<!-- open\n</opencv_storage>", "line 2: a comment '<!--' that never ends"},
        {"<opencv_storage>\n<?pi x?></opencv_storage>", "line 2: a '<?' processing instruction"},
        {"<opencv_storage>\n< a/></opencv_storage>", "line 2: '<' must start a tag"},
        {"<opencv_storage></a>", "line 1: </a> where </opencv_storage>"},
        {"<opencv_storage/></opencv_storage>", "line 1: </opencv_storage> closes nothing"},
    };
    for (const auto& [text, expected] : cases)
        EXPECT_TRUE(starts(errorOf(text), expected)) << "text: " << text << "\nerror: " << errorOf(text);
    const std::string deep = "<opencv_storage>" + repeat("<a>", 100000) + repeat("</a>", 100000) + "</opencv_storage>";
    try {
        lumis::parseCalibrationText(deep, kDepth);
        ADD_FAILURE() << "no error";
    } catch (const lumis::CalibrationSyntaxError& e) {
        EXPECT_TRUE(e.tooDeep());
    }
}

TEST(CalibrationJson, ReadsJsonAndWhatOpenCvsWriterAdds)
{
    const CalibrationNode root = lumis::parseCalibrationText(
        "{\n    \"image_width\": 1280,\n    \"camera_matrix\": {\n        \"type_id\": \"opencv-matrix\",\n"
        "        \"rows\": 1,\n        \"cols\": 2,\n        \"dt\": \"d\",\n"
        "        \"data\": [ 3.3333333333333331e+02,\n            10.0 ]\n    },\n"
        "    \"str\": \"a\\\"b\\\\c\\/\\n\\u00e9\\ud83d\\ude00\\'\",\n    \"nan\": .Nan,\n    \"ten\": 10.,\n"
        "    \"yes\": true, \"no\": false, \"empty\": [], \"obj\": {}\n}\n",
        kDepth);
    ASSERT_TRUE(root.isMap());
    EXPECT_EQ(root["image_width"].integer(), 1280);
    const CalibrationNode& k = root["camera_matrix"];
    EXPECT_EQ(k.tag(), "opencv-matrix");
    EXPECT_TRUE(k["type_id"].isNone()); // the tag, as XML's attribute, not a key
    EXPECT_EQ(k.size(), 4u);
    EXPECT_DOUBLE_EQ(k["data"][std::size_t{1}].real(), 10.0);
    EXPECT_EQ(k["data"][std::size_t{1}].line(), 9);
    EXPECT_EQ(root["str"].string(), "a\"b\\c/\n\xc3\xa9\xf0\x9f\x98\x80'");
    EXPECT_TRUE(std::isnan(root["nan"].real()));
    EXPECT_DOUBLE_EQ(root["ten"].real(), 10.0);
    EXPECT_EQ(root["yes"].integer(), 1);
    EXPECT_EQ(root["no"].integer(), 0);
    EXPECT_TRUE(root["empty"].isSeq());
    EXPECT_TRUE(root["obj"].isMap());
}

TEST(CalibrationJson, MalformedFilesAreLineNumberedErrors)
{
    const std::pair<std::string, std::string> cases[] = {
        {"{ \"a\": 1,\n}", "line 2: expected a key in double quotes, found '}' (a ',' before '}')"},
        {"{ \"a\": [1, 2,\n] }", "line 2: expected a value, found ']' (a ',' before it?)"},
        {"{ \"a\" 1 }", "line 1: expected ':' after the key 'a'"},
        {"{ \"a\": null }", "line 1: null is not a calibration value"},
        {"{ \"a\": pinhole }", "line 1: 'pinhole' is not a JSON value"},
        {"{ \"a\": \"open\n\" }", "line 1: a string that does not end on its line"},
        {"{ \"a\": 1, \"a\": 2 }", "line 1: the key 'a' appears twice"},
        {"{ \"a\": 1 }\n{ }", "line 2: more after the JSON object's closing '}'"},
        {"{ \"a\": [1, 2", "line 1: the file ends inside the '[' opened on line 1"},
        {"{ \"a\": \"\\x41\" }", "line 1: an unknown escape '\\x'"},
        {"{ \"a\": \"\\u00\" }", "line 1: the escape"},
        {"{ \"a\": \"\\ud800\" }", "line 1: the escape"},
        {"{ \"a\": \"tab\there\" }", "line 1: a control character inside a string"},
        {"{ \"a\": 1 2 }", "line 1: expected ',' or '}'"},
        {"{ \"type_id\": \"opencv-sparse-matrix\" }", "line 1: \"type_id\" 'opencv-sparse-matrix' is not read"},
        {"{ \"a\": [1}", "line 1: expected ',' or ']'"},
        {"{\n\x01}", "line 2: a control character (byte 1)"},
    };
    for (const auto& [text, expected] : cases)
        EXPECT_TRUE(starts(errorOf(text), expected)) << "text: " << text << "\nerror: " << errorOf(text);
    try {
        lumis::parseCalibrationText("{\"a\": " + repeat("[", 200000), kDepth);
        ADD_FAILURE() << "no error";
    } catch (const lumis::CalibrationSyntaxError& e) {
        EXPECT_TRUE(e.tooDeep());
        EXPECT_TRUE(starts(e.what(), "it nests more than 64 levels deep")) << e.what();
    }
}

TEST(CalibrationText, TheFormatIsChosenByTheFirstCharacter)
{
    EXPECT_EQ(lumis::detectCalibrationFormat("  \n<opencv_storage/>"), lumis::CalibrationFormat::Xml);
    EXPECT_EQ(lumis::detectCalibrationFormat("\n{ }"), lumis::CalibrationFormat::Json);
    EXPECT_EQ(lumis::detectCalibrationFormat("%YAML:1.0\n"), lumis::CalibrationFormat::Yaml);
    EXPECT_EQ(lumis::detectCalibrationFormat("[1]"), lumis::CalibrationFormat::Yaml);
    // A UTF-8 byte-order mark is skipped.
    EXPECT_EQ(lumis::parseCalibrationText("\xEF\xBB\xBF" "a: 1\n", kDepth)["a"].integer(), 1);
}

} // namespace
