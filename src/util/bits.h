// Small helpers of the vectorised block passes (core/stats.cpp, engine/tonemap.cpp, the bloom
// FFT in plugin/src/bloom_fft_impl.h).
#pragma once

#include <cstddef>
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

// The IEEE-754 bits of a double
inline uint64_t double_bits(double v)
{
    uint64_t u;
    std::memcpy(&u, &v, 8);
    return u;
}
inline double double_from_bits(uint64_t u)
{
    double v;
    std::memcpy(&v, &u, 8);
    return v;
}

// Asks for the `bytes` at p (to read, or to write when Write), one request per 64-byte line:
// issued for the next block while the current one computes, since these passes are
// memory-bound.
template <bool Write = false>
inline void prefetch_lines(const void* p, size_t bytes)
{
    const char* c = static_cast<const char*>(p);
    for (size_t off = 0; off < bytes; off += 64)
        __builtin_prefetch(c + off, Write ? 1 : 0);
}

// n interleaved RGBA float pixels at p
inline void prefetch_rgba(const float* p, int n) { prefetch_lines(p, size_t(n) * 4 * sizeof(float)); }

}  // namespace otm
