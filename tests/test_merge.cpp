// `make-config DIR --base CONFIG`: our looks inside the ACES 1.3 studio config v1.0.0 (its OCIO
// 2.1 form, written by the PyPI OCIO wheel in build/venv from its built-in registry). Nothing of
// the base changes; oiiotool through our view on the base's sRGB display matches our own config;
// ociocheck 2.1 and 2.6 pass; the adaptive looks' dynamic property is still settable.
#include "merge.h"
#include "core/color.h"
#include "config_builder.h"
#include "core/encoding.h"
#include "naming.h"
#include "plugin.h"
#include "operators/registry.h"
#include "helpers.h"
#include "scenes/scenes.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

using namespace otm;
using namespace otm::test;
namespace fs = std::filesystem;

namespace {

constexpr const char* kStudio21 = "ocio://studio-config-v1.0.0_aces-v1.3_ocio-v2.1";
constexpr const char* kSRGB = "sRGB - Display";  // the studio config's names
constexpr const char* kUntonemapped = "Un-tone-mapped";
constexpr const char* kBaseLinear709 = "Linear Rec.709 (sRGB)";
// 8-bit PNGs of our view in the merged config and of our own config's view on the same image:
// the base's matrices (ACEScg -> ACES2065-1 -> Linear Rec.709, AP0 -> XYZ D65 -> sRGB) and ours
// differ by float rounding (about 1e-6), which can move a value across a rounding boundary
// (issue: "within 1 8-bit code")
constexpr int kCode8Tolerance = 1;
// The same look through our colour space or the base's: both are ACES2065-1 -> Rec.709 matrices
// from the same 15-digit Bradford numbers, applied in float (about 1e-7 relative)
constexpr double kSameMatrixTolerance = 1e-5;

// Our looks that the merge adds: every operator's, less the looks that encode for the display
// themselves (gamma correction)
size_t tone_mapping_looks()
{
    return size_t(std::count_if(all_looks().begin(), all_looks().end(), [](const LookDef& l) { return !l.display_encoded; }));
}
// Blender rounds OCIO's float result to 8 bits (0.5 code); both sides are OCIO 2.1's CPU path in
// float (measured: 0.500)
constexpr double kBlenderCode8Tolerance = 0.5 + 1e-3;
// Display-encoded value of a grey pixel through our view (float output): the LUT's error
// (3e-5 display-linear, test_config) through the sRGB curve's slope at 0.15 (about 1.3)
constexpr double kGreyTolerance = 5e-5;

std::string venv_python() { return std::string(OTM_BINARY_DIR) + "/venv/bin/python"; }
std::string venv_bin(const std::string& tool) { return std::string(OTM_BINARY_DIR) + "/venv/bin/" + tool; }
bool have_venv() { return fs::exists(venv_python()); }

#define OTM_REQUIRE_VENV()                                                                                      \
    do {                                                                                                        \
        if (!have_venv())                                                                                       \
            GTEST_SKIP() << "build/venv (scripts/setup.sh --venv: the PyPI OCIO wheel) is absent: the ACES "    \
                            "studio config cannot be written";                                                  \
    } while (0)

// This test's name: each test process writes its own folders (ctest -j runs them side by side)
std::string test_name() { return ::testing::UnitTest::GetInstance()->current_test_info()->name(); }

// The ACES studio config v1.0.0 in its OCIO 2.1 form, written once per test
std::string studio21()
{
    static const std::string path = [] {
        const std::string dir = temp_dir("merge_base_" + test_name());
        const std::string p = dir + "/studio21.ocio";
        const RunResult r = run(quote(venv_python()) + " -c 'import PyOpenColorIO as O; print(O.Config.CreateFromFile(\""
                                + kStudio21 + "\").serialize())' > " + quote(p));
        return r.code == 0 ? p : std::string();
    }();
    return path;
}

// make-config DIR --base BASE, once per (test run, base)
std::string merged(const std::string& base, const std::string& name)
{
    const std::string dir = temp_dir(name);
    const RunResult r = run(cli() + " make-config " + quote(dir) + " --base " + quote(base));
    EXPECT_EQ(r.code, 0) << r.output;
    return dir + "/config.ocio";
}

std::string merged_studio21()
{
    static const std::string p = merged(studio21(), "merge_studio21_" + test_name());
    return p;
}

OCIO::ConstConfigRcPtr load(const std::string& p) { return OCIO::Config::CreateFromFile(p.c_str()); }

template <class T>
std::string text(const T& obj)
{
    std::ostringstream s;
    s << obj;
    return s.str();
}

std::vector<std::string> views(const OCIO::ConstConfigRcPtr& c, const char* display, OCIO::ViewType type)
{
    std::vector<std::string> v;
    for (int i = 0; i < c->getNumViews(type, display); ++i)
        v.push_back(c->getView(type, display, i));
    return v;
}

// A test image in ACEScg: the built-in scene (Rec.709) converted with our matrix, and grey 0.18
Image acescg_scene(Image* rec709 = nullptr)
{
    Image s = make_scene("sunlit_interior", 96, 64);
    if (rec709)
        *rec709 = s;
    const Mat3 m = rgb_to_rgb(rec709_chromaticities(), acescg_chromaticities());
    for (size_t i = 0; i < s.pixel_count(); ++i) {
        float* p = s.pixel(i);
        const Vec3 v = apply(m, { p[0], p[1], p[2] });
        for (int c = 0; c < 3; ++c)
            p[c] = float(v[c]);
    }
    s.chromaticities = acescg_chromaticities();
    return s;
}

std::vector<float> through(const OCIO::ConstConfigRcPtr& c, const char* src, const char* display, const char* view,
                           const Image& img)
{
    auto t = OCIO::DisplayViewTransform::Create();
    t->setSrc(src);
    t->setDisplay(display);
    t->setView(view);
    std::vector<float> px(img.pixel_count() * 4);
    std::memcpy(px.data(), img.pixel(0), px.size() * sizeof(float));
    OCIO::PackedImageDesc d(px.data(), long(img.width), long(img.height), 4);
    c->getProcessor(t)->getDefaultCPUProcessor()->apply(d);
    return px;
}

// Every view of every display of `a` (display-defined and shared) gives the same pixels of the
// ACEScg scene, bit for bit, in `b` (the scene given there as `b_src`); returns the pairs compared
int same_views(const OCIO::ConstConfigRcPtr& a, const char* a_src, const OCIO::ConstConfigRcPtr& b, const char* b_src)
{
    const Image img = acescg_scene();
    int n = 0;
    for (int i = 0; i < a->getNumDisplaysAll(); ++i) {
        const char* d = a->getDisplayAll(i);
        for (auto type : { OCIO::VIEW_DISPLAY_DEFINED, OCIO::VIEW_SHARED })
            for (const std::string& v : views(a, d, type)) {
                const auto x = through(a, a_src, d, v.c_str(), img);
                const auto y = through(b, b_src, d, v.c_str(), img);
                EXPECT_EQ(std::memcmp(x.data(), y.data(), x.size() * sizeof(float)), 0) << d << " / " << v;
                ++n;
            }
    }
    return n;
}

}  // namespace

