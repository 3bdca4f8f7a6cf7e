// The DCTs of filters/dct.h by pocketfft (third_party/pocketfft, BSD-3), double.
#include "filters/dct.h"

#include "util/parallel.h"

#include <OpenImageIO/parallel.h>

// The same configuration as bloom_pocketfft.cpp: a shared plan cache, no thread pool of its own
// (OIIO's parallel_for instead)
#define POCKETFFT_CACHE_SIZE 16
#define POCKETFFT_NO_MULTITHREADING
#include <pocketfft_hdronly.h>

#include <algorithm>
#include <cstdint>

namespace otm {

void dct_rows(double* p, int w, int y0, int y1, int type)
{
    const ptrdiff_t s = ptrdiff_t(sizeof(double));
    pocketfft::dct<double>({ size_t(y1 - y0), size_t(w) }, { ptrdiff_t(w) * s, s }, { ptrdiff_t(w) * s, s }, { 1 },
                           type, p + size_t(y0) * w, p + size_t(y0) * w, 1.0, false, 1);
}

void dct_cols(double* p, int w, int h, int x0, int x1, int type)
{
    const ptrdiff_t s = ptrdiff_t(sizeof(double));
    pocketfft::dct<double>({ size_t(h), size_t(x1 - x0) }, { ptrdiff_t(w) * s, s }, { ptrdiff_t(w) * s, s }, { 0 },
                           type, p + x0, p + x0, 1.0, false, 1);
}

void dct_2d(double* p, int w, int h, int type, int nthreads)
{
    auto rows = [&] {
        OIIO::parallel_for_range(int64_t(0), dct_bands(h, kDctRowBand), [&](int64_t b0, int64_t b1) {
            for (int64_t b = b0; b < b1; ++b)
                dct_rows(p, w, int(b) * kDctRowBand, std::min(h, int(b + 1) * kDctRowBand), type);
        }, par(nthreads));
    };
    auto cols = [&] {
        OIIO::parallel_for_range(int64_t(0), dct_bands(w, kDctColBand), [&](int64_t b0, int64_t b1) {
            for (int64_t b = b0; b < b1; ++b)
                dct_cols(p, w, h, int(b) * kDctColBand, std::min(w, int(b + 1) * kDctColBand), type);
        }, par(nthreads));
    };
    if (type == 2) {
        rows();
        cols();
    } else {
        cols();
        rows();
    }
}

}  // namespace otm
