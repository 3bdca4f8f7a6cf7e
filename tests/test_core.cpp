// Hand-computed values for every formula, statistics with NaN/Inf/zeros, validation text,
// determinism, and the built-in scenes.
#include "core/encoding.h"
#include "operators/registry.h"
#include "core/color.h"
#include "core/stats.h"
#include "engine/calibration.h"
#include "engine/tonemap.h"
#include "operators/gamma/gamma.h"
#include "operators/night/night.h"
#include "operators/normalize/normalize.h"
#include "operators/operator.h"
#include "operators/reinhard/reinhard.h"
#include "operators/ward94/ward94.h"
#include "scenes/scenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

using namespace otm;

namespace {
constexpr double kExact = 1e-12;      // pure double formulas
constexpr double kFloatRel = 2e-7;    // one float rounding
// The engine's output (float) against a formula evaluated by hand: the float statistics path
// puts the log-average within kStatsFloatRel = 1e-6 relative, which moves the display value by
// less than 1e-6; float output rounding adds 3e-8 at most below 1.
constexpr double kEngineAbs = 1e-6;

// Rec.709 luminance weights (SMPTE RP 177: the Y row of RGB->XYZ from the BT.709 xy primaries
// and D65), evaluated independently of color.cpp at 40 digits (mpmath), rounded to double:
constexpr double kW709[3] = { 0.21263900587151036, 0.71516867876775593, 0.072192315360733715 };
// color.cpp derives them with a double 3x3 solve: a few ulps from the exact values
constexpr double kWeightsTol = 1e-14;
const float kNaN = std::numeric_limits<float>::quiet_NaN();
const float kInfF = std::numeric_limits<float>::infinity();

Image constant_image(int w, int h, float r, float g, float b)
{
    Image img = Image::make(w, h);
    for (size_t i = 0; i < img.pixel_count(); ++i) {
        img.pixel(i)[0] = r;
        img.pixel(i)[1] = g;
        img.pixel(i)[2] = b;
    }
    return img;
}
}  // namespace

// Colour

TEST(Color, Rec709LuminanceWeightsFromPrimaries)
{
    // SMPTE RP 177 from the BT.709 xy primaries and D65 (0.3127, 0.3290): 0.2126390, 0.7151687,
    // 0.0721923 (BT.709 rounds them to 0.2126, 0.7152, 0.0722; OCIO and the ACES configs agree)
    const Vec3 w = luminance_weights(rec709_chromaticities());
    EXPECT_NEAR(w[0], 0.2126390, 5e-7);
    EXPECT_NEAR(w[1], 0.7151687, 5e-7);
    EXPECT_NEAR(w[2], 0.0721923, 5e-7);
    EXPECT_NEAR(w[0] + w[1] + w[2], 1.0, kExact);
    // and to double precision against the 40-digit evaluation
    for (int i = 0; i < 3; ++i)
        EXPECT_NEAR(w[i], kW709[i], kWeightsTol) << i;
    // The lecture's 0.21/0.72/0.07 are these, rounded to two decimals
    EXPECT_NEAR(w[0], 0.21, 0.005);
    EXPECT_NEAR(w[1], 0.72, 0.005);
    EXPECT_NEAR(w[2], 0.07, 0.005);
}

TEST(Color, ACEScgLuminanceWeights)
{
    // ACES TB-2014-004 AP1 to XYZ, row Y: 0.2722287168, 0.6740817658, 0.0536895174
    const Vec3 w = luminance_weights(acescg_chromaticities());
    EXPECT_NEAR(w[0], 0.2722287168, 1e-6);
    EXPECT_NEAR(w[1], 0.6740817658, 1e-6);
    EXPECT_NEAR(w[2], 0.0536895174, 1e-6);
}

TEST(Color, AP1ToRec709MapsWhiteToWhite)
{
    const Mat3 m = rgb_to_rgb(acescg_chromaticities(), rec709_chromaticities());
    const Vec3 v = apply(m, { 1, 1, 1 });
    for (double c : v)
        EXPECT_NEAR(c, 1.0, 1e-6);
    // ACEScg -> lin sRGB (Bradford), OpenColorIO-Config-ACES: first row 1.70505, -0.62179, -0.08326
    EXPECT_NEAR(m[0], 1.70505, 1e-4);
    EXPECT_NEAR(m[1], -0.62179, 1e-4);
    EXPECT_NEAR(m[2], -0.08326, 1e-4);
}

// Gamma and sRGB

TEST(Gamma, HandValues)
{
    EXPECT_NEAR(gamma_encode(0.25, 2.0), 0.5, kExact);      // 0.25^(1/2)
    EXPECT_NEAR(gamma_encode(0.5, 2.2), 0.7297400528, 1e-9);  // exp(ln 0.5 / 2.2)
    EXPECT_EQ(gamma_encode(0.0, 2.2), 0.0);
    EXPECT_EQ(gamma_encode(-1.0, 2.2), 0.0);
    EXPECT_EQ(gamma_encode(std::nan(""), 2.2), 0.0);
    EXPECT_EQ(gamma_encode(INFINITY, 2.2), 1.0);
    EXPECT_EQ(gamma_encode(1.0, 1.7), 1.0);
}

TEST(Encoding, PqAndDeltaEItp)
{
    // SMPTE ST 2084 at 100 cd/m^2 (y = 0.01): 0.50807842151739486 (40-digit decimal arithmetic);
    // 10000 cd/m^2 is code 1, black is 0
    constexpr double kPqTol = 1e-14;  // two pow() calls in double: a few ulps
    EXPECT_NEAR(pq_encode(0.01), 0.50807842151739486, kPqTol);
    EXPECT_NEAR(pq_encode(1.0), 1.0, kPqTol);
    EXPECT_NEAR(pq_encode(0.0), std::pow(3424.0 / 4096, 2523.0 / 4096 * 128), 1e-18);  // c1^m2, 7.3e-7
    // Delta E ITP: zero for equal colours, symmetric, and white vs black is large
    const double white[3] = { 1, 1, 1 }, black[3] = { 0, 0, 0 }, grey[3] = { 0.18, 0.18, 0.18 };
    EXPECT_EQ(delta_e_itp(grey, grey), 0.0);
    EXPECT_EQ(delta_e_itp(white, grey), delta_e_itp(grey, white));
    // Neutral colours: each LMS row sums to 4096, so L = M = S = PQ(Y / 100) and I = PQ(Y / 100);
    // the Ct and Cp rows sum to 0 (6610 - 13613 + 7003, 17933 - 17390 - 543), so
    // dE = 720 |dI| = 720 (PQ(0.01) - PQ(0)) for white (Y = 1, 100 cd/m^2) against black
    EXPECT_NEAR(delta_e_itp(white, black), 720 * (0.50807842151739486 - pq_encode(0.0)), 1e-6);
}

