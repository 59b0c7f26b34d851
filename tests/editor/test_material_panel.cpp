#include "editor_test_support.hpp"

#include <editor/core/material_panel.hpp>

#include <lumis/core/image/color.hpp>
#include <support/error_text.hpp>

#include <fstream>

using namespace lumis;
using namespace lumis::editor;
using test::contains;
using test::errorOf;

namespace {

// A material of every parameter type, with two free switches and an exclusive pair.
MaterialDefinition everyType()
{
    MaterialDefinition m;
    m.name = "every_type";
    m.defines = {"SHADOWS", "GLOW", "MODE_A", "MODE_B"};
    m.exclusive = {{"MODE_A", "MODE_B"}};
    const auto param = [](std::string name, ParameterType type, glm::dvec4 value, double lo, double hi, std::string label,
                          std::string group) {
        MaterialParameter p;
        p.name = std::move(name);
        p.type = type;
        p.default_value.value = value;
        p.minimum = lo;
        p.maximum = hi;
        p.label = std::move(label);
        p.group = std::move(group);
        return p;
    };
    m.parameters = {param("roughness", ParameterType::Float, {0.5, 0, 0, 0}, 0, 1, "Roughness", "Surface"),
                    param("steps", ParameterType::Int, {4, 0, 0, 0}, 1, 16, "", "Quality"),
                    param("flip", ParameterType::Bool, {0, 0, 0, 0}, 0, 1, "Flip", "Surface"),
                    param("albedo", ParameterType::Color, {0.5, 0.25, 0.0, 0}, 0, 1, "Albedo", "Surface"),
                    param("offset", ParameterType::Vec3, {0, 0, 0, 0}, -1, 1, "Offset", "Shape")};
    return m;
}

struct Fixture {
    SceneDocument doc{MaterialLibrary{{"every_type", everyType()}, {"lambert", test::materialLibrary().at("lambert")}}};
    CommandStack stack{doc};
    NodeId ball = kNoNode, bare = kNoNode;
    Fixture()
    {
        Node n;
        n.name = "ball";
        n.material = MaterialComponent{"every_type", {"GLOW"}, {{"roughness", {0.8}}}, {}};
        AddNode add(n);
        doc.apply(add);
        ball = add.id();
        bare = test::addNode(doc, "bare");
    }
    const MaterialWidget& widget(const std::string& key) const
    {
        static MaterialPanel panel;
        panel = *buildMaterialPanel(doc, ball);
        for (const MaterialWidget& w : panel.widgets)
            if (w.key == key)
                return w;
        throw std::runtime_error("no widget " + key);
    }
    const std::vector<double>* value(const std::string& key) const
    {
        const auto& p = doc.node(ball)->material->parameters;
        const auto it = p.find(key);
        return it == p.end() ? nullptr : &it->second;
    }
};

} // namespace

TEST(MaterialPanel, WidgetsFollowTheSchema)
{
    Fixture f;
    const auto panel = buildMaterialPanel(f.doc, f.ball);
    ASSERT_TRUE(panel);
    EXPECT_EQ(panel->material, "every_type");
    ASSERT_EQ(panel->widgets.size(), 8u); // 5 parameters, 1 exclusive choice, 2 free switches
    const MaterialWidget& rough = panel->widgets[0];
    EXPECT_EQ(rough.kind, WidgetKind::SliderFloat);
    EXPECT_EQ(rough.label, "Roughness");
    EXPECT_EQ(rough.group, "Surface");
    EXPECT_EQ(rough.minimum, 0.0);
    EXPECT_EQ(rough.maximum, 1.0);
    EXPECT_EQ(rough.value, std::vector<double>{0.8});
    EXPECT_EQ(rough.default_value, std::vector<double>{0.5});
    EXPECT_FALSE(rough.is_default);
    const MaterialWidget& steps = panel->widgets[1];
    EXPECT_EQ(steps.kind, WidgetKind::SliderInt);
    EXPECT_EQ(steps.label, "steps"); // no label in the schema: the name
    EXPECT_EQ(steps.value, std::vector<double>{4});
    EXPECT_TRUE(steps.is_default);
    EXPECT_EQ(panel->widgets[2].kind, WidgetKind::Checkbox);
    const MaterialWidget& albedo = panel->widgets[3];
    EXPECT_EQ(albedo.kind, WidgetKind::Colour);
    EXPECT_EQ(albedo.value, (std::vector<double>{0.5, 0.25, 0.0}));
    EXPECT_NEAR(albedo.srgb.x, color::linearToSrgb(0.5f), 1e-6);
    EXPECT_NEAR(albedo.srgb.y, color::linearToSrgb(0.25f), 1e-6);
    EXPECT_EQ(albedo.srgb.z, 0.0);
    EXPECT_EQ(panel->widgets[4].kind, WidgetKind::Vec3);
    EXPECT_EQ(panel->widgets[4].minimum, -1.0);
    const MaterialWidget& mode = panel->widgets[5];
    EXPECT_EQ(mode.kind, WidgetKind::VariantChoice);
    EXPECT_EQ(mode.options, (std::vector<std::string>{"none", "MODE_A", "MODE_B"}));
    EXPECT_EQ(mode.selected, 0);
    EXPECT_EQ(mode.group, "Variant");
    EXPECT_EQ(panel->widgets[6].kind, WidgetKind::VariantSwitch);
    EXPECT_EQ(panel->widgets[6].key, "SHADOWS");
    EXPECT_EQ(panel->widgets[6].value, std::vector<double>{0});
    EXPECT_EQ(panel->widgets[7].key, "GLOW");
    EXPECT_EQ(panel->widgets[7].value, std::vector<double>{1});

    EXPECT_FALSE(buildMaterialPanel(f.doc, f.bare)); // no material: nothing to draw
    EXPECT_THROW(buildMaterialPanel(f.doc, 999), Error);
}

