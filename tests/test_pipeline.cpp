// One operator behind one interface, one pipeline for every entry point: the registry, the
// engine's two paths against each other, the config's look tags, and the CLI's entry points
// running the same steps in the same order.
#include "helpers.h"

#include "config_builder.h"
#include "naming.h"
#include "engine/calibration.h"
#include "engine/tonemap.h"
#include "io/image_io.h"
#include "plugin.h"
#include "operators/night/night.h"
#include "operators/registry.h"
#include "engine/pipeline.h"
#include "scenes/scenes.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>

using namespace otm;
using namespace otm::test;

namespace {

// Fast (float kernel, table encoding) against the double reference, per display-encoded
// channel: float rounding of s Y and k (a few 2^-24 relative) and the encoding table's
// piecewise-linear error (<= 4.7e-7, engine/tonemap.cpp) stay far below one 16-bit code (1.5e-5).
constexpr double kFastPathTol = 2e-6;

double max_abs_diff(const Image& a, const Image& b)
{
    double m = 0;
    for (size_t i = 0; i < a.rgba.size(); ++i)
        m = std::max(m, std::fabs(double(a.rgba[i]) - double(b.rgba[i])));
    return m;
}

}  // namespace

TEST(Registry, EveryOperatorOnceAndEveryLookOwnedByItsOperator)
{
    std::vector<std::string> names;
    for (const Operator* op : operators()) {
        names.push_back(op->name());
        EXPECT_EQ(find_operator(op->name()), op);
        EXPECT_EQ(&operator_info(op->name()), op);
        EXPECT_EQ(op->defaults().op, op->name()) << op->name();
    }
    EXPECT_EQ(names, (std::vector<std::string>{ "gamma", "normalize", "ward94", "reinhard", "night", "drago", "fattal", "ward97" }));
    EXPECT_EQ(find_operator("durand"), nullptr);
    for (const LookDef& l : all_looks()) {
        EXPECT_EQ(&l.op(), &operator_info(l.params.op)) << l.name;
        EXPECT_FALSE(l.package().steps.empty()) << l.name;
        EXPECT_EQ(l.adaptive(), !l.display_encoded) << l.name;
    }
}

// options_of is the inverse of set_options: every operator's defaults and every look's parameters
// come back from their options, own fields (the look tags' JSON) and shared ones alike
TEST(Registry, OptionsGiveTheParametersBack)
{
    std::vector<Params> all;
    for (const Operator* op : operators()) {
        all.push_back(op->defaults());
        Params p = op->defaults();
        p.delta = 3e-5, p.fov_degrees = 45.5, p.nits_per_unit = 250.0, p.gamma = 1.9;
        p.local = op->has_local();
        all.push_back(p);
    }
    for (const LookDef& l : all_looks())
        all.push_back(l.params);
    for (const Params& p : all) {
        const Params q = make_params(p.op, options_of(p));
        nlohmann::json a = nlohmann::json::object(), b = nlohmann::json::object();
        operator_info(p.op).params_to_json(p, a);
        operator_info(q.op).params_to_json(q, b);
        EXPECT_EQ(a, b) << p.op << " " << a.dump();
        EXPECT_EQ(q.delta, p.delta) << p.op;
        EXPECT_EQ(q.gamma, p.gamma) << p.op;
        EXPECT_EQ(q.fov_degrees, p.fov_degrees) << p.op;
        EXPECT_EQ(q.nits_per_unit, p.nits_per_unit) << p.op;
        EXPECT_EQ(q.local, p.local) << p.op;
    }
}

