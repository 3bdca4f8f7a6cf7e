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
#include <limits>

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

FattalLevel fattal_reduce(const FattalLevel& f, int nthreads)
{
    const int w = f.w, h = f.h;
    FattalLevel d;
    d.w = std::max(1, w / 2);
    d.h = std::max(1, h / 2);
    d.v.assign(size_t(d.w) * size_t(d.h), 0.0);
    OIIO::parallel_for_range(int64_t(0), int64_t(d.h), [&](int64_t r0, int64_t r1) {
        // The x-blurred rows 2y - 1 .. 2y + 2 (the edge repeated), then their y-blur, then the mean
        std::vector<double> xb(size_t(4) * w), yb(size_t(2) * w);
        auto xblur = [&](int y, double* out) {
            const double* in = f.v.data() + size_t(std::clamp(y, 0, h - 1)) * w;
            for (int x = 0; x < w; ++x)
                out[x] = 0.25 * (in[x > 0 ? x - 1 : x] + 2.0 * in[x] + in[x + 1 < w ? x + 1 : x]);
        };
        for (int64_t yo = r0; yo < r1; ++yo) {
            const int ya = std::min(2 * int(yo), h - 1), yc = std::min(2 * int(yo) + 1, h - 1);
            for (int j = 0; j < 2; ++j) {
                const int y = j == 0 ? ya : yc;
                // y-blur of row y: rows y - 1, y, y + 1 of the x-blur, the edge repeated
                xblur(y - 1, xb.data());
                xblur(y, xb.data() + w);
                xblur(y + 1, xb.data() + 2 * size_t(w));
                double* o = yb.data() + size_t(j) * w;
                for (int x = 0; x < w; ++x)
                    o[x] = 0.25 * (xb[size_t(x)] + 2.0 * xb[size_t(w) + x] + xb[2 * size_t(w) + x]);
            }
            double* out = d.v.data() + size_t(yo) * d.w;
            for (int x = 0; x < d.w; ++x) {
                const int x0 = std::min(2 * x, w - 1), x1 = std::min(2 * x + 1, w - 1);
                out[x] = 0.25 * (yb[size_t(x0)] + yb[size_t(x1)] + yb[size_t(w) + x0] + yb[size_t(w) + x1]);
            }
        }
    }, par(nthreads));
    return d;
}

