// Small helpers of the vectorised block passes (core/stats.cpp, engine/tonemap.cpp, the bloom
// FFT in filters/bloom_pocketfft.cpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace otm {

// The object representation of v as a To of the same size (C++20's std::bit_cast; memcpy is
// defined behaviour and compiles to a move)
template <class To, class From>
inline To bit_cast(const From& v)
{
    static_assert(sizeof(To) == sizeof(From), "bit_cast: sizes differ");
    To t;
    std::memcpy(&t, &v, sizeof t);
    return t;
}

// The IEEE-754 bits of a float or double, and back
inline uint32_t float_bits(float v) { return bit_cast<uint32_t>(v); }
inline float float_from_bits(uint32_t u) { return bit_cast<float>(u); }
inline uint64_t double_bits(double v) { return bit_cast<uint64_t>(v); }
inline double double_from_bits(uint64_t u) { return bit_cast<double>(u); }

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