// Only additions: every colour space, look, view transform, role and view of the base is there
// unchanged, in its order; ours are prefixed and sit on the un-tone-mapped path
TEST(Merge, StudioConfigGetsOnlyAdditions)
{
    OTM_REQUIRE_VENV();
    ASSERT_FALSE(studio21().empty());
    auto base = load(studio21());
    auto m = load(merged_studio21());
    for (int i = 0; i < base->getNumColorSpaces(OCIO::SEARCH_REFERENCE_SPACE_ALL, OCIO::COLORSPACE_ALL); ++i) {
        const char* n = base->getColorSpaceNameByIndex(OCIO::SEARCH_REFERENCE_SPACE_ALL, OCIO::COLORSPACE_ALL, i);
        ASSERT_TRUE(m->getColorSpace(n)) << n;
        EXPECT_EQ(text(*m->getColorSpace(n)), text(*base->getColorSpace(n))) << n;
        EXPECT_STREQ(m->getColorSpaceNameByIndex(OCIO::SEARCH_REFERENCE_SPACE_ALL, OCIO::COLORSPACE_ALL, i), n);
    }
    // The base has a Rec.709 scene-linear space: nothing of ours is added
    EXPECT_EQ(m->getNumColorSpaces(OCIO::SEARCH_REFERENCE_SPACE_ALL, OCIO::COLORSPACE_ALL),
              base->getNumColorSpaces(OCIO::SEARCH_REFERENCE_SPACE_ALL, OCIO::COLORSPACE_ALL));
    for (int i = 0; i < base->getNumLooks(); ++i) {
        EXPECT_STREQ(m->getLookNameByIndex(i), base->getLookNameByIndex(i));
        EXPECT_EQ(text(*m->getLook(base->getLookNameByIndex(i))), text(*base->getLook(base->getLookNameByIndex(i))));
    }
    for (int i = 0; i < base->getNumViewTransforms(); ++i) {
        const char* n = base->getViewTransformNameByIndex(i);
        EXPECT_EQ(text(*m->getViewTransform(n)), text(*base->getViewTransform(n))) << n;
    }
    EXPECT_STREQ(m->getDefaultViewTransformName(), base->getDefaultViewTransformName());
    for (int i = 0; i < base->getNumRoles(); ++i)
        EXPECT_STREQ(m->getColorSpace(base->getRoleName(i))->getName(), base->getColorSpace(base->getRoleName(i))->getName())
            << base->getRoleName(i);
    EXPECT_EQ(m->getNumRoles(), base->getNumRoles());
    EXPECT_STREQ(m->getActiveDisplays(), base->getActiveDisplays());
    EXPECT_EQ(std::string(m->getActiveViews()).rfind(base->getActiveViews(), 0), 0u);
    EXPECT_STREQ(m->getDefaultDisplay(), base->getDefaultDisplay());
    EXPECT_STREQ(m->getInactiveColorSpaces(), base->getInactiveColorSpaces());
    ASSERT_EQ(m->getFileRules()->getNumEntries(), base->getFileRules()->getNumEntries());
    for (size_t i = 0; i < base->getFileRules()->getNumEntries(); ++i) {
        EXPECT_STREQ(m->getFileRules()->getName(i), base->getFileRules()->getName(i));
        EXPECT_STREQ(m->getFileRules()->getColorSpace(i), base->getFileRules()->getColorSpace(i));
        EXPECT_STREQ(m->getFileRules()->getPattern(i), base->getFileRules()->getPattern(i));
        EXPECT_STREQ(m->getFileRules()->getExtension(i), base->getFileRules()->getExtension(i));
    }
    ASSERT_EQ(m->getNumDisplaysAll(), base->getNumDisplaysAll());
    for (int i = 0; i < base->getNumDisplaysAll(); ++i) {
        const char* d = base->getDisplayAll(i);
        EXPECT_STREQ(m->getDisplayAll(i), d);
        EXPECT_STREQ(m->getDefaultView(d), base->getDefaultView(d)) << d;
        EXPECT_EQ(views(m, d, OCIO::VIEW_SHARED), views(base, d, OCIO::VIEW_SHARED)) << d;
        const auto bv = views(base, d, OCIO::VIEW_DISPLAY_DEFINED), mv = views(m, d, OCIO::VIEW_DISPLAY_DEFINED);
        ASSERT_GE(mv.size(), bv.size());
        EXPECT_TRUE(std::equal(bv.begin(), bv.end(), mv.begin())) << d;
        // Ours: one view per tone-mapping look, after the base's, through Un-tone-mapped
        size_t ours = 0;
        for (size_t k = bv.size(); k < mv.size(); ++k, ++ours) {
            const char* v = mv[k].c_str();
            EXPECT_EQ(mv[k].rfind("ocio-tonemap ", 0), 0u) << v;
            EXPECT_STREQ(m->getDisplayViewTransformName(d, v), kUntonemapped) << d << " / " << v;
            EXPECT_STREQ(m->getDisplayViewColorSpaceName(d, v), d) << d << " / " << v;
            EXPECT_STREQ(m->getDisplayViewLooks(d, v), v);
            EXPECT_NE(std::string(m->getDisplayViewDescription(d, v)).find("the only tone scale"), std::string::npos);
            EXPECT_NE(std::string(m->getActiveViews()).find(v), std::string::npos) << v << " is not active";
        }
        EXPECT_EQ(ours, tone_mapping_looks()) << d;  // not the gamma-correction looks
    }
    // Our looks, in the base's Rec.709 scene-linear space, recognised by their tags
    EXPECT_EQ(m->getNumLooks(), base->getNumLooks() + int(tone_mapping_looks()));
    EXPECT_EQ(tagged_looks(m).size(), tone_mapping_looks());
    for (const std::string& l : tagged_looks(m)) {
        EXPECT_STREQ(m->getLook(l.c_str())->getProcessSpace(), kBaseLinear709) << l;
        EXPECT_EQ(recognise_look(m, l).name, l);
    }
    EXPECT_EQ(std::string(m->getName()), std::string(base->getName()) + "_ocio-tonemap-v" + project_version());
}