TEST(MaterialPanel, TheShippedMaterialsBuildPanels)
{
    SceneDocument doc = test::emptyDocument();
    for (const auto& [name, def] : test::materialLibrary()) {
        if (name == "shadow_catcher")
            continue;
        Node n;
        n.name = name;
        n.material = MaterialComponent{name, {}, {}, {}};
        AddNode add(n);
        doc.apply(add);
        const auto panel = buildMaterialPanel(doc, add.id());
        ASSERT_TRUE(panel) << name;
        EXPECT_GE(panel->widgets.size(), def.parameters.size()) << name;
        for (const MaterialWidget& w : panel->widgets)
            EXPECT_FALSE(w.label.empty()) << name << "." << w.key;
    }
}

TEST(MaterialPanel, ASliderDragIsOneUndoStep)
{
    Fixture f;
    MaterialEdit edit(f.stack, f.doc);
    edit.beginEdit(); // IsItemActivated
    for (double r : {0.1, 0.2, 0.3, 0.4})
        edit.setParameter(f.ball, "roughness", {r});
    edit.endEdit(); // IsItemDeactivatedAfterEdit
    EXPECT_EQ(*f.value("roughness"), std::vector<double>{0.4});
    EXPECT_EQ(f.stack.size(), 1u);
    f.stack.undo();
    EXPECT_EQ(*f.value("roughness"), std::vector<double>{0.8});
    EXPECT_FALSE(f.stack.canUndo());
    // Outside an edit each change is its own step.
    edit.setParameter(f.ball, "roughness", {0.1});
    edit.setParameter(f.ball, "steps", {6});
    EXPECT_EQ(f.stack.size(), 2u);
}

TEST(MaterialPanel, EditsAreClampedRoundedAndChecked)
{
    Fixture f;
    MaterialEdit edit(f.stack, f.doc);
    edit.setParameter(f.ball, "roughness", {1.7}); // typed in past the slider's end
    EXPECT_EQ(*f.value("roughness"), std::vector<double>{1.0});
    edit.setParameter(f.ball, "steps", {6.6});
    EXPECT_EQ(*f.value("steps"), std::vector<double>{7});
    edit.setParameter(f.ball, "flip", {0.3});
    EXPECT_EQ(*f.value("flip"), std::vector<double>{1});
    edit.setParameter(f.ball, "offset", {-3, 0.5, 2});
    EXPECT_EQ(*f.value("offset"), (std::vector<double>{-1, 0.5, 1}));
    EXPECT_EQ(errorOf([&] { edit.setParameter(f.ball, "shine", {1}); }),
              "'ball': material 'every_type' has no parameter 'shine'");
    EXPECT_EQ(errorOf([&] { edit.setParameter(f.ball, "albedo", {1}); }),
              "'ball': parameter 'albedo' of 'every_type' takes 3 number(s), not 1");
    EXPECT_EQ(errorOf([&] { edit.setParameter(f.ball, "roughness", {std::nan("")}); }),
              "'ball': parameter 'roughness' must be a finite number");
    EXPECT_EQ(errorOf([&] { edit.setParameter(f.bare, "roughness", {0.1}); }), "'bare' has no material");
    edit.resetParameter(f.ball, "roughness");
    EXPECT_EQ(f.value("roughness"), nullptr);
    EXPECT_TRUE(f.widget("roughness").is_default);
}

