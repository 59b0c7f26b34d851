// The command line's output guards (cli/outputs.hpp, cli/json_output.hpp): an output that names
// an input, or another output, under any spelling, is refused; a non-finite number is never
// printed as JSON null.
#include "../../cli/json_output.hpp"
#include "../../cli/outputs.hpp"

#include "support/error_text.hpp"
#include "support/temp_dir.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>

namespace {

using lumis::test::contains;

std::string usageErrorOf(const lumis::cli::OutputPlan& plan)
{
    try {
        plan.checkCollisions();
    } catch (const lumis::cli::UsageError& e) {
        return e.what();
    }
    return "(no UsageError)";
}

TEST(OutputChecks, AnOutputThatIsAnInputIsRefusedUnderAnySpelling)
{
    const lumis::test::TempDir dir;
    const std::string scene = dir.file("scene.json");
    std::ofstream(scene) << "{}";
    std::filesystem::create_directory(dir / "sub");
    std::filesystem::create_hard_link(scene, dir / "linked.json");
    for (const std::string& spelling : {scene, (dir / "sub" / ".." / "scene.json").string(), dir.file("linked.json"),
                                        (dir / "." / "scene.json").string()}) {
        lumis::cli::OutputPlan plan;
        plan.addInput(scene, "the input scene");
        plan.addOutput(dir.file("frame.png"), "--out");
        plan.addOutput(spelling, "the light estimate");
        const std::string message = usageErrorOf(plan);
        EXPECT_TRUE(contains(message, "would replace the input scene")) << spelling << ": " << message;
        EXPECT_TRUE(contains(message, spelling)) << message;
    }
}

TEST(OutputChecks, TwoOutputsThatAreOneFileAreRefused)
{
    const lumis::test::TempDir dir;
    lumis::cli::OutputPlan plan;
    plan.addInput(dir.file("in.exr"), "the input panorama");
    plan.addOutput(dir.file("a.png"), "the frame");
    plan.addOutput((dir / "sub" / ".." / "a.png").string(), "the preview"); // not created yet: compared by path
    EXPECT_TRUE(contains(usageErrorOf(plan), "are the same file"));
}

TEST(OutputChecks, DistinctFilesPass)
{
    const lumis::test::TempDir dir;
    lumis::cli::OutputPlan plan;
    plan.addInput(dir.file("scene.json"), "the input scene");
    plan.addInput("", "no file"); // an absent optional input is ignored
    plan.addOutput(dir.file("frame.png"), "--out");
    plan.addOutput(dir.file("frame.json"), "the light estimate");
    EXPECT_EQ(usageErrorOf(plan), "(no UsageError)");
}

TEST(OutputChecks, NonFiniteNumbersAreAnErrorNamingWhereNotNull)
{
    const double inf = std::numeric_limits<double>::infinity();
    const nlohmann::json good = {{"sh", {{1.0, 2.0, 3.0}}}, {"count", 3}};
    EXPECT_EQ(lumis::cli::dumpFiniteJson(good, -1, "test"), good.dump());
    // The largest finite double is printed as a number, not saturated or rounded to null.
    const nlohmann::json huge = {{"v", std::numeric_limits<double>::max()}};
    EXPECT_FALSE(contains(lumis::cli::dumpFiniteJson(huge, -1, "test"), "null"));

    const nlohmann::json bad = {{"sh", {{1.0, inf, 3.0}}}, {"ok", 1.0}};
    const std::string message = lumis::test::errorOf([&] { (void)lumis::cli::dumpFiniteJson(bad, 2, "lumis sh --json"); });
    EXPECT_TRUE(contains(message, "lumis sh --json")) << message;
    EXPECT_TRUE(contains(message, "$.sh[0][1]")) << message;
    EXPECT_TRUE(contains(message, "infinite")) << message;
    const nlohmann::json nan = {{"lights", {{{"intensity", std::numeric_limits<double>::quiet_NaN()}}}}};
    EXPECT_TRUE(contains(lumis::test::errorOf([&] { (void)lumis::cli::dumpFiniteJson(nan, 2, "x"); }), "$.lights[0].intensity is NaN"));
}

} // namespace