TEST(Engine, FastPathMatchesTheReferenceForEveryOperator)
{
    // The sunlit interior spans ~1e-3 .. 1e3 relative; add NaN, +Inf, a negative and a huge value
    Image img = make_scene("sunlit_interior", 96, 64);
    const float specials[][3] = { { NAN, 0.2f, 0.2f }, { INFINITY, 1, 1 }, { -1, 0.5f, 0.1f }, { 3e30f, 3e30f, 3e30f } };
    for (int i = 0; i < 4; ++i)
        for (int c = 0; c < 3; ++c)
            img.pixel(size_t(i) * 17)[c] = specials[i][c];
    int fast_setups = 0;
    for (const Operator* op : operators())
        for (WhiteMode wm : { WhiteMode::None, WhiteMode::Max }) {
            Params p = op->defaults();
            if (p.op == "reinhard")
                p.own<ReinhardOptions>().white_mode = wm;
            if (p.op == "night") {
                p.own<NightOptions>().curve.white_mode = wm;
                p.own<NightOptions>().weight = 1.0;  // photopic night: the identity map, so the fast path serves it
            }
            const ToneResult r = measure(img, p);
            const bool fast = r.setup.op->has_fast_path(r.setup);
            fast_setups += fast;
            for (Display d : { Display::SRGB, Display::Linear }) {
                Image a, b;
                apply_setup(a, img, r.setup, r.weights, d, p.gamma, 0, EnginePath::Fast);
                apply_setup(b, img, r.setup, r.weights, d, p.gamma, 0, EnginePath::Reference);
                EXPECT_LE(max_abs_diff(a, b), kFastPathTol) << op->name() << " display " << int(d);
                // The special pixels follow the input policy on both paths
                EXPECT_EQ(a.pixel(0)[0], b.pixel(0)[0]) << op->name();
                EXPECT_EQ(a.pixel(17)[0], 1.0f) << op->name();  // +Inf: white
                EXPECT_EQ(a.pixel(34)[0], 0.0f) << op->name();  // negative: black
            }
        }
    // Every operator's luminance-ratio setups (both white modes) have a fast path: each ships a kernel
    EXPECT_EQ(fast_setups, int(2 * operators().size()));
}

TEST(Config, LooksAreRecognisedFromTheConfigTags)
{
    const auto config = OCIO::Config::CreateFromFile(config_path().c_str());
    EXPECT_EQ(tagged_looks(config).size(), all_looks().size());
    for (const LookDef& l : all_looks()) {
        const LookDef r = recognise_look(config, l.name);
        EXPECT_EQ(r.params.op, l.params.op) << l.name;
        EXPECT_EQ(r.id, l.id);
        // Every option the look's operator owns (key, white, per-channel, night weight...)
        nlohmann::json got, want;
        r.op().params_to_json(r.params, got);
        l.op().params_to_json(l.params, want);
        EXPECT_EQ(got, want) << l.name;
        EXPECT_EQ(r.params.gamma, l.params.gamma) << l.name;
        EXPECT_EQ(r.display_encoded, l.display_encoded) << l.name;
    }
    // A look renamed and re-keyed in a studio's copy of the config: recognised by its tag alone
    auto edited = config->createEditableCopy();
    auto look = config->getLook("Photographic key 0.5")->createEditableCopy();
    look->setName("Show bright");
    std::string desc = look->getDescription();
    const size_t at = desc.find("\"key\":0.5");
    ASSERT_NE(at, std::string::npos) << desc;
    desc.replace(at, 9, "\"key\":0.25");
    look->setDescription(desc.c_str());
    edited->addLook(look);
    const LookDef r = recognise_look(edited, "Show bright");
    EXPECT_EQ(r.params.op, "reinhard");
    EXPECT_EQ(r.params.own<ReinhardOptions>().key, 0.25);
    // Measured for the tag's key: a 0.18 grey frame gets exposure log2(0.25/0.18)
    Image grey = Image::make(8, 8);
    for (size_t i = 0; i < grey.pixel_count(); ++i)
        grey.pixel(i)[0] = grey.pixel(i)[1] = grey.pixel(i)[2] = 0.18f;
    plugin::LookProcessor lp(edited, "Show bright", names::kSceneLinear, names::kSRGBDisplay);
    lp.adapt(grey);
    // log-average of 0.18 with delta 1e-5: exp(log(0.18 + 1e-5)) = 0.18001, within the float
    // statistics' relative bound (core/stats.h), i.e. kStatsFloatRel / ln 2 in stops
    EXPECT_NEAR(lp.exposure(), std::log2(0.25 / 0.18001), kStatsFloatRel / std::log(2.0));
    // A look without a tag is refused with the config's own looks listed
    auto plain = edited->createEditableCopy();
    auto untagged = OCIO::Look::Create();
    untagged->setName("Studio grade");
    untagged->setProcessSpace(names::kSceneLinear);
    untagged->setTransform(OCIO::MatrixTransform::Create());
    plain->addLook(untagged);
    try {
        recognise_look(plain, "Studio grade");
        ADD_FAILURE() << "an untagged look was accepted";
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()).rfind("--look: look 'Studio grade' is not an ocio-tonemap look (its "
                                              "description has no 'ocio-tonemap-look: ' line); expected one of "
                                              "'Gamma 2.2', ", 0), 0u)
            << e.what();
    }
}

