// The command-line contract: analyze --json keys, apply on real files, and parity with
// pfstools' pfstmo_reinhard02 (a peer, Debian pfstools 2.2).
#include "core/image.h"
#include "core/stats.h"
#include "helpers.h"
#include "operators/reinhard/reinhard.h"

#include <nlohmann/json.hpp>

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

using json = nlohmann::json;

// A count: a JSON unsigned integer (not a float, not a string) equal to `expected`.
void expect_count(const json& j, const char* key, uint64_t expected)
{
    ASSERT_TRUE(j.contains(key)) << key << " missing\n" << j.dump(2);
    ASSERT_TRUE(j[key].is_number_unsigned()) << key << " is " << j[key].dump();
    EXPECT_EQ(j[key].get<uint64_t>(), expected) << key;
}

// A real value: a JSON number equal to `expected` (printed with %.17g, so exactly) when it is
// finite, null when it is not. A whole number such as 0 parses as an integer: any number type.
void expect_real(const json& j, const char* key, double expected)
{
    ASSERT_TRUE(j.contains(key)) << key << " missing\n" << j.dump(2);
    if (!std::isfinite(expected)) {
        EXPECT_TRUE(j[key].is_null()) << key << " is " << j[key].dump() << ", expected null for " << expected;
        return;
    }
    ASSERT_TRUE(j[key].is_number()) << key << " is " << j[key].dump();
    EXPECT_EQ(j[key].get<double>(), expected) << key;
}
}  // namespace