TEST(Merge, OciocheckPasses21And26)
{
    OTM_REQUIRE_VENV();
    for (const std::string& tool : { std::string("ociocheck"), venv_bin("ociocheck") }) {
        if (tool == "ociocheck" && run("command -v ociocheck >/dev/null").code != 0)
            continue;
        const RunResult r = run(quote(tool) + " --iconfig " + quote(merged_studio21()));
        EXPECT_EQ(r.code, 0) << tool << "\n" << r.output;
        EXPECT_EQ(r.output.find("ERROR"), std::string::npos) << tool << "\n" << r.output;
        EXPECT_NE(r.output.find("passed"), std::string::npos) << tool << "\n" << r.output;
    }
}

// Every view of every display of the base gives bit-identical pixels before and after
TEST(Merge, BaseViewsAreBitIdentical)
{
    OTM_REQUIRE_VENV();
    auto base = load(studio21());
    auto m = load(merged_studio21());
    EXPECT_EQ(same_views(base, "ACEScg", m, "ACEScg"), 39);  // the studio config's 9 displays: 39 display/view pairs
}

// The merged config's Blender twin (config_blender.ocio beside it): the studio's spaces that
// Blender has names for, found by what they do, under those names (the studio's as aliases),
// Non-Color as a data space, every view of every display bit-identical to the merged config's,
// ociocheck 2.6 clean, and a Blender 3.4 script sets each name
TEST(Merge, BlenderTwinHasBlendersNamesAndTheSamePixels)
{
    OTM_REQUIRE_VENV();
    const std::string merged = merged_studio21();
    const std::string twin = (fs::path(merged).parent_path() / blender_config_file()).string();
    ASSERT_TRUE(fs::exists(twin));
    auto m = load(merged), b = load(twin);
    EXPECT_EQ(std::string(b->getName()), std::string(m->getName()) + "_blender");
    // The studio config has no scene-referred CIE XYZ D65 space: no "XYZ"
    const std::vector<std::pair<std::string, std::string>> want = {
        { kBaseLinear709, "Linear" }, { "ACEScg", "Linear ACEScg" }, { "ACES2065-1", "Linear ACES" },
        { "sRGB - Texture", "sRGB" } };
    for (const auto& [studio, blender] : want) {
        auto cs = b->getColorSpace(blender.c_str());
        ASSERT_TRUE(cs) << blender;
        EXPECT_EQ(std::string(cs->getName()), blender);
        EXPECT_EQ(std::string(b->getColorSpace(studio.c_str())->getName()), blender) << studio << " is its alias";
        EXPECT_FALSE(m->getColorSpace(blender.c_str())) << blender << " is not in the merged config";
    }
    EXPECT_FALSE(b->getColorSpace("XYZ"));
    auto data = b->getColorSpace(kBlenderData);
    ASSERT_TRUE(data);
    EXPECT_TRUE(data->isData());
    EXPECT_EQ(std::string(b->getColorSpace(OCIO::ROLE_DATA)->getName()), kBlenderData);
    // Same pixels through every view, our looks' views included
    EXPECT_GT(same_views(m, "ACEScg", b, "Linear ACEScg"), 39);  // the base's 39 display/view pairs and ours
    const RunResult r = run(quote(venv_bin("ociocheck")) + " --iconfig " + quote(twin));
    EXPECT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(r.output.find("ERROR"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("WARNING"), std::string::npos) << r.output;
    if (run("command -v blender >/dev/null").code != 0) {
        std::printf("[ skipped ] blender is not installed: the script half of the twin's test\n");
        return;
    }
    const RunResult s = run("env -u OTM_GRADES OCIO=" + quote(twin) + " blender -b --factory-startup --python "
                            + quote(source_dir() + "/tests/py/blender_names.py")
                            + " -- script Non-Color Linear sRGB 'Linear ACES' 'Linear ACEScg'");
    ASSERT_EQ(s.code, 0) << s.output;
    for (const char* n2 : { "Non-Color -> Non-Color | is_data True", "Linear -> Linear | is_data False",
                            "sRGB -> sRGB | is_data False", "Linear ACES -> Linear ACES", "Linear ACEScg -> Linear ACEScg" })
        EXPECT_NE(s.output.find(std::string("OTM set ") + n2), std::string::npos) << n2 << "\n" << s.output;
    EXPECT_EQ(s.output.find("OTM refused"), std::string::npos) << s.output;
    // A .blend saved with Blender's own config finds each name the twin has, as saved (XYZ, which
    // the studio config lacks, falls back)
    const std::string dir = temp_dir("merge_blender_twin"), blend = dir + "/own.blend";
    const std::string script = quote(source_dir() + "/tests/py/blender_names.py");
    RunResult r2 = run("env -u OCIO -u OTM_GRADES blender -b --factory-startup --python " + script + " -- save " + quote(blend));
    ASSERT_EQ(r2.code, 0) << r2.output;
    r2 = run("env -u OTM_GRADES OCIO=" + quote(twin) + " blender -b " + quote(blend) + " --python " + script + " -- load");
    ASSERT_EQ(r2.code, 0) << r2.output;
    for (const char* img : { "OTM image data -> Non-Color", "OTM image colour -> sRGB", "OTM image aces -> Linear ACES",
                             "OTM image acescg -> Linear ACEScg" })
        EXPECT_NE(r2.output.find(img), std::string::npos) << img << "\n" << r2.output;
}

// oiiotool (Debian, OCIO 2.1) on an ACEScg image through our view on the base's sRGB display
// against our own config's view on the same image in Rec.709
TEST(Merge, OiiotoolMatchesOurConfigWithin1Code)
{
    OTM_REQUIRE_VENV();
    if (run("command -v oiiotool >/dev/null").code != 0)
        GTEST_SKIP() << "oiiotool (openimageio-tools) is not installed";
    const std::string dir = temp_dir("merge_oiiotool");
    Image rec709;
    const Image acescg = acescg_scene(&rec709);
    write_exr(dir + "/acescg.exr", acescg, PixelDepth::Float);
    write_exr(dir + "/rec709.exr", rec709, PixelDepth::Float);
    const std::string view = merged_name(names::kLandingView);
    RunResult r = run("oiiotool --colorconfig " + quote(merged_studio21()) + " " + quote(dir + "/acescg.exr")
                      + " --iscolorspace ACEScg --ociodisplay " + quote(kSRGB) + " " + quote(view) + " -d uint8 -o "
                      + quote(dir + "/merged.png"));
    ASSERT_EQ(r.code, 0) << r.output;
    r = run("oiiotool --colorconfig " + quote(config_path()) + " " + quote(dir + "/rec709.exr")
            + " --ociodisplay sRGB " + quote(std::string(names::kLandingView)) + " -d uint8 -o " + quote(dir + "/ours.png"));
    ASSERT_EQ(r.code, 0) << r.output;
    OIIO::ImageBuf a(dir + "/merged.png"), b(dir + "/ours.png");
    ASSERT_TRUE(a.read(0, 0, true, OIIO::TypeDesc::FLOAT)) << a.geterror();
    ASSERT_TRUE(b.read(0, 0, true, OIIO::TypeDesc::FLOAT)) << b.geterror();
    const auto cmp = OIIO::ImageBufAlgo::compare(a, b, 0.0f, 0.0f);
    EXPECT_FALSE(cmp.error);
    EXPECT_LE(cmp.maxerror * 255, kCode8Tolerance + 1e-6);
    std::printf("[ merge ] oiiotool, merged vs ours: worst %.0f 8-bit codes, %llu of %llu values differ\n",
                cmp.maxerror * 255, (unsigned long long)cmp.nfail, (unsigned long long)(rec709.pixel_count() * 3));
    // Grey 0.18 gives sRGB(0.18/1.18) = 0.427 (not 0.317: no second tone scale)
    Image grey = Image::make(1, 1);
    grey.pixel(0)[0] = grey.pixel(0)[1] = grey.pixel(0)[2] = 0.18f;
    write_exr(dir + "/grey.exr", grey, PixelDepth::Float);
    r = run("oiiotool --colorconfig " + quote(merged_studio21()) + " " + quote(dir + "/grey.exr")
            + " --iscolorspace ACEScg --ociodisplay " + quote(kSRGB) + " " + quote(view) + " -d float -o "
            + quote(dir + "/grey_out.exr"));
    ASSERT_EQ(r.code, 0) << r.output;
    const Image g = read_image(dir + "/grey_out.exr");
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(g.pixel(0)[c], srgb_encode(0.18 / 1.18), kGreyTolerance);
}

// The plugin finds our looks in the merged config by their tags, and the dynamic exposure it sets
// works through the merged view (a DisplayViewTransform processor keeps the property)
TEST(Merge, AdaptiveLooksStaySettable)
{
    OTM_REQUIRE_VENV();
    auto m = load(merged_studio21());
    const std::string look = merged_name(names::kLandingView);
    // A grey 2 stops above 0.18: the plugin's exposure brings it back to 0.18
    Image img = Image::make(4, 4);
    for (size_t i = 0; i < img.pixel_count(); ++i)
        for (int c = 0; c < 3; ++c)
            img.pixel(i)[c] = 0.72f;
    plugin::LookProcessor lp(m, look, "ACEScg", kSRGB);  // through the default view transform, Un-tone-mapped
    ASSERT_TRUE(lp.is_adaptive());
    const double stops = lp.adapt(img).exposure;
    EXPECT_NEAR(stops, -2.0, 1e-3);  // log2(0.18 / 0.72), the log-average's delta 1e-5 aside
    float lpx[4] = { 0.72f, 0.72f, 0.72f, 1.0f };
    lp.cpu()->applyRGBA(lpx);
    auto own = m->createEditableCopy();
    own->setProcessorCacheFlags(OCIO::PROCESSOR_CACHE_OFF);
    auto t = OCIO::DisplayViewTransform::Create();
    t->setSrc("ACEScg");
    t->setDisplay(kSRGB);
    t->setView(look.c_str());
    auto cpu = own->getProcessor(t)->getDefaultCPUProcessor();
    float px[3] = { 0.72f, 0.72f, 0.72f };
    float unset[3] = { 0.72f, 0.72f, 0.72f };
    cpu->applyRGB(unset);
    // What set_look_exposure() does: the GradingPrimary's exposure, less the neutral grade (0)
    plugin::set_dynamic_exposure(cpu->getDynamicProperty(OCIO::DYNAMIC_PROPERTY_GRADING_PRIMARY),
                                 plugin::dynamic_value_for(stops, lp.grade_exposure()));
    cpu->applyRGB(px);
    const double grey = 0.72 * std::exp2(stops);  // 0.18, to the measurement's precision
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(px[c], srgb_encode(grey / (1 + grey)), kGreyTolerance);
        EXPECT_NEAR(lpx[c], px[c], kGreyTolerance);
        EXPECT_NEAR(unset[c], srgb_encode(0.72 / 1.72), kGreyTolerance);
    }
}

