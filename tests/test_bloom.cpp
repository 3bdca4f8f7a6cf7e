// Bloom: the lecture's kernel, exact fft against direct, energy, borders, threshold, NaN policy.
#include "operators/reinhard/reinhard.h"
#include "operators/registry.h"
#include "helpers.h"
#include "engine/tonemap.h"
#include "filters/bloom.h"
#include "scenes/scenes.h"
#include "util/format.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

using namespace otm;

namespace {
constexpr double kFftRelTolerance = 1e-5;  // the bound; double FFT reaches ~1e-12
// fast (the fft method in float) against direct, on random HDR frames with bright spots
// (BloomFast.ErrorIsMeasuredAndBounded prints the measured values): the mean and 99th
// percentile of the per-pixel relative error, and the worst error relative to the frame's
// brightest bloomed value. Float rounds at 6e-8; the transforms' sums grow that by their
// length and by the peak's ratio to each pixel. Measured (pocketfft): mean 3.4e-6, p99
// 2.9e-5, worst 1.7e-7 of the peak (r = 8 and 32); up to 2.4e-7 of the peak on the odd sizes.
constexpr double kFastMeanRelError = 2e-5;
constexpr double kFastP99RelError = 2e-4;
constexpr double kFastPeakRelError = 2e-6;
// The error bound of fft and fast against direct at each pixel, relative to the largest input
// M(x) within the kernel's reach of it (the (2K + 1)^2 square), from 1e-30 to FLT_MAX
// (BloomBound.LocalErrorAcrossTheDynamicRange prints the measured values)
constexpr double kFftLocalBound = 1e-9;
constexpr double kFastLocalBound = 1e-4;  // measured <= 1e-5 (bands of 2^12); fft: <= 1e-11 (bands of 2^24)

// Random HDR frame: log-uniform background 0.01..1 and a few spots up to 1e4
Image random_hdr(int w, int h, unsigned seed)
{
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0, 1);
    Image img = Image::make(w, h);
    for (size_t i = 0; i < img.pixel_count(); ++i)
        for (int c = 0; c < 3; ++c)
            img.pixel(i)[c] = float(std::pow(10.0, -2.0 + 2.0 * u(rng)));
    for (int s = 0; s < 5; ++s) {
        const size_t i = size_t(u(rng) * double(img.pixel_count() - 1));
        for (int c = 0; c < 3; ++c)
            img.pixel(i)[c] = float(std::pow(10.0, 2.0 + 2.0 * u(rng)));
    }
    return img;
}

// R, G and B of `img` as planes in double, the input of bloom_planes
std::vector<std::vector<double>> rgb_planes(const Image& img)
{
    std::vector<std::vector<double>> planes(3, std::vector<double>(img.pixel_count()));
    for (size_t i = 0; i < img.pixel_count(); ++i)
        for (int c = 0; c < 3; ++c)
            planes[size_t(c)][i] = img.pixel(i)[c];
    return planes;
}

Image run_bloom(const Image& in, double r, BloomMethod m, double mix = 1.0)
{
    BloomOptions o;
    o.radius = r;
    o.method = m;
    o.mix = mix;
    Image out;
    bloom(out, in, o);
    return out;
}

double max_rel(const Image& a, const Image& b)
{
    double worst = 0;
    for (size_t i = 0; i < a.pixel_count(); ++i)
        for (int c = 0; c < 3; ++c) {
            const double x = a.pixel(i)[c], y = b.pixel(i)[c];
            worst = std::max(worst, std::fabs(x - y) / std::max(std::fabs(x), 1e-30));
        }
    return worst;
}

double total(const Image& img, int c)
{
    double s = 0;
    for (size_t i = 0; i < img.pixel_count(); ++i)
        s += img.pixel(i)[c];
    return s;
}
}  // namespace