std::vector<FattalLevel> fattal_pyramid(const FattalLevel& H, int levels)
{
    std::vector<FattalLevel> p(size_t(std::max(levels, 1)));
    p[0] = H;
    for (size_t k = 1; k < p.size(); ++k)
        p[k] = fattal_reduce(p[k - 1]);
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

namespace {

// Phi on level `stop` of the pyramid (its levels from `stop` on): from the coarsest level (Phi = 1
// there) down to `stop`, attenuated at each level from the detail level on (the coarsest always),
// and linearly interpolated onto the next finer grid: nearest neighbour, then [1 2 1]/4 (fattal.h)
FattalLevel attenuate_to(const std::vector<FattalLevel>& pyramid, const FattalOptions& o, int stop)
{
    const int n = int(pyramid.size());
    FattalLevel cur;
    cur.w = pyramid[size_t(n - 1)].w;
    cur.h = pyramid[size_t(n - 1)].h;
    cur.v.assign(size_t(cur.w) * size_t(cur.h), 1.0);
    for (int k = n - 1; k >= stop; --k) {
        if (k >= o.detail_level || k == n - 1) {
            FattalLevel g;
            const double a = o.alpha * fattal_gradient(pyramid[size_t(k)], k, g);
            for (size_t i = 0; i < cur.v.size(); ++i)
                cur.v[i] *= fattal_phi(g.v[i], a, o.beta, o.noise);
        }
        if (k == stop)
            break;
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
    return cur;
}

}  // namespace

void fattal_attenuation(const std::vector<FattalLevel>& pyramid, const FattalOptions& o, FattalLevel& phi)
{
    phi = attenuate_to(pyramid, o, 0);
}

namespace {

// |grad H| at (x, y) of a w x h level by central differences over `div`, the edge repeated
inline double central_gradient(const double* v, int w, int h, int x, int y, double div)
{
    const double* c = v + size_t(y) * w;
    const double gx = (c[x + 1 < w ? x + 1 : x] - c[x > 0 ? x - 1 : x]) / div;
    const double gy = (v[size_t(y + 1 < h ? y + 1 : y) * w + x] - v[size_t(y > 0 ? y - 1 : y) * w + x]) / div;
    return std::sqrt(gx * gx + gy * gy);
}

}  // namespace

FattalPhi::FattalPhi(const FattalLevel& H, const FattalOptions& o, int levels, int nthreads)
    : H_(H), o_(o), levels_(std::max(levels, 1))
{
    const int n = levels_;
    attenuate0_ = o.detail_level == 0 || n == 1;
    if (n >= 2) {
        // Levels 1 .. n - 1 (level 0 is H itself, read by row()), and their attenuation down to level 1
        std::vector<FattalLevel> pyr(static_cast<size_t>(n));
        pyr[1] = fattal_reduce(H, nthreads);
        for (int k = 2; k < n; ++k)
            pyr[size_t(k)] = fattal_reduce(pyr[size_t(k - 1)], nthreads);
        coarse_ = attenuate_to(pyr, o, 1);
    }
    if (attenuate0_) {
        // alpha mean|grad H_0|, summed by rows and merged in order (the same for any thread count)
        const int w = H.w, h = H.h;
        std::vector<double> rows(size_t(h), 0.0);
        OIIO::parallel_for_range(int64_t(0), int64_t(h), [&](int64_t y0, int64_t y1) {
            for (int64_t y = y0; y < y1; ++y) {
                double acc = 0;
                for (int x = 0; x < w; ++x)
                    acc += central_gradient(H.v.data(), w, h, x, int(y), 2.0);
                rows[size_t(y)] = acc;
            }
        }, par(nthreads));
        double sum = 0;
        for (double r : rows)
            sum += r;
        a0_ = o.alpha * (H.v.empty() ? 0.0 : sum / double(H.v.size()));
    }
}

void FattalPhi::row(int y, double* out) const
{
    const int w = H_.w, h = H_.h;
    if (levels_ == 1) {
        std::fill(out, out + w, 1.0);
    } else {
        // Nearest neighbour from level 1, then the [1 2 1]/4 blur in x, then in y (fattal_blur's
        // order), for rows y - 1, y, y + 1 of the upsampled plane, the edge repeated
        const FattalLevel& c = coarse_;
        auto xb = [&](int r, int x) {
            const double* u = c.v.data() + size_t(std::min(std::clamp(r, 0, h - 1) / 2, c.h - 1)) * c.w;
            auto at = [&](int xx) { return u[std::min(xx / 2, c.w - 1)]; };
            return 0.25 * (at(x > 0 ? x - 1 : x) + 2.0 * at(x) + at(x + 1 < w ? x + 1 : x));
        };
        for (int x = 0; x < w; ++x)
            out[x] = 0.25 * (xb(y - 1, x) + 2.0 * xb(y, x) + xb(y + 1, x));
    }
    if (attenuate0_)
        for (int x = 0; x < w; ++x)
            out[x] *= fattal_phi(central_gradient(H_.v.data(), w, h, x, y, 2.0), a0_, o_.beta, o_.noise);
}

namespace {

// div G, G = Phi grad H on forward differences (Phi at the midpoints), zero across the border,
// by backward differences; in bands of rows, each computing Phi's rows y0 - 1 .. y1 once
void divergence(const FattalLevel& H, const FattalPhi& phi, std::vector<double>& f, int nthreads)
{
    const int w = H.w, h = H.h;
    constexpr int kBand = 32;
    OIIO::parallel_for_range(int64_t(0), (int64_t(h) + kBand - 1) / kBand, [&](int64_t b0, int64_t b1) {
        std::vector<double> ring(static_cast<size_t>(3) * w);
        auto prow = [&](int r) { return ring.data() + size_t(r % 3) * w; };  // Phi's row r
        for (int64_t b = b0; b < b1; ++b) {
            const int y0 = int(b) * kBand, y1 = std::min(h, y0 + kBand);
            if (y0 > 0)
                phi.row(y0 - 1, prow(y0 - 1));
            phi.row(y0, prow(y0));
            for (int y = y0; y < y1; ++y) {
                if (y + 1 < h)
                    phi.row(y + 1, prow(y + 1));
                const double* pc = prow(y);
                const double* pn = y > 0 ? prow(y - 1) : nullptr;
                const double* ps = y + 1 < h ? prow(y + 1) : nullptr;
                const double* hc = H.v.data() + size_t(y) * w;
                const double* hn = y > 0 ? hc - w : nullptr;
                const double* hs = y + 1 < h ? hc + w : nullptr;
                double* out = f.data() + size_t(y) * w;
                for (int x = 0; x < w; ++x) {
                    const double ge = x + 1 < w ? (hc[x + 1] - hc[x]) * 0.5 * (pc[x + 1] + pc[x]) : 0.0;
                    const double gw = x > 0 ? (hc[x] - hc[x - 1]) * 0.5 * (pc[x] + pc[x - 1]) : 0.0;
                    const double gs = ps ? (hs[x] - hc[x]) * 0.5 * (ps[x] + pc[x]) : 0.0;
                    const double gn = pn ? (hc[x] - hn[x]) * 0.5 * (pc[x] + pn[x]) : 0.0;
                    out[x] = ge - gw + gs - gn;
                }
            }
        }
    }, par(nthreads));
}

}  // namespace

std::string fattal_compress(const std::vector<double>& Y, int w, int h, const FattalOptions& o,
                            std::vector<double>& Ld, int nthreads)
{
    const size_t n = size_t(w) * size_t(h);
    Ld.clear();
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
    // div G from the attenuation Phi, row by row; H is then no longer needed
    const int levels = fattal_levels(w, h);
    std::vector<double> f(n);
    divergence(H, FattalPhi(H, o, levels, nthreads), f, nthreads);
    std::vector<double>().swap(H.v);
    // lap I = div G (Neumann), exactly
    solve_poisson_neumann(f, w, h, nthreads);
    // The black and white points of Lout = exp(gamma I): the sorted values at those fractions of
    // the pixels (pfstmo's indices; white at the maximum for a white point of 0), found on I
    // (exp keeps the order), and Ld = (Lout - Lout_b) / (Lout_w - Lout_b) in the form that cannot
    // overflow: (exp(gamma (I - I_w)) - e_b) / (1 - e_b), e_b = exp(gamma (I_b - I_w))
    std::vector<double> sorted(f);
    auto at = [&](double frac) {
        const size_t k = std::min(size_t(frac * double(n)), n - 1);
        std::nth_element(sorted.begin(), sorted.begin() + ptrdiff_t(k), sorted.end());
        return sorted[k];
    };
    const double ib = at(0.01 * o.black_point), iw = at(1.0 - 0.01 * o.white_point);
    const double eb = std::exp(o.gamma * (ib - iw));
    const bool flat = !(iw > ib) || !(eb < 1.0);
    Ld = std::move(sorted);  // its memory, overwritten below
    OIIO::parallel_for_range(int64_t(0), int64_t(n), [&](int64_t i0, int64_t i1) {
        for (int64_t i = i0; i < i1; ++i) {
            const size_t j = size_t(i);
            // A flat result (a constant frame): the global form, white for any light
            Ld[j] = flat ? (Y[j] > 0 ? 1.0 : 0.0) : std::max(0.0, (std::exp(o.gamma * (f[j] - iw)) - eb) / (1.0 - eb));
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
    // The global form's white: the white-point percentile of Y (the gradient step normalises its
    // own result, so the step needs no percentile of the input)
    void request_statistics(const Params& p, StatsOptions& so) const override
    {
        so.robust_max_percentile = 100.0 - p.own<FattalOptions>().white_point;
        so.percentiles = !p.local;
    }
    bool has_local() const override { return true; }
    // The pyramid attenuates gradients at every scale down to kFattalMinSize: the whole frame
    double local_reach_px(const Params&, int) const override { return std::numeric_limits<double>::infinity(); }
    std::string local_luminance(const Params& p, const ToneSetup&, const ImageStats&, const Calibration&,
                                const std::vector<double>& Y, int w, int h, std::vector<double>& Ld,
                                std::vector<uint8_t>*, int nthreads) const override
    {
        return fattal_compress(Y, w, h, p.own<FattalOptions>(), Ld, nthreads);
    }
    // s = 1 / Yw (the white point's percentile), f(L) = L^gamma, the colour exponent. With the
    // gradient step, which writes Ld with its gamma applied and normalised itself, the setup only
    // carries Ld through the engine (engine/local.h): s = 1 / Ymax and f the identity, any
    // invertible curve giving the same pixels
    ToneSetup resolve(const Params& p, const ImageStats& s, const Calibration&) const override
    {
        const FattalOptions& o = p.own<FattalOptions>();
        ToneSetup t;
        t.op = this;
        const bool percentile = o.white_point > 0 && !p.local;
        const double yw = percentile ? s.robust_max : s.max;
        t.scale = yw > 0 && yw < 1e300 ? 1.0 / yw : 1.0;
        t.saturation = o.saturation;
        t.shape[0] = p.local ? 1.0 : o.gamma;
        t.explain = "Yw = " + fmt_num(yw) + (percentile ? " (p" + fmt_num(100.0 - o.white_point) + ")" : " (max)")
                    + ", s = 1/Yw = " + fmt_num(t.scale) + ", gamma " + fmt_num(o.gamma)
                    + (p.local ? " (in the gradient step)" : "") + ", saturation " + fmt_num(o.saturation);
        return t;
    }
    double curve(const ToneSetup& t, double L) const override
    {
        if (!(L > 0))
            return 0.0;
        return t.shape[0] == 1.0 ? L : std::pow(L, t.shape[0]);
    }
    double inverse_curve(const ToneSetup& t, double Ld) const override
    {
        if (!(Ld > 0))
            return 0.0;
        return t.shape[0] == 1.0 ? Ld : std::pow(Ld, 1.0 / t.shape[0]);
    }
    // The kernel serves the saturation exponent too (the CLI's default 0.8): Cd = (C/Y)^S Ld
    bool has_fast_path(const ToneSetup& t) const override { return !t.per_channel; }
    bool fast_block(const ToneSetup& t, const KernelArgs& a, const float* in, float* out, int n,
                    uint32_t* big) const override
    {
        const float s = float(t.scale), g = float(t.shape[0]);
        // Luminance ratio, k = Ld / Y = s L^(gamma - 1) over L = s Y (0 at L = 0, where C = 0)
        if (t.saturation == 1.0) {
            const float e = g - 1.0f;
            if (e == 0.0f)
                return ratio_block(in, out, n, a, big, [=](float) { return s; }, s);
            return ratio_block(in, out, n, a, big, [=](float L) { return L > 0.0f ? s * std::pow(L, e) : 0.0f; }, s);
        }
        const float sat = float(t.saturation), top = a.top;
        uint32_t any = 0;
        for (int i = 0; i < n; ++i) {
            const float* p = in + 4 * i;
            float* o = out + 4 * i;
            const float c[3] = { p[0] > 0.0f ? p[0] : 0.0f, p[1] > 0.0f ? p[1] : 0.0f, p[2] > 0.0f ? p[2] : 0.0f };
            const float Y = a.wr * c[0] + a.wg * c[1] + a.wb * c[2], L = s * Y;
            const float Ld = !(L > 0.0f) ? 0.0f : g == 1.0f ? L : std::pow(L, g), iy = Y > 0.0f ? 1.0f / Y : 0.0f;
            for (int ch = 0; ch < 3; ++ch) {
                const float v = std::pow(c[ch] * iy, sat) * Ld;
                o[ch] = v < top ? v : top;
            }
            o[3] = p[3];
            big[i] = !(L < Operator::kFloatLimit);
            any |= big[i];
        }
        return any != 0;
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
