// The fft method's convolution on lanes of 2 doubles (SSE2); see bloom_fft_impl.h.
#define OTM_FFT_NS fft_sse2
#define OTM_FFT_LANES 2
#define OTM_FFT_BUILT true
#include "bloom_fft_impl.h"
