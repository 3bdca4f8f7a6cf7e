// The fast method's convolution: kissfft on lanes of 4 floats (SSE2); see bloom_fft_impl.h.
#define OTM_FFT_NS fft_sse2_f32
#define OTM_FFT_T float
#define OTM_FFT_BYTES 16
#include "bloom_fft_impl.h"
