// TMQI (metrics/tmqi.h): its pieces by hand (the CSF mapping, the naturalness of two-level and
// zero-padded blocks, the pyramid step, a constant scene), the extremes, the errors, the thread
// count, and agreement with the authors' code (TMQI.m as HDR Toolbox ships it, run in Octave: an
// oracle only, GPL-3, never linked) on ../shared/hdr through `ocio-tonemap score`.
#include "engine/quality.h"
#include "helpers.h"
#include "metrics/tmqi.h"
#include "operators/registry.h"
#include "util/format.h"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <regex>

using namespace otm;
using namespace otm::test;

namespace {

// Agreement with the authors' code (the issue's bound, on Q, S and N)
constexpr double kOracleTol = 1e-3;

double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

// The sample standard deviation of n values
double sample_sd(const std::vector<double>& v)
{
    double m = 0;
    for (double x : v)
        m += x;
    m /= double(v.size());
    double ss = 0;
    for (double x : v)
        ss += (x - m) * (x - m);
    return std::sqrt(ss / double(v.size() - 1));
}

// Yeganeh & Wang 2013, sec. II.B: the naturalness of mean m and mean block deviation d
double naturalness(double m, double d)
{
    const double pm = std::exp(-std::pow(m - 115.94, 2) / (2 * 27.99 * 27.99));
    const double x = d / 64.29, mode = 3.4 / 12.5;  // Beta(4.4, 10.1): mode (a - 1) / (a + b - 2)
    const double pd = std::pow(x / mode, 3.4) * std::pow((1 - x) / (1 - mode), 9.1);
    return pm * pd;
}

}  // namespace

TEST(Tmqi, SigmaMapIsTheNormalCdfAtTheCsfThreshold)
{
    // Mannos & Sakrison's CSF peaks near 8 cycles/degree
    double best = 0, at = 0;
    for (double f = 0.5; f <= 32; f += 0.01)
        if (tmqi_csf(f) > best)
            best = tmqi_csf(f), at = f;
    EXPECT_NEAR(at, 8.0, 0.5);
    // At f = 16: CSF = 260 (0.0192 + 1.824) e^-(1.824^1.1); the threshold u = 128 / (1.4 CSF)
    const double csf16 = 260 * (0.0192 + 1.824) * std::exp(-std::pow(1.824, 1.1));
    EXPECT_NEAR(tmqi_csf(16), csf16, 1e-12 * csf16);
    const double u = 128 / (1.4 * csf16);
    EXPECT_NEAR(tmqi_sigma_map(u, 16), 0.5, 1e-15);                       // the threshold maps to 1/2
    EXPECT_NEAR(tmqi_sigma_map(u + u / 3, 16), normal_cdf(1), 1e-15);     // one sd above
    EXPECT_NEAR(tmqi_sigma_map(0, 16), normal_cdf(-3), 1e-15);            // a flat window
    EXPECT_EQ(tmqi_sigma_map(1e12, 1), 1.0);
}

