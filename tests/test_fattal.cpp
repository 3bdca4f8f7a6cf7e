// Fattal, Lischinski and Werman 2002 gradient-domain compression (operators/fattal/fattal.h) and
// its exact Neumann Poisson solve (filters/poisson.h): a known field recovered at 1080p, beta = 1
// returning the luminance, the pyramid and the attenuation by hand on a tiny image, a constant
// image, the option errors, and parity with pfstools' pfstmo_fattal02 (a peer of the same paper).
#include "core/color.h"
#include "engine/pipeline.h"
#include "filters/poisson.h"
#include "helpers.h"
#include "operators/fattal/fattal.h"
#include "operators/registry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

using namespace otm;
using namespace otm::test;

namespace {

// The luminance of an RGBA image in its working space (its file's primaries)
std::vector<double> luminance(const Image& img)
{
    const Vec3 wt = luminance_weights(img.chromaticities);
    std::vector<double> Y(img.pixel_count());
    for (size_t i = 0; i < Y.size(); ++i) {
        const float* c = img.pixel(i);
        Y[i] = wt[0] * c[0] + wt[1] * c[1] + wt[2] * c[2];
    }
    return Y;
}

// Parity with pfstmo_fattal02 (display-linear, per channel): pfsoutexr writes half floats
// (4.9e-4 relative); pfstmo computes in float with its own solver's boundary (fattal.h). The
// boundary moves the border's values, and with them the white point's percentile where the
// frame's brightest region touches the border: GoldenGate's sky, 1.3 % darker here than in
// pfstmo (the worst, 0.06); elsewhere the 99th percentile of the differences is under 1e-3.
constexpr int kEdge = 4;
constexpr double kPeerMean = 2e-4, kPeerP99 = 1e-3, kPeerWorst = 0.1, kPeerEdge = 1e-2;

}  // namespace

// ---- The solve ------------------------------------------------------------------------------

TEST(Poisson, RecoversAKnownFieldAt1080p)
{
    // U: smooth + a step + noise; F = its Neumann Laplacian; the solve gives U back up to a constant
    const int w = 1920, h = 1080;
    std::vector<double> U(size_t(w) * h);
    std::mt19937 rng(7);
    std::normal_distribution<double> noise(0.0, 0.05);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            U[size_t(y) * w + x] = std::sin(x * 0.01) * std::cos(y * 0.013) + (x > w / 3 && y < h / 2 ? 2.0 : 0.0)
                                   + noise(rng);
    std::vector<double> F;
    neumann_laplacian(U, w, h, F);
    double sum = 0;
    for (double f : F)
        sum += f;
    EXPECT_NEAR(sum, 0.0, 1e-6) << "a Neumann Laplacian sums to zero";
    solve_poisson_neumann(F, w, h);
    double mean = 0;
    for (size_t i = 0; i < U.size(); ++i)
        mean += U[i] - F[i];
    mean /= double(U.size());
    double worst = 0;
    for (size_t i = 0; i < U.size(); ++i)
        worst = std::max(worst, std::fabs(F[i] + mean - U[i]));
    EXPECT_LT(worst, 1e-8);
    std::printf("[ poisson ] 1920x1080: worst error %.2e\n", worst);
}

TEST(Poisson, TinyGridsByHand)
{
    // 2 x 1: lap U = (U1 - U0, U0 - U1); F = (1, -1) gives U1 - U0 = 1, U = (-0.5, 0.5) (zero mean)
    std::vector<double> f = { 1.0, -1.0 };
    solve_poisson_neumann(f, 2, 1);
    EXPECT_NEAR(f[0], -0.5, 1e-14);
    EXPECT_NEAR(f[1], 0.5, 1e-14);
    // 1 x 1: the constant alone, 0
    std::vector<double> one = { 3.0 };
    solve_poisson_neumann(one, 1, 1);
    EXPECT_EQ(one[0], 0.0);
    // A size mismatch is an internal error
    std::vector<double> bad = { 1.0 };
    EXPECT_THROW(solve_poisson_neumann(bad, 2, 1), Error);
}

// ---- The pyramid and the attenuation by hand ---------------------------------------------------