TEST(BloomKernel, MatchesTheFormulaAtSampledPoints)
{
    EXPECT_EQ(bloom_kernel(0, 8), 1.0);
    EXPECT_DOUBLE_EQ(bloom_kernel(2, 8), 0.31640625);   // (1 - 2/8)^4 = 0.75^4
    EXPECT_DOUBLE_EQ(bloom_kernel(4, 8), 0.0625);       // 0.5^4
    EXPECT_DOUBLE_EQ(bloom_kernel(std::sqrt(2.0), 32), std::pow(1 - std::sqrt(2.0) / 32, 4));
    EXPECT_EQ(bloom_kernel(8, 8), 0.0);                 // d < r only
    EXPECT_EQ(bloom_kernel(9, 8), 0.0);
    EXPECT_EQ(bloom_kernel(0.5, 0), 0.0);
}

TEST(BloomFft, EqualsDirectOnRandomHdr)
{
    const Image img = random_hdr(97, 61, 1);
    for (double r : { 1.5, 8.0, 32.0, 150.0 }) {  // 150 > the image
        const Image d = run_bloom(img, r, BloomMethod::Direct), f = run_bloom(img, r, BloomMethod::FFT);
        const double e = max_rel(d, f);
        EXPECT_LE(e, kFftRelTolerance) << "r = " << r;
        std::printf("[ bloom ] r = %g: fft vs direct max relative %.2e\n", r, e);
    }
}

// r <= 1: only the centre pixel has d < r, so every method gives back the input's pixels,
// checked against values known independently of the code under test (set by a formula here)
TEST(Bloom, RadiusAtMostOneGivesBackTheInputPixels)
{
    const int w = 7, h = 5;
    auto expected = [](size_t i, int c) { return 0.25f * float(1 + 3 * i + size_t(c)); };  // exact in float
    Image img = Image::make(w, h);
    for (size_t i = 0; i < img.pixel_count(); ++i)
        for (int c = 0; c < 3; ++c)
            img.pixel(i)[c] = expected(i, c);
    img.pixel(17)[0] = 1.0e4f;  // one bright pixel that a non-identity would spread
    for (double r : { 0.0, 0.5, 1.0 })
        for (BloomMethod m : { BloomMethod::Direct, BloomMethod::FFT, BloomMethod::Fast }) {
            const std::string what = std::string(bloom_method_name(m)) + " r = " + fmt_num(r);
            BloomOptions o;
            o.radius = r;
            o.method = m;
            Image out;
            BloomReport rep;
            EXPECT_FALSE(bloom(out, img, o, nullptr, &rep)) << what;
            EXPECT_EQ(rep.reason, "bloom skipped: radius <= 1 px is the identity") << what;
            std::vector<std::vector<double>> planes = rgb_planes(img);
            bloom_planes(planes, w, h, r, m);
            for (size_t i = 0; i < img.pixel_count(); ++i)
                for (int c = 0; c < 3; ++c) {
                    const float want = i == 17 && c == 0 ? 1.0e4f : expected(i, c);
                    ASSERT_EQ(out.pixel(i)[c], want) << what << " pixel " << i << " channel " << c;
                    ASSERT_EQ(planes[size_t(c)][i], double(want)) << what << " (planes) pixel " << i << " channel " << c;
                }
        }
    // Just above 1 it is not: in a 3x1 frame (16, 4, 1) at r = 1.5 the neighbours at d = 1 weigh
    // f(1) = (1 - 1/1.5)^4 = 1/81, so out = (16 + 4/81) / (1 + 1/81) = 1300/82,
    // (16/81 + 4 + 1/81) / (1 + 2/81) = 341/83 and (4/81 + 1) / (1 + 1/81) = 85/82
    Image row = Image::make(3, 1);
    const float v[3] = { 16.0f, 4.0f, 1.0f };
    for (int i = 0; i < 3; ++i)
        row.pixel(size_t(i))[0] = row.pixel(size_t(i))[1] = row.pixel(size_t(i))[2] = v[i];
    const double want[3] = { 1300.0 / 82, 341.0 / 83, 85.0 / 82 };
    for (BloomMethod m : { BloomMethod::Direct, BloomMethod::FFT, BloomMethod::Fast }) {
        const Image out = run_bloom(row, 1.5, m);
        for (int i = 0; i < 3; ++i)
            EXPECT_NEAR(out.pixel(size_t(i))[1], want[i], 1e-5 * want[i]) << bloom_method_name(m) << " pixel " << i;
    }
}

