// The command-line contract: analyze --json keys, apply on real files, and parity with
// pfstools' pfstmo_reinhard02 (a peer, Debian pfstools 2.2).
#include "core/image.h"
#include "core/stats.h"
#include "helpers.h"

#include <cmath>
#include <fstream>
#include <sstream>

using namespace otm;
using namespace otm::test;

namespace {
// pfsoutexr writes half floats: relative rounding 2^-11 = 4.9e-4. pfsinexr/pfsoutexr also
// go through XYZ with pfstools' own float sRGB matrices (rounded to 7 digits), which adds a
// few 1e-5 of relative error. Half denormals below 6.1e-5 have an absolute step of 6e-8.
constexpr double kPfsRelTolerance = 1.5e-3;
constexpr double kPfsAbsTolerance = 1e-6;

bool have(const std::string& tool) { return run("command -v " + tool + " >/dev/null").code == 0; }
}  // namespace

TEST(Cli, AnalyzeJsonHasTheContractKeys)
{
    const std::string dir = temp_dir("cli_analyze");
    ASSERT_EQ(run(quote(cli()) + " scenes -o " + quote(dir) + " --size 64x48").code, 0);
    const RunResult r = run(quote(cli()) + " analyze --json " + quote(dir + "/overcast.exr"));
    ASSERT_EQ(r.code, 0) << r.output;
    for (const char* k : { "width", "height", "log_average", "min", "max", "p1", "p50", "p99",
                           "dynamic_range_stops", "nan_count", "inf_count", "nonpositive_count", "auto_key" })
        EXPECT_NE(r.output.find(std::string("\"") + k + "\":"), std::string::npos) << k;
    EXPECT_NE(r.output.find("\"width\": 64,"), std::string::npos);
    EXPECT_EQ(r.output.front(), '{');
}

TEST(Cli, ApplyEveryOperatorAndDisplay)
{
    const std::string dir = temp_dir("cli_apply");
    ASSERT_EQ(run(quote(cli()) + " scenes -o " + quote(dir) + " --size 64x48").code, 0);
    const std::string in = dir + "/sunlit_interior.exr";
    for (const char* op : { "gamma", "normalize", "ward94", "reinhard" })
        for (const char* disp : { "srgb", "gamma", "linear" }) {
            const std::string out = dir + "/" + op + "_" + disp + (std::string(disp) == "linear" ? ".exr" : ".png");
            const RunResult r = run(quote(cli()) + " apply " + quote(in) + " -o " + quote(out) + " --operator " + op
                                    + " --display " + disp);
            ASSERT_EQ(r.code, 0) << r.output;
            const Image img = read_image(out);
            EXPECT_EQ(img.width, 64);
        }
    // srgb PNG of reinhard equals the sRGB encoding of the linear EXR, to one 8-bit code
    const Image lin = read_image(dir + "/reinhard_linear.exr"), png = read_image(dir + "/reinhard_srgb.png");
    for (size_t i = 0; i < lin.pixel_count(); i += 13) {
        const double v = lin.pixel(i)[1];
        const double enc = v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055;
        ASSERT_NEAR(png.pixel(i)[1], enc, 0.5 / 255 + 1e-6);
    }
}

TEST(Cli, ListShowsOperatorsAndDefaults)
{
    const RunResult r = run(quote(cli()) + " list");
    ASSERT_EQ(r.code, 0);
    for (const char* s : { "gamma", "normalize", "ward94", "reinhard", "--key A|auto", "0.18", "99.9" })
        EXPECT_NE(r.output.find(s), std::string::npos) << s;
}

