// The GPU path: the OCIO-generated GLSL of our looks on Mesa's OSMesa, against the CPU
// processor, for several dynamic values without recompiling, and alongside a host's own
// dynamic exposure.
#include "operators/registry.h"
#include "config_builder.h"
#include "naming.h"
#include "helpers.h"
#include "gpu/gpu.h"
#include "plugin.h"
#include "scenes/scenes.h"

#include <cmath>

using namespace otm;
using namespace otm::test;
namespace OCIO = OCIO_NAMESPACE;

namespace {
// Measured (GpuLook.MatchesCpuForSeveralValues prints it): at most 1.3e-6 in sRGB-encoded
// value on llvmpipe; the GPU evaluates the 65536-entry half-domain LUTs as 2D textures with its
// own index arithmetic and runs pow/log in float. Held to (0.003 of an 8-bit code):
constexpr double kGpuTolerance = 1e-5;

double max_diff(const Image& a, const Image& b)
{
    double d = 0;
    for (size_t i = 0; i < a.pixel_count(); ++i)
        for (int c = 0; c < 3; ++c)
            d = std::max(d, std::fabs(double(std::clamp(a.pixel(i)[c], 0.0f, 1.0f)) - std::clamp(b.pixel(i)[c], 0.0f, 1.0f)));
    return d;
}
}  // namespace

TEST(GpuLook, MatchesCpuForSeveralValues)
{
    auto cfg = OCIO::Config::CreateFromFile(config_path().c_str());
    const Image img = make_scene("sunlit_interior", 96, 64);
    for (const LookDef& l : all_looks()) {
        plugin::LookProcessor lp(cfg, l.name, names::kSceneLinear,
                                 l.display_encoded ? names::kDisplayLinear : names::kSRGBDisplay);
        plugin::GpuRenderer gpu(lp.processor(), img.width, img.height);
        const unsigned prog = gpu.program();
        EXPECT_EQ(gpu.has_dynamic(OCIO::DYNAMIC_PROPERTY_GRADING_PRIMARY), lp.is_adaptive()) << l.name;
        for (double extra : { 0.0, -2.0, 1.5, 4.0 }) {
            if (!lp.is_adaptive() && extra != 0.0)
                continue;
            Image cpu = img, out;
            if (lp.is_adaptive()) {
                const double e = look_default_exposure(l) + extra;
                lp.set_exposure(e);
                gpu.set_look_exposure(e - lp.grade_exposure());  // the dynamic value, besides the grade
            }
            lp.apply(cpu, 0, false);
            gpu.render(img, out);
            const double d = max_diff(cpu, out);
            std::printf("[ gpu ] %-32s %+4.1f stops: max |gpu - cpu| %.2e (%s)\n", l.name.c_str(), extra, d,
                        gpu.renderer().c_str());
            EXPECT_LE(d, kGpuTolerance) << l.name << " at " << extra;
            EXPECT_EQ(gpu.program(), prog) << "the shader was rebuilt";
        }
    }
}