// The same in double, before the float output rounds the difference away: odd and even
// frame sizes (the fft pairs rows, and the last row of an odd frame has no partner)
TEST(BloomFft, EqualsDirectInDoubleForOddAndEvenSizes)
{
    for (auto [w, h] : { std::pair{ 97, 61 }, std::pair{ 64, 50 }, std::pair{ 33, 1 }, std::pair{ 1, 40 } }) {
        const Image img = random_hdr(w, h, unsigned(w * 131 + h));
        const std::vector<std::vector<double>> planes = rgb_planes(img);
        for (double r : { 2.0, 8.0, 32.0, 150.0 }) {
            auto d = planes, f = planes;
            bloom_planes(d, w, h, r, BloomMethod::Direct);
            bloom_planes(f, w, h, r, BloomMethod::FFT);
            double worst = 0;
            for (int c = 0; c < 3; ++c)
                for (size_t i = 0; i < d[size_t(c)].size(); ++i)
                    worst = std::max(worst, std::fabs(f[size_t(c)][i] - d[size_t(c)][i]) / std::fabs(d[size_t(c)][i]));
            EXPECT_LE(worst, kFftRelTolerance) << w << "x" << h << " r = " << r;
            std::printf("[ bloom ] %dx%d r = %g: fft vs direct in double, max relative %.2e\n", w, h, r, worst);
        }
    }
}

// fast against direct, relative to the frame's brightest bloomed value, on the same odd and
// even sizes (and a frame wider than tall by far, and one pixel wide)
TEST(BloomFast, EqualsDirectRelativeToThePeakForOddAndEvenSizes)
{
    for (auto [w, h] : { std::pair{ 97, 61 }, std::pair{ 64, 50 }, std::pair{ 33, 1 }, std::pair{ 1, 40 },
                         std::pair{ 203, 37 } }) {
        const Image img = random_hdr(w, h, unsigned(w * 7 + h));
        const std::vector<std::vector<double>> planes = rgb_planes(img);
        for (double r : { 8.0, 32.0 }) {
            auto d = planes, f = planes;
            bloom_planes(d, w, h, r, BloomMethod::Direct);
            bloom_planes(f, w, h, r, BloomMethod::Fast);
            double peak = 0, worst_abs = 0;
            for (int c = 0; c < 3; ++c)
                for (size_t i = 0; i < d[size_t(c)].size(); ++i) {
                    peak = std::max(peak, d[size_t(c)][i]);
                    worst_abs = std::max(worst_abs, std::fabs(f[size_t(c)][i] - d[size_t(c)][i]));
                }
            EXPECT_LE(worst_abs / peak, kFastPeakRelError) << w << "x" << h << " r = " << r;
            std::printf("[ bloom ] %dx%d r = %g: fast vs direct, worst / peak %.2e\n", w, h, r, worst_abs / peak);
        }
    }
}

// The transforms run on bands of rows and columns, each computed alone, so the result does not
// depend on how many threads share the bands: the same bits on 1, 2 and 3 threads
TEST(BloomFft, SameBitsOnAnyThreadCount)
{
    const int w = 203, h = 137;
    const std::vector<std::vector<double>> planes = rgb_planes(random_hdr(w, h, 11));
    for (BloomMethod m : { BloomMethod::FFT, BloomMethod::Fast }) {
        auto one = planes;
        bloom_planes(one, w, h, 32, m, 1);
        for (int n : { 2, 3 }) {
            auto many = planes;
            bloom_planes(many, w, h, 32, m, n);
            EXPECT_TRUE(many == one) << bloom_method_name(m) << " on " << n << " threads";
        }
    }
}