// A name of ours in the base: one line, exit 1, nothing written; --rename adds ours as "... 2"
TEST(Merge, NameClashIsOneLineErrorUnlessRename)
{
    OTM_REQUIRE_VENV();
    const std::string dir = temp_dir("merge_clash");
    auto base = load(studio21())->createEditableCopy();
    base->setDefaultViewTransformName(load(studio21())->getDefaultViewTransformName());  // OCIO 2.1.2's copy drops it
    auto look = OCIO::Look::Create();
    const std::string clash = merged_name("Normalize");
    look->setName(clash.c_str());
    look->setProcessSpace("ACEScg");
    base->addLook(look);
    {
        std::ofstream f(dir + "/base.ocio");
        base->serialize(f);
    }
    RunResult r = run(cli() + " make-config " + quote(dir + "/out") + " --base " + quote(dir + "/base.ocio"));
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(r.output, "ocio-tonemap: --base: " + std::string(base->getName()) + " already has a look '" + clash
                            + "'; use --rename to add ours as '" + clash + " 2'\n");
    EXPECT_FALSE(fs::exists(dir + "/out/config.ocio"));
    // Never over the base itself
    r = run(cli() + " make-config " + quote(dir) + " --base " + quote(dir + "/config.ocio"));
    EXPECT_EQ(r.code, 1);
    fs::copy_file(dir + "/base.ocio", dir + "/config.ocio");
    r = run(cli() + " make-config " + quote(dir) + " --base " + quote(dir + "/config.ocio"));
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(r.output, "ocio-tonemap: " + dir + "/config.ocio: is the base config (--base); the merged config never "
                                                 "replaces it: give another folder\n");
    EXPECT_FALSE(fs::exists(dir + "/ocio-tonemap"));
    r = run(cli() + " make-config " + quote(dir + "/out") + " --base " + quote(dir + "/base.ocio") + " --rename");
    ASSERT_EQ(r.code, 0) << r.output;
    auto m = load(dir + "/out/config.ocio");
    EXPECT_EQ(text(*m->getLook(clash.c_str())), text(*base->getLook(clash.c_str())));  // the base's, unchanged
    EXPECT_EQ(recognise_look(m, clash + " 2").id, "normalize");
    EXPECT_STREQ(m->getDisplayViewLooks(kSRGB, clash.c_str()), (clash + " 2").c_str());
    // Merging into a merged config: one line naming the looks already there
    r = run(cli() + " make-config " + quote(dir + "/again") + " --base " + quote(dir + "/out/config.ocio"));
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(r.output.find('\n'), r.output.size() - 1) << r.output;
    EXPECT_NE(r.output.find("already has the ocio-tonemap looks"), std::string::npos) << r.output;
}