TEST(MaterialPanel, ColourPickerEditsLinearValuesFromSrgb)
{
    Fixture f;
    MaterialEdit edit(f.stack, f.doc);
    edit.setColourSrgb(f.ball, "albedo", {0.5, 1.0, 0.0});
    const std::vector<double>& v = *f.value("albedo");
    EXPECT_NEAR(v[0], color::srgbToLinear(0.5f), 1e-6); // 0.214
    EXPECT_NEAR(v[1], 1.0, 1e-12);
    EXPECT_EQ(v[2], 0.0);
    const glm::dvec3 shown = f.widget("albedo").srgb;
    EXPECT_NEAR(shown.x, 0.5, 1e-12); // the picker shows what was picked
    for (double c : {0.0, 0.002, 0.04, 0.3, 0.99, 1.0, 3.0}) // HDR values follow the same curve
        EXPECT_NEAR(srgbToLinear(linearToSrgb(glm::dvec3(c))).x, c, 1e-12);
}

TEST(MaterialPanel, VariantSwitchesAndChoices)
{
    Fixture f;
    MaterialEdit edit(f.stack, f.doc);
    const auto variant = [&] { return f.doc.node(f.ball)->material->variant; };
    edit.setVariantSwitch(f.ball, "SHADOWS", true);
    EXPECT_EQ(variant(), (std::vector<std::string>{"GLOW", "SHADOWS"}));
    edit.setVariantSwitch(f.ball, "GLOW", false);
    EXPECT_EQ(variant(), std::vector<std::string>{"SHADOWS"});
    edit.chooseVariant(f.ball, f.widget("variant:0"), 2);
    EXPECT_EQ(variant(), (std::vector<std::string>{"SHADOWS", "MODE_B"}));
    EXPECT_EQ(f.widget("variant:0").selected, 2);
    edit.chooseVariant(f.ball, f.widget("variant:0"), 1); // one of the group at a time
    EXPECT_EQ(variant(), (std::vector<std::string>{"SHADOWS", "MODE_A"}));
    edit.setVariantSwitch(f.ball, "MODE_B", true); // a switch in the group replaces its partner
    EXPECT_EQ(variant(), (std::vector<std::string>{"SHADOWS", "MODE_B"}));
    edit.chooseVariant(f.ball, f.widget("variant:0"), 0);
    EXPECT_EQ(variant(), std::vector<std::string>{"SHADOWS"});
    EXPECT_EQ(*f.value("roughness"), std::vector<double>{0.8}); // parameters stay
    EXPECT_THROW(edit.chooseVariant(f.ball, f.widget("variant:0"), 3), Error);
    EXPECT_EQ(errorOf([&] { edit.setVariantSwitch(f.ball, "NOPE", true); }),
              "'ball': material 'every_type' has no variant switch 'NOPE'");
    f.stack.undo();
    EXPECT_EQ(variant(), (std::vector<std::string>{"SHADOWS", "MODE_B"}));
}

TEST(MaterialPanel, SwitchingMaterialResetsItsValues)
{
    Fixture f;
    MaterialEdit edit(f.stack, f.doc);
    edit.setMaterialName(f.ball, "lambert");
    EXPECT_EQ(f.doc.node(f.ball)->material->name, "lambert");
    EXPECT_TRUE(f.doc.node(f.ball)->material->parameters.empty());
    EXPECT_EQ(errorOf([&] { edit.setMaterialName(f.ball, "gold"); }), "'ball': the material library has no material 'gold'");
    f.stack.undo();
    EXPECT_EQ(f.doc.node(f.ball)->material->name, "every_type");
}

