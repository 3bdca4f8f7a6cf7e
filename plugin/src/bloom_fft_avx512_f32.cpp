// The fast method's convolution: kissfft on lanes of 16 floats (AVX512); see bloom_fft_impl.h.
#define OTM_FFT_NS fft_avx512_f32
#define OTM_FFT_T float
#define OTM_FFT_BYTES 64
#define OTM_FFT_ISA_TARGET "avx512f"
#include "bloom_fft_impl.h"
