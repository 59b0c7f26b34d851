#pragma once
// The message of the lumis::Error a call throws, for tests that check what an error says.
#include <lumis/core/error.hpp>

#include <string>

namespace lumis::test {

// The error's message, or "(no lumis::Error)" when the call does not throw one.
template <typename F>
std::string errorOf(F&& f)
{
    try {
        f();
    } catch (const lumis::Error& e) {
        return e.what();
    }
    return "(no lumis::Error)";
}

inline bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

} // namespace lumis::test