TEST(Gamma, SRGBHandValues)
{
    // IEC 61966-2-1, evaluated by hand (mpmath, 40 digits):
    //   linear segment at the break: 12.92 * 0.0031308 = 0.040449936
    //   0.18: 1.055 * 0.18^(1/2.4) - 0.055 = 0.46135612950044165
    //   0.5:  1.055 * 0.5^(1/2.4) - 0.055 = 0.73535698305244949
    //   decode 0.5: ((0.5 + 0.055) / 1.055)^2.4 = 0.21404114048223244
    EXPECT_NEAR(srgb_encode(0.0031308), 0.040449936, kExact);
    EXPECT_NEAR(srgb_encode(0.18), 0.46135612950044165, kExact);
    EXPECT_NEAR(srgb_encode(0.5), 0.73535698305244949, kExact);
    EXPECT_NEAR(srgb_encode(1.0), 1.0, kExact);
    EXPECT_NEAR(srgb_decode(0.5), 0.21404114048223244, kExact);
    EXPECT_NEAR(srgb_decode(0.040449936), 0.0031308, kExact);  // the linear segment, inverted
    EXPECT_NEAR(srgb_decode(srgb_encode(0.37)), 0.37, 1e-12);
    EXPECT_EQ(srgb_encode(std::nan("")), 0.0);
}

// Normalize

TEST(Normalize, ScaleIsInverseMax)
{
    EXPECT_NEAR(normalize_scale(4.0), 0.25, kExact);
    EXPECT_EQ(normalize_scale(0.0), 1.0);  // all-black frame: no division by zero
    EXPECT_EQ(normalize_scale(INFINITY), 1.0);
}

TEST(Normalize, RobustMaxIgnoresOneHotPixel)
{
    // 1000 pixels at 0.5 and one firefly at 1e6: p99.9 stays at 0.5, the true max is 1e6
    Image img = constant_image(1001, 1, 0.5f, 0.5f, 0.5f);
    img.pixel(500)[0] = img.pixel(500)[1] = img.pixel(500)[2] = 1e6f;
    Params p;
    p.op = "normalize";
    ToneResult r = tonemap_image(img, p, Display::Linear, reference_calibration(), 1);
    EXPECT_NEAR(r.setup.scale, 1.0 / 0.5, 1e-6);
    EXPECT_NEAR(r.image.pixel(0)[1], 1.0, 1e-6);
    p.own<NormalizeOptions>().max_percentile = 100;
    r = tonemap_image(img, p, Display::Linear, reference_calibration(), 1);
    EXPECT_NEAR(r.setup.scale, 1e-6, 1e-12);
    EXPECT_NEAR(r.image.pixel(0)[1], 0.5e-6, 1e-9);
}

// Ward 1994

TEST(Ward94, ScaleFactorWorkedByHand)
{
    // Lwa = 18 cd/m^2, Ld_max = 100 cd/m^2, Lda = 50:
    //   50^0.4 = 4.7817625, 18^0.4 = 3.1776715
    //   (1.219 + 4.7817625) / (1.219 + 3.1776715) = 6.0007625 / 4.3966715 = 1.3648421
    //   1.3648421^2.5 = 2.1762363;  m = 2.1762363 / 100
    //   (40 digits, mpmath: m = 0.021762362724172903)
    EXPECT_NEAR(ward94_scale_factor(18.0, 100.0), 0.021762362724172903, kExact);
    // Blackwell: dL(La) = 0.0594 (1.219 + La^0.4)^2.5; at La = 1: 0.0594 * 2.219^2.5
    //   2.219^2.5 = 2.219^2 * 2.219^0.5 = 4.923961 * 1.4896308 = 7.3348841; * 0.0594 = 0.43569212
    //   (40 digits: 0.4356921152613148)
    EXPECT_NEAR(blackwell_threshold(1.0), 0.4356921152613148, kExact);
    // At the world and display adaptation levels above (40 digits):
    //   dL(18) = 0.0594 * 4.3966715^2.5 = 2.4076674216933273, dL(50) = 0.0594 * 6.0007625^2.5 = 5.2396531750064348
    EXPECT_NEAR(blackwell_threshold(18.0), 2.4076674216933273, kExact);
    EXPECT_NEAR(blackwell_threshold(50.0), 5.2396531750064348, kExact);
    // Ward's premise: dL(Lda) = m * Ld_max * dL(Lwa): 5.2396531750 = 0.0217623627 * 100 * 2.4076674217
    const double m = ward94_scale_factor(18.0, 100.0);
    EXPECT_NEAR(blackwell_threshold(50.0), m * 100.0 * blackwell_threshold(18.0), 1e-12);
}

TEST(Ward94, UsesAbsoluteLuminanceFromCalibration)
{
    // Constant 0.5 at 200 cd/m^2 per unit: Lwa = (0.5 + delta) * 200
    Image img = constant_image(4, 4, 0.5f, 0.5f, 0.5f);
    img.white_luminance = 200.0;
    const Calibration cal = resolve_calibration(img, std::nullopt);
    EXPECT_EQ(cal.nits_per_unit, 200.0);
    Params p;
    p.op = "ward94";
    ToneResult r = tonemap_image(img, p, Display::Linear, cal, 1);
    // By hand (mpmath, 40 digits): Lwa = 0.50001 * 200 = 100.002 cd/m^2, Lda = 50:
    //   m = (1/100) ((1.219 + 50^0.4) / (1.219 + 100.002^0.4))^2.5 = 0.005671880703633837
    //   s = m * 200 = 1.1343761407267674; pixel 0.5 * s = 0.5671880703633837
    // m varies as Lwa^-0.84 here, so the float log-average's kStatsFloatRel bounds s too
    constexpr double kScale = 1.1343761407267674;
    EXPECT_NEAR(r.setup.scale, kScale, kScale * kStatsFloatRel);
    EXPECT_NEAR(r.image.pixel(3)[0], 0.5671880703633837, kEngineAbs);
    // --nits-per-unit overrides the attribute; Radiance files default to 179
    EXPECT_EQ(resolve_calibration(img, 42.0).nits_per_unit, 42.0);
    Image hdr = img;
    hdr.white_luminance.reset();
    hdr.source_format = "hdr";
    EXPECT_EQ(resolve_calibration(hdr, std::nullopt).nits_per_unit, 179.0);
    hdr.source_format = "openexr";
    EXPECT_EQ(resolve_calibration(hdr, std::nullopt).nits_per_unit, 100.0);
}