// Built-in names need OCIO 2.2: on 2.1 one line that says how to write the file
TEST(Merge, BuiltinNameOnOcio21IsOneLineError)
{
    if (OCIO_VERSION_HEX >= 0x02020000)
        GTEST_SKIP() << "this OCIO reads ocio:// names";
    const std::string dir = temp_dir("merge_builtin");
    const RunResult r = run(cli() + " make-config " + quote(dir + "/out") + " --base ocio://studio-config-latest");
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(r.output.find('\n'), r.output.size() - 1) << r.output;
    EXPECT_EQ(r.output.rfind("ocio-tonemap: --base: ocio://studio-config-latest: built-in configs (ocio://) need "
                             "OpenColorIO 2.2 or later", 0), 0u) << r.output;
    EXPECT_NE(r.output.find("O.Config.CreateFromFile(\"ocio://studio-config-latest\").serialize()"), std::string::npos);
    EXPECT_FALSE(fs::exists(dir + "/out"));
}

// Blender 3.4 (Debian, OCIO 2.1) loads the merged studio config, lists our views on its sRGB
// display and renders an ACEScg EXR through one as OCIO's CPU processor does
TEST(Merge, BlenderRendersOurViewInTheStudioConfig)
{
    OTM_REQUIRE_VENV();
    if (run("command -v blender >/dev/null").code != 0)
        GTEST_SKIP() << "blender is not installed (apt-get install blender)";
    const std::string dir = temp_dir("merge_blender");
    const Image acescg = acescg_scene();
    write_exr(dir + "/in.exr", acescg, PixelDepth::Float);
    const std::string view = merged_name(names::kLandingView);
    const RunResult r = run("OCIO=" + quote(merged_studio21()) + " blender -b --factory-startup --python "
                            + quote(source_dir() + "/tests/py/blender_merged.py") + " -- " + quote(dir + "/in.exr")
                            + " " + quote(dir + "/out.png") + " " + quote(kSRGB) + " " + quote(view) + " ACEScg");
    ASSERT_EQ(r.code, 0) << r.output;
    ASSERT_NE(r.output.find("OTM saved"), std::string::npos) << r.output;
    for (const std::string& l : tagged_looks(load(merged_studio21())))
        EXPECT_NE(r.output.find("|" + l), std::string::npos) << l << " not listed\n" << r.output;
    const Image got = read_image(dir + "/out.png");
    const auto want = through(load(merged_studio21()), "ACEScg", kSRGB, view.c_str(), acescg);
    ASSERT_EQ(got.pixel_count(), acescg.pixel_count());
    double worst = 0;
    for (size_t i = 0; i < got.pixel_count(); ++i)
        for (int c = 0; c < 3; ++c)
            worst = std::max(worst, std::fabs(double(got.pixel(i)[c]) - std::clamp(double(want[i * 4 + c]), 0.0, 1.0)) * 255);
    EXPECT_LE(worst, kBlenderCode8Tolerance) << "8-bit codes";
    std::printf("[ blender ] merged studio config: worst difference %.3f 8-bit codes\n", worst);
}

