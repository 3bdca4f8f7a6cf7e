// The fft method's convolution: kissfft on lanes of 4 doubles (AVX2); see bloom_fft_impl.h.
#define OTM_FFT_NS fft_avx2_f64
#define OTM_FFT_T double
#define OTM_FFT_BYTES 32
#if defined(__GNUC__) && !defined(__clang__) && (defined(__x86_64__) || defined(__i386__))
#define OTM_FFT_TARGET "avx2"
#define OTM_FFT_BUILT true
#else
#define OTM_FFT_BUILT false  // the lanes still work, without the wider instructions
#endif
#include "bloom_fft_impl.h"
