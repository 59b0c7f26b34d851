#pragma once
// The one exception type lumis throws for bad input from outside (files, devices, options).
// Its message names what was wrong and where, so a user can act on it.
#include <stdexcept>

namespace lumis {

class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

} // namespace lumis