TEST(MaterialPanel, PresetsRoundTripAndAreChecked)
{
    Fixture f;
    const MaterialLibrary& library = f.doc.materials();
    const MaterialComponent original = *f.doc.node(f.ball)->material;
    test::ScratchFolder scratch;
    const std::string path = scratch.file("rough.preset.json");
    saveMaterialPreset(original, path);
    EXPECT_EQ(loadMaterialPreset(path, library), original);
    applyMaterial(f.stack, f.bare, loadMaterialPreset(path, library));
    EXPECT_EQ(*f.doc.node(f.bare)->material, original);
    f.stack.undo();
    EXPECT_FALSE(f.doc.node(f.bare)->material);

    const auto error = [&](const std::string& text) {
        return errorOf([&] { parseMaterialPreset(text, library, "p.json"); });
    };
    EXPECT_TRUE(contains(error("{"), "p.json: not JSON"));
    EXPECT_EQ(error("[]"), "p.json: $: a preset is a JSON object");
    EXPECT_EQ(error(R"({"material": "lambert"})"),
              "p.json: $.lumis_material_preset: missing or not a whole number (this is not a material preset)");
    EXPECT_EQ(error(R"({"lumis_material_preset": 2, "material": "lambert"})"),
              "p.json: $.lumis_material_preset: format 2 is not one this version reads (1)");
    EXPECT_EQ(error(R"({"lumis_material_preset": 1, "material": "gold"})"),
              "p.json: $.material: unknown material 'gold' (the library has: every_type, lambert)");
    EXPECT_EQ(error(R"({"lumis_material_preset": 1, "material": "every_type", "colour": 1})"),
              "p.json: $.colour: unknown key (a preset has lumis_material_preset, material, variant, parameters, textures)");
    EXPECT_EQ(error(R"({"lumis_material_preset": 1, "material": "every_type", "variant": ["MODE_A", "MODE_B"]})"),
              "p.json: $.variant[1]: 'MODE_B' and 'MODE_A' exclude each other");
    EXPECT_EQ(error(R"({"lumis_material_preset": 1, "material": "every_type", "variant": ["SPARKLE"]})"),
              "p.json: $.variant[0]: 'SPARKLE' is not a variant switch of 'every_type'");
    EXPECT_EQ(error(R"({"lumis_material_preset": 1, "material": "every_type", "parameters": {"albedo": "red"}})"),
              "p.json: $.parameters.albedo: not a number, a boolean or an array of numbers");
    // The schema's own check names the parameter and the range.
    const std::string range = error(R"({"lumis_material_preset": 1, "material": "every_type", "parameters": {"roughness": 3}})");
    EXPECT_TRUE(contains(range, "p.json: $.parameters")) << range;
    EXPECT_TRUE(contains(range, "roughness")) << range;
    EXPECT_TRUE(contains(error(std::string(100, '[') + std::string(100, ']')), "nested deeper than 32")) ;
    // A boolean or a single number is read as [x].
    const MaterialComponent flip = parseMaterialPreset(
        R"({"lumis_material_preset": 1, "material": "every_type", "parameters": {"flip": true, "steps": 3}})", library, "p");
    EXPECT_EQ(flip.parameters.at("flip"), std::vector<double>{1});
    EXPECT_EQ(flip.parameters.at("steps"), std::vector<double>{3});
    EXPECT_TRUE(contains(errorOf([&] { loadMaterialPreset(scratch.file("none.json"), library); }), "none.json"));
}

TEST(MaterialPanel, CopyPasteIsOneUndoStep)
{
    Fixture f;
    const NodeId third = test::addNode(f.doc, "third");
    MaterialClipboard clipboard;
    EXPECT_FALSE(clipboard.hasMaterial());
    EXPECT_EQ(errorOf([&] { clipboard.paste(f.stack, {f.bare}); }), "paste material: no material was copied");
    EXPECT_EQ(errorOf([&] { clipboard.copy(f.doc, f.bare); }), "'bare' has no material");
    clipboard.copy(f.doc, f.ball);
    clipboard.paste(f.stack, {f.bare, third});
    EXPECT_EQ(*f.doc.node(f.bare)->material, *f.doc.node(f.ball)->material);
    EXPECT_EQ(*f.doc.node(third)->material, *f.doc.node(f.ball)->material);
    EXPECT_EQ(f.stack.size(), 1u);
    f.stack.undo();
    EXPECT_FALSE(f.doc.node(f.bare)->material);
    EXPECT_FALSE(f.doc.node(third)->material);
    // A refused target undoes the ones before it.
    EXPECT_THROW(clipboard.paste(f.stack, {f.bare, 999}), Error);
    EXPECT_FALSE(f.doc.node(f.bare)->material);
}
