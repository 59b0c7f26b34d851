#include <lumis/core/error.hpp>
#include <lumis/lua/script_properties.hpp>

#include <cmath>
#include <string>

namespace lumis {
namespace {

const char* valueTypeName(const PropertyValue& value)
{
    switch (value.index()) {
    case 0: return "number";
    case 1: return "boolean";
    case 2: return "colour";
    default: return "node";
    }
}

std::string number(double value)
{
    std::string text = std::to_string(value);
    text.erase(text.find_last_not_of('0') + 1); // 1.500000 → 1.5
    if (!text.empty() && text.back() == '.')
        text.pop_back();
    return text;
}

} // namespace

const char* propertyTypeName(PropertyType type)
{
    switch (type) {
    case PropertyType::Number: return "number";
    case PropertyType::Boolean: return "boolean";
    case PropertyType::Colour: return "colour";
    case PropertyType::Node: return "node";
    }
    return "unknown";
}

void checkPropertyValue(const PropertyDeclaration& declaration, const PropertyValue& value)
{
    const std::string where = "property '" + declaration.name + "'";
    if (std::string(valueTypeName(value)) != propertyTypeName(declaration.type))
        throw Error(where + " is a " + propertyTypeName(declaration.type) + ", not a " + valueTypeName(value));
    if (const double* x = std::get_if<double>(&value)) {
        if (!std::isfinite(*x))
            throw Error(where + " must be a finite number");
        if (declaration.min && *x < *declaration.min)
            throw Error(where + ": " + number(*x) + " is below its minimum " + number(*declaration.min));
        if (declaration.max && *x > *declaration.max)
            throw Error(where + ": " + number(*x) + " is above its maximum " + number(*declaration.max));
    } else if (const Colour* colour = std::get_if<Colour>(&value)) {
        for (int i = 0; i < 3; ++i)
            if (!std::isfinite(colour->rgb[i]) || colour->rgb[i] < 0)
                throw Error(where + ": a colour's components are finite and >= 0 (linear RGB)");
    }
}

} // namespace lumis
