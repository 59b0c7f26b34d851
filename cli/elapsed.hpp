#pragma once
// Wall time of a step, for the timings the commands print.
#include <chrono>

namespace lumis::cli {

inline double msSince(std::chrono::steady_clock::time_point start)
{
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

} // namespace lumis::cli