TEST(Tmqi, NaturalnessOfTwoLevelBlocksByHand)
{
    // 22 x 22: four whole 11 x 11 blocks, each a checkerboard of 133 and 98 (61 and 60 pixels)
    const int w = 22, h = 22;
    std::vector<double> ldr(size_t(w) * h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            ldr[size_t(y) * w + x] = ((x % 11) + (y % 11)) % 2 ? 98.0 : 133.0;
    std::vector<double> block;
    for (int i = 0; i < 121; ++i)
        block.push_back(i % 2 ? 98.0 : 133.0);  // the same 61 / 60 split as one block
    const double d = sample_sd(block);
    double m = 0;
    for (double v : ldr)
        m += v;
    m /= double(ldr.size());
    double bm = 0, bd = 0;
    const double n = tmqi_naturalness(ldr, w, h, &bm, &bd);
    EXPECT_NEAR(bm, m, 1e-12);
    EXPECT_NEAR(bd, d, 1e-12);
    EXPECT_NEAR(n, naturalness(m, d), 1e-12);
    EXPECT_GT(n, 0.99);  // mean 115.6, contrast 17.5: at both modes (115.94; 0.272 x 64.29 = 17.5)
    // A flat image has no contrast: N = 0 whatever its brightness
    EXPECT_EQ(tmqi_naturalness(std::vector<double>(size_t(w) * h, 128.0), w, h), 0.0);
}

TEST(Tmqi, NaturalnessPadsPartialBlocksWithZeros)
{
    // 12 x 11 of 100: one whole block (sd 0) and one of 11 pixels of 100 and 110 zeros, which
    // counts as much as the whole one (the authors' code: blockproc pads with zeros)
    const int w = 12, h = 11;
    std::vector<double> ldr(size_t(w) * h, 100.0);
    std::vector<double> partial(121, 0.0);
    for (int i = 0; i < 11; ++i)
        partial[i] = 100.0;
    const double d = (0 + sample_sd(partial)) / 2;
    double bd = 0;
    const double n = tmqi_naturalness(ldr, w, h, nullptr, &bd);
    EXPECT_NEAR(bd, d, 1e-12);
    EXPECT_NEAR(n, naturalness(100.0, d), 1e-12);
}

TEST(Tmqi, DownsampleMeansBlocksAndRepeatsTheEdge)
{
    // 3 x 3 -> 2 x 2; the last column and row are repeated (symmetric border)
    const std::vector<double> p = { 1, 2, 3,  //
                                    4, 5, 6,  //
                                    7, 8, 9 };
    const std::vector<double> d = tmqi_downsample(p, 3, 3);
    ASSERT_EQ(d.size(), 4u);
    EXPECT_DOUBLE_EQ(d[0], (1 + 2 + 4 + 5) / 4.0);
    EXPECT_DOUBLE_EQ(d[1], (3 + 3 + 6 + 6) / 4.0);
    EXPECT_DOUBLE_EQ(d[2], (7 + 8 + 7 + 8) / 4.0);
    EXPECT_DOUBLE_EQ(d[3], 9.0);
}

TEST(Tmqi, ConstantSceneOnBlackScoresTheStructureTermAlone)
{
    // A constant scene maps to 0 and a black image has no structure either: every window has
    // sigma = 0, so s = 1 at every pixel of every scale and S = 1; N = 0 (no contrast), so
    // Q = a 1^alpha + (1 - a) 0^beta = a
    const int w = 40, h = 30;
    const TmqiResult r = tmqi_planes(std::vector<double>(size_t(w) * h, 7.0), std::vector<double>(size_t(w) * h, 0.0), w, h);
    for (double s : r.s_local)
        EXPECT_DOUBLE_EQ(s, 1.0);
    EXPECT_DOUBLE_EQ(r.s, 1.0);
    EXPECT_EQ(r.n, 0.0);
    EXPECT_DOUBLE_EQ(r.q, kTmqiA);
}

TEST(Tmqi, StructureFollowsTheScene)
{
    // A noisy linear scene: its faithful mapping (codes linear in the scene) keeps every
    // scale's structure (S near 1: at the coarsest scale the noise's sd, 73.6 / 16, is still
    // 1.7 sd above the threshold 2.9), its negative loses it (s < 0 where the windows anti-correlate,
    // counted as 0), a flat grey keeps none of the contrast
    const int w = 96, h = 64;
    std::vector<double> hdr(size_t(w) * h), ldr(hdr.size()), neg(hdr.size()), flat(hdr.size(), 120.0);
    uint32_t seed = 12345;
    for (size_t i = 0; i < hdr.size(); ++i) {
        seed = seed * 1664525u + 1013904223u;
        const double u = double(seed >> 8) / double(1u << 24);
        hdr[i] = 1 + 1000 * u;
        ldr[i] = 255 * u;
        neg[i] = 255 * (1 - u);
    }
    const TmqiResult good = tmqi_planes(hdr, ldr, w, h), bad = tmqi_planes(hdr, neg, w, h),
                     none = tmqi_planes(hdr, flat, w, h);
    EXPECT_GT(good.s, 0.99);
    EXPECT_LT(bad.s, 0.1);
    EXPECT_LT(none.s, good.s);
    for (const TmqiResult* r : { &good, &bad, &none }) {
        EXPECT_GE(r->q, 0.0);
        EXPECT_LE(r->q, 1.0);
    }
}

TEST(Tmqi, ExtremesGiveAFiniteScore)
{
    // Zeros, denormals, 1e30, half overflow, +-Inf and NaN in the scene; the LDR a ramp
    const int w = 32, h = 32;
    Image hdr = Image::make(w, h), ldr = Image::make(w, h);
    const float specials[] = { 0.0f, 1e-42f, 1e30f, 65520.0f, std::numeric_limits<float>::infinity(),
                               -std::numeric_limits<float>::infinity(), std::numeric_limits<float>::quiet_NaN(),
                               -1.0f };
    for (size_t i = 0; i < hdr.pixel_count(); ++i) {
        const float v = i % 5 == 0 ? specials[(i / 5) % 8] : float(1 + i % 17);
        for (int c = 0; c < 3; ++c) {
            hdr.pixel(i)[c] = v;
            ldr.pixel(i)[c] = float(i % 256) / 255.0f;
        }
    }
    const TmqiResult r = tmqi(hdr, ldr, 255);
    EXPECT_TRUE(std::isfinite(r.q) && r.q >= 0 && r.q <= 1) << r.q;
    EXPECT_TRUE(std::isfinite(r.s) && std::isfinite(r.n));
    size_t nans = 0, infs = 0;
    for (size_t i = 0; i < hdr.pixel_count(); i += 5)
        nans += (i / 5) % 8 == 6, infs += (i / 5) % 8 == 4;
    EXPECT_EQ(r.nan_count, nans);
    EXPECT_EQ(r.inf_count, infs);  // -Inf is a negative channel: 0
}

TEST(Tmqi, ErrorsNameBothSizes)
{
    const Image a = Image::make(20, 20), b = Image::make(20, 21), tiny = Image::make(10, 40);
    try {
        tmqi(a, b);
        FAIL();
    } catch (const std::invalid_argument& e) {
        EXPECT_STREQ(e.what(), "TMQI compares images of one size; the HDR image is 20 x 20, the tone-mapped one 20 x 21");
    }
    try {
        tmqi(tiny, tiny);
        FAIL();
    } catch (const std::invalid_argument& e) {
        EXPECT_STREQ(e.what(), "TMQI needs at least 11 x 11 pixels (its window); the image is 10 x 40");
    }
}

TEST(Tmqi, ThreadCountDoesNotChangeTheScore)
{
    const int w = 300, h = 200;
    std::vector<double> hdr(size_t(w) * h), ldr(hdr.size());
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            hdr[size_t(y) * w + x] = std::exp(0.05 * x) * (1 + std::sin(0.3 * y));
            ldr[size_t(y) * w + x] = std::fmod(7.0 * x + 3.0 * y, 256.0);
        }
    const TmqiResult one = tmqi_planes(hdr, ldr, w, h, 1), many = tmqi_planes(hdr, ldr, w, h, 4);
    EXPECT_EQ(one.q, many.q);
    EXPECT_EQ(one.s, many.s);
    EXPECT_EQ(one.n, many.n);
}