// Reinhard 2002

TEST(Reinhard, CurveHandValues)
{
    EXPECT_NEAR(reinhard_curve(1.0, kInf), 0.5, kExact);            // 1/(1+1)
    EXPECT_NEAR(reinhard_curve(0.18, kInf), 0.15254237288135593, kExact);  // 0.18 / 1.18 = 9/59
    EXPECT_NEAR(reinhard_curve(3.0, kInf), 0.75, kExact);
    // eq. 4: L = Lwhite maps to exactly 1
    EXPECT_NEAR(reinhard_curve(4.0, 4.0), 1.0, kExact);
    // eq. 4 at L = 1, Lwhite = 2: 1 * (1 + 1/4) / 2 = 0.625
    EXPECT_NEAR(reinhard_curve(1.0, 2.0), 0.625, kExact);
    EXPECT_EQ(reinhard_curve(0.0, kInf), 0.0);
    EXPECT_EQ(reinhard_curve(-5.0, kInf), 0.0);
    EXPECT_EQ(reinhard_curve(std::nan(""), kInf), 0.0);
    EXPECT_EQ(reinhard_curve(INFINITY, kInf), 1.0);
    EXPECT_NEAR(reinhard_curve(1e30, kInf), 1.0, 1e-15);
}

TEST(Reinhard, ConstantImageMapsToTheKey)
{
    // L~w = exp(log(delta + 0.5)) = 0.5 + delta = 0.50001 (eq. 1); s = a / L~w (eq. 2);
    // L = s * 0.5; Ld = L / (1 + L) (eq. 3). By hand (mpmath, 40 digits):
    //   a = 0.18: s = 0.35999280014399712, L = 0.17999640007199856, Ld = 0.15253978746122947
    //   a = 0.5:  s = 0.999980000399992,   L = 0.499990000199996,   Ld = 0.33332888894814736
    // "Maps to the key": L = a (1 - 2e-5), delta / 0.5 = 2e-5 being the pull of delta on L~w
    constexpr double kDeltaPull = kDefaultDelta / 0.5;
    struct Case {
        double key, scale, Ld;
    };
    for (const Case& k : { Case{ 0.18, 0.35999280014399712, 0.15253978746122947 },
                           Case{ 0.5, 0.999980000399992, 0.33332888894814736 } }) {
        Image img = constant_image(8, 8, 0.5f, 0.5f, 0.5f);
        Params p;
        p.own<ReinhardOptions>().key = k.key;
        ToneResult r = tonemap_image(img, p, Display::Linear, reference_calibration(), 1);
        EXPECT_NEAR(r.stats.log_average, 0.50001, 0.50001 * kStatsFloatRel);
        EXPECT_NEAR(r.setup.scale, k.scale, k.scale * kStatsFloatRel);
        // "maps to the key": within the pull of delta, plus the float log-average's error
        EXPECT_NEAR(r.setup.scale * 0.5, k.key, k.key * (kDeltaPull + kStatsFloatRel));
        EXPECT_LT(r.setup.scale * 0.5, k.key);                                // delta only lowers it
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(r.image.pixel(10)[c], k.Ld, kFloatRel);
    }
}

TEST(Reinhard, AutomaticKeyAndWhiteWorkedByHand)
{
    // L~w = 0.05, Lmin = 0.001, Lmax = 10:
    //   log2: -4.3219281, -9.9657843, 3.3219281
    //   (2(-4.3219281) + 9.9657843 - 3.3219281) / (3.3219281 + 9.9657843) = -2 / 13.2877124 = -0.1505150
    //   a = 0.18 * 4^-0.1505150 = 0.18 * 0.8116727 = 0.1461011
    //   (40 digits, mpmath: 0.14610108689674436)
    EXPECT_NEAR(reinhard_auto_key(0.05, 0.001, 10.0), 0.14610108689674436, kExact);
    // Lwhite = 1.5 * 2^(13.2877124 - 5) = 1.5 * 312.5 = 468.75
    EXPECT_NEAR(reinhard_auto_white(0.001, 10.0), 468.75, 1e-9);
    // A scene whose log-average is the geometric mean of Lmin and Lmax has key 0.18
    EXPECT_NEAR(reinhard_auto_key(0.1, 0.001, 10.0), 0.18, 1e-12);
    // No range: the defaults
    EXPECT_EQ(reinhard_auto_key(0.1, 0.5, 0.5), 0.18);
    EXPECT_TRUE(std::isinf(reinhard_auto_white(0.5, 0.5)));
}

TEST(Reinhard, WhiteMaxIsMaxScaledLuminance)
{
    Image img = constant_image(2, 1, 0.1f, 0.1f, 0.1f);
    img.pixel(1)[0] = img.pixel(1)[1] = img.pixel(1)[2] = 10.0f;
    Params p;
    p.own<ReinhardOptions>().white_mode = WhiteMode::Max;
    ToneResult r = tonemap_image(img, p, Display::Linear, reference_calibration(), 1);
    // L~w = exp((log(0.1+d) + log(10+d))/2) = sqrt(0.10001000149 * 10.00001), s = 0.18 / L~w,
    // Lwhite = s * 10 (the pixels are floats: 0.1f = 0.10000000149). By hand (mpmath, 40 digits):
    //   L~w = 1.0000505062251487, s = 0.17999090933860823, Lwhite = 1.7999090933860823
    constexpr double kScale = 0.17999090933860823, kWhite = 1.7999090933860823;
    EXPECT_NEAR(r.stats.log_average, 1.0000505062251487, 1.0000505062251487 * kStatsFloatRel);
    EXPECT_NEAR(r.setup.scale, kScale, kScale * kStatsFloatRel);
    EXPECT_NEAR(r.setup.white, kWhite, kWhite * 2 * kStatsFloatRel);  // scale and max
    EXPECT_NEAR(r.image.pixel(1)[1], 1.0, kFloatRel);  // the brightest pixel reaches white
}