TEST(Fattal, PyramidByHand)
{
    // 2 x 2, H = [0 4; 8 12]: the [1 2 1]/4 blur with the edge repeated gives, in x,
    // (3a + b)/4 = [1 3; 9 11], then in y [3 5; 7 9]; the 2x2 mean is 6
    FattalLevel H{ 2, 2, { 0, 4, 8, 12 } };
    FattalLevel b = H;
    fattal_blur(b);
    EXPECT_DOUBLE_EQ(b.v[0], 3.0);
    EXPECT_DOUBLE_EQ(b.v[1], 5.0);
    EXPECT_DOUBLE_EQ(b.v[2], 7.0);
    EXPECT_DOUBLE_EQ(b.v[3], 9.0);
    const std::vector<FattalLevel> p = fattal_pyramid(H, 2);
    ASSERT_EQ(p.size(), 2u);
    EXPECT_EQ(p[1].w, 1);
    EXPECT_EQ(p[1].h, 1);
    EXPECT_DOUBLE_EQ(p[1].v[0], 6.0);
    // Levels: halve min(w, h) while >= 8: 1920 x 1080 -> 1080, 540, 270, 135, 67, 33, 16, 8: 8
    EXPECT_EQ(fattal_levels(1920, 1080), 8);
    EXPECT_EQ(fattal_levels(7, 100), 1);
    EXPECT_EQ(fattal_levels(8, 8), 1);
    EXPECT_EQ(fattal_levels(16, 16), 2);
}

TEST(Fattal, GradientAndAttenuationByHand)
{
    // H = [0 4; 8 12] at level 0: central differences with the edge repeated, over 2^1:
    // gx = 4/2 = 2 everywhere, gy = 8/2 = 4, |grad| = sqrt(20) at every pixel; mean sqrt(20)
    FattalLevel H{ 2, 2, { 0, 4, 8, 12 } };
    FattalLevel g;
    const double mean = fattal_gradient(H, 0, g);
    EXPECT_DOUBLE_EQ(mean, std::sqrt(20.0));
    for (double v : g.v)
        EXPECT_DOUBLE_EQ(v, std::sqrt(20.0));
    // At level 1 the divider is 4
    FattalLevel g1;
    EXPECT_DOUBLE_EQ(fattal_gradient(H, 1, g1), std::sqrt(5.0));
    // phi = (a / (g + n)) ((g + n) / a)^beta; 1 at or below the floor 1e-4; beta = 1 gives 1
    EXPECT_DOUBLE_EQ(fattal_phi(2.0, 1.0, 0.5, 0.0), 1.0 / std::sqrt(2.0));
    EXPECT_DOUBLE_EQ(fattal_phi(0.5, 1.0, 0.5, 0.0), std::sqrt(2.0));
    EXPECT_DOUBLE_EQ(fattal_phi(2.0, 1.0, 0.9, 0.1), (1.0 / 2.1) * std::pow(2.1, 0.9));
    EXPECT_EQ(fattal_phi(1e-4, 1.0, 0.5, 0.0), 1.0);
    EXPECT_EQ(fattal_phi(std::numeric_limits<double>::quiet_NaN(), 1.0, 0.5, 0.0), 1.0);
    EXPECT_NEAR(fattal_phi(3.0, 1.0, 1.0, 0.0), 1.0, 1e-15);
    // One level: Phi = phi_0 of |grad H| = sqrt(20) with a = alpha mean = sqrt(20): 1 for any beta
    FattalOptions o;
    o.alpha = 1.0;
    o.beta = 0.8;
    o.noise = 0.0;
    FattalLevel phi;
    fattal_attenuation({ H }, o, phi);
    for (double v : phi.v)
        EXPECT_NEAR(v, 1.0, 1e-15);
    // alpha 0.5: a = sqrt(20)/2, phi = (a/g)^(1 - beta) = 0.5^0.2 everywhere
    o.alpha = 0.5;
    fattal_attenuation({ H }, o, phi);
    for (double v : phi.v)
        EXPECT_NEAR(v, std::pow(0.5, 0.2), 1e-15);
}

