// Gaussian convolution in double precision, exact, for the local operators (Reinhard 2002's
// dodging-and-burning, Ward 1994 local, and the operators to come that filter a luminance plane).
//
// The Gaussians, exact: each kernel weight is the integral of the profile over the pixel's
// square, a product of erf differences in x and y (as Reinhard's code does), so every kernel
// sums to 1, even at s = 1 where alpha s = 0.35 px. Borders reflect symmetrically (the edge
// pixel repeated: ... c b a | a b c ...). Convolution with an even kernel under that reflection
// is diagonal in the DCT-II basis, so one forward 2D DCT-II of the plane (pocketfft, double)
// serves every scale: per scale, the spectrum times the kernel's transfer function, then one
// inverse 2D DCT (type III). The transfer function of the sampled, pixel-integrated and
// reflected kernel is exact by Poisson summation:
//   H(k) = sum_m sinc(nu + m) exp(-(pi sigma_p (nu + m))^2), nu = k / (2N),
// so the cost per scale is that of one transform whatever the scale, and the result is the
// direct double-precision convolution up to rounding (tests/test_local.cpp: 1e-4 relative).
// The three smallest kernels (at most 19 taps above 1e-30) are direct separable sums in
// double instead, exact too and cheaper than a transform.
//
#pragma once

#include <functional>
#include <vector>

namespace otm {

// Symmetric reflection, the edge pixel repeated (... c b a | a b c ...), for any offset: the
// border of every filter here and of its direct reference (filters/gaussian_reference.h)
inline int reflect(int i, int n)
{
    const int p = 2 * n;
    i %= p;
    if (i < 0)
        i += p;
    return i < n ? i : p - 1 - i;
}

// Pixel-integrated 1D weights of the profile exp(-x^2 / sigma_p^2) / (sqrt(pi) sigma_p):
// w(n) = (erf((n + 1/2)/sigma_p) - erf((n - 1/2)/sigma_p)) / 2, for n = -radius .. radius.
std::vector<double> local_kernel_1d(double sigma_p, int radius);
// The kernel's transfer function for the DCT of length n: H(k), k = 0 .. n - 1 (see above).
std::vector<double> local_transfer(double sigma_p, int n);

// The plane (w x h, row-major, finite) convolved with the 2D profile R of width sigma_p (alpha
// s, in pixels; the product of local_kernel_1d in x and y), with symmetric borders: the forward
// transform once (the constructor), then one inverse per width (convolve). Widths up to 0.91 px
// (s <= 1.6^2 for alpha_1) take the direct separable sum instead, exact as well and cheaper than
// a transform. `plane` must outlive the bank; one convolve at a time per bank (it reuses a
// buffer), each convolve itself runs on nthreads.
class GaussianBank {
public:
    GaussianBank(const std::vector<double>& plane, int w, int h, int nthreads = 0);
    ~GaussianBank();
    GaussianBank(const GaussianBank&) = delete;
    GaussianBank& operator=(const GaussianBank&) = delete;
    // Writes the convolution with width sigma_p into `out` (resized to w x h).
    void convolve(double sigma_p, std::vector<double>& out) const;
    // The same into `out` (w x h values); rows(y0, y1) is called on a worker once rows [y0, y1)
    // of `out` are final (while they are in cache), so a caller can consume them band by band.
    void convolve_rows(double sigma_p, double* out, const std::function<void(int, int)>& rows) const;

private:
    struct Impl;  // gaussian.cpp
    Impl* impl_;
};

}  // namespace otm