// fast transforms in float: each plane is scaled by a power of two to at most 1 first, so
// values near the float maximum (and tiny ones beside them) neither overflow nor smear
TEST(BloomFast, HugeValuesDoNotOverflowTheFloatTransforms)
{
    Image img = random_hdr(64, 48, 3);
    for (size_t i : { size_t(100), size_t(1500), size_t(3000) })
        for (int c = 0; c < 3; ++c)
            img.pixel(i)[c] = 3.0e38f;  // FLT_MAX is 3.4e38
    img.pixel(700)[1] = 1e-30f;
    const Image d = run_bloom(img, 8, BloomMethod::Direct), f = run_bloom(img, 8, BloomMethod::Fast);
    double peak = 0, worst_abs = 0;
    for (size_t i = 0; i < d.pixel_count(); ++i)
        for (int c = 0; c < 3; ++c) {
            ASSERT_TRUE(std::isfinite(f.pixel(i)[c])) << "pixel " << i;
            peak = std::max(peak, double(d.pixel(i)[c]));
            worst_abs = std::max(worst_abs, std::fabs(double(f.pixel(i)[c]) - d.pixel(i)[c]));
        }
    EXPECT_GT(peak, 1e37);
    EXPECT_LE(worst_abs / peak, kFastPeakRelError);
}

TEST(Bloom, EnergyIsConservedAwayFromBorders)
{
    Image img = Image::make(80, 80);
    for (size_t i = 0; i < img.pixel_count(); ++i)
        img.pixel(i)[0] = img.pixel(i)[1] = img.pixel(i)[2] = 0.0f;
    img.pixel(40 * 80 + 40)[0] = 1000.0f;
    img.pixel(38 * 80 + 43)[1] = 50.0f;
    for (BloomMethod m : { BloomMethod::Direct, BloomMethod::FFT, BloomMethod::Fast }) {
        const Image out = run_bloom(img, 8, m);
        EXPECT_NEAR(total(out, 0), 1000.0, 1000.0 * 1e-6) << bloom_method_name(m);
        EXPECT_NEAR(total(out, 1), 50.0, 50.0 * 1e-6) << bloom_method_name(m);
        EXPECT_LT(out.pixel(40 * 80 + 40)[0], 1000.0f);  // it spread
    }
}

TEST(Bloom, BorderNormalizationByHand)
{
    // 3x1 image (a, b, c), r = 2: offsets with d < 2 along the row are -1, 0, 1 with
    // f(1) = (1 - 1/2)^4 = 1/16 and f(0) = 1. Pixel 0 has neighbours {0, 1} only:
    //   out0 = (a + b/16) / (1 + 1/16);  out1 = (a/16 + b + c/16) / (1 + 2/16)
    Image img = Image::make(3, 1);
    const float v[3] = { 16.0f, 4.0f, 1.0f };
    for (int i = 0; i < 3; ++i)
        img.pixel(i)[0] = img.pixel(i)[1] = img.pixel(i)[2] = v[i];
    for (BloomMethod m : { BloomMethod::Direct, BloomMethod::FFT }) {
        const Image out = run_bloom(img, 2, m);
        EXPECT_NEAR(out.pixel(0)[0], (16 + 4.0 / 16) / (1 + 1.0 / 16), 1e-5) << bloom_method_name(m);
        EXPECT_NEAR(out.pixel(1)[1], (1.0 + 4 + 1.0 / 16) / (1 + 2.0 / 16), 1e-5) << bloom_method_name(m);
        EXPECT_NEAR(out.pixel(2)[2], (1 + 4.0 / 16) / (1 + 1.0 / 16), 1e-5) << bloom_method_name(m);
    }
    // A constant frame stays constant, borders included, for every method
    Image flat = Image::make(40, 30);
    for (size_t i = 0; i < flat.pixel_count(); ++i)
        flat.pixel(i)[0] = flat.pixel(i)[1] = flat.pixel(i)[2] = 2.5f;
    for (BloomMethod m : { BloomMethod::Direct, BloomMethod::FFT, BloomMethod::Fast })
        for (size_t i = 0; i < flat.pixel_count(); i += 7)
            ASSERT_NEAR(run_bloom(flat, 12, m).pixel(i)[1], 2.5, 1e-5) << bloom_method_name(m);
}

TEST(Bloom, MixIsALinearBlend)
{
    const Image img = random_hdr(40, 30, 2);
    const Image full = run_bloom(img, 8, BloomMethod::Direct), half = run_bloom(img, 8, BloomMethod::Direct, 0.25);
    for (size_t i = 0; i < img.pixel_count(); i += 11)
        ASSERT_NEAR(half.pixel(i)[0], 0.75 * img.pixel(i)[0] + 0.25 * full.pixel(i)[0],
                    1e-5 * std::fabs(full.pixel(i)[0]) + 1e-6);
}