TEST(GpuLook, CoexistsWithAHostDynamicExposure)
{
    // A viewer's exposure control (DYNAMIC_PROPERTY_EXPOSURE) in front of our look: both stay
    // dynamic on the GPU (a look that used EXPOSURE itself would throw "already here")
    auto cfg = OCIO::Config::CreateFromFile(config_path().c_str())->createEditableCopy();
    cfg->setProcessorCacheFlags(OCIO::PROCESSOR_CACHE_OFF);
    auto group = OCIO::GroupTransform::Create();
    auto host = OCIO::ExposureContrastTransform::Create();
    host->setStyle(OCIO::EXPOSURE_CONTRAST_LINEAR);
    host->makeExposureDynamic();
    group->appendTransform(host);
    auto look = OCIO::LookTransform::Create();
    look->setSrc(names::kSceneLinear);
    look->setDst(names::kSRGBDisplay);
    look->setLooks("Photographic key 0.18");
    group->appendTransform(look);
    auto proc = cfg->getProcessor(group);
    const Image img = make_scene("lights", 64, 48);
    plugin::GpuRenderer gpu(proc, img.width, img.height);
    ASSERT_TRUE(gpu.has_dynamic(OCIO::DYNAMIC_PROPERTY_EXPOSURE));
    ASSERT_TRUE(gpu.has_dynamic(OCIO::DYNAMIC_PROPERTY_GRADING_PRIMARY));
    auto cpu = proc->getDefaultCPUProcessor();
    for (auto [host_stops, look_stops] : { std::pair{ 0.0, 0.0 }, { 1.0, -1.5 }, { -2.0, 2.0 } }) {
        gpu.set_host_exposure(host_stops);
        gpu.set_look_exposure(look_stops);
        OCIO::DynamicPropertyRcPtr e = cpu->getDynamicProperty(OCIO::DYNAMIC_PROPERTY_EXPOSURE);
        OCIO::DynamicPropertyValue::AsDouble(e)->setValue(host_stops);
        plugin::set_dynamic_exposure(cpu->getDynamicProperty(OCIO::DYNAMIC_PROPERTY_GRADING_PRIMARY), look_stops);
        Image c = img, out;
        OCIO::PackedImageDesc desc(c.rgba.data(), c.width, c.height, 4);
        cpu->apply(desc);
        gpu.render(img, out);
        EXPECT_LE(max_diff(c, out), kGpuTolerance) << host_stops << " " << look_stops;
    }
}

TEST(GpuLook, WhyOurLooksDoNotUseTheExposureProperty)
{
    // Two dynamic ExposureContrast ops in one GPU shader: OCIO 2.1 refuses the second. A look
    // built on DYNAMIC_PROPERTY_EXPOSURE would therefore break viewers that add their own.
    auto cfg = OCIO::Config::CreateRaw()->createEditableCopy();
    cfg->setProcessorCacheFlags(OCIO::PROCESSOR_CACHE_OFF);
    auto group = OCIO::GroupTransform::Create();
    for (int i = 0; i < 2; ++i) {
        auto e = OCIO::ExposureContrastTransform::Create();
        e->makeExposureDynamic();
        group->appendTransform(e);
    }
    auto proc = cfg->getProcessor(group);
    try {
        plugin::GpuRenderer gpu(proc, 4, 4);
        FAIL() << "OCIO accepted two dynamic exposures";
    } catch (const OCIO::Exception& e) {
        EXPECT_NE(std::string(e.what()).find("already"), std::string::npos) << e.what();
    }
}

// A look with a per-image curve on the GPU: after the plugin sets an image's curve (a new
// processor: OCIO has no dynamic LUT), the GPU shader of that processor matches its CPU, and its
// exposure stays dynamic without a new shader
TEST(GpuLook, PerImageCurveMatchesCpu)
{
    auto cfg = OCIO::Config::CreateFromFile(config_path().c_str());
    size_t checked = 0;
    for (const LookDef& l : all_looks()) {
        plugin::LookProcessor lp(cfg, l.name, names::kSceneLinear, names::kSRGBDisplay);
        if (!lp.has_curve())
            continue;
        for (const char* scene : { "sunlit_interior", "night_street" }) {
            const Image img = make_scene(scene, 96, 64);
            lp.adapt(img);  // the image's curve, in memory
            plugin::GpuRenderer gpu(lp.processor(), img.width, img.height);
            const unsigned prog = gpu.program();
            for (double extra : { 0.0, 1.5 }) {
                lp.set_exposure(lp.exposure() + extra);
                gpu.set_look_exposure(lp.dynamic_value());
                Image cpu = img, out;
                lp.apply(cpu, 0, false);
                gpu.render(img, out);
                const double d = max_diff(cpu, out);
                std::printf("[ gpu ] %-24s %-16s %+4.1f stops: max |gpu - cpu| %.2e\n", l.name.c_str(), scene, extra, d);
                EXPECT_LE(d, kGpuTolerance) << l.name << " " << scene;
                EXPECT_EQ(gpu.program(), prog);
                ++checked;
            }
        }
    }
    EXPECT_GE(checked, 4u);
}