TEST(Pipeline, NightWithAZeroEffectBloomEqualsNightAlone)
{
    const Image img = make_scene("night_street", 96, 64);
    Pipeline a;
    a.tone = operator_info("night").defaults();
    a.display = Display::Linear;
    Pipeline b = a;
    BloomOptions bo;
    bo.radius = 8;
    bo.mix = 0;  // no effect
    b.bloom = bo;
    const PipelineResult ra = run_pipeline(a, Image(img)), rb = run_pipeline(b, Image(img));
    EXPECT_EQ(ra.tone.image.rgba, rb.tone.image.rgba);
    EXPECT_EQ(ra.tone.setup.scale, rb.tone.setup.scale);
    EXPECT_TRUE(ra.tone.setup.viewer.modelled);
    ASSERT_FALSE(ra.log.empty());
    EXPECT_EQ(ra.log[0].rfind("night acuity ", 0), 0u) << ra.log[0];
}

TEST(Pipeline, DeltaReachesTheAdaptationLuminance)
{
    // A frame of zeros and 1e-3: La = nits * exp(mean log(delta + Y)) depends on delta
    Image img = Image::make(2, 1);
    img.pixel(1)[0] = img.pixel(1)[1] = img.pixel(1)[2] = 1e-3f;
    for (double delta : { 1e-5, 1e-2 }) {
        Params p = operator_info("night").defaults();
        p.delta = delta;
        p.nits_per_unit = 100.0;
        const ToneResult r = measure(img, p);
        // La = 100 sqrt(delta (delta + 1e-3)) cd/m^2 (Y of grey = its value: the weights sum to 1)
        const double la = 100.0 * std::sqrt(delta * (delta + double(1e-3f)));
        EXPECT_NEAR(r.setup.viewer.la_nits, la, kStatsFloatRel * la) << delta;
        EXPECT_EQ(r.stats.delta, delta);
    }
}