TEST(Cli, AnalyzeJsonHasTheContractKeys)
{
    const std::string dir = temp_dir("cli_analyze");
    ASSERT_EQ(run(quote(cli()) + " scenes -o " + quote(dir) + " --size 64x48").code, 0);
    const std::string file = dir + "/overcast.exr";
    const RunResult r = run(quote(cli()) + " analyze --json " + quote(file));
    ASSERT_EQ(r.code, 0) << r.output;
    ASSERT_FALSE(r.output.empty());
    EXPECT_EQ(r.output.front(), '{');
    // The whole output is one JSON document (parse throws on trailing text or a syntax error)
    json j;
    ASSERT_NO_THROW(j = json::parse(r.output)) << r.output;
    ASSERT_TRUE(j.is_object()) << r.output;

    // The statistics the CLI reports are those of the file, value for value: %.17g round-trips
    // a double, so the parsed numbers equal compute_stats' (any thread count gives the same
    // bits, Stats.IdenticalForAnyThreadCount). Non-finite values would be null.
    const Image img = read_image(file);
    ASSERT_EQ(img.width, 64);
    ASSERT_EQ(img.height, 48);
    const ImageStats s = compute_stats(img, luminance_weights(img.chromaticities));
    const double auto_key = reinhard_auto_key(s.log_average, s.p1, s.p99);
    expect_count(j, "width", 64);
    expect_count(j, "height", 48);
    expect_count(j, "pixel_count", 64 * 48);
    expect_real(j, "log_average", s.log_average);
    expect_real(j, "delta", kDefaultDelta);
    expect_real(j, "min", s.min);
    expect_real(j, "max", s.max);
    expect_real(j, "mean", s.mean);
    expect_real(j, "p1", s.p1);
    expect_real(j, "p50", s.p50);
    expect_real(j, "p99", s.p99);
    expect_real(j, "p99_9", s.p999);
    expect_real(j, "dynamic_range_stops", s.dynamic_range_stops());
    expect_real(j, "dynamic_range_orders", s.dynamic_range_orders());
    expect_real(j, "robust_range_stops", s.robust_range_stops());
    expect_count(j, "nan_count", 0);
    expect_count(j, "inf_count", 0);
    expect_count(j, "nonpositive_count", s.nonpositive_count);
    expect_count(j, "negative_channel_count", s.negative_channel_count);
    expect_real(j, "auto_key", auto_key);
    // Overcast is a clean frame: every pixel positive, the statistics finite and ordered
    EXPECT_EQ(s.nonpositive_count, 0u);
    EXPECT_GT(s.min, 0.0);
    EXPECT_LE(s.min, s.p1);
    EXPECT_LE(s.p1, s.p50);
    EXPECT_LE(s.p50, s.p99);
    EXPECT_LE(s.p99, s.max);

    // The recommendation (src/engine/auto.cpp Recommendation::json): its own statistics
    // object repeats the top-level values
    ASSERT_TRUE(j.contains("recommendation")) << r.output;
    const json& rec = j["recommendation"];
    ASSERT_TRUE(rec.is_object());
    ASSERT_TRUE(rec.contains("statistics") && rec["statistics"].is_object());
    const json& rs = rec["statistics"];
    for (const char* k : { "width", "height", "log_average", "min", "max", "p1", "p50", "p99", "p99_9",
                           "dynamic_range_stops", "nan_count", "inf_count", "nonpositive_count" }) {
        ASSERT_TRUE(rs.contains(k)) << k;
        EXPECT_EQ(rs[k], j[k]) << k;
    }
    EXPECT_EQ(rs.size(), 13u) << rs.dump();
    ASSERT_TRUE(rec.contains("calibration") && rec["calibration"].is_object());
    ASSERT_TRUE(rec["calibration"].contains("nits_per_unit"));
    ASSERT_TRUE(rec["calibration"]["nits_per_unit"].is_number());
    EXPECT_EQ(rec["calibration"]["nits_per_unit"].get<double>(), *img.white_luminance);  // the file's attribute
    ASSERT_TRUE(rec["calibration"].contains("source"));
    EXPECT_TRUE(rec["calibration"]["source"].is_string());
    ASSERT_TRUE(rec.contains("adaptation_nits") && rec["adaptation_nits"].is_number());
    EXPECT_EQ(rec["adaptation_nits"].get<double>(), s.log_average * *img.white_luminance);
    ASSERT_TRUE(rec.contains("vision"));
    EXPECT_EQ(rec["vision"], "photopic");
    ASSERT_TRUE(rec.contains("auto_key"));
    EXPECT_EQ(rec["auto_key"], j["auto_key"]);
    ASSERT_TRUE(rec.contains("decisions") && rec["decisions"].is_array());
    std::vector<std::string> names;
    for (const json& d : rec["decisions"]) {
        ASSERT_TRUE(d.is_object());
        ASSERT_TRUE(d.contains("name") && d["name"].is_string()) << d.dump();
        ASSERT_TRUE(d.contains("value") && d["value"].is_string()) << d.dump();
        ASSERT_TRUE(d.contains("reason") && d["reason"].is_string()) << d.dump();
        EXPECT_FALSE(d["reason"].get<std::string>().empty()) << d.dump();
        names.push_back(d["name"]);
    }
    // Overcast goes to normalisation, which has no key: the photographic operator's automatic key
    // is the top-level auto_key figure, not a decision; nor has it a local variant, so there is no
    // gradient decision; bloom is decided for the operator finally chosen, after local
    EXPECT_EQ(names, (std::vector<std::string>{ "night", "tone_curve", "burn_out", "local", "bloom" }));
    ASSERT_TRUE(rec.contains("local"));
    EXPECT_EQ(rec["local"], false);  // normalisation has no local variant
    // The local-adaptation figures: the p1..p99 range is the statistics' robust range
    ASSERT_TRUE(j.contains("local_range_stops") && j.contains("local_crushed_fraction"));
    EXPECT_DOUBLE_EQ(j["local_range_stops"].get<double>(), j["robust_range_stops"].get<double>());
    EXPECT_GE(j["local_crushed_fraction"].get<double>(), 0.0);
    EXPECT_LE(j["local_crushed_fraction"].get<double>(), 1.0);
    ASSERT_TRUE(rec.contains("operator"));
    EXPECT_EQ(rec["operator"], "normalize");  // overcast: range within 2 orders
    ASSERT_TRUE(rec.contains("bloom"));
    EXPECT_EQ(rec["bloom"], false);
    ASSERT_TRUE(rec.contains("night"));
    EXPECT_EQ(rec["night"], false);
    // The looks (grades.h): per adaptive look of the config, the viewer exposure and
    // the scale; normalisation's is 1 / p99.9 (its viewer exposure adds to a neutral scale of 1)
    ASSERT_TRUE(j.contains("looks") && j["looks"].is_object()) << r.output;
    ASSERT_TRUE(j["looks"].contains("Normalize")) << j["looks"].dump();
    for (const char* k : { "viewer_exposure_stops", "scale_stops", "scale", "neutral_scale_stops", "grade_file" })
        EXPECT_TRUE(j["looks"]["Normalize"].contains(k)) << k;
    EXPECT_NEAR(j["looks"]["Normalize"]["scale"].get<double>(), 1.0 / s.p999, 1e-9 / s.p999);
    EXPECT_NEAR(j["looks"]["Normalize"]["viewer_exposure_stops"].get<double>(), -std::log2(s.p999), 1e-9);
    EXPECT_NEAR(j["looks"]["Normalize"]["scale_stops"].get<double>(), -std::log2(s.p999), 1e-9);
    EXPECT_EQ(j["looks"]["Normalize"]["neutral_scale_stops"].get<double>(), 0.0);
    
    ASSERT_TRUE(j.contains("file"));  // the file's layout (windows, channels, parts)
    EXPECT_EQ(j["file"]["data_window"], json({ 0, 0, j["width"].get<int>(), j["height"].get<int>() }));
    // The image-adaptive curves (operators whose curve is the image's own: ward97), with their
    // adaptive values and the curve as (cd/m^2, display-linear) pairs, monotone in both
    ASSERT_TRUE(j.contains("curves") && j["curves"].contains("ward97")) << r.output;
    const json& c = j["curves"]["ward97"];
    for (const char* k : { "explain", "scale", "adaptive", "scene_nits_and_display" })
        EXPECT_TRUE(c.contains(k)) << k;
    EXPECT_EQ(c["adaptive"]["brightness"].size(), 101u);
    const json& pts = c["scene_nits_and_display"];
    ASSERT_GT(pts.size(), 10u);
    for (size_t i = 1; i < pts.size(); ++i) {
        EXPECT_GT(pts[i][0].get<double>(), pts[i - 1][0].get<double>()) << i;
        EXPECT_GE(pts[i][1].get<double>(), pts[i - 1][1].get<double>()) << i;
    }
    EXPECT_LE(pts.front()[1].get<double>(), 1e-9);  // one step beyond each end: black, then white
    EXPECT_EQ(pts.back()[1].get<double>(), 1.0);
    EXPECT_EQ(j.size(), 26u) << "20 statistics keys, the two local-adaptation figures, the file's layout, the "
                                "recommendation, the looks and the image-adaptive curves";
}