TEST(Bloom, ThresholdSkipsFramesWithNothingAboveWhite)
{
    const Image img = make_scene("overcast", 64, 48);
    ToneSetup t;  // linear, scale 1: display white is scene luminance 1 / scale
    t.scale = 1.0;
    BloomOptions o;
    o.radius = 8;
    o.threshold = 1.0;
    BloomReport rep;
    Image out;
    EXPECT_FALSE(bloom(out, img, o, display_to_scene(t), &rep));
    EXPECT_TRUE(rep.skipped);
    EXPECT_EQ(rep.reason, "bloom skipped: no pixel above 1 x display white (scene luminance 1)");
    EXPECT_EQ(out.rgba, img.rgba);
    // Reinhard eq. 3 never reaches white: always skipped at threshold 1
    t.op = &reinhard_operator();
    EXPECT_FALSE(bloom(out, make_scene("lights", 64, 48), o, display_to_scene(t), &rep));
    // Lights scene through a linear scale: bulbs are above white, so only they bloom
    t.op = nullptr;  // the identity curve
    const Image lights = make_scene("lights", 320, 240);
    EXPECT_TRUE(bloom(out, lights, o, display_to_scene(t), &rep));
    EXPECT_GT(rep.bright_pixels, 0u);
    EXPECT_LT(rep.bright_pixels, lights.pixel_count() / 50);
    EXPECT_NEAR(rep.scene_threshold, 1.0, 1e-12);
    // Energy below the threshold is untouched far from the lights
    EXPECT_EQ(out.pixel(0)[0], lights.pixel(0)[0]);
}

TEST(Bloom, NaNAndInfDoNotSmearAndAlphaIsUntouched)
{
    Image img = random_hdr(50, 40, 3);
    img.has_alpha = true;
    for (size_t i = 0; i < img.pixel_count(); ++i)
        img.pixel(i)[3] = float(i % 7) / 7.0f;
    const size_t nan_px = 20 * 50 + 25, inf_px = 10 * 50 + 10;
    img.pixel(nan_px)[1] = std::numeric_limits<float>::quiet_NaN();
    img.pixel(inf_px)[0] = std::numeric_limits<float>::infinity();
    Image clean = img;
    for (int c = 0; c < 3; ++c)
        clean.pixel(nan_px)[c] = clean.pixel(inf_px)[c] = 0.0f;
    for (BloomMethod m : { BloomMethod::Direct, BloomMethod::FFT, BloomMethod::Fast }) {
        const Image out = run_bloom(img, 16, m), ref = run_bloom(clean, 16, m);
        for (size_t i = 0; i < out.pixel_count(); ++i) {
            ASSERT_EQ(out.pixel(i)[3], img.pixel(i)[3]);
            if (i == nan_px || i == inf_px)
                continue;
            for (int c = 0; c < 3; ++c) {
                ASSERT_TRUE(std::isfinite(out.pixel(i)[c])) << bloom_method_name(m) << " pixel " << i;
                ASSERT_NEAR(out.pixel(i)[c], ref.pixel(i)[c], 1e-4 * std::fabs(ref.pixel(i)[c]));
            }
        }
        EXPECT_TRUE(std::isnan(out.pixel(nan_px)[1]));  // passes through for the tone mapper's policy
        EXPECT_TRUE(std::isinf(out.pixel(inf_px)[0]));
    }
}