TEST(Reinhard, LuminanceRatioKeepsChromaticity)
{
    // One pixel (0.4, 0.2, 0.1): Y = w.c, Ld = f(s Y), Cd = c/Y * Ld
    Image img = constant_image(1, 1, 0.4f, 0.2f, 0.1f);
    Params p;
    p.gamut = GamutPolicy::None;
    ToneResult r = tonemap_image(img, p, Display::Linear, reference_calibration(), 1);
    // By hand (mpmath, 40 digits) with kW709 and the float inputs 0.4f, 0.2f, 0.1f:
    //   Y = 0.23530857314459963; one pixel: L~w = Y + 1e-5, L = 0.18 Y / (Y + 1e-5),
    //   Ld = L / (1 + L) = 0.15253687930583265;
    //   Cd = Cw / Y * Ld = 0.2592967685628245, 0.12964838428141225, 0.064824192140706125
    constexpr double kLd = 0.15253687930583265;
    EXPECT_NEAR(r.image.pixel(0)[0], 0.2592967685628245, kEngineAbs);
    EXPECT_NEAR(r.image.pixel(0)[1], 0.12964838428141225, kEngineAbs);
    EXPECT_NEAR(r.image.pixel(0)[2], 0.064824192140706125, kEngineAbs);
    // The chromaticity is the input's: R:G:B = 4:2:1
    EXPECT_NEAR(r.image.pixel(0)[0] / r.image.pixel(0)[2], 4.0, 4.0 * 2 * kFloatRel);
    EXPECT_NEAR(r.image.pixel(0)[1] / r.image.pixel(0)[2], 2.0, 2.0 * 2 * kFloatRel);
    // Saturation exponent 0 gives grey Ld
    p.own<ReinhardOptions>().saturation = 0.0;
    r = tonemap_image(img, p, Display::Linear, reference_calibration(), 1);
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(r.image.pixel(0)[c], kLd, kEngineAbs);
}

TEST(Reinhard, PerChannelVariant)
{
    Image img = constant_image(1, 1, 0.4f, 0.2f, 0.1f);
    Params p;
    p.own<ReinhardOptions>().per_channel = true;
    ToneResult r = tonemap_image(img, p, Display::Linear, reference_calibration(), 1);
    // The scale from the luminance, the curve per channel. By hand (mpmath, 40 digits):
    //   s = 0.18 / (Y + 1e-5), Y = 0.23530857314459963 (kW709, float inputs);
    //   s C / (1 + s C) = 0.23428457344700109, 0.1326853523075163, 0.071056772607380854
    const double expected[3] = { 0.23428457344700109, 0.1326853523075163, 0.071056772607380854 };
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(r.image.pixel(0)[c], expected[c], kEngineAbs) << c;
}

TEST(Gamut, PoliciesByHand)
{
    const Vec3 w = luminance_weights(rec709_chromaticities());
    double a[3] = { 2.0, 0.5, 0.25 };
    apply_gamut(GamutPolicy::Clip, w, a);
    EXPECT_EQ(a[0], 1.0);
    EXPECT_EQ(a[1], 0.5);
    double b[3] = { 2.0, 0.5, 0.25 };
    apply_gamut(GamutPolicy::Scale, w, b);
    EXPECT_NEAR(b[0], 1.0, kExact);
    EXPECT_NEAR(b[1], 0.25, kExact);
    EXPECT_NEAR(b[2], 0.125, kExact);
    double c[3] = { 2.0, 0.5, 0.25 };
    apply_gamut(GamutPolicy::Desaturate, w, c);
    // Blend toward grey Y until the largest channel is 1. By hand (mpmath, 40 digits, kW709):
    //   Y = 0.80091042996708211, k = (1 - Y) / (2 - Y) = 0.16603394359226426,
    //   C' = Y + k (C - Y) = 1, 0.75094908461160361, 0.70944059871353755
    constexpr double kY = 0.80091042996708211;
    EXPECT_NEAR(c[0], 1.0, kExact);
    EXPECT_NEAR(c[1], 0.75094908461160361, kExact);
    EXPECT_NEAR(c[2], 0.70944059871353755, kExact);
    EXPECT_NEAR(kW709[0] * c[0] + kW709[1] * c[1] + kW709[2] * c[2], kY, kExact);  // luminance kept
    double d[3] = { 3.0, std::nan(""), -1.0 };
    apply_gamut(GamutPolicy::None, w, d);
    EXPECT_EQ(d[0], 3.0);
    EXPECT_EQ(d[1], 0.0);
    EXPECT_EQ(d[2], 0.0);
}

// Validation messages name the parameter, its value and the range

