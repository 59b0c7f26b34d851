// An internal header is not installed: this must not compile against an installed lumis.
#include <lumis/core/lights/detail/detectors.hpp>

int main() { return 0; }