TEST(Cli, ApplyEveryOperatorAndDisplay)
{
    const std::string dir = temp_dir("cli_apply");
    ASSERT_EQ(run(quote(cli()) + " scenes -o " + quote(dir) + " --size 64x48").code, 0);
    const std::string in = dir + "/sunlit_interior.exr";
    for (const std::string op : { "gamma", "normalize", "ward94", "reinhard" })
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
    // Exit status 2 for a command line the tool cannot run, 1 for a file it cannot use
    struct Case {
        std::string args, message;
        int code;
    };
    const Case cases[] = {
        { "apply " + in + " -o " + quote(out) + " --key 0", "--key: 0 is out of range; expected 0 < key <= 1, or auto", 2 },
        { "apply " + in + " -o " + quote(out) + " --key nan", "--key: nan is out of range; expected 0 < key <= 1, or auto", 2 },
        { "apply " + in + " -o " + quote(out) + " --key abc", "--key: 'abc' is not a number", 2 },
        { "apply " + in + " -o " + quote(out) + " --operator durand", "--operator: unknown operator 'durand'", 2 },
        { "apply " + quote(dir + "/none.exr") + " -o " + quote(out), dir + "/none.exr: no such file", 1 },
        { "apply " + in + " -o " + quote(out) + " --white -2", "--white: -2 is out of range", 2 },
        { "apply " + in + " -o " + quote(out) + " --gamma 0", "--gamma: 0 is out of range; expected 1 <= gamma <= 3", 2 },
        { "apply " + in + " -o " + in, "output is the same file as the input; pass --force to overwrite it", 1 },
    };
    for (const Case& c : cases) {
        const RunResult r = run(quote(cli()) + " " + c.args);
        EXPECT_EQ(r.code, c.code) << c.args;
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
    // pfstmo fails on non-positive pixels (every pixel becomes 65504): compare only clean files
    for (const std::string& rel : pfs_clean_images()) {
        const std::string in = shared_hdr() + "/" + rel;
        const std::string pfs = dir + "/pfs.exr", ours = dir + "/ours.exr";
        ASSERT_EQ(run("pfsinexr " + quote(in) + " | pfstmo_reinhard02 --key 0.18 | pfsoutexr " + quote(pfs)).code, 0);
        const RunResult r = run(quote(cli()) + " apply " + quote(in) + " -o " + quote(ours)
                                + " --operator reinhard --key 0.18 --white max --delta 1e-5 --display linear --gamut none --depth float");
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

// analyze --look: the exposure apply --engine ocio sets, from the look's statistics; Reinhard
// 2002 eq. 2 (scale a / L~w) and Normalize's 1 / p99.9, computed here from compute_stats
TEST(Cli, AnalyzeLookGivesTheLooksExposure)
{
    const std::string dir = temp_dir("cli_analyze_look");
    ASSERT_EQ(run(quote(cli()) + " scenes -o " + quote(dir) + " --size 64x48").code, 0);
    const std::string file = dir + "/sunlit_interior.exr";
    const Image img = read_image(file);
    StatsOptions so;
    so.delta = kDefaultDelta;
    const ImageStats s = compute_stats(img, luminance_weights(img.chromaticities), so);
    for (const auto& [look, stops] : { std::pair<std::string, double>{ "Photographic key 0.18", std::log2(0.18 / s.log_average) },
                                       { "Normalize", -std::log2(s.p999) } }) {
        const RunResult r = run(quote(cli()) + " analyze --json " + quote(file) + " --look " + quote(look)
                                + " --config " + quote(config_path()));
        ASSERT_EQ(r.code, 0) << r.output;
        const json j = json::parse(r.output)["look"];
        EXPECT_EQ(j["name"], look);
        EXPECT_NEAR(j["scale_stops"].get<double>(), stops, 1e-12) << look;
        // The value to set on the dynamic property: the look's minus the neutral grade's
        EXPECT_NEAR(j["viewer_exposure_stops"].get<double>(), stops - j["grade_scale_stops"].get<double>(), 1e-12) << look;
        EXPECT_EQ(j["stats"]["log_average"].get<double>(), s.log_average) << look;
    }
    const RunResult bad = run(quote(cli()) + " analyze " + quote(file) + " --look 'Not ours'");
    EXPECT_EQ(bad.code, 2);  // a name the config lacks: a command-line mistake
    EXPECT_EQ(bad.output.find("log-average"), std::string::npos) << "printed before the error: " << bad.output;
    EXPECT_NE(bad.output.find("unknown look 'Not ours'"), std::string::npos) << bad.output;
}