TEST(Cli, ErrorsNameTheParameterAndLeaveNoOutput)
{
    const std::string dir = temp_dir("cli_errors");
    ASSERT_EQ(run(quote(cli()) + " scenes -o " + quote(dir) + " --size 16x16").code, 0);
    const std::string in = quote(dir + "/overcast.exr"), out = dir + "/o.png";
    struct Case {
        std::string args, message;
    };
    const Case cases[] = {
        { "apply " + in + " -o " + quote(out) + " --key 0", "--key: 0 is out of range; expected 0 < key <= 1, or auto" },
        { "apply " + in + " -o " + quote(out) + " --key nan", "--key: nan is out of range; expected 0 < key <= 1, or auto" },
        { "apply " + in + " -o " + quote(out) + " --key abc", "--key: 'abc' is not a number" },
        { "apply " + in + " -o " + quote(out) + " --operator drago", "--operator: unknown operator 'drago'" },
        { "apply " + quote(dir + "/none.exr") + " -o " + quote(out), dir + "/none.exr: no such file" },
        { "apply " + in + " -o " + quote(out) + " --white -2", "--white: -2 is out of range" },
        { "apply " + in + " -o " + quote(out) + " --gamma 0", "--gamma: 0 is out of range; expected 1 <= gamma <= 3" },
        { "apply " + in + " -o " + in, "output is the same file as the input; pass --force to overwrite it" },
    };
    for (const Case& c : cases) {
        const RunResult r = run(quote(cli()) + " " + c.args);
        EXPECT_EQ(r.code, 1) << c.args;
        EXPECT_NE(r.output.find(c.message), std::string::npos) << c.args << "\n" << r.output;
        EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << "one line: " << r.output;
        EXPECT_FALSE(std::filesystem::exists(out)) << c.args;
    }
}

TEST(Peer, ReinhardMatchesPfstmoReinhard02)
{
    OTM_REQUIRE_SHARED_HDR();
    if (!have("pfstmo_reinhard02") || !have("pfsinexr"))
        GTEST_SKIP() << "pfstools is not installed (apt-get install pfstools pfstmo)";
    const std::string dir = temp_dir("peer_pfs");
    int compared = 0;
    for (const std::string& rel : real_images()) {
        const std::string in = shared_hdr() + "/" + rel;
        const Image src = read_image(in);
        const ImageStats s = compute_stats(src, luminance_weights(src.chromaticities));
        // pfstmo fails on non-positive pixels (every pixel becomes 65504): compare only clean files
        if (s.nonpositive_count || s.nan_count || s.inf_count || s.negative_channel_count
            || src.chromaticities_from_file || rel.find("MultiResolution") != std::string::npos)
            continue;
        const std::string pfs = dir + "/pfs.exr", ours = dir + "/ours.exr";
        ASSERT_EQ(run("pfsinexr " + quote(in) + " | pfstmo_reinhard02 --key 0.18 | pfsoutexr " + quote(pfs)).code, 0);
        const RunResult r = run(quote(cli()) + " apply " + quote(in) + " -o " + quote(ours)
                                + " --operator reinhard --key 0.18 --white max --delta 1e-5 --display linear --gamut none");
        ASSERT_EQ(r.code, 0) << r.output;
        const Image a = read_image(pfs), b = read_image(ours);
        ASSERT_EQ(a.pixel_count(), b.pixel_count());
        double worst = 0;
        for (size_t i = 0; i < a.pixel_count(); ++i)
            for (int c = 0; c < 3; ++c) {
                const double x = a.pixel(i)[c], y = b.pixel(i)[c];
                const double err = std::fabs(x - y) - kPfsAbsTolerance;
                worst = std::max(worst, err / std::max(std::fabs(x), std::fabs(y)));
                ASSERT_LE(std::fabs(x - y), kPfsRelTolerance * std::max(std::fabs(x), std::fabs(y)) + kPfsAbsTolerance)
                    << rel << " pixel " << i << " channel " << c << ": pfstmo " << x << " ours " << y;
            }
        std::printf("[ pfstmo ] %s: worst relative difference %.2e\n", rel.c_str(), worst);
        ++compared;
    }
    EXPECT_GE(compared, 2) << "too few clean real images to compare";
}
