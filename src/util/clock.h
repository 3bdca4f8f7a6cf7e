// Wall-clock seconds, for progress reports and the benchmarks.
#pragma once

#include <chrono>

namespace otm {

inline double seconds_since(std::chrono::steady_clock::time_point t0)
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace otm