// A base without a Rec.709 scene-linear space gets ours, placed through its aces_interchange
// role: the same pixels through our view as with the base's own
TEST(Merge, BaseWithoutRec709GetsOurLinearSpace)
{
    OTM_REQUIRE_VENV();
    const std::string dir = temp_dir("merge_no709");
    auto studio = load(studio21());
    auto base = studio->createEditableCopy();
    base->setDefaultViewTransformName(studio->getDefaultViewTransformName());  // OCIO 2.1.2's copy drops it
    base->removeColorSpace(kBaseLinear709);
    {
        std::ofstream f(dir + "/base.ocio");
        base->serialize(f);
    }
    const RunResult r = run(cli() + " make-config " + quote(dir + "/out") + " --base " + quote(dir + "/base.ocio"));
    ASSERT_EQ(r.code, 0) << r.output;
    auto m = load(dir + "/out/config.ocio");
    const std::string ours = merged_name(names::kSceneLinear);
    ASSERT_TRUE(m->getColorSpace(ours.c_str()));
    EXPECT_STREQ(m->getColorSpace(ours.c_str())->getFamily(), "ocio-tonemap");
    EXPECT_EQ(m->getNumColorSpaces(OCIO::SEARCH_REFERENCE_SPACE_ALL, OCIO::COLORSPACE_ALL),
              base->getNumColorSpaces(OCIO::SEARCH_REFERENCE_SPACE_ALL, OCIO::COLORSPACE_ALL) + 1);
    const std::string look = merged_name(names::kLandingView);
    EXPECT_EQ(m->getLook(look.c_str())->getProcessSpace(), ours);
    const Image img = acescg_scene();
    const auto a = through(m, "ACEScg", kSRGB, look.c_str(), img);
    const auto b = through(load(merged_studio21()), "ACEScg", kSRGB, look.c_str(), img);
    double worst = 0;
    for (size_t i = 0; i < a.size(); ++i)
        worst = std::max(worst, double(std::fabs(a[i] - b[i])));
    EXPECT_LE(worst, kSameMatrixTolerance);
    std::printf("[ merge ] our Linear Rec.709 vs the base's: worst %.3g\n", worst);
}

