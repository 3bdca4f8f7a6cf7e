#include "engine/tonemap.h"

#include "core/encoding.h"
#include "util/bits.h"
#include "util/format.h"
#include "util/parallel.h"

#include <OpenImageIO/parallel.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <cmath>

namespace otm {

void tonemap_pixel(const ToneSetup& t, const Vec3& w, const float in[3], double out[3])
{
    // Sanitize: NaN, -Inf and negatives to 0; +Inf makes the pixel white
    double c[3];
    for (int i = 0; i < 3; ++i) {
        const float v = in[i];
        if (v == std::numeric_limits<float>::infinity()) {
            out[0] = out[1] = out[2] = 1.0;
            return;
        }
        c[i] = (v > 0.0f) ? double(v) : 0.0;  // NaN compares false
    }
    if (t.op)
        t.op->premap(t, c);
    if (t.per_channel) {
        for (int i = 0; i < 3; ++i)
            out[i] = t.curve(t.scale * c[i]);
        return;
    }
    // Luminance and curve
    const double Y = w[0] * c[0] + w[1] * c[1] + w[2] * c[2];
    if (!(Y > 0)) {
        out[0] = out[1] = out[2] = 0.0;
        return;
    }
    const double Ld = t.curve(t.scale * Y);
    // Colour by luminance ratio, Cd = (Cw/Lw)^s Ld
    for (int i = 0; i < 3; ++i) {
        const double ratio = c[i] / Y;
        out[i] = (t.saturation == 1.0 ? ratio : std::pow(ratio, t.saturation)) * Ld;
    }
}

void apply_gamut(GamutPolicy g, const Vec3& w, double rgb[3])
{
    if (g == GamutPolicy::None) {
        for (int i = 0; i < 3; ++i)
            rgb[i] = std::isnan(rgb[i]) ? 0.0 : std::max(rgb[i], 0.0);
        return;
    }
    const double m = std::max({ rgb[0], rgb[1], rgb[2] });
    if (m > 1.0 && std::isfinite(m)) {
        if (g == GamutPolicy::Scale) {
            for (int i = 0; i < 3; ++i)
                rgb[i] /= m;
        } else if (g == GamutPolicy::Desaturate) {
            // Blend toward grey at the pixel's luminance (capped at 1) until the largest channel is 1
            const double Ld = std::clamp(w[0] * rgb[0] + w[1] * rgb[1] + w[2] * rgb[2], 0.0, 1.0);
            const double k = (1.0 - Ld) / (m - Ld);
            for (int i = 0; i < 3; ++i)
                rgb[i] = Ld + k * (rgb[i] - Ld);
        }
    }
    for (int i = 0; i < 3; ++i)
        rgb[i] = std::isnan(rgb[i]) ? 0.0 : std::clamp(rgb[i], 0.0, 1.0);
}

double encode_display(Display d, double linear, double gamma)
{
    switch (d) {
    case Display::SRGB: return srgb_encode(linear);
    case Display::Gamma: return gamma_encode(linear, gamma);
    case Display::Linear: return linear;
    }
    return linear;
}

namespace {

// Display encoding by table: linear v in [2^-24, 1] indexed by its float bits >> 15 (8 mantissa
// bits per binade), linearly interpolated with the remaining 15 bits. Within a binade the
// mantissa is linear in v, so this is piecewise-linear interpolation at relative spacing 2^-8:
// error <= |p (p - 1)| / 8 * 2^-16 of the value for v^p, 4.7e-7 for p = 1/2.2 (below float
// rounding of a 16-bit code). Below 2^-24: sRGB is linear (12.92 v), gamma uses pow.
class EncodeTable {
public:
    EncodeTable(Display d, double gamma) : d_(d), g_(gamma)
    {
        const uint32_t top = float_bits(1.0f) >> 15;
        t_.resize(top - kBase + 2);
        for (uint32_t i = 0; i < t_.size(); ++i)
            t_[i] = float(encode_display(d, double(float_from_bits((kBase + i) << 15)), gamma));
    }
    float operator()(float v) const
    {
        if (!(v > 0.0f))
            return 0.0f;
        if (v >= 1.0f)
            return 1.0f;
        const uint32_t b = float_bits(v);
        if (b < (kBase << 15))
            return d_ == Display::SRGB ? 12.92f * v : float(encode_display(d_, v, g_));
        const uint32_t i = (b >> 15) - kBase;
        const float f = float(b & 0x7fff) * (1.0f / 32768.0f);
        return t_[i] + f * (t_[i + 1] - t_[i]);
    }

private:
    static constexpr uint32_t kBase = (127u - 24u) << 8;  // float_bits(2^-24) >> 15
    Display d_;
    double g_;
    std::vector<float> t_;
};

constexpr int kApplyBlock = 256;  // pixels per block (the buffer stays in L1)

// The fast path serves the operator's luminance-ratio kernel, Rec.709 input, clip or none
bool fast_eligible(const ToneSetup& t, const Image& src)
{
    return t.op && t.op->has_fast_path(t) && (t.gamut == GamutPolicy::Clip || t.gamut == GamutPolicy::None)
           && src.chromaticities.approx_equal(rec709_chromaticities(), 1e-5);
}

}  // namespace

void apply_setup(Image& dst, const Image& src, const ToneSetup& t, const Vec3& w, Display display,
                 double gamma, int nthreads, EnginePath path)
{
    if (path == EnginePath::Fast && fast_eligible(t, src)) {
        const bool linear = display == Display::Linear;
        const float top = t.gamut == GamutPolicy::Clip ? 1.0f : INFINITY;
        if (&dst != &src) {
            Image shell;  // everything but the pixels, which the loop writes
            copy_description(src, shell);
            shell.width = src.width, shell.height = src.height;
            shell.rgba = std::move(dst.rgba);  // reuse the caller's storage where it is large enough
            shell.rgba.resize(src.rgba.size());
            dst = std::move(shell);
        }
        const EncodeTable enc(display, gamma);
        const KernelArgs ka{ float(w[0]), float(w[1]), float(w[2]), top };
        OIIO::parallel_for_range(int64_t(0), int64_t(src.height), [&](int64_t y0, int64_t y1) {
            alignas(64) float buf[4 * kApplyBlock];
            alignas(64) uint32_t big[kApplyBlock];
            for (int64_t y = y0; y < y1; ++y) {
                const float* in = src.pixel(size_t(y) * src.width);
                float* out = dst.pixel(size_t(y) * src.width);
                for (int x0 = 0; x0 < src.width; x0 += kApplyBlock) {
                    const int n = std::min(kApplyBlock, src.width - x0);
                    const float* pin = in + size_t(x0) * 4;
                    prefetch_rgba(pin + size_t(n) * 4, std::min(kApplyBlock, src.width - x0 - n));
                    // Tone-map into the block buffer (in and out may be the same image)
                    if (t.op->fast_block(t, ka, pin, buf, n, big))
                        // Rare pixels through the double path (+Inf is the frame's white there)
                        for (int x = 0; x < n; ++x) {
                            if (!big[x])
                                continue;
                            const float* p = pin + size_t(x) * 4;
                            double d[3];
                            tonemap_pixel(t, w, p, d);
                            apply_gamut(t.gamut, w, d);
                            for (int i = 0; i < 3; ++i)
                                buf[size_t(x) * 4 + i] = float(d[i]);
                        }
                    // Encode and store
                    float* pout = out + size_t(x0) * 4;
                    if (linear) {
                        std::memcpy(pout, buf, sizeof(float) * 4 * size_t(n));
                    } else {
                        for (int x = 0; x < n; ++x) {
                            pout[4 * x] = enc(buf[4 * x]);
                            pout[4 * x + 1] = enc(buf[4 * x + 1]);
                            pout[4 * x + 2] = enc(buf[4 * x + 2]);
                            pout[4 * x + 3] = buf[4 * x + 3];
                        }
                    }
                }
            }
        }, par(nthreads));
        dst.chromaticities = rec709_chromaticities();
        return;
    }
    if (&dst != &src) {
        dst = src;
    }
    ToneSetup tn = t;
    tn.to_xyz = rgb_to_xyz(src.chromaticities);
    tn.from_xyz = invert(tn.to_xyz);
    const bool convert = !src.chromaticities.approx_equal(rec709_chromaticities(), 1e-5);
    const Mat3 to709 = convert ? rgb_to_rgb(src.chromaticities, rec709_chromaticities()) : identity3();
    const Vec3 w709 = luminance_weights(rec709_chromaticities());
    const int64_t rows = dst.height;
    OIIO::parallel_for_range(int64_t(0), rows, [&](int64_t y0, int64_t y1) {
        for (int64_t y = y0; y < y1; ++y) {
            float* row = dst.pixel(size_t(y) * dst.width);
            for (int x = 0; x < dst.width; ++x) {
                float* p = row + size_t(x) * 4;
                double o[3];
                tonemap_pixel(tn, w, p, o);
                if (convert) {
                    const Vec3 v = apply(to709, { o[0], o[1], o[2] });
                    o[0] = v[0], o[1] = v[1], o[2] = v[2];
                }
                apply_gamut(t.gamut, w709, o);
                for (int i = 0; i < 3; ++i)
                    p[i] = float(encode_display(display, o[i], gamma));
            }
        }
    }, par(nthreads));
    dst.chromaticities = rec709_chromaticities();
}

ToneResult measure(const Image& in, const Params& p, const Calibration& cal, int nthreads)
{
    ToneResult r;
    r.calibration = cal;
    r.weights = luminance_weights(in.chromaticities);
    r.stats = compute_stats(in, r.weights, stats_options(p, nthreads));
    r.setup = resolve_setup(p, in, r.stats, cal, nthreads);
    return r;
}

ToneResult tonemap_image(const Image& in, const Params& p, Display display, const Calibration& cal,
                         int nthreads)
{
    ToneResult r = measure(in, p, cal, nthreads);
    apply_setup(r.image, in, r.setup, r.weights, display, p.gamma, nthreads);
    return r;
}

ToneResult tonemap_image(Image&& in, const Params& p, Display display, const Calibration& cal, int nthreads)
{
    ToneResult r = measure(in, p, cal, nthreads);
    r.image = std::move(in);
    apply_setup(r.image, r.image, r.setup, r.weights, display, p.gamma, nthreads);
    return r;
}

std::function<double(double)> display_to_scene(const ToneSetup& t)
{
    return [t](double ld) { return t.inverse_curve(ld) / t.scale; };
}

const Names<Display>& display_names()
{
    static const Names<Display> names{ { Display::SRGB, "srgb" }, { Display::Gamma, "gamma" }, { Display::Linear, "linear" } };
    return names;
}

}  // namespace otm