TEST(Validate, ExactMessages)
{
    auto message = [](Params p) {
        try {
            validate(p);
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    Params p;
    p.own<ReinhardOptions>().key = 0;
    EXPECT_EQ(message(p), "--key: 0 is out of range; expected 0 < key <= 1, or auto");
    p = {};
    p.own<ReinhardOptions>().key = std::nan("");
    EXPECT_EQ(message(p), "--key: nan is out of range; expected 0 < key <= 1, or auto");
    p = {};
    p.own<ReinhardOptions>().white_mode = WhiteMode::Value;
    p.own<ReinhardOptions>().white = -1;
    EXPECT_EQ(message(p), "--white: -1 is out of range; expected white > 0, or max, auto, none");
    p = {};
    p.gamma = 0;
    EXPECT_EQ(message(p), "--gamma: 0 is out of range; expected 1 <= gamma <= 3");
    p = {};
    p.delta = INFINITY;
    EXPECT_EQ(message(p), "--delta: inf is out of range; expected 0 < delta <= 1");
    p = {};
    p.op = "ward94";
    p.own<Ward94Options>().ld_max = -3;
    EXPECT_EQ(message(p), "--ld-max: -3 is out of range; expected 0 < ld-max <= 10000 cd/m^2");
    p = {};
    p.op = "normalize";
    p.own<NormalizeOptions>().max_percentile = 0;
    EXPECT_EQ(message(p), "--max-percentile: 0 is out of range; expected 0 < percentile <= 100");
    p = {};
    EXPECT_EQ(message(p), "no error");
}

// Each operator reads its own options by flag; the shared ones are Params' fields

TEST(Params, EachOperatorReadsItsOwnOptions)
{
    auto message = [](const std::string& op, const OptionMap& v) {
        try {
            make_params(op, v);
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    ImageStats s = reference_stats();
    s.log_average = 0.25;
    s.max = 8;
    // Reinhard: eq. 2 s = a / L~w = 0.5 / 0.25 = 2; white max = s Lmax = 16
    Params p = make_params("reinhard", OptionMap({ { "--key", "0.5" }, { "--white", "max" } }));
    EXPECT_EQ(p.own<ReinhardOptions>().key, 0.5);
    ToneSetup t = resolve_setup(p, s, reference_calibration());
    EXPECT_DOUBLE_EQ(t.scale, 2.0);
    EXPECT_DOUBLE_EQ(t.white, 16.0);
    EXPECT_TRUE(t.white_from_frame);
    // Night composes Reinhard's curve options with its own: s = 0.3 / 0.25 = 1.2
    p = make_params("night", OptionMap({ { "--key", "0.3" }, { "--night-weight", "0.5" }, { "--seed", "7" } },
                                       { "--no-acuity" }));
    const NightOptions& n = p.own<NightOptions>();
    EXPECT_EQ(n.curve.key, 0.3);
    EXPECT_FALSE(n.curve.key_auto);  // --key replaces night's default auto key
    EXPECT_EQ(n.weight, 0.5);
    EXPECT_EQ(n.seed, 7u);
    EXPECT_FALSE(n.acuity);
    t = resolve_setup(p, s, reference_calibration());
    EXPECT_DOUBLE_EQ(t.scale, 0.3 / 0.25);
    EXPECT_EQ(t.viewer.photopic_weight, 0.5);
    EXPECT_FALSE(t.viewer.weight_from_frame);
    // The shared options, and the statistics each operator asks for
    p = make_params("normalize", OptionMap({ { "--delta", "0.01" }, { "--max-percentile", "99" } }));
    EXPECT_EQ(p.delta, 0.01);
    StatsOptions so = stats_options(p);
    EXPECT_EQ(so.delta, 0.01);
    EXPECT_TRUE(so.percentiles);
    EXPECT_EQ(so.robust_max_percentile, 99.0);
    so = stats_options(make_params("normalize", OptionMap({ { "--max-percentile", "100" } })));
    EXPECT_FALSE(so.percentiles);  // the true maximum needs no sort
    EXPECT_FALSE(stats_options(make_params("reinhard")).percentiles);
    EXPECT_TRUE(stats_options(make_params("reinhard", OptionMap({ { "--key", "auto" } }))).percentiles);
    // Ward 1994: Lwa = 0.25 * 100 = 25 cd/m^2, Ld_max 200
    p = make_params("ward94", OptionMap({ { "--ld-max", "200" }, { "--nits-per-unit", "100" } }));
    t = resolve_setup(p, s, reference_calibration());
    EXPECT_DOUBLE_EQ(t.scale, ward94_scale_factor(25.0, 200.0) * 100.0);
    // Errors name the option, and options of another operator are refused
    EXPECT_EQ(message("ward94", OptionMap({ { "--key", "0.5" } })),
              "--key: not an option of operator 'ward94'; it is reinhard's");
    EXPECT_EQ(message("night", OptionMap({}, { "--local" })),
              "--local: operator 'night' has no local variant; expected --operator ward94 or --operator reinhard or --operator fattal");
    EXPECT_EQ(message("reinhard", OptionMap({ { "--key", "x" } })), "--key: 'x' is not a number");
    EXPECT_EQ(message("reinhard", OptionMap({ { "--key", "0" } })), "--key: 0 is out of range; expected 0 < key <= 1, or auto");
    EXPECT_EQ(message("reinhard", OptionMap({ { "--scales", "2.5" } })), "--scales: '2.5' is not an integer");
    EXPECT_EQ(message("night", OptionMap({ { "--seed", "-1" } })),
              "--seed: '-1' is out of range; expected an integer 0 <= seed <= 4294967295");
    EXPECT_EQ(message("durand", OptionMap()), "operator: unknown operator 'durand'");
    // A Params whose op was changed by hand after its options were set is an internal error
    p = make_params("ward94", OptionMap({ { "--ld-max", "200" } }));
    p.op = "reinhard";
    EXPECT_THROW(validate(p), Error);
}

// Statistics

TEST(Stats, CountsNaNInfAndZerosWithoutSummingThem)
{
    // 8 pixels: 2, 4, 8 (grey), 0, -1, NaN, +Inf, -Inf
    Image img = Image::make(8, 1);
    const float v[8] = { 2, 4, 8, 0, -1, kNaN, kInfF, -kInfF };
    for (int i = 0; i < 8; ++i)
        img.pixel(i)[0] = img.pixel(i)[1] = img.pixel(i)[2] = v[i];
    img.pixel(5)[0] = 1.0f;  // NaN in two channels only
    const Vec3 w = luminance_weights(rec709_chromaticities());
    StatsOptions o;
    o.delta = 1e-5;
    const ImageStats s = compute_stats(img, w, o);
    EXPECT_EQ(s.pixel_count, 8u);
    EXPECT_EQ(s.nan_count, 1u);
    EXPECT_EQ(s.inf_count, 2u);
    EXPECT_EQ(s.finite_count, 5u);
    EXPECT_EQ(s.nonpositive_count, 2u);
    EXPECT_EQ(s.negative_channel_count, 1u);
    EXPECT_EQ(s.positive_count, 3u);
    // Grey Y = v (weights sum to 1 within 1e-7)
    EXPECT_NEAR(s.min, 2.0, 1e-6);
    EXPECT_NEAR(s.max, 8.0, 1e-6);
    // log-average over the 5 finite pixels, non-positive as 0 (eq. 1). By hand (mpmath, 40 digits):
    //   exp((ln 2.00001 + ln 4.00001 + ln 8.00001 + 2 ln 1e-5) / 5) = 0.022974007304342921
    constexpr double kLogAverage = 0.022974007304342921;
    EXPECT_NEAR(s.log_average, kLogAverage, kLogAverage * kStatsFloatRel);
    // Percentiles of {2, 4, 8}, linear interpolation: p50 = 4, p1 = 2 + 0.02*2, p99 = 4 + 0.98*4
    EXPECT_NEAR(s.p50, 4.0, 1e-6);
    EXPECT_NEAR(s.p1, 2.04, 1e-5);
    EXPECT_NEAR(s.p99, 7.92, 1e-5);
    EXPECT_NEAR(s.dynamic_range_stops(), 2.0, 1e-6);
    EXPECT_NEAR(s.dynamic_range_orders(), 0.60205999132796240, 1e-6);  // log10(8 / 2) = 2 log10 2
    EXPECT_TRUE(std::isfinite(s.log_average));
}

// Negative channels count as 0 in the statistics, as the engine takes them: [5, -1, 5] has
// Y = 5 (w_R + w_B) (Rec.709 weights from its primaries and D65 at x 0.3127, y 0.3290:
// 0.2126390 + 0.0721923), not
// 5 (w_R + w_B) - w_G
TEST(Stats, NegativeChannelsCountAsZero)
{
    const Vec3 w = luminance_weights(rec709_chromaticities());
    const double expected = 5.0 * (w[0] + w[2]);
    EXPECT_NEAR(expected, 5.0 * (0.2126390 + 0.0721923), 1e-6);
    for (bool precise : { false, true }) {
        Image img = Image::make(300, 1);  // more than one vector block
        for (size_t i = 0; i < img.pixel_count(); ++i) {
            img.pixel(i)[0] = 5.0f;
            img.pixel(i)[1] = -1.0f;
            img.pixel(i)[2] = 5.0f;
        }
        StatsOptions o;
        o.precise = precise;
        const ImageStats s = compute_stats(img, w, o);
        EXPECT_NEAR(s.max, expected, expected * kStatsFloatRel) << precise;
        EXPECT_NEAR(s.min, expected, expected * kStatsFloatRel) << precise;
        EXPECT_NEAR(s.p50, expected, expected * 1e-6) << precise;
        EXPECT_NEAR(s.log_average, expected + o.delta, expected * kStatsFloatRel) << precise;
        EXPECT_EQ(s.negative_channel_count, 300u) << precise;
        EXPECT_EQ(s.positive_count, 300u) << precise;
    }
}

TEST(Stats, AllBlackImageIsFinite)
{
    Image img = constant_image(16, 16, 0, 0, 0);
    const ImageStats s = compute_stats(img, luminance_weights(rec709_chromaticities()));
    EXPECT_NEAR(s.log_average, kDefaultDelta, kDefaultDelta * kStatsFloatRel);
    StatsOptions precise;
    precise.precise = true;
    EXPECT_NEAR(compute_stats(img, luminance_weights(rec709_chromaticities()), precise).log_average, kDefaultDelta, 1e-15);
    EXPECT_EQ(s.max, 0.0);
    EXPECT_EQ(s.positive_count, 0u);
    EXPECT_EQ(s.dynamic_range_stops(), 0.0);
    for (const std::string op : { "gamma", "normalize", "ward94", "reinhard" }) {
        Params p;
        p.op = op;
        ToneResult r = tonemap_image(img, p, Display::SRGB, reference_calibration(), 1);
        EXPECT_TRUE(std::isfinite(r.setup.scale));
        for (size_t i = 0; i < r.image.pixel_count(); ++i)
            for (int c = 0; c < 3; ++c)
                ASSERT_EQ(r.image.pixel(i)[c], 0.0f);
    }
}

// The float path (the default) against the double path and a long-double sum, on the extremes
TEST(Stats, FloatPathMatchesDoubleAcrossTheFloatRange)
{
    // 1e-30..1e30 log-uniform, plus zeros, negatives, denormals, NaN and Inf, over several blocks
    Image img = Image::make(1000, 7);
    uint64_t state = 12345;
    auto next = [&] {
        state = state * 6364136223846793005ull + 1442695040888963407ull;
        return double(state >> 11) / double(1ull << 53);
    };
    for (size_t i = 0; i < img.pixel_count(); ++i) {
        float* p = img.pixel(i);
        for (int c = 0; c < 3; ++c)
            p[c] = float(std::pow(10.0, -30.0 + 60.0 * next()));
        switch (i % 97) {
        case 0: p[0] = p[1] = p[2] = 0.0f; break;
        case 1: p[1] = -p[1]; break;
        case 2: p[0] = p[1] = p[2] = 1e-40f; break;  // denormal
        case 3: p[2] = kNaN; break;
        case 4: p[0] = kInfF; break;
        case 5: p[0] = p[1] = p[2] = 65504.0f * 2; break;  // beyond half
        default: break;
        }
    }
    const Vec3 w = luminance_weights(rec709_chromaticities());
    StatsOptions fast, precise;
    fast.percentiles = precise.percentiles = false;
    precise.precise = true;
    const ImageStats a = compute_stats(img, w, fast), b = compute_stats(img, w, precise);
    EXPECT_EQ(a.finite_count, b.finite_count);
    EXPECT_EQ(a.nan_count, b.nan_count);
    EXPECT_EQ(a.inf_count, b.inf_count);
    EXPECT_EQ(a.positive_count, b.positive_count);
    EXPECT_EQ(a.nonpositive_count, b.nonpositive_count);
    EXPECT_EQ(a.negative_channel_count, b.negative_channel_count);
    EXPECT_NEAR(a.log_average, b.log_average, b.log_average * kStatsFloatRel);
    EXPECT_NEAR(a.mean, b.mean, b.mean * kStatsFloatRel);
    EXPECT_NEAR(a.min, b.min, b.min * kStatsFloatRel);
    EXPECT_NEAR(a.max, b.max, b.max * kStatsFloatRel);
    // The double path against a long-double sum of the formula
    long double ls = 0;
    uint64_t finite = 0;
    for (size_t i = 0; i < img.pixel_count(); ++i) {
        const float* p = img.pixel(i);
        if (!(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2])))
            continue;
        ++finite;
        // Negative channels as 0 (stats.h)
        const long double Y = (long double)w[0] * std::max(p[0], 0.0f) + (long double)w[1] * std::max(p[1], 0.0f)
                              + (long double)w[2] * std::max(p[2], 0.0f);
        ls += std::log((long double)kDefaultDelta + (Y > 0 ? Y : 0));
    }
    EXPECT_EQ(b.finite_count, finite);
    const double ref = double(std::exp(ls / finite));
    EXPECT_NEAR(b.log_average, ref, ref * 1e-12);
    std::printf("log-average: float path %.3g relative from double, double %.3g from long double\n",
                std::fabs(a.log_average / b.log_average - 1), std::fabs(b.log_average / ref - 1));
}

TEST(Stats, FloatPathHandsBlocksItCannotRepresentToDouble)
{
    // delta = 1e-40 is a float denormal: delta + 0 is below FLT_MIN, so the block goes through
    // double and the result is the double path's, bit for bit (one row: one block)
    Image img = constant_image(32, 1, 0.5f, 0.25f, 0.125f);
    img.pixel(3)[0] = img.pixel(3)[1] = img.pixel(3)[2] = 0.0f;
    const Vec3 w = luminance_weights(rec709_chromaticities());
    StatsOptions fast, precise;
    fast.delta = precise.delta = 1e-40;
    precise.precise = true;
    const ImageStats a = compute_stats(img, w, fast), b = compute_stats(img, w, precise);
    EXPECT_EQ(std::memcmp(&a.log_average, &b.log_average, sizeof(double)), 0);
    EXPECT_EQ(a.min, b.min);
    EXPECT_EQ(a.max, b.max);
}

TEST(Stats, StrideTakesEveryStrideThPixelInXAndY)
{
    // stride s = the statistics of the image made of the pixels (x, y) with x % s = y % s = 0
    const Image img = make_scene("sunlit_interior", 613, 301);  // widths not a multiple of s
    const Vec3 w = luminance_weights(rec709_chromaticities());
    for (int stride : { 2, 3, 16 }) {
        const int sw = (img.width + stride - 1) / stride, sh = (img.height + stride - 1) / stride;
        Image sub = Image::make(sw, sh);
        for (int y = 0; y < sh; ++y)
            for (int x = 0; x < sw; ++x)
                std::memcpy(sub.pixel(size_t(y) * sw + x), img.pixel(size_t(y) * stride * img.width + size_t(x) * stride),
                            4 * sizeof(float));
        StatsOptions o;
        o.stride = stride;
        const ImageStats a = compute_stats(img, w, o), b = compute_stats(sub, w);
        EXPECT_EQ(a.finite_count, uint64_t(sw) * sh) << stride;
        EXPECT_EQ(a.positive_count, b.positive_count) << stride;
        EXPECT_NEAR(a.log_average, b.log_average, b.log_average * 1e-12) << stride;
        EXPECT_EQ(a.max, b.max) << stride;
        EXPECT_EQ(a.p50, b.p50) << stride;
    }
}

TEST(Engine, InPlaceEqualsNewImageBitForBit)
{
    // The block kernel reads and writes the same rows in place; extreme values take the double path
    Image img = make_scene("sunlit_interior", 300, 41);
    const float extremes[6] = { 1e30f, 3e38f, kInfF, kNaN, -5.0f, 1e-40f };
    for (int k = 0; k < 6; ++k)
        img.pixel(size_t(17 * k + 3))[k % 3] = extremes[k];
    for (Display d : { Display::SRGB, Display::Linear, Display::Gamma })
        for (const std::string op : { "reinhard", "normalize", "gamma" }) {
            Params p;
            p.op = op;
            if (op == "reinhard")
                p.own<ReinhardOptions>().white_mode = WhiteMode::Max;
            const ToneResult a = tonemap_image(img, p, d, reference_calibration(), 2);
            Image copy = img;
            const ToneResult b = tonemap_image(std::move(copy), p, d, reference_calibration(), 2);
            ASSERT_EQ(a.image.rgba.size(), b.image.rgba.size());
            EXPECT_EQ(std::memcmp(a.image.rgba.data(), b.image.rgba.data(), a.image.rgba.size() * sizeof(float)), 0)
                << int(d) << " " << op;
        }
}

TEST(Stats, IdenticalForAnyThreadCount)
{
    Image img = make_scene("sunlit_interior", 300, 517);
    const Vec3 w = luminance_weights(rec709_chromaticities());
    StatsOptions one, many;
    one.nthreads = 1;
    many.nthreads = 8;
    const ImageStats a = compute_stats(img, w, one), b = compute_stats(img, w, many);
    EXPECT_EQ(std::memcmp(&a.log_average, &b.log_average, sizeof(double)), 0);
    EXPECT_EQ(a.p50, b.p50);
    EXPECT_EQ(a.max, b.max);
    EXPECT_EQ(a.mean, b.mean);
}

// A frame given in bands of rows gives compute_stats' result bit for bit (the same 64-row
// reduction bands merged in the same order), with NaN, Inf, zeros and negatives in the frame
TEST(Stats, AccumulatorInBandsEqualsWholeFrame)
{
    Image img = make_scene("sunlit_interior", 300, 517);
    const float specials[] = { kNaN, kInfF, -kInfF, 0.0f, -1.0f, 1e30f, 1e-40f };
    for (size_t i = 0; i < 7; ++i)
        img.pixel(size_t(3 * (i * 29 % 170)) * img.width + 3 * (i * 17 % 100))[i % 3] = specials[i];  // sampled by stride 3
    const Vec3 w = luminance_weights(rec709_chromaticities());
    StatsOptions o;
    o.stride = 3;  // rows counted by their row in the frame, not in the band
    const ImageStats whole = compute_stats(img, w, o);
    for (int rows : { 64, 128, 448 }) {
        StatsAccumulator acc(img.width, img.height, w, o);
        for (int y0 = 0; y0 < img.height; y0 += rows) {
            const int n = std::min(rows, img.height - y0);
            Image band = Image::make(img.width, n);
            std::copy(img.pixel(size_t(y0) * img.width), img.pixel(size_t(y0) * img.width) + size_t(n) * img.width * 4,
                      band.rgba.begin());
            acc.add_rows(band, y0);
        }
        const ImageStats b = acc.finish();
        EXPECT_EQ(std::memcmp(&b.log_average, &whole.log_average, sizeof(double)), 0) << rows;
        EXPECT_EQ(std::memcmp(&b.mean, &whole.mean, sizeof(double)), 0) << rows;
        EXPECT_EQ(b.min, whole.min) << rows;
        EXPECT_EQ(b.max, whole.max) << rows;
        EXPECT_EQ(b.p1, whole.p1) << rows;
        EXPECT_EQ(b.p50, whole.p50) << rows;
        EXPECT_EQ(b.p999, whole.p999) << rows;
        EXPECT_EQ(b.robust_max, whole.robust_max) << rows;
        EXPECT_EQ(b.nan_count, 1u) << rows;
        EXPECT_EQ(b.inf_count, 2u) << rows;
        EXPECT_EQ(b.finite_count, whole.finite_count) << rows;
        EXPECT_EQ(b.negative_channel_count, whole.negative_channel_count) << rows;
    }
    // Rows out of order, or a band that ends inside a reduction band, are refused
    StatsAccumulator acc(img.width, img.height, w, o);
    Image band = Image::make(img.width, 64);
    EXPECT_THROW(acc.add_rows(band, 64), std::logic_error);
    Image odd = Image::make(img.width, 10);
    EXPECT_THROW(acc.add_rows(odd, 0), std::logic_error);
    EXPECT_THROW(acc.finish(), std::logic_error);
}

TEST(Stats, PercentileMatchesNumpyLinear)
{
    // numpy.percentile([1, 2, 3, 4], 25) == 1.75
    std::vector<float> v = { 4, 1, 3, 2 };
    EXPECT_NEAR(percentile(v, 25), 1.75, kExact);
    v = { 4, 1, 3, 2 };
    EXPECT_NEAR(percentile(v, 100), 4.0, kExact);
    v = { 7 };
    EXPECT_NEAR(percentile(v, 50), 7.0, kExact);
}

// Engine input policy

TEST(Engine, NaNIsZeroAndInfIsWhite)
{
    const Vec3 w = luminance_weights(rec709_chromaticities());
    ToneSetup t;
    t.op = &reinhard_operator();
    t.scale = 1.0;
    double out[3];
    const float nan_pixel[3] = { kNaN, kNaN, kNaN };
    tonemap_pixel(t, w, nan_pixel, out);
    EXPECT_EQ(out[0], 0.0);
    const float inf_pixel[3] = { 0.1f, kInfF, 0.1f };
    tonemap_pixel(t, w, inf_pixel, out);
    EXPECT_EQ(out[0], 1.0);
    EXPECT_EQ(out[2], 1.0);
    const float neg[3] = { -1.0f, 1.0f, -kInfF };
    tonemap_pixel(t, w, neg, out);
    // Only G counts: Y = w_g, Ld = Y/(1+Y), G_d = 1/Y * Ld = 1 / (1 + 0.71516867876775593)
    //   = 0.58303303481406797 (mpmath, 40 digits)
    EXPECT_EQ(out[0], 0.0);
    EXPECT_NEAR(out[1], 0.58303303481406797, kExact);
    EXPECT_EQ(out[2], 0.0);
}

TEST(Engine, OutputAlwaysInDisplayRangeAndMonotone)
{
    // Grey ramp over 1e-30 .. 1e30 by decades, every operator, sRGB: finite, in [0,1], monotone
    Image img = Image::make(61, 1);
    for (int i = 0; i <= 60; ++i)
        img.pixel(i)[0] = img.pixel(i)[1] = img.pixel(i)[2] = float(std::pow(10.0, i - 30));
    for (const auto& op : operators()) {
        Params p;
        p.op = op->name();
        ToneResult r = tonemap_image(img, p, Display::SRGB, reference_calibration(), 1);
        float prev = -1;
        for (int i = 0; i <= 60; ++i) {
            const float v = r.image.pixel(i)[1];
            ASSERT_TRUE(std::isfinite(v)) << op->name() << " at 1e" << i - 30;
            ASSERT_GE(v, 0.0f);
            ASSERT_LE(v, 1.0f);
            ASSERT_GE(v, prev) << op->name() << " not monotone at 1e" << i - 30;
            prev = v;
        }
    }
}

TEST(Engine, AlphaPassesThrough)
{
    Image img = constant_image(3, 1, 0.3f, 0.3f, 0.3f);
    img.has_alpha = true;
    img.pixel(0)[3] = 0.25f;
    img.pixel(1)[3] = kNaN;
    img.pixel(2)[3] = 7.0f;
    ToneResult r = tonemap_image(img, Params{}, Display::SRGB, reference_calibration(), 1);
    EXPECT_EQ(r.image.pixel(0)[3], 0.25f);
    EXPECT_TRUE(std::isnan(r.image.pixel(1)[3]));
    EXPECT_EQ(r.image.pixel(2)[3], 7.0f);
}

TEST(Engine, OtherPrimariesUseTheirOwnLuminance)
{
    // A grey AP1 pixel is grey in Rec.709 too; a pure AP1 green has Y = 0.6740818 * g
    Image img = constant_image(1, 1, 0.0f, 1.0f, 0.0f);
    img.chromaticities = acescg_chromaticities();
    Params p;
    p.op = "normalize";
    p.own<NormalizeOptions>().max_percentile = 100;
    ToneResult r = tonemap_image(img, p, Display::Linear, reference_calibration(), 1);
    EXPECT_NEAR(r.stats.max, 0.6740817658, 1e-6);
}

// Scenes

TEST(Scenes, DeterministicAndAsDescribed)
{
    const Vec3 w = luminance_weights(rec709_chromaticities());
    for (const auto& info : scene_list()) {
        const Image a = make_scene(info.name, 160, 120), b = make_scene(info.name, 160, 120);
        ASSERT_EQ(a.rgba, b.rgba) << info.name;
    }
    const ImageStats sun = compute_stats(make_scene("sunlit_interior", 320, 240), w);
    EXPECT_GE(sun.dynamic_range_orders(), 6.0);
    const Image night = make_scene("night_street", 320, 240);
    const ImageStats ns = compute_stats(night, w);
    EXPECT_LT(ns.log_average * *night.white_luminance, 0.1);  // cd/m^2
    const ImageStats oc = compute_stats(make_scene("overcast", 320, 240), w);
    EXPECT_LT(oc.dynamic_range_orders(), 2.0);
    const ImageStats li = compute_stats(make_scene("lights", 320, 240), w);
    EXPECT_GT(li.max / li.p99, 1000.0);  // small lights far above the room
    EXPECT_THROW(make_scene("nope", 10, 10), Error);
    EXPECT_THROW(make_scene("lights", 0, 10), Error);
}