TEST(Tmqi, ScoreCommandErrors)
{
    const std::string dir = temp_dir("tmqi_cli");
    Image img = Image::make(16, 16);
    write_exr(dir + "/hdr.exr", img, PixelDepth::Half);
    write_exr(dir + "/small.exr", Image::make(16, 8), PixelDepth::Half);
    ASSERT_EQ(run(cli() + " apply " + dir + "/hdr.exr -o " + dir + "/ldr.png").code, 0);
    ASSERT_EQ(run(cli() + " apply " + dir + "/small.exr -o " + dir + "/small.png").code, 0);
    RunResult r = run(cli() + " score " + dir + "/hdr.exr " + dir + "/hdr.exr");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find(dir + "/hdr.exr: TMQI scores a display-encoded image of 8- or 16-bit samples (PNG, TIFF, "
                            "JPEG, ...); this file holds floating-point samples"),
              std::string::npos)
        << r.output;
    r = run(cli() + " score " + dir + "/hdr.exr " + dir + "/small.png");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find(dir + "/small.png: 16 x 8 pixels, but " + dir
                            + "/hdr.exr has 16 x 16; TMQI compares images of one size"),
              std::string::npos)
        << r.output;
    r = run(cli() + " score " + dir + "/hdr.exr");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.output.find("score: expected HDR and LDR (the scene and its tone-mapped image), got 1 files"),
              std::string::npos)
        << r.output;
}

