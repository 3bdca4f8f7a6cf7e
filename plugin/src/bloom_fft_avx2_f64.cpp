// The fft method's convolution: kissfft on lanes of 4 doubles (AVX2); see bloom_fft_impl.h.
#define OTM_FFT_NS fft_avx2_f64
#define OTM_FFT_T double
#define OTM_FFT_BYTES 32
#define OTM_FFT_ISA_TARGET "avx2"
#include "bloom_fft_impl.h"
