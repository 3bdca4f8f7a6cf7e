// Small helpers of the vectorised block passes (core/stats.cpp, engine/tonemap.cpp).
#pragma once

#include <cstdint>
#include <cstring>

namespace otm {

// The IEEE-754 bits of a float and back (memcpy: defined behaviour, compiled to a move)
inline uint32_t float_bits(float v)
{
    uint32_t u;
    std::memcpy(&u, &v, 4);
    return u;
}
inline float float_from_bits(uint32_t u)
{
    float v;
    std::memcpy(&v, &u, 4);
    return v;
}

// Asks for n interleaved RGBA float pixels at p, one request per 64-byte line: issued for the
// next block while the current one computes, since these passes are memory-bound.
inline void prefetch_rgba(const float* p, int n)
{
    for (int i = 0; i < n * 4; i += 16)
        __builtin_prefetch(p + i);
}

}  // namespace otm