// A base that reads an undeclared context variable: declaring ours would break it
TEST(Merge, UndeclaredContextVariableInBaseIsOneLineError)
{
    OTM_REQUIRE_VENV();
    const std::string dir = temp_dir("merge_vars");
    auto studio = load(studio21());
    auto base = studio->createEditableCopy();
    base->setDefaultViewTransformName(studio->getDefaultViewTransformName());
    auto look = OCIO::Look::Create();
    look->setName("Show LUT");
    look->setProcessSpace("ACEScg");
    auto f = OCIO::FileTransform::Create();
    f->setSrc("$SEQ/show.cube");
    look->setTransform(f);
    base->addLook(look);
    {
        std::ofstream o(dir + "/base.ocio");
        base->serialize(o);
    }
    const RunResult r = run(cli() + " make-config " + quote(dir + "/out") + " --base " + quote(dir + "/base.ocio"));
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(r.output, "ocio-tonemap: --base: " + std::string(base->getName())
                            + " uses the context variable $SEQ without an environment section; declare its "
                              "variables there first (adding ours would stop OCIO reading undeclared ones from the "
                              "environment)\n");
    EXPECT_FALSE(fs::exists(dir + "/out/config.ocio"));
}

// A base whose search path leaves its folder ('../luts'): the merged config, written elsewhere,
// still finds the base's own file there (by absolute path), not another of that name, and says so
TEST(Merge, SearchPathOutsideTheBaseFolderIsKeptByAbsolutePath)
{
    OTM_REQUIRE_VENV();
    const std::string dir = temp_dir("merge_outside");
    fs::create_directories(dir + "/show/config");
    fs::create_directories(dir + "/show/luts");
    fs::create_directories(dir + "/out/../luts");  // a decoy of the same name beside the result
    // The base's look: a 1D LUT that halves (its decoy doubles)
    std::ofstream(dir + "/show/luts/show.spi1d") << "Version 1\nFrom 0 1\nLength 2\nComponents 1\n{\n0\n0.5\n}\n";
    std::ofstream(dir + "/luts/show.spi1d") << "Version 1\nFrom 0 1\nLength 2\nComponents 1\n{\n0\n2\n}\n";
    auto studio = load(studio21());
    auto base = studio->createEditableCopy();
    base->setDefaultViewTransformName(studio->getDefaultViewTransformName());
    base->setSearchPath("../luts");
    auto look = OCIO::Look::Create();
    look->setName("Show LUT");
    look->setProcessSpace("ACEScg");
    auto f = OCIO::FileTransform::Create();
    f->setSrc("show.spi1d");
    f->setInterpolation(OCIO::INTERP_LINEAR);
    look->setTransform(f);
    base->addLook(look);
    {
        std::ofstream o(dir + "/show/config/base.ocio");
        base->serialize(o);
    }
    const RunResult r = run(cli() + " make-config " + quote(dir + "/out") + " --base " + quote(dir + "/show/config/base.ocio"));
    ASSERT_EQ(r.code, 0) << r.output;
    const std::string abs = (fs::path(dir) / "show" / "luts").lexically_normal().generic_string();
    EXPECT_NE(r.output.find("the base's search path '../luts' is outside its folder: the merged config names it as '" + abs
                            + "' (not copied"),
              std::string::npos)
        << r.output;
    auto m = load(dir + "/out/config.ocio");
    auto lt = OCIO::LookTransform::Create();
    lt->setSrc("ACEScg");
    lt->setDst("ACEScg");
    lt->setLooks("Show LUT");
    float px[3] = { 0.5f, 0.5f, 0.5f };
    m->getProcessor(lt)->getDefaultCPUProcessor()->applyRGB(px);
    EXPECT_NEAR(px[0], 0.25f, 1e-6) << "the merged config found another show.spi1d";
}