// The authors' code (../shared/oracles/hdrtoolbox, GPL-3: run, never linked) in Octave against
// `ocio-tonemap score` on the real images: the HDR the oracle reads is the one our input policy
// gives (negative channels as 0: the images here have no NaN or Inf), in Rec.709
TEST(Oracle, TmqiMatchesTheAuthorsCode)
{
    OTM_REQUIRE_SHARED_HDR();
    const std::string oracle = source_dir() + "/../shared/oracles/hdrtoolbox";
    if (!std::filesystem::exists(oracle + "/TMQI.m"))
        GTEST_SKIP() << "../shared/oracles/hdrtoolbox is absent: oracle test skipped";
    if (run("octave-cli --version").code != 0)
        GTEST_SKIP() << "octave-cli is absent (Debian: octave octave-image octave-statistics): oracle test skipped";
    const std::string dir = temp_dir("tmqi_oracle");
    const std::vector<std::string> images = { "ScanLines/MtTamWest.exr", "ScanLines/Cannon.exr",
                                              "Tiles/GoldenGate.exr", "ScanLines/Desk.exr" };
    const std::vector<std::string> ops = { "reinhard", "drago", "normalize" };
    struct Pair {
        std::string hdr_raw, ldr, label;
        nlohmann::json ours;
    };
    std::vector<Pair> pairs;
    std::string script = "warning('off', 'all'); addpath('" + oracle + "'); addpath('" + oracle
                         + "/util'); pkg load image; pkg load statistics;\n";
    for (const std::string& rel : images) {
        const std::string in = shared_hdr() + "/" + rel;
        const Image src = read_image(in);
        ASSERT_FALSE(src.chromaticities_from_file) << rel;
        // The scene as the oracle reads it: double RGB, channel-fastest, rows top to bottom
        const std::string raw = dir + "/" + std::filesystem::path(rel).stem().string() + ".f64";
        {
            std::vector<double> v;
            for (size_t i = 0; i < src.pixel_count(); ++i)
                for (int c = 0; c < 3; ++c) {
                    const double x = src.pixel(i)[c];
                    ASSERT_TRUE(std::isfinite(x)) << rel;
                    v.push_back(x > 0 ? x : 0.0);
                }
            std::ofstream(raw, std::ios::binary).write(reinterpret_cast<const char*>(v.data()),
                                                      std::streamsize(v.size() * sizeof(double)));
        }
        for (const std::string& op : ops) {
            Pair p;
            p.hdr_raw = raw;
            p.label = rel + " " + op;
            p.ldr = dir + "/" + std::filesystem::path(rel).stem().string() + "_" + op + ".png";
            const RunResult a = run(cli() + " -q apply " + quote(in) + " -o " + quote(p.ldr) + " --operator " + op);
            ASSERT_EQ(a.code, 0) << a.output;
            const RunResult s = run(cli() + " -q score " + quote(in) + " " + quote(p.ldr) + " --json 2>/dev/null");
            ASSERT_EQ(s.code, 0) << s.output;
            p.ours = nlohmann::json::parse(s.output);
            script += "fid = fopen('" + raw + "'); d = fread(fid, Inf, 'double'); fclose(fid); h = permute(reshape(d, [3, "
                      + std::to_string(src.width) + ", " + std::to_string(src.height)
                      + "]), [3 2 1]); l = double(imread('" + p.ldr + "')); [Q, S, N] = TMQI(h, l(:, :, 1:3)); "
                      + "printf('ORACLE %.9f %.9f %.9f\\n', Q, S, N);\n";
            pairs.push_back(p);
        }
    }
    std::ofstream(dir + "/oracle.m") << script;
    const RunResult o = run("octave-cli -q " + quote(dir + "/oracle.m"));
    const std::regex line(R"(ORACLE ([0-9.eE+-]+) ([0-9.eE+-]+) ([0-9.eE+-]+))");
    std::vector<std::array<double, 3>> got;
    for (std::sregex_iterator it(o.output.begin(), o.output.end(), line), end; it != end; ++it)
        got.push_back({ std::stod((*it)[1]), std::stod((*it)[2]), std::stod((*it)[3]) });
    ASSERT_EQ(got.size(), pairs.size()) << o.output;
    double worst = 0;
    for (size_t i = 0; i < pairs.size(); ++i) {
        const nlohmann::json& j = pairs[i].ours;
        const double q = j["tmqi"], s = j["structural_fidelity"], n = j["naturalness"];
        EXPECT_NEAR(q, got[i][0], kOracleTol) << pairs[i].label;
        EXPECT_NEAR(s, got[i][1], kOracleTol) << pairs[i].label;
        EXPECT_NEAR(n, got[i][2], kOracleTol) << pairs[i].label;
        worst = std::max({ worst, std::abs(q - got[i][0]), std::abs(s - got[i][1]), std::abs(n - got[i][2]) });
        std::printf("%-34s Q %.6f (oracle %.6f)  S %.6f (%.6f)  N %.6f (%.6f)\n", pairs[i].label.c_str(), q,
                    got[i][0], s, got[i][1], n, got[i][2]);
    }
    std::printf("worst difference from the authors' code: %.3g (bound %g)\n", worst, kOracleTol);
}