TEST(BloomFast, ErrorIsMeasuredAndBounded)
{
    std::vector<double> rel;
    double peak_rel = 0;
    for (double r : { 8.0, 32.0 }) {
        const Image img = random_hdr(160, 120, unsigned(r));
        const Image d = run_bloom(img, r, BloomMethod::Direct), f = run_bloom(img, r, BloomMethod::Fast);
        double peak = 0, worst_abs = 0;
        for (size_t i = 0; i < d.pixel_count(); ++i)
            for (int c = 0; c < 3; ++c) {
                const double e = std::fabs(f.pixel(i)[c] - d.pixel(i)[c]);
                rel.push_back(e / d.pixel(i)[c]);
                peak = std::max(peak, double(d.pixel(i)[c]));
                worst_abs = std::max(worst_abs, e);
            }
        peak_rel = std::max(peak_rel, worst_abs / peak);
        std::printf("[ bloom ] fast r = %g: worst/peak %.2e\n", r, worst_abs / peak);
    }
    double mean = 0;
    for (double e : rel)
        mean += e;
    mean /= double(rel.size());
    std::sort(rel.begin(), rel.end());
    const double p99 = rel[size_t(0.99 * double(rel.size() - 1))];
    std::printf("[ bloom ] fast vs direct: mean relative %.2e, p99 relative %.2e, max %.2e, worst/peak %.2e\n",
                mean, p99, rel.back(), peak_rel);
    EXPECT_LE(mean, kFastMeanRelError);
    EXPECT_LE(p99, kFastP99RelError);
    EXPECT_LE(peak_rel, kFastPeakRelError);
}

TEST(Bloom, ValidationMessages)
{
    BloomOptions o;
    o.radius = -1;
    try {
        validate(o);
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()), "--radius: -1 is out of range; expected 0 <= radius <= 4096 pixels");
    }
    o.radius = 8;
    o.mix = std::nan("");
    try {
        validate(o);
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()), "--mix: nan is out of range; expected 0 <= mix <= 1");
    }
}

namespace {

// The kernel's reach: the largest integer offset d < r
int kernel_rows_K(double r)
{
    int K = int(std::ceil(r)) - 1;
    while (K > 0 && !(double(K) < r))
        --K;
    return std::max(K, 0);
}

// M(x): the largest |input| within the (2K + 1)^2 square around each pixel
std::vector<double> local_max(const std::vector<double>& p, int w, int h, int K)
{
    std::vector<double> m(p.size(), 0.0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int yy = std::max(0, y - K); yy <= std::min(h - 1, y + K); ++yy)
                for (int xx = std::max(0, x - K); xx <= std::min(w - 1, x + K); ++xx)
                    m[size_t(y) * w + x] = std::max(m[size_t(y) * w + x], std::fabs(p[size_t(yy) * w + xx]));
    return m;
}

// Frames across the dynamic range, one plane each (w x h)
std::vector<std::pair<std::string, std::vector<double>>> range_frames(int w, int h)
{
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0, 1);
    std::vector<std::pair<std::string, std::vector<double>>> f;
    std::vector<double> p(size_t(w) * h);
    for (double& v : p)
        v = 0.01 + 1.99 * u(rng);
    p[size_t(h / 2) * w + w / 2] = 3e38;
    f.push_back({ "3e38 among 0.01..2", p });
    std::fill(p.begin(), p.end(), 1e-3);
    for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
            p[size_t(h / 3 + dy) * w + w / 3 + dx] = 1e8;
    f.push_back({ "1e8 sun on 1e-3", p });
    std::fill(p.begin(), p.end(), double(std::numeric_limits<float>::max()));
    f.push_back({ "all FLT_MAX", p });
    for (double& v : p)
        v = std::pow(10.0, -30.0 + 60.0 * u(rng));
    f.push_back({ "log-uniform 1e-30..1e30", p });
    for (double& v : p)
        v = u(rng) < 0.7 ? 0.0 : std::pow(10.0, -38.0 + 76.0 * u(rng));
    f.push_back({ "sparse 1e-38..1e38 with zeros", p });
    f.push_back({ "random HDR", rgb_planes(random_hdr(w, h, 5))[0] });
    return f;
}

}  // namespace

