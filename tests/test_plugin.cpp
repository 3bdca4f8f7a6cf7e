// The plugin: image-adaptive looks through OCIO, against the exact engine, via the CLI.
#include "operators/registry.h"
#include "config_builder.h"
#include "naming.h"
#include "engine/tonemap.h"
#include "helpers.h"
#include "plugin.h"
#include "scenes/scenes.h"
#include "util/format.h"

#include <cmath>
#include <thread>

using namespace otm;
using namespace otm::test;

namespace {
// The config's published LUT tolerance (README "Accuracy of the config", test_config.cpp)
constexpr double kDisplayLinearTolerance = 3e-5;

// The look's parameters as the CLI's options (registry.h options_of, the inverse of set_options)
std::string exact_args(const LookDef& l)
{
    const Params& p = l.params;
    std::string a = " --operator " + operator_info(p.op).name();
    const OptionMap m = options_of(p);
    for (const auto& [flag, text] : m.values())
        a += " " + flag + " " + quote(text);
    for (const std::string& flag : m.flags())
        a += " " + flag;
    return a + (operator_info(p.op).is_display_encoding() ? " --display gamma" : " --display linear");
}

double max_difference(const Image& a, const Image& b, bool finite_input_only, const Image& in)
{
    double worst = 0;
    for (size_t i = 0; i < a.pixel_count(); ++i) {
        const float* p = in.pixel(i);
        if (finite_input_only && !(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2])))
            continue;
        for (int c = 0; c < 3; ++c)
            worst = std::max(worst, std::fabs(double(a.pixel(i)[c]) - double(b.pixel(i)[c])));
    }
    return worst;
}

void engines_agree(const std::string& in, const std::string& dir)
{
    const Image src = read_image(in);
    for (const LookDef& l : all_looks()) {
        const std::string a = dir + "/exact.exr", b = dir + "/ocio.exr";
        // Float output: a half input would otherwise give half (the default follows the input)
        RunResult r = run(quote(cli()) + " apply " + quote(in) + " -o " + quote(a) + exact_args(l) + " --depth float");
        ASSERT_EQ(r.code, 0) << r.output;
        r = run(quote(cli()) + " apply " + quote(in) + " -o " + quote(b) + " --engine ocio --config "
                + quote(config_path()) + " --look " + quote(l.name) + " --display linear --depth float");
        ASSERT_EQ(r.code, 0) << r.output;
        const double d = max_difference(read_image(a), read_image(b), true, src);
        EXPECT_LE(d, kDisplayLinearTolerance) << in << " " << l.name;
    }
}
}  // namespace

TEST(Plugin, EnginesAgreeOnBuiltInScenes)
{
    const std::string dir = temp_dir("plugin_scenes");
    ASSERT_EQ(run(quote(cli()) + " scenes -o " + quote(dir) + " --size 128x96").code, 0);
    for (const auto& s : scene_list())
        engines_agree(dir + "/" + s.name + ".exr", dir);
}

TEST(Plugin, EnginesAgreeOnRealImages)
{
    OTM_REQUIRE_SHARED_HDR();
    const std::string dir = temp_dir("plugin_real");
    // Daylight, very dark, and one with non-positive pixels
    for (const char* rel : { "ScanLines/MtTamWest.exr", "ScanLines/CandleGlass.exr", "ScanLines/Desk.exr" })
        engines_agree(shared_hdr() + "/" + rel, dir);
}

TEST(Plugin, ChangingTheValueDoesNotRebuildTheProcessor)
{
    auto cfg = OCIO::Config::CreateFromFile(config_path().c_str());
    plugin::LookProcessor lp(cfg, "Photographic key 0.18", names::kSceneLinear, names::kDisplayLinear);
    const auto proc = lp.processor().get();
    const auto cpu = lp.cpu().get();
    float a[4] = { 0.18f, 0.18f, 0.18f, 1 }, b[4] = { 0.18f, 0.18f, 0.18f, 1 };
    lp.set_exposure(1.0);  // scale 2: L = 0.36
    lp.cpu()->applyRGBA(a);
    lp.set_exposure(-1.0);  // scale 0.5: L = 0.09
    lp.cpu()->applyRGBA(b);
    EXPECT_EQ(lp.processor().get(), proc);
    EXPECT_EQ(lp.cpu().get(), cpu);
    EXPECT_NEAR(a[1], 0.36 / 1.36, kDisplayLinearTolerance);
    EXPECT_NEAR(b[1], 0.09 / 1.09, kDisplayLinearTolerance);
}