// --operator auto --auto-score on the real images: the pick scores within 0.01 of the best of
// ours, or the decision says why not (the night model kept); the decision names the pick, and
// apply writes what was scored
TEST(AutoScore, PickIsWithinTheMarginOrSaysWhy)
{
    OTM_REQUIRE_SHARED_HDR();
    for (const std::string& rel : real_images()) {
        const Image img = read_image(shared_hdr() + "/" + rel);
        const ScoredAuto sa = scored_auto(img, Params{});
        // The pick, each operator's global form (not fattal's: it is spatial), each local variant
        size_t global = 0, local = 0;
        for (const Operator* op : operators())
            global += !op->defaults().local, local += op->has_local();
        ASSERT_EQ(sa.candidates.size(), 1 + global + local) << rel;
        double best = 0;
        for (const OperatorScore& c : sa.candidates) {
            EXPECT_TRUE(c.tmqi.q >= 0 && c.tmqi.q <= 1) << rel << " " << c.label;
            best = std::max(best, c.tmqi.q);
        }
        const OperatorScore& chosen = sa.candidates[sa.chosen];
        EXPECT_EQ(sa.decision.name, "quality");
        EXPECT_EQ(sa.decision.value, chosen.label);
        if (sa.rec.night) {
            EXPECT_EQ(sa.chosen, 0u) << rel;
            EXPECT_NE(sa.decision.reason.find("the night model is kept"), std::string::npos) << sa.decision.reason;
        } else {
            EXPECT_GE(chosen.tmqi.q, best - kAutoScoreMargin) << rel << ": " << sa.decision.reason;
        }
        std::printf("%-36s %-28s Q %.4f (best %.4f): %s\n", rel.c_str(), chosen.label.c_str(), chosen.tmqi.q, best,
                    sa.decision.reason.c_str());
    }
}

TEST(AutoScore, ApplyWritesTheScoredPickAndReportsIt)
{
    OTM_REQUIRE_SHARED_HDR();
    const std::string dir = temp_dir("auto_score");
    const std::string in = shared_hdr() + "/ScanLines/MtTamWest.exr";
    const RunResult r = run(cli() + " apply " + quote(in) + " -o " + dir + "/out.png --operator auto --auto-score --report "
                            + dir + "/report.json");
    ASSERT_EQ(r.code, 0) << r.output;
    const nlohmann::json rep = nlohmann::json::parse(slurp(dir + "/report.json"));
    std::string value, reason;
    for (const auto& d : rep["decisions"])
        if (d["name"] == "quality")
            value = d["value"], reason = d["reason"];
    const ScoredAuto sa = scored_auto(read_image(in), Params{});
    EXPECT_EQ(value, sa.decision.value);
    EXPECT_EQ(reason.substr(0, 12), "TMQI " + fmt_fixed(sa.candidates[sa.chosen].tmqi.q, 4) + ",");
    // The file holds the scored pick: its score is the candidate's (the file is opaque), up to the
    // writer's own float-to-8-bit rounding of a few codes (measured 2e-7)
    const RunResult s = run(cli() + " -q score " + quote(in) + " " + dir + "/out.png --json");
    ASSERT_EQ(s.code, 0) << s.output;
    EXPECT_NEAR(nlohmann::json::parse(s.output)["tmqi"].get<double>(), sa.candidates[sa.chosen].tmqi.q, 1e-5);
    // Without --auto-score the report says the choice was not scored, and why
    const RunResult u = run(cli() + " apply " + quote(in) + " -o " + dir + "/plain.png --operator auto --report " + dir
                            + "/plain.json");
    ASSERT_EQ(u.code, 0) << u.output;
    EXPECT_NE(slurp(dir + "/plain.json").find("\"not scored\""), std::string::npos);
    // Refused where it cannot apply
    EXPECT_EQ(run(cli() + " apply " + quote(in) + " -o " + dir + "/x.png --auto-score").output,
              "ocio-tonemap: --auto-score: only with --operator auto\n");
}