// fft and fast against direct across the dynamic range (up to FLT_MAX): within the stated
// bound of each pixel's neighbourhood maximum, never negative for non-negative input, finite
TEST(BloomBound, LocalErrorAcrossTheDynamicRange)
{
    const int w = 61, h = 47;
    for (double r : { 8.0, 20.0 }) {
        const int K = kernel_rows_K(r);
        for (const auto& [name, plane] : range_frames(w, h)) {
            const std::vector<double> M = local_max(plane, w, h, K);
            std::vector<std::vector<double>> d = { plane };
            bloom_planes(d, w, h, r, BloomMethod::Direct);
            for (BloomMethod m : { BloomMethod::FFT, BloomMethod::Fast }) {
                std::vector<std::vector<double>> f = { plane };
                bloom_planes(f, w, h, r, m);
                double worst = 0;
                for (size_t i = 0; i < plane.size(); ++i) {
                    ASSERT_TRUE(std::isfinite(f[0][i])) << name << " " << bloom_method_name(m) << " pixel " << i;
                    ASSERT_GE(f[0][i], 0.0) << name << " " << bloom_method_name(m) << " pixel " << i;
                    worst = std::max(worst, std::fabs(f[0][i] - d[0][i]) / M[i]);
                }
                std::printf("[ bloom ] %-30s r = %2g %-4s |err| / M(x) <= %.2e\n", name.c_str(), r, bloom_method_name(m), worst);
                EXPECT_LE(worst, m == BloomMethod::FFT ? kFftLocalBound : kFastLocalBound) << name << " r = " << r;
            }
        }
    }
}

// Through bloom(): an all-FLT_MAX frame stays FLT_MAX (a weighted mean of FLT_MAX), not Inf
TEST(BloomBound, FltMaxFrameStaysFinite)
{
    Image img = Image::make(24, 16);
    for (size_t i = 0; i < img.pixel_count(); ++i)
        for (int c = 0; c < 3; ++c)
            img.pixel(i)[c] = std::numeric_limits<float>::max();
    for (BloomMethod m : { BloomMethod::Direct, BloomMethod::FFT, BloomMethod::Fast }) {
        const Image b = run_bloom(img, 8, m);
        for (size_t i = 0; i < b.pixel_count(); ++i)
            for (int c = 0; c < 3; ++c)
                ASSERT_FLOAT_EQ(b.pixel(i)[c], std::numeric_limits<float>::max()) << bloom_method_name(m) << " " << i;
    }
}

// A few very bright pixels (a 3e38 speck, a 1e8 sun) among ordinary ones: their band is
// scattered directly, so every pixel keeps the error of its own neighbourhood's band, relative
// to its own value: nothing leaks into the corners of the kernel's square outside its disc
// (the transforms' residue there was 1e20 where direct gives 0.86, and 68x at r = 32 in float)
TEST(BloomBound, SparseBrightPixelsLeaveEachPixelItsOwnError)
{
    const int w = 200, h = 150;  // large enough that the background's band is transformed
    std::vector<std::pair<std::string, std::vector<double>>> frames = range_frames(w, h);
    frames.resize(2);  // "3e38 among 0.01..2", "1e8 sun on 1e-3"
    for (double r : { 8.0, 32.0 })
        for (const auto& [name, plane] : frames) {
            std::vector<std::vector<double>> d = { plane };
            bloom_planes(d, w, h, r, BloomMethod::Direct);
            for (BloomMethod m : { BloomMethod::FFT, BloomMethod::Fast }) {
                std::vector<std::vector<double>> f = { plane };
                bloom_planes(f, w, h, r, m);
                double worst = 0;
                for (size_t i = 0; i < plane.size(); ++i)
                    worst = std::max(worst, std::fabs(f[0][i] - d[0][i]) / d[0][i]);
                std::printf("[ bloom ] %-20s r = %2g %-4s |err| / direct <= %.2e\n", name.c_str(), r, bloom_method_name(m),
                            worst);
                EXPECT_LE(worst, m == BloomMethod::FFT ? 1e-12 : 1e-5) << name << " r = " << r;
            }
            // The corner of the square just outside the disc, beside the speck: direct's value
            if (name[0] == '3') {
                const int K = kernel_rows_K(r), x = w / 2 + K, y = h / 2 + K;
                ASSERT_GT(std::hypot(K, K), r);
                std::vector<std::vector<double>> f = { plane };
                bloom_planes(f, w, h, r, BloomMethod::FFT);
                EXPECT_NEAR(f[0][size_t(y) * w + x], d[0][size_t(y) * w + x], 1e-12 * d[0][size_t(y) * w + x]);
                EXPECT_LT(d[0][size_t(y) * w + x], 3.0);
            }
        }
}