TEST(Fattal, AttenuationUpsamplesLinearly)
{
    // Two levels, 4 x 4 over 2 x 2, detail level 1: level 1 attenuated, level 0 not. phi_1 of the
    // coarse level is interpolated onto the fine grid: nearest then [1 2 1]/4 = linear with the
    // half-pixel alignment, so a coarse row (p, q) gives the fine row (p, (3p+q)/4, (p+3q)/4, q)
    FattalLevel H{ 4, 4, {} };
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x)
            H.v.push_back(x < 2 ? 0.0 : std::log(1000.0));
    const std::vector<FattalLevel> pyr = fattal_pyramid(H, 2);
    FattalOptions o;
    o.detail_level = 1;
    o.noise = 0.0;
    FattalLevel g1;
    const double a = o.alpha * fattal_gradient(pyr[1], 1, g1);
    const double p = fattal_phi(g1.v[0], a, o.beta, 0.0), q = fattal_phi(g1.v[1], a, o.beta, 0.0);
    FattalLevel phi;
    fattal_attenuation(pyr, o, phi);
    const double want[4] = { p, (3 * p + q) / 4, (p + 3 * q) / 4, q };
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x)
            EXPECT_NEAR(phi.v[size_t(y) * 4 + x], want[x], 1e-15) << x << "," << y;
}

TEST(Fattal, RowsOfPhiEqualThePlane)
{
    // FattalPhi (by rows, as fattal_compress uses it) against fattal_attenuation (the plane), on an
    // odd-sized frame of several levels, attenuating from level 0 and from the default level 3
    const int w = 101, h = 67;
    FattalLevel H{ w, h, {} };
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-9.0, 4.6);
    for (int i = 0; i < w * h; ++i)
        H.v.push_back(u(rng));
    const int levels = fattal_levels(w, h);
    ASSERT_EQ(levels, 4);
    EXPECT_EQ(fattal_reduce(H).v, fattal_pyramid(H, 2)[1].v);
    for (int detail : { 0, 3 }) {
        FattalOptions o;
        o.detail_level = detail;
        FattalLevel plane;
        fattal_attenuation(fattal_pyramid(H, levels), o, plane);
        const FattalPhi rows(H, o, levels);
        std::vector<double> r(static_cast<size_t>(w));
        for (int y = 0; y < h; ++y) {
            rows.row(y, r.data());
            for (int x = 0; x < w; ++x)
                ASSERT_NEAR(r[size_t(x)], plane.v[size_t(y) * w + x], 1e-14 * plane.v[size_t(y) * w + x])
                    << "detail " << detail << " at " << x << "," << y;
        }
    }
}

// ---- The operator ---------------------------------------------------------------------------

