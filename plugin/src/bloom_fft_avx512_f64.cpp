// The fft method's convolution: kissfft on lanes of 8 doubles (AVX512); see bloom_fft_impl.h.
#define OTM_FFT_NS fft_avx512_f64
#define OTM_FFT_T double
#define OTM_FFT_BYTES 64
#if defined(__GNUC__) && !defined(__clang__) && (defined(__x86_64__) || defined(__i386__))
#define OTM_FFT_TARGET "avx512f"
#define OTM_FFT_BUILT true
#else
#define OTM_FFT_BUILT false  // the lanes still work, without the wider instructions
#endif
#include "bloom_fft_impl.h"
