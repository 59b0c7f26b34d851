// Property declarations: parsed from the script's table, refused with a clear message when wrong,
// seen as fields of self, set by the host within their declared types and ranges.
#include "lua_test_support.hpp"

namespace lumis::test {
namespace {

constexpr const char* kDeclaring = R"(
return {
  properties = {
    speed = { type = "number", default = 1.5, min = 0, max = 10 },
    lit = { type = "boolean", default = true },
    tint = { type = "colour", default = {1, 0.5, 0.25} },
    warm = { type = "colour", default = {r = 2, g = 1, b = 0} },
    target = { type = "node" },
    bare = { type = "number" },
  },
  on_update = function(self)
    test.report(self.speed, self.lit, self.tint.r, self.tint.g, self.tint.b, self.warm.r, self.target, self.bare)
  end,
}
)";

TEST_F(LuaTest, DeclarationsAreParsedSortedByName)
{
    const ScriptId script = load("props.lua", kDeclaring);
    ASSERT_TRUE(runtime().scriptLoaded(script)) << runtime().scriptError(script)->describe();
    const auto& properties = runtime().properties(script);
    ASSERT_EQ(properties.size(), 6u);
    EXPECT_EQ(properties[0], (PropertyDeclaration{"bare", PropertyType::Number, 0.0, std::nullopt, std::nullopt}));
    EXPECT_EQ(properties[1], (PropertyDeclaration{"lit", PropertyType::Boolean, true, std::nullopt, std::nullopt}));
    EXPECT_EQ(properties[2], (PropertyDeclaration{"speed", PropertyType::Number, 1.5, 0.0, 10.0}));
    EXPECT_EQ(properties[3], (PropertyDeclaration{"target", PropertyType::Node, NodeRef{}, std::nullopt, std::nullopt}));
    EXPECT_EQ(properties[4], (PropertyDeclaration{"tint", PropertyType::Colour, Colour{glm::dvec3(1, 0.5, 0.25)},
                                                  std::nullopt, std::nullopt}));
    EXPECT_EQ(properties[5].default_value, PropertyValue(Colour{glm::dvec3(2, 1, 0)}));
}

TEST_F(LuaTest, SelfStartsWithTheDefaultsOrTheScenesValues)
{
    const ScriptId script = load("props.lua", kDeclaring);
    const InstanceId defaults = runtime().createInstance(script);
    const InstanceId set = runtime().createInstance(
        script, {{"speed", 4.0}, {"lit", false}, {"tint", Colour{glm::dvec3(0, 0, 1)}}, {"target", NodeRef{42}}});
    update(defaults);
    update(set);
    EXPECT_EQ(reported, (std::vector<std::string>{"1.500000", "true", "1", "0.500000", "0.250000", "2", "nil", "0", // defaults
                                                  "4", "false", "0", "0", "1", "2", "42", "0"}));
}

TEST_F(LuaTest, SetPropertyChangesSelfAndChecksTheDeclaration)
{
    const ScriptId script = load("props.lua", kDeclaring);
    const InstanceId id = runtime().createInstance(script);
    runtime().setProperty(id, "speed", 9.0);
    runtime().setProperty(id, "target", NodeRef{7});
    update(id);
    EXPECT_EQ(reported[0], "9");
    EXPECT_EQ(reported[6], "7");
    const auto message = [&](const std::string& name, const PropertyValue& value) {
        try {
            runtime().setProperty(id, name, value);
        } catch (const Error& error) {
            return std::string(error.what());
        }
        return std::string("no error");
    };
    EXPECT_EQ(message("speed", 11.0), "property 'speed': 11 is above its maximum 10");
    EXPECT_EQ(message("speed", -1.0), "property 'speed': -1 is below its minimum 0");
    EXPECT_EQ(message("speed", true), "property 'speed' is a number, not a boolean");
    EXPECT_EQ(message("tint", Colour{glm::dvec3(-1, 0, 0)}),
              "property 'tint': a colour's components are finite and >= 0 (linear RGB)");
    EXPECT_TRUE(contains(message("sped", 1.0), "props.lua declares no property 'sped'"));
    EXPECT_THROW(runtime().createInstance(script, {{"speed", 20.0}}), Error);
}

TEST_F(LuaTest, ScriptsSeePropertiesWrittenRawEvenBehindAMetatable)
{
    const InstanceId id = instance("meta.lua", R"(
return {
  properties = { speed = { type = "number", default = 1 } },
  on_start = function(self) setmetatable(self, {__newindex = function() error("no writes") end}) end,
  on_update = function(self) test.report(self.speed) end,
})");
    EXPECT_EQ(runtime().call(id, "on_start").status, CallStatus::Ran);
    runtime().setProperty(id, "speed", 3.0);
    EXPECT_EQ(update(id).status, CallStatus::Ran);
    EXPECT_EQ(reported, (std::vector<std::string>{"3"}));
}

struct BadDeclaration {
    const char* name;
    const char* properties; // the properties table's text
    const char* message;
};

void PrintTo(const BadDeclaration& bad, std::ostream* out) { *out << bad.name; }

class BadPropertyDeclaration : public LuaTest, public ::testing::WithParamInterface<BadDeclaration> {};

TEST_P(BadPropertyDeclaration, IsRefusedWithItsReason)
{
    const ScriptId script = load("bad.lua", std::string("return { properties = ") + GetParam().properties + " }");
    const auto& error = runtime().scriptError(script);
    ASSERT_TRUE(error.has_value()) << "loaded";
    EXPECT_EQ(error->kind, ScriptErrorKind::Declaration);
    EXPECT_EQ(error->message, GetParam().message);
    EXPECT_FALSE(runtime().scriptLoaded(script));
}

const BadDeclaration kBadDeclarations[] = {
    {"NoType", "{ speed = { default = 1 } }", "property 'speed' needs a type (\"number\", \"boolean\", \"colour\" or \"node\")"},
    {"UnknownType", "{ speed = { type = \"vector\" } }",
     "property 'speed': unknown type 'vector' (\"number\", \"boolean\", \"colour\" or \"node\")"},
    {"AmericanColour", "{ tint = { type = \"color\" } }",
     "property 'tint': unknown type 'color' (\"number\", \"boolean\", \"colour\" or \"node\")"},
    {"NotATable", "{ speed = 1 }", "property 'speed' is declared as a number; declare it as a table {type = …, default = …}"},
    {"MisspelledKey", "{ speed = { type = \"number\", defualt = 1 } }",
     "property 'speed': unknown key 'defualt' (a declaration has type, default, min and max)"},
    {"WrongDefaultType", "{ speed = { type = \"number\", default = \"fast\" } }",
     "property 'speed': default must be a number, not a string"},
    {"DefaultOutOfRange", "{ speed = { type = \"number\", default = 5, max = 2 } }",
     "property 'speed': 5 is above its maximum 2"},
    {"MinAboveMax", "{ speed = { type = \"number\", min = 3, max = 2 } }", "property 'speed': min is above max"},
    {"InfiniteDefault", "{ speed = { type = \"number\", default = math.huge } }", "property 'speed': default must be finite"},
    {"RangeOnBoolean", "{ lit = { type = \"boolean\", min = 0 } }",
     "property 'lit': min and max are for numbers, not a boolean"},
    {"BooleanDefault", "{ lit = { type = \"boolean\", default = 1 } }",
     "property 'lit': default must be a boolean, not a number"},
    {"ShortColour", "{ tint = { type = \"colour\", default = {1, 0} } }",
     "property 'tint': a colour's default is {r, g, b} (or {r =, g =, b =}) with three numbers"},
    {"NegativeColour", "{ tint = { type = \"colour\", default = {1, -1, 0} } }",
     "property 'tint': a colour's components are finite and >= 0 (linear RGB)"},
    {"NodeDefault", "{ target = { type = \"node\", default = 3 } }",
     "property 'target': a node property has no default (the scene sets it)"},
    {"BadName", "{ [\"two words\"] = { type = \"number\" } }",
     "property names are identifiers of at most 64 characters: two words is not"},
    {"NumberName", "{ { type = \"number\" } }", "property names are identifiers of at most 64 characters: (a number) is not"},
};

INSTANTIATE_TEST_SUITE_P(Lua, BadPropertyDeclaration, ::testing::ValuesIn(kBadDeclarations),
                         [](const auto& test_case) { return std::string(test_case.param.name); });

TEST_F(LuaTest, TooManyPropertiesAreRefused)
{
    std::string declarations = "{";
    for (int i = 0; i <= kMaxSceneDocumentProperties; ++i)
        declarations += " p" + std::to_string(i) + " = { type = \"number\" },";
    const ScriptId script = load("many.lua", "return { properties = " + declarations + " } }");
    ASSERT_TRUE(runtime().scriptError(script).has_value());
    EXPECT_EQ(runtime().scriptError(script)->message, "a script declares at most 256 properties");
}

} // namespace
} // namespace lumis::test
