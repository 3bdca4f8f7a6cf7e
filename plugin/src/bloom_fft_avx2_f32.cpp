// The fast method's convolution: kissfft on lanes of 8 floats (AVX2); see bloom_fft_impl.h.
#define OTM_FFT_NS fft_avx2_f32
#define OTM_FFT_T float
#define OTM_FFT_BYTES 32
#define OTM_FFT_ISA_TARGET "avx2"
#include "bloom_fft_impl.h"
