#pragma once
// The properties a script exposes: declared in the script, edited in the scene document
// (ScriptComponent::properties holds the same PropertyValue), seen by the script as fields of
// `self`. A script declares them in the table it returns:
//
//   properties = {
//     speed  = { type = "number", default = 1.5, min = 0, max = 10 },
//     lit    = { type = "boolean", default = true },
//     tint   = { type = "colour", default = {1, 0.8, 0.6} },  -- linear RGB, each >= 0
//     target = { type = "node" },                              -- a node id, nil for none
//   }
#include <lumis/scene/document/scene_document.hpp>

#include <optional>
#include <string>
#include <string_view>

namespace lumis {

enum class PropertyType { Number, Boolean, Colour, Node };

const char* propertyTypeName(PropertyType type);

struct PropertyDeclaration {
    std::string name;
    PropertyType type = PropertyType::Number;
    PropertyValue default_value = 0.0;
    std::optional<double> min, max; // numbers only
    bool operator==(const PropertyDeclaration&) const = default;
};

// Throws lumis::Error naming the property when `value` does not fit `declaration` (its type, its
// range, a negative or non-finite colour).
void checkPropertyValue(const PropertyDeclaration& declaration, const PropertyValue& value);

} // namespace lumis