TEST(Fattal, BetaOneReturnsTheLuminance)
{
    // No attenuation, gamma 1, no black point: Ld = (Y - Ymin) / (Yw - Ymin) with Yw the white
    // point's value, whatever the solve's constant: exp(I) = k (100 Y' + 1e-4), normalised
    const int w = 320, h = 180;
    std::vector<double> Y(size_t(w) * h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            Y[size_t(y) * w + x] = std::exp2(-12.0 + 24.0 * x / (w - 1)) * (1.0 + 0.5 * std::sin(0.1 * y));
    Y[0] = 0.0;  // a black pixel: Ymin = 0
    FattalOptions o;
    o.beta = 1.0;
    o.gamma = 1.0;
    o.black_point = 0.0;
    o.white_point = 0.0;
    std::vector<double> Ld;
    fattal_compress(Y, w, h, o, Ld);
    const double ymax = *std::max_element(Y.begin(), Y.end());
    double worst = 0;
    for (size_t i = 0; i < Y.size(); ++i) {
        if (Y[i] <= 0)
            continue;
        worst = std::max(worst, std::fabs(std::log(Ld[i]) - std::log(Y[i] / ymax)));
    }
    // ln Ld against ln(Y / Ymax) over 24 stops: the solve's rounding only
    EXPECT_LT(worst, 1e-6);
    EXPECT_EQ(Ld[0], 0.0);
}

TEST(Fattal, ConstantAndTwoLevelImages)
{
    // A constant frame has no gradient: the global form, white
    std::vector<double> Ld;
    fattal_compress(std::vector<double>(64 * 48, 0.7), 64, 48, FattalOptions{}, Ld);
    for (double v : Ld)
        EXPECT_EQ(v, 1.0);
    // Two levels, 1000:1, side by side: the result keeps their order, black and white at the
    // percentiles, and compresses the step (beta < 1): the dark half is lifted above the
    // (1e-4 + 0.1)/(100 + 1e-4) it would keep at beta = 1 (gamma 1)
    const int w = 64, h = 48;
    std::vector<double> Y(size_t(w) * h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            Y[size_t(y) * w + x] = x < w / 2 ? 1.0 : 1000.0;
    FattalOptions o;
    o.gamma = 1.0;
    o.black_point = 0.0;
    o.white_point = 0.0;
    fattal_compress(Y, w, h, o, Ld);
    for (double v : Ld) {
        EXPECT_TRUE(std::isfinite(v));
        EXPECT_GE(v, 0.0);
        EXPECT_LE(v, 1.0);
    }
    EXPECT_EQ(*std::max_element(Ld.begin(), Ld.end()), 1.0);
    EXPECT_EQ(*std::min_element(Ld.begin(), Ld.end()), 0.0);
    // Far from the step each half is flat: compare the middles of the halves in the ratio of the
    // Lout values (before normalisation the dark half is exp(-(compressed step)) of the bright)
    const double dark = Ld[size_t(h / 2) * w + 2], bright = Ld[size_t(h / 2) * w + w - 3];
    EXPECT_LT(dark, bright);
    o.beta = 1.0;
    std::vector<double> flat;
    fattal_compress(Y, w, h, o, flat);
    EXPECT_NEAR(flat[size_t(h / 2) * w + w - 3], 1.0, 1e-9);
}

TEST(Fattal, OptionErrorsNameTheRange)
{
    auto error = [](std::initializer_list<std::pair<const std::string, std::string>> v) {
        try {
            make_params("fattal", OptionMap(v));
            return std::string("no error");
        } catch (const Error& e) {
            return std::string(e.what());
        }
    };
    EXPECT_EQ(error({ { "--beta", "0" } }), "--beta: 0 is out of range; expected 0 < beta <= 2");
    EXPECT_EQ(error({ { "--beta", "nan" } }), "--beta: nan is out of range; expected 0 < beta <= 2");
    EXPECT_EQ(error({ { "--alpha", "inf" } }), "--alpha: inf is out of range; expected 0 < alpha <= 10");
    EXPECT_EQ(error({ { "--lgamma", "-1" } }), "--lgamma: -1 is out of range; expected 0 < lgamma <= 3");
    EXPECT_EQ(error({ { "--detail-level", "17" } }),
              "--detail-level: 17 is out of range; expected 0 <= detail level <= 16");
    EXPECT_EQ(error({ { "--white-point", "50" } }),
              "--white-point: 50 is out of range; expected 0 <= white point < 50 %");
    EXPECT_EQ(error({ { "--noise", "x" } }), "--noise: 'x' is not a number");
    EXPECT_EQ(error({ { "--beta", "1" }, { "--white-point", "0" } }), "no error");
    // Its defaults run the gradient step; the look is the global form
    EXPECT_TRUE(make_params("fattal", OptionMap()).local);
    EXPECT_FALSE(find_look("Gradient domain display step").params.local);
}

TEST(Fattal, ExtremesStayFiniteInTheDisplayRange)
{
    // Zeros, denormals, 1e30, half's overflow, Inf and NaN in one frame through the pipeline
    Image img = Image::make(48, 32);
    const float vals[] = { 0.0f, 1e-40f, 1e-30f, 1e-3f, 0.18f, 1.0f, 65504.0f, 70000.0f, 1e30f,
                           std::numeric_limits<float>::infinity(), std::numeric_limits<float>::quiet_NaN(), -1.0f };
    for (size_t i = 0; i < img.pixel_count(); ++i) {
        float* p = img.pixel(i);
        p[0] = vals[i % 12];
        p[1] = vals[(i / 3) % 12];
        p[2] = vals[(i / 7) % 12];
        p[3] = 1;
    }
    // The defaults, a beta that expands contrast (exp(gamma I) far beyond double's range without
    // the normalisation's overflow-free form), and the global form
    for (const OptionMap& opts : { OptionMap(), OptionMap({ { "--beta", "2" }, { "--lgamma", "3" } }),
                                   OptionMap({}, { "--global" }) }) {
        Pipeline pl;
        pl.tone = make_params("fattal", opts);
        pl.display = Display::Linear;
        const PipelineResult r = run_pipeline(pl, Image(img));
        for (size_t i = 0; i < r.tone.image.pixel_count(); ++i)
            for (int c = 0; c < 3; ++c) {
                const float v = r.tone.image.pixel(i)[c];
                ASSERT_TRUE(std::isfinite(v)) << i << " " << c;
                ASSERT_GE(v, 0.0f);
                ASSERT_LE(v, 1.0f);
            }
    }
}

// ---- The peer -------------------------------------------------------------------------------

TEST(Peer, FattalMatchesPfstmoFattal02)
{
    OTM_REQUIRE_SHARED_HDR();
    if (run("command -v pfstmo_fattal02 >/dev/null && command -v pfsinexr >/dev/null").code != 0)
        GTEST_SKIP() << "pfstools is not installed (apt-get install pfstools pfstmo)";
    const std::string dir = temp_dir("peer_fattal");
    int compared = 0;
    for (const std::string& rel : pfs_clean_images()) {
        const std::string in = shared_hdr() + "/" + rel;
        const std::string pfs = dir + "/pfs.exr", ours = dir + "/ours.exr";
        ASSERT_EQ(run("pfsinexr " + quote(in) + " | pfstmo_fattal02 | pfsoutexr " + quote(pfs)).code, 0);
        const RunResult r = run(quote(cli()) + " apply " + quote(in) + " -o " + quote(ours)
                                + " --operator fattal --display linear --gamut none --depth float");
        ASSERT_EQ(r.code, 0) << r.output;
        const Image a = read_image(pfs), b = read_image(ours), src = read_image(in);
        ASSERT_EQ(a.pixel_count(), b.pixel_count());
        const std::vector<double> y_in = luminance(src), y_pfs = luminance(a);
        // Per channel, display-linear as a display shows it (clipped to [0, 1]), inside the frame
        // (the boundaries differ, see fattal.h), below white (pfstmo keeps Ld above 1 for the
        // white point's pixels, whose channels the display then clips; the engine shows them at
        // Ld = 1 with their chromaticity, engine/local.h) and where pfstmo's colour step does not
        // clamp Y at its 1e-4 epsilon
        std::vector<double> d;
        double worst_edge = 0;
        size_t dark = 0;
        const int w = a.width, h = a.height;
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const size_t i = size_t(y) * w + x;
                if (y_in[i] < 1e-4 || y_pfs[i] >= 1.0) {
                    ++dark;
                    continue;
                }
                const bool edge = x < kEdge || y < kEdge || x >= w - kEdge || y >= h - kEdge;
                for (int c = 0; c < 3; ++c) {
                    const double e = std::fabs(std::clamp(double(a.pixel(i)[c]), 0.0, 1.0)
                                               - std::clamp(double(b.pixel(i)[c]), 0.0, 1.0));
                    if (edge)
                        worst_edge = std::max(worst_edge, e);
                    else
                        d.push_back(e);
                }
            }
        std::sort(d.begin(), d.end());
        double sum = 0;
        for (double e : d)
            sum += e;
        const double mean = sum / double(d.size()), p99 = d[size_t(0.99 * double(d.size() - 1))], worst = d.back();
        std::printf("[ pfstmo ] %s: inside: mean %.2e, p99 %.2e, worst %.2e; the %d-px border: worst %.2e; "
                    "%zu pixels below Y 1e-4 or at white left out\n",
                    rel.c_str(), mean, p99, worst, kEdge, worst_edge, dark);
        EXPECT_LT(mean, kPeerMean) << rel;
        EXPECT_LT(p99, kPeerP99) << rel;
        EXPECT_LT(worst, kPeerWorst) << rel;
        EXPECT_LT(worst_edge, kPeerEdge) << rel;
        EXPECT_LT(double(dark), 0.01 * double(a.pixel_count())) << rel;
        ++compared;
    }
    EXPECT_GE(compared, 3) << "too few clean real images to compare";
}
