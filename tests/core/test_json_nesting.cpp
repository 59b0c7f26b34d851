// The JSON nesting scan every JSON loader runs before its parser (lumis/core/io/detail/json_nesting.hpp).
#include <lumis/core/io/detail/json_nesting.hpp>

#include <gtest/gtest.h>

#include <string>

namespace {

TEST(JsonNesting, CountsArraysAndObjectsNotBracketsInStrings)
{
    EXPECT_EQ(lumis::jsonNestingDepth(R"({"a": "[[[[{{{{", "b": [1, [2]]})", 100), 3u);
    EXPECT_EQ(lumis::jsonNestingDepth(R"({"a": "[[[\"[[", "b": [[1]]})", 32), 3u);
    // An escaped backslash ends before the quote: the string closes there.
    EXPECT_EQ(lumis::jsonNestingDepth(R"(["\"[[[", "\\", [[]]])", 100), 3u);
    EXPECT_EQ(lumis::jsonNestingDepth("42", 100), 0u);
    EXPECT_EQ(lumis::jsonNestingDepth("", 100), 0u);
}

TEST(JsonNesting, StopsAsSoonAsTheLimitIsPassed)
{
    EXPECT_EQ(lumis::jsonNestingDepth(std::string(40, '{'), 32), 33u);
    EXPECT_EQ(lumis::jsonNestingDepth(std::string(200000, '[') + std::string(200000, ']'), 64), 65u);
    EXPECT_EQ(lumis::jsonNestingDepth(std::string(32, '[') + std::string(32, ']'), 32), 32u);
    // Unbalanced closers are the parser's to report; they do not make the depth negative.
    EXPECT_EQ(lumis::jsonNestingDepth("]]]][[", 32), 2u);
}

} // namespace
