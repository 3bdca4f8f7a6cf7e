// The fft method's convolution: kissfft on lanes of 2 doubles (SSE2); see bloom_fft_impl.h.
#define OTM_FFT_NS fft_sse2_f64
#define OTM_FFT_T double
#define OTM_FFT_BYTES 16
#include "bloom_fft_impl.h"