TEST(Cli, EveryEntryPointRunsTheSameSteps)
{
    const std::string dir = temp_dir("pipeline_cli");
    ASSERT_EQ(run(quote(cli()) + " scenes -o " + quote(dir) + " --size 96x64").code, 0);
    const std::string night = quote(dir + "/night_street.exr");
    // --operator night with and without a zero-effect bloom: the same file
    RunResult r = run(quote(cli()) + " apply " + night + " -o " + quote(dir + "/n1.exr") + " --operator night --display linear");
    ASSERT_EQ(r.code, 0) << r.output;
    r = run(quote(cli()) + " apply " + night + " -o " + quote(dir + "/n2.exr")
            + " --operator night --display linear --bloom-radius 8 --bloom-mix 0");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(read_image(dir + "/n1.exr").rgba, read_image(dir + "/n2.exr").rgba);
    // --no-acuity under auto: the night model runs, without the blur
    r = run(quote(cli()) + " apply " + night + " -o " + quote(dir + "/a.png") + " --operator auto --no-acuity");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("auto: night acuity off (--no-acuity)"), std::string::npos) << r.output;
    r = run(quote(cli()) + " apply " + night + " -o " + quote(dir + "/b.png") + " --operator auto");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("auto: night acuity "), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("auto: night acuity off"), std::string::npos) << r.output;
    // --engine ocio with a gamut policy no OCIO display has: refused, nothing written
    for (const char* g : { "scale", "desaturate" }) {
        r = run(quote(cli()) + " apply " + night + " -o " + quote(dir + "/g.png") + " --engine ocio --look 'Normalize' --gamut " + g);
        EXPECT_EQ(r.code, 2) << r.output;  // a usage error
        EXPECT_EQ(r.output, std::string("ocio-tonemap: --gamut: ") + g
                                + " is not available with --engine ocio (an OCIO display clips each channel); expected "
                                  "clip or none, or --engine exact\n");
        EXPECT_FALSE(std::ifstream(dir + "/g.png").good());
    }
    // bloom refuses apply's options instead of ignoring them
    for (const char* opt : { "--display linear", "--engine ocio", "--gamut scale", "--report x.json", "--bloom-radius 4" }) {
        r = run(quote(cli()) + " bloom " + night + " -o " + quote(dir + "/bl.exr") + " --radius 4 " + opt);
        EXPECT_EQ(r.code, 2) << opt << "\n" << r.output;
        const std::string flag = std::string(opt).substr(0, std::string(opt).find(' '));
        EXPECT_EQ(r.output, "ocio-tonemap: " + flag + ": unknown option of 'bloom'; see 'ocio-tonemap help'\n") << opt;
    }
    EXPECT_FALSE(std::ifstream(dir + "/bl.exr").good());
    r = run(quote(cli()) + " bloom " + night + " -o " + quote(dir + "/bl.exr") + " --radius 4 --threshold 1 --key 0.3");
    EXPECT_EQ(r.code, 0) << r.output;
}

TEST(Cli, OptionsComeFromOneTablePerCommand)
{
    const std::string dir = temp_dir("pipeline_args");
    ASSERT_EQ(run(quote(cli()) + " scenes -o " + quote(dir) + " --size 32x24").code, 0);
    const std::string in = quote(dir + "/overcast.exr");
    // --flag=value and --flag value are the same option
    RunResult a = run(quote(cli()) + " apply " + in + " -o " + quote(dir + "/a.exr") + " --display linear --key=0.3");
    RunResult b = run(quote(cli()) + " apply " + in + " -o " + quote(dir + "/b.exr") + " --display linear --key 0.3");
    ASSERT_EQ(a.code, 0) << a.output;
    ASSERT_EQ(b.code, 0) << b.output;
    EXPECT_EQ(read_image(dir + "/a.exr").rgba, read_image(dir + "/b.exr").rgba);
    // The parser's errors name the option, in one line
    const std::pair<const char*, const char*> cases[] = {
        { " --force=1", "ocio-tonemap: --force: takes no value\n" },
        { " --key", "ocio-tonemap: --key: missing value\n" },
        { " --keyy 0.2", "ocio-tonemap: --keyy: unknown option of 'apply' (did you mean --key?); see 'ocio-tonemap help'\n" },
    };
    for (const auto& [opt, msg] : cases) {
        const RunResult r = run(quote(cli()) + " apply " + in + " -o " + quote(dir + "/c.png") + opt);
        EXPECT_EQ(r.code, 2) << opt;  // usage errors
        EXPECT_EQ(r.output, msg) << opt;
    }
    // Every operator option in the registry is in the usage text and accepted by apply
    const RunResult help = run(quote(cli()) + " help");
    for (const Operator* op : operators())
        for (const OptionDoc& d : op->options()) {
            if (d.note)
                continue;  // a row that documents other operators' options
            EXPECT_NE(help.output.find("  " + d.usage()), std::string::npos) << d.usage();
        }
}