TEST(Plugin, DynamicValuesArePerImageAndPerThread)
{
    auto cfg = OCIO::Config::CreateFromFile(config_path().c_str());
    const Image dark = make_scene("night_street", 96, 64), bright = make_scene("overcast", 96, 64);
    // Sequential references
    auto process = [&](const Image& in) {
        plugin::LookProcessor lp(cfg, "Photographic key 0.18", names::kSceneLinear, names::kDisplayLinear);
        lp.adapt(in, std::nullopt, 1);
        Image o = in;
        lp.apply(o, 1);
        return std::make_pair(o, lp.exposure());
    };
    const auto ref_dark = process(dark), ref_bright = process(bright);
    ASSERT_GT(std::fabs(ref_dark.second - ref_bright.second), 3.0);  // very different scales
    // Concurrently, many times: each image keeps its own value
    for (int round = 0; round < 4; ++round) {
        std::pair<Image, double> got_dark, got_bright;
        std::thread t1([&] { got_dark = process(dark); });
        std::thread t2([&] { got_bright = process(bright); });
        t1.join();
        t2.join();
        EXPECT_EQ(got_dark.second, ref_dark.second);
        EXPECT_EQ(got_bright.second, ref_bright.second);
        EXPECT_EQ(got_dark.first.rgba, ref_dark.first.rgba);
        EXPECT_EQ(got_bright.first.rgba, ref_bright.first.rgba);
    }
}

TEST(Plugin, ClearErrors)
{
    auto cfg = OCIO::Config::CreateFromFile(config_path().c_str());
    // A config without our looks
    auto raw = OCIO::Config::CreateRaw();
    try {
        plugin::LookProcessor lp(raw, "Ward 1994", "raw", "raw");
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("has no look 'Ward 1994' (is it an ocio-tonemap config?)"), std::string::npos)
            << e.what();
    }
    // A look without a dynamic property
    plugin::LookProcessor gamma(cfg, "Gamma 2.2", names::kSceneLinear, names::kDisplayLinear);
    EXPECT_FALSE(gamma.is_adaptive());
    try {
        gamma.set_exposure(1.0);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()),
                  "--look 'Gamma 2.2': the processor has no dynamic exposure (a gamma look, or optimisation flags "
                  "such as OPTIMIZATION_DRAFT / OCIO_OPTIMIZATION_FLAGS stripped it)");
    }
    // Unknown look
    EXPECT_THROW(find_look("Drago 2003"), Error);
}

TEST(Plugin, DraftOptimisationIsDetected)
{
    // OCIO 2.1's OPTIMIZATION_DRAFT replaces the dynamic GradingPrimary by a static op: the
    // plugin reports the look as not adaptive and refuses to set a value that would be ignored
    auto cfg = OCIO::Config::CreateFromFile(config_path().c_str());
    plugin::LookProcessor lp(cfg, "Photographic key 0.18", names::kSceneLinear, names::kDisplayLinear,
                             OCIO::OPTIMIZATION_DRAFT);
    EXPECT_FALSE(lp.is_adaptive());
    try {
        lp.set_exposure(1.0);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("OPTIMIZATION_DRAFT"), std::string::npos) << e.what();
    }
    plugin::LookProcessor kept(cfg, "Photographic key 0.18", names::kSceneLinear, names::kDisplayLinear,
                               OCIO::OPTIMIZATION_DEFAULT);
    EXPECT_TRUE(kept.is_adaptive());
}
