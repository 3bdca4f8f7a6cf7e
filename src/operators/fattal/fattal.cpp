#include "operators/fattal/fattal.h"

#include "filters/poisson.h"
#include "operators/kernel.h"
#include "operators/option.h"
#include "util/format.h"
#include "util/parallel.h"

#include <OpenImageIO/parallel.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

namespace otm {

// ---- The maths -----------------------------------------------------------------------------

int fattal_levels(int w, int h)
{
    int mins = std::min(w, h), n = 0;
    while (mins >= kFattalMinSize) {
        ++n;
        mins /= 2;
    }
    return std::max(n, 1);
}

void fattal_blur(FattalLevel& l)
{
    const int w = l.w, h = l.h;
    std::vector<double> t(l.v.size());
    // x: (a + 2b + c) / 4, the edge pixel repeated
    for (int y = 0; y < h; ++y) {
        const double* in = l.v.data() + size_t(y) * w;
        double* out = t.data() + size_t(y) * w;
        for (int x = 0; x < w; ++x)
            out[x] = 0.25 * (in[x > 0 ? x - 1 : x] + 2.0 * in[x] + in[x + 1 < w ? x + 1 : x]);
    }
    // y
    for (int y = 0; y < h; ++y) {
        const double* n = t.data() + size_t(y > 0 ? y - 1 : y) * w;
        const double* c = t.data() + size_t(y) * w;
        const double* s = t.data() + size_t(y + 1 < h ? y + 1 : y) * w;
        double* out = l.v.data() + size_t(y) * w;
        for (int x = 0; x < w; ++x)
            out[x] = 0.25 * (n[x] + 2.0 * c[x] + s[x]);
    }
}

std::vector<FattalLevel> fattal_pyramid(const FattalLevel& H, int levels)
{
    std::vector<FattalLevel> p(size_t(std::max(levels, 1)));
    p[0] = H;
    for (size_t k = 1; k < p.size(); ++k) {
        // Blur the finer level, then the 2x2 mean
        FattalLevel b = p[k - 1];
        fattal_blur(b);
        FattalLevel& d = p[k];
        d.w = std::max(1, b.w / 2);
        d.h = std::max(1, b.h / 2);
        d.v.assign(size_t(d.w) * size_t(d.h), 0.0);
        for (int y = 0; y < d.h; ++y)
            for (int x = 0; x < d.w; ++x) {
                const int x0 = std::min(2 * x, b.w - 1), x1 = std::min(2 * x + 1, b.w - 1);
                const int y0 = std::min(2 * y, b.h - 1), y1 = std::min(2 * y + 1, b.h - 1);
                d.v[size_t(y) * d.w + x] = 0.25 * (b.v[size_t(y0) * b.w + x0] + b.v[size_t(y0) * b.w + x1]
                                                   + b.v[size_t(y1) * b.w + x0] + b.v[size_t(y1) * b.w + x1]);
            }
    }
    return p;
}

double fattal_gradient(const FattalLevel& Hk, int k, FattalLevel& grad)
{
    const int w = Hk.w, h = Hk.h;
    grad.w = w;
    grad.h = h;
    grad.v.resize(Hk.v.size());
    const double div = std::ldexp(1.0, k + 1);
    double sum = 0.0;
    for (int y = 0; y < h; ++y) {
        const double* n = Hk.v.data() + size_t(y > 0 ? y - 1 : y) * w;
        const double* c = Hk.v.data() + size_t(y) * w;
        const double* s = Hk.v.data() + size_t(y + 1 < h ? y + 1 : y) * w;
        double* g = grad.v.data() + size_t(y) * w;
        for (int x = 0; x < w; ++x) {
            const double gx = (c[x + 1 < w ? x + 1 : x] - c[x > 0 ? x - 1 : x]) / div;
            const double gy = (s[x] - n[x]) / div;
            g[x] = std::sqrt(gx * gx + gy * gy);
            sum += g[x];
        }
    }
    return Hk.v.empty() ? 0.0 : sum / double(Hk.v.size());
}

void fattal_attenuation(const std::vector<FattalLevel>& pyramid, const FattalOptions& o, FattalLevel& phi)
{
    const int n = int(pyramid.size());
    const double noise = o.noise;
    // From the coarsest level (Phi = 1 there) to the finest
    FattalLevel cur;
    cur.w = pyramid[size_t(n - 1)].w;
    cur.h = pyramid[size_t(n - 1)].h;
    cur.v.assign(size_t(cur.w) * size_t(cur.h), 1.0);
    for (int k = n - 1; k >= 0; --k) {
        // Attenuate at this level (the coarsest always, the others from the detail level on)
        if (k >= o.detail_level || k == n - 1) {
            FattalLevel g;
            const double mean = fattal_gradient(pyramid[size_t(k)], k, g);
            const double a = o.alpha * mean;
            for (size_t i = 0; i < cur.v.size(); ++i)
                cur.v[i] *= fattal_phi(g.v[i], a, o.beta, noise);
        }
        if (k == 0)
            break;
        // Linear interpolation onto the finer grid: nearest neighbour, then [1 2 1]/4 (see fattal.h)
        const FattalLevel& fine = pyramid[size_t(k - 1)];
        FattalLevel up;
        up.w = fine.w;
        up.h = fine.h;
        up.v.resize(size_t(up.w) * size_t(up.h));
        for (int y = 0; y < up.h; ++y)
            for (int x = 0; x < up.w; ++x)
                up.v[size_t(y) * up.w + x] = cur.v[size_t(std::min(y / 2, cur.h - 1)) * cur.w + std::min(x / 2, cur.w - 1)];
        fattal_blur(up);
        cur = std::move(up);
    }
    phi = std::move(cur);
}

std::string fattal_compress(const std::vector<double>& Y, int w, int h, const FattalOptions& o,
                            std::vector<double>& Ld, int nthreads)
{
    const size_t n = size_t(w) * size_t(h);
    Ld.assign(n, 0.0);
    if (n == 0)
        return "Fattal 2002: an empty frame";
    // H = ln(100 (Y - Ymin) / (Ymax - Ymin) + 1e-4)
    double ymin = Y[0], ymax = Y[0];
    for (double y : Y)
        ymin = std::min(ymin, y), ymax = std::max(ymax, y);
    FattalLevel H;
    H.w = w;
    H.h = h;
    H.v.resize(n);
    const double range = ymax - ymin;
    const double k100 = range > 0 && std::isfinite(range) ? 100.0 / range : 0.0;
    OIIO::parallel_for_range(int64_t(0), int64_t(n), [&](int64_t i0, int64_t i1) {
        for (int64_t i = i0; i < i1; ++i)
            H.v[size_t(i)] = std::log(k100 * (Y[size_t(i)] - ymin) + kFattalLogOffset);
    }, par(nthreads));
    // The attenuation Phi from the pyramid
    const int levels = fattal_levels(w, h);
    FattalLevel phi;
    fattal_attenuation(fattal_pyramid(H, levels), o, phi);
    // div G, G = Phi grad H on forward differences (Phi at the midpoints), zero across the border
    std::vector<double> f(n);
    OIIO::parallel_for_range(int64_t(0), int64_t(h), [&](int64_t y0, int64_t y1) {
        auto gx = [&](int x, int y) {
            if (x < 0 || x + 1 >= w)
                return 0.0;
            const size_t i = size_t(y) * w + x;
            return (H.v[i + 1] - H.v[i]) * 0.5 * (phi.v[i + 1] + phi.v[i]);
        };
        auto gy = [&](int x, int y) {
            if (y < 0 || y + 1 >= h)
                return 0.0;
            const size_t i = size_t(y) * w + x, j = i + size_t(w);
            return (H.v[j] - H.v[i]) * 0.5 * (phi.v[j] + phi.v[i]);
        };
        for (int64_t yy = y0; yy < y1; ++yy) {
            const int y = int(yy);
            for (int x = 0; x < w; ++x)
                f[size_t(y) * w + x] = gx(x, y) - gx(x - 1, y) + gy(x, y) - gy(x, y - 1);
        }
    }, par(nthreads));
    H.v = {};
    phi.v = {};
    // lap I = div G (Neumann), exactly
    solve_poisson_neumann(f, w, h, nthreads);
    // Lout = exp(gamma I)
    OIIO::parallel_for_range(int64_t(0), int64_t(n), [&](int64_t i0, int64_t i1) {
        for (int64_t i = i0; i < i1; ++i)
            f[size_t(i)] = std::exp(o.gamma * f[size_t(i)]);
    }, par(nthreads));
    // The black and white points: the sorted values at those fractions of the pixels (pfstmo's
    // indices), white at the maximum for a white point of 0
    std::vector<double> sorted(f);
    auto at = [&](double frac) {
        size_t k = size_t(frac * double(n));
        k = std::min(k, n - 1);
        std::nth_element(sorted.begin(), sorted.begin() + ptrdiff_t(k), sorted.end());
        return sorted[k];
    };
    const double lb = at(0.01 * o.black_point);
    const double lw = at(1.0 - 0.01 * o.white_point);
    sorted = {};
    const double span = lw - lb;
    OIIO::parallel_for_range(int64_t(0), int64_t(n), [&](int64_t i0, int64_t i1) {
        for (int64_t i = i0; i < i1; ++i) {
            const size_t j = size_t(i);
            // A flat result (a constant frame): the global form, white for any light
            Ld[j] = span > 0 && std::isfinite(span) ? std::max(0.0, (f[j] - lb) / span) : (Y[j] > 0 ? 1.0 : 0.0);
        }
    }, par(nthreads));
    return "Fattal 2002 gradient-domain compression, " + std::to_string(levels) + " levels, alpha " + fmt_num(o.alpha)
           + ", beta " + fmt_num(o.beta) + ", noise " + fmt_num(o.noise) + ", detail level "
           + std::to_string(o.detail_level) + ", gamma " + fmt_num(o.gamma) + ", black point " + fmt_num(o.black_point)
           + " %, white point " + fmt_num(o.white_point) + " %";
}

// ---- The operator --------------------------------------------------------------------------

namespace {

const NumberOption kAlphaOption{ "--alpha", "A", "alpha", { 0, 10, true },
                                 "a_k = A mean|grad H_k| in phi_k (eq. 4; the paper 0.1)" };
const NumberOption kBetaOption{ "--beta", "B", "beta", { 0, 2, true },
                                "gradient exponent of phi_k (eq. 4): < 1 compresses, 1 keeps" };
const NumberOption kLgammaOption{ "--lgamma", "G", "lgamma", { 0, 3, true },
                                  "luminance gamma, Lout = exp(I)^G (pfstmo_fattal02 --gamma)" };
const NumberOption kFattalSaturationOption{ "--saturation", "S", "saturation", { 0, 2 },
                                            "colour exponent, Cd = (C/Y)^S Ld (sec. 5)" };
const NumberOption kNoiseOption{ "--noise", "N", "noise", { 0, 10 },
                                 "gradient added in phi_k against noise (pfstmo_fattal02)" };
const NumberOption kDetailOption{ "--detail-level", "D", "detail level", { 0, 16 },
                                  "levels finer than D are not attenuated (pfstmo_fattal02)" };
const NumberOption kBlackPointOption{ "--black-point", "P", "black point", { 0, 50, false, true, " %" },
                                      "% of pixels at or below black" };
const NumberOption kWhitePointOption{ "--white-point", "P", "white point", { 0, 50, false, true, " %" },
                                      "% of pixels at or above white" };

class FattalOperator final : public Operator {
public:
    std::string name() const override { return "fattal"; }
    std::string summary() const override
    {
        return "Fattal, Lischinski & Werman 2002 gradient-domain compression (SIGGRAPH), spatial";
    }
    std::vector<OptionDoc> options() const override
    {
        return {
            kAlphaOption.doc(fmt_num(kFattalAlpha)),
            kBetaOption.doc(fmt_num(kFattalBeta)),
            kLgammaOption.doc(fmt_num(kFattalGamma)),
            kFattalSaturationOption.doc(fmt_num(kFattalSaturation)),
            kNoiseOption.doc(fmt_num(kFattalNoise)),
            kDetailOption.doc(std::to_string(kFattalDetailLevel)),
            kBlackPointOption.doc(fmt_num(kFattalBlackPoint)),
            kWhitePointOption.doc(fmt_num(kFattalWhitePoint)),
            { "--global", "", "off", "", "without the gradient step: beta = 1, what the OCIO look does alone" },
        };
    }
    // The gradient-domain step is the operator: on unless a host asks for the global form
    Params defaults() const override
    {
        Params p;
        p.op = name();
        p.local = true;
        return p;
    }
    void own_options(const Params& p, OptionMap& out) const override
    {
        const FattalOptions& o = p.own<FattalOptions>();
        out.put(kAlphaOption.flag, fmt_full(o.alpha));
        out.put(kBetaOption.flag, fmt_full(o.beta));
        out.put(kLgammaOption.flag, fmt_full(o.gamma));
        out.put(kFattalSaturationOption.flag, fmt_full(o.saturation));
        out.put(kNoiseOption.flag, fmt_full(o.noise));
        out.put(kDetailOption.flag, std::to_string(o.detail_level));
        out.put(kBlackPointOption.flag, fmt_full(o.black_point));
        out.put(kWhitePointOption.flag, fmt_full(o.white_point));
        if (!p.local)
            out.put_flag("--global");
    }
    void set_options(const OptionValues& v, Params& p) const override
    {
        FattalOptions& o = p.own<FattalOptions>();
        kAlphaOption.read(v, o.alpha);
        kBetaOption.read(v, o.beta);
        kLgammaOption.read(v, o.gamma);
        kFattalSaturationOption.read(v, o.saturation);
        kNoiseOption.read(v, o.noise);
        kDetailOption.read(v, o.detail_level);
        kBlackPointOption.read(v, o.black_point);
        kWhitePointOption.read(v, o.white_point);
        if (v.flag("--global")) {
            if (v.flag("--local"))
                throw Error("--global: not with --local (the gradient step is fattal's local variant)");
            p.local = false;
        }
    }
    void validate(const Params& p) const override
    {
        const FattalOptions& o = p.own<FattalOptions>();
        kAlphaOption.check(o.alpha);
        kBetaOption.check(o.beta);
        kLgammaOption.check(o.gamma);
        kFattalSaturationOption.check(o.saturation);
        kNoiseOption.check(o.noise);
        kDetailOption.check(o.detail_level);
        kBlackPointOption.check(o.black_point);
        kWhitePointOption.check(o.white_point);
    }
    // The global form's white: the white-point percentile of Y
    void request_statistics(const Params& p, StatsOptions& so) const override
    {
        so.robust_max_percentile = 100.0 - p.own<FattalOptions>().white_point;
        so.percentiles = true;
    }
    bool has_local() const override { return true; }
    std::string local_luminance(const Params& p, const ToneSetup&, const ImageStats&, const Calibration&,
                                const std::vector<double>& Y, int w, int h, std::vector<double>& Ld,
                                std::vector<uint8_t>*, int nthreads) const override
    {
        return fattal_compress(Y, w, h, p.own<FattalOptions>(), Ld, nthreads);
    }
    // s = 1 / Yw (the white point's percentile), f(L) = L^gamma, the colour exponent
    ToneSetup resolve(const Params& p, const ImageStats& s, const Calibration&) const override
    {
        const FattalOptions& o = p.own<FattalOptions>();
        ToneSetup t;
        t.op = this;
        const double yw = o.white_point > 0 ? s.robust_max : s.max;
        t.scale = yw > 0 && yw < 1e300 ? 1.0 / yw : 1.0;
        t.saturation = o.saturation;
        t.shape[0] = o.gamma;
        t.explain = "Yw = " + fmt_num(yw) + " (p" + fmt_num(100.0 - o.white_point) + "), s = 1/Yw = " + fmt_num(t.scale)
                    + ", gamma " + fmt_num(o.gamma) + ", saturation " + fmt_num(o.saturation);
        return t;
    }
    double curve(const ToneSetup& t, double L) const override
    {
        if (!(L > 0))
            return 0.0;
        return std::pow(L, t.shape[0]);
    }
    double inverse_curve(const ToneSetup& t, double Ld) const override
    {
        if (!(Ld > 0))
            return 0.0;
        return std::pow(Ld, 1.0 / t.shape[0]);
    }
    bool has_fast_path(const ToneSetup& t) const override { return luminance_ratio_setup(t); }
    // k = Ld / Y = s L^(gamma - 1) over L = s Y, in float (0 at L = 0, where C = 0)
    bool fast_block(const ToneSetup& t, const KernelArgs& a, const float* in, float* out, int n,
                    uint32_t* big) const override
    {
        const float s = float(t.scale), e = float(t.shape[0] - 1.0);
        return ratio_block(in, out, n, a, big, [=](float L) { return L > 0.0f ? s * std::pow(L, e) : 0.0f; }, s);
    }
    std::vector<LookDef> looks() const override
    {
        LookDef l;
        l.name = "Gradient domain display step";
        l.id = "gradient_domain";
        l.description =
            "The display step of Fattal, Lischinski and Werman 2002 gradient-domain compression (SIGGRAPH; "
            "Jensen CSE168 'More Tone Mapping'): Ld = (Y/Yw)^" + fmt_num(kFattalGamma)
            + " with chromaticity kept (xyY: saturation 1; the CLI's default 0.8 is pfstmo's) and Yw the " + fmt_num(100.0 - kFattalWhitePoint)
            + "th-percentile luminance, a dynamic property (GradingPrimary exposure = -log2 Yw) that the "
              "ocio-tonemap plugin sets from the image. Alone it is the operator without gradient attenuation "
              "(beta = 1); the attenuation is spatial, so a host runs the library's gradient step "
              "(otm::local_adapt, or ocio-tonemap apply --operator fattal) before the look. Without the plugin "
              "the look assumes Yw = 1.";
        l.params = defaults();
        l.params.local = false;
        l.params.own<FattalOptions>().saturation = 1.0;  // xyY keeps chromaticity
        return { l };
    }
    // Clamp negatives, the dynamic scale 1/Yw, then L^gamma on every half code of Y in xyY
    LookPackage package(const LookDef& look) const override
    {
        const double g = look.params.own<FattalOptions>().gamma;
        LookPackage pk{ { pack_step(PackStep::Kind::ClampNegative), pack_dynamic_scale(look) } };
        PackStep lut = pack_step(PackStep::Kind::HalfLut);
        lut.id = "fattal_gamma_" + fmt_id(g) + "_Y";
        lut.description = "Tone curve " + lut.id + " on every half-float code of Y (channels x, y identity): L^"
                          + fmt_num(g) + ", the display step of Fattal 2002 as pfstmo_fattal02 --gamma";
        pack_luminance_curve(pk, lut, [g](double L) { return L > 0 ? std::pow(L, g) : 0.0; });
        return pk;
    }
    void params_to_json(const Params& p, nlohmann::json& j) const override
    {
        const FattalOptions& o = p.own<FattalOptions>();
        j["alpha"] = o.alpha;
        j["beta"] = o.beta;
        j["lgamma"] = o.gamma;
        j["saturation"] = o.saturation;
        j["noise"] = o.noise;
        j["detail_level"] = o.detail_level;
        j["black_point"] = o.black_point;
        j["white_point"] = o.white_point;
    }
    void params_from_json(const nlohmann::json& j, Params& p) const override
    {
        FattalOptions& o = p.own<FattalOptions>();
        o.alpha = j.value("alpha", o.alpha);
        o.beta = j.value("beta", o.beta);
        o.gamma = j.value("lgamma", o.gamma);
        o.saturation = j.value("saturation", o.saturation);
        o.noise = j.value("noise", o.noise);
        o.detail_level = j.value("detail_level", o.detail_level);
        o.black_point = j.value("black_point", o.black_point);
        o.white_point = j.value("white_point", o.white_point);
    }
};

}  // namespace

const Operator& fattal_operator()
{
    static const FattalOperator op;
    return op;
}

}  // namespace otm
